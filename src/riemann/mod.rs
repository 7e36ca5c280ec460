//! Approximate Riemann solvers for the models of [`crate::model`].
//!
//! A solver takes the two states on either side of a face and returns what the
//! non-conservative Godunov scheme (49)–(50) needs from the face ([`FaceFlux`]): the
//! flux of the stored state sampled at `x/t = 0` (`F_1` in the conservative components,
//! `F_2` in the others), the face normal velocity `u_{i+1/2}` that multiplies `H`, and the
//! tangential velocities seen by the left and right cells, which multiply `K`.
//!
//! - [`Hllc`]: the paper's HLLC (§5.1; model spec §3): three waves `S_L`, `S_M`, `S_R`,
//!   star states from the Rankine–Hugoniot relations and the phase Hugoniots (47).
//! - [`Hll`]: two waves, one averaged intermediate state; more dissipative, no contact
//!   resolution. It treats the non-conservative variables as if they were conserved, so
//!   its predicted phase energies can disagree with the total energy in the first cell
//!   of a gas next to a stiff liquid or solid; the pressure relaxation then keeps that
//!   cell's volume fractions for the step. It is more dissipative at contacts, and a
//!   solid receding fast from a gas needs the residual-solid reset with it as with
//!   HLLC (`docs/validation.md`): prefer [`Hllc`] for solid–fluid interfaces.
//!
//! Both use Davis' wave-speed estimates with the model's mixture longitudinal sound
//! speed: `S_L = min(u_L - c_L, u_R - c_R)`, `S_R = max(u_L + c_L, u_R + c_R)`.

mod hll;
mod hllc;

pub use hll::Hll;
pub use hllc::{Hllc, HllcWaves};

use crate::Real;
use crate::model::{Mechanics, Model};

/// What a face contributes to the update of its two cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceFlux<T, S> {
    /// The flux of the stored state (units of the state times m s⁻¹).
    pub flux: S,
    /// The face normal velocity `u_{i+1/2}` (m s⁻¹).
    pub u: T,
    /// The tangential velocity on the left side of the contact, used by the left cell.
    pub v_left: T,
    /// The tangential velocity on the right side of the contact, used by the right cell.
    pub v_right: T,
}

impl<T: Real, S> FaceFlux<T, S> {
    /// The state `local` (with mechanics `m`) carried across the face unchanged: its
    /// physical flux `F(V)`, its normal velocity and its tangential velocity on both
    /// sides. What every consistent solver gives between two equal states, and at a
    /// supersonic face.
    #[inline]
    pub fn physical<M: Model<T, State = S>>(model: &M, local: &M::Local, m: &Mechanics<T>) -> Self {
        FaceFlux {
            flux: model.flux(local),
            u: m.u,
            v_left: m.v,
            v_right: m.v,
        }
    }
}

/// An approximate Riemann solver for model `M`.
pub trait RiemannSolver<T: Real, M: Model<T>>: Clone + std::fmt::Debug + Send + Sync {
    /// The face flux between `left` and `right`.
    fn solve(&self, model: &M, left: &M::Local, right: &M::Local) -> FaceFlux<T, M::State>;

    /// The fluxes of the faces `at`, with `faces(f)` the left and right states of face
    /// `f`: `write(f, flux)` is called once for each face of `at`, in order, with what
    /// [`RiemannSolver::solve`] gives, to the bit. A solver may compute several faces at a
    /// time; the default solves one after the other.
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
        solve_each(self, model, faces, at, write);
    }
}

/// [`RiemannSolver::solve_at`] one face after the other.
#[inline(always)]
pub(crate) fn solve_each<'a, T: Real, M: Model<T>, R: RiemannSolver<T, M>>(
    solver: &R,
    model: &M,
    faces: impl Fn(usize) -> (&'a M::Local, &'a M::Local),
    at: &[usize],
    mut write: impl FnMut(usize, FaceFlux<T, M::State>),
) where
    M::Local: 'a,
{
    for &f in at {
        let (left, right) = faces(f);
        write(f, solver.solve(model, left, right));
    }
}

/// Davis' wave-speed estimates `(S_L, S_R)`.
#[inline]
pub fn davis_speeds<T: Real>(l: &Mechanics<T>, r: &Mechanics<T>) -> (T, T) {
    (
        (l.u - l.sound_speed).min(r.u - r.sound_speed),
        (l.u + l.sound_speed).max(r.u + r.sound_speed),
    )
}

/// The upwind state's flux and velocities when both waves run the same way
/// (`S_L >= 0` or `S_R <= 0`), `None` otherwise.
#[inline]
pub(crate) fn supersonic<T: Real, M: Model<T>>(
    model: &M,
    left: &M::Local,
    right: &M::Local,
    (l, r): (&Mechanics<T>, &Mechanics<T>),
    (sl, sr): (T, T),
) -> Option<FaceFlux<T, M::State>> {
    if sl >= T::zero() {
        Some(FaceFlux::physical(model, left, l))
    } else if sr <= T::zero() {
        Some(FaceFlux::physical(model, right, r))
    } else {
        None
    }
}
