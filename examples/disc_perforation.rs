//! The paper's perforation of a disc (Favrie & Gavrilyuk 2012, §6.4, Figs. 11–12; model
//! spec §8.4), axisymmetric: a copper cylinder 0.1 m long and 0.1 m in diameter hits a
//! copper disc 1.2 m in diameter and 0.1 m thick at 800 m/s, across a 1 mm gap, in air.
//!
//! ```text
//! cargo run --release --example disc_perforation -- [--cells N] [--end T] [--threads K]
//!     [--out DIR]
//! ```
//!
//! Domain `x` (axial) in [0, 0.7] m, `r` in [0, 0.7] m on `N × N` cells (`--cells`, the
//! paper's 700 by default: 1 mm cells; that run takes hours, use `--cells 70` to 175 for a
//! look). Layout (spec §8.4; the paper gives no positions): projectile `x` in
//! [0.10, 0.20] m, `r` < 0.05 m, `u = +800` m/s; disc `x` in [0.201, 0.301] m, `r` < 0.6 m.
//! Copper with `sigma_Y = 600 MPa` (instantaneous plastic relaxation), air 1 kg/m3, 1e5 Pa,
//! residual volume fractions 1e-4; MUSCL–Hancock (minmod), HLLC, CFL 0.8, alternating
//! splitting, sliding with the swapped ghost fluid. The axis is the symmetry (slip-wall)
//! boundary, the other sides are transmissive. Cut cells take the area fraction they are
//! covered by, with the mass-weighted velocity.
//!
//! Writes `density_<t>ms.png` and `fields_<k>.vti` (series `fields.pvd`) at 0, 1.5 and
//! 3 ms (those before `--end`, default 3 ms) into `--out` (default
//! `runs/disc_perforation`), and reports at each time whether the disc is perforated: the
//! connected solid region (`alpha_s >= 1/2`, 4-neighbours) that holds the disc's outer
//! part (the cell at `x = 0.251` m, `r = 0.4` m) no longer reaches the axis region
//! `r < 0.05` m (the projectile's radius), i.e. a hole separates the ring from the axis.

use std::path::{Path, PathBuf};
use std::time::Instant;

use solidfluid::geometry::{Shape, coverage};
use solidfluid::model::{GhostFluid, SolidFluid, Wall};
use solidfluid::output::PvdSeries;
use solidfluid::plot::{ColourScale, FieldMap, MapOptions, field_map_png};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, Reconstruction,
    Splitting, TimeStepping,
};
use solidfluid::{Fluid, Result, Solid, presets};

#[path = "common/args.rs"]
mod args;
#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/fields.rs"]
mod fields;
#[path = "common/outputs.rs"]
mod outputs;
use args::{Flags, unknown};
use copper_air::{Scene, Sim, cell};
use fields::write_fields;
use outputs::run_to_outputs;

const SIDE: f64 = 0.7;
const EPS: f64 = 1e-4;
const SPEED: f64 = 800.0;
const PROJECTILE_R: f64 = 0.05;
const RING: (f64, f64) = (0.251, 0.4);
const TIMES: [f64; 3] = [0.0, 1.5e-3, 3e-3];

struct Options {
    cells: usize,
    end: f64,
    out: PathBuf,
    threads: Option<usize>,
}

fn options() -> Result<Options> {
    let mut o = Options {
        cells: 700,
        end: 3e-3,
        out: PathBuf::from("runs/disc_perforation"),
        threads: None,
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.cells = flags.cells(&flag, 14)?,
            "--end" => o.end = flags.time(&flag)?,
            "--out" => o.out = PathBuf::from(flags.value(&flag)?),
            "--threads" => o.threads = Some(flags.cells(&flag, 1)?),
            other => {
                return Err(unknown(
                    other,
                    "--cells N, --end T, --out DIR or --threads K",
                ));
            }
        }
    }
    Ok(o)
}

fn simulation(o: &Options) -> Result<Sim> {
    let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT)?;
    let air: Fluid = presets::air();
    let model = SolidFluid::new(cu, air).with_sliding(0.5, Some(GhostFluid::Swapped))?;
    let n = o.cells;
    let axis = Grid::new(0.0, SIDE, n)?;
    let grid = Grid2::new(axis, axis);
    let h = [axis.dx(), axis.dx()];
    let projectile = Shape::rectangle([0.10, 0.20], [0.0, PROJECTILE_R])?;
    let disc = Shape::rectangle([0.201, 0.301], [0.0, 0.6])?;
    let fp = coverage(&projectile, [0.0, 0.0], h, [n, n], 4)?;
    let fd = coverage(&disc, [0.0, 0.0], h, [n, n], 4)?;
    let states = fp
        .iter()
        .zip(&fd)
        .map(|(&a, &b)| cell(&model, a + b, a, SPEED, EPS))
        .collect::<Result<Vec<_>>>()?;
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries {
            x: [Boundary::Transmissive; 2],
            y: [Boundary::Wall(Wall::Slip), Boundary::Transmissive],
        },
        splitting: Splitting::Alternating,
        threads: o.threads,
        geometry: Geometry::Axisymmetric,
    };
    Scene {
        model,
        grid,
        settings,
        states,
    }
    .simulation()
}

/// Whether the solid region (`alpha_s >= 1/2`, 4-neighbours) holding the disc's outer
/// part avoids every cell with `r < PROJECTILE_R`; `None` if that cell is no longer solid.
fn perforated(sim: &Sim, alpha: &[f64]) -> Option<bool> {
    let g = sim.grid();
    let (nx, ny) = g.cells();
    let cell = |x: f64, dx: f64| (x / dx) as usize;
    let start = cell(RING.0, g.x.dx()) + nx * cell(RING.1, g.y.dx());
    if alpha[start] < 0.5 {
        return None;
    }
    let mut seen = vec![false; alpha.len()];
    let mut stack = vec![start];
    seen[start] = true;
    while let Some(c) = stack.pop() {
        let (i, j) = (c % nx, c / nx);
        if g.y.centre(j) < PROJECTILE_R {
            return Some(false);
        }
        let neighbours = [
            (i > 0).then(|| c - 1),
            (i + 1 < nx).then(|| c + 1),
            (j > 0).then(|| c - nx),
            (j + 1 < ny).then(|| c + nx),
        ];
        for d in neighbours.into_iter().flatten() {
            if !seen[d] && alpha[d] >= 0.5 {
                seen[d] = true;
                stack.push(d);
            }
        }
    }
    Some(true)
}

fn write_output(sim: &Sim, out: &Path, k: usize, series: &mut PvdSeries) -> Result<()> {
    let g = *sim.grid();
    let (nx, ny) = g.cells();
    let snap = write_fields(sim, out, k, series)?;
    let rho: Vec<f64> = snap.profiles.iter().map(|c| c.0.rho).collect();
    let alpha: Vec<f64> = snap.profiles.iter().map(|c| c.0.alpha).collect();
    let t_ms = sim.time() * 1e3;
    field_map_png(
        &out.join(format!("density_{t_ms:.1}ms.png")),
        &format!("Disc perforation, mixture density, t = {t_ms:.1} ms ({nx}×{ny} cells)"),
        "rho (kg/m³)",
        &FieldMap {
            values: &rho,
            cells: [nx, ny],
            x: [0.0, SIDE],
            y: [0.0, SIDE],
        },
        &MapOptions {
            scale: ColourScale::Linear {
                min: 0.0,
                max: 10_000.0,
            },
            contours: &[],
            axis_labels: ["x, axial (m)", "r (m)"],
            size: (760, 640),
        },
    )?;
    let verdict = match perforated(sim, &alpha) {
        Some(true) => "perforated (the disc's ring is separated from the axis)",
        Some(false) => "not perforated (the disc's ring still reaches the axis)",
        None => "undecided (the probe cell of the ring is no longer solid)",
    };
    println!("t = {t_ms:4.2} ms: {verdict}");
    Ok(())
}

fn main() -> Result<()> {
    let o = options()?;
    std::fs::create_dir_all(&o.out)?;
    let mut sim = simulation(&o)?;
    let n = o.cells;
    println!(
        "disc perforation: {n}×{n} cells ({:.1} mm), to {:.2} ms",
        SIDE / n as f64 * 1e3,
        o.end * 1e3
    );
    let mut series = PvdSeries::new(o.out.join("fields.pvd"));
    let start = Instant::now();
    run_to_outputs(&mut sim, &TIMES, o.end, &o.out, |sim, k, _| {
        write_output(sim, &o.out, k, &mut series)
    })?;
    let wall_s = start.elapsed().as_secs_f64();
    println!(
        "summary: cells={} steps={} t={:e} wall_s={wall_s:.1} cell_updates_per_s={:.3e}",
        n * n,
        sim.steps(),
        sim.time(),
        (n * n * sim.steps()) as f64 / wall_s
    );
    Ok(())
}
