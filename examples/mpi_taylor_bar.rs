//! The Taylor bar of `taylor_bar` (`examples/common/taylor.rs`) distributed over MPI
//! ranks: each rank steps a slab of radial rows and exchanges halo rows with its
//! neighbours (`docs/parallel.md`). The results are those of `taylor_bar` bit for bit,
//! whatever the ranks, slabs and threads: the summary line is the same to every digit.
//!
//! ```text
//! cargo build --release --features mpi --example mpi_taylor_bar
//! mpirun -np 2 target/release/examples/mpi_taylor_bar [--cells NX] [--end T]
//!     [--threads K] [--rows A,B,...]
//! ```
//!
//! `--cells NX` (default 700, the paper's) sets the axial cells and the radial ones as
//! in `taylor_bar`; the run goes to `--end T` (default 100 µs); `--threads K` gives each
//! rank a pool of `K` threads (default 1); `--rows A,B,...` sets each rank's slab of
//! radial rows (default: as equal as can be). The steps end at `taylor_bar`'s output
//! times, as there, and the rest criterion is `taylor_bar`'s, taken every step from
//! every rank's row sums, added in row order. Rank 0 gathers the whole grid when the rod
//! comes to rest and at the end, and prints each rank's time in communication and the
//! summary line of `taylor_bar` (after the number of ranks). It writes no figures or
//! fields: `taylor_bar` does that.

use std::sync::Arc;
use std::time::Instant;

use solidfluid::Result;
use solidfluid::model::Vector;
use solidfluid::parallel::Communicator;
use solidfluid::scheme::{Grid2, TimeStepping};

#[path = "common/args.rs"]
mod args;
#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/ranks.rs"]
mod ranks;
#[path = "common/taylor.rs"]
mod taylor;
use args::{Flags, unknown};
use ranks::{Counted, all_values, max_over_ranks, run_on_ranks};
use taylor::{
    Measures, OUTPUT_TIMES, REST, Run, Setup, Sim, State, initial_column_mass, mean_velocity,
    row_sums, summary,
};

struct Options {
    setup: Setup,
    end: f64,
    rows: Option<Vec<usize>>,
}

fn options() -> Result<Options> {
    let mut o = Options {
        setup: Setup {
            threads: Some(1),
            ..Setup::paper(700)
        },
        end: 100e-6,
        rows: None,
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.setup.cells = flags.cells(&flag, 14)?,
            "--end" => o.end = flags.time(&flag)?,
            "--threads" => o.setup.threads = Some(flags.cells(&flag, 1)?),
            "--rows" => o.rows = Some(flags.counts(&flag)?),
            other => {
                return Err(unknown(
                    other,
                    "--cells NX, --end T, --threads K or --rows A,B,...",
                ));
            }
        }
    }
    Ok(o)
}

/// The solid's mean axial velocity over the whole grid: every rank's row sums, gathered
/// on every rank and added in row order, as `taylor::solid_velocity` adds them on one
/// rank. Collective.
fn solid_velocity(sim: &Sim, comm: &dyn Communicator) -> f64 {
    let mine = row_sums(sim).into_iter().flat_map(|(p, m)| [p, m]);
    let rows: Vec<(f64, f64)> = all_values(comm, mine)
        .chunks_exact(2)
        .map(|pm| (pm[0], pm[1]))
        .collect();
    mean_velocity(&rows)
}

/// The whole grid's states and mixture densities on rank 0 (`None` elsewhere).
/// Collective.
fn gathered(sim: &Sim, comm: &dyn Communicator) -> Result<Option<(Vec<State>, Vec<f64>)>> {
    let values: Vec<f64> = sim
        .states()
        .iter()
        .flat_map(|s| (0..State::LEN).map(|k| s[k]))
        .collect();
    let rho: Vec<f64> = sim.profiles()?.iter().map(|r| r.0.rho).collect();
    let (values, rho) = (comm.gather(&values), comm.gather(&rho));
    Ok(values.zip(rho).map(|(v, rho)| {
        let states = v
            .chunks_exact(State::LEN)
            .map(State::from_column_slice)
            .collect();
        (states, rho)
    }))
}

/// What the rod's measures were taken with: the time, the solid's mean velocity, the
/// wall time to it, and the measures (on rank 0).
type Taken = (f64, f64, f64, Option<Measures>);

/// The measures of the whole grid `g` on rank 0. Collective.
fn measure(
    sim: &Sim,
    comm: &dyn Communicator,
    g: &Grid2<f64>,
    m0: f64,
) -> Result<Option<Measures>> {
    Ok(gathered(sim, comm)?.map(|(states, rho)| Measures::new(g, &states, &rho, m0)))
}

fn run(comm: Arc<Counted>) -> Result<()> {
    let o = options()?;
    let root = comm.rank() == 0;
    let scene = o.setup.scene()?;
    let g = scene.grid;
    let (nx, ny) = g.cells();
    let m0 = initial_column_mass(&g, &scene.states);
    let shared: Arc<dyn Communicator> = comm.clone();
    let (d, mut sim) = scene.distributed(shared, o.rows.clone())?;
    if root {
        println!(
            "Taylor bar: {nx}×{ny} cells on {} ranks (radial rows {:?}), {} thread(s) each, \
             to {:.0} us",
            d.size(),
            d.rows(),
            o.setup.threads.unwrap_or(1),
            o.end * 1e6
        );
    }
    comm.all_gather(&[]);
    let (_, comm0) = comm.totals();
    let start = Instant::now();
    let mut rest: Option<Taken> = None;
    let mut stops = OUTPUT_TIMES
        .iter()
        .copied()
        .filter(|&t| t < o.end)
        .peekable();
    loop {
        let u = solid_velocity(&sim, &*comm);
        if rest.is_none() && u.abs() < REST {
            let wall_s = start.elapsed().as_secs_f64();
            rest = Some((sim.time(), u, wall_s, measure(&sim, &*comm, &g, m0)?));
        }
        if sim.time() >= o.end {
            break;
        }
        let target = stops.peek().copied().unwrap_or(o.end);
        sim.advance(target)?;
        if sim.time() >= target {
            stops.next();
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let waited = comm.totals().1 - comm0;
    let waits = all_values(&*comm, [waited]);
    let wall_s = max_over_ranks(&*comm, elapsed);
    let u_end = solid_velocity(&sim, &*comm);
    let end = measure(&sim, &*comm, &g, m0)?;
    let (t_rest, u_rest, wall_rest, at_rest) = match rest {
        Some(taken) => taken,
        None => (sim.time(), u_end, wall_s, None),
    };
    let wall_rest = max_over_ranks(&*comm, wall_rest);
    let Some(end) = end else {
        return Ok(());
    };
    let waits: Vec<String> = waits.iter().map(|w| format!("{w:.1}")).collect();
    println!(
        "{wall_s:.1} s of stepping; each rank's time in communication (s), waiting for the \
         others included: {}",
        waits.join(", ")
    );
    println!(
        "at the end (t = {:.1} us): solid mean axial velocity {u_end:.2} m/s",
        sim.time() * 1e6
    );
    let m = match at_rest {
        Some(m) => {
            println!(
                "at rest at t = {:.1} us (solid mean axial velocity {u_rest:.2} m/s), the \
                 measures below",
                t_rest * 1e6
            );
            m
        }
        None => {
            println!("the rod is not at rest by the end: the measures below are the end's");
            end
        }
    };
    let run = Run::of(&sim, wall_s, t_rest, wall_rest);
    println!("summary: ranks={} {}", d.size(), summary(&g, &run, &m));
    Ok(())
}

fn main() {
    run_on_ranks(run);
}
