//! Resetting the elastic memory of residual solid in fluid cells.

use super::Relaxation;
use crate::blocks::in_blocks;
use crate::eos::HydroEos;
use crate::model::{Model, SolidFluid};
use crate::real::{cube_root_of_normal, is_positive_normal};
use crate::shear::ShearEnergy;
use crate::{Real, StateError};
use nalgebra::SVector;

/// In cells where the solid is only a residual (`alpha_s < alpha_max`), replace the
/// cobasis by the unstrained one of the same solid density, `E = (rho_s/rho_s0)^(1/3) I`,
/// and let the shear energy that this releases become heat.
///
/// **Why.** The residual solid inside a fluid region has no mechanical meaning, but its
/// cobasis still follows the fluid's motion: where gas expands or shears strongly (behind
/// a solid receding from the gas) it accumulates a large elastic strain, and the
/// deviator `S ∝ mu` of that strain, weighted by `alpha_s`, leaks into the mixed cells at
/// the interface as spurious stress (velocity overshoots of the gas, tension in the
/// solid). A plastic solid does not need this: the plastic relaxation caps the deviator
/// on the yield surface. For a purely elastic solid next to a moving interface it is
/// needed.
///
/// Total energy is unchanged (the stored `rho E` is not touched); the phase energy keeps
/// its hydrodynamic part, so the next [`super::PressureRelaxation`] turns the released
/// shear energy into internal energy of the mixture. Apply it before the pressure
/// relaxation: `(ResidualSolidReset { .. }, PressureRelaxation::default())`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualSolidReset<T> {
    /// Solid volume fraction below which a cell's solid is treated as a residual.
    pub alpha_max: T,
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> Relaxation<T, SolidFluid<T, E, S>>
    for ResidualSolidReset<T>
{
    fn relax(
        &self,
        model: &SolidFluid<T, E, S>,
        s: &mut <SolidFluid<T, E, S> as Model<T>>::State,
        _dt: T,
    ) -> Result<(), StateError> {
        if !(s[5] < self.alpha_max) {
            return Ok(());
        }
        let z = T::zero();
        let released = model
            .solid()
            .shear()
            .plane_specific_energy(&SolidFluid::<T, E, S>::finger_of_state(s));
        let j = (s[0] / s[5] / model.solid().reference_density()).cube_root();
        s[6] = j;
        s[7] = z;
        s[8] = z;
        s[9] = j;
        s[10] = j;
        let mass = s[0];
        s[11] -= mass * released;
        Ok(())
    }

    /// The cells in blocks of 32, transposed into columns: the cube root and the shear
    /// energy of every cell without branches, written where the cell is reset and both
    /// had their exact path; `relax` redoes the reset cells where either had not. The
    /// same bits as `relax` (the test `batched_relaxations_give_the_scalar_bits`).
    #[inline(always)]
    fn relax_at(
        &self,
        model: &SolidFluid<T, E, S>,
        states: &mut [SVector<T, 13>],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        in_blocks(
            at,
            states,
            #[inline(always)]
            |states, i| states[i].data.0[0],
            #[inline(always)]
            |x| {
                let s = SVector::from(x);
                let (released, exact) = model
                    .solid()
                    .shear()
                    .plane_specific_energy_branchless(&SolidFluid::<T, E, S>::finger_of_state(&s));
                let ratio = s[0] / s[5] / model.solid().reference_density();
                let computed = [cube_root_of_normal(ratio), s[11] - s[0] * released];
                (computed, exact & is_positive_normal(ratio))
            },
            #[inline(always)]
            |states, i, outcome| {
                let s = &mut states[i];
                if !(s[5] < self.alpha_max) {
                    return Ok(());
                }
                match outcome {
                    Some([j, energy]) => {
                        let z = T::zero();
                        (s[6], s[7], s[8], s[9], s[10], s[11]) = (j, z, z, j, j, energy);
                        Ok(())
                    }
                    None => self.relax(model, s, dt).map_err(|e| (i, e)),
                }
            },
        )
    }

    /// The reset does not depend on the step.
    fn independent_of_dt(&self) -> bool {
        true
    }
}
