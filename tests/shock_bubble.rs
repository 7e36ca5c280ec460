//! A classic 2D two-fluid case against published results: a Mach 1.22 shock in air
//! hits a 50 mm cylinder of helium contaminated with air (the experiment of Haas and
//! Sturtevant, J. Fluid Mech. 181 (1987) 41–76; computed by Quirk and Karni, J. Fluid
//! Mech. 318 (1996) 129–163).
//!
//! Setup as commonly run: air `gamma = 1.4`, `rho = 1.2 kg/m3`, `p0 = 101325 Pa`; the
//! bubble gas (helium + 28 % air by mass) `gamma = 1.648`, `rho = 0.2183 kg/m3` at the same
//! pressure and temperature; post-shock air from the Rankine–Hugoniot relations at
//! `M = 1.22` (`rho = 1.6516`, `u = 114.70 m/s`, `p = 159060 Pa`, shock speed 419.5 m/s).
//! Half of the 89 mm tube is computed, with the axis and the tube wall as slip walls,
//! at 1 mm cells (50 cells per bubble diameter), the bubble's boundary cells from their
//! covered fractions.
//!
//! Velocities of the features, on the axis unless said otherwise, as straight-line fits
//! of positions against time (m/s; the experiment's are quoted with about 10 % error):
//!
//! | feature | what is tracked | exact 1D | experiment | Quirk–Karni |
//! |---|---|---|---|---|
//! | `Vs` incident shock | mid-pressure crossing at the tube wall | 419.5 | 410 | 422 |
//! | `VR` refracted shock | leading `p > 1.05 p0` front inside the bubble | 984.8 | 900 | 943 |
//! | `VT` transmitted shock | the same front after it left the bubble | – | 393 | 377 |
//! | `Vui` upstream interface | `alpha_air = 1/2` crossing from the left | 157.1 | 170 | 178 |
//! | `Vdi` downstream interface | last `alpha_air = 1/2` crossing | 98.8 | 145 | 146 |
//!
//! "Exact 1D" is the plane-wave Riemann problem at the bubble's upstream point, valid
//! until the curvature's waves arrive. The published values are as quoted by open
//! codes that set up this case (CompactLES.jl, samurai-euler); they are not read from
//! the papers themselves.

use nalgebra::SVector;
use solidfluid::StiffenedGas;
use solidfluid::geometry::{Shape, coverage};
use solidfluid::model::{Model, TwoFluid, Wall};
use solidfluid::relax::PressureRelaxation;
use solidfluid::riemann::Hllc;
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Splitting, TimeStepping,
};

const P0: f64 = 101_325.0;
const EPS: f64 = 1e-6;
const SHOCK_X: f64 = 0.05;
const CENTRE: [f64; 2] = [0.08, 0.0];
const RADIUS: f64 = 0.025;
const VS: f64 = 419.5;

/// Positions `(t, x)` of the features, times after the impact.
#[derive(Default)]
struct Tracks {
    incident: Vec<(f64, f64)>,
    front: Vec<(f64, f64)>,
    upstream: Vec<(f64, f64)>,
    downstream: Vec<(f64, f64)>,
}

/// Least-squares slope of `x(t)` over `t` in `[a, b]`.
fn slope(points: &[(f64, f64)], a: f64, b: f64) -> f64 {
    let pts: Vec<_> = points.iter().filter(|p| p.0 >= a && p.0 <= b).collect();
    let n = pts.len() as f64;
    assert!(pts.len() >= 5, "too few points in [{a:e}, {b:e}]");
    let (mt, mx) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - mx)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
    num / den
}

/// Linear interpolation of the `level` crossing between cells `i` and `i + 1`.
fn crossing(x: &[f64], f: &[f64], i: usize, level: f64) -> f64 {
    let t = (level - f[i]) / (f[i + 1] - f[i]);
    x[i] + t * (x[i + 1] - x[i])
}

fn run() -> Tracks {
    let air = StiffenedGas::new(1.4, 0.0).unwrap();
    let helium = StiffenedGas::new(1.648, 0.0).unwrap();
    let model = TwoFluid::new(air, helium);
    let (nx, ny) = (200, 45);
    let grid = Grid2::new(
        Grid::new(0.0, 0.2, nx).unwrap(),
        Grid::new(0.0, 0.0445, ny).unwrap(),
    );
    let (dx, dy) = (grid.x.dx(), grid.y.dx());
    let bubble = Shape::disc(CENTRE, RADIUS).unwrap();
    let f = coverage(&bubble, [0.0, 0.0], [dx, dy], [nx, ny], 16).unwrap();
    let mut states = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (x, _) = grid.centre(i, j);
            let w = if x < SHOCK_X {
                SVector::from([1.0 - EPS, 1.6516, 0.2183, 114.70, 0.0, 159_060.0, 159_060.0])
            } else {
                let a = (1.0 - f[grid.index(i, j)]).clamp(EPS, 1.0 - EPS);
                SVector::from([a, 1.2, 0.2183, 0.0, 0.0, P0, P0])
            };
            states.push(model.state(&model.local(&w).unwrap()));
        }
    }
    let wall = Boundary::Wall(Wall::Slip);
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries {
            x: [Boundary::Transmissive; 2],
            y: [wall, wall],
        },
        splitting: Splitting::Alternating,
        threads: None,
        geometry: Geometry::Planar,
    };
    let mut sim = PlaneSimulation::new(
        model,
        Hllc,
        PressureRelaxation::default(),
        grid,
        settings,
        states,
    )
    .unwrap();
    let t_impact = (CENTRE[0] - RADIUS - SHOCK_X) / VS;
    let xs: Vec<f64> = (0..nx).map(|i| grid.x.centre(i)).collect();
    let mut tracks = Tracks::default();
    while sim.time() < t_impact + 250e-6 {
        sim.step().unwrap();
        let t = sim.time() - t_impact;
        let rows = sim.profiles().unwrap();
        let row = |j: usize, f: &dyn Fn(usize) -> f64| -> Vec<f64> {
            (0..nx).map(|i| f(grid.index(i, j))).collect()
        };
        let p_wall = row(ny - 1, &|c| rows[c].0.p);
        let p_axis = row(0, &|c| rows[c].0.p);
        let a_axis = row(0, &|c| rows[c].0.alpha);
        let mid = 0.5 * (P0 + 159_060.0);
        if let Some(i) = (0..nx - 1).rev().find(|&i| p_wall[i] > mid) {
            tracks.incident.push((t, crossing(&xs, &p_wall, i, mid)));
        }
        if let Some(i) = (0..nx - 1).rev().find(|&i| p_axis[i] > 1.05 * P0) {
            tracks.front.push((t, crossing(&xs, &p_axis, i, 1.05 * P0)));
        }
        if let Some(i) = (0..nx - 1).find(|&i| a_axis[i] >= 0.5 && a_axis[i + 1] < 0.5) {
            tracks.upstream.push((t, crossing(&xs, &a_axis, i, 0.5)));
        }
        if let Some(i) = (0..nx - 1)
            .rev()
            .find(|&i| a_axis[i] < 0.5 && a_axis[i + 1] >= 0.5)
        {
            tracks.downstream.push((t, crossing(&xs, &a_axis, i, 0.5)));
        }
    }
    tracks
}

#[test]
fn feature_velocities_match_the_published_ones() {
    let tr = run();
    // The refracted shock leaves the bubble (2R at about 985 m/s) near 51 us.
    let exit = tr
        .front
        .iter()
        .find(|p| p.1 > CENTRE[0] + RADIUS)
        .map(|p| p.0)
        .unwrap();
    let vs = slope(&tr.incident, 0.0, 50e-6);
    let vr = slope(&tr.front, 5e-6, exit - 5e-6);
    let vt = slope(&tr.front, exit + 10e-6, 250e-6);
    let vui = slope(&tr.upstream, 0.0, 50e-6);
    let vdi = slope(&tr.downstream, exit + 10e-6, 250e-6);
    println!(
        "exit {:.1} us; Vs {vs:.1}, VR {vr:.1}, VT {vt:.1}, Vui {vui:.1}, Vdi {vdi:.1} m/s",
        exit * 1e6
    );
    // The experiment's 10 % error bars; the exact incident shock to 2 % (its front is
    // smeared over a few cells but moves at the Rankine–Hugoniot speed).
    let within = |name: &str, v: f64, reference: f64, computed: Option<f64>, tol: f64| {
        let err = (v - reference) / reference;
        let qk = computed
            .map(|c| format!(", Quirk–Karni {c} ({:+.1} %)", 100.0 * (v - c) / c))
            .unwrap_or_default();
        println!(
            "{name}: {v:.1} against {reference} ({:+.1} %){qk}",
            100.0 * err
        );
        assert!(err.abs() < tol, "{name} = {v} vs {reference}");
    };
    within("Vs (exact)", vs, VS, Some(422.0), 0.02);
    within("VR (experiment)", vr, 900.0, Some(943.0), 0.10);
    within("VT (experiment)", vt, 393.0, Some(377.0), 0.10);
    within("Vui (experiment)", vui, 170.0, Some(178.0), 0.10);
    within("Vdi (experiment)", vdi, 145.0, Some(146.0), 0.10);
}
