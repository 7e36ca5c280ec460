//! The paper's shear energy (eqs. (12)–(13)).

use super::{PlaneDeviator, PlaneFinger, ShearEnergy};
use crate::error::check_param;
use crate::real::{inverse_cube_root_of_normal, is_positive_normal};
use crate::tensor::{det3, deviator};
use crate::{Real, Result};
use nalgebra::Matrix3;

/// The shear energy of Favrie & Gavrilyuk (2012), eq. (12):
///
/// ```text
/// e^e = mu/(4 rho_0) tr((Gbar - I)^2),        Gbar = G/(det G)^(1/3),
/// S   = -mu (rho/rho_0) [ dev(Gbar^2) - dev(Gbar) ]          (eq. (13)).
/// ```
///
/// `mu` is the shear modulus (Pa) and `rho_0` the reference density (kg m⁻³). Derivation
/// of `S` from `S = -2 rho (de/dG) G` (model spec §2.3): `(d tr Gbar/dG) G = dev Gbar` and
/// `(d tr Gbar^2/dG) G = 2 dev Gbar^2`. At small strain, `G ≈ I + h`, `S ≈ -mu dev h`,
/// which is Hooke's law with shear modulus `mu` (for `x = X(1 - eps)`, `S_11 ≈ -4/3 mu eps`).
///
/// The leading minus sign of (13) is lost in the paper's extracted text (spec §10, item 6).
/// The energy is zero only at `Gbar = I` and positive elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraticShear<T = f64> {
    mu: T,
    rho0: T,
    /// `mu/rho0`, which scales both the energy and the stress: kept so that an
    /// evaluation takes no division by the constants.
    mu_over_rho0: T,
}

impl<T: Real> QuadraticShear<T> {
    /// The energy with shear modulus `mu` (Pa, >= 0) and reference density `rho0`
    /// (kg m⁻³, > 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `mu` or `rho0`.
    pub fn new(mu: T, rho0: T) -> Result<Self> {
        check_param("mu", mu, mu >= T::zero(), "must be non-negative")?;
        check_param("rho0", rho0, rho0 > T::zero(), "must be positive")?;
        Ok(Self::of(mu, rho0))
    }

    /// [`QuadraticShear::new`] without its checks, for constants taken from a valid
    /// energy (the plastic relaxation's yield test, whose deviator is this energy's).
    pub(crate) fn of(mu: T, rho0: T) -> Self {
        QuadraticShear {
            mu,
            rho0,
            mu_over_rho0: mu / rho0,
        }
    }

    /// `mu/rho0`, the scale of the energy and of the stress.
    #[inline(always)]
    pub(crate) fn mu_over_rho0(&self) -> T {
        self.mu_over_rho0
    }

    /// `mu/(4 rho0)`, the factor of the energy (bit for bit `mu/(4 rho0)`: the factor
    /// 1/4 is exact).
    #[inline]
    fn energy_factor(&self) -> T {
        T::lit(0.25) * self.mu_over_rho0
    }

    /// Constructor for the crate's presets, whose constants are known to be valid.
    pub(crate) fn preset(mu: f64, rho0: f64) -> Self {
        debug_assert!(mu >= 0.0 && rho0 > 0.0);
        Self::of(T::lit(mu), T::lit(rho0))
    }

    /// The unimodular part `Gbar = G/(det G)^(1/3)`.
    #[inline]
    fn unimodular(g: &Matrix3<T>) -> Matrix3<T> {
        g / det3(g).cube_root()
    }

    /// The entries `[a, b, c, d]` of `Gbar = G/(det G)^(1/3)` for a plane `G`, given
    /// `k = (det G)^(-1/3)`.
    #[inline(always)]
    fn plane_unimodular(g: &PlaneFinger<T>, k: T) -> [T; 4] {
        let (g11, g12, g22, g33) = g.entries();
        [g11 * k, g12 * k, g22 * k, g33 * k]
    }

    /// The specific energy of a plane `Gbar` with entries `[a, b, c, d]`.
    #[inline(always)]
    fn plane_energy_of_unimodular(&self, [a, b, c, d]: [T; 4]) -> T {
        let one = T::one();
        self.energy_factor()
            * ((a - one) * (a - one)
                + T::lit(2.0) * b * b
                + (c - one) * (c - one)
                + (d - one) * (d - one))
    }

    #[inline]
    fn energy_of_unimodular(&self, gbar: &Matrix3<T>) -> T {
        let d = gbar - Matrix3::identity();
        // tr((Gbar - I)^2) = sum_ij d_ij d_ji (no symmetry assumed, so the finite-difference
        // derivative test can perturb single entries).
        let tr = (d * d).trace();
        self.energy_factor() * tr
    }

    #[inline]
    fn stress_of_unimodular(&self, rho: T, gbar: &Matrix3<T>) -> Matrix3<T> {
        let gbar2 = gbar * gbar;
        (deviator(&gbar2) - deviator(gbar)) * (-self.mu_over_rho0 * rho)
    }
}

impl<T: Real> ShearEnergy<T> for QuadraticShear<T> {
    #[inline]
    fn specific_energy(&self, g: &Matrix3<T>) -> T {
        self.energy_of_unimodular(&Self::unimodular(g))
    }

    #[inline]
    fn deviatoric_stress(&self, rho: T, g: &Matrix3<T>) -> Matrix3<T> {
        self.stress_of_unimodular(rho, &Self::unimodular(g))
    }

    #[inline]
    fn energy_and_stress(&self, rho: T, g: &Matrix3<T>) -> (T, Matrix3<T>) {
        let gbar = Self::unimodular(g);
        (
            self.energy_of_unimodular(&gbar),
            self.stress_of_unimodular(rho, &gbar),
        )
    }

    /// Closed form: with `Gbar = G/j`, `j = (det G)^(1/3)`, entries `a, b, c, d`
    /// (`a = g11/j`, `b = g12/j`, `c = g22/j`, `d = g33/j`),
    /// `tr (Gbar - I)^2 = (a-1)^2 + 2b^2 + (c-1)^2 + (d-1)^2`.
    #[inline]
    fn plane_specific_energy(&self, g: &PlaneFinger<T>) -> T {
        self.plane_energy_of_unimodular(Self::plane_unimodular(g, g.det().inverse_cube_root()))
    }

    /// The division-free inverse cube root without its branch, as in
    /// [`ShearEnergy::plane_energy_and_stress_branchless`].
    #[inline(always)]
    fn plane_specific_energy_branchless(&self, g: &PlaneFinger<T>) -> (T, bool) {
        let k = inverse_cube_root_of_normal(g.det());
        (
            self.plane_energy_of_unimodular(Self::plane_unimodular(g, k)),
            is_positive_normal(g.det()),
        )
    }

    /// Closed form of (13): `Gbar^2` has entries `a^2 + b^2`, `b (a + c)`, `b^2 + c^2`,
    /// `d^2`, and `S = -mu (rho/rho_0) (dev Gbar^2 - dev Gbar)`.
    #[inline(always)]
    fn plane_energy_and_stress(&self, rho: T, g: &PlaneFinger<T>) -> (T, PlaneDeviator<T>) {
        self.plane_closed_form(rho, g, g.det().inverse_cube_root())
    }

    /// The division-free inverse cube root without its branch: exact unless `det G` is
    /// not a positive normal number (where [`Real::inverse_cube_root`] takes the standard
    /// library's path).
    #[inline(always)]
    fn plane_energy_and_stress_branchless(
        &self,
        rho: T,
        g: &PlaneFinger<T>,
    ) -> (T, PlaneDeviator<T>, bool) {
        let k = inverse_cube_root_of_normal(g.det());
        let (e, s) = self.plane_closed_form(rho, g, k);
        (e, s, is_positive_normal(g.det()))
    }

    #[inline]
    fn shear_modulus(&self) -> T {
        self.mu
    }

    #[inline]
    fn reference_density(&self) -> T {
        self.rho0
    }
}

impl<T: Real> QuadraticShear<T> {
    /// The closed form of [`ShearEnergy::plane_energy_and_stress`], given
    /// `k = (det G)^(-1/3)`.
    #[inline(always)]
    pub(crate) fn plane_closed_form(
        &self,
        rho: T,
        g: &PlaneFinger<T>,
        k: T,
    ) -> (T, PlaneDeviator<T>) {
        let (g11, g12, g22, g33) = g.entries();
        let [a, b, c, d] = [g11 * k, g12 * k, g22 * k, g33 * k];
        let one = T::one();
        let (b2, third) = (b * b, T::lit(1.0 / 3.0));
        let energy = self.energy_factor()
            * ((a - one) * (a - one)
                + T::lit(2.0) * b2
                + (c - one) * (c - one)
                + (d - one) * (d - one));
        let (q11, q22, q33) = (a * a + b2 - a, b2 + c * c - c, d * d - d);
        let mean = (q11 + q22 + q33) * third;
        let scale = -self.mu_over_rho0 * rho;
        (
            energy,
            PlaneDeviator {
                s11: (q11 - mean) * scale,
                s12: (b * (a + c) - b) * scale,
                s22: (q22 - mean) * scale,
                s33: (q33 - mean) * scale,
            },
        )
    }
}
