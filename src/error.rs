//! The crate's one error type.
//!
//! Every fallible function returns [`Result<T>`](Result). An error always says *what* was
//! wrong with *which* quantity: the parameter, state variable or solver, its value, and
//! why it was rejected. Nothing in the public API panics on user input.

use std::borrow::Cow;
use std::fmt;
use std::path::PathBuf;

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in this crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A constructor or a scene received a parameter outside its admissible range.
    #[error("invalid parameter `{parameter}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as in the constructor's signature or the scene file.
        parameter: String,
        /// The rejected value, as written.
        value: String,
        /// Why it was rejected (the admissible range).
        reason: String,
    },

    /// A state variable is not physical (negative density, NaN, `det G <= 0`, ...).
    #[error(transparent)]
    NonPhysicalState(#[from] StateError),

    /// An iterative solver did not reach its tolerance.
    #[error("{solver} did not converge after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Which solver (e.g. `"pressure equilibrium (Newton)"`).
        solver: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Last residual, in the solver's own units (documented by the solver).
        residual: f64,
    },

    /// Reading or writing a file failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),

    /// A scene file could not be read or is inconsistent.
    #[error("scene file{}: {message}", path.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    Scene {
        /// The file, when the scene came from one.
        path: Option<PathBuf>,
        /// What is wrong, with the offending key.
        message: String,
    },

    /// A checkpoint file is not one, is damaged, or does not fit the simulation it is
    /// restored into (see [`crate::checkpoint`]).
    #[error("checkpoint {}: {reason}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong: not a checkpoint, unknown version, truncated, corrupted
        /// (checksum), or what differs from the simulation.
        reason: String,
    },
}

impl Error {
    /// An [`Error::InvalidParameter`] for a numeric parameter.
    pub fn invalid_parameter(
        parameter: impl Into<String>,
        value: impl fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Error::InvalidParameter {
            parameter: parameter.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// A non-physical value of a state variable, with where and when it was found.
///
/// Low-level code (an EOS call, a state conversion) knows only the variable and its
/// value; the code that calls it adds the cell with [`StateError::at_cell`] and the time
/// with [`StateError::at_time`] as the error travels up.
#[derive(Debug, Clone, PartialEq)]
pub struct StateError {
    /// Name of the variable, e.g. `"pressure"` or `"det G"`.
    pub variable: Cow<'static, str>,
    /// Its value (converted to `f64`).
    pub value: f64,
    /// Why it is not physical.
    pub reason: Cow<'static, str>,
    /// Index of the cell (one entry per grid direction), when known.
    pub cell: Option<Vec<usize>>,
    /// Simulation time in seconds, when known.
    pub time: Option<f64>,
    /// The MPI rank whose block holds the cell, in a distributed run
    /// ([`crate::parallel`]); `None` in a serial one.
    pub rank: Option<usize>,
}

impl StateError {
    /// A state error with no location yet.
    pub fn new(variable: impl Into<Cow<'static, str>>, value: f64, reason: &'static str) -> Self {
        StateError {
            variable: variable.into(),
            value,
            reason: Cow::Borrowed(reason),
            cell: None,
            time: None,
            rank: None,
        }
    }

    /// Records the cell index where the state was found.
    pub fn at_cell(mut self, index: &[usize]) -> Self {
        self.cell = Some(index.to_vec());
        self
    }

    /// Records the simulation time (s) at which the state was found.
    pub fn at_time(mut self, time: f64) -> Self {
        self.time = Some(time);
        self
    }

    /// Records the rank whose block holds the cell (a distributed run).
    pub fn at_rank(mut self, rank: usize) -> Self {
        self.rank = Some(rank);
        self
    }
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "non-physical state: {} = {:e} ({})",
            self.variable, self.value, self.reason
        )?;
        if let Some(cell) = &self.cell {
            let joined: Vec<String> = cell.iter().map(usize::to_string).collect();
            write!(f, " in cell ({})", joined.join(", "))?;
        }
        if let Some(t) = self.time {
            write!(f, " at t = {t:e} s")?;
        }
        if let Some(r) = self.rank {
            write!(f, " on rank {r}")?;
        }
        Ok(())
    }
}

impl std::error::Error for StateError {}

/// Checks that a parameter is finite and satisfies `ok`, or names it in the error.
pub(crate) fn check_param<T: crate::Real>(
    name: &str,
    value: T,
    ok: bool,
    reason: &str,
) -> Result<T> {
    if value.is_finite() && ok {
        Ok(value)
    } else if !value.is_finite() {
        Err(Error::invalid_parameter(
            name,
            value,
            "must be a finite number",
        ))
    } else {
        Err(Error::invalid_parameter(name, value, reason))
    }
}
