//! Shared helpers of the solver tests: building states from primitive variables.
#![allow(dead_code)]

use nalgebra::SVector;
use solidfluid::model::{GhostFluid, Model, SolidFluid, TwoFluid};
use solidfluid::relax::PressureRelaxation;
use solidfluid::riemann::RiemannSolver;
use solidfluid::scheme::{
    Boundary, Grid, Grid2, Reconstruction, Settings, Simulation, TimeStepping,
};
use solidfluid::{Fluid, Solid, StiffenedGas, presets};

/// Elastic aluminium (Wilkins' data, no yield strength) and air.
pub fn aluminium_air() -> SolidFluid {
    let al: Solid = presets::aluminium_wilkins();
    let air: Fluid = presets::air();
    SolidFluid::new(al.elastic(), air)
}

/// Elastic copper and air.
pub fn copper_air() -> SolidFluid {
    let cu: Solid = presets::copper(600e6).unwrap();
    let air: Fluid = presets::air();
    SolidFluid::new(cu.elastic(), air)
}

/// Water (phase 1) and air (phase 2).
pub fn water_air() -> TwoFluid<StiffenedGas> {
    let w: Fluid = presets::water();
    let a: Fluid = presets::air();
    TwoFluid::new(*w.eos(), *a.eos())
}

/// A solid–fluid primitive state with an unstrained cobasis for `rho_s/rho0`.
#[allow(clippy::too_many_arguments)]
pub fn sf_prim(
    model: &SolidFluid,
    alpha_s: f64,
    rho_s: f64,
    rho_g: f64,
    u: f64,
    v: f64,
    p: f64,
) -> SVector<f64, 12> {
    let j = (rho_s / model.solid().reference_density()).cbrt();
    SVector::from([alpha_s, rho_s, rho_g, u, v, p, p, j, 0.0, 0.0, j, j])
}

/// The paper's copper projectile on a copper plate (spec §8.2), copper with
/// `sigma_Y = 600 MPa` and air, with sliding at solid–air faces (the swapped ghost fluid
/// when `ghost_fluid`).
pub fn copper_impact_model(ghost_fluid: bool) -> SolidFluid {
    let cu: Solid = presets::copper(600e6).unwrap();
    let air: Fluid = presets::air();
    SolidFluid::new(cu, air)
        .with_sliding(0.5, ghost_fluid.then_some(GhostFluid::Swapped))
        .unwrap()
}

/// The primitive state of that impact at the point `(x, y)` (m) of the 0.7 m square:
/// the plate at `x` in [0.30, 0.40], `y` in [0.10, 0.60], the projectile at `x` in
/// [0.199, 0.299], `y` in [0.30, 0.40] moving at 800 m/s along `x`, residual fractions
/// 1e-4, 1e5 Pa; with `x` and `y` swapped when `rotated` (the projectile moving along
/// `y`).
pub fn copper_impact_prim(model: &SolidFluid, x: f64, y: f64, rotated: bool) -> SVector<f64, 12> {
    let eps = 1e-4;
    let (x, y) = if rotated { (y, x) } else { (x, y) };
    let plate = (0.30..0.40).contains(&x) && (0.10..0.60).contains(&y);
    let projectile = (0.199..0.299).contains(&x) && (0.30..0.40).contains(&y);
    let (alpha, speed) = match (plate, projectile) {
        (true, _) => (1.0 - eps, 0.0),
        (_, true) => (1.0 - eps, 800.0),
        _ => (eps, 0.0),
    };
    let (u, v) = if rotated { (0.0, speed) } else { (speed, 0.0) };
    sf_prim(model, alpha, 8900.0, 1.0, u, v, 1e5)
}

/// That impact on `cells × cells` cells of the 0.7 m square: the grid and the states.
pub fn copper_impact_states(
    model: &SolidFluid,
    cells: usize,
    rotated: bool,
) -> (Grid2<f64>, Vec<<SolidFluid as Model<f64>>::State>) {
    let axis = Grid::new(0.0, 0.7, cells).unwrap();
    let grid = Grid2::new(axis, axis);
    let mut states = Vec::with_capacity(cells * cells);
    for j in 0..cells {
        for i in 0..cells {
            let (x, y) = grid.centre(i, j);
            states.push(state_of(model, &copper_impact_prim(model, x, y, rotated)));
        }
    }
    (grid, states)
}

/// The stored state of primitive variables.
pub fn state_of<M: Model<f64>>(model: &M, w: &M::Prim) -> M::State {
    model.state(&model.local(w).expect("valid primitive state"))
}

/// A simulation with pressure relaxation from a per-cell primitive function.
pub fn simulation<M, R>(
    model: M,
    riemann: R,
    grid: Grid<f64>,
    reconstruction: Reconstruction,
    cfl: f64,
    boundaries: [Boundary; 2],
    prim: impl Fn(f64) -> M::Prim,
) -> Simulation<f64, M, R, PressureRelaxation>
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    PressureRelaxation: solidfluid::relax::Relaxation<f64, M>,
{
    let states = (0..grid.cells())
        .map(|i| state_of(&model, &prim(grid.centre(i))))
        .collect();
    Simulation::new(
        model,
        riemann,
        PressureRelaxation::default(),
        grid,
        Settings {
            reconstruction,
            cfl,
            boundaries,
        },
        states,
    )
    .expect("valid simulation")
}

/// One CFL step, panicking on failure (tests only).
pub trait StepOnce {
    fn step_once(&mut self);
}

impl<M, R, X> StepOnce for Simulation<f64, M, R, X>
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: solidfluid::relax::Relaxation<f64, M>,
{
    fn step_once(&mut self) {
        self.advance(f64::INFINITY).expect("step");
    }
}
