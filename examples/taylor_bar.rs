//! The paper's Taylor bar (Favrie & Gavrilyuk 2012, §6.3, Figs. 8–10; model spec §8.3),
//! axisymmetric: a copper rod 32.4 mm long and 6.4 mm in diameter hits a rigid wall at
//! 227 m/s, in air.
//!
//! ```text
//! cargo run --release --example taylor_bar -- [--cells NX] [--end T] [--threads K]
//!     [--wall slip|noslip] [--ghost-fluid swapped|off] [--residual A]
//!     [--out DIR]
//! ```
//!
//! Domain `x` (axial) in [0, 35] mm, `r` in [0, 15] mm; `--cells NX` axial cells (the
//! paper's 700 by default) and `round(3 NX / 7)` radial ones, so the cells are square
//! (50 µm at 700 × 300). The rod fills `x` in [0, 32.4] mm, `r` < 3.2 mm and moves at
//! `u = -227` m/s toward the wall at `x = 0` (`--wall`: slip by default, spec §7.6, or no
//! slip); the axis is the symmetry (slip-wall) boundary, the two other sides are
//! transmissive. Copper: stiffened gas `gamma = 4.22`, `p_inf = 34.2 GPa`,
//! `rho0 = 8900 kg/m3`, `mu = 43.3 GPa`, von Mises `sigma_Y = 490 MPa`, no hardening
//! (instantaneous plastic relaxation); air: ideal gas `gamma = 1.4`, 1 kg/m3; 1e5 Pa;
//! residual volume fractions 1e-4 (`--residual`). Numerics: MUSCL–Hancock (minmod),
//! HLLC, CFL 0.8, alternating splitting, sliding at solid–air faces with the swapped ghost fluid
//! (`--ghost-fluid off`: the `sigma*_12 = 0` switch only, which conserves energy exactly).
//! Cells cut by the rod's surface take the area fraction it covers (4 × 4 sub-samples),
//! with the mass-weighted velocity.
//!
//! The run goes to `--end` (default 100 µs, the paper's last figure). The rod is *at
//! rest* at the first step where the solid's mean axial velocity (its momentum over its
//! mass) is below 5 m/s in magnitude (the paper's criterion): the lengths below are
//! measured there. After that the rod rebounds off the wall, and the tension of the
//! rebound opens gas voids in it (the residual air holds no tension), so the lengths at
//! the end are reported too but are not the result. The example writes, at 2.5, 20, 40,
//! 80 and 100 µs, at rest and at the end, `pressure_<t>us.png`, `interface_<t>us.png`
//! (the mixture density with its 2000 kg/m3 contour, the paper's interface),
//! `profile_<t>us.png` (the two measures of `X` below, along the rod) and
//! `fields_<k>.vti` with the series `fields.pvd`, into `--out` (default
//! `runs/taylor_bar`), and reports:
//!
//! - the final length `L1`: where the mixture density on the axis falls through
//!   2000 kg/m3 (linear interpolation between cell centres);
//! - the undeformed length `X`, measured two ways. Both walk from the free end toward the
//!   wall and take `X = L1 - x_b`, with `x_b` the first column that counts as deformed:
//!   - **by mass** (the primary measure): a column is deformed when its solid mass per
//!     unit length, `m = sum_j alpha_s rho_s 2 pi r_j dr`, exceeds the initial one by more
//!     than 2 %. Plastic flow keeps the volume, so `m / m0 = 1 / lambda` with `lambda` the
//!     column's axial stretch, and `m / m0 - 1` is its axial compression to first order;
//!     2 % is about five times the largest elastic axial
//!     strain `sigma_Y / E = 0.42 %`, so elastic waves still ringing in the rod do not
//!     count. `m` is a sum of conserved masses over the whole column, so it does not
//!     depend on how diffuse the interface is, nor on gas voids;
//!   - **by the contour** (model spec §8.3's suggestion): the interface radius `R(x)` of
//!     each column is where the density falls through 2000 kg/m3 along `r`; a column is
//!     deformed when `R(x)` exceeds the initial radius 3.2 mm by more than two radial
//!     cells (0.1 mm at 700 × 300). The rounded, diffuse corner of the free end has
//!     `R < 3.2` mm and counts as undeformed, as it is. This measure drifts with the
//!     numerical diffusion of the interface: the contour of the undeformed shank moves
//!     outward as the interface spreads (3.24 mm at rest at 700 × 300, 3.5 mm at 70 × 30),
//!     which puts `x_b` too close to the wall and `X` too long;
//! - Taylor's yield strength `sigma_Y = rho U^2 (L - X) / (2 (L - L1) ln(L / X))` with
//!   each `X`;
//! - the first four radial rows at mid-length (`x = L1 / 2`): `alpha_s`, the mixture
//!   density and the pressure, which show any spurious gas channel along the axis;
//! - the wall time and the cell-updates per second.

use std::path::{Path, PathBuf};
use std::time::Instant;

use solidfluid::Result;
use solidfluid::model::Wall;
use solidfluid::output::PvdSeries;
use solidfluid::plot::{
    ColourScale, Curve, FieldMap, MapOptions, Panel, field_map_png, profiles_png,
};
use solidfluid::scene::Progress;
use solidfluid::scheme::TimeStepping;

#[path = "common/args.rs"]
mod args;
#[path = "common/copper_air.rs"]
mod copper_air;
#[path = "common/fields.rs"]
mod fields;
#[path = "common/taylor.rs"]
mod taylor;
use args::{Flags, unknown};
use fields::write_fields;
use taylor::{
    DEFORMED, INTERFACE, LENGTH, Measures, OUTPUT_TIMES, RADIUS, REST, ROD_R, Run, Setup, Sim,
    initial_column_mass, mixture_density, solid_rms_speed, solid_velocity, summary,
};

struct Options {
    setup: Setup,
    end: f64,
    out: PathBuf,
}

fn options() -> Result<Options> {
    let mut o = Options {
        setup: Setup::paper(700),
        end: 100e-6,
        out: PathBuf::from("runs/taylor_bar"),
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.setup.cells = flags.cells(&flag, 14)?,
            "--end" => o.end = flags.time(&flag)?,
            "--out" => o.out = PathBuf::from(flags.value(&flag)?),
            "--threads" => o.setup.threads = Some(flags.cells(&flag, 1)?),
            "--wall" => {
                o.setup.wall =
                    flags.choice(&flag, &[("slip", Wall::Slip), ("noslip", Wall::NoSlip)])?
            }
            "--ghost-fluid" => o.setup.ghost_fluid = flags.ghost_fluid(&flag)?,
            "--residual" => {
                o.setup.residual = flags.parsed(
                    &flag,
                    |&a: &f64| a > 0.0 && a <= 1e-2,
                    "a fraction in (0, 0.01]",
                )?
            }
            other => {
                return Err(unknown(
                    other,
                    "--cells NX, --end T, --out DIR, --threads K, --wall slip|noslip, \
                     --ghost-fluid swapped|off or --residual A",
                ));
            }
        }
    }
    Ok(o)
}

/// Prints `alpha_s`, the mixture density and the pressure of the radial rows `0..4` in
/// the column at `x = l1 / 2`.
fn print_axis_rows(sim: &Sim, l1: f64) -> Result<()> {
    let g = sim.grid();
    let nx = g.x.cells();
    let i = ((0.5 * l1 / g.x.dx()) as usize).min(nx - 1);
    let rows = sim.profiles()?;
    for j in 0..4.min(g.y.cells()) {
        let r = &rows[i + nx * j].0;
        println!(
            "  x = {:.2} mm, row {j} (r = {:.3} mm): alpha_s = {:.4}, rho = {:.0} kg/m3, \
             p = {:.3e} Pa",
            g.x.centre(i) * 1e3,
            g.y.centre(j) * 1e3,
            r.alpha,
            r.rho,
            r.p
        );
    }
    Ok(())
}

fn write_output(sim: &Sim, m0: f64, out: &Path, k: usize, series: &mut PvdSeries) -> Result<()> {
    let g = *sim.grid();
    let (nx, ny) = g.cells();
    let snap = write_fields(sim, out, k, series)?;
    let rho: Vec<f64> = snap.profiles.iter().map(|c| c.0.rho).collect();
    let p: Vec<f64> = snap.profiles.iter().map(|c| c.0.p).collect();
    let t_us = sim.time() * 1e6;
    let axes = ["x, axial (m)", "r (m)"];
    let size = (900, 460);
    let pressure = FieldMap {
        values: &p,
        cells: [nx, ny],
        x: [0.0, LENGTH],
        y: [0.0, RADIUS],
    };
    field_map_png(
        &out.join(format!("pressure_{t_us:.1}us.png")),
        &format!("Taylor bar, pressure, t = {t_us:.1} µs ({nx}×{ny} cells)"),
        "p (Pa)",
        &pressure,
        &MapOptions {
            axis_labels: axes,
            size,
            ..MapOptions::default()
        },
    )?;
    let density = FieldMap {
        values: &rho,
        ..pressure
    };
    field_map_png(
        &out.join(format!("interface_{t_us:.1}us.png")),
        &format!("Taylor bar, mixture density and its 2000 kg/m³ contour, t = {t_us:.1} µs"),
        "rho (kg/m³)",
        &density,
        &MapOptions {
            scale: ColourScale::Linear {
                min: 0.0,
                max: 10_000.0,
            },
            contours: &[INTERFACE],
            axis_labels: axes,
            size,
        },
    )?;
    let m = Measures::new(sim.grid(), sim.states(), &rho, m0);
    // The rod and 1 mm beyond its end; the compression clipped to -10..25 % (the wall's
    // end reaches 250 %) so that the threshold's neighbourhood shows.
    let shown = (0..nx).take_while(|&i| g.x.centre(i) < m.l1 + 1e-3).count();
    let x_mm: Vec<f64> = (0..shown).map(|i| g.x.centre(i) * 1e3).collect();
    let compression: Vec<f64> = m.compression[..shown]
        .iter()
        .map(|c| c * 100.0)
        .map(|c| {
            if (-10.0..=25.0).contains(&c) {
                c
            } else {
                f64::NAN
            }
        })
        .collect();
    let radius: Vec<f64> = m.radius[..shown].iter().map(|r| r * 1e3).collect();
    let threshold = vec![DEFORMED * 100.0; shown];
    let initial = vec![ROD_R * 1e3; shown];
    profiles_png(
        &out.join(format!("profile_{t_us:.1}us.png")),
        &format!("Taylor bar, t = {t_us:.1} µs ({nx}×{ny} cells)"),
        "x, axial (mm)",
        &[
            Panel::new(
                "m/m0 - 1 (%), clipped to -10..25",
                vec![
                    Curve::new("solid mass per length", &x_mm, &compression),
                    Curve::new("deformed above", &x_mm, &threshold),
                ],
            ),
            Panel::new(
                "radius of the 2000 kg/m³ contour (mm)",
                vec![
                    Curve::new("R(x)", &x_mm, &radius),
                    Curve::new("initial 3.2 mm", &x_mm, &initial),
                ],
            ),
        ],
        (1000, 420),
    )?;
    println!(
        "t = {t_us:6.1} us: solid mean axial velocity {:7.2} m/s, rms speed {:6.2} m/s, \
         L1 = {:.2} mm, X = {:.2} mm (mass), {:.2} mm (contour)",
        solid_velocity(sim),
        solid_rms_speed(sim),
        m.l1 * 1e3,
        m.x_mass * 1e3,
        m.x_contour * 1e3,
    );
    Ok(())
}

/// Prints the measures `m` taken at time `t` (s), with their label.
fn report(label: &str, t: f64, velocity: f64, m: &Measures, dr: f64) {
    println!(
        "{label} (t = {:.1} us, solid mean axial velocity {velocity:.2} m/s): L1 = {:.2} mm \
         (paper 22); X = {:.2} mm by the solid mass per length ({:.0} % compression), \
         {:.2} mm by the contour ({:.0} um tolerance) (paper 13); Taylor sigma_Y = {:.0} MPa \
         (mass X), {:.0} MPa (contour X) (input 490, paper 468)",
        t * 1e6,
        m.l1 * 1e3,
        m.x_mass * 1e3,
        DEFORMED * 100.0,
        m.x_contour * 1e3,
        2.0 * dr * 1e6,
        m.sigma_mass() * 1e-6,
        m.sigma_contour() * 1e-6
    );
}

fn main() -> Result<()> {
    let o = options()?;
    std::fs::create_dir_all(&o.out)?;
    let mut sim = o.setup.simulation()?;
    let (nx, ny) = sim.grid().cells();
    let dr = sim.grid().y.dx();
    println!(
        "Taylor bar: {nx}×{ny} cells ({:.0} µm), wall {:?}, ghost fluid {:?}, residual {:e}, \
         to {:.0} us (measured when the solid is below {REST} m/s)",
        sim.grid().x.dx() * 1e6,
        o.setup.wall,
        o.setup.ghost_fluid,
        o.setup.residual,
        o.end * 1e6
    );
    let m0 = initial_column_mass(sim.grid(), sim.states());
    let mut series = PvdSeries::new(o.out.join("fields.pvd"));
    let start = Instant::now();
    let mut bar = Progress::new(true, o.end);
    let mut outputs = OUTPUT_TIMES
        .iter()
        .copied()
        .filter(|&t| t < o.end)
        .peekable();
    let mut k = 0;
    // At rest: the time, the solid's mean velocity, the wall time to it, and the measures.
    let mut rest: Option<(f64, f64, f64, Measures)> = None;
    let result = loop {
        if rest.is_none() && solid_velocity(&sim).abs() < REST {
            write_output(&sim, m0, &o.out, k, &mut series)?;
            k += 1;
            let wall_s = start.elapsed().as_secs_f64();
            let m = Measures::new(sim.grid(), sim.states(), &mixture_density(&sim)?, m0);
            println!("at rest, the first radial rows at x = L1/2:");
            print_axis_rows(&sim, m.l1)?;
            rest = Some((sim.time(), solid_velocity(&sim), wall_s, m));
        }
        if sim.time() >= o.end {
            break Ok(());
        }
        let target = outputs.peek().copied().unwrap_or(o.end);
        if let Err(e) = sim.advance(target) {
            break Err(e);
        }
        bar.update(sim.time(), sim.steps());
        if sim.time() >= target && outputs.next().is_some() {
            write_output(&sim, m0, &o.out, k, &mut series)?;
            k += 1;
        }
    };
    let wall_s = start.elapsed().as_secs_f64();
    match &result {
        Ok(()) => bar.finish(),
        Err(_) => bar.abandon(),
    }
    write_output(&sim, m0, &o.out, k, &mut series)?;
    if let Err(e) = result {
        eprintln!(
            "breakdown: {e}; the last good state is in {}",
            o.out.display()
        );
        return Err(e);
    }
    let end = Measures::new(sim.grid(), sim.states(), &mixture_density(&sim)?, m0);
    report("at the end", sim.time(), solid_velocity(&sim), &end, dr);
    let (t_rest, wall_rest, m) = match rest {
        Some((t, u, w, m)) => {
            report("at rest", t, u, &m, dr);
            (t, w, m)
        }
        None => {
            println!(
                "the rod is not at rest by {:.0} us: the summary is at the end",
                o.end * 1e6
            );
            (sim.time(), wall_s, end)
        }
    };
    let run = Run::of(&sim, wall_s, t_rest, wall_rest);
    println!("summary: {}", summary(sim.grid(), &run, &m));
    Ok(())
}
