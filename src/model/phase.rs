//! Per-phase pieces shared by the two-phase models.

use super::Vector;
use crate::eos::HydroEos;
use crate::material::hugoniot::{PhaseJump, phase_hugoniot_pressure_test};
use crate::{Real, StateError};

/// Star specific internal energy `e*_k` of one phase across an outer HLLC wave: the phase
/// Hugoniot (47) in closed form ([`crate::material::hugoniot::phase_hugoniot_pressure`]),
/// plus the star shear energy.
///
/// Guard (model spec §3.4): where the Hugoniot has no admissible pressure (a compression
/// beyond the EOS limit, or `p* <= floor`, e.g. residual solid in strongly compressed
/// gas), the phase follows its isentrope from `(rho, p)` instead. These energies only
/// predict the volume fractions and are reset by the pressure relaxation, so the guard
/// does not touch conservation.
pub(crate) fn star_energy<T: Real, E: HydroEos<T>>(
    eos: &E,
    jump: &PhaseJump<T>,
    rho: T,
    p: T,
) -> T {
    let (e, on_hugoniot) = hugoniot_star_energy(eos, jump);
    if on_hugoniot {
        return e;
    }
    let rho_star = jump.volume_star.recip();
    eos.internal_energy(rho_star, eos.isentropic_pressure(rho, p, rho_star))
        + jump.shear_energy_star
}

/// [`star_energy`] on the Hugoniot, without a branch (for the batched HLLC): the energy,
/// and whether the Hugoniot has an admissible pressure, where it is `star_energy`'s.
#[inline(always)]
pub(crate) fn hugoniot_star_energy<T: Real, E: HydroEos<T>>(
    eos: &E,
    jump: &PhaseJump<T>,
) -> (T, bool) {
    let rho_star = jump.volume_star.recip();
    let (p_star, exists) = phase_hugoniot_pressure_test(eos, jump);
    (
        eos.internal_energy(rho_star, p_star) + jump.shear_energy_star,
        exists & eos.is_admissible(rho_star, p_star),
    )
}

/// The jump of a fluid phase (no shear) of density `rho`, pressure `p` and specific
/// energy `e`, compressed by `compression = rho*/rho`.
#[inline]
pub(crate) fn fluid_jump<T: Real>(rho: T, p: T, e: T, compression: T) -> PhaseJump<T> {
    PhaseJump {
        volume: rho.recip(),
        volume_star: (rho * compression).recip(),
        energy: e,
        shear_energy_star: T::zero(),
        s11_star: T::zero(),
        sigma11: -p,
        theta: T::zero(),
        s12_star: T::zero(),
        sigma12: T::zero(),
    }
}

/// Checks a volume fraction lies in `(0, 1)`.
#[inline]
pub(crate) fn check_fraction<T: Real>(name: &'static str, alpha: T) -> Result<(), StateError> {
    if alpha > T::zero() && alpha < T::one() {
        Ok(())
    } else {
        Err(StateError::new(
            name,
            alpha.to_f64_lossy(),
            "must lie in (0, 1)",
        ))
    }
}

/// Checks a (partial) density is positive and finite.
#[inline]
pub(crate) fn check_positive<T: Real>(name: &'static str, x: T) -> Result<(), StateError> {
    if x.is_finite() && x > T::zero() {
        Ok(())
    } else {
        Err(StateError::new(
            name,
            x.to_f64_lossy(),
            "must be positive and finite",
        ))
    }
}

/// Checks a velocity component is finite.
#[inline]
pub(crate) fn check_finite<T: Real>(name: &'static str, x: T) -> Result<(), StateError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(StateError::new(name, x.to_f64_lossy(), "must be finite"))
    }
}

/// Checked pressure of a phase from its density and hydrodynamic energy, naming the phase.
#[inline]
pub(crate) fn phase_pressure<T: Real, E: HydroEos<T>>(
    eos: &E,
    name: &'static str,
    rho: T,
    e_hydro: T,
) -> Result<T, StateError> {
    eos.try_pressure(rho, e_hydro).map_err(|mut err| {
        err.variable = name.into();
        err
    })
}

/// `(rho, rho u, rho v)` of a two-phase stored state, whose first five components are
/// `alpha_1 rho_1, alpha_2 rho_2, rho u, rho v, rho E` in both two-phase models.
#[inline]
pub(crate) fn two_phase_momenta<T: Real, S: Vector<T>>(s: &S) -> (T, T, T) {
    (s[0] + s[1], s[2], s[3])
}

/// A two-phase stored state with tangential velocity `v`, at fixed density and internal
/// energy (same layout as [`two_phase_momenta`]).
#[inline]
pub(crate) fn two_phase_with_tangential_velocity<T: Real, S: Vector<T>>(s: &S, v: T) -> S {
    let rho = s[0] + s[1];
    let mut out = *s;
    out[4] = s[4] + T::lit(0.5) * (rho * v * v - s[3] * s[3] / rho);
    out[3] = rho * v;
    out
}

/// The conserved components `0..5` of [`Model::axisymmetric_source`](super::Model::axisymmetric_source)
/// in the two-phase layouts (masses, normal and tangential momentum, energy): `-flux`,
/// except `-radial` in the normal (radial) momentum; the other components are zero.
#[inline]
pub(crate) fn two_phase_axisymmetric_source<T: Real, S: Vector<T>>(flux: &S, radial: T) -> S {
    let mut s = S::zeros();
    for k in [0, 1, 3, 4] {
        s[k] = -flux[k];
    }
    s[2] = -radial;
    s
}
