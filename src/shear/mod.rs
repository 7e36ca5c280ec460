//! Shear (elastic) energies of a solid: the part `e^e(G)` of the specific internal energy
//! that depends on the shape, not the volume.
//!
//! The energy is a function of the Finger tensor `G = F^-T F^-1 = E E^T` (paper eqs.
//! (1)–(4); `E` is the cobasis matrix) through its unimodular part
//! `Gbar = G / (det G)^(1/3)`, so it is homogeneous of degree zero in `G`. The stress it
//! produces (paper eq. (13)) is
//!
//! ```text
//! sigma = -2 rho (de/dG) G = -p I + S,      tr S = 0,
//! ```
//!
//! with the pressure `p` from the hydrodynamic EOS ([`crate::eos`]) and the trace-free
//! deviator `S` from this module. Sign convention: `sigma = -p I + S`, tension positive.

mod quadratic;

pub use quadratic::QuadraticShear;

use crate::Real;
use nalgebra::Matrix3;
use std::fmt::Debug;

/// A Finger tensor of plane form,
///
/// ```text
/// G = [[g11, g12, 0], [g12, g22, 0], [0, 0, g33]],
/// ```
///
/// the only form the crate's models produce: their cobasis is `E^1 = (A1, B1, 0)`,
/// `E^2 = (A2, B2, 0)`, `E^3 = (0, 0, C3)` (model spec §1.2), so `G = E E^T` has
/// `g11 = A1^2 + A2^2`, `g12 = A1 B1 + A2 B2`, `g22 = B1^2 + B2^2`, `g33 = C3^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFinger<T> {
    g11: T,
    g12: T,
    g22: T,
    g33: T,
    det: T,
}

impl<T: Real> PlaneFinger<T> {
    /// `G = E E^T` of the cobasis `E^1 = (a1, b1, 0)`, `E^2 = (a2, b2, 0)`,
    /// `E^3 = (0, 0, c3)`; `det G` is taken as `(det E)^2`, which has no cancellation.
    #[inline]
    pub fn of_cobasis(a1: T, a2: T, b1: T, b2: T, c3: T) -> Self {
        let det_e = c3 * (a1 * b2 - a2 * b1);
        PlaneFinger {
            g11: a1 * a1 + a2 * a2,
            g12: a1 * b1 + a2 * b2,
            g22: b1 * b1 + b2 * b2,
            g33: c3 * c3,
            det: det_e * det_e,
        }
    }

    /// The tensor of its four entries (`det G = g33 (g11 g22 - g12^2)`).
    #[inline]
    pub fn new(g11: T, g12: T, g22: T, g33: T) -> Self {
        PlaneFinger {
            g11,
            g12,
            g22,
            g33,
            det: g33 * (g11 * g22 - g12 * g12),
        }
    }

    /// The entries `(g11, g12, g22, g33)`.
    #[inline]
    pub fn entries(&self) -> (T, T, T, T) {
        (self.g11, self.g12, self.g22, self.g33)
    }

    /// `det G`.
    #[inline]
    pub fn det(&self) -> T {
        self.det
    }

    /// The full 3×3 matrix.
    #[inline]
    pub fn matrix(&self) -> Matrix3<T> {
        let z = T::zero();
        Matrix3::new(self.g11, self.g12, z, self.g12, self.g22, z, z, z, self.g33)
    }
}

/// A deviatoric stress of plane form (`S_13 = S_23 = 0`), in Pa: what a
/// [`PlaneFinger`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneDeviator<T> {
    /// `S_11`.
    pub s11: T,
    /// `S_12 = S_21`.
    pub s12: T,
    /// `S_22`.
    pub s22: T,
    /// `S_33` (the hoop component in axisymmetric geometry).
    pub s33: T,
}

/// A separable shear energy `e^e(G)` and its deviatoric stress `S(rho, G)`.
///
/// Inputs are a Finger tensor with `det G > 0` (callers validate the state first) and the
/// actual phase density `rho` (kg m⁻³), which scales the stress: `S = -2 rho (de^e/dG) G`.
pub trait ShearEnergy<T: Real>: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// Specific shear energy `e^e(G)` (J kg⁻¹), zero at `Gbar = I`.
    fn specific_energy(&self, g: &Matrix3<T>) -> T;

    /// Deviatoric stress `S(rho, G)` (Pa): symmetric, trace-free, isotropic.
    fn deviatoric_stress(&self, rho: T, g: &Matrix3<T>) -> Matrix3<T>;

    /// Both [`ShearEnergy::specific_energy`] and [`ShearEnergy::deviatoric_stress`] (shares
    /// the invariants; override when that saves work).
    #[inline]
    fn energy_and_stress(&self, rho: T, g: &Matrix3<T>) -> (T, Matrix3<T>) {
        (self.specific_energy(g), self.deviatoric_stress(rho, g))
    }

    /// [`ShearEnergy::specific_energy`] of a Finger tensor of plane form.
    #[inline]
    fn plane_specific_energy(&self, g: &PlaneFinger<T>) -> T {
        self.specific_energy(&g.matrix())
    }

    /// [`ShearEnergy::plane_specific_energy`] for the cells of a vectorized loop (the
    /// batched relaxations), and whether the result has its bits, as
    /// [`ShearEnergy::plane_energy_and_stress_branchless`]. The default returns
    /// `plane_specific_energy` and `true`.
    #[inline(always)]
    fn plane_specific_energy_branchless(&self, g: &PlaneFinger<T>) -> (T, bool) {
        (self.plane_specific_energy(g), true)
    }

    /// [`ShearEnergy::energy_and_stress`] of a Finger tensor of plane form; the deviator
    /// has the same form. The default goes through the general 3×3 methods; override it
    /// where a closed form is cheaper (every model of this crate calls it several times
    /// per cell and step).
    #[inline]
    fn plane_energy_and_stress(&self, rho: T, g: &PlaneFinger<T>) -> (T, PlaneDeviator<T>) {
        let (e, s) = self.energy_and_stress(rho, &g.matrix());
        (
            e,
            PlaneDeviator {
                s11: s[(0, 0)],
                s12: s[(0, 1)],
                s22: s[(1, 1)],
                s33: s[(2, 2)],
            },
        )
    }

    /// [`ShearEnergy::plane_energy_and_stress`] for the cells of a vectorized loop (the
    /// batched conversions of [`SolidFluid`](crate::model::SolidFluid)), and whether the
    /// result has its bits. Where the flag is false the caller evaluates
    /// `plane_energy_and_stress` instead. An energy overrides it with a body without
    /// branches, so that the compiler can compute several cells per instruction; the
    /// default returns `plane_energy_and_stress` and `true`.
    #[inline(always)]
    fn plane_energy_and_stress_branchless(
        &self,
        rho: T,
        g: &PlaneFinger<T>,
    ) -> (T, PlaneDeviator<T>, bool) {
        let (e, s) = self.plane_energy_and_stress(rho, g);
        (e, s, true)
    }

    /// Small-strain shear modulus `mu` (Pa): the modulus of Hooke's law `S = 2 mu dev(eps)`
    /// at the reference density, and the `mu` of the wave-speed estimate
    /// `c_t^2 = mu/rho` (paper §5.1.4).
    fn shear_modulus(&self) -> T;

    /// Reference (unstrained) density `rho_0` (kg m⁻³) of the material.
    fn reference_density(&self) -> T;
}
