//! Elastic shocks in uniaxial strain and the Hugoniot elastic limit (HEL) of the model.
//!
//! A solid at rest, unstrained, at `(rho_0, p_0)` is compressed by a planar shock along
//! `x` with compression `j = rho/rho_0 > 1`. Behind the shock the cobasis is
//! `E = diag(j, 1, 1)`, so `G = diag(j^2, 1, 1)` (model spec §9.3). The state behind the
//! shock follows from the Rankine–Hugoniot relations of system (31):
//!
//! ```text
//! mass      u = D (1 - 1/j)
//! momentum  sigma_0 - sigma_11 = rho_0 D u = rho_0 D^2 (1 - 1/j)
//! energy    e - e_0 = 1/2 (v - v_0)(sigma_11 + sigma_0)      (paper eq. (47), no shear term)
//! ```
//!
//! with `sigma_11 = -p + S_11`, `e = e^h(rho, p) + e^e(G)`. Because `rho e^h` is affine in
//! `p` ([`crate::eos::AffineEnergy`]) the energy relation is linear in `p`:
//!
//! ```text
//! p (slope v + (v - v_0)/2) = e_0 - e^e - offset v + (v - v_0)(S_11 - p_0)/2 .
//! ```
//!
//! The HEL is the elastic shock whose deviator reaches the yield surface,
//! `S:S = 2/3 sigma_Y^2`. For the paper's energy this is `mu j Delta(j) = sigma_Y` with
//! `Delta = j^(8/3) - j^(4/3) - j^(-4/3) + j^(-2/3)`, but the code below only uses the
//! [`ShearEnergy`] trait, so it holds for any shear law. The derivation is in
//! `docs/model.md`.

use super::Solid;
use crate::eos::HydroEos;
use crate::roots::{Bracket, Evaluation, Tolerance, safeguarded_newton};
use crate::shear::ShearEnergy;
use crate::tensor::double_dot;
use crate::{Error, Real, Result, StateError};
use nalgebra::Matrix3;

/// The state behind a planar elastic shock running into a solid at rest (SI units; speeds
/// relative to the undisturbed material).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticShock<T = f64> {
    /// Compression `j = rho/rho_0`.
    pub compression: T,
    /// Density behind the shock (kg m⁻³).
    pub density: T,
    /// Hydrodynamic pressure behind the shock (Pa).
    pub pressure: T,
    /// Normal stress `sigma_11 = -p + S_11` behind the shock (Pa, negative in compression).
    pub sigma11: T,
    /// Deviatoric stress component `S_11` behind the shock (Pa).
    pub s11: T,
    /// Von Mises norm `sqrt(3/2 S:S)` behind the shock (Pa).
    pub von_mises: T,
    /// Shock speed `D` (m s⁻¹).
    pub shock_speed: T,
    /// Particle velocity `u` behind the shock (m s⁻¹).
    pub particle_velocity: T,
}

/// The Hugoniot elastic limit: the strongest elastic shock, on the yield surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticLimit<T = f64> {
    /// The elastic shock at yield (finite strain, exact for the model).
    pub shock: ElasticShock<T>,
    /// The small-strain estimate `|sigma_HEL| = sigma_Y (K + 4/3 mu)/(2 mu)` (Pa, positive).
    pub small_strain_stress: T,
}

/// The elastic shock of compression `j > 1` into `solid` at rest at `(rho_0, p0)`.
///
/// # Errors
/// [`Error::InvalidParameter`] for `j <= 1` or an inadmissible `p0`;
/// [`Error::NonPhysicalState`] if `j` is beyond what the EOS allows (the Hugoniot has no
/// admissible pressure there).
pub fn elastic_shock<T, E, S>(solid: &Solid<T, E, S>, p0: T, j: T) -> Result<ElasticShock<T>>
where
    T: Real,
    E: HydroEos<T>,
    S: ShearEnergy<T>,
{
    if !(j.is_finite() && j > T::one()) {
        return Err(Error::invalid_parameter(
            "compression",
            j,
            "must be finite and greater than 1",
        ));
    }
    let rho0 = solid.reference_density();
    let eos = solid.eos();
    let e0 = eos
        .try_internal_energy(rho0, p0)
        .map_err(|_| Error::invalid_parameter("p0", p0, "not an admissible pressure at rho_0"))?;
    let v0 = rho0.recip();
    let rho = rho0 * j;
    let v = v0 / j;
    let (ee, s) = solid.shear().energy_and_stress(rho, &uniaxial_finger(j));
    let s11 = s[(0, 0)];
    let p = phase_hugoniot_pressure(
        eos,
        &PhaseJump {
            volume: v0,
            volume_star: v,
            energy: e0,
            shear_energy_star: ee,
            s11_star: s11,
            sigma11: -p0,
            theta: T::zero(),
            s12_star: T::zero(),
            sigma12: T::zero(),
        },
    )
    .unwrap_or(T::nan());
    if !eos.is_admissible(rho, p) {
        return Err(StateError::new(
            "pressure",
            p.to_f64_lossy(),
            "no admissible elastic Hugoniot state at this compression",
        )
        .into());
    }
    let sigma11 = -p + s11;
    let strain = T::one() - j.recip();
    let shock_speed = ((-p0 - sigma11) / (rho0 * strain)).sqrt();
    Ok(ElasticShock {
        compression: j,
        density: rho,
        pressure: p,
        sigma11,
        s11,
        von_mises: (T::lit(1.5) * double_dot(&s, &s)).sqrt(),
        shock_speed,
        particle_velocity: shock_speed * strain,
    })
}

/// The Hugoniot elastic limit of `solid` at rest at `(rho_0, p0)`: the elastic shock with
/// `S:S = 2/3 sigma_Y^2`, found by safeguarded Newton on the compression `j`.
///
/// # Errors
/// [`Error::InvalidParameter`] if the solid has no yield strength or no shear modulus;
/// [`Error::NonPhysicalState`] if `p0` is inadmissible, or if the yield point lies beyond
/// the EOS's compression limit (a yield strength too large for the EOS);
/// [`Error::NoConvergence`] if no yield point is found at all.
pub fn elastic_limit<T, E, S>(solid: &Solid<T, E, S>, p0: T) -> Result<ElasticLimit<T>>
where
    T: Real,
    E: HydroEos<T>,
    S: ShearEnergy<T>,
{
    let sigma_y = solid.yield_strength().ok_or_else(|| {
        Error::invalid_parameter("yield_strength", "none", "an elastic solid has no HEL")
    })?;
    let mu = solid.shear().shear_modulus();
    if mu <= T::zero() {
        return Err(Error::invalid_parameter(
            "mu",
            mu,
            "the HEL needs a positive shear modulus",
        ));
    }
    let rho0 = solid.reference_density();
    let props = solid.elastic_properties(rho0, p0)?;
    let two = T::lit(2.0);
    let small_strain_stress = sigma_y * (props.bulk_modulus + T::lit(4.0 / 3.0) * mu) / (two * mu);

    // g(j) = |S|/sqrt(2/3 sigma_Y^2) - 1: -1 at j = 1, increasing with compression.
    let target = (T::lit(2.0 / 3.0)).sqrt() * sigma_y;
    let shear = *solid.shear();
    let g = |j: T| {
        let s = shear.deviatoric_stress(rho0 * j, &uniaxial_finger(j));
        double_dot(&s, &s).sqrt() / target - T::one()
    };
    // Small-strain yield strain is sigma_Y/(2 mu); widen until the yield surface is crossed.
    let mut width = two * sigma_y / mu;
    let mut hi = T::one() + width;
    let mut expansions = 0;
    loop {
        let g_hi = g(hi);
        if g_hi > T::zero() {
            break;
        }
        expansions += 1;
        if expansions > 60 || !hi.is_finite() {
            return Err(Error::NoConvergence {
                solver: "Hugoniot elastic limit (bracketing)",
                iterations: expansions,
                residual: g_hi.to_f64_lossy(),
            });
        }
        width *= two;
        hi = T::one() + width;
    }
    let eps = T::epsilon();
    let (j, _) = safeguarded_newton(
        "Hugoniot elastic limit (Newton)",
        |j: T| {
            let h = eps.sqrt() * width;
            Evaluation {
                value: g(j),
                slope: (g(j + h) - g(j - h)) / (two * h),
                noise: T::lit(8.0) * eps,
            }
        },
        Bracket {
            lo: T::one(),
            hi,
            increasing: true,
        },
        T::one() + sigma_y / (two * mu),
        Tolerance {
            step_rel: T::lit(4.0) * eps,
            bracket_rel: T::lit(4.0) * eps,
            max_iterations: 200,
        },
    )?;
    Ok(ElasticLimit {
        shock: elastic_shock(solid, p0, j)?,
        small_strain_stress,
    })
}

/// The pre-wave state of one phase and the star quantities that the phase Hugoniot
/// (paper eq. (47)) needs, for [`phase_hugoniot_pressure`]. Specific volumes in m³ kg⁻¹,
/// energies in J kg⁻¹, stresses in Pa, `theta` in m³ kg⁻¹.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseJump<T> {
    /// Pre-wave specific volume `v_k`.
    pub volume: T,
    /// Post-wave (star) specific volume `v*_k`.
    pub volume_star: T,
    /// Pre-wave full specific internal energy `e_k` (hydrodynamic plus shear).
    pub energy: T,
    /// Star shear energy `e^e*` (0 for a fluid).
    pub shear_energy_star: T,
    /// Star deviatoric normal stress `S*_11` (0 for a fluid).
    pub s11_star: T,
    /// Pre-wave normal stress `sigma_11,k = -p_k + S_11,k`.
    pub sigma11: T,
    /// Tangential "volume" term `Theta_k` (model spec §3.4; 0 for a fluid).
    pub theta: T,
    /// Star deviatoric shear stress `S*_12` (0 for a fluid).
    pub s12_star: T,
    /// Pre-wave shear stress `sigma_12,k` (0 for a fluid).
    pub sigma12: T,
}

/// The star pressure `p*_k` of one phase on its Hugoniot (47),
///
/// ```text
/// e*_k - e_k = 1/2 (v*_k - v_k)(sigma*_11,k + sigma_11,k) + 1/2 Theta_k (sigma*_12,k + sigma_12,k),
/// ```
///
/// with `e*_k = (slope p* + offset) v*_k + e^e*` (Mie–Grüneisen form at the star density)
/// and `sigma*_11,k = -p* + S*_11`. The relation is linear in `p*`:
///
/// ```text
/// p* (slope v* + (v* - v)/2) = e - e^e* - offset v* + (v* - v)(S*_11 + sigma_11)/2
///                              + Theta (S*_12 + sigma_12)/2,
/// ```
///
/// which for a stiffened gas is the closed form of model spec §3.4. Returns `None` when
/// the bracket on the left is not positive (a compression at or beyond the EOS limit,
/// `(gamma + 1)/(gamma - 1)` for a stiffened gas); the caller decides what to do then.
/// The result may still be inadmissible (`p* <= floor`): callers check.
pub fn phase_hugoniot_pressure<T: Real, E: HydroEos<T>>(eos: &E, jump: &PhaseJump<T>) -> Option<T> {
    let (p, exists) = phase_hugoniot_pressure_test(eos, jump);
    exists.then_some(p)
}

/// [`phase_hugoniot_pressure`] without its branch, for vectorized loops (the batched
/// HLLC of [`SolidFluid`](crate::model::SolidFluid)): the quotient, and whether the
/// bracket is positive (where it is not, the quotient is meaningless).
#[inline(always)]
pub(crate) fn phase_hugoniot_pressure_test<T: Real, E: HydroEos<T>>(
    eos: &E,
    jump: &PhaseJump<T>,
) -> (T, bool) {
    let half = T::lit(0.5);
    let dv = jump.volume_star - jump.volume;
    let law = eos.affine_energy(jump.volume_star.recip());
    let denom = law.slope * jump.volume_star + half * dv;
    let rhs = jump.energy - jump.shear_energy_star - law.offset * jump.volume_star
        + half * dv * (jump.s11_star + jump.sigma11)
        + half * jump.theta * (jump.s12_star + jump.sigma12);
    (rhs / denom, denom > T::zero())
}

/// `G = diag(j^2, 1, 1)`: the Finger tensor of uniaxial strain with compression `j`.
fn uniaxial_finger<T: Real>(j: T) -> Matrix3<T> {
    Matrix3::from_diagonal(&nalgebra::Vector3::new(j * j, T::one(), T::one()))
}
