//! The axisymmetric geometry of the 2D driver (`docs/axisymmetric.md`) against
//! independent truths: exact equilibria (a uniform state at rest or in axial motion, bit
//! for bit), a fine 1D radial solution of the cylindrical Sod problem computed here by an
//! independent scheme, linear elasticity for a radial wave in copper (an independent
//! staggered-grid solution of the cylindrical elastic wave equations), and the
//! conservation laws of a reduced Taylor bar (mass to round-off, the energy split).

mod common;

use common::{sf_prim, state_of, water_air};
use nalgebra::Vector4;
use solidfluid::model::{Euler, Model, SolidFluid, Wall};
use solidfluid::relax::{PlasticRelaxation, PlasticVariant, PressureRelaxation, Relaxation};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Splitting, TimeStepping,
};
use solidfluid::{Error, Fluid, Solid, StiffenedGas, presets};

const MUSCL: Reconstruction = Reconstruction::Muscl(Limiter::Minmod);
const AXIS: Boundary = Boundary::Wall(Wall::Slip);

/// An axisymmetric simulation (`x` axial, `y` radial) from a primitive function of the
/// cell centre `(x, r)`.
fn axisymmetric<M, X>(
    model: M,
    relax: X,
    grid: Grid2<f64>,
    boundaries: PlaneBoundaries,
    splitting: Splitting,
    prim: impl Fn(f64, f64) -> M::Prim,
) -> solidfluid::Result<PlaneSimulation<f64, M, Hllc, X>>
where
    M: Model<f64>,
    X: Relaxation<f64, M>,
{
    simulation_2d(
        model,
        relax,
        grid,
        boundaries,
        (splitting, Geometry::Axisymmetric),
        prim,
    )
}

/// A 2D simulation of either geometry from a primitive function of the cell centre.
fn simulation_2d<M, X>(
    model: M,
    relax: X,
    grid: Grid2<f64>,
    boundaries: PlaneBoundaries,
    (splitting, geometry): (Splitting, Geometry),
    prim: impl Fn(f64, f64) -> M::Prim,
) -> solidfluid::Result<PlaneSimulation<f64, M, Hllc, X>>
where
    M: Model<f64>,
    X: Relaxation<f64, M>,
{
    let (nx, ny) = grid.cells();
    let mut states = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (x, r) = grid.centre(i, j);
            states.push(state_of(&model, &prim(x, r)));
        }
    }
    let settings = PlaneSettings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries,
        splitting,
        threads: None,
        geometry,
    };
    PlaneSimulation::new(model, Hllc, relax, grid, settings, states)
}

fn air_euler() -> Euler<StiffenedGas> {
    let air: Fluid = presets::air();
    Euler::new(*air.eos())
}

fn grid(nx: usize, x: f64, ny: usize, r: f64) -> Grid2<f64> {
    Grid2::new(
        Grid::new(0.0, x, nx).unwrap(),
        Grid::new(0.0, r, ny).unwrap(),
    )
}

// ---------------------------------------------------------------------------------------
// (a) Exact equilibria.

const STEPS: usize = 20;

/// Runs `STEPS` steps from a uniform state, for both splittings, and asserts that every
/// cell is, bit for bit, what the same cell is in the planar run: the geometric sources
/// add exactly nothing (docs/axisymmetric.md (C3), (C4)). The planar run keeps the state
/// uniform; without relaxations it is the initial state exactly, with them it moves by
/// the relaxations' round-off (the pressure relaxation resets the phase energies from
/// the EOS, which is not a fixed point to the last bit), the same in every cell.
fn assert_uniform_stays<M, X>(model: M, relax: X, prim: M::Prim, exact: bool)
where
    M: Model<f64>,
    X: Relaxation<f64, M>,
{
    let start = state_of(&model, &prim);
    for splitting in [Splitting::Alternating, Splitting::Averaged] {
        // Periodic along the axis; the axis wall at r = 0, transmissive at r_max.
        let boundaries = PlaneBoundaries {
            x: [Boundary::Periodic; 2],
            y: [AXIS, Boundary::Transmissive],
        };
        let g = grid(6, 0.06, 8, 0.08);
        let run = |geometry| {
            let mut sim = simulation_2d(
                model.clone(),
                relax.clone(),
                g,
                boundaries,
                (splitting, geometry),
                |_, _| prim,
            )
            .unwrap();
            for _ in 0..STEPS {
                sim.step().unwrap();
            }
            sim.states().to_vec()
        };
        let (axi, plane) = (run(Geometry::Axisymmetric), run(Geometry::Planar));
        for (c, (a, p)) in axi.iter().zip(&plane).enumerate() {
            assert_eq!(a, p, "{splitting:?}: cell {c} differs from the planar run");
            assert_eq!(
                p, &plane[0],
                "{splitting:?}: planar cell {c} is not uniform"
            );
        }
        if exact {
            assert_eq!(plane[0], start, "{splitting:?}: the state changed");
        }
    }
}

#[test]
fn euler_at_rest_and_in_axial_motion_stays_exactly_uniform() {
    for u in [0.0, 120.0] {
        assert_uniform_stays(air_euler(), (), Vector4::new(1.2, u, 0.0, 1e5), true);
    }
}

#[test]
fn two_fluid_at_rest_and_in_axial_motion_stays_exactly_uniform() {
    let model = water_air();
    for u in [0.0, 35.0] {
        let w = nalgebra::SVector::from([0.3, 1000.0, 1.2, u, 0.0, 1e5, 1e5]);
        assert_uniform_stays(model, PressureRelaxation::default(), w, false);
    }
}

#[test]
fn solid_fluid_at_rest_and_in_axial_motion_stays_exactly_uniform() {
    let cu: Solid = presets::copper(490e6).unwrap();
    let model = SolidFluid::new(cu, presets::air());
    let relax = (
        PlasticRelaxation::new(PlasticVariant::Instantaneous).unwrap(),
        PressureRelaxation::default(),
    );
    for (alpha, u) in [
        (1.0 - 1e-4, 0.0),
        (0.5, 0.0),
        (1.0 - 1e-4, 227.0),
        (1e-4, 50.0),
    ] {
        let w = sf_prim(&model, alpha, 8900.0, 1.0, u, 0.0, 1e5);
        assert_uniform_stays(model, relax, w, false);
    }
}

#[test]
fn bad_axisymmetric_grids_and_axis_boundaries_are_rejected() {
    let model = air_euler();
    let rest = |_: f64, _: f64| Vector4::new(1.2, 0.0, 0.0, 1e5);
    let walls = PlaneBoundaries::all(AXIS);
    let negative = Grid2::new(
        Grid::new(0.0, 1.0, 4).unwrap(),
        Grid::new(-0.5, 1.0, 4).unwrap(),
    );
    let err = axisymmetric(model, (), negative, walls, Splitting::Alternating, rest);
    assert!(
        matches!(&err, Err(Error::InvalidParameter { parameter, value, .. })
            if parameter.contains("r_min") && value == "-0.5"),
        "{err:?}"
    );
    let open_axis = PlaneBoundaries {
        x: [AXIS, AXIS],
        y: [Boundary::Transmissive, AXIS],
    };
    let err = axisymmetric(
        model,
        (),
        grid(4, 1.0, 4, 1.0),
        open_axis,
        Splitting::Alternating,
        rest,
    );
    assert!(
        matches!(&err, Err(Error::InvalidParameter { parameter, .. }) if parameter == "boundary_y_min"),
        "{err:?}"
    );
    let periodic = PlaneBoundaries {
        x: [AXIS, AXIS],
        y: [Boundary::Periodic; 2],
    };
    let err = axisymmetric(
        model,
        (),
        grid(4, 1.0, 4, 1.0),
        periodic,
        Splitting::Alternating,
        rest,
    );
    assert!(
        matches!(&err, Err(Error::InvalidParameter { parameter, .. }) if parameter == "boundary_y"),
        "{err:?}"
    );
    // Off the axis (an annulus) any non-periodic radial boundary is allowed.
    let annulus = Grid2::new(
        Grid::new(0.0, 1.0, 4).unwrap(),
        Grid::new(0.5, 1.0, 4).unwrap(),
    );
    let open = PlaneBoundaries::all(Boundary::Transmissive);
    assert!(axisymmetric(model, (), annulus, open, Splitting::Alternating, rest).is_ok());
}

// ---------------------------------------------------------------------------------------
// (b) Cylindrical Sod problem against a fine 1D radial solution.

/// Cylindrical Sod: `(rho, p) = (1, 1)` for `r < 0.4`, `(0.125, 0.1)` outside, at rest,
/// ideal gas `gamma = 1.4`, on `r` in `[0, 1]`, to `t = 0.2` (the shock is then at
/// `r ~ 0.72`, inside the domain).
const SOD_R0: f64 = 0.4;
const SOD_T: f64 = 0.2;

fn sod(r: f64) -> (f64, f64) {
    if r < SOD_R0 { (1.0, 1.0) } else { (0.125, 0.1) }
}

/// The reference: the cylindrical Euler equations in the `r`-weighted form
/// `d_t(r U) + d_r(r F) = (0, p, 0, 0)` as a method of lines on `n` cells: face areas
/// `r_{j±1/2}`, minmod-limited primitive slopes, the library's HLLC flux for the
/// `Euler` model, and SSP-RK2 (Heun) in time, unsplit. It shares only the flux and the
/// EOS with the 2D driver (both tested against the exact Riemann solver in
/// `tests/convergence.rs`); the geometry (face areas instead of the Cartesian sweep plus
/// sources), the time integration (no Hancock predictor, no dimensional splitting) and
/// the grid (20-40 times finer) are its own. Returns the cell densities.
fn radial_reference(n: usize) -> Vec<f64> {
    let model = air_euler();
    let dr = 1.0 / n as f64;
    let centre = |j: usize| (j as f64 + 0.5) * dr;
    let mut u: Vec<Vector4<f64>> = (0..n)
        .map(|j| {
            let (rho, p) = sod(centre(j));
            state_of(&model, &Vector4::new(rho, 0.0, 0.0, p))
        })
        .collect();
    let rhs = |u: &[Vector4<f64>]| -> (Vec<Vector4<f64>>, f64) {
        let w: Vec<Vector4<f64>> = u.iter().map(|s| model.prim(s).unwrap()).collect();
        // Two ghosts each side: the axis mirror (u -> -u) and zero gradient.
        let ghost = |k: isize| -> Vector4<f64> {
            if k < 0 {
                let m = w[(-k - 1) as usize];
                Vector4::new(m[0], -m[1], m[2], m[3])
            } else {
                w[(k as usize).min(n - 1)]
            }
        };
        let slope = |k: isize| -> Vector4<f64> {
            let (a, b, c) = (ghost(k - 1), ghost(k), ghost(k + 1));
            Vector4::from_fn(|i, _| Limiter::Minmod.slope(b[i] - a[i], c[i] - b[i]))
        };
        let mut speed: f64 = 0.0;
        let flux: Vec<Vector4<f64>> = (0..=n as isize)
            .map(|f| {
                let wl = ghost(f - 1) + slope(f - 1) * 0.5;
                let wr = ghost(f) - slope(f) * 0.5;
                let (l, r) = (model.local(&wl).unwrap(), model.local(&wr).unwrap());
                for m in [model.mechanics(&l), model.mechanics(&r)] {
                    speed = speed.max(m.u.abs() + m.sound_speed);
                }
                Hllc.solve(&model, &l, &r).flux * (f as f64 * dr)
            })
            .collect();
        let du = (0..n)
            .map(|j| {
                let rj = centre(j);
                (flux[j] - flux[j + 1]) / (rj * dr) + Vector4::new(0.0, w[j][3] / rj, 0.0, 0.0)
            })
            .collect();
        (du, speed)
    };
    let mut t = 0.0;
    while t < SOD_T {
        let (k1, speed) = rhs(&u);
        let dt = (0.4 * dr / speed).min(SOD_T - t);
        let u1: Vec<_> = u.iter().zip(&k1).map(|(a, k)| a + k * dt).collect();
        let (k2, _) = rhs(&u1);
        u = u
            .iter()
            .zip(u1.iter().zip(&k2))
            .map(|(a, (b, k))| (a + b + k * dt) * 0.5)
            .collect();
        t += dt;
    }
    u.iter().map(|s| s[0]).collect()
}

/// L1 density error (`sum |rho_j - rho_ref| dr` over the coarse cells, the reference
/// averaged over each coarse cell) of the 2D driver on `n` radial cells.
fn sod_error(n: usize, reference: &[f64], geometry: Geometry) -> f64 {
    let boundaries = PlaneBoundaries {
        x: [Boundary::Periodic; 2],
        y: [AXIS, Boundary::Transmissive],
    };
    let mut sim = simulation_2d(
        air_euler(),
        (),
        grid(2, 2.0 / n as f64, n, 1.0),
        boundaries,
        (Splitting::Alternating, geometry),
        |_, r| {
            let (rho, p) = sod(r);
            Vector4::new(rho, 0.0, 0.0, p)
        },
    )
    .unwrap();
    sim.run_until(SOD_T).unwrap();
    let ratio = reference.len() / n;
    (0..n)
        .map(|j| {
            let fine = reference[j * ratio..(j + 1) * ratio].iter().sum::<f64>() / ratio as f64;
            let s = &sim.states()[2 * j];
            assert_eq!(s, &sim.states()[2 * j + 1], "not uniform along x");
            (s[0] - fine).abs() / n as f64
        })
        .sum()
}

/// Measured (this machine, and any other: the arithmetic is deterministic): the driver's
/// L1 density errors are 5.47e-3, 2.80e-3 and 1.49e-3 on 100, 200 and 400 radial cells
/// (observed orders 0.96 and 0.91, first order as expected with a shock and a contact);
/// the reference on 4000 cells differs from itself on 2000 cells by 2.5e-4, so its own
/// error is about 1.3e-4 (first order). Each bound is the measured error plus that
/// reference error. The same runs without the geometric sources (the planar solver)
/// are far off: the test would see a missing or wrong term.
#[test]
fn cylindrical_sod_converges_to_the_fine_radial_solution() {
    let reference = radial_reference(4000);
    let half = radial_reference(2000);
    let ref_err: f64 = (0..2000)
        .map(|j| ((reference[2 * j] + reference[2 * j + 1]) * 0.5 - half[j]).abs() / 2000.0)
        .sum();
    let errors: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|&n| sod_error(n, &reference, Geometry::Axisymmetric))
        .collect();
    let planar = sod_error(200, &reference, Geometry::Planar);
    println!(
        "reference 2000 vs 4000 cells: {ref_err:.3e}; L1 errors at 100, 200, 400 cells: \
         {errors:?}; planar at 200: {planar:.3e}"
    );
    assert!(ref_err < 2.6e-4, "reference not converged: {ref_err:e}");
    for (e, bound) in errors.iter().zip([5.6e-3, 2.95e-3, 1.62e-3]) {
        assert!(*e < bound, "L1 error {e:e} above {bound:e}");
    }
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 0.85, "observed order {order}");
    }
    assert!(
        planar > 10.0 * errors[1],
        "planar {planar:e} vs {:e}",
        errors[1]
    );
}

// ---------------------------------------------------------------------------------------
// (c) A radial elastic wave in copper against linear elasticity.

/// Initial radial velocity pulse `A exp(-((r - r0)/w)^2)`, no stress perturbation.
const PULSE: (f64, f64, f64) = (0.5, 8e-3, 1e-3);
const WAVE_R: f64 = 20e-3;
const WAVE_T: f64 = 1.5e-6;
/// The copper is pre-compressed to 1 GPa so that the pulse's stresses (±0.2 GPa) stay
/// compressive and the 1e-6 residual air stays a negligible compliance.
const WAVE_P: f64 = 1e9;

fn pulse(r: f64) -> f64 {
    let (a, r0, w) = PULSE;
    a * (-((r - r0) / w).powi(2)).exp()
}

/// Linear elasticity in plane-strain cylindrical symmetry, for the perturbation of a
/// hydrostatically pre-stressed medium (density `rho`, Lamé `lambda`, `mu`):
/// `rho v_t = d_r s_rr + (s_rr - s_tt)/r`, `s_rr,t = (lambda + 2 mu) d_r v + lambda v/r`,
/// `s_tt,t = lambda d_r v + (lambda + 2 mu) v/r`. Staggered leapfrog on `m` intervals of
/// `[0, 1.25 WAVE_R]` (velocities at the nodes `r_i = i h`, `v_0 = 0` on the axis; the
/// stresses at `r_{i+1/2}`, so nothing is evaluated at `r = 0`), second order, CFL 0.5.
/// Returns the node velocities at `WAVE_T` and `h`.
fn elastic_reference(rho: f64, lambda: f64, mu: f64, m: usize) -> (Vec<f64>, f64) {
    let h = 1.25 * WAVE_R / m as f64;
    let ml = lambda + 2.0 * mu;
    let steps = (WAVE_T / (0.5 * h / (ml / rho).sqrt())).ceil() as usize;
    let dt = WAVE_T / steps as f64;
    let mut v: Vec<f64> = (0..=m)
        .map(|i| if i == 0 { 0.0 } else { pulse(i as f64 * h) })
        .collect();
    let (mut srr, mut stt) = (vec![0.0; m], vec![0.0; m]);
    let stresses = |v: &[f64], srr: &mut [f64], stt: &mut [f64], dt: f64| {
        for i in 0..m {
            let (grad, hoop) = (
                (v[i + 1] - v[i]) / h,
                0.5 * (v[i + 1] + v[i]) / ((i as f64 + 0.5) * h),
            );
            srr[i] += dt * (ml * grad + lambda * hoop);
            stt[i] += dt * (lambda * grad + ml * hoop);
        }
    };
    // Stresses at t = dt/2, then alternate.
    stresses(&v, &mut srr, &mut stt, 0.5 * dt);
    for n in 0..steps {
        for i in 1..m {
            let r = i as f64 * h;
            let diff = 0.5 * (srr[i] - stt[i] + srr[i - 1] - stt[i - 1]);
            v[i] += dt / rho * ((srr[i] - srr[i - 1]) / h + diff / r);
        }
        if n + 1 < steps {
            stresses(&v, &mut srr, &mut stt, dt);
        }
    }
    (v, h)
}

/// Relative L1 error of the radial velocity of the 2D driver on `n` radial cells against
/// the reference (interpolated linearly to the cell centres).
fn wave_error(n: usize, reference: &(Vec<f64>, f64), geometry: Geometry) -> f64 {
    let cu: Solid = presets::copper(490e6).unwrap();
    let model = SolidFluid::new(cu.elastic(), presets::air());
    let boundaries = PlaneBoundaries {
        x: [Boundary::Periodic; 2],
        y: [AXIS, Boundary::Transmissive],
    };
    let mut sim = simulation_2d(
        model,
        PressureRelaxation::default(),
        grid(2, 2.0 * WAVE_R / n as f64, n, WAVE_R),
        boundaries,
        (Splitting::Alternating, geometry),
        |_, r| sf_prim(&model, 1.0 - 1e-6, 8900.0, 1000.0, 0.0, pulse(r), WAVE_P),
    )
    .unwrap();
    sim.run_until(WAVE_T).unwrap();
    let (v, h) = reference;
    let (mut num, mut den) = (0.0, 0.0);
    for (j, s) in sim.states().iter().step_by(2).enumerate() {
        let r = sim.grid().y.centre(j);
        let (k, f) = ((r / h).floor() as usize, (r / h).fract());
        let exact = v[k] * (1.0 - f) + v[k + 1] * f;
        num += (s[3] / (s[0] + s[1]) - exact).abs();
        den += exact.abs();
    }
    num / den
}

/// Measured: relative L1 errors of the radial velocity 0.134, 0.0790 and 0.0408 on 100,
/// 200 and 400 radial cells (pulse width 5, 10, 20 cells; 0.0209 and 0.0109 on 800 and
/// 1600), observed order 0.77, then 0.95 (0.97, 0.94 further on): first order, from the
/// minmod limiter at the pulse's extrema and the first-order cell terms of the sources.
/// The first pair is not yet asymptotic (a pulse 5 cells wide), so the order is asserted
/// from 200 to 400 and over the whole range 100 to 400 (0.86). The reference on 10000
/// intervals differs from itself on 5000 by 1.6e-5 (relative), far below. A 5 m/s pulse
/// (strain 1e-3) stops converging at 1.7e-2: nonlinearity, hence 0.5 m/s. The bounds are
/// the measured errors rounded up (0.14, 0.080, 0.041). The planar solver (no geometric
/// sources: a plane wave) is 66% off.
#[test]
fn radial_elastic_wave_in_copper_follows_linear_elasticity() {
    let cu: Solid = presets::copper(490e6).unwrap();
    let e = cu.elastic_properties(8900.0, WAVE_P).unwrap();
    let (k, mu) = (e.bulk_modulus, e.shear_modulus);
    // The model's longitudinal speed is the linear-elastic sqrt((K + 4/3 mu)/rho).
    let c_l = ((k + 4.0 / 3.0 * mu) / 8900.0).sqrt();
    assert!((e.longitudinal_speed - c_l).abs() < 1e-9 * c_l);
    let reference = elastic_reference(8900.0, k - 2.0 / 3.0 * mu, mu, 10000);
    let half = elastic_reference(8900.0, k - 2.0 / 3.0 * mu, mu, 5000);
    let ref_diff = (0..=5000)
        .map(|i| (reference.0[2 * i] - half.0[i]).abs())
        .sum::<f64>()
        / half.0.iter().map(|x| x.abs()).sum::<f64>();
    let errors: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|&n| wave_error(n, &reference, Geometry::Axisymmetric))
        .collect();
    let planar = wave_error(200, &reference, Geometry::Planar);
    println!(
        "c_l = {c_l:.1} m/s; reference 5000 vs 10000: {ref_diff:.3e}; relative L1 errors at \
         100, 200, 400 cells: {errors:?}; planar at 200: {planar:.3e}"
    );
    assert!(ref_diff < 2e-5, "reference not converged: {ref_diff:e}");
    for (e, bound) in errors.iter().zip([0.14, 0.080, 0.041]) {
        assert!(*e < bound, "relative L1 error {e} above {bound}");
    }
    let fine = (errors[1] / errors[2]).log2();
    let overall = (errors[0] / errors[2]).log2() / 2.0;
    assert!(
        fine > 0.9 && overall > 0.8,
        "observed orders {fine} (200 to 400), {overall} (100 to 400)"
    );
    assert!(planar > 5.0 * errors[1], "planar {planar} vs {}", errors[1]);
}

// ---------------------------------------------------------------------------------------
// (d) A reduced Taylor bar: conservation and the energy split.

/// The paper's Taylor bar (spec §8.3) on 175 × 75 cells (0.2 mm; the paper's 700 × 300
/// is four times finer each way), in a closed box so that nothing leaves: the rigid wall at
/// `x = 0` and slip walls on the other sides, the axis at `r = 0`. Sliding at solid–air
/// faces with the `sigma*_12 = 0` switch only (it conserves momentum and energy exactly;
/// the ghost fluid would not). Runs until the solid's mean axial velocity is below
/// 5 m/s in magnitude (the paper's "at rest").
///
/// Truths: each phase's mass and the total energy in `2 pi sum r dx dr` are conserved to
/// round-off (the face-flux form of the sources, docs/axisymmetric.md §6); the kinetic
/// energy that disappears is found as internal energy of the phases (the phase energies
/// are consistent with the total energy after the relaxations); the rod has stopped
/// (its kinetic energy, ringing included, is below 2% of the initial one) at a time
/// after one elastic transit `L / c_l` and before `2 L / U` (the rear end travels
/// `L - L1 < L`; decelerating uniformly it would stop after `2 (L - L1) / U`); its final
/// length is within 10% of the paper's 22 mm, and within 5% of the full-resolution
/// result, 22.69 mm at 700 × 300 (`docs/validation.md`: the grids from 140 × 60 to
/// 420 × 180 are 3.7% to 0.7% above it).
///
/// Measured: at rest at 71.8 us (2215 steps); mass and energy changes below 4e-14;
/// kinetic energy 239.03 J -> 0.37 J, of which the solid's internal energy gained
/// 235.41 J (98.5%: plastic work and heat) and the gas's 3.25 J (1.4%: air in the diffuse
/// cells at the rod's surface and in the voids that open in the foot, heated by the stiff
/// pressure relaxation; 4.8% on 70 × 30 cells, and 15% there with the hoop cobasis and
/// the phase energies' transport at the cell value, which grew a channel of hot gas along
/// the axis, `docs/axisymmetric.md` §6); L1 = 23.12 mm (5.1% above the paper's, 1.9%
/// above the full resolution's). About 35 s in release.
#[test]
fn reduced_taylor_bar_stops_conserving_mass_and_energy() {
    use solidfluid::geometry::{Shape, coverage};
    use solidfluid::relax::ResidualSolidReset;
    const U0: f64 = 227.0;
    const EPS: f64 = 1e-4;
    let (nx, ny) = (175, 75);
    let cu: Solid = presets::copper(presets::COPPER_YIELD_TAYLOR_BAR).unwrap();
    let model = SolidFluid::new(cu, presets::air())
        .with_sliding(0.5, None)
        .unwrap();
    let g = grid(nx, 35e-3, ny, 15e-3);
    let rod = Shape::rectangle([0.0, 32.4e-3], [0.0, 3.2e-3]).unwrap();
    let h = [g.x.dx(), g.y.dx()];
    let fraction = coverage(&rod, [0.0, 0.0], h, [nx, ny], 4).unwrap();
    let relax = (
        ResidualSolidReset { alpha_max: 0.01 },
        (
            PlasticRelaxation::new(PlasticVariant::Instantaneous).unwrap(),
            PressureRelaxation::default(),
        ),
    );
    let mut sim = axisymmetric(
        model,
        relax,
        g,
        PlaneBoundaries::all(AXIS),
        Splitting::Alternating,
        |x, r| {
            let f = fraction[(x / h[0]) as usize + nx * (r / h[1]) as usize];
            let a = f.clamp(EPS, 1.0 - EPS);
            let u = -U0 * 8900.0 * f / (8900.0 * a + 1.0 * (1.0 - a));
            sf_prim(&model, a, 8900.0, 1.0, u, 0.0, 1e5)
        },
    )
    .unwrap();
    // Over the body of revolution: the kinetic energy, the solid's kinetic energy and
    // mass, and its mean axial velocity.
    let kinetic = |sim: &PlaneSimulation<f64, SolidFluid, Hllc, _>| {
        let vol = 2.0 * std::f64::consts::PI * g.cell_area();
        let (mut k, mut ks, mut ms, mut ps) = (0.0, 0.0, 0.0, 0.0);
        for (c, s) in sim.states().iter().enumerate() {
            let dv = vol * g.y.centre(c / nx);
            let rho = s[0] + s[1];
            let e = 0.5 * (s[2] * s[2] + s[3] * s[3]) / rho * dv;
            k += e;
            ks += e * s[0] / rho;
            ms += s[0] * dv;
            ps += s[2] * s[0] / rho * dv;
        }
        (k, ks, ps / ms)
    };
    let start = sim.totals();
    let (k0, ks0, _) = kinetic(&sim);
    while kinetic(&sim).2.abs() >= 5.0 {
        assert!(sim.time() < 150e-6, "the rod has not stopped by 150 us");
        sim.advance(150e-6).unwrap();
    }
    let end = sim.totals();
    let (k1, ks1, u1) = kinetic(&sim);
    let rel = |k: usize| (end[k] - start[k]).abs() / start[k].abs();
    // Internal energy gained by each phase: the change of sum alpha_k rho_k e_k (each
    // phase's mass is conserved, and its initial specific energy is uniform).
    let (gain_s, gain_g) = (end[11] - start[11], end[12] - start[12]);
    // Final length: where the mixture density on the axis row falls through 2000.
    let rows = sim.profiles().unwrap();
    let rho: Vec<f64> = (0..nx).map(|i| rows[i].0.rho).collect();
    let i = rho.iter().rposition(|&r| r >= 2000.0).unwrap();
    let length = g.x.centre(i) + (rho[i] - 2000.0) / (rho[i] - rho[i + 1]) * g.x.dx();
    println!(
        "at rest (mean u_s = {u1:.2} m/s) at t = {:.1} us after {} steps; relative mass \
         changes {:.1e}, {:.1e}, energy {:.1e}; kinetic {k0:.2} -> {k1:.2} J (solid \
         {ks0:.2} -> {ks1:.2}); internal energy gained: solid {gain_s:.2} J, gas \
         {gain_g:.2} J; L1 = {:.2} mm",
        sim.time() * 1e6,
        sim.steps(),
        rel(0),
        rel(1),
        rel(4),
        length * 1e3
    );
    for k in [0, 1, 4] {
        assert!(
            rel(k) < 1e-12,
            "{}: relative change {:e}",
            SolidFluid::<f64>::STATE_NAMES[k],
            rel(k)
        );
    }
    let closure = (k0 - k1 - gain_s - gain_g).abs() / k0;
    assert!(closure < 1e-9, "energy split does not close: {closure:e}");
    assert!(
        ks1 < 0.02 * ks0,
        "solid kinetic energy {ks1} J of {ks0} J left"
    );
    let c_l = 4764.0;
    assert!(sim.time() > 32.4e-3 / c_l && sim.time() < 2.0 * 32.4e-3 / U0);
    assert!((length - 22e-3).abs() < 0.10 * 22e-3, "L1 = {length}");
    assert!((length - 22.69e-3).abs() < 0.05 * 22.69e-3, "L1 = {length}");
}
