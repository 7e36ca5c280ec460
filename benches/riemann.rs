//! Cost of the Riemann solvers per face, for each model (reports read as faces/s).
//!
//! ```text
//! cargo bench --bench riemann
//! ```
//!
//! 4096 faces between neighbouring states of a pseudo-random sequence: Sod-like ideal-gas
//! states (Euler), water–air mixed cells (two-fluid model) and aluminium–air mixed cells
//! with a slightly strained, sheared cobasis (solid–fluid model, 13 variables). Each face
//! is solved with HLLC and HLL; the local states (EOS, sound speeds, stresses) are
//! computed beforehand, as the driver does once per cell and step.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::SVector;
use solidfluid::model::{Euler, Model, SolidFluid, TwoFluid};
use solidfluid::riemann::{Hll, Hllc, RiemannSolver};
use solidfluid::{Fluid, Solid, StiffenedGas, presets};
use std::hint::black_box;

mod common;
use common::{short, uniform};

/// Faces per iteration.
const N: usize = 4096;

/// The faces between consecutive states of `prims`, with HLLC and HLL.
fn faces<M: Model<f64>>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    model: &M,
    prims: &[M::Prim],
) where
    Hllc: RiemannSolver<f64, M>,
    Hll: RiemannSolver<f64, M>,
{
    let locals: Vec<M::Local> = prims.iter().map(|w| model.local(w).unwrap()).collect();
    solve(g, &format!("{name}/HLLC"), model, Hllc, &locals);
    solve(g, &format!("{name}/HLL"), model, Hll, &locals);
}

fn solve<M: Model<f64>, R: RiemannSolver<f64, M>>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    model: &M,
    solver: R,
    locals: &[M::Local],
) {
    g.bench_function(id, |b| {
        b.iter(|| {
            locals
                .windows(2)
                .map(|w| {
                    // The whole flux through `black_box`: summing only some components
                    // would let the compiler drop the rest of an inlined solver's work.
                    let f = black_box(solver.solve(model, black_box(&w[0]), black_box(&w[1])));
                    f.u + f.flux[0]
                })
                .sum::<f64>()
        })
    });
}

fn riemann(c: &mut Criterion) {
    let mut g = c.benchmark_group("riemann_face");
    g.throughput(Throughput::Elements(N as u64));
    short(&mut g, 20);
    let r = uniform;
    // One more state than faces.
    let states = 0..=N;

    let euler = Euler::new(StiffenedGas::ideal(1.4).unwrap());
    let prims: Vec<_> = states
        .clone()
        .map(|i| SVector::from([0.1 + r(i, 1), r(i, 2) - 0.5, 0.1 * r(i, 3), 0.1 + r(i, 4)]))
        .collect();
    faces(&mut g, "euler", &euler, &prims);

    let (water, air): (Fluid, Fluid) = (presets::water(), presets::air());
    let two = TwoFluid::new(*water.eos(), *air.eos());
    let prims: Vec<_> = states
        .clone()
        .map(|i| {
            let p = 1e5 + 1e9 * r(i, 5);
            let a = 1e-6 + (1.0 - 2e-6) * r(i, 6);
            SVector::from([a, 1000.0, 1.0 + 50.0 * r(i, 7), 10.0 * r(i, 8), 0.0, p, p])
        })
        .collect();
    faces(&mut g, "two_fluid", &two, &prims);

    let al: Solid = presets::aluminium_wilkins();
    let solid = SolidFluid::new(al, air);
    let prims: Vec<_> = states
        .map(|i| {
            let p = 1e5 + 5e9 * r(i, 9);
            let a = 1e-6 + (1.0 - 2e-6) * r(i, 10);
            let j = 1.0 + 0.005 * r(i, 11);
            let shear = 0.002 * (r(i, 12) - 0.5);
            SVector::from([
                a,
                2700.0 * j,
                1.2,
                100.0 * r(i, 13),
                10.0 * r(i, 14),
                p,
                p,
                j,
                shear,
                0.0,
                1.0,
                1.0,
            ])
        })
        .collect();
    faces(&mut g, "solid_fluid", &solid, &prims);
    g.finish();
}

criterion_group!(benches, riemann);
criterion_main!(benches);
