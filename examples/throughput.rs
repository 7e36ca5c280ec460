//! Cell-updates per second of the three scenes the speed targets are stated for
//! (docs/performance.md), and the program the profiles in that document were taken of.
//!
//! ```text
//! cargo run --release --example throughput -- water_air   # two-fluid tube, 4000 cells, to 240 us
//! cargo run --release --example throughput -- wilkins     # full solid–fluid model, 2000 cells, to 5 us
//! cargo run --release --example throughput -- plane [--threads N]  # copper impact, 140², 100 steps
//! ```
//!
//! Options: `--steps N` (a fixed number of steps instead: the default for `plane`, 100),
//! `--threads N` (2D only; default 1). The 1D scenes run to their end time from the
//! start (so the undisturbed share of the grid shrinks as in any run); the 2D scene runs
//! 10 steps untimed first. The run alone is timed with [`std::time::Instant`], and the
//! example prints `cells × steps / wall time` and a digest of the final states, so
//! that a change meant to leave results alone can be checked bit for bit.
//!
//! - `water_air`: the water–air shock tube (water at 1 GPa, air at 1e5 Pa, residual
//!   fractions 1e-6), [`TwoFluid`], MUSCL–Hancock with minmod, HLLC, stiff pressure
//!   relaxation, CFL 0.8.
//! - `wilkins`: Wilkins' flying plate (spec §8.1), [`SolidFluid`] with sliding, MUSCL,
//!   HLLC, residual reset, instantaneous plastic relaxation and pressure relaxation.
//! - `plane`: the copper projectile on a plate (spec §8.2 layout) on 140 × 140 cells,
//!   the same numerics in 2D, timed from step 10 (early in the impact: most of the air
//!   is still undisturbed; `examples/plate_impact.rs` reports the rate of a whole run).

use nalgebra::SVector;
use solidfluid::model::{GhostFluid, Model, SolidFluid, TwoFluid, Vector};
use solidfluid::relax::{ImpactRelaxations, PressureRelaxation, Relaxation, impact_relaxations};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Settings, Simulation, Splitting, TimeStepping,
};
use solidfluid::{Error, Fluid, Result, Solid, StiffenedGas, presets};
use std::time::Instant;

const MUSCL: Reconstruction = Reconstruction::Muscl(Limiter::Minmod);

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene = args.first().map(String::as_str).unwrap_or("water_air");
    let option = |name: &str| -> Result<Option<usize>> {
        match args.iter().position(|a| a == name) {
            None => Ok(None),
            Some(i) => {
                let v = args.get(i + 1).map(String::as_str).unwrap_or("");
                v.parse()
                    .map(Some)
                    .map_err(|_| Error::invalid_parameter(name, v, "must be a positive integer"))
            }
        }
    };
    let steps = option("--steps")?;
    let threads = option("--threads")?.unwrap_or(1);
    match scene {
        "water_air" => time_1d(water_air()?, Stop::new(steps, 240e-6), "water_air"),
        "wilkins" => time_1d(wilkins()?, Stop::new(steps, 5e-6), "wilkins"),
        "plane" => time_plane(plane(threads)?, steps.unwrap_or(100), threads),
        other => Err(Error::invalid_parameter(
            "scene",
            other,
            "must be water_air, wilkins or plane",
        )),
    }
}

/// Where a 1D run stops: after a number of steps, or at an end time (s).
#[derive(Debug, Clone, Copy)]
enum Stop {
    Steps(usize),
    Time(f64),
}

impl Stop {
    fn new(steps: Option<usize>, end: f64) -> Self {
        steps.map_or(Stop::Time(end), Stop::Steps)
    }
}

fn time_1d<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
    mut sim: Simulation<f64, M, R, X>,
    stop: Stop,
    name: &str,
) -> Result<()> {
    let cells = sim.states().len();
    let start = Instant::now();
    match stop {
        Stop::Steps(n) => {
            for _ in 0..n {
                sim.step()?;
            }
        }
        Stop::Time(end) => sim.run_until(end)?,
    }
    let seconds = start.elapsed().as_secs_f64();
    println!("{name}: t = {:.3e} s", sim.time());
    report(name, cells, sim.steps(), seconds);
    print_checksum::<M>(sim.states());
    Ok(())
}

fn time_plane<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
    mut sim: PlaneSimulation<f64, M, R, X>,
    steps: usize,
    threads: usize,
) -> Result<()> {
    let cells = sim.states().len();
    let warm = 10.min(steps);
    for _ in 0..warm {
        sim.step()?;
    }
    let start = Instant::now();
    for _ in warm..steps {
        sim.step()?;
    }
    let name = format!(
        "plane ({threads} thread{})",
        if threads == 1 { "" } else { "s" }
    );
    report(&name, cells, steps - warm, start.elapsed().as_secs_f64());
    print_checksum::<M>(sim.states());
    Ok(())
}

/// A digest of the bits of every stored component (FNV-1a), so that a change meant to
/// leave results unchanged can be checked bit for bit.
fn print_checksum<M: Model<f64>>(states: &[M::State]) {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for s in states {
        for k in 0..<M::State as Vector<f64>>::LEN {
            hash = (hash ^ s[k].to_bits()).wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("checksum of the final states: {hash:016x}");
}

fn report(name: &str, cells: usize, steps: usize, seconds: f64) {
    let updates = (cells * steps) as f64;
    println!(
        "{name}: {cells} cells x {steps} steps in {seconds:.3} s = {:.3} M cell-updates/s",
        updates / seconds / 1e6
    );
}

fn states_of<M: Model<f64>>(
    model: &M,
    grid: &Grid<f64>,
    prim: impl Fn(f64) -> M::Prim,
) -> Result<Vec<M::State>> {
    (0..grid.cells())
        .map(|i| Ok(model.state(&model.local(&prim(grid.centre(i)))?)))
        .collect()
}

fn water_air() -> Result<Simulation<f64, TwoFluid<StiffenedGas>, Hllc, PressureRelaxation>> {
    let (water, air): (Fluid, Fluid) = (presets::water(), presets::air());
    let model = TwoFluid::new(*water.eos(), *air.eos());
    let grid = Grid::new(0.0, 1.0, 4000)?;
    let states = states_of(&model, &grid, |x| {
        let (a, p) = if x < 0.7 {
            (1.0 - 1e-6, 1e9)
        } else {
            (1e-6, 1e5)
        };
        SVector::from([a, 1000.0, 50.0, 0.0, 0.0, p, p])
    })?;
    let settings = Settings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    };
    Simulation::new(
        model,
        Hllc,
        PressureRelaxation::default(),
        grid,
        settings,
        states,
    )
}

type SolidRelax = ImpactRelaxations<f64>;

fn wilkins() -> Result<Simulation<f64, SolidFluid, Hllc, SolidRelax>> {
    let al: Solid = presets::aluminium_wilkins();
    let model = SolidFluid::new(al, presets::air()).with_sliding(0.5, Some(GhostFluid::Swapped))?;
    let grid = Grid::new(0.0, 0.05, 2000)?;
    let eps = 1e-6;
    let states = states_of(&model, &grid, |x| {
        let (a, u, rg) = if x < 0.005 {
            (eps, 0.0, 1.2)
        } else if x < 0.01 {
            (1.0 - eps, 800.0, 1.2)
        } else {
            (1.0 - eps, 0.0, 1.2)
        };
        SVector::from([a, 2700.0, rg, u, 0.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0])
    })?;
    let settings = Settings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    };
    Simulation::new(model, Hllc, impact_relaxations(), grid, settings, states)
}

fn plane(threads: usize) -> Result<PlaneSimulation<f64, SolidFluid, Hllc, SolidRelax>> {
    const CELLS: usize = 140;
    let cu: Solid = presets::copper(600e6)?;
    let model = SolidFluid::new(cu, presets::air()).with_sliding(0.5, Some(GhostFluid::Swapped))?;
    let axis = Grid::new(0.0, 0.7, CELLS)?;
    let grid = Grid2::new(axis, axis);
    let mut states = Vec::with_capacity(grid.len());
    for j in 0..CELLS {
        for i in 0..CELLS {
            let (x, y) = grid.centre(i, j);
            let plate = (0.30..0.40).contains(&x) && (0.10..0.60).contains(&y);
            let projectile = (0.199..0.299).contains(&x) && (0.30..0.40).contains(&y);
            let (a, u) = match (plate, projectile) {
                (true, _) => (1.0 - 1e-4, 0.0),
                (_, true) => (1.0 - 1e-4, 800.0),
                _ => (1e-4, 0.0),
            };
            let w = SVector::from([a, 8900.0, 1.0, u, 0.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0]);
            states.push(model.state(&model.local(&w)?));
        }
    }
    let settings = PlaneSettings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: PlaneBoundaries::all(Boundary::Transmissive),
        splitting: Splitting::Alternating,
        threads: Some(threads),
        geometry: Geometry::Planar,
    };
    PlaneSimulation::new(model, Hllc, impact_relaxations(), grid, settings, states)
}
