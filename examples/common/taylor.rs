//! The paper's Taylor bar (Favrie & Gavrilyuk 2012, §6.3; model spec §8.3), shared by
//! `taylor_bar` (the full run with its figures) and `speed_accuracy` (its cost against
//! the error of the final length): the scene, the rest criterion and the measures of
//! the deformed rod. The example that includes it includes `copper_air.rs` as
//! `copper_air` too.
#![allow(dead_code)]

use crate::copper_air::{RHO_CU, Scene, cell};
pub use crate::copper_air::{Sim, State};
use solidfluid::geometry::{Shape, coverage};
use solidfluid::model::{GhostFluid, SolidFluid, Wall};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, Reconstruction,
    Splitting, TimeStepping,
};
use solidfluid::{Fluid, Result, Solid, presets};

/// Axial length of the domain (m).
pub const LENGTH: f64 = 35e-3;
/// Radial extent of the domain (m).
pub const RADIUS: f64 = 15e-3;
/// The rod's initial length (m).
pub const ROD_L: f64 = 32.4e-3;
/// The rod's initial radius (m).
pub const ROD_R: f64 = 3.2e-3;
/// The impact speed (m/s).
pub const SPEED: f64 = 227.0;
/// The rod is at rest when the solid's mean axial velocity is below this (m/s).
pub const REST: f64 = 5.0;
/// The mixture density that marks the interface (kg/m³).
pub const INTERFACE: f64 = 2000.0;
/// The axial compression above which a column counts as deformed in the mass measure of
/// `X`: 2 %, about five times the largest elastic axial strain, `sigma_Y / E = 0.42 %`.
pub const DEFORMED: f64 = 0.02;

/// The times of `taylor_bar`'s outputs (s): its steps end there, so a run that is to
/// give its results stops its steps there too.
pub const OUTPUT_TIMES: [f64; 5] = [2.5e-6, 20e-6, 40e-6, 80e-6, 100e-6];

/// The settings a run of the scene may change.
#[derive(Debug, Clone, Copy)]
pub struct Setup {
    /// Axial cells; the radial ones are `round(3 cells / 7)`, so the cells are square.
    pub cells: usize,
    /// Threads of the step (`None`: all cores).
    pub threads: Option<usize>,
    /// The wall at `x = 0`.
    pub wall: Wall,
    /// Sliding at solid–air faces with this ghost fluid (`None`: the `sigma*_12 = 0`
    /// switch only).
    pub ghost_fluid: Option<GhostFluid>,
    /// Residual volume fraction of the phase absent from a cell.
    pub residual: f64,
    /// The reconstruction of the sweeps.
    pub reconstruction: Reconstruction,
}

impl Setup {
    /// The paper's settings on `cells` axial cells: slip wall, the swapped ghost fluid,
    /// residual fractions 1e-4, MUSCL–Hancock with minmod, all cores.
    pub fn paper(cells: usize) -> Self {
        Setup {
            cells,
            threads: None,
            wall: Wall::Slip,
            ghost_fluid: Some(GhostFluid::Swapped),
            residual: 1e-4,
            reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        }
    }

    /// The radial cells, `round(3 cells / 7)`.
    pub fn radial_cells(&self) -> usize {
        (3 * self.cells + 3) / 7
    }

    /// The simulation at `t = 0`: the rod on `x` in `[0, ROD_L]`, `r < ROD_R` moving at
    /// `-SPEED` toward the wall at `x = 0`, in air; HLLC, CFL 0.8, alternating splitting;
    /// the axis a slip wall, the far sides transmissive. Cells cut by the rod's surface
    /// take the area fraction it covers (4 × 4 sub-samples).
    pub fn simulation(&self) -> Result<Sim> {
        self.scene()?.simulation()
    }

    /// The parts of [`Setup::simulation`]: a distributed run gives each rank its rows of
    /// the states.
    pub fn scene(&self) -> Result<Scene> {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_TAYLOR_BAR)?;
        let air: Fluid = presets::air();
        let model = SolidFluid::new(cu, air).with_sliding(0.5, self.ghost_fluid)?;
        let (nx, ny) = (self.cells, self.radial_cells());
        let grid = Grid2::new(Grid::new(0.0, LENGTH, nx)?, Grid::new(0.0, RADIUS, ny)?);
        let h = [grid.x.dx(), grid.y.dx()];
        let rod = Shape::rectangle([0.0, ROD_L], [0.0, ROD_R])?;
        let states = coverage(&rod, [0.0, 0.0], h, [nx, ny], 4)?
            .iter()
            .map(|&f| cell(&model, f, f, -SPEED, self.residual))
            .collect::<Result<Vec<_>>>()?;
        let settings = PlaneSettings {
            reconstruction: self.reconstruction,
            cfl: 0.8,
            boundaries: PlaneBoundaries {
                x: [Boundary::Wall(self.wall), Boundary::Transmissive],
                y: [Boundary::Wall(Wall::Slip), Boundary::Transmissive],
            },
            splitting: Splitting::Alternating,
            threads: self.threads,
            geometry: Geometry::Axisymmetric,
        };
        Ok(Scene {
            model,
            grid,
            settings,
            states,
        })
    }
}

/// The solid's mean axial velocity: its momentum over its mass (m/s).
///
/// The Taylor bar calls this every step, while the simulation's threads wait for the
/// next one: the rows are summed in parallel in those threads ([`row_sums`]), and the
/// rows' sums are added in order ([`mean_velocity`]), so the result does not depend on
/// the number of threads.
pub fn solid_velocity(sim: &Sim) -> f64 {
    mean_velocity(&row_sums(sim))
}

/// For each of `sim`'s rows ([`PlaneSimulation::owned_rows`]), in order: the solid's
/// axial momentum `sum alpha_s rho_s u r` and its mass `sum alpha_s rho_s r` over the
/// row (per unit `2 pi dr dx`), each cell in order of increasing `x`, the rows in
/// parallel in the simulation's threads ([`PlaneSimulation::fold_rows`]).
pub fn row_sums(sim: &Sim) -> Vec<(f64, f64)> {
    let radius = |j: usize| sim.grid().y.centre(j);
    // In the frame the states are held in: every other step ends with a sweep in `r`,
    // and `sim.states()` would then change the whole grid to the axial frame first.
    sim.fold_rows((0.0, 0.0), |(p, m), j, s| {
        let r = radius(j);
        *p += s[2] * s[0] / (s[0] + s[1]) * r;
        *m += s[0] * r;
    })
}

/// The mean velocity of the rows' sums of [`row_sums`] (all the rows of the grid, in
/// order): their momenta over their masses, each added in order.
pub fn mean_velocity(rows: &[(f64, f64)]) -> f64 {
    let (p, m) = rows
        .iter()
        .fold((0.0, 0.0), |(p, m), &(rp, rm)| (p + rp, m + rm));
    p / m
}

/// The solid's root-mean-square speed, `sqrt(sum m_s |v|^2 / sum m_s)` (m/s): zero only
/// when every part of the solid is at rest, elastic ringing included.
pub fn solid_rms_speed(sim: &Sim) -> f64 {
    let nx = sim.grid().x.cells();
    let (mut e, mut m) = (0.0, 0.0);
    for (c, s) in sim.states().iter().enumerate() {
        let r = sim.grid().y.centre(c / nx);
        let rho = s[0] + s[1];
        e += s[0] * r * (s[2] * s[2] + s[3] * s[3]) / (rho * rho);
        m += s[0] * r;
    }
    (e / m).sqrt()
}

/// The solid mass per unit length of each axial column, `sum_j alpha_s rho_s 2 pi r_j dr`
/// (kg/m).
pub fn column_masses(g: &Grid2<f64>, states: &[State]) -> Vec<f64> {
    let (nx, ny) = g.cells();
    let w = 2.0 * std::f64::consts::PI * g.y.dx();
    (0..nx)
        .map(|i| {
            (0..ny)
                .map(|j| states[g.index(i, j)][0] * g.y.centre(j) * w)
                .sum()
        })
        .collect()
}

/// The solid mass per unit length of the undisturbed rod: that of the column at
/// `x = 16 mm` in the states at the start (kg/m).
pub fn initial_column_mass(g: &Grid2<f64>, states: &[State]) -> f64 {
    column_masses(g, states)[g.x.cells() * 16 / 35]
}

/// Where `values` (at the positions `centre(i)`) fall through `level` for the last time
/// (linear interpolation), or `None` if they never reach it.
fn last_crossing(values: &[f64], level: f64, centre: impl Fn(usize) -> f64) -> Option<f64> {
    let i = values.iter().rposition(|&v| v >= level)?;
    if i + 1 == values.len() {
        return Some(centre(i));
    }
    let f = (values[i] - level) / (values[i] - values[i + 1]);
    Some(centre(i) + f * (centre(i + 1) - centre(i)))
}

/// The mixture density of every cell (row-major, kg/m³).
pub fn mixture_density(sim: &Sim) -> Result<Vec<f64>> {
    Ok(sim.profiles()?.iter().map(|r| r.0.rho).collect())
}

/// Taylor's formula `sigma_Y = rho U^2 (L - X) / (2 (L - L1) ln(L / X))` (Pa).
pub fn taylor_yield(l1: f64, x: f64) -> f64 {
    RHO_CU * SPEED * SPEED * (ROD_L - x) / (2.0 * (ROD_L - l1) * (ROD_L / x).ln())
}

/// The lengths measured on the fields, and Taylor's yield strength from each `X`.
pub struct Measures {
    /// Final length `L1` on the axis (m).
    pub l1: f64,
    /// Undeformed length by the solid's mass per unit length (m).
    pub x_mass: f64,
    /// Undeformed length by the 2000 kg/m3 contour with a two-cell tolerance (m).
    pub x_contour: f64,
    /// Each column's axial compression `m / m0 - 1`.
    pub compression: Vec<f64>,
    /// Each column's interface radius `R(x)` (m; 0 where the density never reaches the level).
    pub radius: Vec<f64>,
}

impl Measures {
    /// Measures the `states` of the whole grid `g` (row-major), with their mixture
    /// densities `rho`, whose columns held the solid mass per unit length `m0` at the
    /// start.
    pub fn new(g: &Grid2<f64>, states: &[State], rho: &[f64], m0: f64) -> Self {
        let (nx, ny) = g.cells();
        let l1 = last_crossing(&rho[..nx], INTERFACE, |i| g.x.centre(i)).unwrap_or(0.0);
        let radius: Vec<f64> = (0..nx)
            .map(|i| {
                let column: Vec<f64> = (0..ny).map(|j| rho[g.index(i, j)]).collect();
                last_crossing(&column, INTERFACE, |j| g.y.centre(j)).unwrap_or(0.0)
            })
            .collect();
        let compression: Vec<f64> = column_masses(g, states)
            .iter()
            .map(|m| m / m0 - 1.0)
            .collect();
        // Walking from the free end toward the wall, the first column that is deformed.
        let undeformed = |deformed: &dyn Fn(usize) -> bool| {
            let x_b = (0..nx)
                .rev()
                .find(|&i| g.x.centre(i) < l1 && deformed(i))
                .map_or(0.0, |i| g.x.centre(i));
            l1 - x_b
        };
        let tolerance = 2.0 * g.y.dx();
        Measures {
            l1,
            x_mass: undeformed(&|i| compression[i] > DEFORMED),
            x_contour: undeformed(&|i| radius[i] > ROD_R + tolerance),
            compression,
            radius,
        }
    }

    /// Taylor's yield strength with the mass measure of `X` (Pa).
    pub fn sigma_mass(&self) -> f64 {
        taylor_yield(self.l1, self.x_mass)
    }

    /// Taylor's yield strength with the contour measure of `X` (Pa).
    pub fn sigma_contour(&self) -> f64 {
        taylor_yield(self.l1, self.x_contour)
    }
}

/// The times of a run that its summary line reports.
pub struct Run {
    /// Steps taken.
    pub steps: usize,
    /// The time reached (s).
    pub t: f64,
    /// Wall time of the stepping (s).
    pub wall_s: f64,
    /// When the rod came to rest, or the end if it did not (s).
    pub t_rest: f64,
    /// Wall time to `t_rest` (s).
    pub wall_rest: f64,
}

impl Run {
    /// The steps and time of `sim`, with the wall time of its stepping and the rest.
    pub fn of(sim: &Sim, wall_s: f64, t_rest: f64, wall_rest: f64) -> Self {
        Run {
            steps: sim.steps(),
            t: sim.time(),
            wall_s,
            t_rest,
            wall_rest,
        }
    }
}

/// The one-line summary of a run on the grid `g` with the measures `m` at rest (or at
/// the end), `key=value` pairs that scripts read: cells, steps, times, the rate in
/// cell-updates per second, `L1`, both `X` and both Taylor yield strengths.
pub fn summary(g: &Grid2<f64>, run: &Run, m: &Measures) -> String {
    let (nx, ny) = g.cells();
    let updates = (nx * ny * run.steps) as f64;
    format!(
        "cells={} steps={} t={:e} wall_s={:.1} cell_updates_per_s={:.3e} t_rest={:e} \
         wall_s_rest={:.1} L1_mm={:.3} X_mass_mm={:.3} X_contour_mm={:.3} \
         sigma_Y_mass_MPa={:.1} sigma_Y_contour_MPa={:.1}",
        nx * ny,
        run.steps,
        run.t,
        run.wall_s,
        updates / run.wall_s,
        run.t_rest,
        run.wall_rest,
        m.l1 * 1e3,
        m.x_mass * 1e3,
        m.x_contour * 1e3,
        m.sigma_mass() * 1e-6,
        m.sigma_contour() * 1e-6
    )
}
