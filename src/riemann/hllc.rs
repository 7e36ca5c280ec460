//! The HLLC solver of the paper (§5.1; model spec §3.1–3.5).

use super::{FaceFlux, RiemannSolver, davis_speeds, supersonic};
use crate::Real;
use crate::model::{Mechanics, Model, Star};

/// HLLC for any [`Model`] of this crate.
///
/// With `m_K = rho_K (u_K - S_K)` (so `m_L > 0 > m_R`):
///
/// ```text
/// S_M = u* = [(rho u^2 - sigma_11)_L - (rho u^2 - sigma_11)_R - S_L (rho u)_L + S_R (rho u)_R]
///            / [(rho u)_L - (rho u)_R - S_L rho_L + S_R rho_R]
/// sigma*_11 = (m_R sigma_11,L - m_L sigma_11,R + m_L m_R (u_R - u_L)) / (m_R - m_L)
/// sigma*_12 = (m_R sigma_12,L - m_L sigma_12,R + m_L m_R (v_R - v_L)) / (m_R - m_L)
///             (0 unless the model says the face transmits shear: sliding, fluids)
/// v*_K      = v_K + (sigma*_12 - sigma_12,K) / m_K
/// E*_K      = (m_K E_K - sigma_11,K u_K - sigma_12,K v_K + sigma*_11 u* + sigma*_12 v*_K) / m_K
/// ```
///
/// and the rest of the star state (densities `rho*_K = rho_K (S_K - u_K)/(S_K - u*)`,
/// cobasis, phase energies from the Hugoniots (47)) from [`Model::star_state`]. The flux
/// of a star state uses the HLLC stresses: `F*_K = u* V*_K + stress_flux(sigma*_11,
/// sigma*_12, u*, v*_K)`, so the Rankine–Hugoniot relations hold across `S_L` and `S_R`.
///
/// Face velocities (spec §3.5): `u*`, `v*_L`, `v*_R` when `S_L < 0 < S_R`; the
/// upwind state's `u` and `v` on both sides otherwise.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Hllc;

/// The complete HLLC wave pattern of one face (for analysis and tests; the solver samples
/// it at `x/t = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HllcWaves<T, S> {
    /// Left and right wave speeds `S_L`, `S_R` (Davis).
    pub speeds: (T, T),
    /// The star states `V*_L`, `V*_R`.
    pub stars: (S, S),
    /// Their HLLC parameters (contact speed, tangential velocities, stresses, energies).
    pub star_parameters: (Star<T>, Star<T>),
}

impl Hllc {
    /// The full wave pattern between `left` and `right` (both star states built even
    /// when the face is supersonic).
    pub fn waves<T: Real, M: Model<T>>(
        model: &M,
        left: &M::Local,
        right: &M::Local,
    ) -> HllcWaves<T, M::State> {
        let (l, r) = (model.mechanics(left), model.mechanics(right));
        let speeds = davis_speeds(&l, &r);
        let transmits = model.transmits_shear(left, right);
        let (ls, rs) = Self::star_parameters(transmits, (&l, &r), speeds);
        HllcWaves {
            speeds,
            stars: (model.star_state(left, &ls), model.star_state(right, &rs)),
            star_parameters: (ls, rs),
        }
    }

    /// The star parameters of both sides, given the Davis speeds and whether the face
    /// transmits shear ([`Model::transmits_shear`]): the cheap part of HLLC; the star
    /// states themselves come from [`Model::star_state`].
    #[inline(always)]
    pub(crate) fn star_parameters<T: Real>(
        transmits_shear: bool,
        (l, r): (&Mechanics<T>, &Mechanics<T>),
        (sl, sr): (T, T),
    ) -> (Star<T>, Star<T>) {
        let (ml, mr) = (l.rho * (l.u - sl), r.rho * (r.u - sr));
        // One division by `m_R - m_L` (= -(m_L - m_R)) serves all three.
        let inv_dm = (mr - ml).recip();
        let u_star = -(l.rho * l.u * l.u - l.sigma11 - r.rho * r.u * r.u + r.sigma11
            - sl * l.rho * l.u
            + sr * r.rho * r.u)
            * inv_dm;
        let sigma11 = (mr * l.sigma11 - ml * r.sigma11 + ml * mr * (r.u - l.u)) * inv_dm;
        // Computed either way and then selected: no branch in a vectorized loop.
        let transmitted = (mr * l.sigma12 - ml * r.sigma12 + ml * mr * (r.v - l.v)) * inv_dm;
        let sigma12 = if transmits_shear {
            transmitted
        } else {
            T::zero()
        };
        let star = |k: &Mechanics<T>, s: T, m: T| {
            let inv_m = m.recip();
            let v = k.v + (sigma12 - k.sigma12) * inv_m;
            Star {
                wave_speed: s,
                u: u_star,
                v,
                sigma11,
                sigma12,
                energy: (m * k.energy - k.sigma11 * k.u - k.sigma12 * k.v
                    + sigma11 * u_star
                    + sigma12 * v)
                    * inv_m,
                compression: (s - k.u) / (s - u_star),
            }
        };
        (star(l, sl, ml), star(r, sr, mr))
    }
}

impl<T: Real, M: Model<T>> RiemannSolver<T, M> for Hllc {
    fn solve(&self, model: &M, left: &M::Local, right: &M::Local) -> FaceFlux<T, M::State> {
        let l = model.mechanics(left);
        let r = model.mechanics(right);
        let (sl, sr) = davis_speeds(&l, &r);
        if let Some(upwind) = supersonic(model, left, right, (&l, &r), (sl, sr)) {
            return upwind;
        }
        let transmits = model.transmits_shear(left, right);
        let (ls, rs) = Self::star_parameters(transmits, (&l, &r), (sl, sr));
        let (state, star) = if ls.u >= T::zero() {
            (model.star_state(left, &ls), ls)
        } else {
            (model.star_state(right, &rs), rs)
        };
        Self::star_flux(model, state, &star, (ls.v, rs.v))
    }

    /// Several faces at a time where the model has a batched form ([`Model::hllc_at`]).
    #[inline(always)]
    fn solve_at<'a>(
        &self,
        model: &M,
        faces: impl Fn(usize) -> (&'a M::Local, &'a M::Local),
        at: &[usize],
        write: impl FnMut(usize, FaceFlux<T, M::State>),
    ) where
        M::Local: 'a,
    {
        model.hllc_at(faces, at, write);
    }
}

impl Hllc {
    /// The face flux of the sampled star state `state` (parameters `star`): `F* = u* V* +`
    /// the stress flux of the HLLC stresses, with the tangential velocities `(v*_L, v*_R)`.
    #[inline(always)]
    pub(crate) fn star_flux<T: Real, M: Model<T>>(
        model: &M,
        state: M::State,
        star: &Star<T>,
        (v_left, v_right): (T, T),
    ) -> FaceFlux<T, M::State> {
        FaceFlux {
            flux: state * star.u + model.stress_flux(star.sigma11, star.sigma12, star.u, star.v),
            u: star.u,
            v_left,
            v_right,
        }
    }
}
