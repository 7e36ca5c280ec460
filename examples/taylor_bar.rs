//! The paper's Taylor bar (Favrie & Gavrilyuk 2012, §6.3, Figs. 8–10; model spec §8.3),
//! axisymmetric: a copper rod 32.4 mm long and 6.4 mm in diameter hits a rigid wall at
//! 227 m/s, in air.
//!
//! ```text
//! cargo run --release --example taylor_bar -- [--cells NX] [--end T] [--threads K]
//!     [--wall slip|noslip] [--ghost-fluid swapped|off] [--out DIR]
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
//! residual volume fractions 1e-4. Numerics: MUSCL–Hancock (minmod), HLLC, CFL 0.8,
//! alternating splitting, sliding at solid–air faces with the swapped ghost fluid
//! (`--ghost-fluid off`: the `sigma*_12 = 0` switch only, which conserves energy exactly).
//! Cells cut by the rod's surface take the area fraction it covers (4 × 4 sub-samples),
//! with the mass-weighted velocity.
//!
//! The run stops when the solid's mean axial velocity (its momentum over its mass) is
//! below 5 m/s in magnitude (the paper's "at rest"), or at `--end` (default 200 µs). It
//! writes, at 2.5, 20, 40, 80 and 100 µs and at the end, `pressure_<t>us.png`,
//! `interface_<t>us.png` (the mixture density with its 2000 kg/m3 contour, the paper's
//! interface) and `fields_<k>.vti` with the series `fields.pvd`, into `--out` (default
//! `runs/taylor_bar`), and reports:
//!
//! - the final length `L1`: where the mixture density on the axis falls through
//!   2000 kg/m3 (linear interpolation between cell centres);
//! - the undeformed length `X`: the interface radius `R(x)` of each axial column is where
//!   the density falls through 2000 kg/m3 along `r`; walking from the free end toward the
//!   wall, `X = L1 - x_b` with `x_b` the first column whose `R(x)` exceeds the initial
//!   radius 3.2 mm by more than the tolerance of two radial cells (0.1 mm at 700 × 300).
//!   The rounded, diffuse corner of the free end has `R < 3.2` mm and counts as
//!   undeformed, as it is;
//! - Taylor's yield strength `sigma_Y = rho U^2 (L - X) / (2 (L - L1) ln(L / X))`;
//! - the first four radial rows at mid-length (`x = L1 / 2`): `alpha_s`, the mixture
//!   density and the pressure, which show any spurious gas channel along the axis;
//! - the wall time and the cell-updates per second.

use std::path::{Path, PathBuf};
use std::time::Instant;

use solidfluid::geometry::{Shape, coverage};
use solidfluid::model::{GhostFluid, Model, SolidFluid, Wall};
use solidfluid::output::{ImageGrid, PvdSeries, write_vti};
use solidfluid::plot::{ColourScale, FieldMap, MapOptions, field_map_png};
use solidfluid::relax::{ImpactRelaxations, impact_relaxations};
use solidfluid::riemann::Hllc;
use solidfluid::scene::Progress;
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Splitting, TimeStepping,
};
use solidfluid::{Fluid, Result, Solid, presets};

#[path = "common/args.rs"]
mod args;
use args::{Flags, unknown};

const LENGTH: f64 = 35e-3;
const RADIUS: f64 = 15e-3;
const ROD_L: f64 = 32.4e-3;
const ROD_R: f64 = 3.2e-3;
const SPEED: f64 = 227.0;
const EPS: f64 = 1e-4;
const P0: f64 = 1e5;
const RHO_CU: f64 = 8900.0;
const RHO_AIR: f64 = 1.0;
const REST: f64 = 5.0;
const INTERFACE: f64 = 2000.0;
const TIMES: [f64; 5] = [2.5e-6, 20e-6, 40e-6, 80e-6, 100e-6];

struct Options {
    cells: usize,
    end: f64,
    out: PathBuf,
    threads: Option<usize>,
    wall: Wall,
    ghost_fluid: Option<GhostFluid>,
}

fn options() -> Result<Options> {
    let mut o = Options {
        cells: 700,
        end: 200e-6,
        out: PathBuf::from("runs/taylor_bar"),
        threads: None,
        wall: Wall::Slip,
        ghost_fluid: Some(GhostFluid::Swapped),
    };
    let mut flags = Flags::from_env();
    while let Some(flag) = flags.next_flag() {
        match flag.as_str() {
            "--cells" => o.cells = flags.cells(&flag, 14)?,
            "--end" => o.end = flags.time(&flag)?,
            "--out" => o.out = PathBuf::from(flags.value(&flag)?),
            "--threads" => o.threads = Some(flags.cells(&flag, 1)?),
            "--wall" => {
                o.wall = flags.choice(&flag, &[("slip", Wall::Slip), ("noslip", Wall::NoSlip)])?
            }
            "--ghost-fluid" => o.ghost_fluid = flags.ghost_fluid(&flag)?,
            other => {
                return Err(unknown(
                    other,
                    "--cells NX, --end T, --out DIR, --threads K, --wall slip|noslip or --ghost-fluid swapped|off",
                ));
            }
        }
    }
    Ok(o)
}

type Relax = ImpactRelaxations<f64>;
type Sim = PlaneSimulation<f64, SolidFluid, Hllc, Relax>;

fn simulation(o: &Options) -> Result<Sim> {
    let cu: Solid = presets::copper(presets::COPPER_YIELD_TAYLOR_BAR)?;
    let air: Fluid = presets::air();
    let model = SolidFluid::new(cu, air).with_sliding(0.5, o.ghost_fluid)?;
    let (nx, ny) = (o.cells, (3 * o.cells + 3) / 7);
    let grid = Grid2::new(Grid::new(0.0, LENGTH, nx)?, Grid::new(0.0, RADIUS, ny)?);
    let h = [grid.x.dx(), grid.y.dx()];
    let rod = Shape::rectangle([0.0, ROD_L], [0.0, ROD_R])?;
    let states = coverage(&rod, [0.0, 0.0], h, [nx, ny], 4)?
        .iter()
        .map(|&f| {
            let a = f.clamp(EPS, 1.0 - EPS);
            let u = -SPEED * RHO_CU * f / (RHO_CU * a + RHO_AIR * (1.0 - a));
            let w = nalgebra::SVector::from([
                a, RHO_CU, RHO_AIR, u, 0.0, P0, P0, 1.0, 0.0, 0.0, 1.0, 1.0,
            ]);
            Ok(model.state(&model.local(&w)?))
        })
        .collect::<Result<Vec<_>>>()?;
    let relax = impact_relaxations();
    let axis = Boundary::Wall(Wall::Slip);
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries {
            x: [Boundary::Wall(o.wall), Boundary::Transmissive],
            y: [axis, Boundary::Transmissive],
        },
        splitting: Splitting::Alternating,
        threads: o.threads,
        geometry: Geometry::Axisymmetric,
    };
    PlaneSimulation::new(model, Hllc, relax, grid, settings, states)
}

/// The solid's mean axial velocity: its momentum over its mass (m/s).
fn solid_velocity(sim: &Sim) -> f64 {
    let nx = sim.grid().x.cells();
    let (mut p, mut m) = (0.0, 0.0);
    for (c, s) in sim.states().iter().enumerate() {
        let r = sim.grid().y.centre(c / nx);
        p += s[2] * s[0] / (s[0] + s[1]) * r;
        m += s[0] * r;
    }
    p / m
}

/// Where `f` falls through `level` last along `values` at the positions `centre(i)`
/// (linear interpolation), or `None` if it never reaches it.
fn last_crossing(values: &[f64], level: f64, centre: impl Fn(usize) -> f64) -> Option<f64> {
    let i = values.iter().rposition(|&v| v >= level)?;
    if i + 1 == values.len() {
        return Some(centre(i));
    }
    let f = (values[i] - level) / (values[i] - values[i + 1]);
    Some(centre(i) + f * (centre(i + 1) - centre(i)))
}

/// `(L1, X)` from the mixture densities (row-major).
fn lengths(sim: &Sim, rho: &[f64]) -> (f64, f64) {
    let g = sim.grid();
    let (nx, ny) = g.cells();
    let l1 = last_crossing(&rho[..nx], INTERFACE, |i| g.x.centre(i)).unwrap_or(0.0);
    let tolerance = 2.0 * g.y.dx();
    let deformed = (0..nx).rev().find(|&i| {
        let column: Vec<f64> = (0..ny).map(|j| rho[i + nx * j]).collect();
        g.x.centre(i) < l1
            && last_crossing(&column, INTERFACE, |j| g.y.centre(j))
                .is_some_and(|r| r > ROD_R + tolerance)
    });
    let x_b = deformed.map_or(0.0, |i| g.x.centre(i));
    (l1, l1 - x_b)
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

fn write_output(sim: &Sim, out: &Path, k: usize, series: &mut PvdSeries) -> Result<()> {
    let g = *sim.grid();
    let (nx, ny) = g.cells();
    let rows = sim.profiles()?;
    let field = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..rows.len()).map(f).collect() };
    let alpha = field(&|c| rows[c].0.alpha);
    let rho = field(&|c| rows[c].0.rho);
    let u = field(&|c| rows[c].0.u);
    let v = field(&|c| rows[c].0.v);
    let p = field(&|c| rows[c].0.p);
    let sxx = field(&|c| rows[c].0.sigma11);
    let srr = field(&|c| rows[c].1);
    let sxr = field(&|c| rows[c].0.sigma12);
    let grid = ImageGrid::new([0.0, 0.0], [g.x.dx(), g.y.dx()], [nx, ny])?;
    let vti = out.join(format!("fields_{k}.vti"));
    write_vti(
        &vti,
        &grid,
        Some(sim.time()),
        &[
            ("alpha_s", &alpha),
            ("rho", &rho),
            ("u_axial", &u),
            ("v_radial", &v),
            ("p", &p),
            ("sigma_xx", &sxx),
            ("sigma_rr", &srr),
            ("sigma_xr", &sxr),
        ],
    )?;
    series.push(sim.time(), &vti)?;
    series.write()?;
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
    let (l1, x) = lengths(sim, &rho);
    println!(
        "t = {t_us:6.1} us: solid mean axial velocity {:7.2} m/s, L1 = {:.2} mm, X = {:.2} mm",
        solid_velocity(sim),
        l1 * 1e3,
        x * 1e3
    );
    Ok(())
}

fn main() -> Result<()> {
    let o = options()?;
    std::fs::create_dir_all(&o.out)?;
    let mut sim = simulation(&o)?;
    let (nx, ny) = sim.grid().cells();
    println!(
        "Taylor bar: {nx}×{ny} cells ({:.0} µm), wall {:?}, ghost fluid {:?}, until the solid \
         is below {REST} m/s or {:.0} us",
        sim.grid().x.dx() * 1e6,
        o.wall,
        o.ghost_fluid,
        o.end * 1e6
    );
    let mut series = PvdSeries::new(o.out.join("fields.pvd"));
    let start = Instant::now();
    let mut bar = Progress::new(true, o.end);
    let mut outputs = TIMES.iter().copied().filter(|&t| t < o.end).peekable();
    let mut k = 0;
    let result = loop {
        if solid_velocity(&sim).abs() < REST || sim.time() >= o.end {
            break Ok(());
        }
        let target = outputs.peek().copied().unwrap_or(o.end);
        if let Err(e) = sim.advance(target) {
            break Err(e);
        }
        bar.update(sim.time(), sim.steps());
        if sim.time() >= target && outputs.next().is_some() {
            write_output(&sim, &o.out, k, &mut series)?;
            k += 1;
        }
    };
    let wall_s = start.elapsed().as_secs_f64();
    match &result {
        Ok(()) => bar.finish(),
        Err(_) => bar.abandon(),
    }
    write_output(&sim, &o.out, k, &mut series)?;
    if let Err(e) = result {
        eprintln!(
            "breakdown: {e}; the last good state is in {}",
            o.out.display()
        );
        return Err(e);
    }
    let rho: Vec<f64> = sim.profiles()?.iter().map(|r| r.0.rho).collect();
    let (l1, x) = lengths(&sim, &rho);
    let sigma_y = RHO_CU * SPEED * SPEED * (ROD_L - x) / (2.0 * (ROD_L - l1) * (ROD_L / x).ln());
    let updates = (nx * ny * sim.steps()) as f64;
    println!(
        "final (t = {:.1} us, solid mean axial velocity {:.2} m/s): L1 = {:.2} mm (paper 22), \
         X = {:.2} mm (paper 13, tolerance {:.0} um), Taylor sigma_Y = {:.0} MPa (input 490, \
         paper 468)",
        sim.time() * 1e6,
        solid_velocity(&sim),
        l1 * 1e3,
        x * 1e3,
        2.0 * sim.grid().y.dx() * 1e6,
        sigma_y * 1e-6
    );
    print_axis_rows(&sim, l1)?;
    println!(
        "summary: cells={} steps={} t={:e} wall_s={wall_s:.1} cell_updates_per_s={:.3e} \
         L1_mm={:.3} X_mm={:.3} sigma_Y_MPa={:.1}",
        nx * ny,
        sim.steps(),
        sim.time(),
        updates / wall_s,
        l1 * 1e3,
        x * 1e3,
        sigma_y * 1e-6
    );
    Ok(())
}
