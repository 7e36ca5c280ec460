//! The 2D plane driver: dimensional splitting over a uniform Cartesian grid, every
//! grid line swept by the same 1D scheme as [`super::Simulation`].

use std::sync::{Arc, Mutex, MutexGuard, OnceLock, PoisonError};

use rayon::prelude::*;

use super::axisymmetric::{self, Geometry};
use super::line::{GHOSTS, LineLocals, LineSweep, Numerics, every_cell, relax};
use super::{
    Boundary, Grid, Reconstruction, Safety, TimeStepping, check_cfl, check_periodic_pair,
    check_stop, checked_step, with_safety,
};
use crate::checkpoint::{self, Extent, Restored, Saved};
use crate::model::{Model, Profile, Vector};
use crate::parallel::{Decomposition, HALO, Neighbour, wire};
use crate::relax::Relaxation;
use crate::riemann::RiemannSolver;
use crate::{Error, Real, Result, StateError};
use std::ops::Range;
use std::path::Path;

/// New lines a frame change writes together ([`PlaneSimulation`]'s `transform`): 8
/// adjacent states of an old line, 832 bytes of the solid–fluid model, are read at once.
const TRANSPOSE_TILE: usize = 8;

/// Lines a sweep task gathers together from states held in the other frame
/// ([`PlaneSimulation`]'s `sweep_lines`): 4 adjacent states of each old line, 416 bytes
/// of the solid–fluid model, into a buffer of 4 lines that stays in the core's caches
/// (8 lines gathered cost more than 4 at 700 × 300 cells, `docs/performance.md`, change
/// 33).
const GATHER_TILE: usize = 4;

/// A uniform Cartesian grid: cell `(i, j)` spans `[x_i, x_{i+1}] × [y_j, y_{j+1}]`.
/// Cell arrays are row-major with `x` fastest: cell `(i, j)` is at index `i + nx j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid2<T> {
    /// The grid along `x` (`nx` cells).
    pub x: Grid<T>,
    /// The grid along `y` (`ny` cells).
    pub y: Grid<T>,
}

impl<T: Real> Grid2<T> {
    /// The grid of `x` and `y` (each from [`Grid::new`]).
    pub fn new(x: Grid<T>, y: Grid<T>) -> Self {
        Grid2 { x, y }
    }

    /// `(nx, ny)`.
    pub fn cells(&self) -> (usize, usize) {
        (self.x.cells(), self.y.cells())
    }

    /// Number of cells `nx ny`.
    pub fn len(&self) -> usize {
        self.x.cells() * self.y.cells()
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of cell `(i, j)` in a cell array.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        i + self.x.cells() * j
    }

    /// Centre of cell `(i, j)` (m).
    pub fn centre(&self, i: usize, j: usize) -> (T, T) {
        (self.x.centre(i), self.y.centre(j))
    }

    /// Cell area `dx dy` (m²).
    pub fn cell_area(&self) -> T {
        self.x.dx() * self.y.dx()
    }
}

/// Boundary conditions of the four sides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlaneBoundaries {
    /// At `x_min` and `x_max`.
    pub x: [Boundary; 2],
    /// At `y_min` and `y_max`.
    pub y: [Boundary; 2],
}

impl PlaneBoundaries {
    /// The same condition on all four sides.
    pub fn all(b: Boundary) -> Self {
        PlaneBoundaries {
            x: [b, b],
            y: [b, b],
        }
    }
}

/// Numerical settings of a [`PlaneSimulation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSettings<T> {
    /// Spatial reconstruction (in each sweep).
    pub reconstruction: Reconstruction,
    /// CFL number in `(0, 1]`:
    /// `dt = cfl min(dx / max(|u| + c), dy / max(|v| + c))` (spec §7.2).
    pub cfl: T,
    /// Boundary conditions.
    pub boundaries: PlaneBoundaries,
    /// How the sweeps are combined into a step.
    pub splitting: Splitting,
    /// Worker threads for the sweeps: `None` uses rayon's global pool (one thread per
    /// core unless `RAYON_NUM_THREADS` says otherwise). Results do not depend on it.
    pub threads: Option<usize>,
    /// Plane strain, or axisymmetric with `x` the axis and `y` the radius (the radial
    /// sweeps then add the geometric sources, see [`Geometry`]).
    pub geometry: Geometry,
}

/// How the two directional sweeps make a time step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Splitting {
    /// `x` then `y` on even steps, `y` then `x` on odd ones: two sweeps per step. Mirror
    /// symmetries are kept to round-off; the exchange of `x` and `y` (a 90° rotation of
    /// a square scene) only to the splitting error, because `x` and `y` sweeps do not
    /// commute.
    #[default]
    Alternating,
    /// The mean of the two orders `x, y` and `y, x`, both from the same states: four
    /// sweeps per step (twice the cost), and a scene symmetric under the exchange of `x`
    /// and `y` stays so, bit for bit for the fluid models and to round-off with a solid
    /// (the plastic relaxation's SVD is not bit-for-bit invariant under the exchange).
    Averaged,
}

/// The sweep direction, and with it the frame the states are held in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    /// `x`-sweeps: states as stored, row-major (lines are rows).
    X,
    /// `y`-sweeps: states with axes swapped ([`Model::swap_axes`]), column-major (lines
    /// are columns).
    Y,
}

impl Axis {
    fn other(self) -> Axis {
        match self {
            Axis::X => Axis::Y,
            Axis::Y => Axis::X,
        }
    }
}

/// Grid-sized vectors of states that a step needs for its intermediate results, handed
/// back after it for the next step.
///
/// Every step fills a few vectors as large as the grid. Allocated afresh each step, a
/// vector above glibc's mmap threshold (dynamic, at most 32 MiB) is mapped anew and
/// unmapped when freed, so the system maps it page by page again as each step first
/// writes it. At 700 × 300 cells that was about 29 000 page faults per step, and half
/// the time of the Taylor bar's first steps (`docs/performance.md`, change 16).
#[derive(Debug, Clone)]
struct Buffers<S> {
    states: Vec<Vec<S>>,
}

impl<S> Default for Buffers<S> {
    fn default() -> Self {
        Buffers { states: Vec::new() }
    }
}

impl<S> Buffers<S> {
    /// A vector of states to overwrite (its contents are those of an earlier step).
    fn states(&mut self) -> Vec<S> {
        self.states.pop().unwrap_or_default()
    }

    /// Keeps `v` for a later step, unless it has no memory to reuse.
    fn keep_states(&mut self, v: Vec<S>) {
        if v.capacity() > 0 {
            self.states.push(v);
        }
    }
}

/// The stored states in the two frames: those of the `x`-frame, which
/// [`PlaneSimulation::states`] shows, and after a step that ended with a `y`-sweep those
/// of the `y`-frame that it made. The next step begins with a `y`-sweep and reads the
/// latter; the `x`-frame states are made from them only when something reads them
/// (a frame change of the whole grid every other step was about 2 % of the Taylor bar's
/// time at 700 × 300 cells, `docs/performance.md`, change 41). At least one of the two
/// is current.
#[derive(Debug)]
struct Frames<S> {
    /// The `x`-frame states, once current.
    x: OnceLock<Vec<S>>,
    /// The `y`-frame states, while current.
    y: Option<Vec<S>>,
    /// The vector the `x`-frame states are made into while they are not current (the
    /// stale ones, to be overwritten).
    stale: Mutex<Vec<S>>,
}

impl<S: Clone> Clone for Frames<S> {
    fn clone(&self) -> Self {
        Frames {
            x: self.x.clone(),
            y: self.y.clone(),
            stale: Mutex::default(),
        }
    }
}

impl<S> Frames<S> {
    /// Current `x`-frame states only.
    fn of_x(x: Vec<S>) -> Self {
        Frames {
            x: OnceLock::from(x),
            y: None,
            stale: Mutex::default(),
        }
    }

    /// The `x`-frame states, made by `make(y, into)` from the `y`-frame ones into a
    /// vector of their size if they are not current.
    fn x(&self, make: impl FnOnce(&[S], &mut Vec<S>)) -> &Vec<S> {
        self.x.get_or_init(|| {
            let mut stale = self.stale.lock().unwrap_or_else(PoisonError::into_inner);
            let mut into = std::mem::take(&mut *stale);
            make(self.y.as_deref().unwrap_or_default(), &mut into);
            into
        })
    }

    /// New current `x`-frame states; the old vectors go to `buffers`.
    fn set_x(&mut self, x: Vec<S>, buffers: &mut Buffers<S>) {
        for old in [self.x.take(), self.y.take(), Some(self.take_stale())] {
            buffers.keep_states(old.unwrap_or_default());
        }
        self.x = OnceLock::from(x);
    }

    /// New current `y`-frame states, the `x`-frame ones not current until read; the old
    /// `y`-frame vector goes to `buffers`.
    fn set_y(&mut self, y: Vec<S>, buffers: &mut Buffers<S>) {
        if let Some(old) = self.x.take() {
            let stale = self.stale.get_mut().unwrap_or_else(PoisonError::into_inner);
            buffers.keep_states(std::mem::replace(stale, old));
        }
        buffers.keep_states(self.y.replace(y).unwrap_or_default());
    }

    /// The stale `x`-frame vector, leaving an empty one.
    fn take_stale(&mut self) -> Vec<S> {
        std::mem::take(self.stale.get_mut().unwrap_or_else(PoisonError::into_inner))
    }
}

/// The line buffers of the sweeps' tasks ([`LineSweep`] and a tile of gathered states),
/// kept from sweep to sweep: a fresh one per task grew its dozen line-sized buffers
/// again, about 1–2 MB written for lines of 700 cells, in each of the 16 or so tasks
/// that rayon splits a sweep into on two threads (`docs/performance.md`, change 36).
/// At most one per thread is in use at a time; a clone of the simulation starts with
/// none.
struct Recycled<V>(Mutex<Vec<V>>);

impl<V> std::fmt::Debug for Recycled<V> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Recycled({} kept)", self.lock().len())
    }
}

impl<V> Default for Recycled<V> {
    fn default() -> Self {
        Recycled(Mutex::new(Vec::new()))
    }
}

impl<V> Clone for Recycled<V> {
    fn clone(&self) -> Self {
        Recycled::default()
    }
}

impl<V> Recycled<V> {
    /// A kept value, or a new one; it comes back when the guard is dropped.
    fn take(&self) -> Taken<'_, V>
    where
        V: Default,
    {
        let kept = self.lock().pop();
        Taken {
            from: self,
            value: Some(kept.unwrap_or_default()),
        }
    }

    /// The kept values (a panic elsewhere while they were locked leaves them usable: a
    /// push or a pop is never interrupted half-done).
    fn lock(&self) -> MutexGuard<'_, Vec<V>> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// A sweep task's buffers: its [`LineSweep`], and the states of the lines it gathers.
type TaskBuffers<T, M> = (LineSweep<T, M>, Vec<<M as Model<T>>::State>);

/// A value taken from a [`Recycled`], returned to it on drop.
struct Taken<'a, V: Default> {
    from: &'a Recycled<V>,
    /// Always `Some` until the drop.
    value: Option<V>,
}

impl<V: Default> Taken<'_, V> {
    /// The value (`value` is `Some` until the drop; the default is never made).
    fn get(&mut self) -> &mut V {
        self.value.get_or_insert_with(V::default)
    }
}

impl<V: Default> Drop for Taken<'_, V> {
    fn drop(&mut self) {
        if let Some(v) = self.value.take() {
            self.from.lock().push(v);
        }
    }
}

/// The work vectors of two sweeps: the result, and scratch states.
type SweepBuffers<'a, S> = (&'a mut Vec<S>, &'a mut Vec<S>);

/// What the validation of every cell of a frame tells the step that follows.
///
/// The validations keep no local states: each sweep converts its own line again, in the
/// caches ([`LineLocals::Converted`]). At 700 × 300 cells a frame's local states were
/// 54 MB, written by each validation and read back by the next sweep
/// (`docs/performance.md`, change 28).
#[derive(Debug, Clone, Copy)]
struct Validated<T, L> {
    /// The frame the states were validated in.
    axis: Axis,
    /// The largest `|u| + c` and `|v| + c` of the cells, in that frame.
    speeds: (T, T),
    /// One valid local state (to size line buffers with).
    sample: L,
}

/// A thread's buffers for the validation of one line: its cells' signal speeds, and the
/// scratch of [`every_cell`].
type LineScratch<T> = (Vec<(T, T)>, Vec<usize>, Vec<bool>);

/// What the relaxations and the validation of one line tell
/// ([`PlaneSimulation::relax_line`]): its failed cells (in order) and the largest speeds
/// of the others, or the first cell whose relaxation failed, as `(line, cell, error)`.
type LineOutcome<T> = std::result::Result<(Vec<usize>, (T, T)), Box<(usize, usize, StateError)>>;

/// The failed cells (in order) and the largest speeds of the lines of a conversion, in
/// line order.
fn merge<T: Real>(lines: impl IntoIterator<Item = (Vec<usize>, (T, T))>) -> (Vec<usize>, (T, T)) {
    lines.into_iter().fold(
        (Vec::new(), (T::zero(), T::zero())),
        |(mut failed, (a, b)), (f, (u, v))| {
            failed.extend(f);
            (failed, (a.max(u), b.max(v)))
        },
    )
}

/// Cells `first..first + w` of every line of `states` (held in one frame, lines of `len`
/// cells) as `w` lines of the other frame, into `new_lines` (`w` times the number of old
/// lines long): new line `t` is cell `first + t` of every old line, axes swapped. Each
/// old line gives its `w` adjacent cells together, read at once.
#[inline]
fn transpose_tile<T: Real, M: Model<T>>(
    model: &M,
    states: &[M::State],
    len: usize,
    first: usize,
    new_lines: &mut [M::State],
) {
    let lines = states.len() / len;
    let width = new_lines.len() / lines;
    for k in 0..lines {
        let old = &states[len * k + first..][..width];
        for (t, s) in old.iter().enumerate() {
            new_lines[t * lines + k] = model.swap_axes(s);
        }
    }
}

/// The rows a [`PlaneSimulation`] stores: the whole grid, or in a distributed run its
/// slab with [`HALO`] rows on each side that borders another slab.
#[derive(Debug, Clone, PartialEq)]
struct Layout {
    /// Stored rows.
    rows: usize,
    /// The grid row `j` of stored row 0.
    first: usize,
    /// The stored rows this rank owns (all of them in a serial run).
    owned: Range<usize>,
}

/// A distributed run's decomposition and the ranks that hold the neighbouring slabs.
#[derive(Debug, Clone)]
struct Slab {
    decomposition: Decomposition,
    below: Option<usize>,
    above: Option<usize>,
}

/// A 2D plane simulation: model `M`, Riemann solver `R` and relaxations `X` on a
/// [`Grid2`], by dimensional splitting (model spec §7.4).
///
/// **One step** of length `dt` is two sweeps, `x` then `y` on even steps and `y` then
/// `x` on odd ones (Strang-type alternation, second order over two steps), or the mean
/// of both orders ([`Splitting`]). Each sweep
/// runs the 1D scheme of [`super::Simulation`] (reconstruction, Riemann problems,
/// ghost-fluid faces, the update (49)–(50)) on every grid line; the relaxations follow
/// once per step, with `dt`, after both sweeps, as in 1D. So a problem that varies along
/// one direction only is solved as in 1D to round-off (the sweep across it is a no-op up
/// to the round-off of `sigma*_12` between equal states, and the relaxations act on the
/// axis-swapped states in alternate steps), and the relaxations cost what they cost in
/// 1D. A `y`-sweep is an `x`-sweep of the states with the axes exchanged
/// ([`Model::swap_axes`]): `v` is then the normal velocity, `u` the tangential one, and
/// the cobasis is permuted so that `G` is seen in the rotated frame.
///
/// Lines are independent within a sweep and run in parallel; each line's arithmetic is
/// the same whichever thread runs it, so results are identical bit for bit for any
/// number of threads. A step that produces a non-physical state returns an error naming
/// the cell `(i, j)`, the time and the variable, and leaves the last good state in place.
///
/// **Distributed runs** ([`PlaneSimulation::new_distributed`], [`crate::parallel`]):
/// each rank holds a slab of rows and runs this same driver on it, exchanging halo rows
/// after every `y`-sweep; the time step is the minimum over all ranks, and an error on
/// any rank is returned by all of them. The results are identical bit for bit to a
/// single-rank run. Then [`PlaneSimulation::states`] and [`PlaneSimulation::profiles`]
/// are the rank's own rows ([`PlaneSimulation::owned_rows`]); stepping,
/// [`PlaneSimulation::new_distributed`], [`PlaneSimulation::totals`] and the
/// checkpoints are collective: every rank must make the same calls.
#[derive(Debug, Clone)]
pub struct PlaneSimulation<T: Real, M: Model<T>, R, X> {
    model: M,
    riemann: R,
    relaxation: X,
    grid: Grid2<T>,
    boundaries: PlaneBoundaries,
    reconstruction: Reconstruction,
    cfl: T,
    splitting: Splitting,
    pool: Option<Arc<rayon::ThreadPool>>,
    /// Cell-centre radii of the stored rows of an axisymmetric run, `None` for a planar
    /// one.
    radii: Option<Vec<T>>,
    /// Which rows of the grid are stored: all of them, or a slab and its halos.
    layout: Layout,
    /// The decomposition and this slab's neighbours, in a distributed run.
    slab: Option<Slab>,
    /// Stored states: in the `x`-frame (row-major, `x` fastest), and in the `y`-frame
    /// (column-major) from a step that ended with a `y`-sweep (and its relaxations, in
    /// that frame), for the next step, which begins with one, until `states_mut`.
    stored: Frames<M::State>,
    time: T,
    steps: usize,
    /// The validation of `states` in the frame of the next step's first sweep, or
    /// `None` after `states_mut`.
    cache: Option<Validated<T, M::Local>>,
    safety: Safety,
    recoveries: usize,
    /// Grid-sized work vectors, recycled from step to step.
    buffers: Buffers<M::State>,
    /// The line buffers of the sweeps' tasks, recycled from sweep to sweep.
    sweeps: Recycled<TaskBuffers<T, M>>,
    /// The line buffers of the validations' tasks, likewise.
    scratch: Recycled<LineScratch<T>>,
}

impl<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>>
    PlaneSimulation<T, M, R, X>
{
    /// A simulation starting at `t = 0` from the stored `states` (row-major, `x`
    /// fastest).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a CFL outside `(0, 1]`, fewer than 2 cells in a
    /// direction, a periodic boundary on one side only, a wrong number of states,
    /// `threads == Some(0)`, or in the axisymmetric geometry a radius `r_min < 0`, a
    /// periodic radial boundary or an axis (`r_min = 0`) that is not a wall;
    /// [`Error::NonPhysicalState`] naming the first invalid initial cell.
    pub fn new(
        model: M,
        riemann: R,
        relaxation: X,
        grid: Grid2<T>,
        settings: PlaneSettings<T>,
        states: Vec<M::State>,
    ) -> Result<Self> {
        Self::build(model, riemann, relaxation, grid, settings, None, states)
    }

    /// This rank's part of a distributed run ([`crate::parallel`]) of the grid `grid`:
    /// the rows [`Decomposition::owned`] of this rank, whose `states` it is given
    /// (row-major, `x` fastest, `nx` times its number of rows). Collective: every rank
    /// of the decomposition calls it, with the same grid and settings; all return the
    /// same error if one fails.
    ///
    /// The boundary conditions act on the grid's sides only; a slab's side that borders
    /// another slab takes its [`HALO`] rows from it. Periodic `y` boundaries are not
    /// supported over more than one rank (periodic `x` ones are: rows are whole).
    ///
    /// # Errors
    /// As [`PlaneSimulation::new`]; [`Error::InvalidParameter`] also if the
    /// decomposition's rows do not add up to the grid's `ny` or if the `y` boundaries
    /// are periodic with more than one rank.
    pub fn new_distributed(
        model: M,
        riemann: R,
        relaxation: X,
        grid: Grid2<T>,
        settings: PlaneSettings<T>,
        decomposition: Decomposition,
        states: Vec<M::State>,
    ) -> Result<Self> {
        Self::build(
            model,
            riemann,
            relaxation,
            grid,
            settings,
            Some(decomposition),
            states,
        )
    }

    /// [`PlaneSimulation::new`] (no decomposition) or
    /// [`PlaneSimulation::new_distributed`].
    fn build(
        model: M,
        riemann: R,
        relaxation: X,
        grid: Grid2<T>,
        settings: PlaneSettings<T>,
        decomposition: Option<Decomposition>,
        states: Vec<M::State>,
    ) -> Result<Self> {
        let checked = Self::check(&grid, &settings, decomposition.as_ref(), states.len());
        // Every rank learns of a failure on any rank before the collective calls below.
        let checked = match &decomposition {
            Some(d) => agree_on(d, checked, |_| 0),
            None => checked,
        };
        let (cfl, radii, pool) = checked?;
        let (nx, ny) = grid.cells();
        let mut boundaries = settings.boundaries;
        let (layout, slab) = match decomposition {
            None => (
                Layout {
                    rows: ny,
                    first: 0,
                    owned: 0..ny,
                },
                None,
            ),
            Some(d) => {
                let (rank, size) = (d.rank(), d.size());
                let below = rank.checked_sub(1);
                let above = (rank + 1 < size).then_some(rank + 1);
                let owned = d.owned(rank);
                let (lo, hi) = (
                    HALO * usize::from(below.is_some()),
                    HALO * usize::from(above.is_some()),
                );
                // Beyond a halo the line sweep needs ghosts of some kind; what they hold
                // reaches the halo rows only, which the next exchange overwrites.
                if below.is_some() {
                    boundaries.y[0] = Boundary::Transmissive;
                }
                if above.is_some() {
                    boundaries.y[1] = Boundary::Transmissive;
                }
                let layout = Layout {
                    rows: lo + owned.len() + hi,
                    first: owned.start - lo,
                    owned: lo..lo + owned.len(),
                };
                let slab = Slab {
                    decomposition: d,
                    below,
                    above,
                };
                (layout, Some(slab))
            }
        };
        let radii = radii.map(|r| r[layout.first..layout.first + layout.rows].to_vec());
        let mut stored = vec![M::State::zeros(); nx * layout.rows];
        stored[nx * layout.owned.start..nx * layout.owned.end].copy_from_slice(&states);
        let mut sim = PlaneSimulation {
            model,
            riemann,
            relaxation,
            grid,
            boundaries,
            reconstruction: settings.reconstruction,
            cfl,
            splitting: settings.splitting,
            pool,
            radii,
            layout,
            slab,
            stored: Frames::of_x(Vec::new()),
            time: T::zero(),
            steps: 0,
            cache: None,
            safety: Safety::default(),
            recoveries: 0,
            buffers: Buffers::default(),
            sweeps: Recycled::default(),
            scratch: Recycled::default(),
        };
        sim.exchange_halos(&mut stored, Axis::X);
        sim.stored = Frames::of_x(stored);
        let validated = sim.run_in_pool(|s| s.validate_in(s.x_states(), Axis::X, T::zero()));
        sim.cache = Some(sim.agree(Axis::X, validated)?);
        Ok(sim)
    }

    /// The checked CFL number, the radii of the whole grid and the thread pool of a new
    /// simulation with `states` states on this rank.
    #[allow(clippy::type_complexity)]
    fn check(
        grid: &Grid2<T>,
        settings: &PlaneSettings<T>,
        decomposition: Option<&Decomposition>,
        states: usize,
    ) -> Result<(T, Option<Vec<T>>, Option<Arc<rayon::ThreadPool>>)> {
        let cfl = check_cfl(settings.cfl)?;
        let (nx, ny) = grid.cells();
        for (name, n) in [("cells_x", nx), ("cells_y", ny)] {
            if n < GHOSTS {
                return Err(Error::invalid_parameter(name, n, "must be at least 2"));
            }
        }
        let b = settings.boundaries;
        check_periodic_pair("boundary_x", b.x)?;
        check_periodic_pair("boundary_y", b.y)?;
        let radii = axisymmetric::radii(settings.geometry, grid, &b)?;
        let rows = match decomposition {
            None => ny,
            Some(d) => {
                if d.total_rows() != ny {
                    return Err(Error::invalid_parameter(
                        "decomposition rows",
                        format!("{:?}", d.rows()),
                        format!("must add up to the grid's {ny} rows"),
                    ));
                }
                if d.size() > 1 && b.y[0] == Boundary::Periodic {
                    return Err(Error::invalid_parameter(
                        "boundary_y",
                        "Periodic/Periodic",
                        "periodic y boundaries are not supported over more than one rank",
                    ));
                }
                d.owned(d.rank()).len()
            }
        };
        if states != nx * rows {
            return Err(Error::invalid_parameter(
                "states",
                states,
                format!("must hold one state per cell ({nx} x {rows})"),
            ));
        }
        let pool = match settings.threads {
            None => None,
            Some(0) => {
                return Err(Error::invalid_parameter("threads", 0, "must be at least 1"));
            }
            Some(n) => Some(Arc::new(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| Error::invalid_parameter("threads", n, e.to_string()))?,
            )),
        };
        Ok((cfl, radii, pool))
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The grid.
    pub fn grid(&self) -> &Grid2<T> {
        &self.grid
    }

    /// The geometry (planar or axisymmetric).
    pub fn geometry(&self) -> Geometry {
        match self.radii {
            None => Geometry::Planar,
            Some(_) => Geometry::Axisymmetric,
        }
    }

    /// Sets what the driver does when a step fails ([`Safety`]; default: nothing).
    pub fn set_safety(&mut self, safety: Safety) {
        self.safety = safety;
    }

    /// Runs `f` in the simulation's threads ([`PlaneSettings::threads`]; rayon's
    /// global pool where that is `None`): the parallel loops of a caller's diagnostic
    /// between steps then use those threads, which wait for the next step meanwhile, and
    /// no others.
    pub fn install<V: Send>(&self, f: impl FnOnce() -> V + Send) -> V {
        match &self.pool {
            Some(p) => p.install(f),
            None => f(),
        }
    }

    /// The states of this rank's rows ([`PlaneSimulation::owned_rows`]: the whole grid
    /// unless distributed), row-major with `x` fastest.
    ///
    /// After a step that ended with a sweep in `y`, the first call makes them from
    /// that step's states (a frame change of the grid, in the simulation's threads when
    /// called from outside any rayon pool, serially when called from one of its
    /// threads); [`PlaneSimulation::fold_rows`] reads either frame and makes nothing.
    pub fn states(&self) -> &[M::State] {
        &self.x_states()[self.owned_cells()]
    }

    /// The stored `x`-frame states (halos included), made current first.
    fn x_states(&self) -> &[M::State] {
        self.stored.x(|y, into| {
            // A rayon thread that waits for the tasks of a parallel loop may run other
            // tasks meanwhile, one of which could read the states again while they are
            // being made: there the frame change runs on this thread alone.
            let parallel = rayon::current_thread_index().is_none();
            self.install(|| self.transform_tiles(y, Axis::Y, into, parallel));
        })
    }

    /// For each of this rank's rows ([`PlaneSimulation::owned_rows`]), in order: `init`
    /// updated by `f(acc, j, state)` with the states of the row's cells in order of
    /// increasing `i` (and `j` the grid row), the rows in parallel in the simulation's
    /// threads. Each row's result is the same, bit for bit, as a serial fold over its
    /// cells in [`PlaneSimulation::states`], but this reads the states in the frame in
    /// which they are held, turning each one to the `x`-frame on the fly: after a step
    /// that ended with a sweep in `y`, the whole grid is not changed to the `x`-frame.
    /// For diagnostics that a run evaluates every step.
    pub fn fold_rows<A: Clone + Send + Sync>(
        &self,
        init: A,
        f: impl Fn(&mut A, usize, &M::State) + Sync,
    ) -> Vec<A> {
        let nx = self.grid.x.cells();
        let Layout { first, owned, rows } = &self.layout;
        let (first, owned, rows) = (*first, owned.clone(), *rows);
        self.install(|| match (self.stored.x.get(), self.stored.y.as_deref()) {
            (Some(x), _) => x[nx * owned.start..nx * owned.end]
                .par_chunks(nx)
                // One task per row, as the simulation's own loops over lines.
                .with_max_len(1)
                .enumerate()
                .map(|(r, row)| {
                    let mut acc = init.clone();
                    row.iter()
                        .for_each(|s| f(&mut acc, first + owned.start + r, s));
                    acc
                })
                .collect(),
            // Column `i` of the `y`-frame holds cell `i` of every stored row: each task
            // folds a few adjacent rows, reading their cells of each column together.
            (None, y) => {
                let y = y.unwrap_or_default();
                let bands: Vec<Range<usize>> = owned
                    .clone()
                    .step_by(TRANSPOSE_TILE)
                    .map(|r| r..(r + TRANSPOSE_TILE).min(owned.end))
                    .collect();
                let folded: Vec<Vec<A>> = bands
                    .into_par_iter()
                    .with_max_len(1)
                    .map(|band| {
                        let mut accs = vec![init.clone(); band.len()];
                        for i in 0..nx {
                            let cells = &y[rows * i + band.start..rows * i + band.end];
                            for ((acc, s), r) in accs.iter_mut().zip(cells).zip(band.clone()) {
                                f(acc, first + r, &self.model.swap_axes(s));
                            }
                        }
                        accs
                    })
                    .collect();
                folded.into_iter().flatten().collect()
            }
        })
    }

    /// Mutable access to the states of [`PlaneSimulation::states`]; they are validated
    /// again at the next step (in a distributed run, after a halo exchange on every
    /// rank).
    pub fn states_mut(&mut self) -> &mut [M::State] {
        self.cache = None;
        self.forget_frame_y();
        let cells = self.owned_cells();
        let x = self.stored.x.get_mut();
        &mut x.expect("forget_frame_y leaves the x-frame states current")[cells]
    }

    /// Makes the `x`-frame states current and drops the `y`-frame copy of the stored
    /// states (which are about to change), keeping its vector for a later step.
    fn forget_frame_y(&mut self) {
        self.x_states();
        if let Some(v) = self.stored.y.take() {
            self.buffers.keep_states(v);
        }
    }

    /// The grid rows `j` whose states this rank holds: all of them, or in a distributed
    /// run the rank's slab.
    pub fn owned_rows(&self) -> Range<usize> {
        let Layout { first, owned, .. } = &self.layout;
        first + owned.start..first + owned.end
    }

    /// The indices of the owned cells in the stored states.
    fn owned_cells(&self) -> Range<usize> {
        let nx = self.grid.x.cells();
        nx * self.layout.owned.start..nx * self.layout.owned.end
    }

    /// Named mixture values of every cell of [`PlaneSimulation::states`] (row-major), in
    /// the `x`-frame: `u`, `v` are the `x`, `y` velocities, `sigma11 = sigma_xx`,
    /// `sigma12 = sigma_xy`; the second entry of each pair is `sigma_yy` (Pa).
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`] if a state was made invalid through
    /// [`PlaneSimulation::states_mut`].
    pub fn profiles(&self) -> Result<Vec<(Profile<T>, T)>> {
        let model = &self.model;
        let states = self.x_states();
        self.run_in_pool(|s| {
            states[s.owned_cells()]
                .par_iter()
                .map(|st| {
                    let local = |st: &M::State| model.local_of_state(st);
                    let x = local(st)?;
                    let y = local(&model.swap_axes(st))?;
                    Ok((model.profile(&x), model.profile(&y).sigma11))
                })
                .collect::<Result<Vec<_>, StateError>>()
                .map_err(|_| s.first_error(states, Axis::X, s.time))
        })
    }

    /// Sum over the cells of the stored state times the cell's volume: the domain totals
    /// of the conserved components and the integrals of the others. Planar: the volume is
    /// `dx dy` (totals per unit length in `z`); axisymmetric: `2 pi r_j dx dr` (the whole
    /// body of revolution). The sum runs in cell order, so it does not depend on the
    /// number of threads. In a distributed run it is collective and sums the ranks'
    /// sums in rank order (equal to the single-rank totals to round-off only).
    pub fn totals(&self) -> M::State {
        let owned = self.states();
        let (sum, volume) = match &self.radii {
            None => (
                owned.iter().fold(M::State::zeros(), |acc, s| acc + *s),
                self.grid.cell_area(),
            ),
            Some(radii) => {
                let nx = self.grid.x.cells();
                let radii = &radii[self.layout.owned.clone()];
                let sum = owned
                    .iter()
                    .enumerate()
                    .fold(M::State::zeros(), |acc, (c, s)| acc + *s * radii[c / nx]);
                (
                    sum,
                    T::lit(2.0 * std::f64::consts::PI) * self.grid.cell_area(),
                )
            }
        };
        let sum = match &self.slab {
            None => sum,
            Some(slab) => {
                let mine = f64_bytes(&to_values(&[sum]));
                let all = slab.decomposition.communicator().all_gather(&mine);
                all.iter()
                    .flat_map(|b| from_values::<T, M::State>(&bytes_f64(b)))
                    .fold(M::State::zeros(), |acc, s| acc + s)
            }
        };
        sum * volume
    }

    /// Saves the states, time and step count to a checkpoint at `path`, with the text
    /// of the scene file the run came from, if any (see [`crate::checkpoint`]). The file
    /// is written atomically: through `<name>.tmp` in the same directory, then renamed.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written (nothing is left behind);
    /// [`Error::InvalidParameter`] if `path` names no file.
    pub fn save_checkpoint(&self, path: &Path, scene: Option<&str>) -> Result<()> {
        let write = |states: &[M::State]| {
            checkpoint::write(
                path,
                &Saved {
                    names: M::STATE_NAMES,
                    grid: &[Extent::of(&self.grid.x), Extent::of(&self.grid.y)],
                    time: self.time,
                    steps: self.steps,
                    scene,
                    states,
                },
            )
        };
        let Some(slab) = &self.slab else {
            return write(self.x_states());
        };
        // Rank 0 writes the whole grid, gathered: the file is the single-rank one.
        let d = &slab.decomposition;
        let gathered = d.communicator().gather(&to_values(self.states()));
        let written = match gathered {
            Some(values) => write(&from_values::<T, M::State>(&values)),
            None => Ok(()),
        };
        agree_on(d, written, |_| 0)
    }

    /// Restores the states, time and step count of a checkpoint written by
    /// [`PlaneSimulation::save_checkpoint`], and returns its scene text. The simulation
    /// must have been built with the same model, grid and settings as the one saved (the
    /// model's state components and the grid are checked; the settings cannot be): the
    /// run then goes on exactly, bit for bit, as the saved one would have, the
    /// alternating splitting resuming with the sweep order of the restored step count.
    /// On error the simulation is left as it was. In a distributed run it is collective:
    /// rank 0 reads the file and sends each rank its rows, so a checkpoint restores on
    /// any number of ranks, whichever number saved it.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; [`Error::Checkpoint`] if it is not a
    /// checkpoint, has an unknown version, is truncated or corrupted, was saved from
    /// another model or grid, or holds a non-finite time or a non-physical state (named
    /// with its cell `(i, j)`).
    pub fn restore_checkpoint(&mut self, path: &Path) -> Result<Option<String>> {
        let grid = [Extent::of(&self.grid.x), Extent::of(&self.grid.y)];
        let read = || -> Result<Restored<T, M::State>> {
            checkpoint::read(path)?.restore::<T, M::State>(M::STATE_NAMES, &grid)
        };
        let restored = match &self.slab {
            None => read()?,
            Some(slab) => self.scatter_checkpoint(slab, read)?,
        };
        let first = self.first_axis(restored.steps);
        let (states, time) = (&restored.states, restored.time);
        let validated = self.run_in_pool(|s| s.validate_in(states, first, time));
        let validated = self
            .agree(first, validated)
            .map_err(|e| checkpoint::invalid_state(path, e))?;
        self.stored.set_x(restored.states, &mut self.buffers);
        self.time = restored.time;
        self.steps = restored.steps;
        self.cache = Some(validated);
        Ok(restored.scene)
    }

    /// The checkpoint `read` on rank 0 (every rank returning its error, if any), with
    /// this rank's rows as its stored states, halos exchanged.
    fn scatter_checkpoint(
        &self,
        slab: &Slab,
        read: impl FnOnce() -> Result<Restored<T, M::State>>,
    ) -> Result<Restored<T, M::State>> {
        let d = &slab.decomposition;
        let comm = d.communicator();
        let restored = match comm.rank() {
            0 => Some(read()),
            _ => None,
        };
        let read = restored.transpose();
        let restored = agree_on(d, read, |_| 0)?;
        // Rank 0's time, step count and scene, to every rank.
        let header = match &restored {
            Some(r) => {
                let mut h = r.time.to_f64_lossy().to_le_bytes().to_vec();
                h.extend_from_slice(&(r.steps as u64).to_le_bytes());
                h.extend_from_slice(r.scene.as_deref().unwrap_or("").as_bytes());
                h
            }
            None => Vec::new(),
        };
        let header = comm.all_gather(&header).swap_remove(0);
        let word = |k: usize| {
            let mut w = [0; 8];
            w.copy_from_slice(&header[8 * k..8 * k + 8]);
            w
        };
        let time = T::lit(f64::from_le_bytes(word(0)));
        let steps = u64::from_le_bytes(word(1)) as usize;
        let scene = String::from_utf8_lossy(&header[16..]).into_owned();
        let nx = self.grid.x.cells();
        let counts: Vec<usize> = d.rows().iter().map(|n| n * nx * M::State::LEN).collect();
        let all = restored.map(|r| to_values(&r.states));
        let mine = from_values::<T, M::State>(&comm.scatter(all.as_deref(), &counts));
        let mut states = vec![M::State::zeros(); nx * self.layout.rows];
        states[self.owned_cells()].copy_from_slice(&mine);
        self.exchange_halos(&mut states, Axis::X);
        Ok(Restored {
            time,
            steps,
            states,
            scene: (!scene.is_empty()).then_some(scene),
        })
    }

    /// The frame of the first sweep of step number `steps` (from 0).
    fn first_axis(&self, steps: usize) -> Axis {
        match self.splitting {
            Splitting::Alternating if steps % 2 == 1 => Axis::Y,
            _ => Axis::X,
        }
    }

    /// The validation of `states` (held in the `x`-frame) in the frame `axis`, or the
    /// first invalid cell.
    fn validate_in(
        &self,
        states: &[M::State],
        axis: Axis,
        time: T,
    ) -> Result<Validated<T, M::Local>> {
        match axis {
            Axis::X => self.validate(states, axis, time),
            Axis::Y => {
                let mut frame = Vec::new();
                self.transform(states, Axis::X, &mut frame);
                self.validate(&frame, axis, time)
            }
        }
    }

    fn run_in_pool<V: Send>(&self, f: impl FnOnce(&Self) -> V + Send) -> V
    where
        Self: Sync,
    {
        self.install(|| f(self))
    }

    fn advance_safely(&mut self, t_stop: T) -> Result<(T, bool)> {
        with_safety(
            self,
            self.safety,
            |s| (&mut s.cfl, &mut s.reconstruction),
            |s| s.advance_in_pool(t_stop),
        )
    }

    fn advance_in_pool(&mut self, t_stop: T) -> Result<T> {
        let first = self.first_axis(self.steps);
        // States changed through `states_mut` on some rank: every rank refreshes its
        // halos and validates again.
        if self.slab.is_some() && self.on_any_rank(self.cache.is_none()) {
            self.cache = None;
            self.forget_frame_y();
            let mut states = self.stored.x.take().unwrap_or_default();
            self.exchange_halos(&mut states, Axis::X);
            self.stored.set_x(states, &mut self.buffers);
        }
        let validated = match self.cache.take() {
            Some(v) if v.axis == first => v,
            _ => {
                let validated = self.validate_in(self.x_states(), first, self.time);
                self.agree(first, validated)?
            }
        };
        let dt = match self.time_step(first, validated.speeds, t_stop - self.time) {
            Ok(dt) => dt,
            Err(e) => {
                self.cache = Some(validated);
                return Err(e);
            }
        };
        let t_new = if dt >= t_stop - self.time {
            t_stop
        } else {
            self.time + dt
        };
        let result = match self.splitting {
            Splitting::Alternating => self.alternating_step(first, &validated, dt, t_new),
            Splitting::Averaged => self.averaged_step(&validated, dt, t_new),
        };
        match result {
            Ok(cache) => {
                self.cache = Some(cache);
                self.time = t_new;
                self.steps += 1;
                Ok(dt)
            }
            Err(e) => {
                self.cache = Some(validated);
                Err(e)
            }
        }
    }

    /// The two sweeps in the order `first`, other; commits the result.
    fn alternating_step(
        &mut self,
        first: Axis,
        validated: &Validated<T, M::Local>,
        dt: T,
        t_new: T,
    ) -> Result<Validated<T, M::Local>> {
        let second = first.other();
        let sample = &validated.sample;
        let mut out = self.buffers.states();
        let mut spare = self.buffers.states();
        // A step that begins with a `y`-sweep follows one that ended with it: the states
        // it reads are that step's in the `y`-frame, unless they changed since.
        let turned = match first {
            Axis::X => None,
            Axis::Y => Some(self.stored.y.take().unwrap_or_else(|| {
                let mut v = self.buffers.states();
                self.transform(self.x_states(), Axis::X, &mut v);
                v
            })),
        };
        let input = turned.as_deref().unwrap_or_else(|| self.x_states());
        let result = self
            .two_sweeps(
                first,
                input,
                sample,
                (dt, t_new),
                (&mut out, &mut spare),
                true,
            )
            .and_then(|lines| self.validated(&out, second, t_new, sample, lines));
        self.buffers.keep_states(spare);
        match (&result, second) {
            (Ok(_), Axis::X) => {
                self.stored.set_x(out, &mut self.buffers);
                self.buffers.keep_states(turned.unwrap_or_default());
            }
            (Ok(_), Axis::Y) => self.stored.set_y(out, &mut self.buffers),
            (Err(_), _) => {
                self.buffers.keep_states(out);
                if let Some(y) = turned {
                    self.stored.y = Some(y);
                }
            }
        }
        result
    }

    /// The mean of the orders `x, y` and `y, x` from the same states, then relaxed;
    /// commits it.
    fn averaged_step(
        &mut self,
        validated_x: &Validated<T, M::Local>,
        dt: T,
        t_new: T,
    ) -> Result<Validated<T, M::Local>> {
        // x then y: the result is held in the y frame (`xy`); y then x: in the x frame
        // (`yx`, where the mean is formed).
        let (mut frame_y, mut xy) = (self.buffers.states(), self.buffers.states());
        let (mut yx, mut spare) = (self.buffers.states(), self.buffers.states());
        let sample = &validated_x.sample;
        let result = (|| {
            self.transform(self.x_states(), Axis::X, &mut frame_y);
            let y = self.validate(&frame_y, Axis::Y, self.time);
            self.agree(Axis::Y, y)?;
            self.two_sweeps(
                Axis::X,
                self.x_states(),
                sample,
                (dt, t_new),
                (&mut xy, &mut spare),
                false,
            )?;
            self.two_sweeps(
                Axis::Y,
                &frame_y,
                sample,
                (dt, t_new),
                (&mut yx, &mut spare),
                false,
            )?;
            self.transform(&xy, Axis::Y, &mut frame_y);
            let half = T::lit(0.5);
            yx.par_iter_mut()
                .zip(frame_y.par_iter())
                .for_each(|(b, a)| *b = (*a + *b) * half);
            self.relax_and_validate(&mut yx, Axis::X, (dt, t_new), sample)
        })();
        for v in [frame_y, xy, spare] {
            self.buffers.keep_states(v);
        }
        match result {
            Ok(validated) => {
                self.stored.set_x(yx, &mut self.buffers);
                Ok(validated)
            }
            Err(e) => {
                self.buffers.keep_states(yx);
                Err(e)
            }
        }
    }

    /// Sweeps in the frame `first` then in the other one, from `input` (held in frame
    /// `first`, validated; `sample`: any valid local state); `out` receives the result
    /// in the other frame; `swept` is scratch. The step is `dt`, ending at `t_new`. With
    /// `relax_lines`, the second sweep relaxes and validates each of its lines right
    /// after sweeping it ([`PlaneSimulation::relax_line`]), and the lines' outcomes are
    /// returned, in order, for [`PlaneSimulation::validated`]; without, `out` is not yet
    /// relaxed and none are returned.
    fn two_sweeps(
        &self,
        first: Axis,
        input: &[M::State],
        sample: &M::Local,
        (dt, t_new): (T, T),
        (out, swept): SweepBuffers<'_, M::State>,
        relax_lines: bool,
    ) -> Result<Vec<LineOutcome<T>>> {
        let second = first.other();
        // `sweep_lines` overwrites every cell of its output, so the buffers are only
        // sized (once: they are kept from step to step), never copied into.
        swept.resize(input.len(), M::State::zeros());
        out.resize(input.len(), M::State::zeros());
        let (unconverted, _) = self.sweep_lines(first, (input, first), sample, swept, dt, false);
        debug_assert!(
            unconverted.is_empty(),
            "a validated state failed to convert"
        );
        // The second sweep reads the first one's result from `swept`, in the first
        // frame, and writes `out`. Its conversions of its lines validate that result:
        // the cells that fail are repaired, in the second frame, and the lines swept
        // again (on every rank, if any rank repaired a cell: the sweep exchanges halos).
        // The first try's relaxed lines then go with it.
        let (failed, mut lines) =
            self.sweep_lines(second, (swept, first), sample, out, dt, relax_lines);
        let repaired = !failed.is_empty();
        let mut turned = Vec::new();
        let mid = match repaired {
            true => {
                self.transform(swept, first, &mut turned);
                self.repair(&mut turned, second, t_new, failed)
            }
            false => Ok(()),
        };
        self.agree(second, mid)?;
        if self.on_any_rank(repaired) {
            let again = match repaired {
                true => (&turned[..], second),
                false => (&swept[..], first),
            };
            lines = self
                .sweep_lines(second, again, sample, out, dt, relax_lines)
                .1;
        }
        Ok(lines)
    }

    /// Whether `flag` holds on this rank or on any other of a distributed run.
    /// Collective.
    fn on_any_rank(&self, flag: bool) -> bool {
        match &self.slab {
            None => flag,
            Some(slab) => {
                let all = slab
                    .decomposition
                    .communicator()
                    .all_gather(&[u8::from(flag)]);
                all.iter().any(|b| b.first() == Some(&1))
            }
        }
    }

    /// The relaxations with `dt` (the step ending at `t_new`) on every cell of `states`
    /// (held in frame `axis`), then their validation (`sample`: any valid local state,
    /// for the sweeps that follow), line by line ([`PlaneSimulation::relax_line`]).
    /// The alternating step does the same inside its second sweep, each line right
    /// after it is swept; this pass is the averaged step's, whose relaxations follow
    /// the mean of two results.
    ///
    /// Every cell is relaxed, changed or not. The 1D driver remembers each cell's last
    /// relaxation ([`super::memo`]); in 2D, where that memo is two grid-sized arrays of
    /// states per frame, comparing with it and copying through it cost more than the
    /// batched relaxations it saved (`docs/performance.md`, change 27).
    fn relax_and_validate(
        &self,
        states: &mut [M::State],
        axis: Axis,
        (dt, t_new): (T, T),
        sample: &M::Local,
    ) -> Result<Validated<T, M::Local>> {
        let (_, len) = self.lines(axis);
        let num = self.numerics();
        let lines: Vec<_> = states
            .par_chunks_mut(len)
            // One task per line ([`PlaneSimulation::sweep_lines`]).
            .with_max_len(1)
            .enumerate()
            .map_init(
                || self.scratch.take(),
                |taken, (k, line)| self.relax_line(&num, (k, line), 0..len, dt, taken.get()),
            )
            .collect();
        self.validated(states, axis, t_new, sample, lines)
    }

    /// The relaxations with `dt` of the cells `part` of line `k`, then their validation
    /// while they are in the caches ([`PlaneSimulation::validate_line`]): the failed
    /// cells (of the frame) and the largest speeds of the others, or the first cell
    /// whose relaxation fails, as `(k, cell of the line, error)`.
    fn relax_line(
        &self,
        num: &Numerics<'_, M, R, X>,
        (k, line): (usize, &mut [M::State]),
        part: Range<usize>,
        dt: T,
        scratch: &mut LineScratch<T>,
    ) -> LineOutcome<T> {
        let first = k * line.len() + part.start;
        let line = &mut line[part.clone()];
        relax(num, line, dt, &mut scratch.1)
            .map(|()| self.validate_line(line, first, scratch))
            .map_err(|(c, e)| Box::new((k, part.start + c, e)))
    }

    /// The validation of the relaxed `states` (held in frame `axis`) from the outcomes
    /// of their lines' relaxations, in line order ([`PlaneSimulation::relax_line`]), or
    /// the first failure (the step ends at `t_new`; `sample`: any valid local state).
    /// Collective.
    fn validated(
        &self,
        states: &[M::State],
        axis: Axis,
        t_new: T,
        sample: &M::Local,
        lines: Vec<LineOutcome<T>>,
    ) -> Result<Validated<T, M::Local>> {
        let failure = lines
            .iter()
            .filter_map(|line| line.as_ref().err())
            .min_by_key(|failure| (failure.0, failure.1));
        let failure = match failure.map(|f| &**f) {
            Some((k, c, e)) => {
                let e = self.locate(e.clone(), axis, *k, *c);
                Err(e.at_time(t_new.to_f64_lossy()))
            }
            None => Ok(()),
        };
        self.agree(axis, failure.map_err(Error::from))?;
        let (failed, speeds) = merge(lines.into_iter().flatten());
        let valid = failed
            .is_empty()
            .then_some(Validated {
                axis,
                speeds,
                sample: *sample,
            })
            .ok_or_else(|| self.first_error(states, axis, t_new));
        self.agree(axis, valid)
    }

    fn numerics(&self) -> Numerics<'_, M, R, X> {
        Numerics {
            model: &self.model,
            riemann: &self.riemann,
            relaxation: &self.relaxation,
            reconstruction: self.reconstruction,
        }
    }

    /// Number of lines and cells per line of a frame, in the stored rows.
    fn lines(&self, axis: Axis) -> (usize, usize) {
        let (nx, ny) = (self.grid.x.cells(), self.layout.rows);
        match axis {
            Axis::X => (ny, nx),
            Axis::Y => (nx, ny),
        }
    }

    /// The grid cell `(i, j)` of cell `c` of line `k` of the stored rows in a frame.
    fn cell(&self, axis: Axis, k: usize, c: usize) -> [usize; 2] {
        let first = self.layout.first;
        match axis {
            Axis::X => [c, k + first],
            Axis::Y => [k, c + first],
        }
    }

    /// `e` located at cell `c` of line `k` of the stored rows in a frame, and in a
    /// distributed run at the rank that owns it.
    fn locate(&self, e: StateError, axis: Axis, k: usize, c: usize) -> StateError {
        let cell = self.cell(axis, k, c);
        let e = e.at_cell(&cell);
        match &self.slab {
            Some(slab) => e.at_rank(slab.decomposition.owner(cell[1])),
            None => e,
        }
    }

    /// In a distributed run, the outcome every rank returns: the error of the cell that
    /// comes first in the sweep order of frame `axis` over the whole grid, whichever
    /// rank found it (the error a single-rank run returns), or `result` if no rank
    /// failed. Collective. A serial run returns `result`.
    fn agree<V>(&self, axis: Axis, result: Result<V>) -> Result<V> {
        let Some(slab) = &self.slab else {
            return result;
        };
        let (nx, ny) = self.grid.cells();
        agree_on(&slab.decomposition, result, |e| match e {
            Error::NonPhysicalState(StateError {
                cell: Some(cell), ..
            }) => match (axis, cell.as_slice()) {
                (Axis::X, &[i, j]) => (j * nx + i) as u64,
                (Axis::Y, &[i, j]) => (i * ny + j) as u64,
                _ => u64::MAX,
            },
            _ => u64::MAX,
        })
    }

    /// `states` (held in frame `axis`) with the halo rows received from the
    /// neighbouring slabs; nothing in a serial run. Collective.
    fn exchange_halos(&self, states: &mut [M::State], axis: Axis) {
        let Some(slab) = &self.slab else {
            return;
        };
        let (nx, rows) = (self.grid.x.cells(), self.layout.rows);
        let index = |i: usize, r: usize| match axis {
            Axis::X => i + nx * r,
            Axis::Y => r + rows * i,
        };
        let cells =
            |range: Range<usize>| range.flat_map(move |r| (0..nx).map(move |i| index(i, r)));
        let owned = self.layout.owned.clone();
        let pack = |range: Range<usize>| to_values(cells(range).map(|c| &states[c]));
        let len = HALO * nx * M::State::LEN;
        let mut below = slab
            .below
            .map(|rank| (rank, pack(owned.start..owned.start + HALO), vec![0.0; len]));
        let mut above = slab
            .above
            .map(|rank| (rank, pack(owned.end - HALO..owned.end), vec![0.0; len]));
        fn neighbour(n: &mut Option<(usize, Vec<f64>, Vec<f64>)>) -> Option<Neighbour<'_>> {
            n.as_mut().map(|(rank, send, receive)| Neighbour {
                rank: *rank,
                send,
                receive,
            })
        }
        slab.decomposition
            .communicator()
            .exchange(neighbour(&mut below), neighbour(&mut above));
        for (n, range) in [(below, 0..owned.start), (above, owned.end..rows)] {
            if let Some((_, _, received)) = n {
                let states_in = from_values::<T, M::State>(&received);
                for (c, s) in cells(range).zip(states_in) {
                    states[c] = s;
                }
            }
        }
    }

    /// `out` = `states` (held in frame `from`) seen in the other frame: transposed and
    /// with the axes swapped. Line `c` of the new frame is cell `c` of every old line.
    ///
    /// The new lines are written [`TRANSPOSE_TILE`] at a time: each old line gives them
    /// that many adjacent cells, read together. One new line at a time would read one
    /// cell per old line, a whole old line apart: a new cache line, and on a large grid
    /// a new page, for every cell (`docs/performance.md`, change 28).
    fn transform(&self, states: &[M::State], from: Axis, out: &mut Vec<M::State>) {
        self.transform_tiles(states, from, out, true);
    }

    /// [`PlaneSimulation::transform`], its tiles in parallel or on this thread alone.
    fn transform_tiles(
        &self,
        states: &[M::State],
        from: Axis,
        out: &mut Vec<M::State>,
        parallel: bool,
    ) {
        let (lines, len) = self.lines(from);
        out.resize(states.len(), M::State::zeros());
        let tile = (lines * TRANSPOSE_TILE).max(1);
        let turn = |(k, new_lines): (usize, &mut [M::State])| {
            transpose_tile(&self.model, states, len, k * TRANSPOSE_TILE, new_lines)
        };
        match parallel {
            // One task per tile ([`PlaneSimulation::sweep_lines`]).
            true => out
                .par_chunks_mut(tile)
                .with_max_len(1)
                .enumerate()
                .for_each(turn),
            false => out.chunks_mut(tile).enumerate().for_each(turn),
        }
    }

    /// One sweep of every line of `input` in the frame `axis` into `out` (held in that
    /// frame; `sample`: any valid local state). `input` is held in the frame `held`:
    /// `axis`, or the other one, whose cells each task then gathers for
    /// [`GATHER_TILE`] lines at a time ([`transpose_tile`]) into a buffer of its
    /// thread, which its sweeps read while it is in the caches (a frame change of the
    /// whole grid first wrote every cell to memory and read it back,
    /// `docs/performance.md`, change 33). Returns the cells of the frame `axis` that do
    /// not convert to local states, in order (their lines' results are meaningless),
    /// and with `relax_lines` the outcomes of each line's relaxations and validation,
    /// run right after its sweep while the line is in the caches
    /// ([`PlaneSimulation::relax_line`]; a separate pass read and wrote every cell of
    /// the grid once more, `docs/performance.md`, change 43), in line order.
    ///
    /// Each line (or tile) is a task of its own (`with_max_len(1)`), as in every
    /// parallel loop over lines of the step: rayon's adaptive splitting made pieces of
    /// up to a sixteenth of the loop, and the lines differ in cost (those through the
    /// solid carry more work), so at the end of each loop one thread waited for the
    /// other's last piece. With one task per line, two threads take 5–20 % less wall
    /// time on the Taylor bar and the copper impact, for about 850 instructions per
    /// task (`docs/performance.md`, change 40).
    fn sweep_lines(
        &self,
        axis: Axis,
        (input, held): (&[M::State], Axis),
        sample: &M::Local,
        out: &mut [M::State],
        dt: T,
        relax_lines: bool,
    ) -> (Vec<usize>, Vec<LineOutcome<T>>) {
        let (_, len) = self.lines(axis);
        let (dx, boundaries) = match axis {
            Axis::X => (self.grid.x.dx(), self.boundaries.x),
            Axis::Y => (self.grid.y.dx(), self.boundaries.y),
        };
        let num = self.numerics();
        // The geometric sources follow the radial sweeps of an axisymmetric run.
        let radii = match axis {
            Axis::X => None,
            Axis::Y => self.radii.as_deref(),
        };
        let interior = LineLocals::Converted { filler: sample };
        // The radial lines of a slab of a distributed run end in halo cells, which the
        // neighbours' rows replace below: only their owned part is relaxed and
        // validated, the neighbours do the rest, and the halo cells they send are
        // relaxed already.
        let relaxed = match (axis, &self.slab) {
            (Axis::Y, Some(_)) => self.layout.owned.clone(),
            _ => 0..len,
        };
        let tile = match held == axis {
            true => 1,
            false => GATHER_TILE,
        };
        let tiles: Vec<_> = out
            .par_chunks_mut(tile * len)
            .with_max_len(1)
            .enumerate()
            .map_init(
                // A relaxation scratch only for a sweep that relaxes its lines.
                || (self.sweeps.take(), relax_lines.then(|| self.scratch.take())),
                |(taken, scratch), (t, o)| {
                    let (line, gathered) = taken.get();
                    let first = t * tile;
                    if held != axis {
                        gathered.resize(o.len(), M::State::zeros());
                        transpose_tile(&self.model, input, input.len() / len, first, gathered);
                    }
                    let mut unconverted = Vec::new();
                    let mut outcomes = Vec::new();
                    for (j, o) in o.chunks_mut(len).enumerate() {
                        let k = first + j;
                        let s = match held == axis {
                            true => &input[k * len..][..len],
                            false => &gathered[j * len..][..len],
                        };
                        line.sweep(&num, (s, o), interior, boundaries, dt / dx);
                        if let Some(r) = radii {
                            let flux = |j| line.mean_face_flux(j);
                            let l = line.interior();
                            axisymmetric::add_sources(&self.model, o, l, flux, r, dt);
                        }
                        unconverted.extend(line.unconverted().map(|c| k * len + c));
                        if let Some(scratch) = scratch {
                            outcomes.push(self.relax_line(
                                &num,
                                (k, o),
                                relaxed.clone(),
                                dt,
                                scratch.get(),
                            ));
                        }
                    }
                    (unconverted, outcomes)
                },
            )
            .collect();
        let (mut unconverted, mut outcomes) = (Vec::new(), Vec::new());
        for (u, o) in tiles {
            unconverted.extend(u);
            outcomes.extend(o);
        }
        // The ends of the radial lines of a slab are halo cells of wrong states now: the
        // neighbours' own rows replace them. (An `x`-sweep computes the halo rows as
        // their owners do: its lines are whole rows.)
        if axis == Axis::Y {
            self.exchange_halos(out, axis);
        }
        (unconverted, outcomes)
    }

    /// Repairs the cells `failed` (in order) of the states after the first sweep (held
    /// in frame `axis`), which do not convert to local states: a state whose phase data
    /// are not admissible (a residual phase's predicted energy below its pressure floor,
    /// which in 1D the relaxations right after the step would repair) is given the
    /// relaxations with a zero step: the instantaneous ones (pressure equilibrium with
    /// the mixture EOS, the residual-solid reset, instantaneous plasticity) act, the
    /// finite-rate ones do not, and the total energy decides the pressure. The first cell
    /// they do not make valid is the error.
    fn repair(
        &self,
        states: &mut [M::State],
        axis: Axis,
        time: T,
        failed: Vec<usize>,
    ) -> Result<()> {
        let model = &self.model;
        let num = self.numerics();
        let repaired = failed.into_iter().all(|i| {
            let mut fixed = states[i];
            relax(
                &num,
                std::slice::from_mut(&mut fixed),
                T::zero(),
                &mut Vec::new(),
            )
            .map_err(|(_, e)| e)
            .and_then(|()| model.local_of_state(&fixed))
            .map(|_| states[i] = fixed)
            .is_ok()
        });
        repaired
            .then_some(())
            .ok_or_else(|| self.first_error(states, axis, time))
    }

    /// Validates every cell of `states`, in parallel lines of `chunk` cells, each
    /// validated together ([`Model::signal_speeds_of_state_at`], [`every_cell`]) into a
    /// line-sized buffer of its thread. Returns the cells whose conversion to a local
    /// state fails, in order, and the largest `|u| + c` and `|v| + c` of the others.
    /// Nothing grid-sized is written (`docs/performance.md`, change 28), and no local
    /// state is assembled (change 35).
    fn validate_lines(&self, states: &[M::State], chunk: usize) -> (Vec<usize>, (T, T)) {
        let lines: Vec<_> = states
            .par_chunks(chunk)
            // One task per line ([`PlaneSimulation::sweep_lines`]).
            .with_max_len(1)
            .enumerate()
            .map_init(
                || self.scratch.take(),
                |taken, (k, line)| self.validate_line(line, k * chunk, taken.get()),
            )
            .collect();
        merge(lines)
    }

    /// The validation of one line of [`PlaneSimulation::validate_lines`], whose first
    /// cell is cell `first` of the frame: the failed cells and the largest speeds of the
    /// others.
    fn validate_line(
        &self,
        line: &[M::State],
        first: usize,
        (speeds_of, at, ok): &mut LineScratch<T>,
    ) -> (Vec<usize>, (T, T)) {
        speeds_of.resize(line.len(), (T::zero(), T::zero()));
        every_cell(
            line,
            speeds_of,
            (at, ok),
            #[inline(always)]
            |s, at, o, ok| self.model.signal_speeds_of_state_at(s, at, o, ok),
        );
        let mut failed = Vec::new();
        let mut speeds = (T::zero(), T::zero());
        for (i, (&(normal, tangential), &good)) in speeds_of.iter().zip(ok.iter()).enumerate() {
            if good {
                speeds.0 = speeds.0.max(normal);
                speeds.1 = speeds.1.max(tangential);
            } else {
                failed.push(first + i);
            }
        }
        (failed, speeds)
    }

    /// The validation of `states` (held in frame `axis`), or the first invalid cell.
    fn validate(&self, states: &[M::State], axis: Axis, time: T) -> Result<Validated<T, M::Local>> {
        let error = || self.first_error(states, axis, time);
        // A valid local state to size line buffers with: the first cell's.
        let first = states.first().ok_or_else(error)?;
        let sample = self.model.local_of_state(first).map_err(|_| error())?;
        let (_, len) = self.lines(axis);
        let (failed, speeds) = self.validate_lines(states, len);
        failed
            .is_empty()
            .then_some(Validated {
                axis,
                speeds,
                sample,
            })
            .ok_or_else(error)
    }

    /// The error of the first invalid cell in line order (deterministic whichever thread
    /// found an error first).
    fn first_error(&self, states: &[M::State], axis: Axis, time: T) -> Error {
        let (_, len) = self.lines(axis);
        let model = &self.model;
        states
            .iter()
            .enumerate()
            .find_map(|(c, s)| {
                model
                    .local_of_state(s)
                    .err()
                    .map(|e| self.locate(e, axis, c / len, c % len))
            })
            .unwrap_or_else(|| StateError::new("state", f64::NAN, "invalid"))
            .at_time(time.to_f64_lossy())
            .into()
    }

    /// The step for the largest speeds `(|u| + c, |v| + c)` of the cells of this rank in
    /// frame `axis` (those of [`Validated`]).
    fn time_step(&self, axis: Axis, (normal, tangential): (T, T), dt_max: T) -> Result<T> {
        // The largest speeds of all ranks (a maximum is exact in any order).
        let (normal, tangential) = match &self.slab {
            None => (normal, tangential),
            Some(slab) => {
                let mine = [normal, tangential].map(|v| v.to_f64_lossy());
                let all = slab
                    .decomposition
                    .communicator()
                    .all_gather(&f64_bytes(&mine));
                all.iter()
                    .map(|b| bytes_f64(b))
                    .filter(|v| v.len() == 2)
                    .fold((T::zero(), T::zero()), |a, v| {
                        (a.0.max(T::lit(v[0])), a.1.max(T::lit(v[1])))
                    })
            }
        };
        let (sx, sy) = match axis {
            Axis::X => (normal, tangential),
            Axis::Y => (tangential, normal),
        };
        // Each direction's limit in the 1D driver's order of operations, so that a 1D
        // problem run in 2D takes the same steps to the bit.
        let dt = (self.cfl * self.grid.x.dx() / sx).min(self.cfl * self.grid.y.dx() / sy);
        checked_step(dt, sx.max(sy), self.time, dt_max)
    }
}

impl<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>> TimeStepping<T>
    for PlaneSimulation<T, M, R, X>
{
    fn time(&self) -> T {
        self.time
    }

    fn steps(&self) -> usize {
        self.steps
    }

    fn recoveries(&self) -> usize {
        self.recoveries
    }

    fn advance(&mut self, t_stop: T) -> Result<T> {
        check_stop(t_stop, self.time)?;
        let pool = self.pool.clone();
        let (dt, retried) = match pool {
            Some(p) => p.install(|| self.advance_safely(t_stop)),
            None => self.advance_safely(t_stop),
        }?;
        self.recoveries += usize::from(retried);
        Ok(dt)
    }
}

/// The failure every rank of `d` returns, or `result` if none failed: the error with
/// the smallest `key` (then the lowest rank) of those the ranks found. Collective.
fn agree_on<V>(d: &Decomposition, result: Result<V>, key: impl Fn(&Error) -> u64) -> Result<V> {
    let local = result.as_ref().err().map(|e| (key(e), e));
    match wire::agree(d.communicator(), local) {
        Some(e) => Err(e),
        None => result,
    }
}

/// The components of `states`, in order, as `f64` (exact for `f32` and `f64`).
fn to_values<'a, T: Real, S: Vector<T> + 'a>(states: impl IntoIterator<Item = &'a S>) -> Vec<f64> {
    states
        .into_iter()
        .flat_map(|s| (0..S::LEN).map(|k| s[k].to_f64_lossy()))
        .collect()
}

/// The states whose components [`to_values`] gave.
fn from_values<T: Real, S: Vector<T>>(values: &[f64]) -> Vec<S> {
    values
        .chunks_exact(S::LEN)
        .map(|v| {
            let mut s = S::zeros();
            for (k, &x) in v.iter().enumerate() {
                s[k] = T::lit(x);
            }
            s
        })
        .collect()
}

/// Little-endian bytes of `values`.
fn f64_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The values [`f64_bytes`] gave.
fn bytes_f64(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|b| {
            let mut a = [0; 8];
            a.copy_from_slice(b);
            f64::from_le_bytes(a)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SolidFluid;
    use crate::relax::{ImpactRelaxations, impact_relaxations};
    use crate::riemann::Hllc;
    use crate::{Fluid, Solid, presets};
    use nalgebra::SVector;

    type Sim = PlaneSimulation<f64, SolidFluid, Hllc, ImpactRelaxations<f64>>;

    /// Copper (the left half) in air at rest, 8 × 3 cells, the impact relaxations.
    fn copper_in_air() -> Sim {
        copper_in_air_on((8, 3), Reconstruction::FirstOrder, 1)
    }

    /// Copper (the left half) in air at rest, `nx × ny` cells of 1 mm, the impact
    /// relaxations, with the reconstruction and the threads given.
    fn copper_in_air_on(
        (nx, ny): (usize, usize),
        reconstruction: Reconstruction,
        threads: usize,
    ) -> Sim {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
        let model = SolidFluid::new(cu, presets::air() as Fluid);
        let grid = Grid2::new(
            Grid::new(0.0, nx as f64 * 1e-3, nx).unwrap(),
            Grid::new(0.0, ny as f64 * 1e-3, ny).unwrap(),
        );
        let states = (0..nx * ny)
            .map(|c| {
                let alpha = if c % nx < nx / 2 { 1.0 - 1e-4 } else { 1e-4 };
                let w = SVector::from([
                    alpha, 8900.0, 1.2, 10.0, -3.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0,
                ]);
                model.state(&model.local(&w).unwrap())
            })
            .collect();
        let settings = PlaneSettings {
            reconstruction,
            cfl: 0.5,
            boundaries: PlaneBoundaries::all(Boundary::Transmissive),
            splitting: Splitting::Alternating,
            threads: Some(threads),
            geometry: Geometry::Planar,
        };
        Sim::new(model, Hllc, impact_relaxations(), grid, settings, states).unwrap()
    }

    /// After the first sweep, a cell whose residual gas was predicted below its pressure
    /// floor (a negative gas energy, so a negative air pressure) is repaired by the
    /// instantaneous relaxations: it becomes admissible and keeps its mass, momentum and
    /// total energy; every other cell is left alone. A cell that no relaxation can
    /// repair (a negative solid mass) is reported by its grid indices.
    #[test]
    fn inadmissible_cells_after_the_first_sweep_are_repaired_or_named() {
        let sim = copper_in_air();
        let model = sim.model();
        let good = sim.states().to_vec();
        // Two cells, at (i, j) = (1, 2) and (2, 1) (`early` comes first in line order).
        let (late, early) = (2 * 8 + 1, 8 + 2);
        let mut states = good.clone();
        states[late][12] = -states[late][12];
        assert!(model.local_of_state(&states[late]).is_err());
        let repair = |states: &mut Vec<_>, time| {
            let (failed, _) = sim.validate_lines(states, 8);
            sim.repair(states, Axis::X, time, failed)
        };
        repair(&mut states, 0.0).unwrap();
        for (c, s) in states.iter().enumerate() {
            assert!(model.local_of_state(s).is_ok(), "cell {c}");
            if c != late {
                assert_eq!(*s, good[c], "cell {c}");
            }
        }
        // Mass, momentum and total energy unchanged; the gas energy repaired.
        for k in 0..5 {
            assert_eq!(states[late][k], good[late][k], "component {k}");
        }
        assert!(states[late][12] > 0.0);

        // Repairs go in cell order: the first cell no relaxation repairs is the one
        // reported, before or after a repairable one.
        for (repairable, unrepairable, cell) in [(late, early, [2, 1]), (early, late, [1, 2])] {
            let mut states = good.clone();
            states[repairable][12] = -states[repairable][12];
            states[unrepairable][0] = -1.0;
            let e = repair(&mut states, 1e-6).unwrap_err();
            let Error::NonPhysicalState(e) = e else {
                panic!("not a state error: {e}");
            };
            assert_eq!(e.cell, Some(cell.to_vec()));
            assert_eq!(e.time, Some(1e-6));
        }
    }

    /// A step reads the states as changed through `states_mut`: after a step that ended
    /// with a `y`-sweep, whose states in the `y`-frame the next step (which begins with
    /// one) would otherwise reuse, states replaced by another simulation's give that
    /// simulation's next step, bit for bit.
    #[test]
    fn the_step_after_states_mut_reads_the_changed_states() {
        let (mut a, mut b) = (copper_in_air(), copper_in_air());
        // `b` moves slower (more internal energy, still admissible).
        for s in b.states_mut() {
            s[2] *= 0.5;
        }
        for sim in [&mut a, &mut b] {
            sim.advance(1.0).unwrap();
            assert_eq!(sim.steps(), 1);
        }
        assert_ne!(a.states(), b.states());
        a.states_mut().copy_from_slice(b.states());
        // Both second steps are CFL-limited, so `dt` depends on the states alone.
        let (da, db) = (a.advance(1.0).unwrap(), b.advance(1.0).unwrap());
        assert_eq!(da, db);
        assert_eq!(a.states(), b.states());
    }

    /// After a step that ends with a sweep in `y`, the `x`-frame states are made only
    /// when read, and change nothing: a simulation whose states are read after every
    /// step (after the third from inside its own threads, where they are made on one
    /// thread) and one read only at the end take the same steps to the bit. Between
    /// steps, `fold_rows` folds each row's cells in order, with its grid row and the
    /// bits of `states()`, whichever frame the states are held in.
    #[test]
    fn states_made_when_read_change_no_result() {
        let muscl = Reconstruction::Muscl(crate::scheme::Limiter::VanLeer);
        let (nx, ny) = (12, 7);
        let mut read = copper_in_air_on((nx, ny), muscl, 2);
        let mut unread = read.clone();
        for step in 1..=6 {
            for sim in [&mut read, &mut unread] {
                sim.advance(1.0).unwrap();
            }
            // Steps 1, 3, 5 (0-based 0, 2, 4) end with a sweep in `y`.
            assert_eq!(read.stored.x.get().is_none(), step % 2 == 1, "step {step}");
            let rows = read.fold_rows(Vec::new(), |cells: &mut Vec<_>, j, s| cells.push((j, *s)));
            let states = match step {
                3 => read.install(|| read.states().to_vec()),
                _ => read.states().to_vec(),
            };
            let expected: Vec<Vec<_>> = states
                .chunks(nx)
                .enumerate()
                .map(|(j, row)| row.iter().map(|s| (j, *s)).collect())
                .collect();
            assert_eq!(rows, expected, "step {step}");
        }
        assert_eq!(read.states(), unread.states());
    }

    /// The line buffers that the sweeps' tasks recycle carry nothing into later sweeps:
    /// a simulation whose buffers have swept lines of both lengths (MUSCL, two threads,
    /// a grid longer than it is wide) and a clone of it, which starts with none, take the
    /// same next steps to the bit.
    /// `install` runs its closure in the simulation's own threads: their number is the
    /// configured one, not that of rayon's global pool (one per core).
    #[test]
    fn install_runs_in_the_simulations_threads() {
        for threads in [1, 3] {
            let sim = copper_in_air_on((6, 4), Reconstruction::FirstOrder, threads);
            assert_eq!(sim.install(rayon::current_num_threads), threads);
            assert!(sim.install(rayon::current_thread_index).is_some());
        }
    }

    #[test]
    fn recycled_line_buffers_change_no_result() {
        let muscl = Reconstruction::Muscl(crate::scheme::Limiter::Minmod);
        let mut sim = copper_in_air_on((24, 10), muscl, 2);
        // Velocities that differ from cell to cell: slopes everywhere.
        for (c, s) in sim.states_mut().iter_mut().enumerate() {
            let wave = (0.7 * c as f64).sin();
            s[2] *= 1.0 + 0.5 * wave;
            s[3] *= 1.0 - 0.5 * wave;
        }
        for _ in 0..3 {
            sim.advance(1.0).unwrap();
        }
        let mut fresh = sim.clone();
        assert!(fresh.sweeps.lock().is_empty() && !sim.sweeps.lock().is_empty());
        for _ in 0..2 {
            let (a, b) = (sim.advance(1.0).unwrap(), fresh.advance(1.0).unwrap());
            assert_eq!(a.to_bits(), b.to_bits());
        }
        let bits = |s: &Sim| -> Vec<u64> {
            s.states()
                .iter()
                .flat_map(|v| v.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(bits(&sim), bits(&fresh));
        assert_ne!(sim.states(), copper_in_air_on((24, 10), muscl, 2).states());
    }

    /// A recycled value comes back with what was left in it, one per task running at
    /// once; a clone of the pool starts empty.
    #[test]
    fn recycled_line_buffers_come_back() {
        let pool: Recycled<Vec<u8>> = Recycled::default();
        {
            let (mut a, mut b) = (pool.take(), pool.take());
            a.get().push(1);
            b.get().push(2);
        }
        assert_eq!(pool.lock().len(), 2);
        let mut again = pool.take();
        assert!(matches!(again.get().as_slice(), [1] | [2]));
        assert_eq!(pool.lock().len(), 1);
        drop(again);
        assert_eq!(pool.lock().len(), 2);
        assert!(pool.clone().lock().is_empty());
    }
}
