//! The plate-impact scene of `plate_impact` (`examples/common/plate.rs`) distributed
//! over MPI ranks: each rank runs the same driver on a slab of rows and exchanges halo
//! rows with its neighbours (`docs/parallel.md`). The results are those of one rank, bit
//! for bit: the digest printed at the end does not depend on the number of ranks, the
//! slabs or the threads.
//!
//! ```text
//! cargo build --release --features mpi --example mpi_plate_impact
//! mpirun -np 2 target/release/examples/mpi_plate_impact --cells 350 --steps 20
//!     [--end T] [--threads K] [--rows A,B,...] [--out DIR] [--ghost-fluid swapped|off]
//! ```
//!
//! `--cells N` (default 140) sets the `N × N` grid; the run goes `--steps N` steps, or
//! to `--end T` (default 83 µs, the paper's first output time); `--threads K` gives each
//! rank a pool of `K` threads (default 1); `--rows A,B,...` sets each rank's slab
//! (default: as equal as can be); `--out DIR` writes the final fields as one piece per
//! rank, `fields_<rank>.vti`, and the index `fields.pvti` that ParaView opens as one
//! dataset. Rank 0 prints the slabs, the stepping time of the slowest rank, the cell
//! updates per second, the bytes each rank sent per step and the time it spent in
//! communication, and an FNV-1a digest of the whole grid's final states.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use solidfluid::Result;
use solidfluid::model::{GhostFluid, Model, SolidFluid, Vector};
use solidfluid::output::{Field, ImageGrid, write_pvti, write_vti_piece};
use solidfluid::parallel::{Communicator, Decomposition};
use solidfluid::scheme::TimeStepping;

#[path = "common/args.rs"]
mod args;
#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/plate.rs"]
mod plate;
#[path = "common/ranks.rs"]
mod ranks;
use args::{Flags, unknown};
use ranks::{Counted, max_over_ranks, run_on_ranks};

type State = <SolidFluid as Model<f64>>::State;

struct Options {
    cells: usize,
    steps: Option<usize>,
    end: f64,
    threads: usize,
    rows: Option<Vec<usize>>,
    out: Option<PathBuf>,
    ghost_fluid: Option<GhostFluid>,
}

fn options() -> Result<Options> {
    let mut o = Options {
        cells: 140,
        steps: None,
        end: 83e-6,
        threads: 1,
        rows: None,
        out: None,
        ghost_fluid: Some(GhostFluid::Swapped),
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.cells = flags.cells(&flag, 10)?,
            "--steps" => o.steps = Some(flags.cells(&flag, 1)?),
            "--end" => o.end = flags.time(&flag)?,
            "--threads" => o.threads = flags.cells(&flag, 1)?,
            "--rows" => o.rows = Some(flags.counts(&flag)?),
            "--out" => o.out = Some(PathBuf::from(flags.value(&flag)?)),
            "--ghost-fluid" => o.ghost_fluid = flags.ghost_fluid(&flag)?,
            other => {
                return Err(unknown(
                    other,
                    "--cells N, --steps N, --end T, --threads K, --rows A,B,..., --out DIR or --ghost-fluid swapped|off",
                ));
            }
        }
    }
    Ok(o)
}

fn run(comm: Arc<Counted>) -> Result<()> {
    let o = options()?;
    let root = comm.rank() == 0;
    let scene = plate::scene(o.cells, Some(o.threads), o.ghost_fluid)?;
    let shared: Arc<dyn Communicator> = comm.clone();
    let (d, mut sim) = scene.distributed(shared, o.rows.clone())?;
    if root {
        println!(
            "plate impact: {0}×{0} cells on {1} ranks (rows {2:?}), {3} thread(s) each",
            o.cells,
            d.size(),
            d.rows(),
            o.threads
        );
    }
    comm.all_gather(&[]);
    let (bytes0, comm0) = comm.totals();
    let start = Instant::now();
    match o.steps {
        Some(n) => {
            for _ in 0..n {
                sim.step()?;
            }
        }
        None => sim.run_until(o.end)?,
    }
    let elapsed = start.elapsed().as_secs_f64();
    let (bytes1, comm1) = comm.totals();
    let wall = max_over_ranks(&*comm, elapsed);
    let in_comm = max_over_ranks(&*comm, comm1 - comm0);
    let sent = max_over_ranks(&*comm, (bytes1 - bytes0) as f64);
    let steps = sim.steps();
    // The whole grid's final states, in order, on rank 0.
    let values: Vec<f64> = sim
        .states()
        .iter()
        .flat_map(|s| (0..State::LEN).map(|k| s[k]))
        .collect();
    let all = comm.gather(&values);
    if let Some(all) = all {
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for v in all {
            hash = (hash ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3);
        }
        let cells = (o.cells * o.cells) as f64;
        println!(
            "{steps} steps to t = {:.3e} s in {wall:.2} s (slowest rank): {:.3e} cell-updates/s",
            sim.time(),
            cells * steps as f64 / wall
        );
        println!(
            "per step and rank, at most: {:.0} bytes sent, {:.2} ms in communication ({:.1} % of the stepping)",
            sent / steps as f64,
            in_comm / steps as f64 * 1e3,
            100.0 * in_comm / wall
        );
        println!("checksum of the final states: {hash:016x}");
    }
    if let Some(dir) = &o.out {
        write_fields(&sim, &d, dir)?;
    }
    Ok(())
}

/// This rank's rows as `fields_<rank>.vti`, and on rank 0 the index `fields.pvti`.
fn write_fields(sim: &plate::Sim, d: &Decomposition, dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir)?;
    let g = sim.grid();
    let whole = ImageGrid::new(
        [g.x.x_min(), g.y.x_min()],
        [g.x.dx(), g.y.dx()],
        [g.x.cells(), g.y.cells()],
    )?;
    let rows = sim.profiles()?;
    let field = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..rows.len()).map(f).collect() };
    let alpha = field(&|c| rows[c].0.alpha);
    let rho = field(&|c| rows[c].0.rho);
    let p = field(&|c| rows[c].0.p);
    let velocity: Vec<[f64; 2]> = rows.iter().map(|(r, _)| [r.u, r.v]).collect();
    let fields = [
        ("alpha_s", Field::Scalar(&alpha)),
        ("rho", Field::Scalar(&rho)),
        ("p", Field::Scalar(&p)),
        ("velocity", Field::Vector(&velocity)),
    ];
    let piece = |r: usize| PathBuf::from(format!("fields_{r}.vti"));
    let rank = d.rank();
    write_vti_piece(
        &dir.join(piece(rank)),
        &whole,
        sim.owned_rows(),
        Some(sim.time()),
        &fields,
    )?;
    if rank == 0 {
        let pieces: Vec<_> = (0..d.size())
            .map(|r| (d.owned(r), dir.join(piece(r))))
            .collect();
        write_pvti(&dir.join("fields.pvti"), &whole, &pieces, &fields)?;
        println!("fields in {}", dir.join("fields.pvti").display());
    }
    Ok(())
}

fn main() {
    run_on_ranks(run);
}
