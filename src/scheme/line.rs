//! One directional sweep over one grid line: the whole 1D scheme, shared by the 1D
//! driver ([`super::Simulation`]) and every line of the 2D driver
//! ([`super::PlaneSimulation`]).

use super::isa::widest;
use super::memo::{MemoSlices, forget, recall_unchanged, remember};
use super::{Boundary, Limiter, Reconstruction};
use crate::model::{FluxState, GhostFluid, Model, Vector};
use crate::relax::Relaxation;
use crate::riemann::{FaceFlux, RiemannSolver};
use crate::{Real, StateError};

/// Ghost cells on each side: enough for MUSCL.
pub(crate) const GHOSTS: usize = 2;

/// The non-conservative coefficients `(H, K)` of a cell.
type Coefficients<S> = (S, S);

/// What a sweep needs besides the line itself: the model and the numerical choices.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Numerics<'a, M, R, X> {
    pub model: &'a M,
    pub riemann: &'a R,
    pub relaxation: &'a X,
    pub reconstruction: Reconstruction,
}

/// Where a sweep takes the local states of its line's cells from.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LineLocals<'a, L> {
    /// Given by the caller, who validated the line (1D).
    Given(&'a [L]),
    /// Converted from the line's states by the sweep, all together
    /// ([`Model::local_of_state_at`]), into its own extended line (2D, whose validations
    /// keep no local states: at 700 × 300 cells those were 54 MB written per validation
    /// and read again by the sweep, `docs/performance.md`, change 28). `filler` is any
    /// valid local state, to size the buffer with. A cell whose conversion fails is
    /// named by [`LineSweep::unconverted`]; the sweep's results are then meaningless.
    Converted {
        /// Any valid local state.
        filler: &'a L,
    },
}

/// Scratch buffers of one line, reused from sweep to sweep (one per thread in 2D).
#[derive(Debug, Clone)]
pub(crate) struct LineSweep<T: Real, M: Model<T>> {
    locals: Vec<M::Local>,
    /// The MUSCL–Hancock face states of the extended cells whose `reconstructed` flag is
    /// set; the others take their first-order `locals` (so these buffers are only grown,
    /// never refilled: copying every local state twice per sweep cost 10 % of a step).
    minus: Vec<M::Local>,
    plus: Vec<M::Local>,
    reconstructed: Vec<bool>,
    coeffs: Vec<Coefficients<M::State>>,
    /// Whether each extended cell counts as solid (filled only with sliding).
    solid: Vec<bool>,
    /// The flux of each face as the cell on its left uses it (and the cell on its right
    /// too, except at a ghost-fluid face). Only resized, never refilled: every face of a
    /// line is written by its sweep.
    faces: Vec<FaceFlux<T, M::State>>,
    /// At the ghost-fluid faces (flagged in `ghost`), the flux the cell on the right
    /// uses; the other entries are stale.
    rights: Vec<FaceFlux<T, M::State>>,
    ghost: Vec<bool>,
    /// The faces of the line that need the Riemann solver.
    solved: Vec<usize>,
    /// The MUSCL–Hancock stages' work buffers.
    hancock: HancockBuffers<T, M>,
    /// The scratch of the conversion of the line ([`LineLocals::Converted`]).
    converting: (Vec<usize>, Vec<bool>),
}

/// The work buffers of the MUSCL–Hancock stages, indexed like the extended line (the
/// entries of the cells in `at` are the ones in use).
#[derive(Debug, Clone)]
struct HancockBuffers<T: Real, M: Model<T>> {
    /// The cells still on the second-order path.
    at: Vec<usize>,
    /// `W - δW/2` and `W + δW/2`.
    face_prims: [Vec<M::Prim>; 2],
    /// Their stored states and fluxes ([`Model::flux_states_at`]).
    face_states: [Vec<FluxState<T, M::State>>; 2],
    /// The predicted states `V^{-,n+1/2}`, `V^{+,n+1/2}`.
    predicted: [Vec<M::State>; 2],
    /// Their mean.
    mean: Vec<M::State>,
    /// Which conversions succeeded.
    ok: [Vec<bool>; 2],
}

impl<T: Real, M: Model<T>> Default for HancockBuffers<T, M> {
    fn default() -> Self {
        HancockBuffers {
            at: Vec::new(),
            face_prims: [Vec::new(), Vec::new()],
            face_states: [Vec::new(), Vec::new()],
            predicted: [Vec::new(), Vec::new()],
            mean: Vec::new(),
            ok: [Vec::new(), Vec::new()],
        }
    }
}

impl<T: Real, M: Model<T>> HancockBuffers<T, M> {
    /// Makes every buffer at least `len` long (new entries are placeholders).
    fn grow(&mut self, len: usize, local: &M::Local, model: &M) {
        let (w, s) = (model.prim_of(local), model.state(local));
        let f = FluxState::of(model, local);
        for k in 0..2 {
            self.face_prims[k].resize(len, w);
            self.face_states[k].resize(len, f);
            self.predicted[k].resize(len, s);
            self.ok[k].resize(len, false);
        }
        self.mean.resize(len, s);
    }
}

impl<T: Real, M: Model<T>> Default for LineSweep<T, M> {
    fn default() -> Self {
        LineSweep {
            locals: Vec::new(),
            minus: Vec::new(),
            plus: Vec::new(),
            reconstructed: Vec::new(),
            coeffs: Vec::new(),
            solid: Vec::new(),
            faces: Vec::new(),
            rights: Vec::new(),
            ghost: Vec::new(),
            solved: Vec::new(),
            hancock: HancockBuffers::default(),
            converting: (Vec::new(), Vec::new()),
        }
    }
}

impl<T: Real, M: Model<T>> LineSweep<T, M> {
    /// One hyperbolic step of the line `states` (with the local states `interior`) into
    /// `next`, as long as `states`, with `ratio = dt / dx`; the relaxations are the
    /// caller's. Compiled for the processor's widest instruction set ([`super::isa`]).
    /// The 2D sweeps pass their part of the grid's result: a line buffer copied there
    /// afterwards cost 2–5 % of a step in `memmove` (`docs/performance.md`, change 38).
    pub fn sweep<R: RiemannSolver<T, M>, X>(
        &mut self,
        num: &Numerics<'_, M, R, X>,
        (states, next): (&[M::State], &mut [M::State]),
        interior: LineLocals<'_, M::Local>,
        boundaries: [Boundary; 2],
        ratio: T,
    ) {
        widest(
            #[inline(always)]
            || self.sweep_inlined(num, (states, next), interior, boundaries, ratio),
        );
    }

    /// The sweep, inlined into the kernel that [`widest`] compiles for each instruction
    /// set.
    #[inline(always)]
    fn sweep_inlined<R: RiemannSolver<T, M>, X>(
        &mut self,
        num: &Numerics<'_, M, R, X>,
        (states, next): (&[M::State], &mut [M::State]),
        interior: LineLocals<'_, M::Local>,
        boundaries: [Boundary; 2],
        ratio: T,
    ) {
        assert_eq!(
            next.len(),
            states.len(),
            "a sweep's result is as long as its line"
        );
        let model = num.model;
        self.fill_ghosts(model, states, interior, boundaries);
        self.reconstruct(model, num.reconstruction, ratio * T::lit(0.5));
        self.solve_faces(model, num.riemann, states.len());
        self.update(states, next, ratio);
        if model.sliding().is_some() {
            self.correct_crossed_cells(model, states, next);
        }
    }

    /// The mean `(F_{i-1/2} + F_{i+1/2}) / 2` of the two face fluxes that the last sweep
    /// used for cell `i` of the line (the axisymmetric sources take it).
    pub(crate) fn mean_face_flux(&self, i: usize) -> M::State {
        (self.right_flux(i).flux + self.faces[i + 1].flux) * T::lit(0.5)
    }

    /// The flux of face `f` as the cell on its right uses it.
    #[inline(always)]
    fn right_flux(&self, f: usize) -> &FaceFlux<T, M::State> {
        if self.ghost[f] {
            &self.rights[f]
        } else {
            &self.faces[f]
        }
    }

    /// The cells of the last sweep's line whose conversion failed
    /// ([`LineLocals::Converted`]), in order.
    pub(crate) fn unconverted(&self) -> impl Iterator<Item = usize> + '_ {
        let ok = &self.converting.1;
        ok.iter()
            .enumerate()
            .filter(|(_, good)| !**good)
            .map(|(c, _)| c)
    }

    /// The local states of the last sweep's line (without its ghosts).
    pub(crate) fn interior(&self) -> &[M::Local] {
        &self.locals[GHOSTS..self.locals.len() - GHOSTS]
    }

    /// `locals` = left ghosts, interior (the local states of `states`), right ghosts.
    #[inline(always)]
    fn fill_ghosts(
        &mut self,
        model: &M,
        states: &[M::State],
        interior: LineLocals<'_, M::Local>,
        boundaries: [Boundary; 2],
    ) {
        let n = states.len();
        let mirror = |l: &M::Local, wall| -> M::Local {
            // A mirrored valid state is valid: the conversion cannot fail.
            model
                .local(&model.mirror(&model.prim_of(l), wall))
                .unwrap_or(*l)
        };
        // Every buffer of the line is this long (the faces one shorter): reserving it
        // once avoids growing them cell by cell in a fresh sweep buffer.
        let extended = n + 2 * GHOSTS;
        self.coeffs.clear();
        self.coeffs.reserve(extended);
        self.solid.clear();
        self.solid.reserve(extended);
        let (lo, hi) = (GHOSTS, GHOSTS + n);
        match interior {
            LineLocals::Given(given) => {
                self.locals.resize(extended, given[0]);
                self.locals[lo..hi].copy_from_slice(given);
                self.converting.1.clear();
            }
            LineLocals::Converted { filler } => {
                self.locals.resize(extended, *filler);
                let (at, ok) = &mut self.converting;
                convert_all(model, states, &mut self.locals[lo..hi], (at, ok));
            }
        }
        let locals = &mut self.locals;
        for j in 0..GHOSTS {
            locals[j] = match boundaries[0] {
                Boundary::Transmissive => locals[lo],
                Boundary::Wall(w) => mirror(&locals[lo + GHOSTS - 1 - j], w),
                Boundary::Periodic => locals[hi - GHOSTS + j],
            };
        }
        for k in 0..GHOSTS {
            locals[hi + k] = match boundaries[1] {
                Boundary::Transmissive => locals[hi - 1],
                Boundary::Wall(w) => mirror(&locals[hi - 1 - k], w),
                Boundary::Periodic => locals[lo + k],
            };
        }
        if model.sliding().is_some() {
            let solid = self.locals.iter().map(|l| model.is_solid(&model.state(l)));
            self.solid.extend(solid);
        }
    }

    /// Non-conservative coefficients of every extended cell, and the MUSCL–Hancock face
    /// states `minus`/`plus` of the cells where they apply (flagged in `reconstructed`;
    /// the others keep their first-order state); `half_step` is `dt / (2 dx)`.
    ///
    /// The step of spec §7.3, in stages over the line so that each conversion runs for
    /// all the cells that need it at once ([`Model::local_of_state_at`] and its siblings, which a
    /// model may compute several cells at a time):
    /// 1. the limited slopes `δW`; a cell with all slopes zero keeps its first-order
    ///    values (its face states are the centre's and the predictor's correction is
    ///    exactly zero), and so does a cell next to a material interface under sliding;
    /// 2. the stored states and fluxes of `W ± δW/2` ([`Model::flux_states_at`]);
    /// 3. the predicted states `V^{±,n+1/2}`;
    /// 4. their local states, the face states;
    /// 5. `H`, `K` at the mean of the two predicted states.
    ///
    /// A cell whose face or predicted state is invalid stays first order (spec §7.3,
    /// item 5); one whose mean state is invalid keeps its centre's coefficients.
    #[inline(always)]
    fn reconstruct(&mut self, model: &M, reconstruction: Reconstruction, half_step: T) {
        let LineSweep {
            locals,
            minus,
            plus,
            reconstructed,
            coeffs,
            solid,
            hancock: h,
            ..
        } = self;
        let extended = locals.len();
        reconstructed.clear();
        reconstructed.resize(extended, false);
        coeffs.clear();
        coeffs.extend(locals.iter().map(|l| model.nonconservative(l)));
        let Reconstruction::Muscl(limiter) = reconstruction else {
            return;
        };
        if minus.len() < extended {
            minus.resize(extended, locals[0]);
            plus.resize(extended, locals[0]);
            h.grow(extended, &locals[0], model);
        }
        // With sliding, cells next to a material interface stay first order: a slope
        // across the interface would carry the other material's tangential velocity into
        // this cell's face states and undo the ghost-fluid decoupling.
        let at_interface = |e: usize| {
            model.sliding().is_some() && (solid[e - 1] != solid[e] || solid[e + 1] != solid[e])
        };
        // One loop per limiter, so that the limiter is a constant in it.
        let (prims, at) = (&mut h.face_prims, &mut h.at);
        match limiter {
            Limiter::Minmod => slopes(model, locals, at_interface, prims, at, |a, b| {
                Limiter::Minmod.slope(a, b)
            }),
            Limiter::VanLeer => slopes(model, locals, at_interface, prims, at, |a, b| {
                Limiter::VanLeer.slope(a, b)
            }),
            Limiter::MonotonizedCentral => {
                slopes(model, locals, at_interface, prims, at, |a, b| {
                    Limiter::MonotonizedCentral.slope(a, b)
                })
            }
        }
        let half = T::lit(0.5);
        let at = &mut h.at;
        let [ok_m, ok_p] = &mut h.ok;
        let [fm, fp] = &mut h.face_states;
        model.flux_states_at(&h.face_prims[0], at, fm, ok_m);
        model.flux_states_at(&h.face_prims[1], at, fp, ok_p);
        at.retain(|&e| ok_m[e] && ok_p[e]);
        let [vm, vp] = &mut h.predicted;
        for &e in at.iter() {
            let (hh, kk) = coeffs[e];
            let (m, p) = (&fm[e], &fp[e]);
            let corr =
                (m.flux(model) - p.flux(model) + hh * (m.u - p.u) + kk * (m.v - p.v)) * half_step;
            vm[e] = m.state + corr;
            vp[e] = p.state + corr;
        }
        // Straight into the face-state buffers: their contents do not matter where the
        // cell is not flagged.
        model.local_of_state_at(vm, at, minus, ok_m);
        model.local_of_state_at(vp, at, plus, ok_p);
        at.retain(|&e| ok_m[e] && ok_p[e]);
        for &e in at.iter() {
            h.mean[e] = (vm[e] + vp[e]) * half;
            reconstructed[e] = true;
        }
        model.nonconservative_of_state_at(&h.mean, at, coeffs, ok_m);
    }

    /// Riemann problems at the `n + 1` faces, two at ghost-fluid faces. The faces that
    /// need the solver (no material interface under sliding, unequal states) are solved
    /// together at the end ([`RiemannSolver::solve_at`]), which may compute several at a
    /// time.
    #[inline(always)]
    fn solve_faces<R: RiemannSolver<T, M>>(&mut self, model: &M, riemann: &R, n: usize) {
        let sliding = model.sliding();
        let LineSweep {
            locals,
            minus,
            plus,
            reconstructed,
            solid,
            faces,
            rights,
            ghost,
            solved,
            ..
        } = self;
        // The state of extended cell `e` at its right (or left) face: the MUSCL–Hancock
        // face state where the cell has one, its first-order state otherwise.
        let side = |e: usize, right: bool| match (reconstructed[e], right) {
            (false, _) => &locals[e],
            (true, false) => &minus[e],
            (true, true) => &plus[e],
        };
        let face = |f: usize| (side(f + GHOSTS - 1, true), side(f + GHOSTS, false));
        let placeholder = FaceFlux {
            flux: M::State::zeros(),
            u: T::zero(),
            v_left: T::zero(),
            v_right: T::zero(),
        };
        faces.resize(n + 1, placeholder);
        rights.resize(n + 1, placeholder);
        ghost.clear();
        ghost.resize(n + 1, false);
        solved.clear();
        for f in 0..=n {
            let (l, r) = face(f);
            let interface = sliding.filter(|_| solid[f + GHOSTS - 1] != solid[f + GHOSTS]);
            faces[f] = match interface {
                // Between equal states every consistent solver gives the physical flux:
                // undisturbed regions need no Riemann problem.
                None if model.prim_of(l) == model.prim_of(r) => {
                    FaceFlux::physical(model, l, &model.mechanics(l))
                }
                None => {
                    solved.push(f);
                    continue;
                }
                Some(reading) => {
                    let (vl, vr) = (model.mechanics(l).v, model.mechanics(r).v);
                    // The neighbour carries the left cell's v / the right cell's v.
                    let keep_left = riemann.solve(model, l, &model.with_tangential_velocity(r, vl));
                    let keep_right =
                        riemann.solve(model, &model.with_tangential_velocity(l, vr), r);
                    let (for_left, for_right) = match reading {
                        GhostFluid::Swapped => (keep_left, keep_right),
                        GhostFluid::Literal => (keep_right, keep_left),
                    };
                    rights[f] = for_right;
                    ghost[f] = true;
                    for_left
                }
            };
        }
        riemann.solve_at(model, face, solved, |f, ff| faces[f] = ff);
    }

    /// The update (49)–(50) into `next`.
    #[inline(always)]
    fn update(&self, states: &[M::State], next: &mut [M::State], ratio: T) {
        for (i, (s, out)) in states.iter().zip(next.iter_mut()).enumerate() {
            let (fl, fr) = (self.right_flux(i), &self.faces[i + 1]);
            let (h, k) = self.coeffs[i + GHOSTS];
            *out =
                *s + (fl.flux - fr.flux + h * (fl.u - fr.u) + k * (fl.v_right - fr.v_left)) * ratio;
        }
    }

    /// Ghost-fluid step 3 (spec §4.2): a cell the interface crossed during the step takes
    /// the predicted tangential velocity of its upwind neighbour.
    #[inline(always)]
    fn correct_crossed_cells(&self, model: &M, states: &[M::State], next: &mut [M::State]) {
        let n = next.len();
        let velocity = |s: &M::State| {
            let (rho, rho_u, rho_v) = model.momenta(s);
            (rho_u / rho, rho_v / rho)
        };
        let fixes: Vec<(usize, T)> = (0..n)
            .filter(|&i| model.is_solid(&states[i]) != model.is_solid(&next[i]))
            .map(|i| {
                let (u, _) = velocity(&next[i]);
                let v = match (u > T::zero(), i) {
                    (true, 0) => model.mechanics(&self.locals[GHOSTS - 1]).v,
                    (true, _) => velocity(&next[i - 1]).1,
                    (false, _) if i + 1 == n => model.mechanics(&self.locals[n + GHOSTS]).v,
                    (false, _) => velocity(&next[i + 1]).1,
                };
                (i, v)
            })
            .collect();
        for (i, v) in fixes {
            next[i] = model.set_tangential_velocity(&next[i], v);
        }
    }
}

/// Stage 1 of [`LineSweep::reconstruct`]: the face primitives `W ∓ δW/2` (into
/// `face_prims`) of the extended cells with a non-zero limited slope `δW`, listed in
/// `at`; cells next to a material interface (`at_interface`) are left out. `slope` is
/// the limiter's [`Limiter::slope`].
#[inline(always)]
fn slopes<T: Real, M: Model<T>>(
    model: &M,
    locals: &[M::Local],
    at_interface: impl Fn(usize) -> bool,
    face_prims: &mut [Vec<M::Prim>; 2],
    at: &mut Vec<usize>,
    slope: impl Fn(T, T) -> T,
) {
    let half = T::lit(0.5);
    at.clear();
    for e in 1..locals.len() - 1 {
        if at_interface(e) {
            continue;
        }
        let w = model.prim_of(&locals[e]);
        let (wl, wr) = (model.prim_of(&locals[e - 1]), model.prim_of(&locals[e + 1]));
        let mut delta = M::Prim::zeros();
        let mut flat = true;
        for k in 0..M::Prim::LEN {
            delta[k] = slope(w[k] - wl[k], wr[k] - w[k]) * half;
            flat &= delta[k] == T::zero();
        }
        if !flat {
            face_prims[0][e] = w - delta;
            face_prims[1][e] = w + delta;
            at.push(e);
        }
    }
}

/// [`relax`] of `states`, through `memo` (the last inputs and results of these cells)
/// when the operators are independent of `dt` ([`Relaxation::independent_of_dt`]): only
/// the cells whose state is not bit for bit their last input are relaxed, all together.
pub(crate) fn relax_remembering<T: Real, M: Model<T>, R, X: Relaxation<T, M>>(
    num: &Numerics<'_, M, R, X>,
    states: &mut [M::State],
    dt: T,
    (inputs, results): MemoSlices<'_, M::State, M::State>,
) -> Result<(), (usize, StateError)> {
    let mut changed = Vec::with_capacity(states.len());
    recall_unchanged(states, (&mut *inputs, &mut *results), &mut changed);
    let outcome = relax_at(num, states, &changed, dt);
    match outcome {
        Ok(()) => remember(states, results, &changed),
        Err(_) => forget(inputs, &changed),
    }
    outcome
}

/// Applies the relaxations to every state of `states`; the error names the index of the
/// first state that fails. `every` is scratch (the indices of all the cells), kept by
/// the caller so that relaxing a line allocates nothing.
pub(crate) fn relax<T: Real, M: Model<T>, R, X: Relaxation<T, M>>(
    num: &Numerics<'_, M, R, X>,
    states: &mut [M::State],
    dt: T,
    every: &mut Vec<usize>,
) -> Result<(), (usize, StateError)> {
    every.clear();
    every.extend(0..states.len());
    relax_at(num, states, every, dt)
}

/// [`Relaxation::relax_at`] of the cells `at` of `states`, compiled for the widest
/// instruction set ([`super::isa`]).
fn relax_at<T: Real, M: Model<T>, R, X: Relaxation<T, M>>(
    num: &Numerics<'_, M, R, X>,
    states: &mut [M::State],
    at: &[usize],
    dt: T,
) -> Result<(), (usize, StateError)> {
    widest(
        #[inline(always)]
        || num.relaxation.relax_at(num.model, states, at, dt),
    )
}

/// The local states of `states` into `out` (as long as `states`), all converted
/// together by [`Model::local_of_state_at`] compiled for the widest instruction set
/// ([`super::isa`]). On return `ok[i]` tells whether cell `i` has its local state (the
/// others keep their entry); `at` is scratch.
///
/// Every cell is converted, changed or not: remembering each cell's last conversion (as
/// [`relax_remembering`] does for the relaxations) cost more than the batched
/// conversions it saved, since it copied the large local states through memory once
/// more at every validation (`docs/performance.md`, change 26).
#[inline(always)]
pub(crate) fn convert_all<T: Real, M: Model<T>>(
    model: &M,
    states: &[M::State],
    out: &mut [M::Local],
    scratch: (&mut Vec<usize>, &mut Vec<bool>),
) {
    every_cell(
        states,
        out,
        scratch,
        #[inline(always)]
        |s, at, o, ok| model.local_of_state_at(s, at, o, ok),
    );
}

/// `batch(states, at, out, ok)` with `at` every cell of `states` and `ok` cleared,
/// compiled for the widest instruction set ([`super::isa`]): a batched method of
/// [`Model`] run on a whole line. `batch` must be a closure passed by value (one passed
/// by reference is called out of line, compiled without AVX2; `docs/performance.md`,
/// change 33).
#[inline(always)]
pub(crate) fn every_cell<S, O>(
    states: &[S],
    out: &mut [O],
    (at, ok): (&mut Vec<usize>, &mut Vec<bool>),
    batch: impl FnOnce(&[S], &[usize], &mut [O], &mut [bool]),
) {
    at.clear();
    at.extend(0..states.len());
    ok.clear();
    ok.resize(states.len(), false);
    widest(
        #[inline(always)]
        || batch(states, at, out, ok),
    );
}

/// The local states of `states` into `out`, or the index of the first invalid one.
pub(crate) fn validate<T: Real, M: Model<T>>(
    model: &M,
    states: &[M::State],
    out: &mut Vec<M::Local>,
) -> Result<(), (usize, StateError)> {
    let Some(first) = states.first() else {
        out.clear();
        return Ok(());
    };
    let filler = model.local_of_state(first).map_err(|e| (0, e))?;
    // Only resized: a recycled vector of the right length is not filled first, since
    // every entry is overwritten unless the conversion fails (and then it is an error).
    out.resize(states.len(), filler);
    let (mut at, mut ok) = (Vec::new(), Vec::new());
    convert_all(model, states, out, (&mut at, &mut ok));
    match ok.iter().position(|&good| !good) {
        Some(i) => Err((i, first_error(model, &states[i]))),
        None => Ok(()),
    }
}

/// The error of the conversion of `state`, which a batched conversion rejected.
fn first_error<T: Real, M: Model<T>>(model: &M, state: &M::State) -> StateError {
    model.local_of_state(state).err().unwrap_or_else(|| {
        // The batched and the scalar conversions accept the same states (the tests of
        // the models with batches); should they ever disagree, say so.
        StateError::new("state", f64::NAN, "rejected by the batched conversion only")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SolidFluid;
    use crate::riemann::Hllc;
    use crate::scheme::Limiter;
    use crate::{Fluid, Solid, presets};
    use nalgebra::SVector;

    /// A line of copper and air with a strained cobasis, velocities and pressures that
    /// vary from cell to cell, two solid–air contacts (sliding, swapped ghost fluid) and
    /// a wall: the sweep's slopes, flat cells, faces between equal states, HLLC,
    /// ghost-fluid faces and mirrored ghosts are all taken somewhere.
    fn disturbed_line(model: &SolidFluid) -> Vec<<SolidFluid as Model<f64>>::State> {
        let rho0 = model.solid().reference_density();
        (0..96)
            .map(|i| {
                let x = i as f64 / 96.0;
                let solid = (0.25..0.7).contains(&x);
                // A stretch of air at rest, equal to the bit: flat cells, equal faces.
                let flat = (0.8..0.9).contains(&x);
                let wave = if flat { 0.0 } else { (37.0 * x).sin() };
                let (alpha, rho_s) = if solid {
                    (1.0 - 1e-4, rho0 * (1.0 + 0.01 * wave))
                } else {
                    (1e-4, rho0)
                };
                let j = (rho_s / rho0).cbrt();
                let shear = if solid { 2e-3 * (11.0 * x).cos() } else { 0.0 };
                let v = if flat { 0.0 } else { 40.0 * (5.0 * x).cos() };
                let (u, p) = (300.0 * wave, 1e5 + 1e8 * wave.abs());
                let w = SVector::from([
                    alpha,
                    rho_s,
                    1.2 * (1.0 + 0.5 * wave.abs()),
                    u,
                    v,
                    p,
                    1e5 + 3e4 * wave.abs(),
                    j,
                    shear,
                    0.5 * shear,
                    j,
                    j,
                ]);
                model.state(&model.local(&w).expect("admissible test state"))
            })
            .collect()
    }

    /// The sweep as [`LineSweep::sweep`] runs it (compiled for AVX2 on a processor that
    /// has it, see [`super::super::isa`]) and as baseline x86-64 code (`sweep_inlined`
    /// inlined into this test function, which has no target features) give the same
    /// bits. On a processor without AVX2 both are the baseline code.
    #[test]
    fn the_sweep_gives_the_same_bits_on_every_instruction_set() {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
        let air: Fluid = presets::air();
        let model = SolidFluid::new(cu, air)
            .with_sliding(0.5, Some(GhostFluid::Swapped))
            .unwrap();
        let states = disturbed_line(&model);
        let interior: Vec<_> = states
            .iter()
            .map(|s| model.local_of_state(s).unwrap())
            .collect();
        let num = Numerics {
            model: &model,
            riemann: &Hllc,
            relaxation: &(),
            reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        };
        let boundaries = [
            Boundary::Wall(crate::model::Wall::Slip),
            Boundary::Transmissive,
        ];
        // dt / dx at a CFL number of about 0.35: the fastest waves, copper's longitudinal
        // ones plus the flow, are below 6 km/s.
        let ratio = 0.4 / 6000.0;
        let (mut widest, mut baseline) = (LineSweep::default(), LineSweep::default());
        let given = LineLocals::Given(&interior);
        let n = states.len();
        let (mut next_w, mut next_b) = (vec![states[0]; n], vec![states[0]; n]);
        widest.sweep(&num, (&states, &mut next_w), given, boundaries, ratio);
        baseline.sweep_inlined(&num, (&states, &mut next_b), given, boundaries, ratio);
        let bits = |next: &[SVector<f64, 13>]| -> Vec<u64> {
            next.iter()
                .flat_map(|s| s.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(bits(&next_w), bits(&next_b));
        // A sweep that converts its line itself gives the same bits, in a buffer that
        // swept a longer line and then a shorter one before.
        let mut converting = LineSweep::default();
        let filler = LineLocals::Converted {
            filler: &interior[7],
        };
        let longer: Vec<_> = states.iter().chain(&states).copied().collect();
        let mut next_c = vec![states[1]; 2 * n];
        converting.sweep(&num, (&longer, &mut next_c), filler, boundaries, ratio);
        converting.sweep(
            &num,
            (&states[..20], &mut next_c[..20]),
            filler,
            boundaries,
            ratio,
        );
        converting.sweep(&num, (&states, &mut next_c[..n]), filler, boundaries, ratio);
        assert_eq!(bits(&next_c[..n]), bits(&next_w));
        assert_eq!(converting.interior(), &interior[..]);
        // The states did change: the comparison is not between two copies of the input.
        assert!(next_w.iter().zip(&states).filter(|(a, b)| a != b).count() > 50);
        // The branches named above were taken.
        assert!(widest.reconstructed.iter().filter(|&&r| r).count() > 40);
        assert!(
            (0..widest.faces.len()).any(|f| widest.ghost[f] && widest.rights[f] != widest.faces[f])
        );
        assert!(widest.reconstructed[80..86].iter().all(|&r| !r));
    }
}
