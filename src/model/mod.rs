//! Equation systems ("models") that the finite-volume scheme solves, in one space
//! direction `x` with a tangential velocity component `v`.
//!
//! Each model is the paper's system written as (49)–(50),
//!
//! ```text
//! d_t U + d_x F_1(U) = 0,                          (conservative part)
//! d_t Q + d_x F_2 + H d_x u + K d_x v = 0,          (non-conservative part)
//! ```
//!
//! with the stored state `V = (U, Q)`. Three models share the scheme:
//!
//! | model | stored state `V` | for |
//! |---|---|---|
//! | [`Euler`] | `rho, rho u, rho v, rho E` (4) | one fluid |
//! | [`TwoFluid`] | `alpha_1 rho_1, alpha_2 rho_2, rho u, rho v, rho E, alpha_1, alpha_k rho_k e_k` (8) | two fluids, no cobasis |
//! | [`SolidFluid`] | the 13 variables of (31), cobasis included | an elastic(–plastic) solid and a fluid |
//!
//! A scene pays only for what it models: a gas carries 4 numbers per cell, not 13.
//!
//! The [`Model`] trait is what the Riemann solvers ([`crate::riemann`]), the driver
//! ([`crate::scheme`]) and the relaxation operators ([`crate::relax`]) need to know about
//! a system. Every flux of these systems is *transport plus stress*:
//! `F(V) = u V + stress_flux(sigma_11, sigma_12, u, v)`, where the stress part is
//! `-sigma_11` in the normal momentum, `-sigma_12` in the tangential momentum and
//! `-(sigma_11 u + sigma_12 v)` in the energy; so a star state and its stresses are all a
//! solver needs to build a flux.

mod euler;
mod phase;

pub(crate) use phase::{check_fraction, check_positive};
mod solid_fluid;
mod two_fluid;

pub use euler::Euler;
pub use euler::EulerLocal;
#[cfg(test)]
pub(crate) use solid_fluid::varied_states;
pub use solid_fluid::{Sliding, SolidFluid, SolidFluidLocal};
pub use two_fluid::{TwoFluid, TwoFluidLocal};

use crate::{Real, StateError};
use nalgebra::SVector;
use std::fmt::Debug;
use std::ops::{Add, Index, IndexMut, Mul, Sub};

/// A fixed-size vector of reals: a stored state or a primitive vector.
pub trait Vector<T>:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<T, Output = Self>
    + Index<usize, Output = T>
    + IndexMut<usize>
{
    /// Number of components.
    const LEN: usize;
    /// The zero vector.
    fn zeros() -> Self;
}

impl<T: Real, const N: usize> Vector<T> for SVector<T, N> {
    const LEN: usize = N;
    #[inline]
    fn zeros() -> Self {
        SVector::zeros()
    }
}

/// The mechanical quantities of a state that every solver needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanics<T> {
    /// Mixture density `rho` (kg m⁻³).
    pub rho: T,
    /// Normal velocity `u` (m s⁻¹).
    pub u: T,
    /// Tangential velocity `v` (m s⁻¹).
    pub v: T,
    /// Mixture normal stress `sigma_11` (Pa; `-p` for a fluid).
    pub sigma11: T,
    /// Mixture shear stress `sigma_12` (Pa; 0 for a fluid).
    pub sigma12: T,
    /// Mixture specific total energy `E` (J kg⁻¹).
    pub energy: T,
    /// Sound speed for wave-speed estimates and the CFL condition (m s⁻¹): the frozen
    /// mixture longitudinal speed `c^2 = sum_k Y_k c_k^2` with `c_s^2 + 4/3 mu/rho_s` for
    /// the solid (paper §5.1.4).
    pub sound_speed: T,
}

/// A stored state with the velocity and the stresses of its physical flux: what the
/// MUSCL–Hancock predictor reads of its face states (spec §7.3, item 3), without the
/// sound speed and the energies that the rest of a local state carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluxState<T, S> {
    /// The stored state `V`.
    pub state: S,
    /// Normal velocity `u` (m s⁻¹).
    pub u: T,
    /// Tangential velocity `v` (m s⁻¹).
    pub v: T,
    /// Mixture normal stress `sigma_11` (Pa).
    pub sigma11: T,
    /// Mixture shear stress `sigma_12` (Pa).
    pub sigma12: T,
}

impl<T: Real, S: Vector<T>> FluxState<T, S> {
    /// The flux state of a local state of `model`.
    #[inline(always)]
    pub fn of<M: Model<T, State = S>>(model: &M, local: &M::Local) -> Self {
        let m = model.mechanics(local);
        FluxState {
            state: model.state(local),
            u: m.u,
            v: m.v,
            sigma11: m.sigma11,
            sigma12: m.sigma12,
        }
    }

    /// The physical flux `F(V) = u V + stress_flux` ([`Model::flux`], with its bits).
    #[inline(always)]
    pub fn flux<M: Model<T, State = S>>(&self, model: &M) -> S {
        self.state * self.u + model.stress_flux(self.sigma11, self.sigma12, self.u, self.v)
    }
}

/// The HLLC star state on one side `K` of the contact (model spec §3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Star<T> {
    /// Outer wave speed `S_K`.
    pub wave_speed: T,
    /// Contact speed `u* = S_M`.
    pub u: T,
    /// Tangential velocity `v*_K` on this side.
    pub v: T,
    /// Star normal stress `sigma*_11`.
    pub sigma11: T,
    /// Star shear stress `sigma*_12`.
    pub sigma12: T,
    /// Star mixture specific total energy `E*_K`.
    pub energy: T,
    /// Compression across the wave, `(S_K - u_K)/(S_K - u*) = rho*_K/rho_K`.
    pub compression: T,
}

/// How a wall treats the tangential velocity (model spec §7.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wall {
    /// Free slip: the ghost mirrors the normal velocity only.
    Slip,
    /// No slip: the ghost also reverses the tangential velocity.
    NoSlip,
}

/// Which cell receives which of the two Riemann problems solved at a solid–fluid face
/// (model spec §4.2, step 1). Both solve `HLLC(V_i, V_{i+1}[v <- v_i])` and
/// `HLLC(V_i[v <- v_{i+1}], V_{i+1})`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GhostFluid {
    /// Cell `i` takes the problem in which its *neighbour* carries `v_i` (the neighbour is
    /// a ghost with the cell's own tangential velocity): the textbook ghost-fluid rule and
    /// the spec's recommended reading. The solid side sees a traction-free tangential
    /// boundary, the fluid side keeps its own tangential velocity.
    Swapped,
    /// The paper's wording taken literally: cell `i` takes the problem in which *its own*
    /// tangential velocity is replaced by `v_{i+1}`. Kept to reproduce and test the
    /// difference: it drags the fluid and puts spurious shear into the solid.
    Literal,
}

/// Named values of a cell for output, all mixture quantities in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile<T> {
    /// Solid (or first-phase) volume fraction; 1 for a single fluid.
    pub alpha: T,
    /// Mixture density (kg m⁻³).
    pub rho: T,
    /// Normal velocity (m s⁻¹).
    pub u: T,
    /// Tangential velocity (m s⁻¹).
    pub v: T,
    /// Mixture pressure `sum_k alpha_k p_k` (Pa).
    pub p: T,
    /// Mixture normal stress (Pa).
    pub sigma11: T,
    /// Mixture shear stress (Pa).
    pub sigma12: T,
}

/// An equation system solved by the scheme. See the module documentation.
///
/// Conversions are checked: a state that is not physical (a volume fraction outside
/// `(0, 1)`, a non-positive density or `det E`, an inadmissible pressure, a NaN) gives a
/// [`StateError`] naming the variable.
pub trait Model<T: Real>: Clone + Debug + Send + Sync + 'static {
    /// The stored state `V = (U, Q)`.
    type State: Vector<T>;
    /// The primitive variables, reconstructed by MUSCL.
    type Prim: Vector<T>;
    /// A validated state with everything derived from it that the solvers need.
    type Local: Copy + Debug + Send + Sync + 'static;

    /// Names of the stored-state components, in order (for output and errors).
    const STATE_NAMES: &'static [&'static str];
    /// Names of the primitive components, in order.
    const PRIM_NAMES: &'static [&'static str];

    /// Primitive variables of a stored state.
    fn prim(&self, state: &Self::State) -> Result<Self::Prim, StateError>;
    /// The local state (derived thermodynamics and mechanics) of primitive variables.
    fn local(&self, prim: &Self::Prim) -> Result<Self::Local, StateError>;
    /// The local state of a stored state: `local(prim(state))`, with the same result and
    /// the same error. Models override it where the two conversions share work (the
    /// solid's shear energy and deviator come from one evaluation of `G`).
    #[inline]
    fn local_of_state(&self, state: &Self::State) -> Result<Self::Local, StateError> {
        self.prim(state).and_then(|w| self.local(&w))
    }
    /// [`Model::local`] of `prims[i]` for each `i` of `at`: where it succeeds, the local
    /// state goes to `out[i]` and `ok[i]` is set; where it fails, `ok[i]` is cleared and
    /// `out[i]` left alone ([`Model::local`] gives the error).
    ///
    /// The batched conversions give the bits of one call per cell. The defaults make
    /// those calls; a model overrides them where several cells can share vector
    /// instructions ([`SolidFluid`] converts blocks of cells in one vectorized loop),
    /// and the schemes call them where they convert many cells at once (the stages of
    /// the MUSCL–Hancock step of a line, the validations after each sweep).
    #[inline(always)]
    fn local_at(
        &self,
        prims: &[Self::Prim],
        at: &[usize],
        out: &mut [Self::Local],
        ok: &mut [bool],
    ) {
        each_at(prims, at, (out, ok), |w| self.local(w));
    }

    /// [`Model::local_of_state`] of `states[i]` for each `i` of `at`, into `out[i]` and
    /// `ok[i]` as [`Model::local_at`].
    #[inline(always)]
    fn local_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [Self::Local],
        ok: &mut [bool],
    ) {
        each_at(states, at, (out, ok), |s| self.local_of_state(s));
    }

    /// [`Model::nonconservative_of_state`] of `states[i]` for each `i` of `at`, into
    /// `out[i]` and `ok[i]` as [`Model::local_at`].
    #[inline(always)]
    fn nonconservative_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [(Self::State, Self::State)],
        ok: &mut [bool],
    ) {
        each_at(states, at, (out, ok), |s| self.nonconservative_of_state(s));
    }

    /// The signal speeds `(|u| + c, |v| + c)` ([`signal_speeds`]) of
    /// [`Model::local_of_state`] of `states[i]` for each `i` of `at`, into `out[i]` and
    /// `ok[i]` as [`Model::local_at`], with the same bits: what the 2D validations need of
    /// each cell (its admissibility and its speeds, for the time step), without the rest
    /// of its local state.
    #[inline(always)]
    fn signal_speeds_of_state_at(
        &self,
        states: &[Self::State],
        at: &[usize],
        out: &mut [(T, T)],
        ok: &mut [bool],
    ) {
        each_at(states, at, (out, ok), |s| {
            self.local_of_state(s)
                .map(|l| signal_speeds(&self.mechanics(&l)))
        });
    }

    /// The [`FluxState`] of [`Model::local`] of `prims[i]` for each `i` of `at`, into
    /// `out[i]` and `ok[i]` as [`Model::local_at`], with the bits of the local state's:
    /// the MUSCL–Hancock predictor needs of its face states only their stored states and
    /// fluxes. The default converts each cell to its whole local state; a model overrides
    /// it where less costs less ([`SolidFluid`] computes no sound speed).
    #[inline(always)]
    fn flux_states_at(
        &self,
        prims: &[Self::Prim],
        at: &[usize],
        out: &mut [FluxState<T, Self::State>],
        ok: &mut [bool],
    ) {
        each_at(prims, at, (out, ok), |w| {
            self.local(w).map(|l| FluxState::of(self, &l))
        });
    }

    /// The stored state of a local state.
    fn state(&self, local: &Self::Local) -> Self::State;
    /// The primitive variables of a local state.
    fn prim_of(&self, local: &Self::Local) -> Self::Prim;
    /// Its mechanical quantities.
    fn mechanics(&self, local: &Self::Local) -> Mechanics<T>;

    /// The stress part of the flux: `-sigma_11` (normal momentum), `-sigma_12` (tangential
    /// momentum), `-(sigma_11 u + sigma_12 v)` (energy), zero elsewhere.
    fn stress_flux(&self, sigma11: T, sigma12: T, u: T, v: T) -> Self::State;

    /// The physical flux `F(V) = u V + stress_flux` ([`FluxState::flux`], which the
    /// MUSCL–Hancock predictor uses: a model that overrides this must give the same
    /// bits).
    #[inline]
    fn flux(&self, local: &Self::Local) -> Self::State {
        FluxState::of(self, local).flux(self)
    }

    /// The non-conservative coefficients `(H, K)` of (50) (zero in the `U` components).
    fn nonconservative(&self, local: &Self::Local) -> (Self::State, Self::State);

    /// [`Model::nonconservative`] of a stored state, with the error of
    /// [`Model::local_of_state`]: the same bits as converting it first. Models override
    /// it where the coefficients need less than the whole local state (the MUSCL–Hancock
    /// step takes them at the mean of its two predicted states).
    #[inline]
    fn nonconservative_of_state(
        &self,
        state: &Self::State,
    ) -> Result<(Self::State, Self::State), StateError> {
        self.local_of_state(state).map(|l| self.nonconservative(&l))
    }

    /// The full HLLC star state `V*_K` on the side of `local` (model spec §3.3–3.4).
    fn star_state(&self, local: &Self::Local, star: &Star<T>) -> Self::State;

    /// [`Hllc`](crate::riemann::Hllc)'s fluxes at the faces `at`, as
    /// [`RiemannSolver::solve_at`](crate::riemann::RiemannSolver::solve_at) gives them
    /// (`faces(f)`: the states on either side of face `f`; `write(f, flux)` once per face,
    /// in order, with the bits of `Hllc::solve`). Models override it with a batched form
    /// that solves several faces per instruction; the default solves one after the other.
    #[inline(always)]
    fn hllc_at<'a>(
        &self,
        faces: impl Fn(usize) -> (&'a Self::Local, &'a Self::Local),
        at: &[usize],
        write: impl FnMut(usize, crate::riemann::FaceFlux<T, Self::State>),
    ) where
        Self: Sized,
        Self::Local: 'a,
    {
        crate::riemann::solve_each(&crate::riemann::Hllc, self, faces, at, write);
    }

    /// Whether a face between these two states transmits shear (`sigma*_12` kept): true
    /// only between two solid states (spec §4.1); always false for fluids.
    fn transmits_shear(&self, left: &Self::Local, right: &Self::Local) -> bool;

    /// The ghost state beyond a wall: the state mirrored in the wall plane.
    fn mirror(&self, prim: &Self::Prim, wall: Wall) -> Self::Prim;

    /// The ghost-fluid treatment of the tangential velocity at sliding solid–fluid
    /// contacts (spec §4.2), or `None` when the model has none.
    fn sliding(&self) -> Option<GhostFluid>;

    /// Whether a cell counts as solid for the ghost-fluid treatment
    /// (`alpha_s >= alpha_lim`, spec §4.1); only called when [`Model::sliding`] is `Some`.
    fn is_solid(&self, state: &Self::State) -> bool;

    /// The same local state with tangential velocity `v` (a ghost-fluid state).
    fn with_tangential_velocity(&self, local: &Self::Local, v: T) -> Self::Local;

    /// The stored state with tangential velocity replaced by `v` at fixed density and
    /// internal energy.
    fn set_tangential_velocity(&self, state: &Self::State, v: T) -> Self::State;

    /// Density, normal and tangential momentum `(rho, rho u, rho v)` of a stored state.
    fn momenta(&self, state: &Self::State) -> (T, T, T);

    /// Named output values of a local state.
    fn profile(&self, local: &Self::Local) -> Profile<T>;

    /// The stored state seen with the axes `x` and `y` exchanged (model spec §7.4): the
    /// two momenta swap, and for a cobasis `E -> P E P` with `P` the `x <-> y` swap
    /// (`A1 <-> B2`, `A2 <-> B1`), so `G -> P G P`, `det E` keeps its sign and the
    /// unstrained state maps to itself. Scalars are unchanged. The map is its own inverse
    /// and exact (it only moves numbers), which is what lets the 2D driver run its
    /// `y`-sweeps with the 1D scheme of the `x` direction, and keep a step's states in
    /// both frames: applied twice, it must give the state back bit for bit.
    fn swap_axes(&self, state: &Self::State) -> Self::State;

    /// `r S_geo`: the geometric source of the axisymmetric form times the radius (model
    /// spec §7.5, `docs/axisymmetric.md` (G1)–(G8)), for a state held in the frame of a
    /// radial sweep: the normal velocity `u` is the radial one, the tangential `v` the
    /// axial one, `sigma_11 = sigma_rr`, `sigma_12 = sigma_xr`.
    ///
    /// `flux` is the radial flux through the cell (the mean of its two face fluxes). Every
    /// geometric term that is the `f u / r` of a divergence `div(f v)` is minus a radial
    /// flux over `r` and takes `-flux`, which makes the radial transport of that
    /// component the `r`-weighted finite volume (`docs/axisymmetric.md` §6): the masses,
    /// the axial momentum and the total energy, (G1), (G2), (G4); the hoop cobasis (G6),
    /// `-flux_C3`; the transport part `-alpha_k rho_k e_k u` of the phase energies (G7).
    /// The other terms take the cell values of `local`: the radial momentum
    /// `-(rho u^2 + sigma_thth - sigma_rr)` (G3), with
    /// `sigma_thth - sigma_rr = alpha_s (S_33 - S_11)`, exactly 0 without a deviator;
    /// the hoop work `alpha_k sigma_thth,k u` of the phase energies; nothing for the
    /// volume fraction and the in-plane cobasis.
    fn axisymmetric_source(&self, local: &Self::Local, flux: &Self::State) -> Self::State;
}

/// `convert` of `inputs[i]` for each `i` of `at`, written as the batched conversions of
/// [`Model`] write their results (`out[i]` where it succeeds, the success in `ok[i]`).
#[inline(always)]
fn each_at<I, O, E>(
    inputs: &[I],
    at: &[usize],
    (out, ok): (&mut [O], &mut [bool]),
    convert: impl Fn(&I) -> std::result::Result<O, E>,
) {
    for &i in at {
        ok[i] = write_ok(convert(&inputs[i]), &mut out[i]);
    }
}

/// The largest signal speeds of a local state along and across the frame's axis,
/// `(|u| + c, |v| + c)` (m s⁻¹), which bound the time step.
#[inline(always)]
pub fn signal_speeds<T: Real>(m: &Mechanics<T>) -> (T, T) {
    (m.u.abs() + m.sound_speed, m.v.abs() + m.sound_speed)
}

/// `result` into `out` if it is a value; whether it was.
#[inline(always)]
pub(crate) fn write_ok<V, E>(result: std::result::Result<V, E>, out: &mut V) -> bool {
    match result {
        Ok(v) => {
            *out = v;
            true
        }
        Err(_) => false,
    }
}

/// Exchanges components `a` and `b` of a state, for [`Model::swap_axes`].
#[inline]
pub(crate) fn swap_components<T, S: Vector<T>>(mut s: S, pairs: &[(usize, usize)]) -> S
where
    T: Copy,
{
    for &(a, b) in pairs {
        let t = s[a];
        s[a] = s[b];
        s[b] = t;
    }
    s
}
