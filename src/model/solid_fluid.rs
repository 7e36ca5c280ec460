//! The paper's one-dimensional solid–fluid system (31).

mod batch;

/// Stored states of every kind the batched kernels meet, for the tests of other modules.
#[cfg(test)]
pub(crate) use batch::tests::states as varied_states;

use super::phase::{
    check_finite, check_fraction, check_positive, fluid_jump, phase_pressure, star_energy,
    two_phase_axisymmetric_source, two_phase_momenta, two_phase_with_tangential_velocity,
};
use super::{FluxState, GhostFluid, Mechanics, Model, Profile, Star, Wall};
use crate::eos::{HydroEos, StiffenedGas};
use crate::error::check_param;
use crate::material::hugoniot::PhaseJump;
use crate::real::all_finite;
use crate::riemann::FaceFlux;
use crate::shear::{PlaneDeviator, PlaneFinger, QuadraticShear, ShearEnergy};
use crate::{Fluid, Real, Result, Solid, StateError};
use nalgebra::{Matrix3, SVector};

/// Sliding at solid–fluid contacts (model spec §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sliding<T> {
    /// Volume-fraction threshold: a cell with `alpha_s >= alpha_lim` counts as solid
    /// (spec §4.1; the paper gives no value, 0.5 is the spec's choice).
    pub alpha_lim: T,
    /// The ghost-fluid treatment of the tangential velocity, or `None` for the
    /// `sigma*_12 = 0` switch alone.
    pub ghost_fluid: Option<GhostFluid>,
}

/// An elastic(–plastic) solid `s` and a fluid `g` in one cell: system (31) with velocity
/// `(u, v, 0)` and cobasis `A(1), A(2), B(1), B(2), C(3)` (model spec §1.2).
///
/// Stored state (13), in the order of spec §1.5:
/// `alpha_s rho_s, alpha_g rho_g, rho u, rho v, rho E, alpha_s, A1, B1, A2, B2, C3,
/// alpha_s rho_s e_s, alpha_g rho_g e_g`.
/// Primitive (12): `alpha_s, rho_s, rho_g, u, v, p_s, p_g, A1, A2, B1, B2, C3`.
///
/// The solid's pressure comes from its hydrodynamic energy `e_s - e^e_s`, its deviator
/// `S` from the shear energy at the actual phase density `rho_s` (spec §2.3, §2.6).
/// Mixture stresses: `sigma_11 = alpha_s (-p_s + S_11) - alpha_g p_g`,
/// `sigma_12 = alpha_s S_12`.
///
/// Without [`Sliding`] every face transmits shear (the paper's unmodified HLLC): the
/// solid is glued to the fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolidFluid<T = f64, E = StiffenedGas<T>, S = QuadraticShear<T>> {
    solid: Solid<T, E, S>,
    fluid: Fluid<E>,
    sliding: Option<Sliding<T>>,
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> SolidFluid<T, E, S> {
    /// The model of `solid` and `fluid`, without sliding.
    pub fn new(solid: Solid<T, E, S>, fluid: Fluid<E>) -> Self {
        SolidFluid {
            solid,
            fluid,
            sliding: None,
        }
    }

    /// The same model with sliding at solid–fluid contacts.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `alpha_lim`
    /// unless it lies in `(0, 1)`.
    pub fn with_sliding(self, alpha_lim: T, ghost_fluid: Option<GhostFluid>) -> Result<Self> {
        check_param(
            "alpha_lim",
            alpha_lim,
            alpha_lim > T::zero() && alpha_lim < T::one(),
            "must lie in (0, 1)",
        )?;
        Ok(SolidFluid {
            sliding: Some(Sliding {
                alpha_lim,
                ghost_fluid,
            }),
            ..self
        })
    }

    /// The solid.
    pub fn solid(&self) -> &Solid<T, E, S> {
        &self.solid
    }

    /// The fluid.
    pub fn fluid(&self) -> &Fluid<E> {
        &self.fluid
    }

    /// The sliding treatment, if any.
    pub fn sliding_treatment(&self) -> Option<Sliding<T>> {
        self.sliding
    }

    /// The cobasis matrix `E = [E^1 | E^2 | E^3]` of primitive variables.
    #[inline]
    pub fn cobasis(prim: &SVector<T, 12>) -> Matrix3<T> {
        let z = T::zero();
        Matrix3::new(prim[7], prim[8], z, prim[9], prim[10], z, z, z, prim[11])
    }

    /// The Finger tensor `G = E E^T` of primitive variables.
    #[inline]
    pub fn finger(prim: &SVector<T, 12>) -> PlaneFinger<T> {
        PlaneFinger::of_cobasis(prim[7], prim[8], prim[9], prim[10], prim[11])
    }

    /// The Finger tensor `G = E E^T` of a stored state (cobasis at components 6..11 in
    /// the order `A1, B1, A2, B2, C3`).
    #[inline]
    pub fn finger_of_state(state: &SVector<T, 13>) -> PlaneFinger<T> {
        PlaneFinger::of_cobasis(state[6], state[8], state[7], state[9], state[10])
    }

    /// `det E = C3 (A1 B2 - A2 B1)`; the solid density is `rho_s0 det E` in a pure solid.
    #[inline]
    pub fn cobasis_determinant(prim: &SVector<T, 12>) -> T {
        prim[11] * (prim[7] * prim[10] - prim[8] * prim[9])
    }

    /// `H` and `K` of spec §1.5 from the primitive variables and the solid deviator
    /// `S_11`, `S_12`: `H = -alpha_s` (volume fraction), `-B(beta)` and `-C3` (the `B`,
    /// `C` components), `-alpha_s sigma_11,s` and `alpha_g p_g` (phase energies);
    /// `K = B(beta)` (the `A` components), `-alpha_s sigma_12,s` (solid energy).
    #[inline(always)]
    fn coefficients(w: &SVector<T, 12>, s11: T, s12: T) -> (SVector<T, 13>, SVector<T, 13>) {
        let (a_s, ps, pg) = (w[0], w[5], w[6]);
        let (b1, b2, c3) = (w[9], w[10], w[11]);
        let mut h = SVector::zeros();
        let mut k = SVector::zeros();
        h[5] = -a_s;
        h[7] = -b1;
        h[9] = -b2;
        h[10] = -c3;
        h[11] = -a_s * (s11 - ps);
        h[12] = (T::one() - a_s) * pg;
        k[6] = b1;
        k[8] = b2;
        k[11] = -a_s * s12;
        (h, k)
    }

    /// The primitive variables of a stored state without the pressures (left 0), with
    /// the checks of [`Model::prim`] that come before them (the pressure relaxation
    /// checks its input with them too).
    ///
    /// The checks run as one test on the computed values ([`all_finite`] and the
    /// signs); only a state that fails it goes through the named checks, in their order,
    /// which find the first offending variable.
    // This and the conversions below are inlined into every caller (`docs/performance.md`,
    // change 21): their results, up to a 256-byte local state inside a `Result`, are then
    // built where the caller uses them instead of being returned through memory.
    #[inline(always)]
    pub(crate) fn unpressured_prim(s: &SVector<T, 13>) -> Result<SVector<T, 12>, StateError> {
        let (w, admissible) = Self::unpressured_test(s);
        if !admissible {
            let (u, v, det) = (w[3], w[4], Self::cobasis_determinant(&w));
            Self::unpressured_error(w[0], s[0], s[1], u, v, det)?;
        }
        Ok(w)
    }

    /// The arithmetic of `unpressured_prim` without branches: the primitive variables
    /// (pressures 0) and whether they pass its one-pass test. The batched conversions
    /// ([`batch`]) run it for many cells in one loop.
    #[inline(always)]
    pub(crate) fn unpressured_test(s: &SVector<T, 13>) -> (SVector<T, 12>, bool) {
        let a_s = s[5];
        let (rs, rg) = (s[0] / a_s, s[1] / (T::one() - a_s));
        let rho = s[0] + s[1];
        let inv_rho = rho.recip();
        let (u, v) = (s[2] * inv_rho, s[3] * inv_rho);
        let z = T::zero();
        let w = prim_of_state(s, [rs, rg, u, v, z, z]);
        let det = Self::cobasis_determinant(&w);
        let admissible = (a_s > z)
            & (a_s < T::one())
            & (s[0] > z)
            & (s[1] > z)
            & (det > z)
            & all_finite([s[0], s[1], u, v, det]);
        (w, admissible)
    }

    /// The named checks of `unpressured_prim`, in their order, for a state that failed
    /// its one-pass test. Out of line (and marked cold): an admissible state never runs
    /// them, and inlined they would crowd the conversions' code.
    #[cold]
    #[inline(never)]
    fn unpressured_error(a_s: T, ms: T, mg: T, u: T, v: T, det: T) -> Result<(), StateError> {
        check_fraction("alpha_s", a_s)?;
        check_positive("alpha_s_rho_s", ms)?;
        check_positive("alpha_g_rho_g", mg)?;
        check_finite("u", u)?;
        check_finite("v", v)?;
        check_positive("det E", det)
    }

    /// The arithmetic of `prim_with_shear` without branches, for the batched
    /// conversions: the result, whether it passes the tests of `unpressured_prim` and
    /// `set_pressures`, and whether the shear energy's arithmetic had its exact path
    /// ([`ShearEnergy::plane_energy_and_stress_branchless`]).
    #[inline(always)]
    fn prim_with_shear_test(&self, s: &SVector<T, 13>) -> (PrimWithShear<T>, bool, bool) {
        let (mut w, unpressured) = Self::unpressured_test(s);
        let (ee, dev, exact) = self
            .solid
            .shear()
            .plane_energy_and_stress_branchless(w[1], &Self::finger(&w));
        let (energies, pressured) = self.pressures_test(&mut w, s, ee);
        ((w, dev, energies), unpressured & pressured, exact)
    }

    /// The solid's specific shear energy and deviator at `w` in their form without
    /// branches, the test of `check_local`, and whether the shear energy's arithmetic had
    /// its exact path.
    #[inline(always)]
    fn local_test_and_shear(&self, w: &SVector<T, 12>) -> (T, PlaneDeviator<T>, bool, bool) {
        let admissible = self.local_test(w);
        let (ee, dev, exact) = self
            .solid
            .shear()
            .plane_energy_and_stress_branchless(w[1], &Self::finger(w));
        (ee, dev, admissible, exact)
    }

    /// The primitive variables of a stored state with the solid's deviator and the
    /// phases' full specific energies `(e_s, e_g)`, from one evaluation of the shear
    /// energy (the errors of [`Model::prim`]).
    #[inline(always)]
    fn prim_with_shear(&self, s: &SVector<T, 13>) -> Result<PrimWithShear<T>, StateError> {
        let mut w = Self::unpressured_prim(s)?;
        let (ee, dev) = self
            .solid
            .shear()
            .plane_energy_and_stress(w[1], &Self::finger(&w));
        let energies = self.set_pressures(&mut w, s, ee)?;
        Ok((w, dev, energies))
    }

    /// The phase pressures of stored state `s` into `w`, given the solid's specific shear
    /// energy `ee`; returns the phases' full specific energies `(e_s, e_g)`.
    #[inline(always)]
    fn set_pressures(
        &self,
        w: &mut SVector<T, 12>,
        s: &SVector<T, 13>,
        ee: T,
    ) -> Result<[T; 2], StateError> {
        // One test first, as in `unpressured_prim`; the named checks find the culprit.
        let ([es, eg], admissible) = self.pressures_test(w, s, ee);
        if !admissible {
            self.pressure_error([w[1], w[2]], [es - ee, eg])?;
        }
        Ok([es, eg])
    }

    /// The arithmetic of `set_pressures` without branches: writes the pressures and
    /// returns the phase energies and whether the pressures pass its one-pass test.
    #[inline(always)]
    fn pressures_test(&self, w: &mut SVector<T, 12>, s: &SVector<T, 13>, ee: T) -> ([T; 2], bool) {
        let (es, eg) = (s[11] / s[0], s[12] / s[1]);
        let (eos_s, eos_g) = (self.solid.eos(), self.fluid.eos());
        let (rs, rg, es_hydro) = (w[1], w[2], es - ee);
        let (ps, pg) = (eos_s.pressure(rs, es_hydro), eos_g.pressure(rg, eg));
        let admissible = (rs > T::zero())
            & (rg > T::zero())
            & (ps > eos_s.pressure_floor(rs))
            & (pg > eos_g.pressure_floor(rg))
            & all_finite([rs, rg, es_hydro, eg, ps, pg]);
        w[5] = ps;
        w[6] = pg;
        ([es, eg], admissible)
    }

    /// The named checks of `set_pressures` (cold, as `unpressured_error`).
    #[cold]
    #[inline(never)]
    fn pressure_error(&self, [rs, rg]: [T; 2], [es, eg]: [T; 2]) -> Result<(), StateError> {
        phase_pressure(self.solid.eos(), "p_s", rs, es)?;
        phase_pressure(self.fluid.eos(), "p_g", rg, eg)?;
        Ok(())
    }

    /// The checks of [`Model::local`] on primitive variables: one test on all of them
    /// first, as in `unpressured_prim`, and the named checks only where it fails.
    #[inline(always)]
    fn check_local(&self, w: &SVector<T, 12>) -> Result<(), StateError> {
        if self.local_test(w) {
            return Ok(());
        }
        self.local_error(w)
    }

    /// The one-pass test of `check_local`, without branches.
    #[inline(always)]
    fn local_test(&self, w: &SVector<T, 12>) -> bool {
        let (eos_s, eos_g) = (self.solid.eos(), self.fluid.eos());
        let (a_s, rs, rg, ps, pg) = (w[0], w[1], w[2], w[5], w[6]);
        let det = Self::cobasis_determinant(w);
        let z = T::zero();
        (a_s > z)
            & (a_s < T::one())
            & (rs > z)
            & (rg > z)
            & (det > z)
            & (ps > eos_s.pressure_floor(rs))
            & (pg > eos_g.pressure_floor(rg))
            & all_finite([
                rs, rg, w[3], w[4], ps, pg, w[7], w[8], w[9], w[10], w[11], det,
            ])
    }

    /// The named checks of `check_local`, in their order (cold, as `unpressured_error`).
    #[cold]
    #[inline(never)]
    fn local_error(&self, w: &SVector<T, 12>) -> Result<(), StateError> {
        let (rs, rg, ps, pg) = (w[1], w[2], w[5], w[6]);
        Self::check_prim(w)?;
        let name = |mut e: StateError, variable: &'static str| {
            e.variable = variable.into();
            e
        };
        self.solid
            .eos()
            .try_sound_speed_sq(rs, ps)
            .map_err(|e| name(e, "p_s"))?;
        self.fluid
            .eos()
            .try_sound_speed_sq(rg, pg)
            .map_err(|e| name(e, "p_g"))?;
        Ok(())
    }

    /// The named checks of [`Model::local`] on the primitive variables besides the
    /// pressures, in their order.
    fn check_prim(w: &SVector<T, 12>) -> Result<(), StateError> {
        check_fraction("alpha_s", w[0])?;
        check_positive("rho_s", w[1])?;
        check_positive("rho_g", w[2])?;
        check_finite("u", w[3])?;
        check_finite("v", w[4])?;
        check_positive("det E", Self::cobasis_determinant(w))?;
        for k in 7..12 {
            check_finite("cobasis", w[k])?;
        }
        Ok(())
    }

    /// The local state of checked primitive variables `w` (admissible pressures
    /// included), given the solid's specific shear energy `ee` and deviator `dev` at them.
    #[inline(always)]
    fn assemble(&self, w: &SVector<T, 12>, ee: T, dev: &PlaneDeviator<T>) -> SolidFluidLocal<T> {
        let (state, phase_energy, energy) = self.assembled_state(w, ee);
        self.finish(w, dev, state, phase_energy, energy)
    }

    /// The stored state of checked primitive variables `w`, given the solid's specific
    /// shear energy `ee` at them, with the phases' full specific energies `(e_s, e_g)`
    /// and the specific total energy `E`.
    #[inline(always)]
    fn assembled_state(&self, w: &SVector<T, 12>, ee: T) -> (SVector<T, 13>, [T; 2], T) {
        let (a_s, rs, rg, u, v, ps, pg) = (w[0], w[1], w[2], w[3], w[4], w[5], w[6]);
        let (eos_s, eos_g) = (self.solid.eos(), self.fluid.eos());
        let (ms, mg) = (a_s * rs, (T::one() - a_s) * rg);
        let rho = ms + mg;
        let es = eos_s.internal_energy(rs, ps) + ee;
        let eg = eos_g.internal_energy(rg, pg);
        let energy = (ms * es + mg * eg) / rho + T::lit(0.5) * (u * u + v * v);
        let state = state_of_prim(
            w,
            [ms, mg, rho * u, rho * v, rho * energy, ms * es, mg * eg],
        );
        (state, [es, eg], energy)
    }

    /// The local state of stored state `s` from its `prim_with_shear`: the total energy
    /// is that of the phases, the other stored components those of `s`.
    #[inline(always)]
    fn local_of_prim_with_shear(
        &self,
        s: &SVector<T, 13>,
        (w, dev, energies): &PrimWithShear<T>,
    ) -> SolidFluidLocal<T> {
        let rho = s[0] + s[1];
        let (u, v) = (w[3], w[4]);
        let energy = (s[11] + s[12]) / rho + T::lit(0.5) * (u * u + v * v);
        let mut state = *s;
        state[4] = rho * energy;
        self.finish(w, dev, state, *energies, energy)
    }

    /// The mixture's longitudinal sound speed (spec §2.7) at volume fraction `a_s`,
    /// phase densities and pressures, and mixture density `rho`:
    /// `c^2 = Y_s (c_s^2 + 4/3 mu/rho_s) + Y_g c_g^2
    ///      = (alpha_s (K_s + 4/3 mu) + alpha_g K_g)/rho`, one division, not four.
    #[inline(always)]
    fn mixture_sound_speed(&self, a_s: T, [rs, rg]: [T; 2], [ps, pg]: [T; 2], rho: T) -> T {
        let a_g = T::one() - a_s;
        let mu = self.solid.shear().shear_modulus();
        let k_s = self.solid.eos().bulk_modulus(rs, ps) + T::lit(4.0 / 3.0) * mu;
        let k_g = self.fluid.eos().bulk_modulus(rg, pg);
        ((a_s * k_s + a_g * k_g) / rho).sqrt()
    }

    /// Which faces transmit shear ([`Model::transmits_shear`]): `(true, _)` all of them
    /// (no sliding), `(false, alpha_lim)` those with `alpha_s >= alpha_lim` on both sides
    /// ([`transmits_shear_between`]). Taken once per batch by the batched HLLC, so that
    /// its loop over the faces has no branch on the model.
    #[inline(always)]
    pub(super) fn shear_transmission(&self) -> (bool, T) {
        match self.sliding {
            None => (true, T::zero()),
            Some(s) => (false, s.alpha_lim),
        }
    }

    /// The arithmetic of [`Model::star_state`], with the star shear energy and deviator
    /// (`shear(rho*_s, G*)`) and each phase's star energy (`energy(eos, jump, rho, p)`)
    /// as given, each with a flag; the flag of the result is theirs combined.
    /// `star_state` passes the scalar functions (always flagged), the batched HLLC their
    /// forms without branches (`batch`), so that both compute the same bits where the
    /// flags are set.
    #[inline(always)]
    pub(super) fn star_state_with(
        &self,
        l: &SolidFluidLocal<T>,
        star: &Star<T>,
        shear: impl Fn(T, &PlaneFinger<T>) -> (T, PlaneDeviator<T>, bool),
        energy: impl Fn(&E, &PhaseJump<T>, T, T) -> (T, bool),
    ) -> (SVector<T, 13>, bool) {
        let w = &l.prim;
        let (a_s, rs, rg, v, ps, pg) = (w[0], w[1], w[2], w[4], w[5], w[6]);
        let (a1, a2, b1, b2, c3) = (w[7], w[8], w[9], w[10], w[11]);
        let r = star.compression;
        // Cobasis jump (spec §3.3): A(u - S) + B v is continuous, B and C are invariant.
        let shift = (v - star.v) / (star.u - star.wave_speed);
        let (a1s, a2s) = (a1 * r + b1 * shift, a2 * r + b2 * shift);
        let rss = rs * r;
        let (ee_star, dev_star, exact) = shear(rss, &PlaneFinger::of_cobasis(a1s, a2s, b1, b2, c3));
        // General tangential volume term Theta (spec §3.4).
        let (vs, vss) = (rs.recip(), rss.recip());
        let theta = (b1 * (vs * a1 - vss * a1s) + b2 * (vs * a2 - vss * a2s)) / (b1 * b1 + b2 * b2);
        let solid_jump = PhaseJump {
            volume: vs,
            volume_star: vss,
            energy: l.phase_energy[0],
            shear_energy_star: ee_star,
            s11_star: dev_star.s11,
            sigma11: l.s11 - ps,
            theta,
            s12_star: dev_star.s12,
            sigma12: l.s12,
        };
        let (es, solid_ok) = energy(self.solid.eos(), &solid_jump, rs, ps);
        let (eg, fluid_ok) = energy(
            self.fluid.eos(),
            &fluid_jump(rg, pg, l.phase_energy[1], r),
            rg,
            pg,
        );
        let (ms, mg) = (l.state[0] * r, l.state[1] * r);
        let rho = l.rho() * r;
        let state = SVector::from([
            ms,
            mg,
            rho * star.u,
            rho * star.v,
            rho * star.energy,
            a_s,
            a1s,
            b1,
            a2s,
            b2,
            c3,
            ms * es,
            mg * eg,
        ]);
        (state, exact & solid_ok & fluid_ok)
    }

    /// The local state of checked primitive variables `w`, with the solid deviator `dev`,
    /// the stored state `state` they stand for (its total energy that of the phases),
    /// the phases' full specific energies and the mixture specific total energy: adds
    /// the sound speed and the mixture stresses.
    #[inline(always)]
    fn finish(
        &self,
        w: &SVector<T, 12>,
        dev: &PlaneDeviator<T>,
        state: SVector<T, 13>,
        phase_energy: [T; 2],
        energy: T,
    ) -> SolidFluidLocal<T> {
        let (a_s, rs, rg, ps, pg) = (w[0], w[1], w[2], w[5], w[6]);
        let sound_speed = self.mixture_sound_speed(a_s, [rs, rg], [ps, pg], state[0] + state[1]);
        let (s11, s12) = (dev.s11, dev.s12);
        SolidFluidLocal {
            prim: *w,
            state,
            energy,
            sound_speed,
            phase_energy,
            s11,
            s12,
            s33: dev.s33,
        }
    }
}

/// The mixture normal stress `sigma_11 = alpha_s (S_11 - p_s) - alpha_g p_g` (Pa) at
/// primitive variables `w` with the solid's `S_11`.
#[inline(always)]
pub(super) fn mixture_sigma11<T: Real>(w: &SVector<T, 12>, s11: T) -> T {
    let a_s = w[0];
    a_s * (s11 - w[5]) - (T::one() - a_s) * w[6]
}

/// Whether a face between solid fractions `a_l` and `a_r` transmits shear, for the
/// `transmission` of [`SolidFluid::shear_transmission`] (without a branch).
#[inline(always)]
pub(super) fn transmits_shear_between<T: Real>((always, lim): (bool, T), a_l: T, a_r: T) -> bool {
    always | ((a_l >= lim) & (a_r >= lim))
}

/// The primitive variables of stored state `s` from the computed ones `rho_s, rho_g, u,
/// v, p_s, p_g`: the volume fraction and the cobasis are copies (stored order `A1, B1,
/// A2, B2` at 6..10, primitive order `A1, A2, B1, B2` at 7..10).
#[inline(always)]
pub(super) fn prim_of_state<T: Real>(
    s: &SVector<T, 13>,
    [rs, rg, u, v, ps, pg]: [T; 6],
) -> SVector<T, 12> {
    SVector::from([s[5], rs, rg, u, v, ps, pg, s[6], s[8], s[7], s[9], s[10]])
}

/// The stored state of primitive variables `w` from its computed components
/// `alpha_s rho_s, alpha_g rho_g, rho u, rho v, rho E, alpha_s rho_s e_s,
/// alpha_g rho_g e_g`: the volume fraction and the cobasis are copies.
#[inline(always)]
pub(super) fn state_of_prim<T: Real>(
    w: &SVector<T, 12>,
    [ms, mg, mu, mv, me, mes, meg]: [T; 7],
) -> SVector<T, 13> {
    SVector::from([
        ms, mg, mu, mv, me, w[0], w[7], w[9], w[8], w[10], w[11], mes, meg,
    ])
}

/// Primitive variables, solid deviator and the phases' full specific energies
/// `(e_s, e_g)` of a stored state.
type PrimWithShear<T> = (SVector<T, 12>, PlaneDeviator<T>, [T; 2]);

/// Local state of [`SolidFluid`].
///
/// 32 numbers: the mixture density `alpha_s rho_s + alpha_g rho_g` and stresses
/// `sigma_11 = alpha_s (S_11 - p_s) - alpha_g p_g`, `sigma_12 = alpha_s S_12`, a few
/// operations from the fields, are not stored. The schemes copy several local states
/// per cell and sweep, and at 256 bytes (f64) the C library's `memcpy` takes 29
/// instructions for one, against 52 at the 272 bytes of 34 numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolidFluidLocal<T> {
    prim: SVector<T, 12>,
    state: SVector<T, 13>,
    energy: T,
    sound_speed: T,
    /// Full specific energies `(e_s, e_g)`.
    phase_energy: [T; 2],
    /// Solid deviator `S_11, S_12` and the out-of-plane `S_33` (the hoop stress of the
    /// axisymmetric sources).
    s11: T,
    s12: T,
    s33: T,
}

impl<T: Real> SolidFluidLocal<T> {
    /// The primitive variables.
    pub fn prim(&self) -> &SVector<T, 12> {
        &self.prim
    }

    /// Solid deviatoric stresses `(S_11, S_12)` (Pa).
    pub fn solid_deviator(&self) -> (T, T) {
        (self.s11, self.s12)
    }

    /// Mixture density `rho` (kg m⁻³).
    #[inline]
    fn rho(&self) -> T {
        self.state[0] + self.state[1]
    }

    /// Mixture normal stress `sigma_11 = alpha_s (S_11 - p_s) - alpha_g p_g` (Pa).
    #[inline]
    fn sigma11(&self) -> T {
        mixture_sigma11(&self.prim, self.s11)
    }

    /// Mixture shear stress `sigma_12 = alpha_s S_12` (Pa).
    #[inline]
    fn sigma12(&self) -> T {
        self.prim[0] * self.s12
    }
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> Model<T> for SolidFluid<T, E, S> {
    type State = SVector<T, 13>;
    type Prim = SVector<T, 12>;
    type Local = SolidFluidLocal<T>;

    const STATE_NAMES: &'static [&'static str] = &[
        "alpha_s_rho_s",
        "alpha_g_rho_g",
        "rho_u",
        "rho_v",
        "rho_E",
        "alpha_s",
        "A1",
        "B1",
        "A2",
        "B2",
        "C3",
        "alpha_s_rho_s_e_s",
        "alpha_g_rho_g_e_g",
    ];
    const PRIM_NAMES: &'static [&'static str] = &[
        "alpha_s", "rho_s", "rho_g", "u", "v", "p_s", "p_g", "A1", "A2", "B1", "B2", "C3",
    ];

    fn prim(&self, s: &Self::State) -> Result<Self::Prim, StateError> {
        let mut w = Self::unpressured_prim(s)?;
        let ee = self.solid.shear().plane_specific_energy(&Self::finger(&w));
        self.set_pressures(&mut w, s, ee)?;
        Ok(w)
    }

    #[inline(always)]
    fn local(&self, w: &Self::Prim) -> Result<Self::Local, StateError> {
        self.check_local(w)?;
        let (ee, dev) = self
            .solid
            .shear()
            .plane_energy_and_stress(w[1], &Self::finger(w));
        Ok(self.assemble(w, ee, &dev))
    }

    /// One evaluation of the shear energy and deviator serves both the solid pressure
    /// and the stresses.
    ///
    /// The masses, momenta, cobasis and phase energies are those of `s` (not recomputed
    /// from the primitive variables); the total energy is that of the phases, as from
    /// [`Model::local`].
    #[inline(always)]
    fn local_of_state(&self, s: &Self::State) -> Result<Self::Local, StateError> {
        // What `local` checks besides is implied here: positive finite phase densities
        // and admissible pressures by `set_pressures`, finite cobasis entries by the
        // finite `det E`.
        self.prim_with_shear(s)
            .map(|p| self.local_of_prim_with_shear(s, &p))
    }

    /// The stored state and stresses of [`Model::local`], batched, without its sound
    /// speed.
    #[inline(always)]
    fn flux_states_at(
        &self,
        prims: &[Self::Prim],
        at: &[usize],
        out: &mut [FluxState<T, Self::State>],
        ok: &mut [bool],
    ) {
        self.flux_state_batch(prims, at, out, ok);
    }

    #[inline(always)]
    fn local_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [Self::Local],
        ok: &mut [bool],
    ) {
        self.local_of_state_batch(states, at, out, ok);
    }

    #[inline(always)]
    fn nonconservative_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [(Self::State, Self::State)],
        ok: &mut [bool],
    ) {
        self.nonconservative_of_state_batch(states, at, out, ok);
    }

    #[inline(always)]
    fn signal_speeds_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [(T, T)],
        ok: &mut [bool],
    ) {
        self.signal_speeds_of_state_batch(states, at, out, ok);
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
            rho: l.rho(),
            u: l.prim[3],
            v: l.prim[4],
            sigma11: l.sigma11(),
            sigma12: l.sigma12(),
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

    /// `H` and `K` of spec §1.5 (see `SolidFluid::coefficients`).
    fn nonconservative(&self, l: &Self::Local) -> (Self::State, Self::State) {
        Self::coefficients(&l.prim, l.s11, l.s12)
    }

    /// The coefficients need the pressures and the deviator, not the sound speeds or
    /// the energies.
    #[inline(always)]
    fn nonconservative_of_state(
        &self,
        s: &Self::State,
    ) -> Result<(Self::State, Self::State), StateError> {
        let (w, dev, _) = self.prim_with_shear(s)?;
        Ok(Self::coefficients(&w, dev.s11, dev.s12))
    }

    #[inline(always)]
    fn hllc_at<'a>(
        &self,
        faces: impl Fn(usize) -> (&'a Self::Local, &'a Self::Local),
        at: &[usize],
        write: impl FnMut(usize, FaceFlux<T, Self::State>),
    ) where
        Self::Local: 'a,
    {
        self.hllc_batch(faces, at, write);
    }

    #[inline(always)]
    fn star_state(&self, l: &Self::Local, star: &Star<T>) -> Self::State {
        let shear = self.solid.shear();
        let (state, _) = self.star_state_with(
            l,
            star,
            #[inline(always)]
            |rho, g| {
                let (ee, dev) = shear.plane_energy_and_stress(rho, g);
                (ee, dev, true)
            },
            #[inline(always)]
            |eos, jump, rho, p| (star_energy(eos, jump, rho, p), true),
        );
        state
    }

    #[inline(always)]
    fn transmits_shear(&self, l: &Self::Local, r: &Self::Local) -> bool {
        transmits_shear_between(self.shear_transmission(), l.prim[0], r.prim[0])
    }

    /// Slip: negate `u`, `A2` and `B1` (so `sigma_12` changes sign and the face is
    /// traction-free tangentially); no slip: negate `u` and `v`, keep the cobasis.
    fn mirror(&self, w: &Self::Prim, wall: Wall) -> Self::Prim {
        let mut m = *w;
        m[3] = -m[3];
        match wall {
            Wall::Slip => {
                m[8] = -m[8];
                m[9] = -m[9];
            }
            Wall::NoSlip => m[4] = -m[4],
        }
        m
    }

    #[inline]
    fn sliding(&self) -> Option<GhostFluid> {
        self.sliding.and_then(|s| s.ghost_fluid)
    }

    #[inline]
    fn is_solid(&self, s: &Self::State) -> bool {
        self.sliding.is_some_and(|sl| s[5] >= sl.alpha_lim)
    }

    fn with_tangential_velocity(&self, l: &Self::Local, v: T) -> Self::Local {
        let mut out = *l;
        out.energy = l.energy + T::lit(0.5) * (v * v - l.prim[4] * l.prim[4]);
        out.prim[4] = v;
        out.state[3] = l.rho() * v;
        out.state[4] = l.rho() * out.energy;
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
        let a_s = l.prim[0];
        Profile {
            alpha: a_s,
            rho: l.rho(),
            u: l.prim[3],
            v: l.prim[4],
            p: a_s * l.prim[5] + (T::one() - a_s) * l.prim[6],
            sigma11: l.sigma11(),
            sigma12: l.sigma12(),
        }
    }

    /// Swaps `rho u <-> rho v`, `A1 <-> B2` and `B1 <-> A2` (stored order
    /// `A1, B1, A2, B2` at 6..10).
    #[inline]
    fn swap_axes(&self, s: &Self::State) -> Self::State {
        super::swap_components(*s, &[(2, 3), (6, 9), (7, 8)])
    }

    /// Radial momentum `-(rho u^2 + alpha_s (S_33 - S_11))`; hoop cobasis `-flux_C3` (the
    /// mean face flux of `C3 u`); phase energies: the transport part from the mean face
    /// flux, the hoop work from the cell, `-flux_11 - alpha_s (p_s - S_33) u` and
    /// `-flux_12 - alpha_g p_g u`, with the cell's `S_11` and `S_33` (hoop) as its local
    /// state holds them.
    fn axisymmetric_source(&self, l: &Self::Local, flux: &Self::State) -> Self::State {
        let w = &l.prim;
        let (a_s, u, ps, pg) = (w[0], w[3], w[5], w[6]);
        let (s11, s33) = (l.s11, l.s33);
        let mut s = two_phase_axisymmetric_source(flux, l.rho() * u * u + a_s * (s33 - s11));
        s[10] = -flux[10];
        s[11] = -flux[11] - a_s * (ps - s33) * u;
        s[12] = -flux[12] - (T::one() - a_s) * pg * u;
        s
    }
}
