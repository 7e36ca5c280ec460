//! The finite-volume scheme: reconstruction, boundaries, and the generic driver
//! [`Simulation`].
//!
//! One time step (model spec §7.1): Riemann problems at every face with the chosen
//! [`RiemannSolver`](crate::riemann::RiemannSolver), the conservative update (49) and the
//! non-conservative update (50), the ghost-fluid correction at sliding contacts (§4.2),
//! then the relaxation operators cell by cell.
//!
//! **Second order: MUSCL–Hancock** (spec §7.3). Primitive variables are reconstructed
//! with a limited slope, `W± = W_i ± δW_i/2`; both face states are advanced by half a
//! step with the cell's own fluxes and non-conservative terms,
//!
//! ```text
//! V±(n+1/2) = V± + dt/(2 dx) [F(V-) - F(V+) + H(V_i)(u- - u+) + K(V_i)(v- - v+)],
//! ```
//!
//! and the Riemann problems are solved between `V+(n+1/2)` of cell `i` and `V-(n+1/2)`
//! of cell `i+1`. The update uses `H` and `K` at the half-step cell value
//! `(V+ + V-)(n+1/2)/2`. Where a reconstructed or predicted state is not physical, that
//! cell falls back to first order. With sliding, cells next to a material interface are
//! first order too: a slope across the interface would carry the other material's
//! tangential velocity into the cell's face states.

mod axisymmetric;
mod driver;
pub(crate) mod isa;
mod line;
mod memo;
mod plane;

pub use axisymmetric::Geometry;
pub use driver::{Settings, Simulation};
pub use line::FaceFluxes;
pub use plane::{Grid2, PlaneBoundaries, PlaneSettings, PlaneSimulation, Splitting};

use crate::error::check_param;
use crate::model::Wall;
use crate::{Error, Real, Result, StateError};

/// What the drivers of this module share: a clock, and steps toward a target time.
/// [`Simulation`] and [`PlaneSimulation`] implement [`advance`](TimeStepping::advance);
/// [`step`](TimeStepping::step) and [`run_until`](TimeStepping::run_until) follow from it.
pub trait TimeStepping<T: Real> {
    /// Current time (s).
    fn time(&self) -> T;
    /// Steps taken.
    fn steps(&self) -> usize;
    /// Steps that succeeded only after a retry of the driver's [`Safety`] policy.
    fn recoveries(&self) -> usize;
    /// One time step of the CFL length, shortened so as not to pass `t_stop` (s); a step
    /// that reaches `t_stop` sets the time to `t_stop` exactly. Returns the step taken.
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`] with the cell and time if the step produces a state
    /// that is not physical (the states are left as they were before the step), or
    /// [`Error::InvalidParameter`] if `t_stop` is not after the current time.
    fn advance(&mut self, t_stop: T) -> Result<T>;

    /// One time step of the CFL length; returns it.
    ///
    /// # Errors
    /// As [`TimeStepping::advance`].
    fn step(&mut self) -> Result<T> {
        self.advance(T::infinity())
    }

    /// Advances to `t_end` (s), the last step shortened to land on it.
    ///
    /// # Errors
    /// As [`TimeStepping::advance`].
    fn run_until(&mut self, t_end: T) -> Result<()> {
        while self.time() < t_end {
            self.advance(t_end)?;
        }
        Ok(())
    }
}

/// What a driver does when a step produces a non-physical state (a safety policy). The
/// default does nothing: the step fails, the error names the cell, time and variable, and
/// the last good state stays. With retries, the failed step is taken again from the same
/// state: first `halvings` times, each with half the previous CFL number, then once more
/// at first order (with the last CFL number) if `first_order` is set. A step that
/// succeeds after a retry counts as a recovery (`recoveries()` on the drivers); if every
/// attempt fails, the last attempt's error is returned. Retries cost nothing while steps
/// succeed; what they change where they act is measured in `docs/robustness.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Safety {
    /// Retries with the CFL number halved each time (0: none).
    pub halvings: u32,
    /// One more retry at first order after the halvings.
    pub first_order: bool,
}

/// Runs `attempt` on `sim`, retrying it as `safety` says while it fails with a
/// non-physical state; `knobs` gives the driver's CFL number and reconstruction, which
/// are restored after each retry. Returns the step taken and whether a retry was needed.
pub(crate) fn with_safety<T: Real, S>(
    sim: &mut S,
    safety: Safety,
    knobs: fn(&mut S) -> (&mut T, &mut Reconstruction),
    mut attempt: impl FnMut(&mut S) -> Result<T>,
) -> Result<(T, bool)> {
    let mut error = match attempt(sim) {
        Ok(dt) => return Ok((dt, false)),
        Err(e @ Error::NonPhysicalState(_)) => e,
        Err(e) => return Err(e),
    };
    let (cfl, reconstruction) = {
        let (c, r) = knobs(sim);
        (*c, *r)
    };
    let retries = (1..=safety.halvings)
        .map(|k| (k, false))
        .chain(safety.first_order.then_some((safety.halvings, true)));
    for (k, first_order) in retries {
        {
            let (c, r) = knobs(sim);
            *c = cfl * T::lit(0.5f64.powi(k as i32));
            if first_order {
                *r = Reconstruction::FirstOrder;
            }
        }
        let result = attempt(sim);
        {
            let (c, r) = knobs(sim);
            *c = cfl;
            *r = reconstruction;
        }
        match result {
            Ok(dt) => return Ok((dt, true)),
            Err(e @ Error::NonPhysicalState(_)) => error = e,
            Err(e) => return Err(e),
        }
    }
    Err(error)
}

/// The checked CFL number of a driver's settings.
pub(crate) fn check_cfl<T: Real>(cfl: T) -> Result<T> {
    check_param(
        "cfl",
        cfl,
        cfl > T::zero() && cfl <= T::one(),
        "must lie in (0, 1]",
    )
}

/// A CFL step `dt` (from the largest wave speed `speed` at `time`), shortened to
/// `dt_max`, or the error if it is not positive and finite.
pub(crate) fn checked_step<T: Real>(dt: T, speed: T, time: T, dt_max: T) -> Result<T> {
    if dt.is_finite() && dt > T::zero() {
        Ok(dt.min(dt_max))
    } else {
        Err(StateError::new(
            "max wave speed",
            speed.to_f64_lossy(),
            "must be positive and finite",
        )
        .at_time(time.to_f64_lossy())
        .into())
    }
}

/// A boundary pair with periodic on one side only is an error naming `name`.
pub(crate) fn check_periodic_pair(name: &str, [lo, hi]: [Boundary; 2]) -> Result<()> {
    if (lo == Boundary::Periodic) != (hi == Boundary::Periodic) {
        return Err(Error::invalid_parameter(
            name,
            format!("{lo:?}/{hi:?}"),
            "periodic must be set on both sides",
        ));
    }
    Ok(())
}

/// The error for a `t_stop` that is not after the current time.
pub(crate) fn check_stop<T: Real>(t_stop: T, time: T) -> Result<()> {
    if t_stop > time {
        Ok(())
    } else {
        Err(Error::invalid_parameter(
            "t_stop",
            t_stop,
            format!("must be after the current time {time:e} s"),
        ))
    }
}

/// Slope limiters for MUSCL, applied to each primitive variable with the one-sided
/// differences `a = W_i - W_{i-1}`, `b = W_{i+1} - W_i` (all zero when `a b <= 0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limiter {
    /// `sign(a) min(|a|, |b|)`: the most dissipative, used by the paper.
    Minmod,
    /// van Leer's harmonic limiter `2ab/(a + b)`.
    VanLeer,
    /// Monotonized central `sign(a) min(2|a|, 2|b|, |a + b|/2)`: the sharpest of the three.
    MonotonizedCentral,
}

impl Limiter {
    /// The limited slope of the differences `a` and `b`.
    #[inline]
    pub fn slope<T: Real>(self, a: T, b: T) -> T {
        if a * b <= T::zero() {
            return T::zero();
        }
        match self {
            Limiter::Minmod => a.signum() * a.abs().min(b.abs()),
            Limiter::VanLeer => T::lit(2.0) * a * b / (a + b),
            Limiter::MonotonizedCentral => {
                let two = T::lit(2.0);
                a.signum()
                    * (two * a.abs())
                        .min(two * b.abs())
                        .min(T::lit(0.5) * (a + b).abs())
            }
        }
    }
}

/// Spatial reconstruction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reconstruction {
    /// Piecewise constant: the first-order Godunov scheme of the paper (§5.1).
    FirstOrder,
    /// MUSCL–Hancock with the given limiter (second order in smooth regions).
    Muscl(Limiter),
}

/// A boundary condition, applied through two ghost cells (model spec §7.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Zero-gradient ghosts: waves leave the domain (approximately).
    Transmissive,
    /// A rigid wall: ghosts are the mirrored interior states.
    Wall(Wall),
    /// Periodic: the domain wraps around (must be set on both sides).
    Periodic,
}

/// A uniform 1D grid on `[x_min, x_max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid<T> {
    x_min: T,
    x_max: T,
    dx: T,
    cells: usize,
}

impl<T: Real> Grid<T> {
    /// `cells` equal cells on `[x_min, x_max]` (m).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `cells == 0`, a non-finite bound or `x_max <= x_min`.
    pub fn new(x_min: T, x_max: T, cells: usize) -> Result<Self> {
        check_param("x_min", x_min, true, "")?;
        check_param("x_max", x_max, x_max > x_min, "must exceed x_min")?;
        if cells == 0 {
            return Err(Error::invalid_parameter(
                "cells",
                cells,
                "must be at least 1",
            ));
        }
        Ok(Grid {
            x_min,
            x_max,
            dx: (x_max - x_min) / T::lit(cells as f64),
            cells,
        })
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// Left end `x_min` (m), as given to [`Grid::new`].
    pub fn x_min(&self) -> T {
        self.x_min
    }

    /// Right end `x_max` (m), as given to [`Grid::new`].
    pub fn x_max(&self) -> T {
        self.x_max
    }

    /// Cell width (m).
    pub fn dx(&self) -> T {
        self.dx
    }

    /// Centre of cell `i` (m).
    pub fn centre(&self, i: usize) -> T {
        self.x_min + (T::lit(i as f64) + T::lit(0.5)) * self.dx
    }
}
