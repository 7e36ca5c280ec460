//! Hydrodynamic equations of state: the pressure part of each phase's energy.
//!
//! A phase's specific internal energy is split as `e = e^h(rho, eta) + e^e(G)` (paper
//! eq. (10)): the hydrodynamic part `e^h`, described here, and, for a solid, the shear
//! part `e^e` of [`crate::shear`]. The hydrodynamic EOS alone fixes the pressure `p` and
//! the (bulk) sound speed `c`; the shear part never enters them (model spec §2.5).
//!
//! # The Mie–Grüneisen form
//! Every EOS of this crate has the Mie–Grüneisen form: at fixed density the internal
//! energy per unit volume is affine in pressure,
//!
//! ```text
//! rho e = slope(rho) * p + offset(rho)          (slope = 1 / Gruneisen coefficient)
//! ```
//!
//! ([`AffineEnergy`]). This is what makes the mixture EOS (57), the phase Hugoniots (47)
//! and the stiff pressure relaxation (55)–(56) solvable with at most one scalar root per
//! cell, so the trait asks for it directly instead of hiding it behind a generic solve.
//!
//! Units: density kg m⁻³, specific energy J kg⁻¹, pressure Pa, speeds m s⁻¹.

mod stiffened_gas;

pub use stiffened_gas::StiffenedGas;

use crate::real::all_finite;
use crate::{Real, StateError};
use std::fmt::Debug;

/// Internal energy per unit volume as an affine function of pressure at fixed density:
/// `rho e = slope * p + offset` (J m⁻³).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineEnergy<T> {
    /// `d(rho e)/dp` at fixed density (dimensionless): `1/(gamma - 1)` for a stiffened gas.
    pub slope: T,
    /// `rho e` at zero pressure (J m⁻³): `gamma p_inf/(gamma - 1)` for a stiffened gas.
    pub offset: T,
}

impl<T: Real> AffineEnergy<T> {
    /// `rho e` at pressure `p`.
    #[inline]
    pub fn energy_per_volume(&self, p: T) -> T {
        self.slope * p + self.offset
    }

    /// The pressure at which the energy per unit volume is `rho_e`.
    #[inline]
    pub fn pressure(&self, rho_e: T) -> T {
        (rho_e - self.offset) / self.slope
    }
}

/// A hydrodynamic equation of state `p(rho, e)` of Mie–Grüneisen form.
///
/// The required methods are the raw formulas, evaluated without checks: they are what the
/// solvers call in their inner loops, on states already validated. The provided `try_*`
/// methods check their input and output and return a [`StateError`] naming the variable.
///
/// A state `(rho, p)` is *admissible* when `rho > 0`, both are finite and
/// `p > pressure_floor(rho)` (for a stiffened gas `p + p_inf > 0`); only then is the squared
/// sound speed positive.
pub trait HydroEos<T: Real>: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// Pressure `p(rho, e)` (Pa) from density (kg m⁻³) and specific internal energy (J kg⁻¹).
    fn pressure(&self, rho: T, e: T) -> T;

    /// Specific internal energy `e(rho, p)` (J kg⁻¹): the inverse of [`HydroEos::pressure`].
    fn internal_energy(&self, rho: T, p: T) -> T;

    /// Squared isentropic sound speed `c^2 = (dp/drho)_s` (m² s⁻²) at `(rho, p)`.
    fn sound_speed_sq(&self, rho: T, p: T) -> T;

    /// The pressure below which the state is not admissible at density `rho`
    /// (`-p_inf` for a stiffened gas).
    fn pressure_floor(&self, rho: T) -> T;

    /// The affine law `rho e = slope * p + offset` at density `rho` (see the module doc).
    fn affine_energy(&self, rho: T) -> AffineEnergy<T>;

    /// Stiff pressure relaxation of one phase (paper eq. (55) with `p_I = p_f`).
    ///
    /// Starting from density `rho_i` (kg m⁻³) and pressure `p_i`, the phase follows
    /// `de + p_f dv = 0` until its pressure is `p_f`. Returns its relative expansion
    /// `v_f/v_i - 1` and the derivative of that with respect to `p_f` (negative, Pa⁻¹).
    /// The expansion, not `v_f`, is returned so that a mild relaxation keeps its relative
    /// accuracy instead of being a small difference of numbers near 1.
    fn relaxed_expansion(&self, rho_i: T, p_i: T, p_f: T) -> (T, T);

    /// Pressure at density `rho` on the isentrope through `(rho_ref, p_ref)`.
    fn isentropic_pressure(&self, rho_ref: T, p_ref: T, rho: T) -> T;

    /// Isentropic bulk modulus `K = rho c^2` (Pa) at `(rho, p)`. Mixtures add
    /// `alpha_k K_k` and divide once by the mixture density (`sum_k Y_k c_k^2 =
    /// sum_k alpha_k K_k / rho`), where adding `Y_k c_k^2` takes a division per phase.
    /// The default multiplies [`HydroEos::sound_speed_sq`] back; override it where `K`
    /// has a closed form.
    #[inline]
    fn bulk_modulus(&self, rho: T, p: T) -> T {
        rho * self.sound_speed_sq(rho, p)
    }

    /// Sound speed `c` (m s⁻¹); `NaN` for an inadmissible state.
    #[inline]
    fn sound_speed(&self, rho: T, p: T) -> T {
        self.sound_speed_sq(rho, p).sqrt()
    }

    /// Whether `(rho, p)` is an admissible state (see the trait doc).
    #[inline]
    fn is_admissible(&self, rho: T, p: T) -> bool {
        // `&`, not `&&`: no branches, for the vectorized loops that call it.
        (rho > T::zero()) & (p > self.pressure_floor(rho)) & all_finite([rho, p])
    }

    /// Checked [`HydroEos::pressure`]: rejects a non-positive or non-finite density, a
    /// non-finite energy, and an energy too low for an admissible pressure.
    fn try_pressure(&self, rho: T, e: T) -> Result<T, StateError> {
        check_density(rho)?;
        if !e.is_finite() {
            return Err(StateError::new(
                "specific internal energy",
                e.to_f64_lossy(),
                "must be finite",
            ));
        }
        let p = self.pressure(rho, e);
        check_pressure(self, rho, p)?;
        Ok(p)
    }

    /// Checked [`HydroEos::internal_energy`]: requires an admissible `(rho, p)`.
    fn try_internal_energy(&self, rho: T, p: T) -> Result<T, StateError> {
        check_density(rho)?;
        check_pressure(self, rho, p)?;
        Ok(self.internal_energy(rho, p))
    }

    /// Checked [`HydroEos::sound_speed`]: requires an admissible `(rho, p)`.
    fn try_sound_speed(&self, rho: T, p: T) -> Result<T, StateError> {
        self.try_sound_speed_sq(rho, p).map(T::sqrt)
    }

    /// Checked [`HydroEos::sound_speed_sq`]: requires an admissible `(rho, p)`. The
    /// mixture models add squared speeds, so they take one square root per state
    /// instead of one per phase.
    fn try_sound_speed_sq(&self, rho: T, p: T) -> Result<T, StateError> {
        check_density(rho)?;
        check_pressure(self, rho, p)?;
        Ok(self.sound_speed_sq(rho, p))
    }
}

fn check_density<T: Real>(rho: T) -> Result<(), StateError> {
    if rho.is_finite() && rho > T::zero() {
        Ok(())
    } else {
        Err(StateError::new(
            "density",
            rho.to_f64_lossy(),
            "must be positive and finite",
        ))
    }
}

fn check_pressure<T: Real, E: HydroEos<T>>(eos: &E, rho: T, p: T) -> Result<(), StateError> {
    if p.is_finite() && p > eos.pressure_floor(rho) {
        Ok(())
    } else {
        Err(StateError::new(
            "pressure",
            p.to_f64_lossy(),
            "must be finite and above the EOS pressure floor (p + p_inf > 0)",
        ))
    }
}
