//! The axisymmetric geometry of the 2D driver: `x` is the axis, `y` the radius `r >= 0`,
//! and the radial sweeps add the cylindrical geometric sources (model spec §7.5; derived
//! and checked in `docs/axisymmetric.md`).
//!
//! After the sweep of a radial line, cell `j` at radius `r_j` (its centre, `> 0`) gets
//!
//! ```text
//! V_j <- V_j + dt / r_j * s_j,      s_j = Model::axisymmetric_source(V_j^0, (F_{j-1/2} + F_{j+1/2}) / 2)   (D1)
//! ```
//!
//! with `V_j^0` the cell's validated state at the start of the sweep and `F_{j±1/2}` the
//! face fluxes the sweep used. For the masses, the axial momentum and the total energy
//! this is exactly the finite-volume scheme of the `r`-weighted form
//! `d_t(r U) + d_r(r F_r) = 0` with face areas `r_{j±1/2}`, since
//! `(F_- - F_+)/dr - (F_- + F_+)/(2 r_j) = (r_{j-1/2} F_- - r_{j+1/2} F_+)/(r_j dr)`:
//! they are conserved to round-off in `2 pi sum r_j dx dr U_j`
//! ([`super::PlaneSimulation::totals`]). The hoop cobasis and the transport part of the
//! phase energies take the mean face flux as well, so that their radial transport is the
//! same `r`-weighted finite volume as the masses' (with cell values there, the specific
//! energies and `det E` drift from the masses near the axis: `docs/axisymmetric.md` §6).
//! A uniform state at rest or in axial motion stays so bit for bit.

use super::{Boundary, Grid2, PlaneBoundaries};
use crate::model::Model;
use crate::{Error, Real, Result};

/// The geometry of a 2D run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Geometry {
    /// Plane strain in `(x, y)`: no geometric source.
    #[default]
    Planar,
    /// Axisymmetric in `(x, r)`: the grid's `x` is the axis, its `y` the radius (the grid
    /// must start at `r_min >= 0`; at `r_min = 0` the `y_min` side is the axis and must
    /// be a wall, `Wall::Slip` being the symmetry condition). `u` is the axial velocity,
    /// `v` the radial one; stored quantities are per unit volume, and
    /// [`super::PlaneSimulation::totals`] integrates over the volume `2 pi r dx dr`.
    Axisymmetric,
}

/// The cell-centre radii `r_j` of an axisymmetric run (`None` for a planar one: a
/// planar run holds nothing and does no source work), after checking the grid and
/// boundaries.
///
/// # Errors
/// [`Error::InvalidParameter`] for `r_min < 0`, a periodic radial boundary, or a
/// `y_min` side that is not a wall at `r_min = 0`.
pub(crate) fn radii<T: Real>(
    geometry: Geometry,
    grid: &Grid2<T>,
    boundaries: &PlaneBoundaries,
) -> Result<Option<Vec<T>>> {
    if geometry == Geometry::Planar {
        return Ok(None);
    }
    let r_min = grid.y.x_min();
    if r_min < T::zero() {
        return Err(Error::invalid_parameter(
            "r_min (y_min)",
            r_min,
            "must be >= 0 in the axisymmetric geometry, where y is the radius",
        ));
    }
    let [lo, hi] = boundaries.y;
    if lo == Boundary::Periodic || hi == Boundary::Periodic {
        return Err(Error::invalid_parameter(
            "boundary_y",
            "Periodic",
            "a radial boundary cannot be periodic in the axisymmetric geometry",
        ));
    }
    if r_min == T::zero() && !matches!(lo, Boundary::Wall(_)) {
        return Err(Error::invalid_parameter(
            "boundary_y_min",
            format!("{lo:?}"),
            "must be a wall at the axis r = 0 in the axisymmetric geometry \
             (Wall(Slip) is the symmetry condition)",
        ));
    }
    Ok(Some(
        (0..grid.y.cells()).map(|j| grid.y.centre(j)).collect(),
    ))
}

/// Adds `dt / r_j * s_j` (D1) to the swept radial line `next`, from the line's
/// validated states at the start of the sweep, `start`, and the mean face fluxes
/// `mean_flux(j)`.
pub(crate) fn add_sources<T: Real, M: Model<T>>(
    model: &M,
    next: &mut [M::State],
    start: &[M::Local],
    mean_flux: impl Fn(usize) -> M::State,
    radii: &[T],
    dt: T,
) {
    for (j, (v, l)) in next.iter_mut().zip(start).enumerate() {
        *v = *v + model.axisymmetric_source(l, &mean_flux(j)) * (dt / radii[j]);
    }
}
