//! Distributed runs with ranks as threads of one process (`tests/common/in_process.rs`),
//! so that the ordinary test suite checks the decomposition without an MPI library: the
//! checks of `tests/common/distributed.rs`, which `tests/mpi.rs` runs over MPI.

mod common;
#[path = "common/distributed.rs"]
mod distributed;
#[path = "common/in_process.rs"]
mod in_process;

use std::sync::Arc;

use distributed::{Comm, run_checks};
use in_process::InProcess;

/// Every check on `size` ranks; the number of checks that failed (the same on every rank).
fn on_ranks(size: usize) -> usize {
    let ranks: Vec<_> = InProcess::group(size)
        .into_iter()
        .map(|rank| {
            std::thread::spawn(move || {
                let comm: Comm = Arc::new(rank);
                run_checks(&comm)
            })
        })
        .collect();
    let failed: Vec<usize> = ranks
        .into_iter()
        .map(|r| r.join().expect("a rank panicked"))
        .collect();
    failed[0]
}

#[test]
fn two_ranks_match_one() {
    assert_eq!(on_ranks(2), 0);
}

#[test]
fn three_ranks_match_one() {
    assert_eq!(on_ranks(3), 0);
}
