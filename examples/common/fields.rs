//! The VTK output the 2D and axisymmetric examples share: each output time's fields
//! (`scene::PlaneSnapshot::write_vti`: the stored states, the mixture fields
//! `alpha, rho, u, v, p, sigma_xx, sigma_yy, sigma_xy` and the vector `velocity`; in
//! axisymmetric runs `v` is radial and `sigma_yy` is `sigma_rr`) as `fields_<k>.vti`,
//! added to a ParaView series.

use std::path::Path;

use solidfluid::Result;
use solidfluid::model::Model;
use solidfluid::output::{ImageGrid, PvdSeries};
use solidfluid::relax::Relaxation;
use solidfluid::riemann::RiemannSolver;
use solidfluid::scene::PlaneSnapshot;
use solidfluid::scheme::{PlaneSimulation, TimeStepping};

/// Writes the fields of `sim` as `out/fields_<k>.vti`, adds the file to `series` (and
/// rewrites the series file), and returns the snapshot for the figures.
pub fn write_fields<M, R, X>(
    sim: &PlaneSimulation<f64, M, R, X>,
    out: &Path,
    k: usize,
    series: &mut PvdSeries,
) -> Result<PlaneSnapshot>
where
    M: Model<f64>,
    R: RiemannSolver<f64, M>,
    X: Relaxation<f64, M>,
{
    let g = sim.grid();
    let image = ImageGrid::new(
        [g.x.x_min(), g.y.x_min()],
        [g.x.dx(), g.y.dx()],
        [g.x.cells(), g.y.cells()],
    )?;
    let snap = PlaneSnapshot::of(sim)?;
    let vti = out.join(format!("fields_{k}.vti"));
    snap.write_vti(&vti, &image)?;
    series.push(sim.time(), &vti)?;
    series.write()?;
    Ok(snap)
}
