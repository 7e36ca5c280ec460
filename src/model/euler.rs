//! The compressible Euler equations of one fluid.

use super::{Mechanics, Model, Profile, Star, Wall};
use crate::eos::HydroEos;
use crate::{Real, StateError};
use nalgebra::{SVector, Vector4};

/// One fluid with EOS `E`: stored state `(rho, rho u, rho v, rho E)`, primitive
/// `(rho, u, v, p)`. No non-conservative part, no shear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Euler<E> {
    eos: E,
}

impl<E> Euler<E> {
    /// The Euler equations of a fluid with equation of state `eos`.
    pub fn new(eos: E) -> Self {
        Euler { eos }
    }

    /// The fluid's equation of state.
    pub fn eos(&self) -> &E {
        &self.eos
    }
}

/// Local state of [`Euler`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerLocal<T> {
    prim: Vector4<T>,
    state: Vector4<T>,
    energy: T,
    sound_speed: T,
}

impl<T: Real, E: HydroEos<T>> Model<T> for Euler<E> {
    type State = SVector<T, 4>;
    type Prim = SVector<T, 4>;
    type Local = EulerLocal<T>;

    const STATE_NAMES: &'static [&'static str] = &["rho", "rho_u", "rho_v", "rho_E"];
    const PRIM_NAMES: &'static [&'static str] = &["rho", "u", "v", "p"];

    fn prim(&self, s: &Self::State) -> Result<Self::Prim, StateError> {
        let rho = s[0];
        if !(rho.is_finite() && rho > T::zero()) {
            return Err(StateError::new(
                "rho",
                rho.to_f64_lossy(),
                "must be positive",
            ));
        }
        let (u, v) = (s[1] / rho, s[2] / rho);
        let e = s[3] / rho - T::lit(0.5) * (u * u + v * v);
        let p = self.eos.try_pressure(rho, e)?;
        if !(u.is_finite() && v.is_finite()) {
            return Err(StateError::new("u", u.to_f64_lossy(), "must be finite"));
        }
        Ok(Vector4::new(rho, u, v, p))
    }

    fn local(&self, w: &Self::Prim) -> Result<Self::Local, StateError> {
        let (rho, u, v, p) = (w[0], w[1], w[2], w[3]);
        let c = self.eos.try_sound_speed(rho, p)?;
        if !(u.is_finite() && v.is_finite()) {
            return Err(StateError::new("u", u.to_f64_lossy(), "must be finite"));
        }
        let energy = self.eos.internal_energy(rho, p) + T::lit(0.5) * (u * u + v * v);
        Ok(EulerLocal {
            prim: *w,
            state: Vector4::new(rho, rho * u, rho * v, rho * energy),
            energy,
            sound_speed: c,
        })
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
        Mechanics {
            rho: l.prim[0],
            u: l.prim[1],
            v: l.prim[2],
            sigma11: -l.prim[3],
            sigma12: T::zero(),
            energy: l.energy,
            sound_speed: l.sound_speed,
        }
    }

    #[inline]
    fn stress_flux(&self, sigma11: T, sigma12: T, u: T, v: T) -> Self::State {
        Vector4::new(T::zero(), -sigma11, -sigma12, -(sigma11 * u + sigma12 * v))
    }

    #[inline]
    fn nonconservative(&self, _l: &Self::Local) -> (Self::State, Self::State) {
        (Vector4::zeros(), Vector4::zeros())
    }

    fn star_state(&self, l: &Self::Local, star: &Star<T>) -> Self::State {
        let rho = l.prim[0] * star.compression;
        Vector4::new(rho, rho * star.u, rho * star.v, rho * star.energy)
    }

    #[inline]
    fn transmits_shear(&self, _l: &Self::Local, _r: &Self::Local) -> bool {
        false
    }

    fn mirror(&self, w: &Self::Prim, wall: Wall) -> Self::Prim {
        let mut m = *w;
        m[1] = -m[1];
        if wall == Wall::NoSlip {
            m[2] = -m[2];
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
        let half = T::lit(0.5);
        out.energy = l.energy + half * (v * v - l.prim[2] * l.prim[2]);
        out.prim[2] = v;
        out.state[2] = l.prim[0] * v;
        out.state[3] = l.prim[0] * out.energy;
        out
    }

    fn set_tangential_velocity(&self, s: &Self::State, v: T) -> Self::State {
        let mut out = *s;
        let half = T::lit(0.5);
        out[3] = s[3] + half * (s[0] * v * v - s[2] * s[2] / s[0]);
        out[2] = s[0] * v;
        out
    }

    #[inline]
    fn momenta(&self, s: &Self::State) -> (T, T, T) {
        (s[0], s[1], s[2])
    }

    fn profile(&self, l: &Self::Local) -> Profile<T> {
        Profile {
            alpha: T::one(),
            rho: l.prim[0],
            u: l.prim[1],
            v: l.prim[2],
            p: l.prim[3],
            sigma11: -l.prim[3],
            sigma12: T::zero(),
        }
    }

    /// Swaps `rho u` and `rho v`.
    #[inline]
    fn swap_axes(&self, s: &Self::State) -> Self::State {
        super::swap_components(*s, &[(1, 2)])
    }

    /// `(-flux_rho, -rho u^2, -flux_rho_v, -flux_rho_E)`: the pressure's `-sigma_rr` and
    /// `sigma_thth` cancel in the radial momentum.
    #[inline]
    fn axisymmetric_source(&self, l: &Self::Local, flux: &Self::State) -> Self::State {
        let (rho, u) = (l.prim[0], l.prim[1]);
        Vector4::new(-flux[0], -(rho * u * u), -flux[2], -flux[3])
    }
}
