//! VTK XML output of cell-centred 2D fields, for ParaView.
//!
//! - [`write_vti`] (scalars) and [`write_vti_fields`] (scalars and 2-component vectors)
//!   write one snapshot as a VTK XML ImageData file (`.vti`);
//! - [`PvdSeries`] keeps a `.pvd` collection that lists the snapshots with their times,
//!   so that ParaView opens a whole run as one time series.
//!
//! **Grid.** An [`ImageGrid`] is a uniform grid of `nx × ny` cells in the plane z = 0,
//! in SI units (m). Its `origin` is the lower-left *corner* of the domain, so cell
//! `(i, j)` spans `origin + [i, i + 1] × spacing` and has its centre at
//! `origin + ((i + 1/2) dx, (j + 1/2) dy)` (see [`ImageGrid::cell_centre`]). The file's
//! `WholeExtent` is `0 nx 0 ny 0 0`: one layer of `(nx + 1)(ny + 1)` points, so VTK sees
//! `nx ny` flat cells (pixels) and the data is `CellData`.
//!
//! **Data layout.** Every field holds one value per cell, row-major with x fastest: the
//! value of cell `(i, j)` is at index `i + nx j`. Values are written as Float64 exactly
//! as given; non-finite values are allowed and kept (ParaView reads NaN as NaN and
//! colours such cells with its NaN colour). Field values are in whatever SI unit the caller
//! uses (kg m⁻³, Pa, m s⁻¹, ...); the file stores no units.
//!
//! **Files are written atomically**: to `<name>.tmp` in the same directory, flushed and
//! synced, then renamed over `<name>`. A reader (ParaView watching the run) sees either
//! the old file or the complete new one, never a half-written one.
//!
//! ```no_run
//! use solidfluid::output::{ImageGrid, PvdSeries, write_vti};
//! use std::path::Path;
//! # fn main() -> solidfluid::Result<()> {
//! // 100 × 50 cells of 1 mm on [0, 0.1] × [0, 0.05] m.
//! let grid = ImageGrid::new([0.0, 0.0], [1e-3, 1e-3], [100, 50])?;
//! let rho = vec![1000.0; grid.cell_count()]; // kg m⁻³, index i + 100 j
//! let p = vec![1e5; grid.cell_count()]; // Pa
//! std::fs::create_dir_all("out")?;
//! let mut series = PvdSeries::new("out/run.pvd");
//! for (k, t) in [0.0, 1e-6, 2e-6].into_iter().enumerate() {
//!     let file = format!("out/fields_{k:04}.vti");
//!     write_vti(Path::new(&file), &grid, Some(t), &[("rho", &rho[..]), ("p", &p[..])])?;
//!     series.push(t, Path::new(&file))?; // stored as "fields_0000.vti", ...
//!     series.write()?; // the .pvd is valid after every snapshot
//! }
//! # Ok(())
//! # }
//! ```
//!
//! # File format
//! `<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian"
//! header_type="UInt64">`, with every array in `format="appended"`: after the XML, an
//! `<AppendedData encoding="raw">` element holds `_` and then, for each array in the
//! order of the XML, a UInt64 byte count followed by the little-endian Float64 values.
//! Each `offset` attribute counts bytes from the first byte after `_`. The time, when
//! given, is a one-value FieldData array `TIME`.

use crate::{Error, Result};
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

/// A uniform 2D grid of cells for [`write_vti`], in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageGrid {
    /// Lower-left corner of the domain (m), not a cell centre.
    pub origin: [f64; 2],
    /// Cell size `[dx, dy]` (m), positive.
    pub spacing: [f64; 2],
    /// Number of cells `[nx, ny]`, at least 1 each.
    pub cells: [usize; 2],
}

impl ImageGrid {
    /// A validated grid: see [`ImageGrid::validate`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `origin`, `spacing` or `cells`.
    pub fn new(origin: [f64; 2], spacing: [f64; 2], cells: [usize; 2]) -> Result<Self> {
        let grid = ImageGrid {
            origin,
            spacing,
            cells,
        };
        grid.validate()?;
        Ok(grid)
    }

    /// Checks that the origin is finite, the spacing positive and finite, and that there
    /// is at least one cell in each direction (and few enough for VTK's `int` extents).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `origin`, `spacing` or `cells`.
    pub fn validate(&self) -> Result<()> {
        if !self.origin.iter().all(|x| x.is_finite()) {
            return Err(Error::invalid_parameter(
                "origin",
                format!("{:?}", self.origin),
                "must be finite (m)",
            ));
        }
        if !self.spacing.iter().all(|&d| d.is_finite() && d > 0.0) {
            return Err(Error::invalid_parameter(
                "spacing",
                format!("{:?}", self.spacing),
                "must be positive and finite (m)",
            ));
        }
        let [nx, ny] = self.cells;
        let max = i32::MAX as usize;
        if nx == 0 || ny == 0 || nx > max || ny > max {
            return Err(Error::invalid_parameter(
                "cells",
                format!("{:?}", self.cells),
                format!("needs 1 to {max} cells in each direction"),
            ));
        }
        // 3 components of 8 bytes per cell must be addressable.
        if nx.checked_mul(ny).and_then(|n| n.checked_mul(24)).is_none() {
            return Err(Error::invalid_parameter(
                "cells",
                format!("{:?}", self.cells),
                "too many cells in total",
            ));
        }
        Ok(())
    }

    /// Number of cells, `nx ny`: the length of every field.
    pub fn cell_count(&self) -> usize {
        self.cells[0].saturating_mul(self.cells[1])
    }

    /// Centre of cell `(i, j)` (m): `origin + ((i + 1/2) dx, (j + 1/2) dy)`.
    pub fn cell_centre(&self, i: usize, j: usize) -> [f64; 2] {
        [
            self.origin[0] + (i as f64 + 0.5) * self.spacing[0],
            self.origin[1] + (j as f64 + 0.5) * self.spacing[1],
        ]
    }
}

/// One cell field for [`write_vti_fields`]: one entry per cell, index `i + nx j`.
#[derive(Debug, Clone, Copy)]
pub enum Field<'a> {
    /// A scalar per cell (e.g. density, pressure).
    Scalar(&'a [f64]),
    /// An in-plane vector `[x, y]` per cell (e.g. velocity). Written with 3 components,
    /// the z component 0, which is what ParaView expects of a vector (glyphs, stream
    /// lines).
    Vector(&'a [[f64; 2]]),
}

impl Field<'_> {
    fn len(&self) -> usize {
        match self {
            Field::Scalar(v) => v.len(),
            Field::Vector(v) => v.len(),
        }
    }

    fn components(&self) -> usize {
        match self {
            Field::Scalar(_) => 1,
            Field::Vector(_) => 3,
        }
    }
}

/// Writes scalar cell fields as a VTK XML ImageData file; see the [module
/// documentation](self) for the layout. `fields` are `(name, values)` with one value per
/// cell at index `i + nx j`; `time` (s), when given, becomes the FieldData array `TIME`.
///
/// # Errors
/// [`Error::InvalidParameter`] for an invalid grid, a non-finite `time`, a field of the
/// wrong length, or a name that is empty, repeated, or has characters other than ASCII
/// letters, digits, `_`, `-` and `.`; nothing is written then. [`Error::Io`] if the file
/// cannot be written.
pub fn write_vti(
    path: &Path,
    grid: &ImageGrid,
    time: Option<f64>,
    fields: &[(&str, &[f64])],
) -> Result<()> {
    let fields: Vec<(&str, Field<'_>)> = fields
        .iter()
        .map(|&(name, values)| (name, Field::Scalar(values)))
        .collect();
    write_vti_fields(path, grid, time, &fields)
}

/// [`write_vti`] for scalar and vector fields ([`Field`]).
///
/// # Errors
/// As [`write_vti`].
pub fn write_vti_fields(
    path: &Path,
    grid: &ImageGrid,
    time: Option<f64>,
    fields: &[(&str, Field<'_>)],
) -> Result<()> {
    write_image(path, grid, 0..grid.cells[1], time, fields)
}

/// The rows `rows` (`j0..j1`) of the grid `whole` as one piece of a parallel dataset
/// (each rank of a distributed run writes its own rows): a `.vti` file as
/// [`write_vti_fields`] writes, with the whole grid's `WholeExtent` and origin and the
/// `Piece Extent` `0 nx j0 j1 0 0`. The fields hold one value per cell of these rows, at
/// index `i + nx (j - j0)`. [`write_pvti`] writes the index that ParaView opens as one
/// dataset.
///
/// # Errors
/// As [`write_vti`], the field lengths counted in the piece; [`Error::InvalidParameter`]
/// if `rows` is empty or reaches beyond the grid.
pub fn write_vti_piece(
    path: &Path,
    whole: &ImageGrid,
    rows: Range<usize>,
    time: Option<f64>,
    fields: &[(&str, Field<'_>)],
) -> Result<()> {
    check_rows(whole, &rows)?;
    write_image(path, whole, rows, time, fields)
}

/// A parallel ImageData index (`.pvti`) of the pieces `(rows, file)` of the grid
/// `whole` written by [`write_vti_piece`]: ParaView opens it as one dataset. The files
/// are stored relative to the index's directory (as [`PvdSeries`] stores its snapshots);
/// `fields` are those of any piece (their names and numbers of components are listed;
/// their values are not read). A `.pvd` series can list `.pvti` files as it lists `.vti`
/// ones.
///
/// # Errors
/// [`Error::InvalidParameter`] for an invalid grid, no piece, a piece whose rows are
/// empty or beyond the grid, a file path that is not UTF-8, or a field name as
/// [`write_vti`] rejects; [`Error::Io`] if the file cannot be written.
pub fn write_pvti(
    path: &Path,
    whole: &ImageGrid,
    pieces: &[(Range<usize>, PathBuf)],
    fields: &[(&str, Field<'_>)],
) -> Result<()> {
    whole.validate()?;
    if pieces.is_empty() {
        return Err(Error::invalid_parameter(
            "pieces",
            "none",
            "a parallel index needs at least one piece",
        ));
    }
    check_fields(fields)?;
    let [nx, ny] = whole.cells;
    let [x0, y0] = whole.origin;
    let [dx, dy] = whole.spacing;
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"PImageData\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n",
    );
    let _ = writeln!(
        xml,
        "  <PImageData WholeExtent=\"0 {nx} 0 {ny} 0 0\" GhostLevel=\"0\" \
         Origin=\"{x0:?} {y0:?} 0\" Spacing=\"{dx:?} {dy:?} {dx:?}\">"
    );
    xml.push_str("    <PCellData");
    xml.push_str(&data_attributes(fields));
    xml.push_str(">\n");
    for (name, field) in fields {
        let _ = writeln!(
            xml,
            "      <PDataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{}\"/>",
            field.components()
        );
    }
    xml.push_str("    </PCellData>\n");
    let dir = path.parent().unwrap_or(Path::new(""));
    for (rows, file) in pieces {
        check_rows(whole, rows)?;
        let source = path_text(&relative_to(dir, file)).ok_or_else(|| {
            Error::invalid_parameter("piece file", file.display(), "must be valid UTF-8")
        })?;
        let _ = writeln!(
            xml,
            "    <Piece Extent=\"0 {nx} {} {} 0 0\" Source=\"{}\"/>",
            rows.start,
            rows.end,
            xml_escape(&source)
        );
    }
    xml.push_str("  </PImageData>\n</VTKFile>\n");
    write_atomically(path, |out| Ok(out.write_all(xml.as_bytes())?))
}

/// `rows` must be a non-empty range of the grid's rows.
fn check_rows(grid: &ImageGrid, rows: &Range<usize>) -> Result<()> {
    if rows.is_empty() || rows.end > grid.cells[1] {
        return Err(Error::invalid_parameter(
            "rows",
            format!("{rows:?}"),
            format!(
                "must be a non-empty range of the grid's {} rows",
                grid.cells[1]
            ),
        ));
    }
    Ok(())
}

/// Field names must be valid and unique.
fn check_fields(fields: &[(&str, Field<'_>)]) -> Result<()> {
    for (k, (name, _)) in fields.iter().enumerate() {
        check_name(name)?;
        if fields[..k].iter().any(|(other, _)| other == name) {
            return Err(Error::invalid_parameter(
                "field name",
                format!("{name:?}"),
                "appears twice; field names must be unique",
            ));
        }
    }
    Ok(())
}

/// The `Scalars` and `Vectors` attributes naming the first scalar and vector fields.
fn data_attributes(fields: &[(&str, Field<'_>)]) -> String {
    let first = |comps: usize| fields.iter().find(|(_, f)| f.components() == comps);
    let mut attributes = String::new();
    if let Some((name, _)) = first(1) {
        let _ = write!(attributes, " Scalars=\"{name}\"");
    }
    if let Some((name, _)) = first(3) {
        let _ = write!(attributes, " Vectors=\"{name}\"");
    }
    attributes
}

/// The rows `rows` of `grid` as a `.vti` file (all of them: a whole image).
fn write_image(
    path: &Path,
    grid: &ImageGrid,
    rows: Range<usize>,
    time: Option<f64>,
    fields: &[(&str, Field<'_>)],
) -> Result<()> {
    grid.validate()?;
    if let Some(t) = time.filter(|t| !t.is_finite()) {
        return Err(Error::invalid_parameter("time", t, "must be finite (s)"));
    }
    check_fields(fields)?;
    let n = grid.cells[0] * rows.len();
    for (name, field) in fields {
        if field.len() != n {
            return Err(Error::invalid_parameter(
                format!("fields[{name:?}]"),
                format!("{} values", field.len()),
                format!(
                    "needs one value per cell: nx ny = {} × {} = {n} (index i + nx j)",
                    grid.cells[0],
                    rows.len()
                ),
            ));
        }
    }

    let [nx, ny] = grid.cells;
    let extent = format!("0 {nx} 0 {ny} 0 0");
    let piece = format!("0 {nx} {} {} 0 0", rows.start, rows.end);
    // Offsets count from the byte after `_`: each array is a UInt64 byte count, then data.
    let mut offset: u64 = 0;
    let mut array = |name: &str, comps: usize, tuples: usize, indent: &str| {
        let line = format!(
            "{indent}<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{comps}\" \
             NumberOfTuples=\"{tuples}\" format=\"appended\" offset=\"{offset}\"/>\n"
        );
        offset += 8 + (comps * tuples * 8) as u64;
        line
    };
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n",
    );
    // The z spacing does not matter for one layer of points; dx keeps it positive.
    let [x0, y0] = grid.origin;
    let [dx, dy] = grid.spacing;
    let _ = writeln!(
        xml,
        "  <ImageData WholeExtent=\"{extent}\" Origin=\"{x0:?} {y0:?} 0\" \
         Spacing=\"{dx:?} {dy:?} {dx:?}\">"
    );
    if time.is_some() {
        xml.push_str("    <FieldData>\n");
        xml.push_str(&array("TIME", 1, 1, "      "));
        xml.push_str("    </FieldData>\n");
    }
    let _ = writeln!(xml, "    <Piece Extent=\"{piece}\">");
    xml.push_str("      <CellData");
    xml.push_str(&data_attributes(fields));
    xml.push_str(">\n");
    for (name, field) in fields {
        xml.push_str(&array(name, field.components(), n, "        "));
    }
    xml.push_str("      </CellData>\n    </Piece>\n  </ImageData>\n");
    xml.push_str("  <AppendedData encoding=\"raw\">\n   _");

    write_atomically(path, |out| {
        out.write_all(xml.as_bytes())?;
        if let Some(t) = time {
            out.write_all(&8u64.to_le_bytes())?;
            out.write_all(&t.to_le_bytes())?;
        }
        for (_, field) in fields {
            let bytes = (field.components() * n * 8) as u64;
            out.write_all(&bytes.to_le_bytes())?;
            match field {
                Field::Scalar(values) => {
                    for v in values.iter() {
                        out.write_all(&v.to_le_bytes())?;
                    }
                }
                Field::Vector(values) => {
                    for [x, y] in values.iter() {
                        out.write_all(&x.to_le_bytes())?;
                        out.write_all(&y.to_le_bytes())?;
                        out.write_all(&0f64.to_le_bytes())?;
                    }
                }
            }
        }
        out.write_all(b"\n  </AppendedData>\n</VTKFile>\n")?;
        Ok(())
    })
}

/// A field name must be a non-empty run of ASCII letters, digits, `_`, `-` and `.`, so
/// that it needs no escaping in an XML attribute.
fn check_name(name: &str) -> Result<()> {
    let ok = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    if name.is_empty() || !name.chars().all(ok) {
        return Err(Error::invalid_parameter(
            "field name",
            format!("{name:?}"),
            "must be non-empty and use only ASCII letters, digits, `_`, `-` and `.`",
        ));
    }
    Ok(())
}

/// Writes `path` through `<name>.tmp` in the same directory: `body` fills a buffered
/// writer, which is flushed and synced; the temporary file is then renamed over `path`.
/// On failure the temporary file is removed (as far as possible).
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<()> {
    let Some(name) = path.file_name() else {
        return Err(Error::invalid_parameter(
            "path",
            path.display(),
            "must name a file",
        ));
    };
    let mut tmp_name = name.to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let mut out = BufWriter::new(File::create(&tmp)?);
        body(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// A `.pvd` collection listing `.vti` snapshots and their times, for ParaView.
///
/// [`push`](PvdSeries::push) adds a snapshot; [`write`](PvdSeries::write) rewrites the
/// whole file atomically, so calling it after each snapshot keeps a valid `.pvd` on disk
/// while the run goes on. Entries keep the order of the pushes.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdSeries {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl PvdSeries {
    /// An empty series to be written at `path` (e.g. `out/run.pvd`); nothing is written
    /// until [`write`](PvdSeries::write).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        PvdSeries {
            path: path.into(),
            entries: Vec::new(),
        }
    }

    /// The `.pvd` file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of snapshots.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no snapshot has been pushed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Adds the snapshot `file` at `time` (s). `file` is a path as the caller uses it
    /// (relative to the working directory, or absolute); it is stored relative to the
    /// `.pvd` file's directory when it lies inside that directory (so the output
    /// directory can be moved), otherwise as an absolute path. The file need not exist
    /// yet.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `time` is not finite, or `file` names no file or is
    /// not valid UTF-8.
    pub fn push(&mut self, time: f64, file: &Path) -> Result<()> {
        if !time.is_finite() {
            return Err(Error::invalid_parameter("time", time, "must be finite (s)"));
        }
        if file.file_name().is_none() {
            return Err(Error::invalid_parameter(
                "file",
                file.display(),
                "must name a file",
            ));
        }
        let dir = match self.path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let stored = relative_to(dir, file);
        let text = path_text(&stored).ok_or_else(|| {
            Error::invalid_parameter("file", file.display(), "must be valid UTF-8")
        })?;
        self.entries.push((time, text));
        Ok(())
    }

    /// Rewrites the whole `.pvd` file (through `<name>.tmp`, then a rename).
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written.
    pub fn write(&self) -> Result<()> {
        let mut xml = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  \
             <Collection>\n",
        );
        for (time, file) in &self.entries {
            let _ = writeln!(
                xml,
                "    <DataSet timestep=\"{time:?}\" group=\"\" part=\"0\" file=\"{}\"/>",
                xml_escape(file)
            );
        }
        xml.push_str("  </Collection>\n</VTKFile>\n");
        write_atomically(&self.path, |out| Ok(out.write_all(xml.as_bytes())?))
    }
}

/// `file` relative to `dir` when it lies inside it (compared as written, then as
/// absolute paths, then with symbolic links resolved), else `file` as an absolute path.
fn relative_to(dir: &Path, file: &Path) -> PathBuf {
    let inside = |d: &Path, f: &Path| {
        f.strip_prefix(d)
            .ok()
            .filter(|rest| rest.components().all(|c| matches!(c, Component::Normal(_))))
            .filter(|rest| !rest.as_os_str().is_empty())
            .map(Path::to_path_buf)
    };
    if let Some(rest) = inside(dir, file).filter(|_| file.is_relative()) {
        return rest;
    }
    let (abs_dir, abs_file) = match (std::path::absolute(dir), std::path::absolute(file)) {
        (Ok(d), Ok(f)) => (d, f),
        _ => return file.to_path_buf(),
    };
    if let Some(rest) = inside(&abs_dir, &abs_file) {
        return rest;
    }
    if let (Ok(d), Ok(f)) = (dir.canonicalize(), file.canonicalize()) {
        return inside(&d, &f).unwrap_or(f);
    }
    abs_file
}

/// A stored path as text: relative paths with `/` separators (portable), absolute
/// paths as the platform writes them; `None` if not UTF-8.
fn path_text(path: &Path) -> Option<String> {
    if path.is_absolute() {
        return path.to_str().map(str::to_owned);
    }
    let parts: Option<Vec<&str>> = path.components().map(|c| c.as_os_str().to_str()).collect();
    Some(parts?.join("/"))
}

/// Escapes the five XML special characters for an attribute value.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshot_paths_are_stored_relative_to_the_pvd_directory() {
        let rel = |dir: &str, file: &str| path_text(&relative_to(Path::new(dir), Path::new(file)));
        assert_eq!(rel("out", "out/a.vti").as_deref(), Some("a.vti"));
        assert_eq!(rel("out", "out/sub/a.vti").as_deref(), Some("sub/a.vti"));
        assert_eq!(rel("out", "./out/sub/a.vti").as_deref(), Some("sub/a.vti"));
        assert_eq!(rel(".", "a.vti").as_deref(), Some("a.vti"));
        let cwd = std::env::current_dir().expect("cwd");
        let abs = cwd.join("out").join("a.vti");
        assert_eq!(
            rel("out", abs.to_str().expect("UTF-8")).as_deref(),
            Some("a.vti")
        );
        let outside = rel("out", "elsewhere/a.vti").expect("UTF-8");
        assert!(Path::new(&outside).is_absolute());
        assert!(outside.ends_with("a.vti"));
    }

    #[test]
    fn xml_attribute_text_is_escaped() {
        assert_eq!(xml_escape("a&b<c>\"d'"), "a&amp;b&lt;c&gt;&quot;d&apos;");
    }
}
