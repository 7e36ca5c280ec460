//! Running a scene: dispatch to the dimension and the model once, then a monomorphised
//! loop.

use super::build::{Domain, Scene, Setup, StateFields};
use super::spec::RiemannKind;
use crate::model::{Model, Profile};
use crate::output::{Field, ImageGrid, PvdSeries, write_profile_csv, write_vti_fields};
use crate::relax::{PressureRelaxation, Relaxation, ResidualSolidReset};
use crate::riemann::{Hll, Hllc, RiemannSolver};
use crate::scheme::{PlaneSimulation, Simulation, TimeStepping};
use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Time steps taken.
    pub steps: usize,
    /// Final time (s).
    pub time: f64,
    /// Wall-clock time of the time stepping (s), output excluded.
    pub wall_s: f64,
    /// `cells × steps / wall_s` (2D: cells `nx ny`).
    pub cell_updates_per_s: f64,
    /// Steps that succeeded only after a retry (`numerics.retries`,
    /// `numerics.first_order_retry`).
    pub recoveries: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

impl RunSummary {
    /// The machine-readable closing line:
    /// `summary: steps=<n> t=<s> wall_s=<s> cell_updates_per_s=<x> recoveries=<n>`.
    pub fn line(&self) -> String {
        format!(
            "summary: steps={} t={:e} wall_s={:.3} cell_updates_per_s={:.4e} recoveries={}",
            self.steps, self.time, self.wall_s, self.cell_updates_per_s, self.recoveries
        )
    }
}

/// One output of a 1D run: its time (s) and the profile (cell centre, values).
pub type Snapshot = (f64, Vec<(f64, Profile<f64>)>);

/// One output of a 2D run.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneSnapshot {
    /// Time (s).
    pub time: f64,
    /// The stored states of every cell (row-major, `x` fastest).
    pub states: StateFields,
    /// The mixture values of every cell (row-major, `x` fastest) and `sigma_yy` (Pa), as
    /// [`PlaneSimulation::profiles`] gives them: in the `x`-frame, `u`, `v` are the `x`,
    /// `y` velocities, `sigma11 = sigma_xx`, `sigma12 = sigma_xy`.
    pub profiles: Vec<(Profile<f64>, f64)>,
}

/// The names of the 2D fields written after the stored-state components (a name
/// already among those is not written twice: Euler's stored `rho` is the mixture
/// density).
pub const PLANE_FIELDS: [&str; 8] = [
    "alpha", "rho", "u", "v", "p", "sigma_xx", "sigma_yy", "sigma_xy",
];

impl PlaneSnapshot {
    /// The snapshot of `sim` now: what [`Scene::run`] writes at each output time, for a
    /// program that drives a [`PlaneSimulation`] itself (the impact examples do).
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`](crate::Error::NonPhysicalState) if a state does not
    /// convert to its mixture values.
    pub fn of<M, R, X>(sim: &PlaneSimulation<f64, M, R, X>) -> Result<Self>
    where
        M: Model<f64>,
        R: RiemannSolver<f64, M>,
        X: Relaxation<f64, M>,
    {
        Ok(PlaneSnapshot {
            time: sim.time(),
            states: StateFields::of::<M>(sim.states()),
            profiles: sim.profiles()?,
        })
    }

    /// The values of the field `name`, one of [`PLANE_FIELDS`], in every cell
    /// (row-major, `x` fastest); `None` for another name.
    pub fn field(&self, name: &str) -> Option<Vec<f64>> {
        let k = PLANE_FIELDS.iter().position(|&f| f == name)?;
        Some(self.field_at(k))
    }

    /// The values of `PLANE_FIELDS[k]` (`k` below its length) in every cell.
    fn field_at(&self, k: usize) -> Vec<f64> {
        type Derived = fn(&(Profile<f64>, f64)) -> f64;
        const DERIVED: [Derived; 8] = [
            |c| c.0.alpha,
            |c| c.0.rho,
            |c| c.0.u,
            |c| c.0.v,
            |c| c.0.p,
            |c| c.0.sigma11,
            |c| c.1,
            |c| c.0.sigma12,
        ];
        self.profiles.iter().map(DERIVED[k]).collect()
    }

    /// Writes the snapshot as a VTK image file on `image` (its cells must be the
    /// snapshot's): the stored-state components, then the [`PLANE_FIELDS`] not already
    /// among them, then the vector `velocity`. In axisymmetric geometry `x` is the axis
    /// and `y` the radius: `v` is the radial velocity, `sigma_yy` is `sigma_rr`.
    ///
    /// # Errors
    /// As [`write_vti_fields`](crate::output::write_vti_fields).
    pub fn write_vti(&self, path: &Path, image: &ImageGrid) -> Result<()> {
        let names = self.states.names;
        let values: Vec<(&str, Vec<f64>)> = PLANE_FIELDS
            .iter()
            .enumerate()
            .filter(|(_, name)| !names.contains(name))
            .map(|(k, name)| (*name, self.field_at(k)))
            .collect();
        let velocity: Vec<[f64; 2]> = self.profiles.iter().map(|c| [c.0.u, c.0.v]).collect();
        let mut fields: Vec<(&str, Field<'_>)> = names
            .iter()
            .zip(&self.states.values)
            .map(|(name, v)| (*name, Field::Scalar(v)))
            .collect();
        fields.extend(values.iter().map(|(name, v)| (*name, Field::Scalar(v))));
        fields.push(("velocity", Field::Vector(&velocity)));
        write_vti_fields(path, image, Some(self.time), &fields)
    }
}

/// The checkpoint [`Scene::run`] writes when a run breaks down.
const LAST_GOOD_CHECKPOINT: &str = "last_good_state.ckpt";

type Callback<'a, S> = &'a mut dyn FnMut(&S) -> Result<()>;

/// Builds the driver of one dimension for a model and runs it.
trait Launch {
    fn launch<M, R, X>(
        &mut self,
        scene: &Scene,
        model: M,
        riemann: R,
        relaxation: X,
        states: Vec<M::State>,
    ) -> Result<RunSummary>
    where
        M: Model<f64>,
        R: RiemannSolver<f64, M>,
        X: Relaxation<f64, M>;
}

/// A 1D run with its callbacks.
struct LineRun<'a> {
    progress: bool,
    /// Where to write a checkpoint of the last good state if the run breaks down.
    checkpoint: Option<&'a Path>,
    output: Callback<'a, Snapshot>,
    breakdown: Callback<'a, Snapshot>,
}

impl Launch for LineRun<'_> {
    fn launch<M, R, X>(
        &mut self,
        scene: &Scene,
        model: M,
        riemann: R,
        relaxation: X,
        states: Vec<M::State>,
    ) -> Result<RunSummary>
    where
        M: Model<f64>,
        R: RiemannSolver<f64, M>,
        X: Relaxation<f64, M>,
    {
        let Domain::Line { grid, settings } = &scene.domain else {
            return Err(scene.wrong_dimension());
        };
        let mut sim = Simulation::new(model, riemann, relaxation, *grid, *settings, states)?;
        sim.set_safety(scene.safety);
        let LineRun {
            progress,
            checkpoint,
            output,
            breakdown,
        } = self;
        scene.drive(
            sim,
            *progress,
            |s| output(&(s.time(), s.profiles()?)),
            |s| {
                if let Some(path) = checkpoint {
                    s.save_checkpoint(path, Some(&scene.text))?;
                }
                breakdown(&(s.time(), s.profiles()?))
            },
        )
    }
}

/// A 2D run with its callbacks.
struct PlaneRun<'a> {
    progress: bool,
    /// Where to write a checkpoint of the last good state if the run breaks down.
    checkpoint: Option<&'a Path>,
    output: Callback<'a, PlaneSnapshot>,
    breakdown: Callback<'a, PlaneSnapshot>,
}

impl Launch for PlaneRun<'_> {
    fn launch<M, R, X>(
        &mut self,
        scene: &Scene,
        model: M,
        riemann: R,
        relaxation: X,
        states: Vec<M::State>,
    ) -> Result<RunSummary>
    where
        M: Model<f64>,
        R: RiemannSolver<f64, M>,
        X: Relaxation<f64, M>,
    {
        let Domain::Plane { grid, settings, .. } = &scene.domain else {
            return Err(scene.wrong_dimension());
        };
        let mut sim = PlaneSimulation::new(model, riemann, relaxation, *grid, *settings, states)?;
        sim.set_safety(scene.safety);
        let PlaneRun {
            progress,
            checkpoint,
            output,
            breakdown,
        } = self;
        scene.drive(
            sim,
            *progress,
            |s| output(&PlaneSnapshot::of(s)?),
            |s| {
                if let Some(path) = checkpoint {
                    s.save_checkpoint(path, Some(&scene.text))?;
                }
                breakdown(&PlaneSnapshot::of(s)?)
            },
        )
    }
}

impl Scene {
    /// Runs a 1D scene, calling `on_output` at every output time with the profile, and
    /// `on_breakdown` with the last good state if the run stops on a non-physical state.
    /// `progress` shows a progress bar on a terminal (never when stderr is not one).
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`](crate::Error::NonPhysicalState) with cell and time if
    /// the run breaks down; the callbacks' errors; [`Error::Scene`] for a 2D scene (run
    /// it with [`Scene::simulate_plane`]).
    pub fn simulate(
        &self,
        progress: bool,
        mut on_output: impl FnMut(&Snapshot) -> Result<()>,
        mut on_breakdown: impl FnMut(&Snapshot) -> Result<()>,
    ) -> Result<RunSummary> {
        self.line_run(progress, None, &mut on_output, &mut on_breakdown)
    }

    fn line_run(
        &self,
        progress: bool,
        checkpoint: Option<&Path>,
        on_output: &mut dyn FnMut(&Snapshot) -> Result<()>,
        on_breakdown: &mut dyn FnMut(&Snapshot) -> Result<()>,
    ) -> Result<RunSummary> {
        self.dispatch(&mut LineRun {
            progress,
            checkpoint,
            output: on_output,
            breakdown: on_breakdown,
        })
    }

    /// Runs a 2D scene with the plane driver, calling `on_output` at every output time,
    /// and `on_breakdown` with the last good state if the run stops on a non-physical
    /// state. `progress` as for [`Scene::simulate`].
    ///
    /// # Errors
    /// [`Error::NonPhysicalState`](crate::Error::NonPhysicalState) with the cell `(i, j)`
    /// and time if the run breaks down; the callbacks' errors; [`Error::Scene`] for a 1D
    /// scene (run it with [`Scene::simulate`]).
    pub fn simulate_plane(
        &self,
        progress: bool,
        mut on_output: impl FnMut(&PlaneSnapshot) -> Result<()>,
        mut on_breakdown: impl FnMut(&PlaneSnapshot) -> Result<()>,
    ) -> Result<RunSummary> {
        self.plane_run(progress, None, &mut on_output, &mut on_breakdown)
    }

    fn plane_run(
        &self,
        progress: bool,
        checkpoint: Option<&Path>,
        on_output: &mut dyn FnMut(&PlaneSnapshot) -> Result<()>,
        on_breakdown: &mut dyn FnMut(&PlaneSnapshot) -> Result<()>,
    ) -> Result<RunSummary> {
        self.dispatch(&mut PlaneRun {
            progress,
            checkpoint,
            output: on_output,
            breakdown: on_breakdown,
        })
    }

    fn wrong_dimension(&self) -> Error {
        let message = if self.is_plane() {
            "a 2D scene (its domain has y): run it with Scene::simulate_plane or Scene::run"
        } else {
            "a 1D scene: run it with Scene::simulate or Scene::run"
        };
        Error::Scene {
            path: self.path.clone(),
            message: message.into(),
        }
    }

    /// The one dispatch: the model, its relaxations and the Riemann solver, then the
    /// launcher's monomorphised driver.
    fn dispatch(&self, launcher: &mut impl Launch) -> Result<RunSummary> {
        let pressure = PressureRelaxation {
            method: self.equilibrium,
        };
        macro_rules! go {
            ($model:expr, $states:expr, $relax:expr) => {
                match self.riemann {
                    RiemannKind::Hllc => {
                        launcher.launch(self, $model.clone(), Hllc, $relax, $states.clone())
                    }
                    RiemannKind::Hll => {
                        launcher.launch(self, $model.clone(), Hll, $relax, $states.clone())
                    }
                }
            };
        }
        match &self.setup {
            Setup::Euler(m, s) => go!(m, s, ()),
            Setup::TwoFluid(m, s) => go!(m, s, pressure),
            Setup::SolidFluid(m, s) => {
                let reset = ResidualSolidReset {
                    alpha_max: self.residual_reset,
                };
                go!(m, s, (reset, (self.plasticity, pressure)))
            }
        }
    }

    /// Runs the scene and writes its outputs into `out_dir` (created if missing).
    ///
    /// **1D**: one CSV profile per output time (`profile_<k>.csv`, columns of
    /// [`crate::output::PROFILE_COLUMNS`]) and, with the `plot` feature, `profiles.png`
    /// with every output time; if the run breaks down, the last good state is written to
    /// `last_good_state.csv`, and a checkpoint of it with the scene's text to
    /// `last_good_state.ckpt` ([`crate::checkpoint`]), before the error is returned.
    ///
    /// **2D**: one VTK ImageData file per output time (`fields_<k>.vti`: every
    /// stored-state component by [`Model::STATE_NAMES`], then [`PLANE_FIELDS`] and the
    /// vector `velocity`), the series `fields.pvd` (rewritten after each output, so
    /// ParaView can open it while the run goes on) and, with the `plot` feature, a colour
    /// map per output time of each field of `time.maps` (default the mixture density,
    /// `density_<k>.png`; another field `f`, `f_<k>.png`); if the run breaks
    /// down, the last good state is written to `last_good_state.vti`, and a checkpoint of
    /// it with the scene's text to `last_good_state.ckpt`, before the error is returned.
    ///
    /// # Errors
    /// As [`Scene::simulate`] / [`Scene::simulate_plane`], and
    /// [`Error::Io`](crate::Error::Io) for the files.
    pub fn run(&self, out_dir: &Path, progress: bool) -> Result<RunSummary> {
        std::fs::create_dir_all(out_dir)?;
        match &self.domain {
            Domain::Line { .. } => self.run_line(out_dir, progress),
            Domain::Plane { grid, extent, .. } => {
                let (nx, ny) = grid.cells();
                let origin = [extent[0][0], extent[1][0]];
                let image = ImageGrid::new(origin, [grid.x.dx(), grid.y.dx()], [nx, ny])?;
                self.run_plane(out_dir, progress, &image, *extent)
            }
        }
    }

    fn run_line(&self, out_dir: &Path, progress: bool) -> Result<RunSummary> {
        let mut snapshots: Vec<Snapshot> = Vec::new();
        let mut files = Vec::new();
        let checkpoint = out_dir.join(LAST_GOOD_CHECKPOINT);
        let mut summary = self.line_run(
            progress,
            Some(&checkpoint),
            &mut |snap| {
                let path = out_dir.join(format!("profile_{}.csv", snapshots.len()));
                write_profile_csv(&path, &snap.1)?;
                files.push(path);
                snapshots.push(snap.clone());
                Ok(())
            },
            &mut |snap| write_profile_csv(&out_dir.join("last_good_state.csv"), &snap.1),
        )?;
        #[cfg(feature = "plot")]
        {
            let path = out_dir.join("profiles.png");
            self.plot(&path, &snapshots)?;
            files.push(path);
        }
        summary.files = files;
        Ok(summary)
    }

    fn run_plane(
        &self,
        out_dir: &Path,
        progress: bool,
        image: &ImageGrid,
        extent: [[f64; 2]; 2],
    ) -> Result<RunSummary> {
        let mut series = PvdSeries::new(out_dir.join("fields.pvd"));
        let mut files = Vec::new();
        let checkpoint = out_dir.join(LAST_GOOD_CHECKPOINT);
        let mut summary = self.plane_run(
            progress,
            Some(&checkpoint),
            &mut |snap| {
                let k = series.len();
                let path = out_dir.join(format!("fields_{k}.vti"));
                snap.write_vti(&path, image)?;
                series.push(snap.time, &path)?;
                series.write()?;
                files.push(path);
                #[cfg(feature = "plot")]
                for &field in &self.maps {
                    let stem = if field == 1 {
                        "density"
                    } else {
                        PLANE_FIELDS[field]
                    };
                    let png = out_dir.join(format!("{stem}_{k}.png"));
                    self.field_map(&png, field, image, extent, snap)?;
                    files.push(png);
                }
                #[cfg(not(feature = "plot"))]
                let _ = extent;
                Ok(())
            },
            &mut |snap| snap.write_vti(&out_dir.join("last_good_state.vti"), image),
        )?;
        files.push(series.path().to_path_buf());
        summary.files = files;
        Ok(summary)
    }

    fn drive<S: TimeStepping<f64>>(
        &self,
        mut sim: S,
        progress: bool,
        mut output: impl FnMut(&S) -> Result<()>,
        mut breakdown: impl FnMut(&S) -> Result<()>,
    ) -> Result<RunSummary> {
        let mut bar = Progress::new(progress, self.t_end);
        let mut wall = 0.0;
        for &t_out in &self.outputs {
            let start = Instant::now();
            while sim.time() < t_out {
                if let Err(e) = sim.advance(t_out) {
                    bar.abandon();
                    breakdown(&sim)?;
                    return Err(e);
                }
                bar.update(sim.time(), sim.steps());
            }
            wall += start.elapsed().as_secs_f64();
            output(&sim)?;
        }
        bar.finish();
        let steps = sim.steps();
        Ok(RunSummary {
            steps,
            time: sim.time(),
            wall_s: wall,
            cell_updates_per_s: (steps * self.cells()) as f64 / wall.max(1e-12),
            recoveries: sim.recoveries(),
            files: Vec::new(),
        })
    }

    /// `PLANE_FIELDS[k]` of a 2D output as a colour map with its colour bar.
    #[cfg(feature = "plot")]
    fn field_map(
        &self,
        path: &Path,
        k: usize,
        image: &ImageGrid,
        extent: [[f64; 2]; 2],
        snap: &PlaneSnapshot,
    ) -> Result<()> {
        use crate::plot::{FieldMap, MapOptions, field_map_png};
        let values = snap.field_at(k);
        let label = [
            "alpha_s (or alpha_1)",
            "density (kg/m^3)",
            "u (m/s)",
            "v (m/s)",
            "p (Pa)",
            "sigma_xx (Pa)",
            "sigma_yy (Pa)",
            "sigma_xy (Pa)",
        ][k];
        let map = FieldMap {
            values: &values,
            cells: image.cells,
            x: extent[0],
            y: extent[1],
        };
        let name = match &self.path {
            Some(p) => p.display().to_string(),
            None => "scene".into(),
        };
        let title = format!(
            "{name} ({} model), t = {:.3e} s",
            self.model_name(),
            snap.time
        );
        let options = MapOptions {
            size: (900, 760),
            ..MapOptions::default()
        };
        field_map_png(path, &title, label, &map, &options)
    }

    #[cfg(feature = "plot")]
    fn plot(&self, path: &Path, snapshots: &[Snapshot]) -> Result<()> {
        use crate::plot::{Curve, Panel, profiles_png};
        type Field = fn(&Profile<f64>) -> f64;
        let fields: [(&str, Field); 6] = [
            ("density (kg/m^3)", |p| p.rho),
            ("pressure (Pa)", |p| p.p),
            ("normal velocity u (m/s)", |p| p.u),
            ("sigma_11 (Pa)", |p| p.sigma11),
            ("tangential velocity v (m/s)", |p| p.v),
            ("volume fraction alpha", |p| p.alpha),
        ];
        let columns: Vec<(Vec<f64>, Vec<Vec<f64>>)> = snapshots
            .iter()
            .map(|(_, rows)| {
                let x = rows.iter().map(|r| r.0).collect();
                let ys = fields
                    .iter()
                    .map(|(_, f)| rows.iter().map(|r| f(&r.1)).collect())
                    .collect();
                (x, ys)
            })
            .collect();
        let panels: Vec<Panel<'_>> = fields
            .iter()
            .enumerate()
            .map(|(k, (label, _))| Panel {
                y_label: (*label).to_string(),
                curves: snapshots
                    .iter()
                    .zip(&columns)
                    .map(|((t, _), (x, ys))| Curve {
                        label: format!("t = {t:.3e} s"),
                        x,
                        y: &ys[k],
                    })
                    .collect(),
            })
            .collect();
        let title = match &self.path {
            Some(p) => format!("{} ({} model)", p.display(), self.model_name()),
            None => format!("scene ({} model)", self.model_name()),
        };
        profiles_png(path, &title, "x (m)", &panels, (1400, 1500))
    }
}

/// A progress bar for a long run: time, step, elapsed and estimated time left, drawn on
/// stderr at most every 100 ms, and only when stderr is a terminal (indicatif hides it
/// otherwise).
#[derive(Debug)]
pub struct Progress {
    bar: indicatif::ProgressBar,
    t_end: f64,
    shown: Instant,
}

impl Progress {
    /// A bar for a run to `t_end` (s); `enabled = false` gives one that never draws.
    pub fn new(enabled: bool, t_end: f64) -> Self {
        let bar = if enabled {
            let bar = indicatif::ProgressBar::new(1000);
            let style = indicatif::ProgressStyle::with_template(
                "{bar:40} {percent:>3}%  {msg}  elapsed {elapsed}  left {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_message(format!("t = 0 of {t_end:.3e} s"));
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        Progress {
            bar,
            t_end,
            shown: Instant::now(),
        }
    }

    /// Shows the time (s) and step count, if 100 ms have passed since the last update.
    pub fn update(&mut self, time: f64, steps: usize) {
        if self.shown.elapsed() >= Duration::from_millis(100) {
            self.shown = Instant::now();
            self.bar
                .set_position((time / self.t_end * 1000.0).clamp(0.0, 1000.0) as u64);
            self.bar
                .set_message(format!("t = {time:.3e} s, step {steps}"));
        }
    }

    /// Removes the bar at the end of a run.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }

    /// Leaves the bar where it stopped (a run that broke down).
    pub fn abandon(&self) {
        self.bar.abandon();
    }
}
