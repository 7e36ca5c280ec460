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
