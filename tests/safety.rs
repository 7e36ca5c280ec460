//! The drivers' safety policy ([`Safety`]): retries of a failed step at a halved CFL
//! number and at first order. It must cost nothing where no step fails (results bit for
//! bit those of a run without it), leave the last good state in place where every retry
//! fails, and count the steps it rescued.

mod common;

use common::{aluminium_air, sf_prim, state_of, water_air};
use nalgebra::SVector;
use solidfluid::Error;
use solidfluid::model::GhostFluid;
use solidfluid::relax::PressureRelaxation;
use solidfluid::riemann::Hllc;
use solidfluid::scheme::{
    Boundary, Grid, Limiter, Reconstruction, Safety, Settings, Simulation, TimeStepping,
};

const FULL: Safety = Safety {
    halvings: 3,
    first_order: true,
};

fn settings() -> Settings<f64> {
    Settings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: [Boundary::Transmissive; 2],
    }
}

#[test]
fn a_policy_that_never_acts_changes_nothing() {
    let model = water_air();
    let grid = Grid::new(0.0, 1.0, 200).unwrap();
    let states: Vec<_> = (0..200)
        .map(|i| {
            let (a, p) = if grid.centre(i) < 0.7 {
                (1.0 - 1e-6, 1e9)
            } else {
                (1e-6, 1e5)
            };
            state_of(&model, &SVector::from([a, 1000.0, 50.0, 0.0, 0.0, p, p]))
        })
        .collect();
    let build = || {
        Simulation::new(
            model,
            Hllc,
            PressureRelaxation::default(),
            grid,
            settings(),
            states.clone(),
        )
        .unwrap()
    };
    let (mut plain, mut safe) = (build(), build());
    safe.set_safety(FULL);
    plain.run_until(240e-6).unwrap();
    safe.run_until(240e-6).unwrap();
    assert_eq!(safe.recoveries(), 0);
    assert_eq!(plain.steps(), safe.steps());
    assert!(
        plain.states() == safe.states(),
        "the policy changed a healthy run"
    );
}

/// An elastic aluminium plate receding from air at 800 m/s without the residual-solid
/// reset breaks down (tests/solid_fluid.rs). With retries some failing steps are rescued
/// (counted), the run gets further, and where every retry fails the error is returned with
/// the last good state and time in place.
#[test]
fn retries_rescue_steps_and_keep_the_last_good_state_when_they_cannot() {
    let model = aluminium_air()
        .with_sliding(0.5, Some(GhostFluid::Swapped))
        .unwrap();
    let grid = Grid::new(0.0, 0.05, 2000).unwrap();
    let states: Vec<_> = (0..2000)
        .map(|i| {
            let x = grid.centre(i);
            let (alpha, u) = match x {
                x if x < 0.005 => (1e-6, 0.0),
                x if x < 0.01 => (1.0 - 1e-6, 800.0),
                _ => (1.0 - 1e-6, 0.0),
            };
            state_of(&model, &sf_prim(&model, alpha, 2700.0, 1.2, u, 0.0, 1e5))
        })
        .collect();
    // Steps until the first failure: (time reached, the error, the state before it).
    let run = |safety: Safety| {
        let mut sim = Simulation::new(
            model,
            Hllc,
            PressureRelaxation::default(),
            grid,
            settings(),
            states.clone(),
        )
        .unwrap();
        sim.set_safety(safety);
        loop {
            let before = (sim.time(), sim.states().to_vec(), sim.steps());
            match sim.advance(2e-6) {
                Ok(_) if sim.time() < 2e-6 => continue,
                Ok(_) => panic!("the receding plate without the reset should break down"),
                Err(e) => {
                    assert!(matches!(e, Error::NonPhysicalState(_)), "{e}");
                    assert_eq!(sim.time().to_bits(), before.0.to_bits());
                    assert!(sim.states() == &before.1[..], "the last good state is kept");
                    assert_eq!(sim.steps(), before.2);
                    return (sim.time(), sim.recoveries(), e);
                }
            }
        }
    };
    let (t_plain, rescued_plain, e_plain) = run(Safety::default());
    let (t_safe, rescued, e_safe) = run(FULL);
    println!("without retries: stops at {t_plain:e} s ({e_plain})");
    println!("with retries: {rescued} steps rescued, stops at {t_safe:e} s ({e_safe})");
    assert_eq!(rescued_plain, 0);
    assert!(rescued > 0 && t_safe > t_plain);
}

/// The same in 2D: a gas explosion with the policy on is bit for bit the run without it.
#[test]
fn a_policy_that_never_acts_changes_nothing_in_2d() {
    use solidfluid::model::{Model, Wall};
    use solidfluid::scheme::{
        Geometry, Grid2, PlaneBoundaries, PlaneSettings, PlaneSimulation, Splitting,
    };
    let model = water_air();
    let axis = Grid::new(-1.0, 1.0, 32).unwrap();
    let grid = Grid2::new(axis, axis);
    let mut states = Vec::new();
    for j in 0..32 {
        for i in 0..32 {
            let (x, y) = grid.centre(i, j);
            let (a, p) = if x * x + y * y < 0.16 {
                (1.0 - 1e-6, 1e9)
            } else {
                (1e-6, 1e5)
            };
            let w = SVector::from([a, 1000.0, 50.0, 0.0, 0.0, p, p]);
            states.push(model.state(&model.local(&w).unwrap()));
        }
    }
    let settings = PlaneSettings {
        reconstruction: Reconstruction::Muscl(Limiter::Minmod),
        cfl: 0.8,
        boundaries: PlaneBoundaries::all(Boundary::Wall(Wall::Slip)),
        splitting: Splitting::Alternating,
        threads: None,
        geometry: Geometry::Planar,
    };
    let build = || {
        PlaneSimulation::new(
            model,
            Hllc,
            PressureRelaxation::default(),
            grid,
            settings,
            states.clone(),
        )
        .unwrap()
    };
    let (mut plain, mut safe) = (build(), build());
    safe.set_safety(FULL);
    for _ in 0..20 {
        plain.step().unwrap();
        safe.step().unwrap();
    }
    assert_eq!(safe.recoveries(), 0);
    assert!(
        plain.states() == safe.states(),
        "the policy changed a healthy run"
    );
}
