//! Cost of one time step of the 1D solver, in cell-updates per second.
//!
//! ```text
//! cargo bench --bench step
//! ```
//!
//! Four scenes at 2000 cells, each at first order and with MUSCL–Hancock (minmod), HLLC:
//! Sod's shock tube (Euler model, 4 variables, no relaxation), the water–air shock tube
//! (two-fluid model, 8 variables, pressure relaxation), an elastic copper Riemann problem
//! (solid–fluid model, 13 variables, pressure relaxation) and Wilkins' flying plate (the
//! paper's setup of `examples/wilkins.rs`: solid–fluid model with sliding and the ghost
//! fluid, residual-solid reset, instantaneous plastic relaxation, pressure relaxation).
//! Each is advanced until its waves are developed, then single steps are timed.

use criterion::measurement::WallTime;
use criterion::{
    BatchSize, BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main,
};
use nalgebra::SVector;
use solidfluid::model::{Euler, GhostFluid, Model, SolidFluid, TwoFluid};
use solidfluid::relax::{PressureRelaxation, Relaxation, impact_relaxations};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Grid, Limiter, Reconstruction, Settings, Simulation, TimeStepping,
};
use solidfluid::{Fluid, Solid, StiffenedGas, presets};

mod common;
use common::short;

const CELLS: usize = 2000;

/// The stored states of `model` for the primitive states `prim(x)` at the cell centres.
fn states<M: Model<f64>>(
    model: &M,
    grid: &Grid<f64>,
    prim: impl Fn(f64) -> M::Prim,
) -> Vec<M::State> {
    (0..CELLS)
        .map(|i| model.state(&model.local(&prim(grid.centre(i))).unwrap()))
        .collect()
}

/// Builds the simulation, advances it to `warm` (s), then times single steps.
fn time_step<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    (model, riemann, relax): (M, R, X),
    grid: Grid<f64>,
    reconstruction: Reconstruction,
    prim: impl Fn(f64) -> M::Prim,
    warm: f64,
) {
    let states = states(&model, &grid, prim);
    let settings = Settings {
        reconstruction,
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    };
    let mut sim = Simulation::new(model, riemann, relax, grid, settings, states).unwrap();
    sim.run_until(warm).unwrap();
    g.bench_function(name, |b| {
        b.iter_batched_ref(|| sim.clone(), |s| s.step().unwrap(), BatchSize::SmallInput)
    });
}

fn steps(c: &mut Criterion) {
    let unit = Grid::new(0.0, 1.0, CELLS).unwrap();
    let (water, air): (Fluid, Fluid) = (presets::water(), presets::air());
    let euler = Euler::new(StiffenedGas::ideal(1.4).unwrap());
    let two = TwoFluid::new(*water.eos(), *air.eos());
    let cu: Solid = presets::copper(600e6).unwrap();
    let copper = SolidFluid::new(cu.elastic(), air);
    let al: Solid = presets::aluminium_wilkins();
    let wilkins = SolidFluid::new(al, air)
        .with_sliding(0.5, Some(GhostFluid::Swapped))
        .unwrap();
    let plastic = impact_relaxations();
    let solid = |a: f64, rho: f64, u: f64, v: f64| {
        SVector::from([a, rho, 1.2, u, v, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0])
    };
    let eps = 1e-6;
    let mut g = c.benchmark_group("step_2000_cells");
    g.throughput(Throughput::Elements(CELLS as u64));
    short(&mut g, 20);
    for (name, rec) in [
        ("first_order", Reconstruction::FirstOrder),
        ("muscl_minmod", Reconstruction::Muscl(Limiter::Minmod)),
    ] {
        time_step(
            &mut g,
            &format!("euler_sod/{name}"),
            (euler, Hllc, ()),
            unit,
            rec,
            |x| {
                let (rho, p) = if x < 0.5 { (1.0, 1.0) } else { (0.125, 0.1) };
                SVector::from([rho, 0.0, 0.0, p])
            },
            0.1,
        );
        time_step(
            &mut g,
            &format!("water_air/{name}"),
            (two, Hllc, PressureRelaxation::default()),
            unit,
            rec,
            |x| {
                let (a, p) = if x < 0.7 {
                    (1.0 - eps, 1e9)
                } else {
                    (eps, 1e5)
                };
                SVector::from([a, 1000.0, 50.0, 0.0, 0.0, p, p])
            },
            100e-6,
        );
        time_step(
            &mut g,
            &format!("copper_elastic/{name}"),
            (copper, Hllc, PressureRelaxation::default()),
            unit,
            rec,
            |x| {
                let s = if x < 0.5 { 1.0 } else { -1.0 };
                solid(1.0 - eps, 8900.0, 10.0 * s, 5.0 * s)
            },
            20e-6,
        );
        time_step(
            &mut g,
            &format!("wilkins_plastic/{name}"),
            (wilkins, Hllc, plastic),
            Grid::new(0.0, 0.05, CELLS).unwrap(),
            rec,
            |x| match x {
                x if x < 0.005 => solid(eps, 2700.0, 0.0, 0.0),
                x if x < 0.01 => solid(1.0 - eps, 2700.0, 800.0, 0.0),
                _ => solid(1.0 - eps, 2700.0, 0.0, 0.0),
            },
            0.5e-6,
        );
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
