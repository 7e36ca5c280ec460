//! Cost of one full step of the 2D plane solver (both sweeps and the relaxations), in
//! cell-updates per second, on 1 and 2 threads.
//!
//! ```text
//! cargo bench --bench plane
//! ```
//!
//! Two scenes on 140×140 cells: the copper projectile on a plate (paper §6.2 layout,
//! solid–fluid model, plastic + pressure relaxation + residual reset, sliding with the
//! ghost fluid), timed after the impact has started; and a two-fluid gas explosion.

use criterion::{BatchSize, Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use nalgebra::SVector;
use solidfluid::model::{GhostFluid, Model, SolidFluid, TwoFluid, Wall};
use solidfluid::relax::{PressureRelaxation, Relaxation, impact_relaxations};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Splitting, TimeStepping,
};
use solidfluid::{Fluid, Solid, StiffenedGas, presets};

mod common;
use common::short;

const CELLS: usize = 140;

fn build<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
    model: M,
    riemann: R,
    relax: X,
    extent: [f64; 2],
    boundary: Boundary,
    threads: usize,
    prim: impl Fn(f64, f64) -> M::Prim,
) -> PlaneSimulation<f64, M, R, X> {
    let axis = Grid::new(extent[0], extent[1], CELLS).unwrap();
    let grid = Grid2::new(axis, axis);
    let mut states = Vec::with_capacity(grid.len());
    for j in 0..CELLS {
        for i in 0..CELLS {
            let (x, y) = grid.centre(i, j);
            states.push(model.state(&model.local(&prim(x, y)).unwrap()));
        }
    }
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries::all(boundary),
        splitting: Splitting::Alternating,
        threads: Some(threads),
        geometry: Geometry::Planar,
    };
    PlaneSimulation::new(model, riemann, relax, grid, settings, states).unwrap()
}

fn time_steps<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    mut sim: PlaneSimulation<f64, M, R, X>,
    warm_steps: usize,
) {
    for _ in 0..warm_steps {
        sim.step().unwrap();
    }
    g.bench_function(name, |b| {
        b.iter_batched_ref(|| sim.clone(), |s| s.step().unwrap(), BatchSize::LargeInput)
    });
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("plane_step_140x140");
    g.throughput(Throughput::Elements((CELLS * CELLS) as u64));
    short(&mut g, 10);
    g.sampling_mode(SamplingMode::Flat);
    let cu: Solid = presets::copper(600e6).unwrap();
    let air: Fluid = presets::air();
    let impact = SolidFluid::new(cu, air)
        .with_sliding(0.5, Some(GhostFluid::Swapped))
        .unwrap();
    let relax = impact_relaxations();
    let heavy = StiffenedGas::new(1.6, 0.0).unwrap();
    let gases = TwoFluid::new(heavy, *air.eos());
    for threads in [1, 2] {
        let sim = build(
            impact,
            Hllc,
            relax,
            [0.0, 0.7],
            Boundary::Transmissive,
            threads,
            |x, y| {
                let plate = (0.30..0.40).contains(&x) && (0.10..0.60).contains(&y);
                let projectile = (0.199..0.299).contains(&x) && (0.30..0.40).contains(&y);
                let (a, u) = match (plate, projectile) {
                    (true, _) => (1.0 - 1e-4, 0.0),
                    (_, true) => (1.0 - 1e-4, 800.0),
                    _ => (1e-4, 0.0),
                };
                SVector::from([a, 8900.0, 1.0, u, 0.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0])
            },
        );
        time_steps(&mut g, &format!("copper_impact/threads_{threads}"), sim, 10);
        let sim = build(
            gases,
            Hllc,
            PressureRelaxation::default(),
            [-1.0, 1.0],
            Boundary::Wall(Wall::Slip),
            threads,
            |x, y| {
                if x * x + y * y < 0.16 {
                    SVector::from([1.0 - 1e-6, 1.0, 0.125, 0.0, 0.0, 1.0, 1.0])
                } else {
                    SVector::from([1e-6, 1.0, 0.125, 0.0, 0.0, 0.1, 0.1])
                }
            },
        );
        time_steps(&mut g, &format!("gas_explosion/threads_{threads}"), sim, 20);
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
