//! Copper bodies in air, as the impact examples set them up (model spec §8.2–8.4): the
//! paper's densities, the initial pressure, the state of a cell that a body covers in
//! part, and a scene's parts before it becomes a simulation, on one process or as one
//! rank's slab.
#![allow(dead_code)]

use nalgebra::SVector;
use solidfluid::model::{Model, SolidFluid};
use solidfluid::parallel::{Communicator, Decomposition};
use solidfluid::relax::{ImpactRelaxations, impact_relaxations};
use solidfluid::riemann::Hllc;
use solidfluid::scheme::{Grid2, PlaneSettings, PlaneSimulation};
use solidfluid::{Error, Result};
use std::sync::Arc;

/// The relaxations of the paper's impact scenes.
pub type Relax = ImpactRelaxations<f64>;
/// The simulation of an impact scene.
pub type Sim = PlaneSimulation<f64, SolidFluid, Hllc, Relax>;
/// The stored state of a cell.
pub type State = <SolidFluid as Model<f64>>::State;

/// An impact scene: its model, grid, settings and the states of every cell (row-major,
/// `x` fastest).
pub struct Scene {
    /// Copper and air, with sliding.
    pub model: SolidFluid,
    /// The grid.
    pub grid: Grid2<f64>,
    /// The numerics, boundaries and geometry.
    pub settings: PlaneSettings<f64>,
    /// Every cell's state at `t = 0`.
    pub states: Vec<State>,
}

impl Scene {
    /// The scene's simulation on one process.
    pub fn simulation(self) -> Result<Sim> {
        let relax = impact_relaxations();
        PlaneSimulation::new(
            self.model,
            Hllc,
            relax,
            self.grid,
            self.settings,
            self.states,
        )
    }

    /// This rank's part of the scene over the ranks of `comm`: the slabs (`rows` per
    /// rank, or as equal as can be) and the simulation of this rank's slab. Collective.
    pub fn distributed(
        &self,
        comm: Arc<dyn Communicator>,
        rows: Option<Vec<usize>>,
    ) -> Result<(Decomposition, Sim)> {
        let (nx, ny) = self.grid.cells();
        let d = match rows {
            Some(rows) => Decomposition::new(comm, rows)?,
            None => Decomposition::even(comm, ny)?,
        };
        let owned = d.owned(d.rank());
        let mine = self.states[nx * owned.start..nx * owned.end].to_vec();
        let (model, relax) = (self.model, impact_relaxations());
        let sim = PlaneSimulation::new_distributed(
            model,
            Hllc,
            relax,
            self.grid,
            self.settings,
            d.clone(),
            mine,
        )?;
        Ok((d, sim))
    }
}

/// Initial pressure everywhere (Pa).
pub const P0: f64 = 1e5;
/// Copper's density at rest (kg/m³).
pub const RHO_CU: f64 = 8900.0;
/// Air's density (kg/m³).
pub const RHO_AIR: f64 = 1.0;

/// The state of a cell whose area is covered by copper in the fraction `covered`, of
/// which the fraction `moving` moves at `speed` along `x` (m/s) and the rest is at rest,
/// the remainder being air at rest; volume fractions kept within `[residual,
/// 1 - residual]`, the cell moving at its content's mass-weighted velocity, unstrained,
/// at [`P0`].
///
/// # Errors
/// [`Error::InvalidParameter`] for a `residual` outside `(0, 1/2]`; as [`Model::local`]
/// otherwise (for non-finite fractions or speed).
pub fn cell(
    model: &SolidFluid,
    covered: f64,
    moving: f64,
    speed: f64,
    residual: f64,
) -> Result<<SolidFluid as Model<f64>>::State> {
    if !(residual > 0.0 && residual <= 0.5) {
        return Err(Error::invalid_parameter(
            "residual",
            residual,
            "must lie in (0, 1/2]",
        ));
    }
    let solid = covered.clamp(residual, 1.0 - residual);
    let u = speed * RHO_CU * moving / (RHO_CU * solid + RHO_AIR * (1.0 - solid));
    let w = SVector::from([
        solid, RHO_CU, RHO_AIR, u, 0.0, P0, P0, 1.0, 0.0, 0.0, 1.0, 1.0,
    ]);
    Ok(model.state(&model.local(&w)?))
}
