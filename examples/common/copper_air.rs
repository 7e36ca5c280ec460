//! Copper bodies in air, as the impact examples set them up (model spec §8.2–8.4): the
//! paper's densities, the initial pressure, and the state of a cell that a body covers
//! in part.
#![allow(dead_code)]

use nalgebra::SVector;
use solidfluid::model::{Model, SolidFluid};
use solidfluid::{Error, Result};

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
