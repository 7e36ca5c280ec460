//! The speed–accuracy study: what each numerical knob costs and what it buys.
//!
//! ```text
//! cargo run --release --example speed_accuracy                 # the full study (about 7 min)
//! cargo run --release --example speed_accuracy -- --quick      # a reduced set (under a minute)
//! cargo run --release --example speed_accuracy -- --repeats 5 --out runs/speed_accuracy
//! cargo run --release --example speed_accuracy -- --update-doc docs/speed-accuracy.md
//! ```
//!
//! Options: `--quick` (smaller ladders and a 3200-cell Wilkins reference), `--repeats N`
//! (each point is the median wall time of `N` runs, default 3, taken in `N` passes over
//! the whole plan so that the machine's drift over minutes spreads over every point; a
//! point whose first run takes more than 10 s is run once), `--out DIR` (default `runs/speed_accuracy`),
//! `--update-doc FILE` (replace the block between the `speed_accuracy:begin` and
//! `speed_accuracy:end` markers of `FILE` with the generated tables).
//!
//! **Problems with an independent truth.**
//! - Toro's test 1 (Sod's tube, ideal gas, Euler model by default) and the water–air
//!   shock tube (water at 1 GPa on `[0, 0.7]`, air at 0.1 MPa; two-fluid model with
//!   pressure relaxation): the relative L1 error of the density against the exact
//!   Riemann solution ([`solidfluid::exact`]) at the cell centres,
//!   `sum |rho_i - rho(x_i)| / sum |rho(x_i)|`.
//! - Wilkins' flying plate (full solid–fluid model, residual-solid reset, plastic and
//!   pressure relaxation, sliding with the swapped ghost fluid, as `examples/wilkins.rs`):
//!   the relative L1 error of `sigma_11` at 1 us against a fine-grid reference run of the
//!   same scheme (12800 cells, 3200 with `--quick`; averaged onto the coarse cells, and
//!   cached in the output folder), and the relative errors of the plastic plateau
//!   (`sigma_11`, `u` at 0.5 us) and of the HEL (at 1 us) against the closed forms of the
//!   model spec §9.3, measured as `tests/wilkins.rs` does.
//! - The paper's Taylor bar (axisymmetric, full solid–fluid model, `examples/taylor_bar.rs`
//!   with the paper's settings, on 2 threads): the relative error of the final length `L1`
//!   (on the axis, when the rod is at rest) against the finest grid run, the paper's
//!   700 x 300 ([`TAYLOR_L1_REFERENCE`]; that run takes 14 to 18 minutes on the two cores,
//!   so the study does not repeat it), at 70 x 30 to 280 x 120 cells (70 x 30 with
//!   `--quick`), MUSCL and first order, and on 1 and 2 threads; with Taylor's yield
//!   strength from `X` by mass for reference (the input is 490 MPa).
//! - A 2D two-fluid gas explosion on 140 x 140 cells, on 1 and 2 threads: cost only.
//!
//! Every 2D point run on 2 threads is compared bit for bit with the same point on one
//! thread, where the plan has it (the column "identical to 1 thread").
//!
//! **Knobs**, each varied from the baseline HLLC, MUSCL–Hancock + minmod, CFL 0.8, residual
//! volume fraction 1e-6, `f64`, instantaneous plastic relaxation: resolution (100 to
//! 12800 cells, doubling), first order, the limiters, HLL, `f32`, the CFL number, the
//! residual volume fraction, the plastic-relaxation variant, and the model ("model only
//! what a scene requires": Sod's tube with `Euler`, `TwoFluid` and `SolidFluid`, the
//! water–air tube with `TwoFluid` and `SolidFluid`; the "solid" is then the left fluid's
//! stiffened gas with zero shear modulus and no yield strength, which the model allows).
//!
//! The wall time is taken with `Instant` around the time stepping only (not the set-up
//! and not the output of profiles; the Taylor bar's from the start to rest). Output: `results.csv` (every point: knobs, steps,
//! repeats, min/median/max wall time, cell-updates per second, errors, or the failure),
//! `tables.md` (the same as markdown, the recommendation table and the noise of the
//! repeats; the block pasted into `docs/speed-accuracy.md`) and `speed_accuracy.png`
//! (error against median wall time, log–log, one series per knob family).

use nalgebra::SVector;
use plotters::prelude::*;
use solidfluid::exact::{GasState, StiffenedGasRiemann};
use solidfluid::material::hugoniot::elastic_limit;
use solidfluid::model::{Euler, GhostFluid, Model, Profile, SolidFluid, TwoFluid, Wall};
use solidfluid::relax::{
    PlasticRelaxation, PlasticVariant, PressureRelaxation, Relaxation, ResidualSolidReset,
};
use solidfluid::riemann::{Hll, Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Settings, Simulation, Splitting, TimeStepping,
};
use solidfluid::shear::QuadraticShear;
use solidfluid::{Fluid, Real, Solid, StiffenedGas, presets};
use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/taylor.rs"]
mod taylor;

type Res<T> = std::result::Result<T, Box<dyn Error>>;

/// The baseline CFL number and residual volume fraction.
const CFL: f64 = 0.8;
const EPS: f64 = 1e-6;
/// A point whose first run takes longer than this (s) is not repeated.
const LONG_RUN: f64 = 10.0;
/// Target relative errors of the recommendation table.
const TARGETS: [f64; 5] = [1e-1, 3e-2, 1e-2, 3e-3, 1e-3];
/// Wilkins: initial pressure (Pa), impact plane (m), plate speed (m/s), times (s).
const P0: f64 = 1e5;
const XC: f64 = 0.01;
const U_PLATE: f64 = 800.0;
const T_PLATEAU: f64 = 0.5e-6;
const T_PROFILE: f64 = 1e-6;
/// Taylor bar: the final length `L1` at rest on the paper's 700 x 300 grid (m), the
/// finest run: `cargo run --release --example taylor_bar -- --cells 700 --threads 2`
/// (commits 6922c42 and 125e3ba, 2028 s and 1965 s, the same value; its summary line's
/// `L1_mm`, `docs/validation.md`). Rerun it after a change to the numerics and put its
/// value here.
const TAYLOR_L1_REFERENCE: f64 = 22.686e-3;
/// Taylor bar: a run that is not at rest by this time (s) fails.
const TAYLOR_END: f64 = 100e-6;
/// Markers of the generated block in the documentation.
const BEGIN: &str = "<!-- speed_accuracy:begin -->";
const END: &str = "<!-- speed_accuracy:end -->";
const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Problem {
    Toro1,
    WaterAir,
    Wilkins,
    TaylorBar,
    Explosion,
}

impl Problem {
    fn name(self) -> &'static str {
        match self {
            Problem::Toro1 => "Toro 1 (Sod)",
            Problem::WaterAir => "water-air tube",
            Problem::Wilkins => "Wilkins' plate",
            Problem::TaylorBar => "Taylor bar",
            Problem::Explosion => "2D gas explosion 140x140",
        }
    }

    fn error_name(self) -> &'static str {
        match self {
            Problem::Toro1 | Problem::WaterAir => "rel. L1(rho) vs exact",
            Problem::Wilkins => "rel. L1(sigma11) at 1 us vs fine grid",
            Problem::TaylorBar => "rel. error of L1 at rest vs 700x300",
            Problem::Explosion => "-",
        }
    }
}

/// A Riemann problem on `[0, 1]` with its exact solution's data.
#[derive(Debug, Clone, Copy)]
struct Tube {
    left: GasState,
    right: GasState,
    /// `(gamma, p_inf)` of the left and right fluids.
    eos: [(f64, f64); 2],
    x0: f64,
    t: f64,
}

fn tube(problem: Problem) -> Tube {
    let gas = |rho, p| GasState { rho, u: 0.0, p };
    match problem {
        Problem::Toro1 => Tube {
            left: gas(1.0, 1.0),
            right: gas(0.125, 0.1),
            eos: [(1.4, 0.0); 2],
            x0: 0.5,
            t: 0.25,
        },
        _ => Tube {
            left: gas(1000.0, 1e9),
            right: gas(50.0, 1e5),
            eos: [(4.4, 6e8), (1.4, 0.0)],
            x0: 0.7,
            t: 240e-6,
        },
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Solver {
    Hllc,
    Hll,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Precision {
    F64,
    F32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ModelKind {
    Euler,
    TwoFluid,
    SolidFluid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Plastic {
    Instantaneous,
    /// The closed form (25) with `tau0 = 1e-15` s (the instantaneous limit).
    SmallStrain,
    /// Integration of (20), `tau0 = 1e-15` s, `n = 1`.
    Ode,
}

/// One point's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Knobs {
    cells: usize,
    reconstruction: Reconstruction,
    solver: Solver,
    cfl: f64,
    eps: f64,
    precision: Precision,
    model: ModelKind,
    plastic: Plastic,
    threads: usize,
}

impl Knobs {
    fn baseline(problem: Problem, cells: usize) -> Self {
        let taylor = problem == Problem::TaylorBar;
        Knobs {
            cells,
            reconstruction: Reconstruction::Muscl(Limiter::Minmod),
            solver: Solver::Hllc,
            cfl: CFL,
            eps: if taylor { 1e-4 } else { EPS },
            precision: Precision::F64,
            model: match problem {
                Problem::Toro1 => ModelKind::Euler,
                Problem::WaterAir | Problem::Explosion => ModelKind::TwoFluid,
                Problem::Wilkins | Problem::TaylorBar => ModelKind::SolidFluid,
            },
            plastic: Plastic::Instantaneous,
            threads: if taylor { 2 } else { 1 },
        }
    }

    fn reconstruction_name(&self) -> &'static str {
        match self.reconstruction {
            Reconstruction::FirstOrder => "1st order",
            Reconstruction::Muscl(Limiter::Minmod) => "MUSCL minmod",
            Reconstruction::Muscl(Limiter::VanLeer) => "MUSCL van Leer",
            Reconstruction::Muscl(Limiter::MonotonizedCentral) => "MUSCL MC",
        }
    }

    /// The settings, in short, for the tables.
    fn label(&self, problem: Problem) -> String {
        let solver = match self.solver {
            Solver::Hllc => "HLLC",
            Solver::Hll => "HLL",
        };
        let precision = match self.precision {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        };
        let mut s = format!(
            "{}, {solver}, CFL {}, {precision}, {:?}",
            self.reconstruction_name(),
            self.cfl,
            self.model
        );
        if problem != Problem::Toro1 || self.model != ModelKind::Euler {
            write!(s, ", eps {:.0e}", self.eps).unwrap();
        }
        if problem == Problem::Wilkins {
            s.push_str(match self.plastic {
                Plastic::Instantaneous => ", instantaneous",
                Plastic::SmallStrain => ", small strain",
                Plastic::Ode => ", ode",
            });
        }
        if problem == Problem::TaylorBar {
            let radial = taylor::Setup::paper(self.cells).radial_cells();
            write!(s, ", {}x{radial}", self.cells).unwrap();
        }
        if matches!(problem, Problem::Explosion | Problem::TaylorBar) {
            write!(s, ", {} thread(s)", self.threads).unwrap();
        }
        s
    }
}

/// A cell's values in `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    x: f64,
    rho: f64,
    u: f64,
    sigma11: f64,
}

/// One timed run: the profiles at the requested times, the time-stepping wall time and
/// the cell updates (cells times steps).
struct Outcome {
    snapshots: Vec<Vec<Sample>>,
    wall: f64,
    cell_steps: usize,
    /// The final stored states, for the bit-for-bit comparison of the 2D runs.
    states: Vec<f64>,
    /// Taylor bar: `L1` (m) and Taylor's `sigma_Y` with `X` by mass (Pa), at rest.
    lengths: Option<(f64, f64)>,
}

fn samples<T: Real>(profiles: &[(T, Profile<T>)]) -> Vec<Sample> {
    profiles
        .iter()
        .map(|(x, p)| Sample {
            x: x.to_f64_lossy(),
            rho: p.rho.to_f64_lossy(),
            u: p.u.to_f64_lossy(),
            sigma11: p.sigma11.to_f64_lossy(),
        })
        .collect()
}

/// Runs a 1D simulation to each of `stops` (s), timing the steps only.
fn run_1d<T: Real, M: Model<T>, R: RiemannSolver<T, M>, X: Relaxation<T, M>>(
    (model, riemann, relax): (M, R, X),
    grid: Grid<T>,
    knobs: &Knobs,
    states: Vec<M::State>,
    stops: &[f64],
) -> Res<Outcome> {
    let settings = Settings {
        reconstruction: knobs.reconstruction,
        cfl: T::lit(knobs.cfl),
        boundaries: [Boundary::Transmissive; 2],
    };
    let mut sim = Simulation::new(model, riemann, relax, grid, settings, states)?;
    let mut wall = 0.0;
    let mut snapshots = Vec::new();
    for &t in stops {
        let start = Instant::now();
        sim.run_until(T::lit(t))?;
        wall += start.elapsed().as_secs_f64();
        snapshots.push(samples(&sim.profiles()?));
    }
    Ok(Outcome {
        snapshots,
        wall,
        cell_steps: sim.steps() * grid.cells(),
        states: Vec::new(),
        lengths: None,
    })
}

/// [`run_1d`] with the Riemann solver of `knobs`.
fn with_solver<T: Real, M: Model<T>, X: Relaxation<T, M>>(
    (model, relax): (M, X),
    grid: Grid<T>,
    knobs: &Knobs,
    states: Vec<M::State>,
    stops: &[f64],
) -> Res<Outcome> {
    match knobs.solver {
        Solver::Hllc => run_1d((model, Hllc, relax), grid, knobs, states, stops),
        Solver::Hll => run_1d((model, Hll, relax), grid, knobs, states, stops),
    }
}

/// The states of cells `0..n` of `grid`: `left` where `x < x0`, `right` elsewhere.
fn split<T: Real, S: Copy>(grid: &Grid<T>, x0: f64, left: S, right: S) -> Vec<S> {
    (0..grid.cells())
        .map(|i| {
            if grid.centre(i).to_f64_lossy() < x0 {
                left
            } else {
                right
            }
        })
        .collect()
}

/// A shock tube with the model and scalar of `knobs`. The left fluid is phase 1 (or the
/// zero-shear "solid"), the right fluid phase 2, each with a residual fraction `eps`.
fn run_tube<T: Real>(tb: &Tube, k: &Knobs) -> Res<Outcome> {
    let lit = T::lit;
    let grid = Grid::new(T::zero(), T::one(), k.cells)?;
    let [(gl, pl), (gr, pr)] = tb.eos;
    let (eos_l, eos_r) = (
        StiffenedGas::new(lit(gl), lit(pl))?,
        StiffenedGas::new(lit(gr), lit(pr))?,
    );
    let (l, r, z, one) = (tb.left, tb.right, T::zero(), T::one());
    let stops = [tb.t];
    match k.model {
        ModelKind::Euler => {
            if tb.eos[0] != tb.eos[1] {
                return Err("the Euler model holds one fluid only".into());
            }
            let model = Euler::new(eos_l);
            let state = |g: &GasState| -> Res<_> {
                let w = SVector::from([lit(g.rho), lit(g.u), z, lit(g.p)]);
                Ok(model.state(&model.local(&w)?))
            };
            let states = split(&grid, tb.x0, state(&l)?, state(&r)?);
            with_solver((model, ()), grid, k, states, &stops)
        }
        ModelKind::TwoFluid => {
            let model = TwoFluid::new(eos_l, eos_r);
            let state = |g: &GasState, a: f64| -> Res<_> {
                let (u, p) = (lit(g.u), lit(g.p));
                let w = SVector::from([lit(a), lit(l.rho), lit(r.rho), u, z, p, p]);
                Ok(model.state(&model.local(&w)?))
            };
            let states = split(&grid, tb.x0, state(&l, 1.0 - k.eps)?, state(&r, k.eps)?);
            let relax = PressureRelaxation::default();
            with_solver((model, relax), grid, k, states, &stops)
        }
        ModelKind::SolidFluid => {
            let shear = QuadraticShear::new(z, lit(l.rho))?;
            let solid = Solid::new(eos_l, shear, None)?;
            let model = SolidFluid::new(solid, Fluid::new(eos_r));
            let state = |g: &GasState, a: f64| -> Res<_> {
                let (u, p) = (lit(g.u), lit(g.p));
                let w = SVector::from([
                    lit(a),
                    lit(l.rho),
                    lit(r.rho),
                    u,
                    z,
                    p,
                    p,
                    one,
                    z,
                    z,
                    one,
                    one,
                ]);
                Ok(model.state(&model.local(&w)?))
            };
            let states = split(&grid, tb.x0, state(&l, 1.0 - k.eps)?, state(&r, k.eps)?);
            let relax = PressureRelaxation::default();
            with_solver((model, relax), grid, k, states, &stops)
        }
    }
}

/// Wilkins' plate (the setup of `examples/wilkins.rs`), profiles at 0.5 and 1 us.
fn run_wilkins<T: Real>(k: &Knobs) -> Res<Outcome> {
    let lit = T::lit;
    let model = SolidFluid::new(presets::aluminium_wilkins::<T>(), presets::air::<T>())
        .with_sliding(lit(0.5), Some(GhostFluid::Swapped))?;
    let grid = Grid::new(T::zero(), lit(0.05), k.cells)?;
    let (z, one) = (T::zero(), T::one());
    let state = |alpha: f64, u: f64| -> Res<_> {
        let w = SVector::from([
            lit(alpha),
            lit(2700.0),
            lit(1.2),
            lit(u),
            z,
            lit(P0),
            lit(P0),
            one,
            z,
            z,
            one,
            one,
        ]);
        Ok(model.state(&model.local(&w)?))
    };
    let (air, plate, target) = (
        state(k.eps, 0.0)?,
        state(1.0 - k.eps, U_PLATE)?,
        state(1.0 - k.eps, 0.0)?,
    );
    let states = (0..k.cells)
        .map(|i| match grid.centre(i).to_f64_lossy() {
            x if x < 0.005 => air,
            x if x < XC => plate,
            _ => target,
        })
        .collect();
    let tau0 = lit(1e-15);
    let plastic = PlasticRelaxation::new(match k.plastic {
        Plastic::Instantaneous => PlasticVariant::Instantaneous,
        Plastic::SmallStrain => PlasticVariant::SmallStrain { tau0 },
        Plastic::Ode => PlasticVariant::Ode {
            tau0,
            exponent: one,
        },
    })?;
    let relax = (
        ResidualSolidReset {
            alpha_max: lit(0.01),
        },
        (plastic, PressureRelaxation::default()),
    );
    with_solver((model, relax), grid, k, states, &[T_PLATEAU, T_PROFILE])
}

/// The 2D two-fluid gas explosion of `benches/plane.rs`: `steps` steps on 140 x 140 cells.
fn run_explosion(k: &Knobs, steps: usize) -> Res<Outcome> {
    let air: Fluid = presets::air();
    let model = TwoFluid::new(StiffenedGas::new(1.6, 0.0)?, *air.eos());
    let axis = Grid::new(-1.0, 1.0, k.cells)?;
    let grid = Grid2::new(axis, axis);
    let (a, p) = (1.0 - k.eps, 1.0);
    let inside = model.state(&model.local(&SVector::from([a, 1.0, 0.125, 0.0, 0.0, p, p]))?);
    let (a, p) = (k.eps, 0.1);
    let outside = model.state(&model.local(&SVector::from([a, 1.0, 0.125, 0.0, 0.0, p, p]))?);
    let states = (0..grid.len())
        .map(|n| {
            let (x, y) = grid.centre(n % k.cells, n / k.cells);
            if x * x + y * y < 0.16 {
                inside
            } else {
                outside
            }
        })
        .collect();
    let settings = PlaneSettings {
        reconstruction: k.reconstruction,
        cfl: k.cfl,
        boundaries: PlaneBoundaries::all(Boundary::Wall(Wall::Slip)),
        splitting: Splitting::Alternating,
        threads: Some(k.threads),
        geometry: Geometry::Planar,
    };
    let relax = PressureRelaxation::default();
    let mut sim = PlaneSimulation::new(model, Hllc, relax, grid, settings, states)?;
    let start = Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let wall = start.elapsed().as_secs_f64();
    Ok(Outcome {
        snapshots: Vec::new(),
        wall,
        cell_steps: steps * grid.len(),
        states: sim
            .states()
            .iter()
            .flat_map(|s| s.iter().copied())
            .collect(),
        lengths: None,
    })
}

/// The Taylor bar with the paper's settings but for the cells, the reconstruction and the
/// threads of `k`, from the start until the rod is at rest (its solid's mean axial
/// velocity below 5 m/s); `L1` and `sigma_Y` measured there.
fn run_taylor(k: &Knobs) -> Res<Outcome> {
    let setup = taylor::Setup {
        threads: Some(k.threads),
        reconstruction: k.reconstruction,
        ..taylor::Setup::paper(k.cells)
    };
    let mut sim = setup.simulation()?;
    let m0 = taylor::initial_column_mass(sim.grid(), sim.states());
    let start = Instant::now();
    loop {
        if taylor::solid_velocity(&sim).abs() < taylor::REST {
            break;
        }
        if sim.time() >= TAYLOR_END {
            return Err(format!("not at rest by {:.0} us", TAYLOR_END * 1e6).into());
        }
        sim.advance(TAYLOR_END)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let m = taylor::Measures::new(
        sim.grid(),
        sim.states(),
        &taylor::mixture_density(&sim)?,
        m0,
    );
    Ok(Outcome {
        snapshots: Vec::new(),
        wall,
        cell_steps: sim.steps() * sim.grid().len(),
        states: sim
            .states()
            .iter()
            .flat_map(|s| s.iter().copied())
            .collect(),
        lengths: Some((m.l1, m.sigma_mass())),
    })
}

/// Relative L1 distance `sum |a_i - b_i| / sum |b_i|` (equal cell widths).
fn relative_l1(a: impl Iterator<Item = f64>, b: impl Iterator<Item = f64>) -> f64 {
    let (diff, norm) = a.zip(b).fold((0.0, 0.0), |(d, n), (x, y)| {
        (d + (x - y).abs(), n + y.abs())
    });
    diff / norm
}

/// The relative L1 density error of a tube's profile against the exact solution.
fn tube_error(tb: &Tube, rows: &[Sample]) -> Res<f64> {
    let [(gl, pl), (gr, pr)] = tb.eos;
    let exact = StiffenedGasRiemann::new(tb.left, gl, pl, tb.right, gr, pr)?;
    let xs: Vec<f64> = rows.iter().map(|r| r.x).collect();
    let truth = exact.profile(tb.x0, tb.t, &xs);
    Ok(relative_l1(
        rows.iter().map(|r| r.rho),
        truth.iter().map(|s| s.rho),
    ))
}

/// The means of `fine` over consecutive groups of `fine.len() / cells` values.
fn coarsen(fine: &[f64], cells: usize) -> Option<Vec<f64>> {
    let ratio = fine.len() / cells;
    (ratio * cells == fine.len())
        .then(|| {
            fine.chunks(ratio)
                .map(|c| c.iter().sum::<f64>() / ratio as f64)
                .collect()
        })
        .filter(|_| ratio > 0)
}

/// The closed forms of spec §9.3 for Wilkins' plate: `(sigma_11 of the HEL, sigma_11 of
/// the plastic plateau)`, from the HEL state and the stiffened-gas Hugoniot in
/// `P = -sigma_11` with `p'_inf = p_inf - 2 sigma_Y/(3 gamma)`. The plateau velocity is
/// `U_PLATE/2` by symmetry.
fn wilkins_truth() -> Res<(f64, f64)> {
    let al: Solid = presets::aluminium_wilkins();
    let hel = elastic_limit(&al, P0)?.shock;
    let gamma = al.eos().gamma();
    let sy = al
        .yield_strength()
        .ok_or("aluminium has a yield strength")?;
    let shifted = -hel.sigma11 + al.eos().p_inf() - 2.0 * sy / (3.0 * gamma);
    let du = 0.5 * U_PLATE - hel.particle_velocity;
    let a = 2.0 / ((gamma + 1.0) * hel.density);
    let b = shifted * (gamma - 1.0) / (gamma + 1.0);
    let jump = (du * du + (du.powi(4) + 4.0 * a * du * du * (shifted + b)).sqrt()) / (2.0 * a);
    Ok((hel.sigma11, hel.sigma11 - jump))
}

/// Scanning from cell `from` by `dir`, where `sigma_11` first falls to `level`
/// (interpolated between cell centres).
fn front(rows: &[Sample], from: usize, dir: isize, level: f64) -> Option<f64> {
    let mut i = from as isize;
    while i - dir >= 0 && ((i - dir) as usize) < rows.len() && (i as usize) < rows.len() {
        let (p, q) = (rows[(i - dir) as usize], rows[i as usize]);
        if q.sigma11 <= level {
            return Some(p.x + (level - p.sigma11) / (q.sigma11 - p.sigma11) * (q.x - p.x));
        }
        i += dir;
    }
    None
}

/// The precursor and plastic fronts running right (`dir = -1`, scanning from the right
/// end) or left (`dir = 1`).
fn fronts(rows: &[Sample], dir: isize, (hel, plateau): (f64, f64)) -> Option<(f64, f64)> {
    let start = if dir < 0 { rows.len() - 2 } else { 1 };
    let precursor = front(rows, start, dir, 0.5 * (hel - P0))?;
    let at = rows.iter().position(|r| r.x >= precursor)?;
    let plastic = front(rows, at, dir, 0.5 * (hel + plateau))?;
    Some((precursor, plastic))
}

/// The mean of `f` over the cells with centres in `[a, b]` (at least 2 cells).
fn window(rows: &[Sample], a: f64, b: f64, f: fn(&Sample) -> f64) -> Option<f64> {
    let v: Vec<f64> = rows
        .iter()
        .filter(|r| r.x >= a && r.x <= b)
        .map(f)
        .collect();
    (v.len() >= 2).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Relative errors of the plateau `sigma_11` and `u` at 0.5 us and of the HEL at 1 us.
fn wilkins_measures(half: &[Sample], one: &[Sample]) -> Res<[Option<f64>; 3]> {
    let truth = wilkins_truth()?;
    let rel = |m: f64, e: f64| ((m - e) / e).abs();
    let plateau = || -> Option<(f64, f64)> {
        let (_, right) = fronts(half, -1, truth)?;
        let (_, left) = fronts(half, 1, truth)?;
        let (centre, half_width) = (XC + 0.5 * U_PLATE * T_PLATEAU, 0.25 * (right - left));
        let (a, b) = (centre - half_width, centre + half_width);
        Some((
            window(half, a, b, |r| r.sigma11)?,
            window(half, a, b, |r| r.u)?,
        ))
    };
    let hel = || -> Option<f64> {
        let (el, pl) = fronts(one, -1, truth)?;
        let gap = el - pl;
        window(one, pl + 0.25 * gap, el - 0.25 * gap, |r| r.sigma11)
    };
    let p = plateau();
    Ok([
        p.map(|p| rel(p.0, truth.1)),
        p.map(|p| rel(p.1, 0.5 * U_PLATE)),
        hel().map(|h| rel(h, truth.0)),
    ])
}

/// The Wilkins reference `sigma_11` profile at 1 us on `cells` cells (baseline settings),
/// read from `dir` or computed and written there.
fn wilkins_reference(dir: &Path, cells: usize) -> Res<Vec<f64>> {
    let path = dir.join(format!("wilkins_reference_{cells}.csv"));
    let header = format!(
        "# Wilkins sigma11 (Pa) at 1 us: {}, {cells} cells",
        Knobs::baseline(Problem::Wilkins, cells).label(Problem::Wilkins)
    );
    if let Ok(text) = std::fs::read_to_string(&path) {
        let mut lines = text.lines();
        if lines.next() == Some(header.as_str()) {
            let values: std::result::Result<Vec<f64>, _> = lines.map(str::parse).collect();
            if let Ok(v) = values
                .map_err(|_| ())
                .and_then(|v| if v.len() == cells { Ok(v) } else { Err(()) })
            {
                println!("Wilkins reference: {} (cached)", path.display());
                return Ok(v);
            }
        }
    }
    println!("Wilkins reference: computing {cells} cells ...");
    let run = run_wilkins::<f64>(&Knobs::baseline(Problem::Wilkins, cells))?;
    let values: Vec<f64> = run.snapshots[1].iter().map(|r| r.sigma11).collect();
    let mut text = header + "\n";
    for v in &values {
        writeln!(text, "{v:?}").unwrap();
    }
    std::fs::write(&path, text)?;
    println!(
        "Wilkins reference: {:.1} s, written to {}",
        run.wall,
        path.display()
    );
    Ok(values)
}

/// What one point measured.
#[derive(Debug, Clone)]
struct Measured {
    /// Wall times of the repeats (s), sorted.
    walls: Vec<f64>,
    cell_steps: usize,
    error: Option<f64>,
    /// Wilkins: plateau `sigma_11`, plateau `u`, HEL; Taylor bar: `L1` (mm), `sigma_Y`
    /// (MPa); the 2D problems end with "identical to 1 thread" (1 or 0; `None` until
    /// [`compare_threads`] has compared).
    extra: Vec<Option<f64>>,
    /// The final states of a 2D run.
    states: Vec<f64>,
}

impl Measured {
    fn median(&self) -> f64 {
        self.walls[self.walls.len() / 2]
    }

    fn rate(&self) -> f64 {
        self.cell_steps as f64 / self.median()
    }
}

/// One point of the study.
struct Point {
    problem: Problem,
    families: Vec<&'static str>,
    knobs: Knobs,
    result: std::result::Result<Measured, String>,
}

/// One timed run of a point.
fn run_once(problem: Problem, k: &Knobs, explosion_steps: usize) -> Res<Outcome> {
    match (problem, k.precision) {
        (Problem::Wilkins, Precision::F64) => run_wilkins::<f64>(k),
        (Problem::Wilkins, Precision::F32) => run_wilkins::<f32>(k),
        (Problem::Explosion, _) => run_explosion(k, explosion_steps),
        (Problem::TaylorBar, _) => run_taylor(k),
        (_, Precision::F64) => run_tube::<f64>(&tube(problem), k),
        (_, Precision::F32) => run_tube::<f32>(&tube(problem), k),
    }
}

/// Runs a point once and measures its error; [`repeat_short_points`] adds the repeats.
fn measure(
    problem: Problem,
    k: &Knobs,
    reference: &[f64],
    explosion_steps: usize,
) -> Res<Measured> {
    let first = run_once(problem, k, explosion_steps)?;
    let walls = vec![first.wall];
    let (error, extra) = match problem {
        Problem::Toro1 | Problem::WaterAir => (
            Some(tube_error(&tube(problem), &first.snapshots[0])?),
            vec![],
        ),
        Problem::Wilkins => {
            let one = &first.snapshots[1];
            let coarse =
                coarsen(reference, one.len()).ok_or("grid does not divide the reference")?;
            let error = relative_l1(one.iter().map(|r| r.sigma11), coarse.into_iter());
            let extra = wilkins_measures(&first.snapshots[0], one)?;
            (Some(error), extra.to_vec())
        }
        Problem::TaylorBar => {
            let (l1, sigma) = first.lengths.ok_or("no lengths measured")?;
            let error = (l1 - TAYLOR_L1_REFERENCE).abs() / TAYLOR_L1_REFERENCE;
            (Some(error), vec![Some(l1 * 1e3), Some(sigma * 1e-6), None])
        }
        Problem::Explosion => (None, vec![None]),
    };
    Ok(Measured {
        walls,
        cell_steps: first.cell_steps,
        error,
        extra,
        states: first.states,
    })
}

/// Runs every measured point whose first run took at most [`LONG_RUN`] again, in
/// `repeats - 1` passes over the whole plan, so that each median is taken over runs
/// minutes apart: the machine's speed drifts by tens of per cent over minutes, and
/// repeats run back to back would carry that drift into the comparison of one knob
/// family, run at one time, with another run at another. A repeat that fails (the
/// runs are deterministic, so it should not) fails its point.
fn repeat_short_points(points: &mut [Point], repeats: usize, explosion_steps: usize) {
    for pass in 1..repeats {
        println!("repeats: pass {} of {}", pass + 1, repeats);
        for p in points.iter_mut() {
            let Ok(m) = &mut p.result else { continue };
            if m.walls[0] > LONG_RUN {
                continue;
            }
            match run_once(p.problem, &p.knobs, explosion_steps) {
                Ok(run) => m.walls.push(run.wall),
                Err(e) => p.result = Err(format!("repeat failed: {e}").replace('|', "/")),
            }
        }
    }
    for p in points.iter_mut() {
        if let Ok(m) = &mut p.result {
            m.walls.sort_by(f64::total_cmp);
        }
    }
}

/// Sets the last extra of every 2D point on more than one thread: whether its final
/// states are bit for bit those of the same point on one thread (where the plan has it).
fn compare_threads(points: &mut [Point]) {
    for i in 0..points.len() {
        let (problem, knobs) = (points[i].problem, points[i].knobs);
        let two_d = matches!(problem, Problem::Explosion | Problem::TaylorBar);
        if !two_d || knobs.threads < 2 {
            continue;
        }
        let single = Knobs {
            threads: 1,
            ..knobs
        };
        let twin = points
            .iter()
            .find(|q| q.problem == problem && q.knobs == single)
            .and_then(|q| q.result.as_ref().ok());
        let same = match (twin, &points[i].result) {
            (Some(a), Ok(b)) => {
                a.states.len() == b.states.len()
                    && a.states
                        .iter()
                        .zip(&b.states)
                        .all(|(x, y)| x.to_bits() == y.to_bits())
            }
            _ => continue,
        };
        if let Some(last) = points[i]
            .result
            .as_mut()
            .ok()
            .and_then(|m| m.extra.last_mut())
        {
            *last = Some(if same { 1.0 } else { 0.0 });
        }
    }
}

/// The study's plan: problem, knob family and settings of every point.
fn plan(quick: bool) -> Vec<(Problem, &'static str, Knobs)> {
    let ladder = |top: usize| -> Vec<usize> {
        std::iter::successors(Some(100), |n| Some(n * 2))
            .take_while(|&n| n <= top)
            .collect()
    };
    // Finest grids: (baseline ladders, other ladders) per problem; single knobs at `at`.
    let (tube_top, tube_knobs, wilkins_top, wilkins_knobs, at) = if quick {
        (800, 400, 800, 400, 200)
    } else {
        (12800, 1600, 6400, 1600, 800)
    };
    let mut out = Vec::new();
    for problem in [Problem::Toro1, Problem::WaterAir, Problem::Wilkins] {
        let (top, knobs_top) = if problem == Problem::Wilkins {
            (wilkins_top, wilkins_knobs)
        } else {
            (tube_top, tube_knobs)
        };
        let base = |cells| Knobs::baseline(problem, cells);
        let mut series = |family: &'static str, top: usize, f: &dyn Fn(&mut Knobs)| {
            for n in ladder(top) {
                let mut k = base(n);
                f(&mut k);
                out.push((problem, family, k));
            }
        };
        series("MUSCL minmod (baseline)", top, &|_| {});
        series("1st order", top, &|k| {
            k.reconstruction = Reconstruction::FirstOrder
        });
        series("MUSCL van Leer", knobs_top, &|k| {
            k.reconstruction = Reconstruction::Muscl(Limiter::VanLeer)
        });
        series("MUSCL MC", knobs_top, &|k| {
            k.reconstruction = Reconstruction::Muscl(Limiter::MonotonizedCentral)
        });
        series("HLL", knobs_top, &|k| k.solver = Solver::Hll);
        series("f32", knobs_top, &|k| k.precision = Precision::F32);
        match problem {
            Problem::Toro1 => {
                series("model TwoFluid", knobs_top, &|k| {
                    k.model = ModelKind::TwoFluid
                });
                series("model SolidFluid", knobs_top, &|k| {
                    k.model = ModelKind::SolidFluid
                });
            }
            Problem::WaterAir => series("model SolidFluid", knobs_top, &|k| {
                k.model = ModelKind::SolidFluid
            }),
            _ => {
                series("plastic small_strain", knobs_top, &|k| {
                    k.plastic = Plastic::SmallStrain
                });
                series("plastic ode", knobs_top, &|k| k.plastic = Plastic::Ode);
            }
        }
        for cfl in [0.4, 0.6, 0.8, 0.9] {
            out.push((problem, "CFL", Knobs { cfl, ..base(at) }));
        }
        if problem != Problem::Toro1 {
            for eps in [1e-2, 1e-4, 1e-6, 1e-8] {
                out.push((problem, "residual fraction", Knobs { eps, ..base(at) }));
            }
        }
    }
    // The Taylor bar: resolution at both orders, and threads at `threads_at`.
    let (taylor_ladder, threads_at): (&[usize], usize) = if quick {
        (&[70], 70)
    } else {
        (&[70, 140, 280], 140)
    };
    let taylor = |cells| Knobs::baseline(Problem::TaylorBar, cells);
    for &n in taylor_ladder {
        out.push((Problem::TaylorBar, "MUSCL minmod (baseline)", taylor(n)));
    }
    for &n in taylor_ladder {
        let k = Knobs {
            reconstruction: Reconstruction::FirstOrder,
            ..taylor(n)
        };
        out.push((Problem::TaylorBar, "1st order", k));
    }
    for threads in [1, 2] {
        let k = Knobs {
            threads,
            ..taylor(threads_at)
        };
        out.push((Problem::TaylorBar, "threads", k));
    }
    for threads in [1, 2] {
        let k = Knobs {
            threads,
            ..Knobs::baseline(Problem::Explosion, 140)
        };
        out.push((Problem::Explosion, "threads", k));
    }
    out
}

/// Options of the command line.
struct Options {
    quick: bool,
    repeats: usize,
    out: PathBuf,
    doc: Option<PathBuf>,
}

fn options() -> Res<Options> {
    let mut o = Options {
        quick: false,
        repeats: 3,
        out: PathBuf::from("runs/speed_accuracy"),
        doc: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--quick" => o.quick = true,
            "--repeats" => o.repeats = value()?.parse::<usize>()?.max(1),
            "--out" => o.out = PathBuf::from(value()?),
            "--update-doc" => o.doc = Some(PathBuf::from(value()?)),
            _ => return Err(format!("unknown option {a}").into()),
        }
    }
    Ok(o)
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn main() -> Res<()> {
    let o = options()?;
    std::fs::create_dir_all(&o.out)?;
    let start = Instant::now();
    let load_before = load();
    let ref_cells = if o.quick { 3200 } else { 12800 };
    let reference = wilkins_reference(&o.out, ref_cells)?;
    let explosion_steps = if o.quick { 10 } else { 40 };
    let mut points: Vec<Point> = Vec::new();
    let mut families: Vec<&str> = Vec::new();
    for (problem, family, knobs) in plan(o.quick) {
        if !families.contains(&family) {
            families.push(family);
        }
        if let Some(p) = points
            .iter_mut()
            .find(|p| p.problem == problem && p.knobs == knobs)
        {
            p.families.push(family);
            continue;
        }
        let result = measure(problem, &knobs, &reference, explosion_steps)
            .map_err(|e| e.to_string().replace('|', "/"));
        match &result {
            Ok(m) => println!(
                "{:>24} | {:<60} | {:>5} cells | {:8.3} s | {:6.2} M/s | error {}",
                problem.name(),
                knobs.label(problem),
                knobs.cells,
                m.median(),
                m.rate() * 1e-6,
                m.error.map_or("-".into(), |e| format!("{e:.3e}"))
            ),
            Err(e) => println!(
                "{:>24} | {:<60} | {:>5} cells | failed: {e}",
                problem.name(),
                knobs.label(problem),
                knobs.cells
            ),
        }
        points.push(Point {
            problem,
            families: vec![family],
            knobs,
            result,
        });
    }
    repeat_short_points(&mut points, o.repeats, explosion_steps);
    compare_threads(&mut points);
    let total = start.elapsed().as_secs_f64();
    let context = format!(
        "{} mode, {} repeats, {} thread(s) available; load average {load_before} before, {} after; \
         the whole study took {total:.0} s; Wilkins reference {ref_cells} cells; Taylor bar \
         reference L1 = {:.3} mm (700x300)",
        if o.quick { "quick" } else { "full" },
        o.repeats,
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        load(),
        TAYLOR_L1_REFERENCE * 1e3
    );
    std::fs::write(o.out.join("results.csv"), csv(&points))?;
    let tables = tables(&points, &context);
    std::fs::write(o.out.join("tables.md"), &tables)?;
    plot(&o.out.join("speed_accuracy.png"), &points, &families)?;
    println!("\n{tables}");
    if let Some(doc) = &o.doc {
        update_doc(doc, &tables)?;
        println!("updated {}", doc.display());
    }
    println!("output in {}", o.out.display());
    Ok(())
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.3e}"))
}

fn csv(points: &[Point]) -> String {
    let mut s = String::from(
        "problem,families,reconstruction,solver,cfl,eps,precision,model,plastic,threads,cells,\
         cell_steps,repeats,wall_min_s,wall_median_s,wall_max_s,cell_updates_per_s,error_name,\
         error,extra_1,extra_2,extra_3,failure\n",
    );
    for p in points {
        let k = &p.knobs;
        write!(
            s,
            "{},{},{},{:?},{},{:e},{:?},{:?},{:?},{},{},",
            p.problem.name(),
            p.families.join("; "),
            k.reconstruction_name(),
            k.solver,
            k.cfl,
            k.eps,
            k.precision,
            k.model,
            k.plastic,
            k.threads,
            k.cells
        )
        .unwrap();
        match &p.result {
            Ok(m) => {
                let extra: Vec<String> = (0..3)
                    .map(|i| fmt_opt(m.extra.get(i).copied().flatten()))
                    .collect();
                writeln!(
                    s,
                    "{},{},{:e},{:e},{:e},{:e},{},{},{},",
                    m.cell_steps,
                    m.walls.len(),
                    m.walls[0],
                    m.median(),
                    m.walls[m.walls.len() - 1],
                    m.rate(),
                    p.problem.error_name(),
                    fmt_opt(m.error),
                    extra.join(",")
                )
                .unwrap();
            }
            Err(e) => writeln!(s, ",,,,,,,,,,,\"{}\"", e.replace('"', "'")).unwrap(),
        }
    }
    s
}

/// The markdown tables: every point by problem, the recommendations and the noise.
fn tables(points: &[Point], context: &str) -> String {
    let mut s = format!("Measured: {context}.\n\n");
    for problem in [
        Problem::Toro1,
        Problem::WaterAir,
        Problem::Wilkins,
        Problem::TaylorBar,
        Problem::Explosion,
    ] {
        let extra = match problem {
            Problem::Wilkins => " plateau sigma11 | plateau u | HEL |",
            Problem::TaylorBar => " L1 (mm) | sigma_Y, X by mass (MPa) | identical to 1 thread |",
            Problem::Explosion => " identical to 1 thread |",
            _ => "",
        };
        writeln!(
            s,
            "### {}\n\nerror: {}\n\n| family | settings | cells | runs | wall min / median / max (s) | M cell-updates/s | error |{extra}\n|---|---|---|---|---|---|---|{}",
            problem.name(),
            problem.error_name(),
            "---|".repeat(extra.matches('|').count())
        )
        .unwrap();
        for p in points.iter().filter(|p| p.problem == problem) {
            write!(
                s,
                "| {} | {} | {} |",
                p.families.join(", "),
                p.knobs.label(problem),
                p.knobs.cells
            )
            .unwrap();
            match &p.result {
                Ok(m) => {
                    write!(
                        s,
                        " {} | {:.3} / {:.3} / {:.3} | {:.2} | {} |",
                        m.walls.len(),
                        m.walls[0],
                        m.median(),
                        m.walls[m.walls.len() - 1],
                        m.rate() * 1e-6,
                        fmt_opt(m.error)
                    )
                    .unwrap();
                    let last = m.extra.len().saturating_sub(1);
                    for (i, e) in m.extra.iter().enumerate() {
                        let two_d = matches!(problem, Problem::Explosion | Problem::TaylorBar);
                        match (problem, e) {
                            (_, Some(v)) if two_d && i == last => {
                                write!(s, " {} |", if *v > 0.5 { "yes" } else { "no" })
                            }
                            (Problem::TaylorBar, Some(v)) if i == 0 => write!(s, " {v:.3} |"),
                            (Problem::TaylorBar, Some(v)) => write!(s, " {v:.0} |"),
                            _ => write!(s, " {} |", fmt_opt(*e)),
                        }
                        .unwrap();
                    }
                    s.push('\n');
                }
                Err(e) => writeln!(
                    s,
                    " failed: {e} |{}",
                    " |".repeat(3 + extra.matches('|').count())
                )
                .unwrap(),
            }
        }
        s.push('\n');
    }
    s.push_str(&recommendations(points));
    s.push_str(&noise(points));
    s
}

/// For each problem and target error, the cheapest point (median wall time) reaching it.
fn recommendations(points: &[Point]) -> String {
    let mut s = String::from(
        "### Recommendations: the cheapest settings measured that reach each target\n\n\
         | problem | target | settings | cells | error | median wall (s) |\n|---|---|---|---|---|---|\n",
    );
    for problem in [
        Problem::Toro1,
        Problem::WaterAir,
        Problem::Wilkins,
        Problem::TaylorBar,
    ] {
        for target in TARGETS {
            let best = points
                .iter()
                .filter(|p| p.problem == problem)
                .filter_map(|p| p.result.as_ref().ok().map(|m| (p, m)))
                .filter(|(_, m)| m.error.is_some_and(|e| e <= target))
                .min_by(|a, b| a.1.median().total_cmp(&b.1.median()));
            match best {
                Some((p, m)) => writeln!(
                    s,
                    "| {} | {target:.0e} | {} | {} | {} | {:.3} |",
                    problem.name(),
                    p.knobs.label(problem),
                    p.knobs.cells,
                    fmt_opt(m.error),
                    m.median()
                ),
                None => writeln!(
                    s,
                    "| {} | {target:.0e} | not reached by any point | | | |",
                    problem.name()
                ),
            }
            .unwrap();
        }
    }
    s.push('\n');
    s
}

/// The spread of the repeats, `(max - min)/median`, over the points run more than once.
fn noise(points: &[Point]) -> String {
    let mut spreads: Vec<f64> = points
        .iter()
        .filter_map(|p| p.result.as_ref().ok())
        .filter(|m| m.walls.len() > 1 && m.median() > 0.0)
        .map(|m| (m.walls[m.walls.len() - 1] - m.walls[0]) / m.median())
        .collect();
    spreads.sort_by(f64::total_cmp);
    match spreads.len() {
        0 => "Noise: no point was repeated.\n".into(),
        n => format!(
            "Noise of the repeats, (max - min)/median over the {n} repeated points: \
             median {:.1}%, 90th percentile {:.1}%, largest {:.1}%.\n",
            100.0 * spreads[n / 2],
            100.0 * spreads[(9 * n) / 10],
            100.0 * spreads[n - 1]
        ),
    }
}

/// Replaces the generated block of `doc` with `tables`.
fn update_doc(doc: &Path, tables: &str) -> Res<()> {
    let text = std::fs::read_to_string(doc)?;
    let (a, b) = match (text.find(BEGIN), text.find(END)) {
        (Some(a), Some(b)) if a < b => (a + BEGIN.len(), b),
        _ => return Err(format!("{} has no {BEGIN} ... {END} block", doc.display()).into()),
    };
    let updated = format!("{}\n{tables}\n{}", &text[..a], &text[b..]);
    std::fs::write(doc, updated)?;
    Ok(())
}

/// Error against median wall time, log–log, one panel per problem with an error and one
/// series per knob family (in the order of `families`).
fn plot(path: &Path, points: &[Point], families: &[&str]) -> Res<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "the bundled font could not be loaded")?;
    let root = BitMapBackend::new(path, (1280, 960)).into_drawing_area();
    root.fill(&WHITE)?;
    let problems = [
        Problem::Toro1,
        Problem::WaterAir,
        Problem::Wilkins,
        Problem::TaylorBar,
    ];
    for (area, problem) in root.split_evenly((2, 2)).iter().zip(problems) {
        let mut data: Vec<(usize, f64, f64)> = Vec::new();
        for p in points.iter().filter(|p| p.problem == problem) {
            let Ok(m) = &p.result else { continue };
            let Some(e) = m.error.filter(|e| *e > 0.0 && e.is_finite()) else {
                continue;
            };
            for f in &p.families {
                if let Some(i) = families.iter().position(|g| g == f) {
                    data.push((i, m.median(), e));
                }
            }
        }
        if data.is_empty() {
            continue;
        }
        let range = |f: fn(&(usize, f64, f64)) -> f64| {
            let (lo, hi) = data
                .iter()
                .map(f)
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            (lo / 1.5)..(hi * 1.5)
        };
        let mut chart = ChartBuilder::on(area)
            .caption(problem.name(), ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(range(|d| d.1).log_scale(), range(|d| d.2).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("median wall time (s)")
            .y_desc(problem.error_name())
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 13))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()?;
        for (i, name) in families.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            let series: Vec<(f64, f64)> = data
                .iter()
                .filter(|d| d.0 == i)
                .map(|d| (d.1, d.2))
                .collect();
            if series.is_empty() {
                continue;
            }
            chart.draw_series(LineSeries::new(series.clone(), colour.stroke_width(1)))?;
            chart
                .draw_series(series.iter().map(|&p| Circle::new(p, 3, colour.filled())))?
                .label(*name)
                .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact solution has zero error against itself, and the first-order error on
    /// Sod's tube falls by a factor of about 1.6 from 100 to 200 cells (order 0.6–0.8).
    #[test]
    fn tube_error_is_zero_for_the_truth_and_falls_with_first_order_refinement() {
        let tb = tube(Problem::Toro1);
        let [(gl, pl), (gr, pr)] = tb.eos;
        let exact = StiffenedGasRiemann::new(tb.left, gl, pl, tb.right, gr, pr).unwrap();
        let xs: Vec<f64> = (0..100).map(|i| (i as f64 + 0.5) / 100.0).collect();
        let rows: Vec<Sample> = xs
            .iter()
            .zip(exact.profile(tb.x0, tb.t, &xs))
            .map(|(&x, s)| Sample {
                x,
                rho: s.rho,
                u: s.u,
                sigma11: -s.p,
            })
            .collect();
        assert_eq!(tube_error(&tb, &rows).unwrap(), 0.0);
        let error = |cells| {
            let k = Knobs {
                reconstruction: Reconstruction::FirstOrder,
                ..Knobs::baseline(Problem::Toro1, cells)
            };
            tube_error(&tb, &run_tube::<f64>(&tb, &k).unwrap().snapshots[0]).unwrap()
        };
        let ratio = error(100) / error(200);
        assert!((1.3..2.1).contains(&ratio), "ratio {ratio}");
    }

    /// Averaging onto a coarse grid keeps a linear profile's cell means; a grid that does
    /// not divide the fine one is refused.
    #[test]
    fn coarsening_averages_whole_groups() {
        let fine: Vec<f64> = (0..8).map(|i| i as f64).collect();
        assert_eq!(coarsen(&fine, 2), Some(vec![1.5, 5.5]));
        assert_eq!(coarsen(&fine, 3), None);
        assert_eq!(coarsen(&fine, 16), None);
        assert_eq!(
            relative_l1([1.0, 3.0].into_iter(), [2.0, 2.0].into_iter()),
            0.5
        );
    }

    /// A point on 2 threads is identical to 1 thread only when its final states are those
    /// of the same point on one thread bit for bit (`-0.0` differs from `0.0`); a point
    /// without a one-thread twin, the one-thread point itself and 1D points are not
    /// compared.
    #[test]
    fn threads_are_compared_bit_for_bit_with_the_one_thread_point() {
        let point = |threads, cells, states: &[f64]| Point {
            problem: Problem::TaylorBar,
            families: vec!["threads"],
            knobs: Knobs {
                threads,
                ..Knobs::baseline(Problem::TaylorBar, cells)
            },
            result: Ok(Measured {
                walls: vec![1.0],
                cell_steps: 1,
                error: None,
                extra: vec![Some(22.0), None],
                states: states.to_vec(),
            }),
        };
        let verdict = |p: &Point| *p.result.as_ref().unwrap().extra.last().unwrap();
        let mut points = vec![
            point(1, 70, &[1.0, 0.0]),
            point(2, 70, &[1.0, 0.0]),
            point(2, 140, &[1.0, 0.0]),
        ];
        compare_threads(&mut points);
        assert_eq!(verdict(&points[0]), None);
        assert_eq!(verdict(&points[1]), Some(1.0));
        assert_eq!(verdict(&points[2]), None);
        for other in [[1.0, -0.0], [1.0 + f64::EPSILON, 0.0]] {
            let mut points = vec![point(1, 70, &[1.0, 0.0]), point(2, 70, &other)];
            compare_threads(&mut points);
            assert_eq!(verdict(&points[1]), Some(0.0), "{other:?}");
        }
        // A 1D problem's last extra (Wilkins' HEL) is not a thread verdict.
        let mut points = vec![point(1, 70, &[1.0]), point(2, 70, &[1.0])];
        for p in &mut points {
            p.problem = Problem::Wilkins;
        }
        compare_threads(&mut points);
        assert_eq!(verdict(&points[1]), None);
    }

    /// The closed forms reproduce the table of spec §9.3 (HEL -636.3 MPa, plateau
    /// sigma11 -6.223 GPa).
    #[test]
    fn wilkins_closed_forms_match_the_spec_table() {
        let (hel, plateau) = wilkins_truth().unwrap();
        assert!((hel + 636.3e6).abs() < 0.1e6, "HEL {hel}");
        assert!((plateau + 6.223e9).abs() < 1e6, "plateau {plateau}");
    }
}
