//! Distributed runs ([`solidfluid::parallel`]) over MPI ranks against single-rank runs
//! computed in the same process: the checks of `tests/common/distributed.rs`, which
//! `tests/decomposed.rs` also runs with ranks as threads.
//!
//! A test binary without the libtest harness (MPI is initialised once, and its calls must
//! not come from parallel tests). On one rank: `cargo test --release --features mpi
//! --test mpi`; on two, through cargo's runner:
//!
//! ```text
//! CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUNNER="mpirun -np 2 --oversubscribe" \
//!     cargo test --release --features mpi --test mpi
//! ```
//!
//! Each check prints `ok` or what differs on each rank; the program fails if a check
//! failed on any rank.

mod common;
#[path = "common/distributed.rs"]
mod distributed;

use std::sync::Arc;

use distributed::{Comm, run_checks};
use mpi::environment::Threading;
use solidfluid::parallel::Mpi;

fn main() {
    let Some((universe, _)) = mpi::initialize_with_threading(Threading::Serialized) else {
        eprintln!("MPI could not be initialised");
        std::process::exit(2);
    };
    let comm: Comm = match Mpi::new(universe.world()) {
        Ok(m) => Arc::new(m),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    if run_checks(&comm) > 0 {
        drop(universe);
        std::process::exit(1);
    }
}
