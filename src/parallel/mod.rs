//! Distributed runs of the 2D driver ([`crate::scheme::PlaneSimulation`]) over ranks:
//! the grid's rows split into slabs, one per rank, with halo rows exchanged between
//! neighbouring slabs (`docs/parallel.md`).
//!
//! - [`Communicator`]: what a slab needs from the other ranks (point-to-point halo
//!   exchange, an all-gather, and a gather and scatter to rank 0 for checkpoints). The
//!   MPI implementation is `Mpi` (feature `mpi`); another transport implements these
//!   six methods (`tests/common/in_process.rs` does it with threads and channels).
//! - [`Decomposition`]: which rows each rank owns (equal slabs, or any sizes of at least
//!   [`HALO`] rows).
//!
//! Each rank runs the same driver, models, Riemann solvers and relaxations on its slab,
//! widened by [`HALO`] rows on each side that borders another slab; the results are
//! identical bit for bit to a single-rank run for any number of ranks and any
//! decomposition (`tests/mpi.rs` checks it under `mpirun`, `tests/decomposed.rs` with
//! ranks as threads).

use std::fmt::Debug;
use std::ops::Range;
use std::sync::Arc;

use crate::{Error, Result};

#[cfg(feature = "mpi")]
mod mpi;
pub(crate) mod wire;

#[cfg(feature = "mpi")]
pub use self::mpi::Mpi;

/// Rows of halo on each side of a slab that borders another: what one line sweep reads
/// beyond a cell. The update of a cell reads two cells on each side (the MUSCL
/// reconstruction of its faces' neighbours); the ghost-fluid correction of a cell the
/// interface crossed reads its neighbours' updated states, so one more.
pub const HALO: usize = 3;

/// The halo rows a slab receives from its neighbour on one side, for
/// [`Communicator::exchange`].
#[derive(Debug)]
pub struct Neighbour<'a> {
    /// The neighbour's rank.
    pub rank: usize,
    /// The values sent to it (the slab's own rows next to that side).
    pub send: &'a [f64],
    /// Where its values are received (the halo rows on that side); as long as what the
    /// neighbour sends.
    pub receive: &'a mut [f64],
}

/// What a slab of a distributed run needs from the other ranks. Every call is
/// collective: each rank of the communicator makes the same calls in the same order
/// (the driver does so), and each returns once its own part is done.
pub trait Communicator: Debug + Send + Sync {
    /// This rank, from 0.
    fn rank(&self) -> usize;

    /// Number of ranks.
    fn size(&self) -> usize;

    /// Sends `below.send` to the rank below (the next lower rows) and receives its
    /// values into `below.receive`, and likewise with the rank above; `None` for a side
    /// without a neighbour. A rank may be both neighbours (two ranks, periodic rows):
    /// what it sends downward reaches the other's `above`, what it sends upward the
    /// other's `below`.
    fn exchange(&self, below: Option<Neighbour<'_>>, above: Option<Neighbour<'_>>);

    /// Every rank's `bytes`, in rank order, on every rank.
    fn all_gather(&self, bytes: &[u8]) -> Vec<Vec<u8>>;

    /// Every rank's `values` concatenated in rank order, on rank 0 (`None` elsewhere).
    fn gather(&self, values: &[f64]) -> Option<Vec<f64>>;

    /// Rank 0's `values` (`Some` there, ignored elsewhere) cut into consecutive parts of
    /// `counts[r]` values: rank `r` gets part `r`. `counts` is the same on every rank.
    fn scatter(&self, values: Option<&[f64]>, counts: &[usize]) -> Vec<f64>;
}

/// The rows of the grid each rank owns: consecutive slabs, rank 0 holding the lowest
/// rows (smallest `y`, or the radii nearest the axis).
#[derive(Debug, Clone)]
pub struct Decomposition {
    comm: Arc<dyn Communicator>,
    rows: Vec<usize>,
}

impl Decomposition {
    /// Slabs of `rows[r]` rows for rank `r` (any sizes of at least [`HALO`] rows; the
    /// sum must be the grid's `ny`, which the driver checks).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `rows` does not have one entry per rank or a slab
    /// has fewer than [`HALO`] rows.
    pub fn new(comm: Arc<dyn Communicator>, rows: Vec<usize>) -> Result<Self> {
        if rows.len() != comm.size() {
            return Err(Error::invalid_parameter(
                "rows",
                format!("{rows:?}"),
                format!("needs one slab per rank ({} ranks)", comm.size()),
            ));
        }
        if let Some(r) = rows.iter().position(|&n| n < HALO) {
            return Err(Error::invalid_parameter(
                format!("rows[{r}]"),
                rows[r],
                format!("a slab needs at least {HALO} rows (the halo width)"),
            ));
        }
        Ok(Decomposition { comm, rows })
    }

    /// `ny` rows in slabs as equal as can be (the first `ny mod size` ranks get one row
    /// more).
    ///
    /// # Errors
    /// As [`Decomposition::new`]: fewer than [`HALO`] rows per rank.
    pub fn even(comm: Arc<dyn Communicator>, ny: usize) -> Result<Self> {
        let size = comm.size();
        let rows = (0..size)
            .map(|r| ny / size + usize::from(r < ny % size))
            .collect();
        Decomposition::new(comm, rows)
    }

    /// The communicator.
    pub fn communicator(&self) -> &dyn Communicator {
        &*self.comm
    }

    /// This rank.
    pub fn rank(&self) -> usize {
        self.comm.rank()
    }

    /// Number of ranks.
    pub fn size(&self) -> usize {
        self.rows.len()
    }

    /// Rows of each rank's slab.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// Total number of rows.
    pub fn total_rows(&self) -> usize {
        self.rows.iter().sum()
    }

    /// The rows (global `j`) rank `rank` owns.
    pub fn owned(&self, rank: usize) -> Range<usize> {
        let start: usize = self.rows[..rank].iter().sum();
        start..start + self.rows[rank]
    }

    /// The rank that owns row `j`.
    pub fn owner(&self, j: usize) -> usize {
        let mut end = 0;
        for (r, n) in self.rows.iter().enumerate() {
            end += n;
            if j < end {
                return r;
            }
        }
        self.rows.len() - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A communicator that only knows its place (the decomposition asks no more).
    #[derive(Debug)]
    struct Place(usize, usize);

    impl Communicator for Place {
        fn rank(&self) -> usize {
            self.0
        }
        fn size(&self) -> usize {
            self.1
        }
        fn exchange(&self, _: Option<Neighbour<'_>>, _: Option<Neighbour<'_>>) {
            unreachable!("not used by the decomposition")
        }
        fn all_gather(&self, _: &[u8]) -> Vec<Vec<u8>> {
            unreachable!("not used by the decomposition")
        }
        fn gather(&self, _: &[f64]) -> Option<Vec<f64>> {
            unreachable!("not used by the decomposition")
        }
        fn scatter(&self, _: Option<&[f64]>, _: &[usize]) -> Vec<f64> {
            unreachable!("not used by the decomposition")
        }
    }

    fn on(rank: usize, size: usize) -> Arc<dyn Communicator> {
        Arc::new(Place(rank, size))
    }

    #[test]
    fn even_slabs_differ_by_one_row_at_most_and_cover_the_grid() {
        let d = Decomposition::even(on(1, 3), 11).unwrap();
        assert_eq!(d.rows(), [4, 4, 3]);
        assert_eq!((d.owned(0), d.owned(1), d.owned(2)), (0..4, 4..8, 8..11));
        assert_eq!((d.rank(), d.size(), d.total_rows()), (1, 3, 11));
        let owners: Vec<usize> = (0..11).map(|j| d.owner(j)).collect();
        assert_eq!(owners, [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2]);
    }

    #[test]
    fn slabs_need_one_size_per_rank_of_at_least_the_halo() {
        assert!(Decomposition::new(on(0, 2), vec![HALO, 20]).is_ok());
        for rows in [vec![10], vec![10, 10, 10], vec![HALO - 1, 20]] {
            match Decomposition::new(on(0, 2), rows) {
                Err(Error::InvalidParameter { .. }) => {}
                other => panic!("accepted: {other:?}"),
            }
        }
        assert!(Decomposition::even(on(0, 4), 4 * HALO - 1).is_err());
    }
}
