//! The checks of distributed runs against single-rank runs computed in the same process,
//! shared by `tests/mpi.rs` (ranks over MPI) and `tests/decomposed.rs` (ranks as threads
//! of one process): every rank also runs the whole grid serially and compares its own
//! rows, time steps and errors with it, bit for bit. Every rank must run the same checks
//! in the same order: they are collective.

use std::path::PathBuf;
use std::sync::Arc;

use crate::common::{copper_impact_model, copper_impact_states, sf_prim, state_of};
use nalgebra::SVector;
use solidfluid::model::{GhostFluid, Model, SolidFluid, TwoFluid, Vector, Wall};
use solidfluid::parallel::{Communicator, Decomposition, HALO};
use solidfluid::relax::{ImpactRelaxations, PressureRelaxation, Relaxation, impact_relaxations};
use solidfluid::riemann::{Hllc, RiemannSolver};
use solidfluid::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, PlaneSimulation,
    Reconstruction, Safety, Splitting, TimeStepping,
};
use solidfluid::{Error, Fluid, Solid, StiffenedGas, presets};

pub type Check = Result<(), String>;

/// Every rank's view of the others.
pub type Comm = Arc<dyn Communicator>;

/// A named check.
pub type Named = (&'static str, fn(&Comm) -> Check);

/// A scene: the whole grid's states and how to run it.
struct Scene<M: Model<f64>, X> {
    model: M,
    relax: X,
    grid: Grid2<f64>,
    settings: PlaneSettings<f64>,
    states: Vec<M::State>,
}

impl<M: Model<f64> + Clone, X: Relaxation<f64, M> + Clone> Scene<M, X>
where
    Hllc: RiemannSolver<f64, M>,
{
    fn serial(&self) -> PlaneSimulation<f64, M, Hllc, X> {
        let (m, x) = (self.model.clone(), self.relax.clone());
        PlaneSimulation::new(m, Hllc, x, self.grid, self.settings, self.states.clone())
            .expect("serial simulation")
    }

    fn distributed(&self, d: &Decomposition) -> Result<PlaneSimulation<f64, M, Hllc, X>, Error> {
        let nx = self.grid.x.cells();
        let rows = d.owned(d.rank());
        let mine = self.states[nx * rows.start..nx * rows.end].to_vec();
        let (m, x) = (self.model.clone(), self.relax.clone());
        PlaneSimulation::new_distributed(m, Hllc, x, self.grid, self.settings, d.clone(), mine)
    }
}

fn settings(boundaries: PlaneBoundaries, splitting: Splitting) -> PlaneSettings<f64> {
    PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries,
        splitting,
        threads: Some(1),
        geometry: Geometry::Planar,
    }
}

/// A copper square at 800 m/s hitting a copper plate in air across the slab boundaries,
/// with the swapped ghost fluid (`examples/plate_impact.rs` at low resolution); moving
/// along `y` (across the slabs) when `rotated`.
fn impact(cells: usize, rotated: bool) -> Scene<SolidFluid, ImpactRelaxations<f64>> {
    let model = copper_impact_model(true);
    let (grid, states) = copper_impact_states(&model, cells, rotated);
    Scene {
        model,
        relax: impact_relaxations(),
        grid,
        settings: settings(
            PlaneBoundaries::all(Boundary::Transmissive),
            Splitting::Alternating,
        ),
        states,
    }
}

/// A gas explosion (two-fluid model) off centre.
fn gas(nx: usize, ny: usize) -> Scene<TwoFluid<StiffenedGas>, PressureRelaxation> {
    let air = *presets::air::<f64>().eos();
    let heavy = StiffenedGas::new(1.6, 0.0).unwrap();
    let model = TwoFluid::new(heavy, air);
    let grid = Grid2::new(
        Grid::new(-1.0, 1.0, nx).unwrap(),
        Grid::new(-1.0, 1.0, ny).unwrap(),
    );
    let eps = 1e-6;
    let mut states = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = grid.centre(i, j);
            let w = if (x - 0.2f64).powi(2) + (y + 0.1f64).powi(2) < 0.16 {
                SVector::from([1.0 - eps, 1.0, 0.125, 0.0, 0.0, 1.0, 1.0])
            } else {
                SVector::from([eps, 1.0, 0.125, 0.0, 0.0, 0.1, 0.1])
            };
            states.push(state_of(&model, &w));
        }
    }
    Scene {
        model,
        relax: PressureRelaxation::default(),
        grid,
        settings: settings(
            PlaneBoundaries::all(Boundary::Transmissive),
            Splitting::Alternating,
        ),
        states,
    }
}

/// An elastic aluminium plate, `y` in [15, 30] mm, receding at 800 m/s along `y` from
/// the air below it, without the residual-solid reset: on 6 × 40 cells the step that
/// ends at about 3.96 us fails in row 11 (`tests/safety.rs` has the 1D version).
fn receding_plate() -> Scene<SolidFluid, PressureRelaxation> {
    let al: Solid = presets::aluminium_wilkins();
    let air: Fluid = presets::air();
    let model = SolidFluid::new(al.elastic(), air)
        .with_sliding(0.5, Some(GhostFluid::Swapped))
        .unwrap();
    let (nx, ny) = (6, 40);
    let grid = Grid2::new(
        Grid::new(0.0, 0.01, nx).unwrap(),
        Grid::new(0.0, 0.05, ny).unwrap(),
    );
    let mut states = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (_, y) = grid.centre(i, j);
            let (alpha, v) = match y {
                y if y < 0.015 => (1e-6, 0.0),
                y if y < 0.03 => (1.0 - 1e-6, 800.0),
                _ => (1.0 - 1e-6, 0.0),
            };
            let w = sf_prim(&model, alpha, 2700.0, 1.2, 0.0, v, 1e5);
            states.push(state_of(&model, &w));
        }
    }
    Scene {
        model,
        relax: PressureRelaxation::default(),
        grid,
        settings: settings(
            PlaneBoundaries::all(Boundary::Transmissive),
            Splitting::Alternating,
        ),
        states,
    }
}

/// Whether two state slices are equal bit for bit.
fn same_bits<S: Vector<f64>>(a: &[S], b: &[S]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (0..S::LEN).all(|k| x[k].to_bits() == y[k].to_bits()))
}

/// `steps` steps of the scene on one rank and distributed over `d`: equal time steps
/// and, on this rank's rows, equal states, bit for bit.
fn compare<M, X>(scene: &Scene<M, X>, d: &Decomposition, steps: usize) -> Check
where
    M: Model<f64> + Clone,
    X: Relaxation<f64, M> + Clone,
    Hllc: RiemannSolver<f64, M>,
{
    let mut serial = scene.serial();
    let mut dist = scene.distributed(d).map_err(|e| e.to_string())?;
    let nx = scene.grid.x.cells();
    let rows = dist.owned_rows();
    for k in 0..steps {
        let a = serial.step().map_err(|e| format!("serial step {k}: {e}"))?;
        let b = dist
            .step()
            .map_err(|e| format!("distributed step {k}: {e}"))?;
        if a.to_bits() != b.to_bits() {
            return Err(format!("step {k}: dt {a:e} (serial) != {b:e}"));
        }
    }
    if !same_bits(
        &serial.states()[nx * rows.start..nx * rows.end],
        dist.states(),
    ) {
        return Err(format!("rows {rows:?} differ after {steps} steps"));
    }
    Ok(())
}

/// Slabs as equal as can be, and unequal ones: the first ranks get `HALO`, `HALO + 1`,
/// ... rows, the last the rest.
fn decompositions(comm: &Comm, ny: usize) -> Vec<(&'static str, Decomposition)> {
    let size = comm.size();
    let mut rows: Vec<usize> = (0..size - 1).map(|r| HALO + r).collect();
    rows.push(ny - rows.iter().sum::<usize>());
    vec![
        ("even", Decomposition::even(comm.clone(), ny).unwrap()),
        ("unequal", Decomposition::new(comm.clone(), rows).unwrap()),
    ]
}

/// Slabs where the first one ends at row `first` (the rest as equal as can be).
fn first_slab(comm: &Comm, ny: usize, first: usize) -> Decomposition {
    let size = comm.size();
    let mut rows = vec![first];
    if size > 1 {
        let rest = ny - first;
        rows.extend((1..size).map(|r| rest / (size - 1) + usize::from(r <= rest % (size - 1))));
    } else {
        rows[0] = ny;
    }
    Decomposition::new(comm.clone(), rows).unwrap()
}

fn impact_matches(comm: &Comm) -> Check {
    for rotated in [false, true] {
        let scene = impact(28, rotated);
        let mut layouts = decompositions(comm, 28);
        // The projectile (rows 8 to 11 when rotated) leaves row 8 at about the 5th step:
        // the ghost-fluid correction of that row reads row 7's new state.
        layouts.push(("at the projectile's back", first_slab(comm, 28, 8)));
        for (name, d) in layouts {
            compare(&scene, &d, 16).map_err(|e| format!("{name}, rotated {rotated}: {e}"))?;
        }
    }
    Ok(())
}

/// Averaged splitting, walls, a periodic `x` direction and a thread pool of 2.
fn averaged_walls_periodic_threads_match(comm: &Comm) -> Check {
    let mut scene = impact(24, true);
    scene.settings.splitting = Splitting::Averaged;
    scene.settings.threads = Some(2);
    scene.settings.boundaries = PlaneBoundaries {
        x: [Boundary::Periodic; 2],
        y: [Boundary::Wall(Wall::NoSlip), Boundary::Wall(Wall::Slip)],
    };
    for (name, d) in decompositions(comm, 24) {
        compare(&scene, &d, 10).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

/// The axisymmetric geometry: a copper cylinder on the axis hitting a disc; each slab
/// takes the radii of its own rows.
fn axisymmetric_matches(comm: &Comm) -> Check {
    let mut scene = impact(26, false);
    // The impact scene's lower half about the axis y = 0: shift the rows down.
    let nx = 26;
    let shift = 13 * nx;
    let top = scene.states[shift..].to_vec();
    scene.states = top.iter().chain(top.iter()).copied().collect();
    scene.settings.geometry = Geometry::Axisymmetric;
    scene.settings.boundaries.y[0] = Boundary::Wall(Wall::Slip);
    for (name, d) in decompositions(comm, 26) {
        compare(&scene, &d, 12).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

fn gas_matches(comm: &Comm) -> Check {
    let scene = gas(20, 30);
    for (name, d) in decompositions(comm, 30) {
        compare(&scene, &d, 20).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

/// The error of a distributed step is the single-rank one, with the rank that owns the
/// cell, on every rank; the states stay the last good ones.
fn same_failure<M, X>(
    serial: &mut PlaneSimulation<f64, M, Hllc, X>,
    dist: &mut PlaneSimulation<f64, M, Hllc, X>,
    d: &Decomposition,
    steps: usize,
) -> Check
where
    M: Model<f64>,
    X: Relaxation<f64, M>,
    Hllc: RiemannSolver<f64, M>,
{
    let nx = serial.grid().x.cells();
    for k in 0..steps {
        match (serial.step(), dist.step()) {
            (Ok(a), Ok(b)) if a.to_bits() == b.to_bits() => continue,
            (Ok(a), Ok(b)) => return Err(format!("step {k}: dt {a:e} != {b:e}")),
            (Err(Error::NonPhysicalState(a)), Err(Error::NonPhysicalState(b))) => {
                let cell = a.cell.clone().ok_or("serial error without a cell")?;
                let owner = d.owner(cell[1]);
                if b != a.clone().at_rank(owner) {
                    return Err(format!("step {k}: serial error `{a}`, distributed `{b}`"));
                }
                let rows = dist.owned_rows();
                if !same_bits(
                    &serial.states()[nx * rows.start..nx * rows.end],
                    dist.states(),
                ) {
                    return Err("states after the failed step differ".into());
                }
                return Ok(());
            }
            (a, b) => return Err(format!("step {k}: serial {a:?}, distributed {b:?}")),
        }
    }
    Err(format!("no failure in {steps} steps"))
}

/// A state made invalid on one rank, and a step that breaks down in the last row of a
/// slab, in the first row of one, and inside one; with and without retries.
fn failures_match(comm: &Comm) -> Check {
    let ny = 30;
    for (name, d) in decompositions(comm, ny) {
        // A negative density on the last rank, put there through `states_mut`.
        let scene = gas(20, ny);
        let (mut serial, mut dist) = (
            scene.serial(),
            scene.distributed(&d).map_err(|e| e.to_string())?,
        );
        for _ in 0..3 {
            serial.step().map_err(|e| e.to_string())?;
            dist.step().map_err(|e| e.to_string())?;
        }
        let (i, j) = (7, ny - 2);
        serial.states_mut()[i + 20 * j][1] = -1.0;
        if dist.owned_rows().contains(&j) {
            let r = j - dist.owned_rows().start;
            dist.states_mut()[i + 20 * r][1] = -1.0;
        }
        same_failure(&mut serial, &mut dist, &d, 2)
            .map_err(|e| format!("{name}, invalid state: {e}"))?;
    }
    // The receding plate fails in row 11: slabs ending after it, starting at it, and
    // even ones.
    let scene = receding_plate();
    let layouts = [
        ("even", Decomposition::even(comm.clone(), 40).unwrap()),
        ("ending at row 11", first_slab(comm, 40, 12)),
        ("starting at row 11", first_slab(comm, 40, 11)),
    ];
    for (name, d) in layouts {
        for safety in [
            Safety::default(),
            Safety {
                halvings: 2,
                first_order: true,
            },
        ] {
            let mut serial = scene.serial();
            let mut dist = scene.distributed(&d).map_err(|e| e.to_string())?;
            serial.set_safety(safety);
            dist.set_safety(safety);
            same_failure(&mut serial, &mut dist, &d, 200)
                .map_err(|e| format!("receding plate, {name}, {safety:?}: {e}"))?;
            if serial.recoveries() != dist.recoveries() {
                return Err(format!("{name}: recoveries differ"));
            }
        }
    }
    Ok(())
}

/// A checkpoint saved on one rank restores on all of them, and one saved by all of them
/// is the single-rank file, byte for byte, and restores on one rank.
fn checkpoints_cross_rank_counts(comm: &Comm) -> Check {
    // One directory per test program and number of ranks.
    let program = std::env::current_exe()
        .ok()
        .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_default();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("checkpoints-{program}-{}", comm.size()));
    let barrier = || comm.all_gather(&[]);
    if comm.rank() == 0 {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    }
    barrier();
    let scene = impact(28, true);
    let nx = 28;
    for (name, d) in decompositions(comm, 28) {
        let one = dir.join(format!("{name}-one-rank.ckpt"));
        let many = dir.join(format!("{name}-many-ranks.ckpt"));
        let again = dir.join(format!("{name}-one-rank-again.ckpt"));
        let mut serial = scene.serial();
        for _ in 0..5 {
            serial.step().map_err(|e| e.to_string())?;
        }
        if comm.rank() == 0 {
            serial
                .save_checkpoint(&one, Some("scene text"))
                .map_err(|e| e.to_string())?;
        }
        barrier();
        // One rank's checkpoint on all ranks, run on.
        let mut dist = scene.distributed(&d).map_err(|e| e.to_string())?;
        let text = dist
            .restore_checkpoint(&one)
            .map_err(|e| format!("{name}: {e}"))?;
        if text.as_deref() != Some("scene text") || dist.steps() != 5 {
            return Err(format!(
                "{name}: restored {text:?} after {} steps",
                dist.steps()
            ));
        }
        for _ in 0..5 {
            let (a, b) = (serial.step(), dist.step());
            match (a, b) {
                (Ok(a), Ok(b)) if a.to_bits() == b.to_bits() => {}
                (a, b) => {
                    return Err(format!(
                        "{name}: after restart serial {a:?}, distributed {b:?}"
                    ));
                }
            }
        }
        let rows = dist.owned_rows();
        if !same_bits(
            &serial.states()[nx * rows.start..nx * rows.end],
            dist.states(),
        ) {
            return Err(format!("{name}: rows {rows:?} differ after the restart"));
        }
        // All ranks' checkpoint is the one-rank file, and restores on one rank.
        dist.save_checkpoint(&many, Some("scene text"))
            .map_err(|e| e.to_string())?;
        if comm.rank() == 0 {
            serial
                .save_checkpoint(&again, Some("scene text"))
                .map_err(|e| e.to_string())?;
        }
        barrier();
        let bytes = |p: &PathBuf| std::fs::read(p).map_err(|e| e.to_string());
        if bytes(&many)? != bytes(&again)? {
            return Err(format!(
                "{name}: the distributed checkpoint differs from the serial one"
            ));
        }
        let mut back = scene.serial();
        back.restore_checkpoint(&many).map_err(|e| e.to_string())?;
        if !same_bits(back.states(), serial.states()) || back.steps() != serial.steps() {
            return Err(format!(
                "{name}: the distributed checkpoint restores other states"
            ));
        }
        barrier();
    }
    // A missing file is the same error on every rank.
    let mut dist = scene
        .distributed(&Decomposition::even(comm.clone(), 28).unwrap())
        .map_err(|e| e.to_string())?;
    match dist.restore_checkpoint(&dir.join("missing.ckpt")) {
        Err(Error::Io(e)) if e.to_string().contains("No such file") => Ok(()),
        other => Err(format!("missing checkpoint: {other:?}")),
    }
}

/// Wrong decompositions are errors on every rank, never a hang or a panic.
fn bad_decompositions_are_errors(comm: &Comm) -> Check {
    let size = comm.size();
    if Decomposition::new(comm.clone(), vec![10; size + 1]).is_ok() {
        return Err("a slab list of the wrong length was accepted".into());
    }
    if Decomposition::new(comm.clone(), vec![HALO - 1; size]).is_ok() {
        return Err("slabs thinner than the halo were accepted".into());
    }
    let scene = gas(20, 30);
    let d = Decomposition::new(comm.clone(), vec![HALO + 1; size]).unwrap();
    match scene.distributed(&d) {
        Err(Error::InvalidParameter { parameter, .. }) if parameter == "decomposition rows" => {}
        other => return Err(format!("rows not adding up to ny: {:?}", other.map(|_| ()))),
    }
    if size > 1 {
        let mut periodic = gas(20, 30);
        periodic.settings.boundaries.y = [Boundary::Periodic; 2];
        let d = Decomposition::even(comm.clone(), 30).unwrap();
        if periodic.distributed(&d).is_ok() {
            return Err("periodic y over several ranks was accepted".into());
        }
    }
    Ok(())
}

/// Runs every check on this rank; each rank prints what failed on it and rank 0 which
/// checks passed on all. Returns the number of checks that failed on some rank.
pub fn run_checks(comm: &Comm) -> usize {
    let checks: [Named; 7] = [
        ("impact matches the single-rank run", impact_matches),
        (
            "averaged splitting, walls, periodic x, 2 threads match",
            averaged_walls_periodic_threads_match,
        ),
        ("axisymmetric run matches", axisymmetric_matches),
        ("gas explosion matches", gas_matches),
        (
            "failures are the single-rank errors on all ranks",
            failures_match,
        ),
        (
            "checkpoints cross rank counts",
            checkpoints_cross_rank_counts,
        ),
        (
            "bad decompositions are errors",
            bad_decompositions_are_errors,
        ),
    ];
    let mut failed = 0;
    for (name, check) in checks {
        let result = check(comm);
        let all = comm.all_gather(&[u8::from(result.is_err())]);
        let anywhere = all.iter().any(|b| b.first() == Some(&1));
        match result {
            Ok(()) if !anywhere => {
                if comm.rank() == 0 {
                    println!("ok: {name} ({} ranks)", comm.size());
                }
            }
            Ok(()) => {}
            Err(e) => eprintln!("FAILED on rank {}: {name}: {e}", comm.rank()),
        }
        failed += usize::from(anywhere);
    }
    if failed > 0 && comm.rank() == 0 {
        eprintln!("{failed} check(s) failed");
    }
    failed
}
