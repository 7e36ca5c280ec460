//! Writing results: CSV profiles of 1D runs and VTK image files of 2D fields.
//!
//! - [`write_profile_csv`]: one profile per file, columns [`PROFILE_COLUMNS`]
//!   (PNG figures of profiles are in `plot`, feature `plot`);
//! - [`vtk`]: cell-centred fields on a uniform 2D grid as VTK XML ImageData (`.vti`)
//!   files and a `.pvd` collection for a time series, for ParaView; the pieces of a
//!   distributed run ([`write_vti_piece`]) and their parallel index ([`write_pvti`]);
//!   re-exported here as [`write_vti`], [`ImageGrid`], [`PvdSeries`], ...

pub mod vtk;

pub use vtk::{
    Field, ImageGrid, PvdSeries, write_pvti, write_vti, write_vti_fields, write_vti_piece,
};

use crate::model::Profile;
use crate::{Real, Result};
use std::io::Write;
use std::path::Path;

/// The CSV header of [`write_profile_csv`]: cell centre and mixture values, SI units.
pub const PROFILE_COLUMNS: [&str; 8] = ["x", "alpha_s", "rho", "u", "v", "p", "sigma11", "sigma12"];

/// Writes one profile (cell centre in m, then [`Profile`]) as CSV with a header row:
/// `x, alpha_s, rho, u, v, p, sigma11, sigma12` (m, –, kg m⁻³, m s⁻¹, m s⁻¹, Pa, Pa, Pa).
/// `alpha_s` is the solid's (or the first phase's) volume fraction.
///
/// # Errors
/// [`Error::Io`](crate::Error::Io) if the file cannot be written.
pub fn write_profile_csv<T: Real>(path: &Path, rows: &[(T, Profile<T>)]) -> Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{}", PROFILE_COLUMNS.join(","))?;
    for (x, p) in rows {
        writeln!(
            out,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            x, p.alpha, p.rho, p.u, p.v, p.p, p.sigma11, p.sigma12
        )?;
    }
    out.flush()?;
    Ok(())
}
