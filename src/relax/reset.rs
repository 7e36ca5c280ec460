//! Resetting the elastic memory of residual solid in fluid cells.

use super::{Relaxation, relax_in_blocks};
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
    /// energy of every cell without branches, the reset cobasis and energy selected
    /// where the cell is reset (the others keep their components); `relax` redoes the
    /// reset cells where either had not its exact path. The same bits as `relax` (the
    /// test `batched_relaxations_give_the_scalar_bits`).
    #[inline(always)]
    fn relax_at(
        &self,
        model: &SolidFluid<T, E, S>,
        states: &mut [SVector<T, 13>],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        let cells = (model, states, at, dt);
        relax_in_blocks(
            self,
            cells,
            [6, 7, 8, 9, 10, 11],
            #[inline(always)]
            |s| {
                let shear = model.solid().shear();
                let g = SolidFluid::<T, E, S>::finger_of_state(&s);
                let (released, exact) = shear.plane_specific_energy_branchless(&g);
                let ratio = s[0] / s[5] / model.solid().reference_density();
                let (j, z) = (cube_root_of_normal(ratio), T::zero());
                let reset = [j, z, z, j, j, s[11] - s[0] * released];
                // A cell above `alpha_max` keeps its components, as `relax` leaves it.
                let reset_here = s[5] < self.alpha_max;
                // The same selects as an array built by `array::from_fn` or by a closure
                // per component, but only in this form does LLVM vectorize the kernel's
                // loop (`docs/performance.md`, change 32).
                let mut out = s;
                for (k, v) in (6..12).zip(reset) {
                    out[k] = if reset_here { v } else { s[k] };
                }
                let values = [out[6], out[7], out[8], out[9], out[10], out[11]];
                (values, !reset_here | (exact & is_positive_normal(ratio)))
            },
        )
    }

    /// The reset does not depend on the step.
    fn independent_of_dt(&self) -> bool {
        true
    }
}
