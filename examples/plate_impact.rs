//! The paper's 2D plane case (Favrie & Gavrilyuk 2012, §6.2, Figs. 6–7; model spec
//! §8.2): a copper square projectile, 0.1 m wide, at 800 m/s hits a copper plate 0.5 m
//! long and 0.1 m thick across a 1 mm gap, in air, in a 0.7 m × 0.7 m box.
//!
//! ```text
//! cargo run --release --example plate_impact -- [--cells N] [--end T] [--out DIR]
//!     [--threads K] [--ghost-fluid swapped|off] [--retries N] [--first-order-retry]
//! ```
//!
//! The paper uses 700 × 700 cells (1 mm); `--cells` sets a coarser grid for quicker runs
//! (default 140, about a minute on 2 cores). `--ghost-fluid off` keeps only the
//! `sigma*_12 = 0` switch at solid–air faces, which conserves momentum and energy exactly
//! (the ghost fluid does not; `docs/validation.md` measures both). `--retries N` and
//! `--first-order-retry` set the driver's [`Safety`] policy: a step that fails is taken
//! again with the CFL number halved up to `N` times, then at first order. Output in `--out` (default `runs/plate_impact`): a density map
//! `density_<t>us.png` and a VTK file `fields_<k>.vti` at 83 µs, 280 µs, 495 µs and 1.1 ms
//! (the paper's times; those after `--end` are skipped), the series `fields.pvd` that
//! ParaView opens, and on the terminal, for each output time, the number of solid
//! pieces (connected regions of `alpha_s >= 1/2`, and of `alpha_s >= 0.9`), the share of
//! the projectile's momentum
//! that the material right of the initial contact plane carries, and the run's cost.
//!
//! The scene (layout, materials, numerics) is `examples/common/plate.rs`, shared with
//! `mpi_plate_impact`, its distributed run.

use std::path::{Path, PathBuf};
use std::time::Instant;

use solidfluid::Result;
use solidfluid::model::GhostFluid;
use solidfluid::output::PvdSeries;
use solidfluid::plot::{ColourScale, FieldMap, MapOptions, field_map_png};
use solidfluid::scheme::{Safety, TimeStepping};

#[path = "common/args.rs"]
mod args;
#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/fields.rs"]
mod fields;
use fields::write_fields;
#[path = "common/outputs.rs"]
mod outputs;
use outputs::run_to_outputs;
#[path = "common/plate.rs"]
mod plate;
use args::{Flags, unknown};
use copper_air::RHO_CU;
use plate::{CONTACT, SIDE, SPEED, Sim};

const TIMES: [f64; 4] = [83e-6, 280e-6, 495e-6, 1.1e-3];

struct Options {
    cells: usize,
    end: f64,
    out: PathBuf,
    threads: Option<usize>,
    ghost_fluid: Option<GhostFluid>,
    safety: Safety,
}

fn options() -> Result<Options> {
    let mut o = Options {
        cells: 140,
        end: 1.1e-3,
        out: PathBuf::from("runs/plate_impact"),
        threads: None,
        ghost_fluid: Some(GhostFluid::Swapped),
        safety: Safety::default(),
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.cells = flags.cells(&flag, 10)?,
            "--end" => o.end = flags.time(&flag)?,
            "--out" => o.out = PathBuf::from(flags.value(&flag)?),
            "--threads" => o.threads = Some(flags.cells(&flag, 1)?),
            "--retries" => {
                o.safety.halvings =
                    flags.parsed(&flag, |&n: &u32| n <= 10, "an integer in 0..=10")?
            }
            "--first-order-retry" => o.safety.first_order = true,
            "--ghost-fluid" => o.ghost_fluid = flags.ghost_fluid(&flag)?,
            other => {
                return Err(unknown(
                    other,
                    "--cells N, --end T, --out DIR, --threads K, --ghost-fluid swapped|off, --retries N or --first-order-retry",
                ));
            }
        }
    }
    Ok(o)
}

/// Number of connected regions (4-neighbours) of cells with `alpha_s >= level` and at
/// least `min_cells` cells.
fn pieces(alpha: &[f64], n: usize, level: f64, min_cells: usize) -> usize {
    let mut label = vec![false; alpha.len()];
    let mut count = 0;
    for start in 0..alpha.len() {
        if label[start] || alpha[start] < level {
            continue;
        }
        let (mut stack, mut size) = (vec![start], 0);
        label[start] = true;
        while let Some(c) = stack.pop() {
            size += 1;
            let (i, j) = (c % n, c / n);
            let mut visit = |d: usize| {
                if !label[d] && alpha[d] >= level {
                    label[d] = true;
                    stack.push(d);
                }
            };
            if i > 0 {
                visit(c - 1);
            }
            if i + 1 < n {
                visit(c + 1);
            }
            if j > 0 {
                visit(c - n);
            }
            if j + 1 < n {
                visit(c + n);
            }
        }
        if size >= min_cells {
            count += 1;
        }
    }
    count
}

fn write_output(sim: &Sim, out: &Path, k: usize, series: &mut PvdSeries) -> Result<()> {
    let n = sim.grid().x.cells();
    let snap = write_fields(sim, out, k, series)?;
    let rows = &snap.profiles;
    let rho: Vec<f64> = rows.iter().map(|c| c.0.rho).collect();
    let alpha: Vec<f64> = rows.iter().map(|c| c.0.alpha).collect();
    let t_us = sim.time() * 1e6;
    let map = FieldMap {
        values: &rho,
        cells: [n, n],
        x: [0.0, SIDE],
        y: [0.0, SIDE],
    };
    let options = MapOptions {
        scale: ColourScale::Linear {
            min: 0.0,
            max: 10_000.0,
        },
        contours: &[],
        size: (760, 640),
        ..MapOptions::default()
    };
    field_map_png(
        &out.join(format!("density_{t_us:.0}us.png")),
        &format!("Copper projectile on a plate, mixture density, t = {t_us:.0} µs ({n}×{n} cells)"),
        "rho (kg/m³)",
        &map,
        &options,
    )?;
    let p_proj = RHO_CU * 0.1 * 0.1 * SPEED;
    let g = sim.grid();
    let right: f64 = (0..rows.len())
        .filter(|&c| g.centre(c % n, c / n).0 > CONTACT)
        .map(|c| rows[c].0.rho * rows[c].0.u * g.cell_area())
        .sum();
    println!(
        "t = {t_us:7.1} us: solid pieces (at least 4 cells) {} at alpha_s >= 0.5, {} at 0.9; \
         momentum right of x = 0.30 m: {:.3} of the projectile's",
        pieces(&alpha, n, 0.5, 4),
        pieces(&alpha, n, 0.9, 4),
        right / p_proj
    );
    Ok(())
}

fn main() -> Result<()> {
    let o = options()?;
    std::fs::create_dir_all(&o.out)?;
    let mut sim = plate::scene(o.cells, o.threads, o.ghost_fluid)?.simulation()?;
    sim.set_safety(o.safety);
    let cells = o.cells * o.cells;
    println!(
        "plate impact: {0}×{0} cells ({1:.2} mm), to {2:.0} us",
        o.cells,
        SIDE / o.cells as f64 * 1e3,
        o.end * 1e6
    );
    let mut series = PvdSeries::new(o.out.join("fields.pvd"));
    let start = Instant::now();
    let stepping = run_to_outputs(&mut sim, &TIMES, o.end, &o.out, |sim, k, stepping| {
        write_output(sim, &o.out, k, &mut series)?;
        println!(
            "          {} steps, {:.1} s of stepping, {:.3e} cell-updates/s",
            sim.steps(),
            stepping,
            (cells * sim.steps()) as f64 / stepping
        );
        Ok(())
    })?;
    println!("steps that needed a retry: {}", sim.recoveries());
    println!(
        "summary: cells={cells} steps={} t={:e} wall_s={:.1} cell_updates_per_s={:.3e}",
        sim.steps(),
        sim.time(),
        start.elapsed().as_secs_f64(),
        (cells * sim.steps()) as f64 / stepping
    );
    Ok(())
}
