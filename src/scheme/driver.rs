//! The generic 1D finite-volume driver.

use super::line::{GHOSTS, LineLocals, LineSweep, Numerics, relax, relax_remembering, validate};
use super::memo::{Memo, unknown_state};
use super::{
    Boundary, Grid, Reconstruction, Safety, TimeStepping, check_cfl, check_periodic_pair,
    check_stop, checked_step, with_safety,
};
use crate::checkpoint::{self, Extent, Saved};
use crate::model::{Model, Profile, Vector};
use crate::relax::Relaxation;
use crate::riemann::RiemannSolver;
use crate::{Error, Real, Result};
use std::path::Path;

/// A 1D simulation: model `M`, Riemann solver `R` and relaxation operators `X` (a tuple,
/// applied in order; `()` for none) on a uniform grid.
///
/// The stored states can be read and modified between steps ([`Simulation::states`],
/// [`Simulation::states_mut`]). A step that produces a non-physical state returns an
/// error naming the cell, the time and the variable, and leaves the last good state in
/// place.
#[derive(Debug, Clone)]
pub struct Simulation<T: Real, M: Model<T>, R, X> {
    model: M,
    riemann: R,
    relaxation: X,
    grid: Grid<T>,
    boundaries: [Boundary; 2],
    reconstruction: Reconstruction,
    cfl: T,
    states: Vec<M::State>,
    time: T,
    steps: usize,
    /// Validated local states of `states`, or `None` after `states_mut`.
    interior: Option<Vec<M::Local>>,
    /// Scratch buffers of the line sweep, reused every step.
    line: LineSweep<T, M>,
    /// The states the step being taken writes, exchanged with `states` when it succeeds.
    next: Vec<M::State>,
    /// The local states of the step before the last, overwritten by the next step's
    /// (a fresh vector of a large grid would be mapped page by page again each step).
    retired: Vec<M::Local>,
    /// Each cell's last relaxation.
    relaxed: Memo<M::State, M::State>,
    safety: Safety,
    recoveries: usize,
}

/// Numerical settings of a [`Simulation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings<T> {
    /// Spatial reconstruction.
    pub reconstruction: Reconstruction,
    /// CFL number in `(0, 1]`: `dt = cfl dx / max_i(|u_i| + c_i)`.
    pub cfl: T,
    /// Left and right boundary conditions.
    pub boundaries: [Boundary; 2],
}

impl<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>> Simulation<T, M, R, X> {
    /// A simulation starting at `t = 0` from the stored `states` (one per cell).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a CFL outside `(0, 1]`, fewer than 2 cells, a
    /// periodic boundary on one side only, or a wrong number of states;
    /// [`Error::NonPhysicalState`] naming the first invalid initial cell.
    pub fn new(
        model: M,
        riemann: R,
        relaxation: X,
        grid: Grid<T>,
        settings: Settings<T>,
        states: Vec<M::State>,
    ) -> Result<Self> {
        let cfl = check_cfl(settings.cfl)?;
        let n = grid.cells();
        if n < GHOSTS {
            return Err(Error::invalid_parameter("cells", n, "must be at least 2"));
        }
        check_periodic_pair("boundary", settings.boundaries)?;
        if states.len() != n {
            return Err(Error::invalid_parameter(
                "states",
                states.len(),
                format!("must hold one state per cell ({n})"),
            ));
        }
        let mut sim = Simulation {
            model,
            riemann,
            relaxation,
            grid,
            boundaries: settings.boundaries,
            reconstruction: settings.reconstruction,
            cfl,
            states,
            time: T::zero(),
            steps: 0,
            interior: None,
            line: LineSweep::default(),
            next: Vec::new(),
            retired: Vec::new(),
            relaxed: Memo::default(),
            safety: Safety::default(),
            recoveries: 0,
        };
        let interior = sim.validate(&sim.states, T::zero())?;
        sim.interior = Some(interior);
        Ok(sim)
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The grid.
    pub fn grid(&self) -> &Grid<T> {
        &self.grid
    }

    /// Sets what the driver does when a step fails ([`Safety`]; default: nothing).
    pub fn set_safety(&mut self, safety: Safety) {
        self.safety = safety;
    }

    /// The stored states, one per cell.
    pub fn states(&self) -> &[M::State] {
        &self.states
    }

    /// Mutable access to the stored states; they are validated again at the next step.
    pub fn states_mut(&mut self) -> &mut [M::State] {
        self.interior = None;
        &mut self.states
    }

    /// Named mixture values of every cell, with the cell centres (m).
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`] if a state was made invalid through
    /// [`Simulation::states_mut`].
    pub fn profiles(&self) -> Result<Vec<(T, Profile<T>)>> {
        let locals = match &self.interior {
            Some(l) => l.clone(),
            None => self.validate(&self.states, self.time)?,
        };
        Ok(locals
            .iter()
            .enumerate()
            .map(|(i, l)| (self.grid.centre(i), self.model.profile(l)))
            .collect())
    }

    /// Sum over the cells of the stored state times `dx`: the domain totals of the
    /// conserved components (and the integrals of the others).
    pub fn totals(&self) -> M::State {
        self.states
            .iter()
            .fold(M::State::zeros(), |acc, s| acc + *s)
            * self.grid.dx()
    }

    /// Saves the states, time and step count to a checkpoint at `path`, with the text
    /// of the scene file the run came from, if any (see [`crate::checkpoint`]). The file
    /// is written atomically: through `<name>.tmp` in the same directory, then renamed.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written (nothing is left behind);
    /// [`Error::InvalidParameter`] if `path` names no file.
    pub fn save_checkpoint(&self, path: &Path, scene: Option<&str>) -> Result<()> {
        checkpoint::write(
            path,
            &Saved {
                names: M::STATE_NAMES,
                grid: &[Extent::of(&self.grid)],
                time: self.time,
                steps: self.steps,
                scene,
                states: &self.states,
            },
        )
    }

    /// Restores the states, time and step count of a checkpoint written by
    /// [`Simulation::save_checkpoint`], and returns its scene text. The simulation must
    /// have been built with the same model, grid and settings as the one saved (the
    /// model's state components and the grid are checked; the settings cannot be): the
    /// run then goes on exactly, bit for bit, as the saved one would have. On error the
    /// simulation is left as it was.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; [`Error::Checkpoint`] if it is not a
    /// checkpoint, has an unknown version, is truncated or corrupted, was saved from
    /// another model or grid, or holds a non-finite time or a non-physical state (named
    /// with its cell).
    pub fn restore_checkpoint(&mut self, path: &Path) -> Result<Option<String>> {
        let contents = checkpoint::read(path)?;
        let grid = [Extent::of(&self.grid)];
        let restored = contents.restore::<T, M::State>(M::STATE_NAMES, &grid)?;
        let interior = self
            .validate(&restored.states, restored.time)
            .map_err(|e| contents.invalid_state(e))?;
        self.states = restored.states;
        self.time = restored.time;
        self.steps = restored.steps;
        self.interior = Some(interior);
        Ok(restored.scene)
    }

    /// The local states of `states` into `out`, or the first invalid cell.
    fn validate_into(&self, states: &[M::State], time: T, out: &mut Vec<M::Local>) -> Result<()> {
        validate(&self.model, states, out)
            .map_err(|(i, e)| e.at_cell(&[i]).at_time(time.to_f64_lossy()).into())
    }

    /// The local states of `states`, or the first invalid cell.
    fn validate(&self, states: &[M::State], time: T) -> Result<Vec<M::Local>> {
        let mut out = Vec::with_capacity(states.len());
        self.validate_into(states, time, &mut out)?;
        Ok(out)
    }

    fn time_step(&self, interior: &[M::Local], dt_max: T) -> Result<T> {
        let speed = interior.iter().fold(T::zero(), |acc, l| {
            let m = self.model.mechanics(l);
            acc.max(m.u.abs() + m.sound_speed)
        });
        checked_step(self.cfl * self.grid.dx() / speed, speed, self.time, dt_max)
    }
}

impl<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>> TimeStepping<T>
    for Simulation<T, M, R, X>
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
        let (dt, retried) = with_safety(
            self,
            self.safety,
            |s| (&mut s.cfl, &mut s.reconstruction),
            |s| s.attempt(t_stop),
        )?;
        self.recoveries += usize::from(retried);
        Ok(dt)
    }
}

impl<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>> Simulation<T, M, R, X> {
    /// One step toward `t_stop` with the current CFL number and reconstruction.
    fn attempt(&mut self, t_stop: T) -> Result<T> {
        let dt_max = t_stop - self.time;
        let n = self.grid.cells();
        let interior = match self.interior.take() {
            Some(l) => l,
            None => self.validate(&self.states, self.time)?,
        };
        let dt = match self.time_step(&interior, dt_max) {
            Ok(dt) => dt,
            Err(e) => {
                self.interior = Some(interior);
                return Err(e);
            }
        };
        let t_new = if dt >= dt_max { t_stop } else { self.time + dt };
        let num = Numerics {
            model: &self.model,
            riemann: &self.riemann,
            relaxation: &self.relaxation,
            reconstruction: self.reconstruction,
        };
        let mut line = std::mem::take(&mut self.line);
        let mut next = std::mem::take(&mut self.next);
        next.resize(n, M::State::zeros());
        line.sweep(
            &num,
            (&self.states, &mut next),
            LineLocals::Given(&interior),
            self.boundaries,
            dt / self.grid.dx(),
        );
        self.line = line;
        let relaxed = if self.relaxation.independent_of_dt() {
            let memo = self.relaxed.slices_mut(n, unknown_state(), unknown_state());
            relax_remembering(&num, &mut next, dt, memo)
        } else {
            relax(&num, &mut next, dt, &mut Vec::new())
        };
        let mut locals = std::mem::take(&mut self.retired);
        let result = relaxed
            .map_err(|(i, e)| Error::from(e.at_cell(&[i]).at_time(t_new.to_f64_lossy())))
            .and_then(|()| self.validate_into(&next, t_new, &mut locals));
        match result {
            Ok(()) => {
                std::mem::swap(&mut self.states, &mut next);
                self.next = next;
                self.interior = Some(locals);
                self.retired = interior;
                self.time = t_new;
                self.steps += 1;
                debug_assert_eq!(self.states.len(), n);
                Ok(dt)
            }
            Err(e) => {
                self.next = next;
                self.interior = Some(interior);
                self.retired = locals;
                Err(e)
            }
        }
    }
}
