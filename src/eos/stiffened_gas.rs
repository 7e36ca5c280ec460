//! The stiffened gas (paper eqs. (11), (32), (33)).

use super::{AffineEnergy, HydroEos};
use crate::error::check_param;
use crate::{Real, Result};

/// Stiffened-gas EOS `p = (gamma - 1) rho e - gamma p_inf`.
///
/// ```text
/// rho e = (p + gamma p_inf)/(gamma - 1),    c^2 = gamma (p + p_inf)/rho
/// ```
///
/// The ideal gas is the case `p_inf = 0` ([`StiffenedGas::ideal`]). Its entropy form (paper
/// eq. (11)), `e = A exp((eta - eta_0)/c_v) rho^(gamma-1)/(gamma-1) + p_inf/rho`, gives the
/// isentropes `(p + p_inf) rho^-gamma = const`. Admissible states have `p + p_inf > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffenedGas<T = f64> {
    gamma: T,
    p_inf: T,
    /// The affine law `rho e = slope p + offset`, the same at every density: kept, so
    /// that the Hugoniots and relaxations that ask for it take no division.
    law: AffineEnergy<T>,
}

impl<T: Real> StiffenedGas<T> {
    /// A stiffened gas with adiabatic exponent `gamma` (> 1) and stiffness `p_inf` (Pa, >= 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `gamma` or
    /// `p_inf` if it is out of range or not finite.
    pub fn new(gamma: T, p_inf: T) -> Result<Self> {
        check_param("gamma", gamma, gamma > T::one(), "must be greater than 1")?;
        check_param("p_inf", p_inf, p_inf >= T::zero(), "must be non-negative")?;
        Ok(Self::of(gamma, p_inf))
    }

    fn of(gamma: T, p_inf: T) -> Self {
        let slope = (gamma - T::one()).recip();
        StiffenedGas {
            gamma,
            p_inf,
            law: AffineEnergy {
                slope,
                offset: gamma * p_inf * slope,
            },
        }
    }

    /// The ideal gas `p = (gamma - 1) rho e`.
    ///
    /// # Errors
    /// As [`StiffenedGas::new`].
    pub fn ideal(gamma: T) -> Result<Self> {
        Self::new(gamma, T::zero())
    }

    /// Constructor for the crate's presets, whose constants are known to be valid.
    pub(crate) fn preset(gamma: f64, p_inf: f64) -> Self {
        debug_assert!(gamma > 1.0 && p_inf >= 0.0);
        Self::of(T::lit(gamma), T::lit(p_inf))
    }

    /// Adiabatic exponent `gamma` (dimensionless).
    #[inline]
    pub fn gamma(&self) -> T {
        self.gamma
    }

    /// Stiffness pressure `p_inf` (Pa).
    #[inline]
    pub fn p_inf(&self) -> T {
        self.p_inf
    }
}

impl<T: Real> HydroEos<T> for StiffenedGas<T> {
    #[inline]
    fn pressure(&self, rho: T, e: T) -> T {
        (self.gamma - T::one()) * rho * e - self.gamma * self.p_inf
    }

    #[inline]
    fn internal_energy(&self, rho: T, p: T) -> T {
        (p + self.gamma * self.p_inf) / ((self.gamma - T::one()) * rho)
    }

    #[inline]
    fn sound_speed_sq(&self, rho: T, p: T) -> T {
        self.gamma * (p + self.p_inf) / rho
    }

    /// `K = gamma (p + p_inf)`, without the density.
    #[inline]
    fn bulk_modulus(&self, _rho: T, p: T) -> T {
        self.gamma * (p + self.p_inf)
    }

    #[inline]
    fn pressure_floor(&self, _rho: T) -> T {
        -self.p_inf
    }

    #[inline]
    fn affine_energy(&self, _rho: T) -> AffineEnergy<T> {
        self.law
    }

    /// Closed form of (55): with `e = (p + gamma p_inf) v/(gamma - 1)`,
    /// `v_f/v_i - 1 = (p_i - p_f) / (gamma (p_f + p_inf))` and its derivative
    /// `-(p_i + p_inf) / (gamma (p_f + p_inf)^2)`.
    #[inline]
    fn relaxed_expansion(&self, _rho_i: T, p_i: T, p_f: T) -> (T, T) {
        let q = p_f + self.p_inf;
        let gq = self.gamma * q;
        ((p_i - p_f) / gq, -(p_i + self.p_inf) / (gq * q))
    }

    #[inline]
    fn isentropic_pressure(&self, rho_ref: T, p_ref: T, rho: T) -> T {
        (p_ref + self.p_inf) * (rho / rho_ref).powf(self.gamma) - self.p_inf
    }
}
