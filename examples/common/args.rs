//! Command-line flags shared by the examples: `--flag value` pairs, each value parsed
//! and checked, every error naming the flag, the value and what was expected. Each
//! example uses the part it needs.
#![allow(dead_code)]

use solidfluid::model::GhostFluid;
use solidfluid::{Error, Result};
use std::str::FromStr;

/// The flags of the command line, read one at a time.
pub struct Flags(std::iter::Skip<std::env::Args>);

impl Flags {
    /// The program's arguments after its name.
    pub fn from_env() -> Self {
        Flags(std::env::args().skip(1))
    }

    /// The next flag, or `None` at the end.
    pub fn next_flag(&mut self) -> Option<String> {
        self.0.next()
    }

    /// The value after `flag`.
    pub fn value(&mut self, flag: &str) -> Result<String> {
        self.0
            .next()
            .ok_or_else(|| Error::invalid_parameter(flag, "", "needs a value"))
    }

    /// The value after `flag`, parsed and accepted by `ok` (`what` says what is expected).
    pub fn parsed<T: FromStr>(
        &mut self,
        flag: &str,
        ok: impl Fn(&T) -> bool,
        what: &str,
    ) -> Result<T> {
        let v = self.value(flag)?;
        v.parse()
            .ok()
            .filter(ok)
            .ok_or_else(|| Error::invalid_parameter(flag, &v, what))
    }

    /// The value after `flag`, one of the named `choices`.
    pub fn choice<T: Copy>(&mut self, flag: &str, choices: &[(&str, T)]) -> Result<T> {
        let v = self.value(flag)?;
        choices
            .iter()
            .find(|(name, _)| *name == v)
            .map(|&(_, c)| c)
            .ok_or_else(|| {
                let names: Vec<_> = choices.iter().map(|(n, _)| format!("\"{n}\"")).collect();
                Error::invalid_parameter(flag, &v, format!("one of {}", names.join(", ")))
            })
    }

    /// The ghost-fluid treatment at sliding contacts: `swapped` or `off` (the
    /// `sigma*_12 = 0` switch alone).
    pub fn ghost_fluid(&mut self, flag: &str) -> Result<Option<GhostFluid>> {
        self.choice(
            flag,
            &[("swapped", Some(GhostFluid::Swapped)), ("off", None)],
        )
    }

    /// A positive cell count of at least `min`.
    pub fn cells(&mut self, flag: &str, min: usize) -> Result<usize> {
        self.parsed(flag, |&n| n >= min, &format!("an integer >= {min}"))
    }

    /// A positive finite time (s).
    pub fn time(&mut self, flag: &str) -> Result<f64> {
        self.parsed(flag, |&t: &f64| t > 0.0 && t.is_finite(), "a time > 0 (s)")
    }

    /// The value of `flag` as a comma-separated list of counts (`120,180`).
    pub fn counts(&mut self, flag: &str) -> Result<Vec<usize>> {
        let v = self.value(flag)?;
        v.split(',')
            .map(str::parse)
            .collect::<std::result::Result<Vec<usize>, _>>()
            .map_err(|_| Error::invalid_parameter(flag, &v, "a comma-separated list of row counts"))
    }
}

/// The error for a flag the example does not know; `expected` lists the known ones.
pub fn unknown(flag: &str, expected: &str) -> Error {
    Error::invalid_parameter("argument", flag, format!("expected {expected}"))
}
