//! Two fluids in one cell without a cobasis: the fluid–fluid reduction of system (31)
//! (the five-equation-plus-energies model of Saurel, Petitpas & Berry 2009).

use super::phase::{
    check_finite, check_fraction, check_positive, fluid_jump, phase_pressure, star_energy,
    two_phase_axisymmetric_source, two_phase_momenta, two_phase_with_tangential_velocity,
};
use super::{Mechanics, Model, Profile, Star, Wall};
use crate::eos::HydroEos;
use crate::{Real, StateError};
use nalgebra::SVector;

/// Two fluids, phase 1 and phase 2, each with its own EOS.
///
/// Stored state (8): `alpha_1 rho_1, alpha_2 rho_2, rho u, rho v, rho E, alpha_1,
/// alpha_1 rho_1 e_1, alpha_2 rho_2 e_2`. Primitive (7): `alpha_1, rho_1, rho_2, u, v,
/// p_1, p_2`. Non-conservative coefficients: `H = -alpha_1` for `alpha_1` and
/// `H = alpha_k p_k` for the phase energies; `K = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoFluid<E> {
    eos: [E; 2],
}

impl<E> TwoFluid<E> {
    /// The model of fluids with EOS `eos1` (phase 1) and `eos2` (phase 2).
    pub fn new(eos1: E, eos2: E) -> Self {
        TwoFluid { eos: [eos1, eos2] }
    }

    /// The equations of state of phases 1 and 2.
    pub fn eos(&self) -> &[E; 2] {
        &self.eos
    }
}

/// Local state of [`TwoFluid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoFluidLocal<T> {
    prim: SVector<T, 7>,
    state: SVector<T, 8>,
    rho: T,
    energy: T,
    sound_speed: T,
    phase_energy: [T; 2],
}

impl<T: Real> TwoFluidLocal<T> {
    /// Volume fraction of phase 1.
    pub fn alpha(&self) -> T {
        self.prim[0]
    }

    /// Phase densities `(rho_1, rho_2)` (kg m⁻³).
    pub fn densities(&self) -> [T; 2] {
        [self.prim[1], self.prim[2]]
    }

    /// Phase pressures `(p_1, p_2)` (Pa).
    pub fn pressures(&self) -> [T; 2] {
        [self.prim[5], self.prim[6]]
    }
}

impl<E> TwoFluid<E> {
    /// The local state of checked primitive variables `w` with squared phase sound
    /// speeds `c_sq`.
    fn assemble<T: Real>(&self, w: &SVector<T, 7>, [c1_sq, c2_sq]: [T; 2]) -> TwoFluidLocal<T>
    where
        E: HydroEos<T>,
    {
        let (a1, r1, r2, u, v, p1, p2) = (w[0], w[1], w[2], w[3], w[4], w[5], w[6]);
        let a2 = T::one() - a1;
        let (m1, m2) = (a1 * r1, a2 * r2);
        let rho = m1 + m2;
        let e1 = self.eos[0].internal_energy(r1, p1);
        let e2 = self.eos[1].internal_energy(r2, p2);
        let energy = (m1 * e1 + m2 * e2) / rho + T::lit(0.5) * (u * u + v * v);
        let sound_speed = ((m1 * c1_sq + m2 * c2_sq) / rho).sqrt();
        TwoFluidLocal {
            prim: *w,
            state: SVector::from([m1, m2, rho * u, rho * v, rho * energy, a1, m1 * e1, m2 * e2]),
            rho,
            energy,
            sound_speed,
            phase_energy: [e1, e2],
        }
    }
}

impl<T: Real, E: HydroEos<T>> Model<T> for TwoFluid<E> {
    type State = SVector<T, 8>;
    type Prim = SVector<T, 7>;
    type Local = TwoFluidLocal<T>;

    const STATE_NAMES: &'static [&'static str] = &[
        "alpha1_rho1",
        "alpha2_rho2",
        "rho_u",
        "rho_v",
        "rho_E",
        "alpha1",
        "alpha1_rho1_e1",
        "alpha2_rho2_e2",
    ];
    const PRIM_NAMES: &'static [&'static str] = &["alpha1", "rho1", "rho2", "u", "v", "p1", "p2"];

    #[inline(always)]
    fn prim(&self, s: &Self::State) -> Result<Self::Prim, StateError> {
        let a1 = s[5];
        check_fraction("alpha1", a1)?;
        check_positive("alpha1_rho1", s[0])?;
        check_positive("alpha2_rho2", s[1])?;
        let a2 = T::one() - a1;
        let (r1, r2) = (s[0] / a1, s[1] / a2);
        let rho = s[0] + s[1];
        let (u, v) = (s[2] / rho, s[3] / rho);
        check_finite("u", u)?;
        check_finite("v", v)?;
        let p1 = phase_pressure(&self.eos[0], "p1", r1, s[6] / s[0])?;
        let p2 = phase_pressure(&self.eos[1], "p2", r2, s[7] / s[1])?;
        Ok(SVector::from([a1, r1, r2, u, v, p1, p2]))
    }

    #[inline(always)]
    fn local(&self, w: &Self::Prim) -> Result<Self::Local, StateError> {
        let (a1, r1, r2, u, v, p1, p2) = (w[0], w[1], w[2], w[3], w[4], w[5], w[6]);
        check_fraction("alpha1", a1)?;
        check_positive("rho1", r1)?;
        check_positive("rho2", r2)?;
        check_finite("u", u)?;
        check_finite("v", v)?;
        let name = |mut e: StateError, variable: &'static str| {
            e.variable = variable.into();
            e
        };
        let c1_sq = self.eos[0]
            .try_sound_speed_sq(r1, p1)
            .map_err(|e| name(e, "p1"))?;
        let c2_sq = self.eos[1]
            .try_sound_speed_sq(r2, p2)
            .map_err(|e| name(e, "p2"))?;
        Ok(self.assemble(w, [c1_sq, c2_sq]))
    }

    /// `prim` then the local state: every check of `local` is implied by `prim`'s
    /// (positive finite phase densities and admissible pressures by the checked
    /// pressures), so none is repeated.
    #[inline(always)]
    fn local_of_state(&self, s: &Self::State) -> Result<Self::Local, StateError> {
        let w = self.prim(s)?;
        let c_sq = [0, 1].map(|k| self.eos[k].sound_speed_sq(w[1 + k], w[5 + k]));
        Ok(self.assemble(&w, c_sq))
    }

    #[inline]
    fn state(&self, l: &Self::Local) -> Self::State {
        l.state
    }

    #[inline]
    fn prim_of(&self, l: &Self::Local) -> Self::Prim {
        l.prim
    }

    #[inline]
    fn mechanics(&self, l: &Self::Local) -> Mechanics<T> {
        let a1 = l.prim[0];
        Mechanics {
            rho: l.rho,
            u: l.prim[3],
            v: l.prim[4],
            sigma11: -(a1 * l.prim[5] + (T::one() - a1) * l.prim[6]),
            sigma12: T::zero(),
            energy: l.energy,
            sound_speed: l.sound_speed,
        }
    }

    #[inline]
    fn stress_flux(&self, sigma11: T, sigma12: T, u: T, v: T) -> Self::State {
        let mut f = SVector::zeros();
        f[2] = -sigma11;
        f[3] = -sigma12;
        f[4] = -(sigma11 * u + sigma12 * v);
        f
    }

    fn nonconservative(&self, l: &Self::Local) -> (Self::State, Self::State) {
        coefficients(&l.prim)
    }

    /// The coefficients need only the primitive variables.
    #[inline(always)]
    fn nonconservative_of_state(
        &self,
        s: &Self::State,
    ) -> Result<(Self::State, Self::State), StateError> {
        self.prim(s).map(|w| coefficients(&w))
    }

    #[inline(always)]
    fn star_state(&self, l: &Self::Local, star: &Star<T>) -> Self::State {
        let r = star.compression;
        let (a1, r1, r2, p1, p2) = (l.prim[0], l.prim[1], l.prim[2], l.prim[5], l.prim[6]);
        let e1 = star_energy(
            &self.eos[0],
            &fluid_jump(r1, p1, l.phase_energy[0], r),
            r1,
            p1,
        );
        let e2 = star_energy(
            &self.eos[1],
            &fluid_jump(r2, p2, l.phase_energy[1], r),
            r2,
            p2,
        );
        let (m1, m2) = (l.state[0] * r, l.state[1] * r);
        let rho = l.rho * r;
        SVector::from([
            m1,
            m2,
            rho * star.u,
            rho * star.v,
            rho * star.energy,
            a1,
            m1 * e1,
            m2 * e2,
        ])
    }

    #[inline]
    fn transmits_shear(&self, _l: &Self::Local, _r: &Self::Local) -> bool {
        false
    }

    fn mirror(&self, w: &Self::Prim, wall: Wall) -> Self::Prim {
        let mut m = *w;
        m[3] = -m[3];
        if wall == Wall::NoSlip {
            m[4] = -m[4];
        }
        m
    }

    #[inline]
    fn sliding(&self) -> Option<super::GhostFluid> {
        None
    }

    #[inline]
    fn is_solid(&self, _s: &Self::State) -> bool {
        false
    }

    fn with_tangential_velocity(&self, l: &Self::Local, v: T) -> Self::Local {
        let mut out = *l;
        out.energy = l.energy + T::lit(0.5) * (v * v - l.prim[4] * l.prim[4]);
        out.prim[4] = v;
        out.state[3] = l.rho * v;
        out.state[4] = l.rho * out.energy;
        out
    }

    #[inline]
    fn set_tangential_velocity(&self, s: &Self::State, v: T) -> Self::State {
        two_phase_with_tangential_velocity(s, v)
    }

    #[inline]
    fn momenta(&self, s: &Self::State) -> (T, T, T) {
        two_phase_momenta(s)
    }

    fn profile(&self, l: &Self::Local) -> Profile<T> {
        let a1 = l.prim[0];
        let p = a1 * l.prim[5] + (T::one() - a1) * l.prim[6];
        Profile {
            alpha: a1,
            rho: l.rho,
            u: l.prim[3],
            v: l.prim[4],
            p,
            sigma11: -p,
            sigma12: T::zero(),
        }
    }

    /// Swaps `rho u` and `rho v`.
    #[inline]
    fn swap_axes(&self, s: &Self::State) -> Self::State {
        super::swap_components(*s, &[(2, 3)])
    }

    /// Conserved part as in [`SolidFluid`](super::SolidFluid) (no deviator: `-rho u^2` in
    /// the radial momentum), no term for `alpha_1`; for the phase energies the transport
    /// part from the mean face flux and the hoop work from the cell,
    /// `-flux_k - alpha_k p_k u`.
    fn axisymmetric_source(&self, l: &Self::Local, flux: &Self::State) -> Self::State {
        let (a1, u, p1, p2) = (l.prim[0], l.prim[3], l.prim[5], l.prim[6]);
        let mut s = two_phase_axisymmetric_source(flux, l.rho * u * u);
        s[6] = -flux[6] - a1 * p1 * u;
        s[7] = -flux[7] - (T::one() - a1) * p2 * u;
        s
    }
}

/// `H` of [`TwoFluid`] from the primitive variables: `-alpha_1` for `alpha_1`,
/// `alpha_k p_k` for the phase energies; `K = 0`.
fn coefficients<T: Real>(w: &SVector<T, 7>) -> (SVector<T, 8>, SVector<T, 8>) {
    let a1 = w[0];
    let mut h = SVector::zeros();
    h[5] = -a1;
    h[6] = a1 * w[5];
    h[7] = (T::one() - a1) * w[6];
    (h, SVector::zeros())
}
