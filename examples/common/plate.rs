//! The paper's plane plate-impact scene (Favrie & Gavrilyuk 2012, §6.2; model spec §8.2),
//! shared by `plate_impact` (one process) and `mpi_plate_impact` (over MPI ranks): a
//! copper square projectile, 0.1 m wide, at 800 m/s hits a copper plate 0.5 m long and
//! 0.1 m thick across a 1 mm gap, in air, in a 0.7 m × 0.7 m box. The example that
//! includes it includes `copper_air.rs` as `copper_air` too.
#![allow(dead_code)]

pub use crate::copper_air::Sim;
use crate::copper_air::{Scene, cell};
use solidfluid::geometry::{Shape, coverage};
use solidfluid::model::{GhostFluid, SolidFluid};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, Reconstruction,
    Splitting,
};
use solidfluid::{Fluid, Result, Solid, presets};

/// Side of the square box (m).
pub const SIDE: f64 = 0.7;
/// Residual volume fraction of the phase absent from a cell.
pub const EPS: f64 = 1e-4;
/// The projectile's speed (m/s).
pub const SPEED: f64 = 800.0;
/// The plate's impacted face, `x` (m).
pub const CONTACT: f64 = 0.30;

/// Layout (spec §8.2; the paper gives no coordinates): plate `x` in [0.30, 0.40] m,
/// `y` in [0.10, 0.60] m; projectile `x` in [0.199, 0.299] m, `y` in [0.30, 0.40] m.
/// Copper: stiffened gas `gamma = 4.22`, `p_inf = 34.2 GPa`, `rho0 = 8900 kg/m3`,
/// `mu = 43.3 GPa`, von Mises `sigma_Y = 600 MPa` (instantaneous plastic relaxation);
/// air: ideal gas `gamma = 1.4`, 1 kg/m3; 1e5 Pa everywhere; residual volume fractions
/// 1e-4. Numerics: MUSCL–Hancock with minmod, HLLC, CFL 0.8, alternating splitting,
/// sliding with the given ghost fluid, transmissive boundaries. Cells cut by a region
/// boundary (only for grids other than 700) take the solid fraction they are covered
/// by, with the mass-weighted velocity.
pub fn scene(
    cells: usize,
    threads: Option<usize>,
    ghost_fluid: Option<GhostFluid>,
) -> Result<Scene> {
    let cu: Solid = presets::copper(600e6)?;
    let air: Fluid = presets::air();
    let model = SolidFluid::new(cu, air).with_sliding(0.5, ghost_fluid)?;
    let axis = Grid::new(0.0, SIDE, cells)?;
    let grid = Grid2::new(axis, axis);
    let h = [axis.dx(), axis.dx()];
    let projectile = Shape::rectangle([0.199, 0.299], [0.30, 0.40])?;
    let plate = Shape::rectangle([0.30, 0.40], [0.10, 0.60])?;
    let fp = coverage(&projectile, [0.0, 0.0], h, [cells, cells], 1)?;
    let fq = coverage(&plate, [0.0, 0.0], h, [cells, cells], 1)?;
    let states = fp
        .iter()
        .zip(&fq)
        .map(|(&a, &b)| cell(&model, a + b, a, SPEED, EPS))
        .collect::<Result<Vec<_>>>()?;
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries::all(Boundary::Transmissive),
        splitting: Splitting::Alternating,
        threads,
        geometry: Geometry::Planar,
    };
    Ok(Scene {
        model,
        grid,
        settings,
        states,
    })
}
