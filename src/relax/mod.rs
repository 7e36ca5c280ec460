//! Relaxation operators, applied cell by cell after each hyperbolic step (model spec
//! §7.1): first the plastic relaxation ([`PlasticRelaxation`]), then the stiff pressure
//! relaxation ([`PressureRelaxation`]).
//!
//! Operators compose as tuples, applied left to right: `()` does nothing and costs
//! nothing, `(a, b)` applies `a` then `b`.

mod plastic;
mod pressure;
mod reset;

pub use plastic::{
    PlasticRelaxation, PlasticVariant, Svd2, principal_deviator, stretches_for_deviator,
};
pub use pressure::{EquilibriumMethod, PressureRelaxation};
pub use reset::ResidualSolidReset;

use crate::model::Model;
use crate::{Real, StateError};

/// The relaxations of the paper's impact scenes, in the order they act after each step
/// (model spec §7.1): the residual-solid reset, the plastic relaxation, then the stiff
/// pressure equilibrium.
pub type ImpactRelaxations<T> = (
    ResidualSolidReset<T>,
    (PlasticRelaxation<T>, PressureRelaxation),
);

/// [`ImpactRelaxations`] with the reset below `alpha_s = 0.01`, instantaneous
/// plasticity and the closed-form pressure equilibrium: what the crate's impact examples
/// (Wilkins, the plate impact, the Taylor bar, the disc perforation) use.
///
/// The plastic relaxation skips the cells below the same `alpha_s = 0.01`: the reset has
/// just given them the isotropic cobasis `j I`, whose deviator is zero, so the projection
/// would compute the SVD and return them unchanged. Skipping them gives the same bits.
pub fn impact_relaxations<T: Real>() -> ImpactRelaxations<T> {
    let residual = T::lit(0.01);
    (
        ResidualSolidReset {
            alpha_max: residual,
        },
        (
            PlasticRelaxation::instantaneous_from(residual),
            PressureRelaxation::default(),
        ),
    )
}

/// A relaxation operator acting on one cell's stored state over a time step `dt`.
pub trait Relaxation<T: Real, M: Model<T>>: Clone + std::fmt::Debug + Send + Sync {
    /// Relaxes `state` in place; on error the state may be partly modified (the driver
    /// keeps its own copy of the last good state).
    fn relax(&self, model: &M, state: &mut M::State, dt: T) -> Result<(), StateError>;

    /// Whether [`Relaxation::relax`] is a function of the state alone, not of `dt`
    /// (default: false). The drivers then remember each cell's last input and result and
    /// give a cell whose input is bit for bit the last one the last result, which is what
    /// relaxing it again would compute: undisturbed regions are not relaxed again. True
    /// for the instantaneous operators (pressure equilibrium, residual reset,
    /// instantaneous plasticity), false for the finite-rate plastic variants.
    fn independent_of_dt(&self) -> bool {
        false
    }
}

impl<T: Real, M: Model<T>> Relaxation<T, M> for () {
    #[inline]
    fn relax(&self, _model: &M, _state: &mut M::State, _dt: T) -> Result<(), StateError> {
        Ok(())
    }

    fn independent_of_dt(&self) -> bool {
        true
    }
}

impl<T: Real, M: Model<T>, A: Relaxation<T, M>, B: Relaxation<T, M>> Relaxation<T, M> for (A, B) {
    #[inline]
    fn relax(&self, model: &M, state: &mut M::State, dt: T) -> Result<(), StateError> {
        self.0.relax(model, state, dt)?;
        self.1.relax(model, state, dt)
    }

    fn independent_of_dt(&self) -> bool {
        self.0.independent_of_dt() && self.1.independent_of_dt()
    }
}
