//! The 2D plane driver (model spec §7.4) against independent truths: the 1D solver it is
//! built from (a 1D problem run in 2D, along `x` and along `y`), exact symmetries,
//! conservation laws, thread-count independence and the sliding contact.

mod common;

use common::{copper_impact_model, copper_impact_prim, sf_prim, state_of, water_air};
use nalgebra::SVector;
use solidfluid::model::{GhostFluid, Model, SolidFluid, Vector};
use solidfluid::relax::{
    PlasticRelaxation, PlasticVariant, PressureRelaxation, Relaxation, ResidualSolidReset,
};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Settings, Simulation, Splitting, TimeStepping,
};
use solidfluid::{Solid, presets};

const MUSCL: Reconstruction = Reconstruction::Muscl(Limiter::Minmod);

/// A plane simulation from a primitive function of the cell centre.
#[allow(clippy::too_many_arguments)]
fn plane<M, R, X>(
    model: M,
    riemann: R,
    relax: X,
    grid: Grid2<f64>,
    boundaries: PlaneBoundaries,
    splitting: Splitting,
    threads: Option<usize>,
    prim: impl Fn(f64, f64) -> M::Prim,
) -> PlaneSimulation<f64, M, R, X>
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let (nx, ny) = grid.cells();
    let mut states = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = grid.centre(i, j);
            states.push(state_of(&model, &prim(x, y)));
        }
    }
    let settings = PlaneSettings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries,
        splitting,
        threads,
        geometry: Geometry::Planar,
    };
    PlaneSimulation::new(model, riemann, relax, grid, settings, states).unwrap()
}

/// Largest difference between two states, each component relative to `scale[k]`.
fn max_rel_diff<S: Vector<f64>>(a: &S, b: &S, scale: &S) -> f64 {
    (0..S::LEN)
        .map(|k| (a[k] - b[k]).abs() / scale[k])
        .fold(0.0, f64::max)
}

/// The scale of each stored component over a set of states, for round-off: its largest
/// magnitude, shared within a group of like quantities (the two momenta; the cobasis
/// components), so that a component that is zero up to round-off (`rho v` in a 1D run)
/// is measured against its group.
fn scale_of<M: Model<f64>>(states: &[M::State]) -> M::State {
    let groups: [&[&str]; 2] = [&["rho_u", "rho_v"], &["A1", "A2", "B1", "B2", "C3"]];
    let group = |k: usize| groups.iter().position(|g| g.contains(&M::STATE_NAMES[k]));
    let mut s = M::State::zeros();
    for st in states {
        for k in 0..M::State::LEN {
            s[k] = s[k].max(st[k].abs());
        }
    }
    let mut shared = s;
    for k in 0..M::State::LEN {
        for l in 0..M::State::LEN {
            if group(k).is_some() && group(k) == group(l) {
                shared[k] = shared[k].max(s[l]);
            }
        }
        if shared[k] == 0.0 {
            shared[k] = 1.0;
        }
    }
    shared
}

/// Round-off bound for a few hundred steps: states agree to this many relative units.
const ROUND_OFF: f64 = 1e-11;

/// Runs a 1D problem in 2D along `x` (rows) and along `y` (columns) and checks that every
/// row (column) reproduces the 1D run. `prim1d(x, normal velocity)`; the transverse size
/// is 3 cells of the same width with periodic boundaries.
fn check_1d_in_2d<M, X>(
    model: M,
    relax: X,
    grid: Grid<f64>,
    t_end: f64,
    prim1d: impl Fn(f64) -> M::Prim + Copy,
    to_y: impl Fn(&M::Prim) -> M::Prim + Copy,
    bound: f64,
) where
    M: Model<f64>,
    X: Relaxation<f64, M>,
{
    let n = grid.cells();
    let states = (0..n)
        .map(|i| state_of(&model, &prim1d(grid.centre(i))))
        .collect();
    let settings = Settings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    };
    let mut one =
        Simulation::new(model.clone(), Hllc, relax.clone(), grid, settings, states).unwrap();
    one.run_until(t_end).unwrap();
    let reference = one.states().to_vec();
    let scale = scale_of::<M>(&reference);
    let side = Grid::new(0.0, 3.0 * grid.dx(), 3).unwrap();
    let across = [Boundary::Periodic; 2];
    let along = [Boundary::Transmissive; 2];

    // Along x.
    let mut sx = plane(
        model.clone(),
        Hllc,
        relax.clone(),
        Grid2::new(grid, side),
        PlaneBoundaries {
            x: along,
            y: across,
        },
        Splitting::Alternating,
        None,
        |x, _| prim1d(x),
    );
    sx.run_until(t_end).unwrap();
    assert_eq!(sx.steps(), one.steps());
    let mut worst_x = 0.0_f64;
    for j in 0..3 {
        for (i, r) in reference.iter().enumerate() {
            let s = sx.states()[sx.grid().index(i, j)];
            worst_x = worst_x.max(max_rel_diff(&s, r, &scale));
        }
    }
    // Along y: the states of the 1D run seen with the axes exchanged.
    let mut sy = plane(
        model.clone(),
        Hllc,
        relax,
        Grid2::new(side, grid),
        PlaneBoundaries {
            x: across,
            y: along,
        },
        Splitting::Alternating,
        None,
        |_, y| to_y(&prim1d(y)),
    );
    sy.run_until(t_end).unwrap();
    assert_eq!(sy.steps(), one.steps());
    let mut worst_y = 0.0_f64;
    for (j, r) in reference.iter().enumerate() {
        for i in 0..3 {
            let s = model.swap_axes(&sy.states()[sy.grid().index(i, j)]);
            worst_y = worst_y.max(max_rel_diff(&s, r, &scale));
        }
    }
    println!(
        "1D in 2D after {} steps: max relative difference {worst_x:.2e} (x), {worst_y:.2e} (y)",
        one.steps()
    );
    assert!(worst_x <= bound, "along x: {worst_x:e}");
    assert!(worst_y <= bound, "along y: {worst_y:e}");
}

#[test]
fn water_air_tube_along_x_and_y_reproduces_the_1d_solver() {
    let model = water_air();
    let eps = 1e-6;
    let prim = move |x: f64| {
        if x < 0.7 {
            SVector::from([1.0 - eps, 1000.0, 50.0, 0.0, 0.0, 1e9, 1e9])
        } else {
            SVector::from([eps, 1000.0, 50.0, 0.0, 0.0, 1e5, 1e5])
        }
    };
    let to_y = |w: &SVector<f64, 7>| {
        let mut w = *w;
        w.swap_rows(3, 4);
        w
    };
    check_1d_in_2d(
        model,
        PressureRelaxation::default(),
        Grid::new(0.0, 1.0, 200).unwrap(),
        240e-6,
        prim,
        to_y,
        // The fluids are solved bit for bit as in 1D (docs/plane.md §5.2).
        0.0,
    );
}

type WilkinsRelax = (
    ResidualSolidReset<f64>,
    (PlasticRelaxation<f64>, PressureRelaxation),
);

fn wilkins_relax() -> WilkinsRelax {
    (
        ResidualSolidReset { alpha_max: 0.01 },
        (
            PlasticRelaxation::new(PlasticVariant::Instantaneous).unwrap(),
            PressureRelaxation::default(),
        ),
    )
}

fn sliding(model: SolidFluid) -> SolidFluid {
    model.with_sliding(0.5, Some(GhostFluid::Swapped)).unwrap()
}

#[test]
fn wilkins_plate_along_x_and_y_reproduces_the_1d_solver() {
    let al: Solid = presets::aluminium_wilkins();
    let model = sliding(SolidFluid::new(al, presets::air()));
    let eps = 1e-6;
    let prim = move |x: f64| {
        let (alpha_s, u) = match x {
            x if x < 0.005 => (eps, 0.0),
            x if x < 0.01 => (1.0 - eps, 800.0),
            _ => (1.0 - eps, 0.0),
        };
        SVector::from([
            alpha_s, 2700.0, 1.2, u, 0.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0,
        ])
    };
    // Primitive order: alpha_s, rho_s, rho_g, u, v, p_s, p_g, A1, A2, B1, B2, C3.
    let to_y = |w: &SVector<f64, 12>| {
        let mut w = *w;
        w.swap_rows(3, 4);
        w.swap_rows(7, 10);
        w.swap_rows(8, 9);
        w
    };
    check_1d_in_2d(
        model,
        wilkins_relax(),
        Grid::new(0.0, 0.02, 400).unwrap(),
        1e-6,
        prim,
        to_y,
        // The solid relaxations act on the axis-swapped states in alternate steps:
        // round-off.
        ROUND_OFF,
    );
}

/// A copper square at 800 m/s hitting a copper plate in air (the paper's §6.2 layout,
/// shrunk): `cells` × `cells` on the unit-scaled domain `[0, 0.7]^2`.
type Impact = PlaneSimulation<f64, SolidFluid, Hllc, WilkinsRelax>;

fn impact(cells: usize, threads: Option<usize>, ghost_fluid: bool) -> Impact {
    let model = copper_impact_model(ghost_fluid);
    let axis = Grid::new(0.0, 0.7, cells).unwrap();
    plane(
        model,
        Hllc,
        wilkins_relax(),
        Grid2::new(axis, axis),
        PlaneBoundaries::all(Boundary::Transmissive),
        Splitting::Alternating,
        threads,
        move |x, y| copper_impact_prim(&model, x, y, false),
    )
}

#[test]
fn one_and_two_threads_give_identical_results() {
    let mut one = impact(40, Some(1), true);
    let mut two = impact(40, Some(2), true);
    for _ in 0..12 {
        let (a, b) = (one.step().unwrap(), two.step().unwrap());
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert!(
        one.states() == two.states(),
        "thread count changed the result"
    );
}

/// Euler gas explosion in a closed square box: a high-pressure disc of radius 0.4 at
/// the centre of `[-1, 1]^2` (Toro's cylindrical explosion, the inner gas heavier).
fn explosion(
    cells: usize,
    splitting: Splitting,
    boundary: Boundary,
) -> PlaneSimulation<
    f64,
    solidfluid::model::TwoFluid<solidfluid::StiffenedGas>,
    Hllc,
    PressureRelaxation,
> {
    let air = *presets::air::<f64>().eos();
    let heavy = solidfluid::StiffenedGas::new(1.6, 0.0).unwrap();
    let model = solidfluid::model::TwoFluid::new(heavy, air);
    let axis = Grid::new(-1.0, 1.0, cells).unwrap();
    let eps = 1e-6;
    plane(
        model,
        Hllc,
        PressureRelaxation::default(),
        Grid2::new(axis, axis),
        PlaneBoundaries::all(boundary),
        splitting,
        None,
        move |x, y| {
            if x * x + y * y < 0.16 {
                SVector::from([1.0 - eps, 1.0, 0.125, 0.0, 0.0, 1.0, 1.0])
            } else {
                SVector::from([eps, 1.0, 0.125, 0.0, 0.0, 0.1, 0.1])
            }
        },
    )
}

/// Largest relative asymmetry of the explosion under the mirror `x -> -x` and under the
/// exchange of `x` and `y`.
fn asymmetry<M: Model<f64>, R, X>(sim: &PlaneSimulation<f64, M, R, X>) -> (f64, f64)
where
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let (n, _) = sim.grid().cells();
    let s = sim.states();
    let scale = scale_of::<M>(s);
    let g = sim.grid();
    let model = sim.model();
    let (mut mirror, mut diagonal) = (0.0_f64, 0.0_f64);
    for j in 0..n {
        for i in 0..n {
            let a = s[g.index(i, j)];
            // Mirror in x: negate rho u (stored component of the x momentum).
            let mut b = s[g.index(n - 1 - i, j)];
            let (_, mu, _) = momentum_slots::<M>();
            b[mu] = -b[mu];
            mirror = mirror.max(max_rel_diff(&a, &b, &scale));
            let d = model.swap_axes(&s[g.index(j, i)]);
            diagonal = diagonal.max(max_rel_diff(&a, &d, &scale));
        }
    }
    (mirror, diagonal)
}

/// Index of `rho`-like, `rho u` and `rho v` components of a model's stored state, found
/// from its names.
fn momentum_slots<M: Model<f64>>() -> (usize, usize, usize) {
    let at = |name: &str| M::STATE_NAMES.iter().position(|n| *n == name).unwrap();
    (0, at("rho_u"), at("rho_v"))
}

#[test]
fn explosion_keeps_its_symmetries() {
    let steps = 60;
    let mut alt = explosion(
        48,
        Splitting::Alternating,
        Boundary::Wall(solidfluid::model::Wall::Slip),
    );
    let mut avg = explosion(
        48,
        Splitting::Averaged,
        Boundary::Wall(solidfluid::model::Wall::Slip),
    );
    for _ in 0..steps {
        alt.step().unwrap();
        avg.step().unwrap();
    }
    let (alt_mirror, alt_diag) = asymmetry(&alt);
    let (avg_mirror, avg_diag) = asymmetry(&avg);
    println!(
        "after {steps} steps: alternating mirror {alt_mirror:.2e}, diagonal {alt_diag:.2e}; \
         averaged mirror {avg_mirror:.2e}, diagonal {avg_diag:.2e}"
    );
    assert!(alt_mirror < ROUND_OFF, "{alt_mirror:e}");
    assert!(avg_mirror < ROUND_OFF, "{avg_mirror:e}");
    assert_eq!(
        avg_diag, 0.0,
        "averaged splitting must keep x <-> y exactly"
    );
    // The alternating splitting breaks x <-> y by its splitting error: far above
    // round-off, well below the solution's own variation.
    assert!(alt_diag > 1e-6 && alt_diag < 0.1, "{alt_diag:e}");
}

#[test]
fn closed_boxes_conserve_mass_momentum_and_energy() {
    // Periodic: every total is conserved; slip walls: masses and energy.
    for (boundary, momentum) in [
        (Boundary::Periodic, true),
        (Boundary::Wall(solidfluid::model::Wall::Slip), false),
    ] {
        let mut sim = explosion(40, Splitting::Alternating, boundary);
        let before = sim.totals();
        for _ in 0..80 {
            sim.step().unwrap();
        }
        let after = sim.totals();
        // Components: alpha1 rho1, alpha2 rho2, rho u, rho v, rho E.
        let area: f64 = 4.0;
        let mass = before[0] + before[1];
        for (k, scale) in [(0, mass), (1, mass), (4, before[4])] {
            let drift = (after[k] - before[k]).abs() / scale;
            assert!(drift < 1e-13, "{boundary:?} component {k}: {drift:e}");
        }
        if momentum {
            // Momentum scale: total mass times the largest speed (about 1).
            for k in [2, 3] {
                let drift = (after[k] - before[k]).abs() / (mass * area.sqrt());
                assert!(drift < 1e-13, "{boundary:?} momentum {k}: {drift:e}");
            }
        }
    }
}

#[test]
fn projectile_impact_at_reduced_resolution() {
    // The paper's §6.2 layout (spec §8.2) on 140 x 140 cells (5 mm), to 20 us: the
    // conservation laws and the projectile's momentum passing into the plate; then no
    // failure to 83 us. Truth for the transfer: in 1D the contact (moving at 400 m/s, symmetric
    // impact) carries the plateau stress sigma_11 = -16.53 GPa (spec §9.3), so the plate
    // gains |sigma_11| w t; in 2D, releases from the projectile's corners only lower the
    // contact stress, so that impulse bounds the transfer from above.
    let t_end = 20e-6;
    let (w, p_proj) = (0.1, 8900.0 * 0.1 * 0.1 * 800.0);
    let bound = (16.53e9 - 1e5) * w * t_end / p_proj;
    for ghost_fluid in [false, true] {
        let mut sim = impact(140, None, ghost_fluid);
        let p0 = sim.totals();
        let g = *sim.grid();
        sim.run_until(t_end).unwrap();
        let p1 = sim.totals();
        let drift = |k: usize, scale: f64| (p1[k] - p0[k]).abs() / scale;
        let mass = p0[0] + p0[1];
        let (dm_s, dm_g) = (drift(0, mass), drift(1, mass));
        let (dpx, dpy, de) = (drift(2, p_proj), drift(3, p_proj), drift(4, p0[4]));
        println!(
            "ghost fluid {ghost_fluid}: relative drifts: masses {dm_s:.1e} {dm_g:.1e}, \
             momentum {dpx:.1e} {dpy:.1e}, energy {de:.1e}"
        );
        assert!(dm_s < 1e-13 && dm_g < 1e-13);
        if !ghost_fluid {
            assert!(dpx < 1e-13 && dpy < 1e-13 && de < 1e-13);
        }
        let contact = 0.30 + 400.0 * t_end;
        let (nx, ny) = g.cells();
        let right: f64 = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .filter(|&(i, j)| g.centre(i, j).0 > contact)
            .map(|(i, j)| sim.states()[g.index(i, j)][2] * g.cell_area())
            .sum();
        let share = right / p_proj;
        println!("plate's share of the momentum {share:.3}, 1D bound {bound:.3}");
        // The upper bound is the truth; the floor only guards against no transfer.
        assert!(share < bound && share > 0.5 * bound, "{share}");
        // On to the paper's first output time, 83 us, without a failure (every state
        // is validated each step). By then the schemes' numerical tails reach the open
        // boundaries (114 steps of two sweeps, each reaching two cells), so the totals
        // are no longer closed: the boundary cells carry a normal momentum (3e-2 kg/m²/s
        // summed) and 5e-13 of the solid mass has left.
        sim.run_until(83e-6).unwrap();
    }
}

/// An elastic aluminium slab slides tangentially (50 m/s) along air at rest while
/// moving normally at 200 m/s, once with its faces normal to `x` and once normal to `y`
/// (so the `y`-sweeps carry the sliding). The ghost-fluid treatment must keep the slab
/// free of shear and the air at rest tangentially, outside the mixed cells, as in 1D;
/// without it (glued) the slab drags the air.
#[test]
fn sliding_slab_in_both_directions_stays_shear_free() {
    let al: Solid = presets::aluminium_wilkins();
    let eps = 1e-6;
    let run = |ghost_fluid: Option<GhostFluid>, normal_x: bool| -> (f64, f64) {
        let model = SolidFluid::new(al.elastic(), presets::air())
            .with_sliding(0.5, ghost_fluid)
            .unwrap();
        let m = model;
        let (long, short) = (
            Grid::new(0.0, 1.0, 200).unwrap(),
            Grid::new(0.0, 0.015, 3).unwrap(),
        );
        let (grid, boundaries) = if normal_x {
            (
                Grid2::new(long, short),
                PlaneBoundaries {
                    x: [Boundary::Transmissive; 2],
                    y: [Boundary::Periodic; 2],
                },
            )
        } else {
            (
                Grid2::new(short, long),
                PlaneBoundaries {
                    x: [Boundary::Periodic; 2],
                    y: [Boundary::Transmissive; 2],
                },
            )
        };
        let relax = (
            ResidualSolidReset { alpha_max: 0.01 },
            PressureRelaxation::default(),
        );
        let mut sim = plane(
            model,
            Hllc,
            relax,
            grid,
            boundaries,
            Splitting::Alternating,
            None,
            move |x, y| {
                let (s, (normal, tangential)) = if normal_x {
                    (x, (200.0, 50.0))
                } else {
                    (y, (50.0, 200.0))
                };
                let solid = (0.4..0.6).contains(&s);
                let (alpha, speed) = if solid {
                    (1.0 - eps, (normal, tangential))
                } else if normal_x {
                    (eps, (200.0, 0.0))
                } else {
                    (eps, (0.0, 200.0))
                };
                sf_prim(&m, alpha, 2700.0, 1.2, speed.0, speed.1, 1e5)
            },
        );
        sim.run_until(30e-6).unwrap();
        let profiles = sim.profiles().unwrap();
        let (mut shear, mut drag) = (0.0_f64, 0.0_f64);
        for (p, _) in &profiles {
            let tangential = if normal_x { p.v } else { p.u };
            if p.alpha > 0.999 {
                shear = shear.max(p.sigma12.abs());
            }
            if p.alpha < 10.0 * eps {
                drag = drag.max(tangential.abs());
            }
        }
        (shear, drag)
    };
    for normal_x in [true, false] {
        let (shear, drag) = run(Some(GhostFluid::Swapped), normal_x);
        let (shear_g, drag_g) = run(None, normal_x);
        println!(
            "faces normal to {}: ghost fluid: max |sigma_xy| {shear:.2e} Pa, air drag {drag:.2e} m/s; \
             sigma*_12 = 0 switch alone: {shear_g:.2e} Pa, {drag_g:.2e} m/s",
            if normal_x { "x" } else { "y" }
        );
        assert!(shear < 1e-3 && drag < 1e-9, "shear {shear}, drag {drag}");
        assert!(
            drag_g > 0.1,
            "without the ghost fluid the air should be dragged"
        );
    }
}

/// The impact scene is symmetric about its midline `y = 0.35 m`: under the mirror
/// `y -> 0.7 - y` a state maps to itself with `rho v`, `B1` and `A2` negated (the
/// reflection of the physical `y` components and of the Lagrangian label `X^2`, spec
/// §7.6). Both splittings keep that mirror to round-off, with plasticity, sliding and the
/// ghost fluid at work.
#[test]
fn impact_stays_symmetric_about_its_midline() {
    let mut sim = impact(70, None, true);
    for _ in 0..40 {
        sim.step().unwrap();
    }
    let n = 70;
    let g = *sim.grid();
    let s = sim.states();
    let scale = scale_of::<SolidFluid>(s);
    let mut worst = 0.0_f64;
    for j in 0..n {
        for i in 0..n {
            let a = s[g.index(i, j)];
            let mut b = s[g.index(i, n - 1 - j)];
            for k in [3, 7, 8] {
                b[k] = -b[k];
            }
            worst = worst.max(max_rel_diff(&a, &b, &scale));
        }
    }
    println!(
        "impact after 40 steps ({:.1} us): mirror asymmetry {worst:.2e}",
        sim.time() * 1e6
    );
    assert!(worst < ROUND_OFF, "{worst:e}");
}
