//! [`Communicator`] over MPI (the `mpi` crate, rsmpi; feature `mpi`).

use mpi::Count;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Threading;
use mpi::topology::SimpleCommunicator;
use mpi::traits::Communicator as _;
use mpi::traits::*;

use super::{Communicator, Neighbour};
use crate::{Error, Result};

/// Tag of halo values sent to the rank above (received as the other's `below`).
const UPWARD: i32 = 1;
/// Tag of halo values sent to the rank below.
const DOWNWARD: i32 = 2;

/// An MPI communicator as a [`Communicator`].
///
/// MPI must have been initialised with at least [`Threading::Serialized`]
/// (`mpi::initialize_with_threading(Threading::Serialized)`): the driver makes its MPI
/// calls from whichever thread runs the step (a worker of its thread pool when
/// `PlaneSettings::threads` is set), one call at a time.
pub struct Mpi {
    comm: SimpleCommunicator,
    rank: usize,
    size: usize,
}

impl std::fmt::Debug for Mpi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Mpi {{ rank: {}, size: {} }}", self.rank, self.size)
    }
}

// SAFETY: the handle is only used through `&self` calls that MPI, initialised with
// `Threading::Serialized` or `Multiple` (checked in `Mpi::new`), allows from any thread
// as long as no two run at once; the driver makes them one at a time, from the thread
// that runs its step.
unsafe impl Send for Mpi {}
// SAFETY: as for `Send`.
unsafe impl Sync for Mpi {}

impl Mpi {
    /// `comm` (e.g. `universe.world()`) as a [`Communicator`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if MPI was initialised with less thread support than
    /// [`Threading::Serialized`].
    pub fn new(comm: SimpleCommunicator) -> Result<Self> {
        let level = mpi::environment::threading_support();
        if !matches!(level, Threading::Serialized | Threading::Multiple) {
            return Err(Error::invalid_parameter(
                "MPI threading",
                format!("{level:?}"),
                "initialise MPI with at least Threading::Serialized \
                 (mpi::initialize_with_threading)",
            ));
        }
        let (rank, size) = (comm.rank() as usize, comm.size() as usize);
        Ok(Mpi { comm, rank, size })
    }
}

/// Counts and displacements of consecutive parts.
fn partition(counts: &[usize]) -> (Vec<Count>, Vec<Count>) {
    let counts: Vec<Count> = counts.iter().map(|&c| c as Count).collect();
    let displs = counts
        .iter()
        .scan(0, |acc, &c| {
            let d = *acc;
            *acc += c;
            Some(d)
        })
        .collect();
    (counts, displs)
}

impl Communicator for Mpi {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.size
    }

    fn exchange(&self, below: Option<Neighbour<'_>>, above: Option<Neighbour<'_>>) {
        mpi::request::scope(|scope| {
            let mut requests = Vec::new();
            let mut receives = Vec::new();
            for (side, send_tag, receive_tag) in
                [(below, DOWNWARD, UPWARD), (above, UPWARD, DOWNWARD)]
            {
                if let Some(n) = side {
                    let p = self.comm.process_at_rank(n.rank as i32);
                    requests.push(p.immediate_send_with_tag(scope, n.send, send_tag));
                    receives.push(p.immediate_receive_into_with_tag(scope, n.receive, receive_tag));
                }
            }
            for r in receives {
                r.wait();
            }
            for r in requests {
                r.wait();
            }
        });
    }

    fn all_gather(&self, bytes: &[u8]) -> Vec<Vec<u8>> {
        // Open MPI rejects an all-gather of nothing at all: each part carries one more
        // byte, dropped on arrival.
        let mut padded = bytes.to_vec();
        padded.push(0);
        let bytes = &padded[..];
        let mut lengths = vec![0u64; self.size];
        self.comm
            .all_gather_into(&(bytes.len() as u64), &mut lengths[..]);
        let lengths: Vec<usize> = lengths.iter().map(|&n| n as usize).collect();
        let (counts, displs) = partition(&lengths);
        let mut all = vec![0u8; lengths.iter().sum()];
        {
            let mut p = PartitionMut::new(&mut all[..], counts, &displs[..]);
            self.comm.all_gather_varcount_into(bytes, &mut p);
        }
        let mut parts = Vec::with_capacity(self.size);
        let mut start = 0;
        for n in lengths {
            parts.push(all[start..start + n - 1].to_vec());
            start += n;
        }
        parts
    }

    fn gather(&self, values: &[f64]) -> Option<Vec<f64>> {
        let root = self.comm.process_at_rank(0);
        let n = values.len() as u64;
        if self.rank == 0 {
            let mut lengths = vec![0u64; self.size];
            root.gather_into_root(&n, &mut lengths[..]);
            let lengths: Vec<usize> = lengths.iter().map(|&n| n as usize).collect();
            let (counts, displs) = partition(&lengths);
            let mut all = vec![0.0; lengths.iter().sum()];
            {
                let mut p = PartitionMut::new(&mut all[..], counts, &displs[..]);
                root.gather_varcount_into_root(values, &mut p);
            }
            Some(all)
        } else {
            root.gather_into(&n);
            root.gather_varcount_into(values);
            None
        }
    }

    fn scatter(&self, values: Option<&[f64]>, counts: &[usize]) -> Vec<f64> {
        let root = self.comm.process_at_rank(0);
        let mut mine = vec![0.0; counts[self.rank]];
        if self.rank == 0 {
            let zeros;
            let v = match values {
                Some(v) => v,
                None => {
                    zeros = vec![0.0; counts.iter().sum()];
                    &zeros
                }
            };
            let (c, d) = partition(counts);
            let p = Partition::new(v, c, &d[..]);
            root.scatter_varcount_into_root(&p, &mut mine[..]);
        } else {
            root.scatter_varcount_into(&mut mine[..]);
        }
        mine
    }
}
