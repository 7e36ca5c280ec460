//! Scene files: every invalid file in `tests/bad_scenes` is rejected with a message that
//! names its defect, every scene in `scenes/` parses, and the reference scene
//! `scenes/water_air.toml` runs as written and matches the exact solution. 2D scenes:
//! they run and write their VTK files, the painted initial field carries the exact
//! shapes' mass and momentum within the sub-sampling bound, and a 1D problem written as
//! a 2D scene reproduces the 1D scene in every row.
#![cfg(feature = "scene")]

use solidfluid::Error;
use solidfluid::exact::{GasState, StiffenedGasRiemann, Wave};
use solidfluid::scene::{PLANE_FIELDS, PlaneSnapshot, RunSummary, Scene, Snapshot};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("scenes")
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    dir
}

/// The `.toml` files of a folder, sorted by name.
fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The substrings a bad scene's error must contain: its leading `# expect: ...` lines
/// (the first line of the file is one).
fn expectations(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let expected: Vec<String> = text
        .lines()
        .map_while(|l| l.strip_prefix("# expect: "))
        .map(|s| s.trim().to_string())
        .collect();
    assert!(
        !expected.is_empty() && expected.iter().all(|s| !s.is_empty()),
        "{}: the first line must be `# expect: <substring of the error>`",
        path.display()
    );
    expected
}

/// Where a bad scene was rejected, and the message.
#[derive(Debug)]
enum Rejection {
    /// By `Scene::from_file`, with an `Error::Scene`.
    Parse(String),
    /// By `Scene::run` (the file parsed), with any error.
    Run(String),
}

fn reject(path: &Path) -> Rejection {
    let result = catch_unwind(AssertUnwindSafe(|| match Scene::from_file(path) {
        Err(Error::Scene { path: p, message }) => {
            assert_eq!(p.as_deref(), Some(path), "the error names the file");
            Rejection::Parse(message)
        }
        Err(e) => panic!("from_file gave a non-scene error: {e}"),
        Ok(scene) => {
            let stem = path.file_stem().unwrap().to_string_lossy();
            match scene.run(&out_dir(&format!("bad_{stem}")), false) {
                Err(e) => Rejection::Run(e.to_string()),
                Ok(s) => panic!("accepted and ran: {}", s.line()),
            }
        }
    }));
    match result {
        Ok(r) => r,
        Err(_) => panic!("{}: panicked", path.display()),
    }
}

#[test]
fn every_bad_scene_is_rejected_naming_its_defect() {
    let files = toml_files(&root().join("tests/bad_scenes"));
    assert!(files.len() >= 14, "only {} bad scenes", files.len());
    for path in &files {
        let expected = expectations(path);
        let rejection = reject(path);
        let (Rejection::Parse(message) | Rejection::Run(message)) = &rejection;
        eprintln!("{}: {rejection:?}", path.display());
        for e in &expected {
            assert!(
                message.contains(e.as_str()),
                "{}: the error `{message}` does not contain `{e}`",
                path.display()
            );
        }
    }
}

#[test]
fn every_scene_parses() {
    let files = toml_files(&root().join("scenes"));
    let models = [
        ("water_air", "two_fluid"),
        ("air_water", "two_fluid"),
        ("sod", "euler"),
        ("copper_elastic", "solid_fluid"),
        ("slab_sliding", "solid_fluid"),
        ("explosion_2d", "euler"),
        ("plate_impact", "solid_fluid"),
        ("taylor_bar", "solid_fluid"),
    ];
    let plane = ["explosion_2d", "plate_impact", "taylor_bar"];
    for (name, _) in models {
        assert!(
            files.iter().any(|f| f.file_stem().unwrap() == name),
            "scenes/{name}.toml is missing"
        );
    }
    for path in &files {
        let scene = Scene::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_string_lossy();
        if let Some((_, model)) = models.iter().find(|(n, _)| *n == stem) {
            assert_eq!(scene.model_name(), *model, "{}", path.display());
        }
        assert!(scene.grid().cells() >= 2 && !scene.outputs().is_empty());
        assert_eq!(scene.is_plane(), plane.contains(&stem.as_ref()), "{stem}");
        assert_eq!(scene.plane_grid().is_some(), scene.is_plane());
    }
    let impact = Scene::from_file(&root().join("scenes/plate_impact.toml")).unwrap();
    let g = impact.plane_grid().unwrap();
    assert_eq!(g.cells(), (140, 140));
    assert_eq!(impact.outputs(), [83e-6]);
}

/// The TOML examples of `docs/scenes.md` are valid scenes, and the first is the
/// reference scene as written.
#[test]
fn the_examples_in_the_docs_parse() {
    let doc = std::fs::read_to_string(root().join("docs/scenes.md")).unwrap();
    let blocks: Vec<&str> = doc
        .split("```toml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap())
        .collect();
    assert!(blocks.len() >= 2, "{} TOML examples", blocks.len());
    let reference = std::fs::read_to_string(root().join("scenes/water_air.toml")).unwrap();
    assert_eq!(blocks[0].trim(), reference.trim());
    for b in &blocks {
        Scene::from_toml(b, None).unwrap_or_else(|e| panic!("{e}\n{b}"));
    }
    let solid = Scene::from_toml(blocks[1], None).unwrap();
    assert_eq!(solid.model_name(), "solid_fluid");
}

/// A profile CSV: the header and the rows of numbers.
fn read_csv(path: &Path) -> (String, Vec<[f64; 8]>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect();
    (header, rows)
}

/// Columns of a profile CSV row.
const X: usize = 0;
const ALPHA: usize = 1;
const RHO: usize = 2;
const U: usize = 3;
const V: usize = 4;
const P: usize = 5;
const SIGMA12: usize = 7;

/// Runs a scene of `scenes/` as written into a fresh folder; returns the summary and
/// the rows of its last output.
fn run_scene(name: &str) -> (RunSummary, PathBuf, Vec<[f64; 8]>) {
    let scene = Scene::from_file(&root().join(format!("scenes/{name}.toml"))).unwrap();
    let dir = out_dir(name);
    let summary = scene.run(&dir, false).unwrap();
    let last = dir.join(format!("profile_{}.csv", scene.outputs().len() - 1));
    let (header, rows) = read_csv(&last);
    assert_eq!(header, "x,alpha_s,rho,u,v,p,sigma11,sigma12");
    (summary, last, rows)
}

/// `scenes/water_air.toml`, run once for the tests that need it (about 0.5 s).
fn water_air() -> &'static (RunSummary, PathBuf, Vec<[f64; 8]>) {
    static RUN: OnceLock<(RunSummary, PathBuf, Vec<[f64; 8]>)> = OnceLock::new();
    RUN.get_or_init(|| run_scene("water_air"))
}

/// `summary: steps=<n> t=<s> wall_s=<s> cell_updates_per_s=<x> recoveries=<n>`: the values.
fn parse_summary(line: &str) -> (usize, f64, f64, f64) {
    let rest = line.strip_prefix("summary: ").unwrap();
    let fields: Vec<(&str, &str)> = rest
        .split(' ')
        .map(|kv| kv.split_once('=').unwrap())
        .collect();
    let keys: Vec<&str> = fields.iter().map(|(k, _)| *k).collect();
    assert_eq!(
        keys,
        ["steps", "t", "wall_s", "cell_updates_per_s", "recoveries"],
        "{line}"
    );
    let num = |k: usize| fields[k].1.parse::<f64>().unwrap();
    (fields[0].1.parse().unwrap(), num(1), num(2), num(3))
}

/// Mean of column `k` over `rows`.
fn mean(rows: &[&[f64; 8]], k: usize) -> f64 {
    assert!(!rows.is_empty());
    rows.iter().map(|r| r[k]).sum::<f64>() / rows.len() as f64
}

#[test]
fn water_air_runs_as_written_and_writes_its_profile() {
    let (summary, csv, rows) = water_air();
    let (steps, t, wall_s, rate) = parse_summary(&summary.line());
    assert_eq!(steps, summary.steps);
    assert!(
        steps > 0 && wall_s > 0.0 && rate > 0.0,
        "{}",
        summary.line()
    );
    assert!((t - 240e-6).abs() < 1e-15, "t = {t}");
    assert!(summary.files.contains(csv));
    assert_eq!(rows.len(), 1000);
    // Cell centres (i + 1/2) dx, dx = 1 mm.
    for (i, r) in rows.iter().enumerate() {
        assert!((r[X] - (i as f64 + 0.5) * 1e-3).abs() < 1e-12);
    }
    #[cfg(feature = "plot")]
    assert!(summary.files.iter().any(|f| f.ends_with("profiles.png")));
}

/// The star state of the water-air tube against the exact solution
/// ([`StiffenedGasRiemann`], built from the scene's data).
///
/// The window: cell centres strictly between the rarefaction tail and the air shock,
/// 5 cells (5 mm) away from the tail, the contact and the shock; 444 cells, 430 of them
/// water and 14 shocked air. Measured at the scene's 1000 cells, relative errors of the
/// window means:
///
/// - `u` against `u*`: 3.0e-4 (water part 3.1e-4, air part 2.9e-5);
/// - `p` against `p*`: -1.35e-2 (water part -1.39e-2, air part -2.5e-4);
/// - water part, `p + p_inf` against `p* + p_inf`: -3.2e-4.
///
/// Why 1%: the velocity, the air's pressure and the water's shifted pressure are off by
/// 3e-4, a resolution error that halves with each doubling of the cells (`u`: 6.4e-4,
/// 3.0e-4, 1.6e-4, 0.9e-4 at 500, 1000, 2000, 4000 cells), so 1% is about 30 times the
/// error at this resolution, the error of a grid about 30 times coarser: room for
/// changes of the scheme's details, while still a check of the star state itself.
///
/// The water's pressure is *not* within 1% of `p*` over the window: it undershoots
/// behind the rarefaction tail (by up to 24% of `p*`, 3.4 MPa, 0.34% of the 1 GPa
/// drop across the fan) and recovers over about 80 cells. This is a resolution error
/// too: the window mean converges at first order, -2.8%, -1.3%, -0.61%, -0.28% at 500,
/// 1000, 2000 and 4000 cells. It is large relative to `p*` only because `p*` is small
/// next to water's `p_inf`: a stiffened gas's state is resolved relative to
/// `p + p_inf` (its EOS is affine in it), and `(p* + p_inf)/p* = 43` amplifies that
/// error into `p`. So the water's pressure is held to 1% in `p + p_inf`, and the air's,
/// where `p_inf = 0`, in `p` itself.
#[test]
fn water_air_matches_the_exact_star_state() {
    let (_, _, rows) = water_air();
    let water = GasState {
        rho: 1000.0,
        u: 0.0,
        p: 1e9,
    };
    let air = GasState {
        rho: 50.0,
        u: 0.0,
        p: 1e5,
    };
    let p_inf_water = 6e8;
    let exact = StiffenedGasRiemann::new(water, 4.4, p_inf_water, air, 1.4, 0.0).unwrap();
    let (p_star, u_star) = (exact.star_pressure(), exact.star_velocity());
    assert!((p_star / 1.41904772e7 - 1.0).abs() < 1e-8, "p* = {p_star}");
    assert!((u_star / 482.61 - 1.0).abs() < 1e-5, "u* = {u_star}");
    let Wave::Rarefaction { tail, .. } = exact.left_wave() else {
        panic!("the water side is a rarefaction")
    };
    let Wave::Shock { speed } = exact.right_wave() else {
        panic!("the air side is a shock")
    };
    let (x0, t, dx) = (0.7, 240e-6, 1e-3);
    let (x_tail, x_contact, x_shock) = (x0 + tail * t, x0 + u_star * t, x0 + speed * t);
    let margin = 5.0 * dx;
    let water_part: Vec<&[f64; 8]> = rows
        .iter()
        .filter(|r| r[X] > x_tail + margin && r[X] < x_contact - margin)
        .collect();
    let air_part: Vec<&[f64; 8]> = rows
        .iter()
        .filter(|r| r[X] > x_contact + margin && r[X] < x_shock - margin)
        .collect();
    let window: Vec<&[f64; 8]> = water_part.iter().chain(&air_part).copied().collect();
    assert!(
        water_part.len() > 400 && air_part.len() >= 10,
        "{x_tail} {x_contact} {x_shock}"
    );

    let rel = |value: f64, exact: f64| value / exact - 1.0;
    let u_err = rel(mean(&window, U), u_star);
    let p_err = rel(mean(&window, P), p_star);
    let p_air_err = rel(mean(&air_part, P), p_star);
    let p_water_err = rel(mean(&water_part, P), p_star);
    let shifted_water_err = rel(mean(&water_part, P) + p_inf_water, p_star + p_inf_water);
    eprintln!(
        "star state, relative errors: u {u_err:.2e}, p {p_err:.2e} (water {p_water_err:.2e}, \
         air {p_air_err:.2e}), water p + p_inf {shifted_water_err:.2e}"
    );
    assert!(u_err.abs() < 0.01, "u: {u_err:e}");
    assert!(p_air_err.abs() < 0.01, "p, air: {p_air_err:e}");
    assert!(
        shifted_water_err.abs() < 0.01,
        "p + p_inf, water: {shifted_water_err:e}"
    );
}

/// `scenes/air_water.toml` is `water_air.toml` mirrored (`x -> 1 - x`, `u -> -u`, the
/// phases swapped). The scheme is mirror-symmetric, so the two runs agree to rounding
/// (measured: 3e-13 of the scales below); 1e-9 leaves rounding room, while any setup
/// difference (a residual density, the phase order) changes the profiles by far more.
#[test]
fn air_water_mirrors_water_air() {
    let (_, _, a) = water_air();
    let (_, _, b) = run_scene("air_water");
    assert_eq!(a.len(), b.len());
    let n = a.len();
    for i in 0..n {
        let (l, r) = (&a[i], &b[n - 1 - i]);
        let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-9 * scale;
        assert!(close(l[X], 1.0 - r[X], 1.0), "x at {i}");
        assert!(close(l[ALPHA], 1.0 - r[ALPHA], 1.0), "alpha at {i}");
        assert!(close(l[RHO], r[RHO], 1000.0), "rho at {i}");
        assert!(close(l[U], -r[U], 500.0), "u at {i}");
        assert!(close(l[P], r[P], 1e9), "p at {i}");
    }
}

/// `scenes/slab_sliding.toml`: with sliding, the slab keeps v = 50 m/s, the air stays
/// at rest and no shear stress appears (measured: |v - 50| < 4e-14 m/s in the slab,
/// |v| < 2e-26 m/s in the air, |sigma_12| < 3e-7 Pa). Without sliding the same scene
/// shows about 20 kPa of shear stress and v smeared into the air, so 1 Pa and 1e-9 of
/// the slab's velocity separate the two by orders of magnitude.
#[test]
fn sliding_slab_keeps_its_tangential_velocity() {
    let (_, _, rows) = run_scene("slab_sliding");
    for r in &rows {
        let slab = r[ALPHA] > 0.5;
        assert_eq!(slab, r[X] > 0.4 && r[X] < 0.6, "the slab does not move");
        let v = if slab { 50.0 } else { 0.0 };
        assert!((r[V] - v).abs() < 50e-9, "v = {} at x = {}", r[V], r[X]);
        assert!(
            r[SIGMA12].abs() < 1.0,
            "sigma12 = {} at x = {}",
            r[SIGMA12],
            r[X]
        );
    }
}

// ---------------------------------------------------------------------------------------
// 2D scenes.

/// The XML header of a `.vti` file (everything before the appended binary data).
fn vti_header(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    let end = bytes
        .windows(b"<AppendedData".len())
        .position(|w| w == b"<AppendedData")
        .unwrap_or_else(|| panic!("{}: no AppendedData", path.display()));
    String::from_utf8(bytes[..end].to_vec()).unwrap()
}

/// The names of the `DataArray`s in a `.vti` header's `CellData`, in order.
fn vti_cell_arrays(header: &str) -> Vec<String> {
    let cell_data = header.split("<CellData").nth(1).unwrap();
    let cell_data = cell_data.split("</CellData>").next().unwrap();
    cell_data
        .split("Name=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap().to_string())
        .collect()
}

/// Checks the files of a 2D run: one `.vti` per output with the stored-state components
/// `state_names` then the derived fields and `velocity`, and the `.pvd` listing them.
fn check_plane_files(dir: &Path, summary: &RunSummary, outputs: &[f64], state_names: &[&str]) {
    let mut expected: Vec<String> = state_names.iter().map(|s| s.to_string()).collect();
    for f in PLANE_FIELDS {
        if !state_names.contains(&f) {
            expected.push(f.to_string());
        }
    }
    expected.push("velocity".into());
    for name in [
        "alpha", "rho", "u", "v", "p", "sigma_xx", "sigma_yy", "sigma_xy",
    ] {
        assert!(expected.iter().any(|e| e == name), "{name}");
    }
    let pvd_path = dir.join("fields.pvd");
    let pvd = std::fs::read_to_string(&pvd_path).unwrap();
    assert!(pvd.contains("type=\"Collection\""), "{pvd}");
    assert_eq!(summary.files.last(), Some(&pvd_path));
    // Per output the .vti, and with `plot` the density map.
    let per_output = if cfg!(feature = "plot") { 2 } else { 1 };
    assert_eq!(summary.files.len(), per_output * outputs.len() + 1);
    for (k, t) in outputs.iter().enumerate() {
        let vti = dir.join(format!("fields_{k}.vti"));
        assert_eq!(summary.files[per_output * k], vti);
        #[cfg(feature = "plot")]
        {
            let png = dir.join(format!("density_{k}.png"));
            assert_eq!(summary.files[per_output * k + 1], png);
            let bytes = std::fs::read(&png).unwrap();
            assert!(bytes.starts_with(b"\x89PNG"), "{}", png.display());
        }
        let header = vti_header(&vti);
        assert!(header.contains("type=\"ImageData\""));
        assert!(header.contains("Name=\"TIME\""));
        assert_eq!(vti_cell_arrays(&header), expected, "{}", vti.display());
        assert!(
            pvd.contains(&format!(
                "timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"fields_{k}.vti\""
            )),
            "{pvd}"
        );
    }
    assert!(!dir.join("last_good_state.vti").exists());
}

/// `sum(values) dA`.
fn integral(values: &[f64], area: f64) -> f64 {
    values.iter().sum::<f64>() * area
}

/// The cylindrical explosion (`scenes/explosion_2d.toml`, 100 x 100, Euler): it runs as
/// written, writes one `.vti` per output and the `.pvd`, and keeps its mass (the waves
/// have not reached the transmissive boundaries at t = 0.25 s: the shock is at r = 0.84
/// m, the boundary at 1 m). The painted initial mass is the exact one, 0.125 A + (1 -
/// 0.125) pi r^2, within the sub-sampling bound of `geometry::Shape::covered_fraction`,
/// `4 P h / s + 4 h^2 / s^2` (perimeter P = 2 pi r, h = 0.02 m, s = 8 samples).
#[test]
fn explosion_2d_runs_and_writes_vti_and_pvd() {
    let scene = Scene::from_file(&root().join("scenes/explosion_2d.toml")).unwrap();
    assert_eq!(scene.model_name(), "euler");
    let dir = out_dir("explosion_2d");
    let summary = scene.run(&dir, false).unwrap();
    eprintln!("{}", summary.line());
    check_plane_files(
        &dir,
        &summary,
        &[0.125, 0.25],
        &["rho", "rho_u", "rho_v", "rho_E"],
    );
    let (nx, ny) = scene.plane_grid().unwrap().cells();
    assert_eq!(
        summary.cell_updates_per_s,
        (nx * ny * summary.steps) as f64 / summary.wall_s.max(1e-12)
    );

    let g = *scene.plane_grid().unwrap();
    let area = g.cell_area();
    let initial = scene.initial_states();
    let m0 = integral(initial.get("rho").unwrap(), area);
    let (r, h, s) = (0.4, 0.02, 8.0);
    let exact = 0.125 * 4.0 + (1.0 - 0.125) * std::f64::consts::PI * r * r;
    let bound =
        (1.0 - 0.125) * (4.0 * 2.0 * std::f64::consts::PI * r * h / s + 4.0 * h * h / (s * s));
    eprintln!("painted mass {m0} kg/m, exact {exact}, bound {bound:.2e}");
    assert!((m0 - exact).abs() <= bound, "{m0} vs {exact}");

    let mut last: Option<PlaneSnapshot> = None;
    scene
        .simulate_plane(
            false,
            |snap| {
                last = Some(snap.clone());
                Ok(())
            },
            |_| panic!("breakdown"),
        )
        .unwrap();
    let last = last.unwrap();
    let m1 = integral(last.states.get("rho").unwrap(), area);
    assert!((m1 - m0).abs() < 1e-12 * m0, "mass {m0} -> {m1}");
    // The profile's mixture density is the stored density.
    for (c, (p, _)) in last.profiles.iter().enumerate() {
        assert_eq!(p.rho, last.states.values[0][c]);
    }
}

/// Elastic-plastic copper in air with `shape`, moving at `u`, on `cells` x `cells` over
/// [0, 1]^2, with `subsamples`; the end time and the extra regions as given.
fn copper_in_air(cells: usize, subsamples: usize, regions: &str, end: f64) -> String {
    format!(
        r#"
[domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
cells = [{cells}, {cells}]

[time]
end = {end:e}

[numerics]
residual_volume_fraction = 1e-4
subsamples = {subsamples}

[materials.copper]
eos = "stiffened_gas"
gamma = 4.22
p_inf = 34.2e9
rho0 = 8900.0
shear_modulus = 43.3e9
yield_strength = 600e6

[materials.air]
eos = "stiffened_gas"
gamma = 1.4

[[regions]]
x = [0.0, 1.0]
y = [0.0, 1.0]
material = "air"
rho = 1.0
p = 1e5
{regions}
"#
    )
}

/// A copper disc of radius r = 0.2 m at 100 m/s in air at rest, painted on 50 x 50 cells
/// (h = 0.02 m) with 8 and 32 sub-samples: the solid mass and the momentum of the
/// painted field are the exact disc's within the documented bound.
///
/// Exact: solid mass `rho0 [pi r^2 (1 - 2 eps) + eps A]` (the disc's cells hold solid at
/// `1 - eps`, the air's at the residual `eps`, A = 1 m^2 the domain); momentum `u (rho0
/// (1 - eps) + rho_air eps) pi r^2` (the disc's pure state). Bound: the covered area's
/// error `4 P h / s + 4 h^2 / s^2` of `geometry::Shape::covered_fraction` (P = 2 pi r)
/// times `rho0` (times `u`), plus `eps rho0 A` for the clamping of the cut cells' volume
/// fractions into `[eps, 1 - eps]`.
#[test]
fn painted_disc_carries_the_exact_mass_and_momentum() {
    use std::f64::consts::PI;
    let (r, u, eps, rho0, h) = (0.2, 100.0, 1e-4, 8900.0, 0.02);
    let disc = format!(
        "[[regions]]\nshape = \"disc\"\ncentre = [0.5, 0.5]\nradius = {r}\nmaterial = \"copper\"\nu = {u}\np = 1e5\n"
    );
    for s in [8usize, 32] {
        let scene = Scene::from_toml(&copper_in_air(50, s, &disc, 1e-6), None).unwrap();
        assert_eq!(scene.model_name(), "solid_fluid");
        let g = *scene.plane_grid().unwrap();
        let area = g.cell_area();
        let init = scene.initial_states();
        let mass = integral(init.get("alpha_s_rho_s").unwrap(), area);
        let momentum = integral(init.get("rho_u").unwrap(), area);
        let y_momentum = integral(init.get("rho_v").unwrap(), area);
        let sf = s as f64;
        let geometric = 4.0 * 2.0 * PI * r * h / sf + 4.0 * h * h / (sf * sf);
        let exact_mass = rho0 * (PI * r * r * (1.0 - 2.0 * eps) + eps);
        let exact_momentum = u * (rho0 * (1.0 - eps) + eps) * PI * r * r;
        let mass_bound = rho0 * (geometric + eps);
        let (dm, dp) = (mass - exact_mass, momentum - exact_momentum);
        eprintln!(
            "subsamples {s}: solid mass error {:.2e} (bound {:.2e}), momentum error {:.2e} \
             (bound {:.2e}), relative {:.1e} and {:.1e}",
            dm,
            mass_bound,
            dp,
            u * mass_bound,
            dm / exact_mass,
            dp / exact_momentum
        );
        assert!(dm.abs() <= mass_bound, "mass {mass} vs {exact_mass}");
        // The bound is a worst case (10% and 2.5% of the mass here); measured: 9e-5 and
        // 7e-6. 1e-3 guards the rule itself: painting the disc by cell centres, or
        // dropping a phase's share of the cut cells, is off by more.
        assert!(dm.abs() < 1e-3 * exact_mass && dp.abs() < 1e-3 * exact_momentum);
        assert!(
            dp.abs() <= u * mass_bound,
            "momentum {momentum} vs {exact_momentum}"
        );
        assert_eq!(y_momentum, 0.0);
        // The cut cells mix: some volume fractions strictly between the pure ones.
        let alpha = init.get("alpha_s").unwrap();
        assert!(alpha.iter().any(|&a| a > 0.01 && a < 0.99));
        assert!(alpha.iter().all(|&a| (eps..=1.0 - eps).contains(&a)));
    }
}

/// A solid-fluid impact-like scene: a copper polygon (an arrow-head pointing along x, its
/// tip touching the plate) at 500 m/s hits a copper plate in air. It runs 20 us on
/// 64 x 64 cells, writes its files, keeps the solid mass to round-off (no solid reaches
/// the transmissive boundaries) and sets the plate moving.
#[test]
fn impact_with_a_polygon_projectile_runs_in_2d() {
    let regions = r#"
[[regions]]
shape = "rectangle"
x = [0.5, 0.7]
y = [0.2, 0.8]
material = "copper"
p = 1e5

[[regions]]
shape = "polygon"
vertices = [[0.3, 0.4], [0.45, 0.4], [0.5, 0.5], [0.45, 0.6], [0.3, 0.6]]
material = "copper"
u = 500.0
p = 1e5
"#;
    let scene = Scene::from_toml(&copper_in_air(64, 8, regions, 20e-6), None).unwrap();
    let dir = out_dir("impact_polygon");
    let summary = scene.run(&dir, false).unwrap();
    eprintln!("{}", summary.line());
    let names = [
        "alpha_s_rho_s",
        "alpha_g_rho_g",
        "rho_u",
        "rho_v",
        "rho_E",
        "alpha_s",
        "A1",
        "B1",
        "A2",
        "B2",
        "C3",
        "alpha_s_rho_s_e_s",
        "alpha_g_rho_g_e_g",
    ];
    check_plane_files(&dir, &summary, &[20e-6], &names);
    let area = scene.plane_grid().unwrap().cell_area();
    let m0 = integral(scene.initial_states().get("alpha_s_rho_s").unwrap(), area);
    let mut end = None;
    scene
        .simulate_plane(
            false,
            |s| {
                end = Some(s.clone());
                Ok(())
            },
            |_| panic!("breakdown"),
        )
        .unwrap();
    let end = end.unwrap();
    let m1 = integral(end.states.get("alpha_s_rho_s").unwrap(), area);
    assert!((m1 - m0).abs() < 1e-12 * m0, "solid mass {m0} -> {m1}");
    // The plate has been hit: it moves along x.
    let plate_speed = end
        .profiles
        .iter()
        .enumerate()
        .filter(|(c, (p, _))| p.alpha > 0.5 && (c % 64) as f64 / 64.0 > 0.5)
        .map(|(_, (p, _))| p.u)
        .fold(0.0, f64::max);
    assert!(plate_speed > 50.0, "{plate_speed}");
}

/// A 1D scene `body` (its `[domain]` table written by `domain`) and the same problem as a
/// 2D scene: 3 rows of the 1D cells' width, periodic in y, the regions rectangles
/// spanning y.
fn line_and_plane(
    x: [f64; 2],
    cells: usize,
    body: &str,
    regions: &[(&str, [f64; 2])],
) -> (Scene, Scene) {
    let dy = (x[1] - x[0]) / cells as f64;
    let line_regions: String = regions
        .iter()
        .map(|(r, rx)| format!("[[regions]]\nx = [{:?}, {:?}]\n{r}\n", rx[0], rx[1]))
        .collect();
    let plane_regions: String = regions
        .iter()
        .map(|(r, rx)| {
            format!(
                "[[regions]]\nx = [{:?}, {:?}]\ny = [-1.0, 1.0]\n{r}\n",
                rx[0], rx[1]
            )
        })
        .collect();
    let line = format!(
        "[domain]\nx = [{:?}, {:?}]\ncells = {cells}\n{body}\n{line_regions}",
        x[0], x[1]
    );
    let plane = format!(
        "[domain]\nx = [{:?}, {:?}]\ny = [0.0, {:?}]\ncells = [{cells}, 3]\n\
         boundary = {{ bottom = \"periodic\", top = \"periodic\" }}\n{body}\n{plane_regions}",
        x[0],
        x[1],
        3.0 * dy
    );
    (
        Scene::from_toml(&line, None).unwrap_or_else(|e| panic!("{e}\n{line}")),
        Scene::from_toml(&plane, None).unwrap_or_else(|e| panic!("{e}\n{plane}")),
    )
}

/// Runs both scenes; every row of the 2D run's last output against the 1D profile, each
/// quantity relative to its largest magnitude over the 1D profile; returns the largest
/// difference and the steps.
fn rows_against_line(line: &Scene, plane: &Scene) -> f64 {
    let mut one: Option<Snapshot> = None;
    let s1 = line
        .simulate(
            false,
            |s| {
                one = Some(s.clone());
                Ok(())
            },
            |_| panic!("1D breakdown"),
        )
        .unwrap();
    let mut two: Option<PlaneSnapshot> = None;
    let s2 = plane
        .simulate_plane(
            false,
            |s| {
                two = Some(s.clone());
                Ok(())
            },
            |_| panic!("2D breakdown"),
        )
        .unwrap();
    assert_eq!(s1.steps, s2.steps);
    assert_eq!(s1.time, s2.time);
    let (one, two) = (one.unwrap(), two.unwrap());
    let n = one.1.len();
    assert_eq!(two.profiles.len(), 3 * n);
    type Get = fn(&solidfluid::model::Profile<f64>) -> f64;
    let quantities: [Get; 7] = [
        |p| p.alpha,
        |p| p.rho,
        |p| p.u,
        |p| p.v,
        |p| p.p,
        |p| p.sigma11,
        |p| p.sigma12,
    ];
    let mut worst = 0.0_f64;
    for q in quantities {
        let scale = one
            .1
            .iter()
            .map(|(_, p)| q(p).abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for j in 0..3 {
            for (i, (_, p)) in one.1.iter().enumerate() {
                let d = (q(&two.profiles[i + n * j].0) - q(p)).abs();
                worst = worst.max(if scale > 1e-300 { d / scale } else { d });
            }
        }
    }
    eprintln!(
        "1D scene in 2D after {} steps: max relative row difference {worst:.2e}",
        s1.steps
    );
    worst
}

/// A 1D problem written as a 2D scene (regions as rectangles spanning y, periodic in y,
/// rows as wide as the cells) gives in every row the 1D scene's profile to round-off:
/// the water-air tube (two-fluid) and the colliding elastic copper bar (solid-fluid,
/// whose air region is hidden by the copper regions in 1D and in 2D alike). 1e-11, as in
/// `tests/plane.rs`: the two runs take the same steps and do the same arithmetic up to
/// the order of the sums; any difference in the painting or the settings would show far
/// above it.
#[test]
fn a_1d_problem_written_in_2d_reproduces_the_1d_scene_in_every_row() {
    let water_air = r#"
[time]
end = 120e-6
[materials.water]
eos = "stiffened_gas"
gamma = 4.4
p_inf = 6e8
[materials.air]
eos = "stiffened_gas"
gamma = 1.4
"#;
    let (line, plane) = line_and_plane(
        [0.0, 1.0],
        200,
        water_air,
        &[
            ("material = \"water\"\nrho = 1000.0\np = 1e9", [0.0, 0.7]),
            ("material = \"air\"\nrho = 50.0\np = 1e5", [0.7, 1.0]),
        ],
    );
    assert_eq!(plane.model_name(), "two_fluid");
    assert_eq!(line.initial_states().values.len(), 8);
    assert!(rows_against_line(&line, &plane) < 1e-11);

    let copper = r#"
[time]
end = 40e-6
[materials.copper]
eos = "stiffened_gas"
gamma = 4.22
p_inf = 34.2e9
rho0 = 8900.0
shear_modulus = 43.3e9
[materials.air]
eos = "stiffened_gas"
gamma = 1.4
"#;
    let (line, plane) = line_and_plane(
        [0.0, 1.0],
        256,
        copper,
        &[
            ("material = \"air\"\nrho = 1.0\np = 1e5", [0.0, 1.0]),
            ("material = \"copper\"\nu = 10.0\np = 1e5", [0.0, 0.5]),
            ("material = \"copper\"\nu = -10.0\np = 1e5", [0.5, 1.0]),
        ],
    );
    assert_eq!(plane.model_name(), "solid_fluid");
    assert!(rows_against_line(&line, &plane) < 1e-11);
}

/// A 2D run that breaks down writes `last_good_state.vti` before returning the error: an
/// elastic aluminium plate receding from air at 800 m/s without the residual-solid reset
/// (as `receding_plate_needs_the_residual_solid_reset` in tests/solid_fluid.rs, which
/// breaks down within 30 steps in 1D), here with its faces normal to y.
#[test]
fn a_2d_breakdown_writes_the_last_good_state() {
    let text = r#"
[domain]
x = [0.0, 0.000075]
y = [0.0, 0.05]
cells = [3, 2000]
boundary = { left = "periodic", right = "periodic" }
[time]
end = 2e-6
[numerics]
residual_solid_reset = 0.0
[materials.aluminium]
eos = "stiffened_gas"
gamma = 3.4
p_inf = 21.5e9
rho0 = 2700.0
shear_modulus = 24.8e9
[materials.air]
eos = "stiffened_gas"
gamma = 1.4
[[regions]]
x = [0.0, 0.000075]
y = [0.0, 0.005]
material = "air"
rho = 1.2
p = 1e5
[[regions]]
x = [0.0, 0.000075]
y = [0.005, 0.01]
material = "aluminium"
v = 800.0
p = 1e5
[[regions]]
x = [0.0, 0.000075]
y = [0.01, 0.05]
material = "aluminium"
p = 1e5
"#;
    let scene = Scene::from_toml(text, None).unwrap();
    let dir = out_dir("breakdown_2d");
    let err = scene.run(&dir, false).unwrap_err();
    eprintln!("{err}");
    assert!(matches!(err, Error::NonPhysicalState(_)), "{err}");
    assert!(err.to_string().contains("in cell ("), "{err}");
    let header = vti_header(&dir.join("last_good_state.vti"));
    assert!(vti_cell_arrays(&header).iter().any(|n| n == "sigma_xy"));
    assert!(!dir.join("fields_0.vti").exists());
    // The checkpoint of the last good state carries the scene's text.
    let ckpt = dir.join("last_good_state.ckpt");
    assert_eq!(
        solidfluid::checkpoint::read_scene(&ckpt)
            .unwrap()
            .as_deref(),
        Some(text)
    );
    assert!(!dir.join("last_good_state.ckpt.tmp").exists());
}

/// A 1D run that breaks down writes `last_good_state.csv` and `last_good_state.ckpt`
/// (with the scene's text) before returning the error: the receding plate of
/// `a_2d_breakdown_writes_the_last_good_state` along `x`. A run that does not break down
/// writes neither.
#[test]
fn a_1d_breakdown_writes_the_last_good_state_and_a_checkpoint() {
    let text = r#"
[domain]
x = [0.0, 0.05]
cells = 2000
[time]
end = 2e-6
[numerics]
residual_solid_reset = 0.0
[materials.aluminium]
eos = "stiffened_gas"
gamma = 3.4
p_inf = 21.5e9
rho0 = 2700.0
shear_modulus = 24.8e9
[materials.air]
eos = "stiffened_gas"
gamma = 1.4
[[regions]]
x = [0.0, 0.005]
material = "air"
rho = 1.2
p = 1e5
[[regions]]
x = [0.005, 0.01]
material = "aluminium"
u = 800.0
p = 1e5
[[regions]]
x = [0.01, 0.05]
material = "aluminium"
p = 1e5
"#;
    let scene = Scene::from_toml(text, None).unwrap();
    let dir = out_dir("breakdown_1d");
    let err = scene.run(&dir, false).unwrap_err();
    assert!(matches!(err, Error::NonPhysicalState(_)), "{err}");
    assert!(dir.join("last_good_state.csv").exists());
    let ckpt = dir.join("last_good_state.ckpt");
    assert_eq!(
        solidfluid::checkpoint::read_scene(&ckpt)
            .unwrap()
            .as_deref(),
        Some(text)
    );

    let sod = Scene::from_file(&root().join("scenes/sod.toml")).unwrap();
    let dir = out_dir("no_breakdown_1d");
    sod.run(&dir, false).unwrap();
    assert!(!dir.join("last_good_state.ckpt").exists());
    assert!(!dir.join("last_good_state.csv").exists());
}

/// The 1D and 2D entry points refuse the other dimension's scenes with an error, and
/// `Scene::run` handles both.
#[test]
fn simulate_and_simulate_plane_refuse_the_other_dimension() {
    let line = Scene::from_file(&root().join("scenes/sod.toml")).unwrap();
    let plane = Scene::from_file(&root().join("scenes/explosion_2d.toml")).unwrap();
    let e = line
        .simulate_plane(false, |_| Ok(()), |_| Ok(()))
        .unwrap_err();
    assert!(e.to_string().contains("1D scene"), "{e}");
    let e = plane.simulate(false, |_| Ok(()), |_| Ok(())).unwrap_err();
    assert!(e.to_string().contains("2D scene"), "{e}");
}

/// `time.maps` chooses the fields drawn as colour maps: each is written at each output
/// (the density as `density_<k>.png`, another field `f` as `f_<k>.png`), and only those.
#[cfg(feature = "plot")]
#[test]
fn chosen_fields_are_drawn_as_maps() {
    let text = std::fs::read_to_string(root().join("scenes/explosion_2d.toml")).unwrap();
    let text = text.replacen("[time]", "[time]\nmaps = [\"rho\", \"p\", \"sigma_xy\"]", 1);
    let scene = Scene::from_toml(&text, None).unwrap();
    let dir = out_dir("chosen_maps");
    let summary = scene.run(&dir, false).unwrap();
    let outputs = scene.outputs().len();
    for k in 0..outputs {
        for stem in ["density", "p", "sigma_xy"] {
            let png = dir.join(format!("{stem}_{k}.png"));
            let bytes = std::fs::read(&png).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", png.display());
            assert!(summary.files.contains(&png));
        }
        assert!(!dir.join(format!("u_{k}.png")).exists());
    }
}

/// `numerics.retries` and `first_order_retry` are accepted and cost nothing where no step
/// fails: the Sod scene runs bit for bit as without them and reports no recovery (the
/// retries themselves are tested on the drivers in tests/safety.rs).
#[test]
fn retries_in_a_scene() {
    let text = std::fs::read_to_string(root().join("scenes/sod.toml")).unwrap();
    let safe = text.replacen(
        "[numerics]",
        "[numerics]\nretries = 3\nfirst_order_retry = true",
        1,
    );
    assert_ne!(safe, text, "sod.toml has a [numerics] table");
    let run = |t: &str, name: &str| {
        let scene = Scene::from_toml(t, None).unwrap();
        let dir = out_dir(name);
        let summary = scene.run(&dir, false).unwrap();
        (summary, std::fs::read(dir.join("profile_0.csv")).unwrap())
    };
    let (plain, plain_csv) = run(&text, "retries_plain");
    let (with, with_csv) = run(&safe, "retries_on");
    assert_eq!(with.recoveries, 0);
    assert_eq!(plain.steps, with.steps);
    assert_eq!(plain_csv, with_csv);
}
