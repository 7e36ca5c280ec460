//! Checkpoints: the full state of a run saved to a file and restored, so that a run
//! stopped and restarted from a checkpoint gives the same results, bit for bit, as one
//! that ran straight through.
//!
//! The drivers write and read them: [`Simulation::save_checkpoint`] and
//! [`Simulation::restore_checkpoint`] in 1D, [`PlaneSimulation::save_checkpoint`] and
//! [`PlaneSimulation::restore_checkpoint`] in 2D. A checkpoint holds what a run
//! accumulates: the stored states of every cell, the time (its exact bits) and the number
//! of steps (which decides the order of the sweeps of the alternating 2D splitting). It
//! also holds what identifies the simulation it came from, to refuse a restore into
//! another one: the model's state components ([`Model::STATE_NAMES`]), the grid's cells
//! and extents. What was *chosen* to set the run up (materials, Riemann solver,
//! relaxations, CFL, boundaries, splitting) is not stored as such: the simulation
//! restored into must be built with the same settings, typically from the same scene
//! file, whose text a checkpoint can carry ([`read_scene`] gets it back before the
//! simulation is built).
//!
//! ```no_run
//! # use solidfluid::scheme::{Simulation, TimeStepping};
//! # use solidfluid::{model::Model, relax::Relaxation, riemann::RiemannSolver};
//! # fn demo<M: Model<f64>, R: RiemannSolver<f64, M>, X: Relaxation<f64, M>>(
//! #     mut sim: Simulation<f64, M, R, X>,
//! #     mut fresh: Simulation<f64, M, R, X>,
//! # ) -> solidfluid::Result<()> {
//! use std::path::Path;
//! sim.run_until(1e-6)?;
//! sim.save_checkpoint(Path::new("run.ckpt"), None)?;
//! // later, `fresh` built exactly as `sim` was:
//! fresh.restore_checkpoint(Path::new("run.ckpt"))?;
//! fresh.run_until(2e-6)?;
//! # Ok(()) }
//! ```
//!
//! **The file format** (version 1) is documented byte by byte in the repository's
//! `docs/checkpoint.md`: an 8-byte magic [`MAGIC`], the format [`VERSION`] as a
//! little-endian `u32`, a header, the states as little-endian `f64`, and a CRC-32 of
//! everything before it. Files are written atomically (to `<name>.tmp` in the same
//! directory, flushed and synced, then renamed), so a crash while writing leaves the
//! previous checkpoint intact. Reading refuses, with [`Error::Checkpoint`] naming the
//! file and the reason, a file that is not a checkpoint, a version this build does not
//! know, a truncated or corrupted file, and a checkpoint of another model or grid;
//! no byte sequence makes it panic.
//!
//! [`Simulation::save_checkpoint`]: crate::scheme::Simulation::save_checkpoint
//! [`Simulation::restore_checkpoint`]: crate::scheme::Simulation::restore_checkpoint
//! [`PlaneSimulation::save_checkpoint`]: crate::scheme::PlaneSimulation::save_checkpoint
//! [`PlaneSimulation::restore_checkpoint`]: crate::scheme::PlaneSimulation::restore_checkpoint
//! [`Model::STATE_NAMES`]: crate::model::Model::STATE_NAMES

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::model::Vector;
use crate::output::vtk::write_atomically;
use crate::scheme::Grid;
use crate::{Error, Real, Result};

/// The first 8 bytes of every checkpoint file.
pub const MAGIC: [u8; 8] = *b"SFCKPT\0\0";

/// The format version this build writes, and the only one it reads.
pub const VERSION: u32 = 1;

/// The scene text stored in a checkpoint, if any (`None` when it was saved without one),
/// to rebuild the simulation before [restoring](crate::scheme::Simulation::restore_checkpoint)
/// into it. The whole file is checked as by a restore, short of the match with a
/// simulation.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::Checkpoint`] if it is not a
/// checkpoint, has an unknown version, or is truncated or corrupted.
pub fn read_scene(path: &Path) -> Result<Option<String>> {
    Ok(read(path)?.scene)
}

/// One direction of a grid, as stored: cells and extents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extent {
    cells: usize,
    min: f64,
    max: f64,
}

impl Extent {
    /// The stored description of `grid`.
    pub(crate) fn of<T: Real>(grid: &Grid<T>) -> Self {
        Extent {
            cells: grid.cells(),
            min: grid.x_min().to_f64_lossy(),
            max: grid.x_max().to_f64_lossy(),
        }
    }

    fn same(&self, other: &Extent) -> bool {
        self.cells == other.cells
            && self.min.to_bits() == other.min.to_bits()
            && self.max.to_bits() == other.max.to_bits()
    }
}

/// What a driver saves.
pub(crate) struct Saved<'a, T, S> {
    pub(crate) names: &'a [&'a str],
    pub(crate) grid: &'a [Extent],
    pub(crate) time: T,
    pub(crate) steps: usize,
    pub(crate) scene: Option<&'a str>,
    pub(crate) states: &'a [S],
}

/// A writer that feeds a CRC-32 with everything it writes.
struct Hashing<W> {
    out: W,
    crc: crc32fast::Hasher,
}

impl<W: Write> Hashing<W> {
    fn put(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.crc.update(bytes);
        self.out.write_all(bytes)
    }
}

fn too_large(what: &str, n: usize) -> Error {
    Error::invalid_parameter(what, n, "too large for a checkpoint")
}

/// Writes a checkpoint atomically (see the module documentation).
pub(crate) fn write<T: Real, S: Vector<T>>(path: &Path, saved: &Saved<'_, T, S>) -> Result<()> {
    let names = saved.names.join(",");
    let scene = saved.scene.unwrap_or("");
    let components = u32::try_from(saved.names.len())
        .map_err(|_| too_large("state components", saved.names.len()))?;
    let names_len = u32::try_from(names.len()).map_err(|_| too_large("names", names.len()))?;
    debug_assert_eq!(saved.names.len(), S::LEN);
    write_atomically(path, |file| {
        let mut out = Hashing {
            out: file,
            crc: crc32fast::Hasher::new(),
        };
        out.put(&MAGIC)?;
        out.put(&VERSION.to_le_bytes())?;
        out.put(&(saved.grid.len() as u32).to_le_bytes())?;
        out.put(&components.to_le_bytes())?;
        out.put(&names_len.to_le_bytes())?;
        out.put(names.as_bytes())?;
        for e in saved.grid {
            out.put(&(e.cells as u64).to_le_bytes())?;
        }
        for e in saved.grid {
            out.put(&e.min.to_le_bytes())?;
            out.put(&e.max.to_le_bytes())?;
        }
        out.put(&saved.time.to_f64_lossy().to_le_bytes())?;
        out.put(&(saved.steps as u64).to_le_bytes())?;
        out.put(&(scene.len() as u64).to_le_bytes())?;
        out.put(scene.as_bytes())?;
        let mut buf = Vec::with_capacity(8 * S::LEN);
        for s in saved.states {
            buf.clear();
            for k in 0..S::LEN {
                buf.extend_from_slice(&s[k].to_f64_lossy().to_le_bytes());
            }
            out.put(&buf)?;
        }
        let crc = out.crc.finalize();
        out.out.write_all(&crc.to_le_bytes())?;
        Ok(())
    })
}

/// A checkpoint as read and checked for integrity (not yet against a simulation).
#[derive(Debug)]
pub(crate) struct Contents {
    path: PathBuf,
    names: String,
    components: usize,
    grid: Vec<Extent>,
    time: f64,
    steps: u64,
    scene: Option<String>,
    values: Vec<f64>,
}

/// What a driver restores.
pub(crate) struct Restored<T, S> {
    pub(crate) time: T,
    pub(crate) steps: usize,
    pub(crate) states: Vec<S>,
    pub(crate) scene: Option<String>,
}

/// Reads a checkpoint and checks its magic, version, length and checksum.
pub(crate) fn read(path: &Path) -> Result<Contents> {
    let bytes = std::fs::read(path)?;
    parse(&bytes)
        .map_err(|reason| Error::Checkpoint {
            path: path.to_path_buf(),
            reason,
        })
        .map(|mut c| {
            c.path = path.to_path_buf();
            c
        })
}

/// A cursor over the bytes of a file; every read is bounds-checked.
struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        match self.pos.checked_add(n) {
            Some(end) if end <= self.bytes.len() => {
                let s = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            _ => Err(format!(
                "truncated: the file ends after {} bytes, inside the header ({what})",
                self.bytes.len()
            )),
        }
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        self.array(what).map(u32::from_le_bytes)
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        self.array(what).map(u64::from_le_bytes)
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.array(what).map(f64::from_le_bytes)
    }

    /// A length field, which must fit in the bytes left.
    fn len(&mut self, value: u64, what: &str) -> Result<usize, String> {
        match usize::try_from(value) {
            Ok(n) if n <= self.bytes.len() - self.pos => Ok(n),
            _ => Err(format!(
                "truncated: the header declares {value} bytes of {what}, the file has {} left",
                self.bytes.len() - self.pos
            )),
        }
    }
}

fn parse(bytes: &[u8]) -> Result<Contents, String> {
    if bytes.len() < MAGIC.len() {
        return Err(if MAGIC.starts_with(bytes) {
            format!("truncated: the file has only {} bytes", bytes.len())
        } else {
            "not a checkpoint (wrong magic bytes)".into()
        });
    }
    if bytes[..MAGIC.len()] != MAGIC {
        return Err("not a checkpoint (wrong magic bytes)".into());
    }
    let mut c = Cursor {
        bytes,
        pos: MAGIC.len(),
    };
    let version = c.u32("version")?;
    if version != VERSION {
        return Err(format!(
            "format version {version} is not supported (this build reads version {VERSION})"
        ));
    }
    let dims = c.u32("dimensions")?;
    if !(dims == 1 || dims == 2) {
        return Err(format!("{dims} grid dimensions (must be 1 or 2)"));
    }
    let components = c.u32("state components")? as usize;
    if components == 0 {
        return Err("0 state components".into());
    }
    let names_len = c.u32("length of the state names")?;
    let names_len = c.len(names_len.into(), "state names")?;
    let names = c.take(names_len, "state names")?;
    let mut cells = Vec::new();
    for _ in 0..dims {
        let n = c.u64("cells")?;
        cells.push(usize::try_from(n).map_err(|_| format!("{n} cells is too many"))?);
    }
    let mut grid = Vec::new();
    for &n in &cells {
        let min = c.f64("grid extents")?;
        let max = c.f64("grid extents")?;
        grid.push(Extent { cells: n, min, max });
    }
    let time = c.f64("time")?;
    let steps = c.u64("steps")?;
    let scene_len = c.u64("length of the scene text")?;
    let scene_len = c.len(scene_len, "scene text")?;
    let scene = c.take(scene_len, "scene text")?;
    let values_len = cells
        .iter()
        .try_fold(components, |acc, &n| acc.checked_mul(n))
        .filter(|&v| {
            v.checked_mul(8)
                .and_then(|b| b.checked_add(c.pos + 4))
                .is_some()
        })
        .ok_or_else(|| "the header declares an impossibly large grid".to_string())?;
    let expected = c.pos + 8 * values_len + 4;
    if bytes.len() < expected {
        return Err(format!(
            "truncated: the file has {} bytes, its header declares {expected}",
            bytes.len()
        ));
    }
    if bytes.len() > expected {
        return Err(format!(
            "{} unexpected bytes after the checksum (the header declares {expected} bytes)",
            bytes.len() - expected
        ));
    }
    let body = &bytes[..expected - 4];
    let mut stored = [0; 4];
    stored.copy_from_slice(&bytes[expected - 4..]);
    let stored = u32::from_le_bytes(stored);
    let computed = crc32fast::hash(body);
    if stored != computed {
        return Err(format!(
            "corrupted: checksum mismatch (stored {stored:#010x}, computed {computed:#010x})"
        ));
    }
    let names = std::str::from_utf8(names)
        .map_err(|_| "the state names are not UTF-8".to_string())?
        .to_string();
    let scene = std::str::from_utf8(scene)
        .map_err(|_| "the scene text is not UTF-8".to_string())?
        .to_string();
    let values = bytes[c.pos..expected - 4]
        .chunks_exact(8)
        .map(|b| {
            let mut a = [0; 8];
            a.copy_from_slice(b);
            f64::from_le_bytes(a)
        })
        .collect();
    Ok(Contents {
        path: PathBuf::new(),
        names,
        components,
        grid,
        time,
        steps,
        scene: (!scene.is_empty()).then_some(scene),
        values,
    })
}

/// The error for a state restored from the checkpoint `path` that is not physical.
pub(crate) fn invalid_state(path: &Path, e: Error) -> Error {
    Error::Checkpoint {
        path: path.to_path_buf(),
        reason: format!("holds a state that is not physical: {e}"),
    }
}

/// `nx x ny cells on [a, b] x [c, d] m`.
fn describe(grid: &[Extent]) -> String {
    let cells: Vec<String> = grid.iter().map(|e| e.cells.to_string()).collect();
    let spans: Vec<String> = grid
        .iter()
        .map(|e| format!("[{}, {}]", e.min, e.max))
        .collect();
    format!("{} cells on {} m", cells.join(" x "), spans.join(" x "))
}

impl Contents {
    fn error(&self, reason: String) -> Error {
        Error::Checkpoint {
            path: self.path.clone(),
            reason,
        }
    }

    /// The error for a restored state that is not physical.
    pub(crate) fn invalid_state(&self, e: Error) -> Error {
        invalid_state(&self.path, e)
    }

    /// The contents, checked against the model's state components `names` and the
    /// simulation's `grid`.
    pub(crate) fn restore<T: Real, S: Vector<T>>(
        &self,
        names: &[&str],
        grid: &[Extent],
    ) -> Result<Restored<T, S>> {
        let dim = |n: usize| format!("{n}D");
        if self.grid.len() != grid.len() {
            return Err(self.error(format!(
                "checkpoint holds a {} grid, the simulation is {}",
                dim(self.grid.len()),
                dim(grid.len())
            )));
        }
        if self.components != names.len() || self.names != names.join(",") {
            return Err(self.error(format!(
                "checkpoint holds {} state components ({}), the model has {} ({})",
                self.components,
                self.names.replace(',', ", "),
                names.len(),
                names.join(", ")
            )));
        }
        if !self.grid.iter().zip(grid).all(|(a, b)| a.same(b)) {
            return Err(self.error(format!(
                "checkpoint grid has {}, the simulation's {}",
                describe(&self.grid),
                describe(grid)
            )));
        }
        if !(self.time.is_finite() && self.time >= 0.0) {
            return Err(self.error(format!(
                "time {:e} s is not a finite non-negative number",
                self.time
            )));
        }
        let steps = usize::try_from(self.steps)
            .map_err(|_| self.error(format!("{} steps is too many", self.steps)))?;
        let states = self
            .values
            .chunks_exact(self.components)
            .map(|v| {
                let mut s = S::zeros();
                for (k, &x) in v.iter().enumerate() {
                    s[k] = T::lit(x);
                }
                s
            })
            .collect();
        Ok(Restored {
            time: T::lit(self.time),
            steps,
            states,
            scene: self.scene.clone(),
        })
    }
}
