//! Mixture thermodynamics of a cell holding several phases at their own pressures.
//!
//! - [`mixture_pressure`]: the mixture EOS (paper eq. (57)), the common pressure of phases
//!   in pressure equilibrium that share the cell's hydrodynamic energy;
//! - [`equilibrate`] and [`equilibrate_two_stiffened_gases`]: the stiff pressure
//!   relaxation (eqs. (55)–(56)), which moves the volume fractions until the phase
//!   pressures are equal, by safeguarded Newton for any number of phases and in closed
//!   form for two stiffened gases.
//!
//! A phase is described by its EOS, its volume fraction `alpha_k` and its own density
//! `rho_k` ([`Phase`]); its partial density `alpha_k rho_k` is its mass per unit volume of
//! mixture.

mod equilibrium;

pub(crate) use equilibrium::equilibrate_two_stiffened_gases_test;
pub use equilibrium::{Equilibrium, equilibrate, equilibrate_two_stiffened_gases};

use crate::Real;
use crate::eos::HydroEos;

/// One phase of a mixture cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase<T, E> {
    /// The phase's hydrodynamic EOS.
    pub eos: E,
    /// Volume fraction `alpha_k` in `(0, 1]`.
    pub alpha: T,
    /// Phase density `rho_k` (kg m⁻³), not the partial density `alpha_k rho_k`.
    pub density: T,
}

/// The mixture EOS (paper eq. (57)): the common pressure `p` of phases in pressure
/// equilibrium whose hydrodynamic energies add up to `rho_e_hydro` (J m⁻³).
///
/// Each phase has `rho_k e_k = slope_k p + offset_k` ([`crate::eos::AffineEnergy`]), so
/// `rho e = sum_k alpha_k rho_k e_k` gives
///
/// ```text
/// p = (rho e - sum_k alpha_k offset_k) / sum_k alpha_k slope_k,
/// ```
///
/// which for stiffened gases is (57):
/// `p = (rho e - sum alpha_k gamma_k p_inf,k/(gamma_k - 1)) / sum alpha_k/(gamma_k - 1)`.
/// For a solid, `rho_e_hydro = rho E - rho |v|^2/2 - alpha_s rho_s e^e_s` (the shear energy
/// is taken out first; model spec §6.3).
///
/// The result is not checked: callers validate the state it produces.
pub fn mixture_pressure<T: Real, E: HydroEos<T>>(phases: &[Phase<T, E>], rho_e_hydro: T) -> T {
    let (mut slope, mut offset) = (T::zero(), T::zero());
    for ph in phases {
        let law = ph.eos.affine_energy(ph.density);
        slope += ph.alpha * law.slope;
        offset += ph.alpha * law.offset;
    }
    (rho_e_hydro - offset) / slope
}
