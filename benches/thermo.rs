//! Cost of the thermodynamic kernels, per call (reports read as elements/s = calls/s).
//!
//! ```text
//! cargo bench --bench thermo
//! ```

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Matrix3;
use solidfluid::mixture::{Phase, equilibrate, equilibrate_two_stiffened_gases, mixture_pressure};
use solidfluid::model::{Model, Vector};
use solidfluid::relax::Relaxation;
use solidfluid::tensor::finger_tensor;
use solidfluid::{Fluid, HydroEos, ShearEnergy, Solid, StiffenedGas, presets};
use std::hint::black_box;

mod common;
use common::{short, uniform};

const N: usize = 4096;

/// A two-phase mixed cell and its phase pressures before relaxation.
type MixedCell = ([Phase<f64, StiffenedGas>; 2], [f64; 2]);

fn eos(c: &mut Criterion) {
    let water: Fluid = presets::water();
    let w = *water.eos();
    let states: Vec<(f64, f64)> = (0..N)
        .map(|i| (900.0 + 200.0 * uniform(i, 1), 1e5 + 1e9 * uniform(i, 2)))
        .collect();
    let mut g = c.benchmark_group("stiffened_gas");
    g.throughput(Throughput::Elements(N as u64));
    short(&mut g, 20);
    g.bench_function("pressure", |b| {
        b.iter(|| {
            states
                .iter()
                .map(|&(r, e)| w.pressure(black_box(r), black_box(e * 1e-3)))
                .sum::<f64>()
        })
    });
    g.bench_function("sound_speed", |b| {
        b.iter(|| {
            states
                .iter()
                .map(|&(r, p)| w.sound_speed(black_box(r), black_box(p)))
                .sum::<f64>()
        })
    });
    g.bench_function("try_sound_speed (checked)", |b| {
        b.iter(|| {
            states
                .iter()
                .map(|&(r, p)| w.try_sound_speed(black_box(r), black_box(p)).unwrap_or(0.0))
                .sum::<f64>()
        })
    });
    g.finish();
}

fn shear(c: &mut Criterion) {
    let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
    let law = *cu.shear();
    let gs: Vec<Matrix3<f64>> = (0..N)
        .map(|i| {
            let e = Matrix3::new(
                1.0 + 0.02 * uniform(i, 3),
                0.01 * uniform(i, 4),
                0.0,
                0.01 * uniform(i, 5),
                1.0 - 0.02 * uniform(i, 6),
                0.0,
                0.0,
                0.0,
                1.0,
            );
            finger_tensor(&e)
        })
        .collect();
    let mut g = c.benchmark_group("quadratic_shear");
    g.throughput(Throughput::Elements(N as u64));
    short(&mut g, 20);
    g.bench_function("energy_and_stress", |b| {
        b.iter(|| {
            gs.iter()
                .map(|m| black_box(law.energy_and_stress(8900.0, black_box(m))).1[(0, 1)])
                .sum::<f64>()
        })
    });
    g.finish();
}

/// Mixed cells as they come out of a hyperbolic step: water–air with pressure ratios up
/// to 1e3, and aluminium–air with the solid in compression or tension.
fn relaxation(c: &mut Criterion) {
    let water: Fluid = presets::water();
    let air: Fluid = presets::air();
    let al: Solid = presets::aluminium_wilkins();
    let cells = |solid: StiffenedGas, rho_s: f64, p_lo: f64, p_hi: f64| -> Vec<MixedCell> {
        (0..N)
            .map(|i| {
                let a = 1e-6 + (1.0 - 2e-6) * uniform(i, 7);
                (
                    [
                        Phase {
                            eos: solid,
                            alpha: a,
                            density: rho_s,
                        },
                        Phase {
                            eos: *air.eos(),
                            alpha: 1.0 - a,
                            density: 1.2,
                        },
                    ],
                    [
                        p_lo + (p_hi - p_lo) * uniform(i, 8),
                        1e5 * (1.0 + 10.0 * uniform(i, 9)),
                    ],
                )
            })
            .collect()
    };
    // Random stiffened gases as in the property tests: pressures over eight decades above
    // each phase's floor, residual volume fractions down to 1e-8.
    let extreme: Vec<MixedCell> = (0..N)
        .map(|i| {
            let phase = |salt: u64| {
                let g = 1.05 + 3.95 * uniform(i, salt);
                let pinf = if uniform(i, salt + 1) < 0.5 {
                    0.0
                } else {
                    1e5 + 5e10 * uniform(i, salt + 2)
                };
                let eos = StiffenedGas::new(g, pinf).unwrap();
                let p = 10f64.powf(3.0 + 8.0 * uniform(i, salt + 3)) - pinf;
                (eos, 10f64.powf(-1.0 + 5.0 * uniform(i, salt + 4)), p)
            };
            let (a, b) = (phase(10), phase(20));
            let f = 10f64.powf(-8.0 + 7.7 * uniform(i, 30));
            (
                [
                    Phase {
                        eos: a.0,
                        alpha: 1.0 - f,
                        density: a.1,
                    },
                    Phase {
                        eos: b.0,
                        alpha: f,
                        density: b.1,
                    },
                ],
                [a.2, b.2],
            )
        })
        .collect();
    for (name, set) in [
        ("water-air", cells(*water.eos(), 1000.0, 1e5, 1e8)),
        ("aluminium-air", cells(*al.eos(), 2700.0, -1e9, 6e9)),
        ("extreme", extreme),
    ] {
        let mut g = c.benchmark_group(format!("pressure_equilibrium/{name}"));
        g.throughput(Throughput::Elements(N as u64));
        short(&mut g, 20);
        g.bench_function("closed form (2 stiffened gases)", |b| {
            b.iter(|| {
                set.iter()
                    .map(|(ph, p)| {
                        black_box(equilibrate_two_stiffened_gases(black_box(ph), p))
                            .map_or(0.0, |e| e.pressure)
                    })
                    .sum::<f64>()
            })
        });
        g.bench_function("safeguarded Newton", |b| {
            b.iter(|| {
                set.iter()
                    .map(|(ph, p)| {
                        black_box(equilibrate(black_box(ph), p)).map_or(0.0, |e| e.pressure)
                    })
                    .sum::<f64>()
            })
        });
        g.bench_function("mixture EOS (57)", |b| {
            b.iter(|| {
                set.iter()
                    .map(|(ph, _)| mixture_pressure(black_box(ph), 2.5e9))
                    .sum::<f64>()
            })
        });
        g.finish();
        let its: usize = set
            .iter()
            .map(|(ph, p)| equilibrate(ph, p).unwrap().iterations)
            .sum();
        let max = set
            .iter()
            .map(|(ph, p)| equilibrate(ph, p).unwrap().iterations)
            .max()
            .unwrap_or(0);
        println!(
            "{name}: Newton iterations mean {:.2}, max {max}",
            its as f64 / N as f64
        );
    }
}

/// Plastic relaxation per cell for each variant, on aluminium states 1% beyond yield in
/// uniaxial strain, and the closed-form 2×2 SVD against nalgebra's general SVD.
fn plasticity(c: &mut Criterion) {
    use nalgebra::SVector;
    use solidfluid::model::SolidFluid;
    use solidfluid::relax::{PlasticRelaxation, PlasticVariant, Svd2};
    let al: Solid = presets::aluminium_wilkins();
    let air: Fluid = presets::air();
    let model = SolidFluid::new(al, air);
    let states: Vec<_> = (0..N)
        .map(|i| {
            let j = 1.0 + 0.0075 * (1.0 + 0.5 * uniform(i, 11));
            let (c, s) = ((0.3 * uniform(i, 12)).cos(), (0.3 * uniform(i, 12)).sin());
            // A rotated uniaxial compression: E = R diag(j, 1) R^T in the 2x2 block.
            let (a1, a2, b1, b2) = (
                c * c * j + s * s,
                c * s * (j - 1.0),
                c * s * (j - 1.0),
                s * s * j + c * c,
            );
            let w = SVector::from([
                1.0 - 1e-6,
                2700.0 * j,
                1.2,
                0.0,
                0.0,
                1e9,
                1e9,
                a1,
                a2,
                b1,
                b2,
                1.0,
            ]);
            model.state(&model.local(&w).unwrap())
        })
        .collect();
    let mut g = c.benchmark_group("plastic_relaxation");
    g.throughput(Throughput::Elements(N as u64));
    short(&mut g, 20);
    for (name, variant) in [
        ("instantaneous", PlasticVariant::Instantaneous),
        (
            "small_strain tau0=1e-9",
            PlasticVariant::SmallStrain { tau0: 1e-9 },
        ),
        (
            "ode n=1 tau0=1e-9",
            PlasticVariant::Ode {
                tau0: 1e-9,
                exponent: 1.0,
            },
        ),
    ] {
        let op = PlasticRelaxation::new(variant).unwrap();
        g.bench_function(name, |b| b.iter(|| relax_all(&model, &op, &states, 3e-9)));
    }
    let blocks: Vec<nalgebra::Matrix2<f64>> = states
        .iter()
        .map(|s| nalgebra::Matrix2::new(s[6], s[8], s[7], s[9]))
        .collect();
    g.bench_function("svd 2x2 closed form", |b| {
        b.iter(|| {
            blocks
                .iter()
                .map(|m| {
                    let m = black_box(m);
                    black_box(Svd2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]))
                        .values
                        .0
                })
                .sum::<f64>()
        })
    });
    g.bench_function("svd 2x2 nalgebra (general)", |b| {
        b.iter(|| {
            blocks
                .iter()
                .map(|m| black_box(black_box(*m).svd(true, true)).singular_values[0])
                .sum::<f64>()
        })
    });
    g.finish();
}

/// Applies `op` over `dt` to a copy of each state; returns the sum of the relaxed states'
/// components (zero for a failed cell), so that nothing is optimised away.
fn relax_all<M: Model<f64>, X: Relaxation<f64, M>>(
    model: &M,
    op: &X,
    states: &[M::State],
    dt: f64,
) -> f64 {
    states
        .iter()
        .map(|s| {
            let mut s = *s;
            op.relax(model, &mut s, black_box(dt))
                .map_or(0.0, |_| (0..M::State::LEN).map(|k| s[k]).sum::<f64>())
        })
        .sum()
}

/// The whole pressure relaxation operator per mixed cell (equilibrium (56), mixture EOS
/// (57), reset of the phase energies), on cells whose phase pressures differ as after a
/// hyperbolic step: water–air (two-fluid model) and aluminium–air (solid–fluid model,
/// solid from -1 GPa to 6 GPa, slightly strained).
fn pressure_relaxation(c: &mut Criterion) {
    use nalgebra::SVector;
    use solidfluid::model::{SolidFluid, TwoFluid};
    use solidfluid::relax::PressureRelaxation;
    let (water, air, al): (Fluid, Fluid, Solid) = (
        presets::water(),
        presets::air(),
        presets::aluminium_wilkins(),
    );
    let two = TwoFluid::new(*water.eos(), *air.eos());
    let solid = SolidFluid::new(al, air);
    let alpha = |i| 1e-6 + (1.0 - 2e-6) * uniform(i, 40);
    let p_air = |i| 1e5 * (1.0 + 10.0 * uniform(i, 41));
    let two_states: Vec<_> = (0..N)
        .map(|i| {
            let (rho, p) = (1.2 + 50.0 * uniform(i, 42), 1e5 + 1e8 * uniform(i, 43));
            let w = SVector::from([alpha(i), 1000.0, rho, 0.0, 0.0, p, p_air(i)]);
            two.state(&two.local(&w).unwrap())
        })
        .collect();
    let solid_states: Vec<_> = (0..N)
        .map(|i| {
            let (j, p) = (1.0 + 0.005 * uniform(i, 44), -1e9 + 7e9 * uniform(i, 45));
            let w = SVector::from([
                alpha(i),
                2700.0 * j,
                1.2,
                0.0,
                0.0,
                p,
                p_air(i),
                j,
                0.0,
                0.0,
                1.0,
                1.0,
            ]);
            solid.state(&solid.local(&w).unwrap())
        })
        .collect();
    let op = PressureRelaxation::default();
    let mut g = c.benchmark_group("pressure_relaxation");
    g.throughput(Throughput::Elements(N as u64));
    short(&mut g, 20);
    g.bench_function("two_fluid water-air", |b| {
        b.iter(|| relax_all(&two, &op, &two_states, 1e-9))
    });
    g.bench_function("solid_fluid aluminium-air", |b| {
        b.iter(|| relax_all(&solid, &op, &solid_states, 1e-9))
    });
    g.finish();
}

criterion_group!(
    benches,
    eos,
    shear,
    relaxation,
    pressure_relaxation,
    plasticity
);
criterion_main!(benches);
