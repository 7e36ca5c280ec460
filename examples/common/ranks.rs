//! What the MPI examples share: starting MPI and running on the ranks
//! ([`run_on_ranks`]), a communicator that counts what a rank sends and the time it
//! spends in communication ([`Counted`]), and every rank's numbers on every rank
//! ([`all_values`]).
#![allow(dead_code)]

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use mpi::environment::Threading;
use solidfluid::Result;
use solidfluid::parallel::{Communicator, Mpi, Neighbour};

/// Initialises MPI (`Threading::Serialized`, which the driver needs), runs `run` on
/// this rank with a [`Counted`] communicator of the world, and exits with an error
/// message and status 1 if MPI cannot start or `run` fails.
pub fn run_on_ranks(run: fn(Arc<Counted>) -> Result<()>) {
    let Some((universe, _)) = mpi::initialize_with_threading(Threading::Serialized) else {
        eprintln!("error: MPI could not be initialised");
        std::process::exit(1);
    };
    let result = Mpi::new(universe.world()).and_then(|inner| run(Arc::new(Counted::new(inner))));
    if let Err(e) = result {
        eprintln!("error: {e}");
        drop(universe);
        std::process::exit(1);
    }
}

/// [`Mpi`], counting the bytes this rank sends and the time it spends in each call.
#[derive(Debug)]
pub struct Counted {
    inner: Mpi,
    bytes: AtomicU64,
    nanos: AtomicU64,
}

impl Counted {
    /// `inner`, with nothing counted yet.
    pub fn new(inner: Mpi) -> Self {
        Counted {
            inner,
            bytes: AtomicU64::new(0),
            nanos: AtomicU64::new(0),
        }
    }

    /// `call()`, counting `bytes` sent and the time it took.
    fn count<V>(&self, bytes: usize, call: impl FnOnce() -> V) -> V {
        let start = Instant::now();
        let v = call();
        let nanos = start.elapsed().as_nanos() as u64;
        self.bytes.fetch_add(bytes as u64, Ordering::Relaxed);
        self.nanos.fetch_add(nanos, Ordering::Relaxed);
        v
    }

    /// Bytes sent and seconds spent so far.
    pub fn totals(&self) -> (u64, f64) {
        let nanos = self.nanos.load(Ordering::Relaxed);
        (self.bytes.load(Ordering::Relaxed), nanos as f64 * 1e-9)
    }
}

impl Communicator for Counted {
    fn rank(&self) -> usize {
        self.inner.rank()
    }

    fn size(&self) -> usize {
        self.inner.size()
    }

    fn exchange(&self, below: Option<Neighbour<'_>>, above: Option<Neighbour<'_>>) {
        let sent = [&below, &above]
            .iter()
            .filter_map(|n| n.as_ref().map(|n| 8 * n.send.len()))
            .sum();
        self.count(sent, || self.inner.exchange(below, above));
    }

    fn all_gather(&self, bytes: &[u8]) -> Vec<Vec<u8>> {
        self.count(bytes.len(), || self.inner.all_gather(bytes))
    }

    fn gather(&self, values: &[f64]) -> Option<Vec<f64>> {
        self.count(8 * values.len(), || self.inner.gather(values))
    }

    fn scatter(&self, values: Option<&[f64]>, counts: &[usize]) -> Vec<f64> {
        let sent = values.map_or(0, |v| 8 * v.len());
        self.count(sent, || self.inner.scatter(values, counts))
    }
}

/// The largest of every rank's `value`. Collective.
pub fn max_over_ranks(comm: &dyn Communicator, value: f64) -> f64 {
    all_values(comm, [value]).into_iter().fold(0.0, f64::max)
}

/// Every rank's `values`, concatenated in rank order, on every rank (through
/// [`Communicator::all_gather`], as little-endian bytes). Collective.
pub fn all_values(comm: &dyn Communicator, values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let bytes: Vec<u8> = values.into_iter().flat_map(f64::to_le_bytes).collect();
    comm.all_gather(&bytes)
        .iter()
        .flat_map(|b| b.chunks_exact(8))
        .map(|b| f64::from_le_bytes(b.try_into().expect("chunks of 8 bytes")))
        .collect()
}
