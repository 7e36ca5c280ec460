//! Checkpoints (`solidfluid::checkpoint`): a run stopped, saved, restored into a fresh
//! simulation and run on gives the same states, time and step count, bit for bit, as one
//! that ran straight through, in 1D and in 2D with both splittings; and every damaged or
//! mismatched file is refused with a clear error, never a panic.

mod common;

use common::{copper_impact_model, copper_impact_states, simulation, state_of, water_air};
use nalgebra::SVector;
use proptest::prelude::*;
use solidfluid::checkpoint::{MAGIC, VERSION, read_scene};
use solidfluid::model::{GhostFluid, Model, SolidFluid, TwoFluid};
use solidfluid::relax::{
    PlasticRelaxation, PlasticVariant, PressureRelaxation, Relaxation, ResidualSolidReset,
};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Settings, Simulation, Splitting, TimeStepping,
};
use solidfluid::{Error, StiffenedGas, presets};
use std::path::{Path, PathBuf};

const MUSCL: Reconstruction = Reconstruction::Muscl(Limiter::Minmod);

/// A fresh directory for one test.
fn dir(test: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("checkpoint-{test}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

type WilkinsRelax = (
    ResidualSolidReset<f64>,
    (PlasticRelaxation<f64>, PressureRelaxation),
);

fn wilkins_relax() -> WilkinsRelax {
    (
        ResidualSolidReset { alpha_max: 0.01 },
        (
            PlasticRelaxation::new(PlasticVariant::Instantaneous).unwrap(),
            PressureRelaxation::default(),
        ),
    )
}

/// Wilkins' flying plate (tests/wilkins.rs) on `cells` cells.
fn wilkins(cells: usize) -> Simulation<f64, SolidFluid, Hllc, WilkinsRelax> {
    let model = SolidFluid::new(presets::aluminium_wilkins(), presets::air())
        .with_sliding(0.5, Some(GhostFluid::Swapped))
        .unwrap();
    let grid = Grid::new(0.0, 0.05, cells).unwrap();
    let eps = 1e-6;
    let states = (0..cells)
        .map(|i| {
            let (alpha_s, u) = match grid.centre(i) {
                x if x < 0.005 => (eps, 0.0),
                x if x < 0.01 => (1.0 - eps, 800.0),
                _ => (1.0 - eps, 0.0),
            };
            let w = SVector::from([
                alpha_s, 2700.0, 1.2, u, 0.0, 1e5, 1e5, 1.0, 0.0, 0.0, 1.0, 1.0,
            ]);
            state_of(&model, &w)
        })
        .collect();
    let settings = Settings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    };
    Simulation::new(model, Hllc, wilkins_relax(), grid, settings, states).unwrap()
}

type Tube = Simulation<f64, TwoFluid<StiffenedGas>, Hllc, PressureRelaxation>;

/// The water–air shock tube on `cells` cells of `[0, 1]`.
fn water_air_tube(cells: usize) -> Tube {
    let eps = 1e-6;
    simulation(
        water_air(),
        Hllc,
        Grid::new(0.0, 1.0, cells).unwrap(),
        MUSCL,
        0.8,
        [Boundary::Transmissive; 2],
        move |x| {
            if x < 0.7 {
                SVector::from([1.0 - eps, 1000.0, 50.0, 0.0, 0.0, 1e9, 1e9])
            } else {
                SVector::from([eps, 1000.0, 50.0, 0.0, 0.0, 1e5, 1e5])
            }
        },
    )
}

/// Runs `steps` steps straight, and `steps / 2` steps, a save, a restore into a fresh
/// simulation and the rest; the two must agree bit for bit.
fn restart_1d<M, R, X>(make: impl Fn() -> Simulation<f64, M, R, X>, steps: usize, test: &str)
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let path = dir(test).join("run.ckpt");
    let mut straight = make();
    for _ in 0..steps {
        straight.step().unwrap();
    }
    let mut first = make();
    for _ in 0..steps / 2 {
        first.step().unwrap();
    }
    first.save_checkpoint(&path, Some("scene text")).unwrap();
    let mut second = make();
    let scene = second.restore_checkpoint(&path).unwrap();
    assert_eq!(scene.as_deref(), Some("scene text"));
    assert_eq!(second.steps(), steps / 2);
    assert_eq!(second.time().to_bits(), first.time().to_bits());
    assert!(second.states() == first.states());
    for _ in steps / 2..steps {
        second.step().unwrap();
    }
    assert_eq!(second.steps(), straight.steps());
    assert_eq!(second.time().to_bits(), straight.time().to_bits());
    assert!(
        second.states() == straight.states(),
        "the restarted run differs from the straight one"
    );
    assert!(second.profiles().unwrap() == straight.profiles().unwrap());
}

#[test]
fn wilkins_plate_restarts_bit_for_bit() {
    restart_1d(|| wilkins(400), 80, "wilkins");
}

#[test]
fn water_air_tube_restarts_bit_for_bit() {
    restart_1d(|| water_air_tube(200), 60, "tube");
}

/// The copper impact of tests/plane.rs on `cells` x `cells`.
fn impact(
    cells: usize,
    splitting: Splitting,
) -> PlaneSimulation<f64, SolidFluid, Hllc, WilkinsRelax> {
    let model = copper_impact_model(true);
    let (grid, states) = copper_impact_states(&model, cells, false);
    let settings = PlaneSettings {
        reconstruction: MUSCL,
        cfl: 0.8,
        boundaries: PlaneBoundaries::all(Boundary::Transmissive),
        splitting,
        threads: None,
        geometry: Geometry::Planar,
    };
    PlaneSimulation::new(model, Hllc, wilkins_relax(), grid, settings, states).unwrap()
}

/// As [`restart_1d`] for the plane driver, saving after an odd number of steps (the
/// alternating splitting must resume with the `y`-sweep first) and restoring into a
/// simulation that has already stepped once (its cached frame must be replaced).
fn restart_2d<M, R, X>(make: impl Fn() -> PlaneSimulation<f64, M, R, X>, test: &str)
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let (before, after) = (7, 6);
    let path = dir(test).join("run.ckpt");
    let mut straight = make();
    for _ in 0..before + after {
        straight.step().unwrap();
    }
    let mut first = make();
    for _ in 0..before {
        first.step().unwrap();
    }
    first.save_checkpoint(&path, None).unwrap();
    let mut second = make();
    second.step().unwrap();
    assert_eq!(second.restore_checkpoint(&path).unwrap(), None);
    assert_eq!(second.steps(), before);
    for _ in 0..after {
        second.step().unwrap();
    }
    assert_eq!(second.steps(), straight.steps());
    assert_eq!(second.time().to_bits(), straight.time().to_bits());
    assert!(
        second.states() == straight.states(),
        "the restarted run differs from the straight one"
    );
}

#[test]
fn plane_impact_restarts_bit_for_bit_alternating() {
    restart_2d(|| impact(40, Splitting::Alternating), "impact-alternating");
}

#[test]
fn plane_impact_restarts_bit_for_bit_averaged() {
    restart_2d(|| impact(40, Splitting::Averaged), "impact-averaged");
}

/// A small valid checkpoint (the tube on 10 cells after 3 steps) and its bytes.
fn small_checkpoint(test: &str) -> (PathBuf, Vec<u8>) {
    let path = dir(test).join("small.ckpt");
    let mut sim = water_air_tube(10);
    for _ in 0..3 {
        sim.step().unwrap();
    }
    sim.save_checkpoint(&path, Some("[scene]\nname = \"tube\"\n"))
        .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    (path, bytes)
}

/// The reason of an [`Error::Checkpoint`], or a panic.
fn reason(e: Error) -> String {
    match e {
        Error::Checkpoint { reason, .. } => reason,
        other => panic!("expected a checkpoint error, got {other:?}"),
    }
}

/// Restores `bytes` (written to `path`) into a fresh 10-cell tube; the tube is left as
/// it was on error.
fn restore_bytes(path: &Path, bytes: &[u8]) -> solidfluid::Result<Option<String>> {
    std::fs::write(path, bytes).unwrap();
    let mut sim = water_air_tube(10);
    let before = sim.states().to_vec();
    let r = sim.restore_checkpoint(path);
    if r.is_err() {
        assert!(sim.states() == before.as_slice() && sim.time() == 0.0 && sim.steps() == 0);
    }
    r
}

/// The bytes with the checksum recomputed.
fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// Offset of the time field of a 1D checkpoint.
fn time_offset(bytes: &[u8]) -> usize {
    let names = u32::from_le_bytes(bytes[20..24].try_into().unwrap()) as usize;
    24 + names + 8 + 16
}

#[test]
fn a_valid_checkpoint_round_trips_with_its_scene() {
    let (path, bytes) = small_checkpoint("valid");
    assert_eq!(bytes[..8], MAGIC);
    assert_eq!(bytes[8..12], VERSION.to_le_bytes());
    let scene = restore_bytes(&path, &bytes).unwrap();
    assert_eq!(scene.as_deref(), Some("[scene]\nname = \"tube\"\n"));
    assert_eq!(read_scene(&path).unwrap(), scene);
}

#[test]
fn every_truncation_is_refused() {
    let (path, bytes) = small_checkpoint("truncated");
    for len in 0..bytes.len() {
        let r = reason(restore_bytes(&path, &bytes[..len]).unwrap_err());
        assert!(
            len < 8 || r.contains("truncated"),
            "length {len}: {r} (expected truncated)"
        );
    }
    let mut longer = bytes.clone();
    longer.push(0);
    let r = reason(restore_bytes(&path, &longer).unwrap_err());
    assert!(r.contains("1 unexpected bytes"), "{r}");
}

#[test]
fn a_flipped_byte_fails_the_checksum() {
    let (path, bytes) = small_checkpoint("flipped");
    let mut bad = bytes.clone();
    let k = bytes.len() - 20;
    bad[k] ^= 0x10;
    let r = reason(restore_bytes(&path, &bad).unwrap_err());
    assert!(r.contains("checksum mismatch"), "{r}");
}

#[test]
fn wrong_magic_and_future_version_are_refused() {
    let (path, bytes) = small_checkpoint("magic");
    let mut bad = bytes.clone();
    bad[0] = b'X';
    let r = reason(restore_bytes(&path, &bad).unwrap_err());
    assert!(r.contains("not a checkpoint"), "{r}");
    let r = reason(restore_bytes(&path, b"# a text file\n").unwrap_err());
    assert!(r.contains("not a checkpoint"), "{r}");

    let mut future = bytes.clone();
    future[8..12].copy_from_slice(&(VERSION + 1).to_le_bytes());
    let r = reason(restore_bytes(&path, &reseal(future)).unwrap_err());
    assert!(
        r.contains(&format!("version {} is not supported", VERSION + 1)),
        "{r}"
    );
}

#[test]
fn non_finite_time_and_non_physical_states_are_refused() {
    let (path, bytes) = small_checkpoint("non-finite");
    let t = time_offset(&bytes);
    for bad_time in [f64::NAN, f64::INFINITY, -1.0] {
        let mut bad = bytes.clone();
        bad[t..t + 8].copy_from_slice(&bad_time.to_le_bytes());
        let r = reason(restore_bytes(&path, &reseal(bad)).unwrap_err());
        assert!(r.contains("is not a finite non-negative number"), "{r}");
    }
    // The partial density of phase 1 of cell 3 made negative.
    let scene_len = u64::from_le_bytes(bytes[t + 16..t + 24].try_into().unwrap()) as usize;
    let states = t + 24 + scene_len;
    let k = states + 3 * 8 * 8;
    let mut bad = bytes.clone();
    bad[k..k + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    let r = reason(restore_bytes(&path, &reseal(bad)).unwrap_err());
    assert!(r.contains("not physical") && r.contains("cell (3)"), "{r}");
}

#[test]
fn mismatched_model_and_grid_are_refused() {
    let (path, _) = small_checkpoint("mismatch");
    // A two-fluid checkpoint into a solid–fluid simulation.
    let mut solid = wilkins(10);
    let r = reason(solid.restore_checkpoint(&path).unwrap_err());
    assert!(
        r.contains("checkpoint holds 8 state components (alpha1_rho1, alpha2_rho2,")
            && r.contains("the model has 13 (alpha_s_rho_s,"),
        "{r}"
    );
    // Another number of cells, other extents.
    let r = reason(water_air_tube(12).restore_checkpoint(&path).unwrap_err());
    assert!(
        r.contains("10 cells on [0, 1] m") && r.contains("12 cells on [0, 1] m"),
        "{r}"
    );
    let mut shifted = simulation(
        water_air(),
        Hllc,
        Grid::new(0.0, 2.0, 10).unwrap(),
        MUSCL,
        0.8,
        [Boundary::Transmissive; 2],
        |_| SVector::from([0.5, 1000.0, 50.0, 0.0, 0.0, 1e5, 1e5]),
    );
    let r = reason(shifted.restore_checkpoint(&path).unwrap_err());
    assert!(r.contains("[0, 2] m"), "{r}");
    // A 1D checkpoint into a 2D simulation.
    let r = reason(
        impact(4, Splitting::Alternating)
            .restore_checkpoint(&path)
            .unwrap_err(),
    );
    assert!(
        r.contains("checkpoint holds a 1D grid, the simulation is 2D"),
        "{r}"
    );
}

#[test]
fn writing_is_atomic() {
    let d = dir("atomic");
    let path = d.join("run.ckpt");
    let sim = water_air_tube(10);
    sim.save_checkpoint(&path, None).unwrap();
    sim.save_checkpoint(&path, None).unwrap();
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["run.ckpt"]);

    let missing = d.join("missing");
    let e = sim
        .save_checkpoint(&missing.join("run.ckpt"), None)
        .unwrap_err();
    assert!(matches!(e, Error::Io(_)), "{e:?}");
    assert!(!missing.exists());
    let names: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert_eq!(names.len(), 1);
    // Reading a missing file is an I/O error too.
    let e = water_air_tube(10)
        .restore_checkpoint(&missing.join("run.ckpt"))
        .unwrap_err();
    assert!(matches!(e, Error::Io(_)), "{e:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_bytes_are_refused(bytes in proptest::collection::vec(any::<u8>(), 0..600),
                                magic in any::<bool>()) {
        let path = dir("random").join("random.ckpt");
        let mut bytes = bytes;
        if magic && bytes.len() >= 12 {
            bytes[..8].copy_from_slice(&MAGIC);
            bytes[8..12].copy_from_slice(&VERSION.to_le_bytes());
        }
        prop_assert!(restore_bytes(&path, &bytes).is_err());
    }

    #[test]
    fn truncations_and_corruptions_are_refused(cut in any::<prop::sample::Index>(),
                                               at in any::<prop::sample::Index>(),
                                               flip in 1u8..=255) {
        let (path, bytes) = small_checkpoint("corrupt");
        let n = cut.index(bytes.len());
        prop_assert!(restore_bytes(&path, &bytes[..n]).is_err());
        let mut bad = bytes.clone();
        bad[at.index(bytes.len())] ^= flip;
        prop_assert!(restore_bytes(&path, &bad).is_err());
    }
}
