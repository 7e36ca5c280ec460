//! The output-time loop of the 2D and axisymmetric examples: run to each output time,
//! write, and on a breakdown write the last good state before stopping.

use std::path::Path;
use std::time::Instant;

use solidfluid::Result;
use solidfluid::model::Model;
use solidfluid::relax::Relaxation;
use solidfluid::riemann::RiemannSolver;
use solidfluid::scene::Progress;
use solidfluid::scheme::{PlaneSimulation, TimeStepping};

/// Advances `sim` to each of `times` (s) before `end`, then to `end` itself, with a
/// progress bar, and calls `output(sim, k, stepping_s)` at each: `k` counts the outputs
/// from 0, `stepping_s` is the wall time (s) spent stepping so far, outputs excluded.
///
/// A breakdown stops the run: `output` writes the last good state, the error is printed
/// with `out` (where that state went) and returned. Returns the stepping time (s).
pub fn run_to_outputs<M, R, X>(
    sim: &mut PlaneSimulation<f64, M, R, X>,
    times: &[f64],
    end: f64,
    out: &Path,
    mut output: impl FnMut(&PlaneSimulation<f64, M, R, X>, usize, f64) -> Result<()>,
) -> Result<f64>
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let mut bar = Progress::new(true, end);
    let mut stepping = 0.0;
    let stops = times.iter().copied().filter(|&t| t < end);
    for (k, t) in stops.chain(std::iter::once(end)).enumerate() {
        let t0 = Instant::now();
        let mut run = Ok(());
        while sim.time() < t && run.is_ok() {
            run = sim.advance(t).map(|_| bar.update(sim.time(), sim.steps()));
        }
        stepping += t0.elapsed().as_secs_f64();
        if let Err(e) = run {
            bar.abandon();
            output(sim, k, stepping)?;
            eprintln!(
                "breakdown: {e}; the last good state is in {}",
                out.display()
            );
            return Err(e);
        }
        output(sim, k, stepping)?;
    }
    bar.finish();
    Ok(stepping)
}
