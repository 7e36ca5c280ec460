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
    ///
    /// Without branches: the limiter's formula is evaluated for every `a, b` and
    /// replaced by zero where `a b <= 0` (a select, where its value may be infinite or
    /// NaN, e.g. van Leer's at `a = -b`). In a sweep the sign of `a b` changes from
    /// component to component and cell to cell in no pattern a branch predictor could
    /// learn, and once `self` is a constant (the sweep calls it for each limiter in its
    /// own loop) the loop over the components compiles to vector instructions.
    #[inline(always)]
    pub fn slope<T: Real>(self, a: T, b: T) -> T {
        let limited = match self {
            Limiter::Minmod => a.signum() * a.abs().min(b.abs()),
            Limiter::VanLeer => T::lit(2.0) * a * b / (a + b),
            Limiter::MonotonizedCentral => {
                let two = T::lit(2.0);
                a.signum()
                    * (two * a.abs())
                        .min(two * b.abs())
                        .min(T::lit(0.5) * (a + b).abs())
            }
        };
        if a * b <= T::zero() {
            T::zero()
        } else {
            limited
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

#[cfg(test)]
mod tests {
    use super::Limiter;
    use proptest::prelude::*;

    /// Differences from 1e-12 to 1e12 in magnitude, of either sign.
    fn difference() -> impl Strategy<Value = f64> {
        (-12.0f64..12.0, any::<bool>()).prop_map(|(e, neg)| {
            let x = 10f64.powf(e);
            if neg { -x } else { x }
        })
    }

    const ALL: [Limiter; 3] = [
        Limiter::Minmod,
        Limiter::VanLeer,
        Limiter::MonotonizedCentral,
    ];

    proptest! {
        /// The limiters' defining properties (Sweby's TVD region): zero slope at an
        /// extremum (`a b <= 0`, a positive zero, never the NaN of van Leer's formula at
        /// `a = -b`), otherwise the sign of `a` and at most twice the smaller difference
        /// in magnitude; symmetric in `a, b`. Minmod is the smaller difference itself and
        /// the monotonized central limiter the smallest of `2a`, `2b`, `(a + b)/2`.
        #[test]
        fn limited_slopes_have_their_closed_forms(a in difference(), b in difference()) {
            for limiter in ALL {
                let s = limiter.slope(a, b);
                prop_assert_eq!(s.to_bits(), limiter.slope(b, a).to_bits());
                if a * b <= 0.0 {
                    prop_assert_eq!(s.to_bits(), 0.0f64.to_bits());
                    continue;
                }
                prop_assert_eq!(s.signum(), a.signum());
                prop_assert!(s.abs() <= 2.0 * a.abs().min(b.abs()) * (1.0 + 4.0 * f64::EPSILON));
            }
            if a * b > 0.0 {
                let smaller = if a.abs() <= b.abs() { a } else { b };
                prop_assert_eq!(Limiter::Minmod.slope(a, b), smaller);
                let mc = [2.0 * a, 2.0 * b, 0.5 * (a + b)]
                    .into_iter()
                    .min_by(|x, y| x.abs().total_cmp(&y.abs()))
                    .unwrap();
                prop_assert_eq!(Limiter::MonotonizedCentral.slope(a, b), mc);
            }
        }
    }

    /// The extremum cases exactly: equal and opposite differences (van Leer's
    /// denominator is zero there), one difference zero, both zero.
    #[test]
    fn slopes_vanish_at_extrema() {
        let cases: [(f64, f64); 6] = [
            (1.0, -1.0),
            (-3.0, 3.0),
            (0.0, 2.0),
            (2.0, 0.0),
            (0.0, 0.0),
            (-0.0, 1.0),
        ];
        for limiter in ALL {
            for (a, b) in cases {
                assert_eq!(
                    limiter.slope(a, b).to_bits(),
                    0.0f64.to_bits(),
                    "{limiter:?} {a} {b}"
                );
            }
        }
    }
}
