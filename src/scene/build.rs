//! Validation of a scene file and construction of its model and initial states.

use super::paint::{CellPaint, Content, PaintError, Pure, mix, paint};
use super::run::PLANE_FIELDS;
use super::spec::{
    BoundaryKind, CellsSpec, EquilibriumKind, GeometryKind, GhostFluidKind, LimiterKind,
    MaterialSpec, PlasticityKind, ReconstructionKind, RegionSpec, RiemannKind, SceneFile,
    ShapeKind, SplittingKind,
};
use crate::eos::StiffenedGas;
use crate::geometry::Shape;
use crate::model::{Euler, GhostFluid, Model, SolidFluid, TwoFluid, Wall};
use crate::relax::{EquilibriumMethod, PlasticRelaxation, PlasticVariant};
use crate::scheme::{
    Boundary, Geometry, Grid, Grid2, Limiter, PlaneBoundaries, PlaneSettings, Reconstruction,
    Safety, Settings, Splitting,
};
use crate::shear::QuadraticShear;
use crate::{Error, Fluid, Result, Solid};
use nalgebra::SVector;
use std::path::{Path, PathBuf};

/// Default `numerics.subsamples`.
const DEFAULT_SUBSAMPLES: usize = 8;
/// Largest `numerics.subsamples` (a cut cell costs `subsamples²` point tests per region).
const MAX_SUBSAMPLES: usize = 256;
/// Largest `numerics.retries` (the CFL number then falls by 2^10).
const MAX_RETRIES: u32 = 10;
/// Largest `numerics.threads`.
const MAX_THREADS: usize = 1024;
/// Largest number of cells of a 2D domain.
const MAX_PLANE_CELLS: usize = 100_000_000;

/// A validated scene, ready to run.
#[derive(Debug, Clone)]
pub struct Scene {
    pub(super) path: Option<PathBuf>,
    /// The TOML text the scene was read from (stored in checkpoints).
    pub(super) text: String,
    pub(super) domain: Domain,
    pub(super) t_end: f64,
    pub(super) outputs: Vec<f64>,
    /// The indices in [`PLANE_FIELDS`] of the fields drawn as PNG maps at each 2D output.
    pub(super) maps: Vec<usize>,
    /// What the driver does when a step fails.
    pub(super) safety: Safety,
    pub(super) riemann: RiemannKind,
    pub(super) equilibrium: EquilibriumMethod,
    pub(super) residual_reset: f64,
    pub(super) plasticity: PlasticRelaxation<f64>,
    pub(super) setup: Setup,
}

/// The grid and the scheme's settings: a 1D line or a 2D plane.
#[derive(Debug, Clone)]
pub(super) enum Domain {
    Line {
        grid: Grid<f64>,
        settings: Settings<f64>,
    },
    Plane {
        grid: Grid2<f64>,
        /// The extent `[[x_min, x_max], [y_min, y_max]]` (m).
        extent: [[f64; 2]; 2],
        settings: PlaneSettings<f64>,
    },
}

/// The model a scene needs and its initial states (one per cell; 2D: row-major, `x`
/// fastest).
#[derive(Debug, Clone)]
pub(super) enum Setup {
    Euler(Euler<StiffenedGas>, Vec<SVector<f64, 4>>),
    TwoFluid(TwoFluid<StiffenedGas>, Vec<SVector<f64, 8>>),
    SolidFluid(SolidFluid, Vec<SVector<f64, 13>>),
}

/// A material of the scene.
#[derive(Debug, Clone, Copy)]
enum Material {
    Fluid {
        eos: StiffenedGas,
        residual_rho: Option<f64>,
    },
    Solid(Solid),
}

/// How the regions cover the cells.
enum Cover {
    /// 1D: the region of each cell (the last one holding its centre).
    Line(Vec<usize>),
    /// 2D: the painted regions of each cell, row-major.
    Plane {
        grid: Grid2<f64>,
        cells: Vec<CellPaint>,
        regions: usize,
    },
}

/// Makes the scene's errors: `<key>: <message>`, with the file.
struct Report {
    path: Option<PathBuf>,
}

impl Report {
    fn bad(&self, key: &str, message: impl Into<String>) -> Error {
        Error::Scene {
            path: self.path.clone(),
            message: format!("{key}: {}", message.into()),
        }
    }
}

/// The stored-state components of every cell, component by component.
#[derive(Debug, Clone, PartialEq)]
pub struct StateFields {
    /// The components' names ([`Model::STATE_NAMES`] of the scene's model).
    pub names: &'static [&'static str],
    /// `values[k][c]`: component `k` of cell `c` (1D: in increasing `x`; 2D: row-major,
    /// `x` fastest).
    pub values: Vec<Vec<f64>>,
}

impl StateFields {
    /// The stored states, split into components.
    pub(super) fn of<M: Model<f64>>(states: &[M::State]) -> StateFields {
        StateFields {
            names: M::STATE_NAMES,
            values: (0..M::STATE_NAMES.len())
                .map(|k| states.iter().map(|s| s[k]).collect())
                .collect(),
        }
    }

    /// The values of the component `name`, if the model has one.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| *n == name)
            .map(|k| &self.values[k][..])
    }
}

impl Scene {
    /// Reads and validates the scene file at `path`.
    ///
    /// # Errors
    /// [`Error::Io`] if it cannot be read, [`Error::Scene`] naming the offending key.
    pub fn from_file(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path)?;
        Self::from_toml(&text, Some(path))
    }

    /// Parses and validates a scene from TOML text (`path` is only used in messages).
    ///
    /// # Errors
    /// [`Error::Scene`] naming the offending key: unknown keys, wrong types, values out
    /// of range, keys of the other dimension, regions that leave cells uncovered or refer
    /// to unknown materials.
    pub fn from_toml(text: &str, path: Option<&Path>) -> Result<Scene> {
        let report = Report {
            path: path.map(Path::to_path_buf),
        };
        let bad = |key: &str, message: String| report.bad(key, message);
        let file: SceneFile = toml::from_str(text).map_err(|e| Error::Scene {
            path: report.path.clone(),
            message: e.to_string(),
        })?;

        let d = &file.domain;
        let plane = match (&d.cells, d.y) {
            (CellsSpec::Line(n), None) => {
                let grid = Grid::new(d.x[0], d.x[1], *n)
                    .map_err(|e| grid_error(&report, e, "domain.x", "x"))?;
                if *n < 2 {
                    return Err(bad("domain.cells", format!("{n} must be at least 2")));
                }
                Err(grid)
            }
            (CellsSpec::List(counts), Some(y)) => {
                let &[nx, ny] = &counts[..] else {
                    return Err(bad(
                        "domain.cells",
                        format!("{counts:?} must be a pair [nx, ny] for a 2D domain (with y)"),
                    ));
                };
                let gx = Grid::new(d.x[0], d.x[1], nx)
                    .map_err(|e| grid_error(&report, e, "domain.x", "x"))?;
                let gy = Grid::new(y[0], y[1], ny)
                    .map_err(|e| grid_error(&report, e, "domain.y", "y"))?;
                if nx < 2 || ny < 2 {
                    return Err(bad(
                        "domain.cells",
                        format!("[{nx}, {ny}]: each count must be at least 2"),
                    ));
                }
                if nx.checked_mul(ny).is_none_or(|n| n > MAX_PLANE_CELLS) {
                    return Err(bad(
                        "domain.cells",
                        format!("[{nx}, {ny}]: more than {MAX_PLANE_CELLS} cells"),
                    ));
                }
                Ok((Grid2::new(gx, gy), [d.x, y]))
            }
            (CellsSpec::List(counts), None) if counts.len() == 2 => {
                return Err(bad(
                    "domain.y",
                    "missing: a 2D domain (cells = [nx, ny]) needs y = [y_min, y_max]".into(),
                ));
            }
            (CellsSpec::List(counts), None) => {
                return Err(bad(
                    "domain.cells",
                    format!(
                        "{counts:?} must be a cell count N (1D) or a pair [nx, ny] (2D, with y)"
                    ),
                ));
            }
            (CellsSpec::Line(n), Some(_)) => {
                return Err(bad(
                    "domain.cells",
                    format!("{n}: a 2D domain (with y) needs a pair cells = [nx, ny]"),
                ));
            }
        };
        let is_plane = plane.is_ok();
        let boundary = |k: BoundaryKind| match k {
            BoundaryKind::Transmissive => Boundary::Transmissive,
            BoundaryKind::Wall => Boundary::Wall(Wall::Slip),
            BoundaryKind::NoSlipWall => Boundary::Wall(Wall::NoSlip),
            BoundaryKind::Periodic => Boundary::Periodic,
        };
        let b = &d.boundary;
        let (lb, rb) = (b.left, b.right);
        let (bb, tb) = if is_plane {
            (b.bottom.unwrap_or_default(), b.top.unwrap_or_default())
        } else {
            for (key, side) in [("bottom", b.bottom), ("top", b.top)] {
                if side.is_some() {
                    return Err(bad(
                        &format!("domain.boundary.{key}"),
                        "only a 2D domain (with y) has bottom and top boundaries".into(),
                    ));
                }
            }
            (BoundaryKind::Transmissive, BoundaryKind::Transmissive)
        };
        let periodic = BoundaryKind::Periodic;
        if (lb == periodic) != (rb == periodic) {
            let sides = if is_plane { " (left and right)" } else { "" };
            return Err(bad(
                "domain.boundary",
                format!("periodic must be set on both sides{sides}"),
            ));
        }
        if (bb == periodic) != (tb == periodic) {
            return Err(bad(
                "domain.boundary",
                "periodic must be set on both sides (bottom and top)".into(),
            ));
        }

        let geometry = match (d.geometry, d.y) {
            (None, _) | (Some(GeometryKind::Planar), Some(_)) => Geometry::Planar,
            (Some(_), None) => {
                return Err(bad(
                    "domain.geometry",
                    "only for a 2D domain (with y; y = [r_min, r_max] when axisymmetric)".into(),
                ));
            }
            (Some(GeometryKind::Axisymmetric), Some([r_min, _])) => {
                if r_min < 0.0 {
                    return Err(bad(
                        "domain.y",
                        format!(
                            "r_min = {r_min} must be >= 0 with geometry = \"axisymmetric\" \
                             (y is the radius)"
                        ),
                    ));
                }
                if bb == periodic {
                    return Err(bad(
                        "domain.boundary",
                        "bottom and top (the radial sides) cannot be periodic with geometry = \
                         \"axisymmetric\""
                            .into(),
                    ));
                }
                if r_min == 0.0 && !matches!(bb, BoundaryKind::Wall | BoundaryKind::NoSlipWall) {
                    return Err(bad(
                        "domain.boundary.bottom",
                        format!(
                            "{bb:?} at the axis r = 0: it must be a wall (\"wall\" is the \
                             symmetry condition) with geometry = \"axisymmetric\""
                        ),
                    ));
                }
                Geometry::Axisymmetric
            }
        };

        let t = &file.time;
        if !(t.end.is_finite() && t.end > 0.0) {
            return Err(bad("time.end", format!("{} must be positive", t.end)));
        }
        if !(t.cfl > 0.0 && t.cfl <= 1.0) {
            return Err(bad("time.cfl", format!("{} must lie in (0, 1]", t.cfl)));
        }
        // The run always ends at `end`, which is always an output.
        let mut outputs = t.outputs.clone();
        outputs.push(t.end);
        if let Some(o) = outputs.iter().find(|&&o| !(o > 0.0 && o <= t.end)) {
            return Err(bad(
                "time.outputs",
                format!("{o} must lie in (0, end = {}]", t.end),
            ));
        }
        outputs.sort_by(f64::total_cmp);
        outputs.dedup();
        let maps = match (&t.maps, file.domain.y.is_some()) {
            (None, _) => vec![1],
            (Some(_), false) => {
                return Err(bad("time.maps", "only a 2D scene writes maps".to_string()));
            }
            (Some(names), true) => {
                let mut maps = Vec::with_capacity(names.len());
                for name in names {
                    let Some(field) = PLANE_FIELDS.iter().position(|f| *f == name.as_str()) else {
                        return Err(bad(
                            "time.maps",
                            format!(
                                "unknown field \"{name}\" (one of {})",
                                PLANE_FIELDS.join(", ")
                            ),
                        ));
                    };
                    if maps.contains(&field) {
                        return Err(bad("time.maps", format!("\"{name}\" is listed twice")));
                    }
                    maps.push(field);
                }
                maps
            }
        };

        let n = &file.numerics;
        let plasticity = match n.plasticity {
            PlasticityKind::Instantaneous => PlasticRelaxation::new(PlasticVariant::Instantaneous),
            PlasticityKind::SmallStrain => {
                PlasticRelaxation::new(PlasticVariant::SmallStrain { tau0: n.tau0 })
            }
            PlasticityKind::Ode => PlasticRelaxation::new(PlasticVariant::Ode {
                tau0: n.tau0,
                exponent: n.relaxation_exponent,
            }),
        }
        .map_err(|e| match e {
            Error::InvalidParameter {
                parameter,
                value,
                reason,
            } => {
                let key = if parameter == "exponent" {
                    "relaxation_exponent"
                } else {
                    parameter.as_str()
                };
                bad(&format!("numerics.{key}"), format!("{value}: {reason}"))
            }
            other => other,
        })?;
        let reset = n.residual_solid_reset;
        if !(0.0..0.5).contains(&reset) {
            return Err(bad(
                "numerics.residual_solid_reset",
                format!("{reset} must lie in [0, 0.5)"),
            ));
        }
        if !(n.alpha_lim > 0.0 && n.alpha_lim < 1.0) {
            return Err(bad(
                "numerics.alpha_lim",
                format!("{} must lie in (0, 1)", n.alpha_lim),
            ));
        }
        let eps = n.residual_volume_fraction;
        if !(eps > 0.0 && eps < 0.5) {
            return Err(bad(
                "numerics.residual_volume_fraction",
                format!("{eps} must lie in (0, 0.5)"),
            ));
        }
        if !is_plane {
            for (key, given) in [
                ("splitting", n.splitting.is_some()),
                ("threads", n.threads.is_some()),
                ("subsamples", n.subsamples.is_some()),
            ] {
                if given {
                    return Err(bad(
                        &format!("numerics.{key}"),
                        "only for a 2D domain (with y)".into(),
                    ));
                }
            }
        }
        if let Some(threads) = n.threads {
            if !(1..=MAX_THREADS).contains(&threads) {
                return Err(bad(
                    "numerics.threads",
                    format!("{threads} must lie in [1, {MAX_THREADS}]"),
                ));
            }
        }
        if n.retries > MAX_RETRIES {
            return Err(bad(
                "numerics.retries",
                format!("{} must lie in [0, {MAX_RETRIES}]", n.retries),
            ));
        }
        let safety = Safety {
            halvings: n.retries,
            first_order: n.first_order_retry,
        };
        let subsamples = n.subsamples.unwrap_or(DEFAULT_SUBSAMPLES);
        if !(1..=MAX_SUBSAMPLES).contains(&subsamples) {
            return Err(bad(
                "numerics.subsamples",
                format!("{subsamples} must lie in [1, {MAX_SUBSAMPLES}]"),
            ));
        }
        let reconstruction = match (n.reconstruction, n.limiter) {
            (ReconstructionKind::FirstOrder, _) => Reconstruction::FirstOrder,
            (ReconstructionKind::Muscl, LimiterKind::Minmod) => {
                Reconstruction::Muscl(Limiter::Minmod)
            }
            (ReconstructionKind::Muscl, LimiterKind::VanLeer) => {
                Reconstruction::Muscl(Limiter::VanLeer)
            }
            (ReconstructionKind::Muscl, LimiterKind::Mc) => {
                Reconstruction::Muscl(Limiter::MonotonizedCentral)
            }
        };

        // Every material is checked, used or not (a yield strength is rejected only on a
        // solid that a region uses, below).
        for (name, spec) in &file.materials {
            material(spec).map_err(|e| {
                let (key, message) = material_error(name, e);
                bad(&key, message)
            })?;
        }
        // Materials, in order of first use by a region.
        let mut used: Vec<(String, Material)> = Vec::new();
        for (k, r) in file.regions.iter().enumerate() {
            let spec = file.materials.get(&r.material).ok_or_else(|| {
                bad(
                    &format!("regions[{k}].material"),
                    format!("unknown material `{}`", r.material),
                )
            })?;
            if !used.iter().any(|(name, _)| name == &r.material) {
                let m = material(spec).map_err(|e| {
                    let (key, message) = material_error(&r.material, e);
                    bad(&key, message)
                })?;
                used.push((r.material.clone(), m));
            }
        }
        if file.regions.is_empty() {
            return Err(bad("regions", "at least one region is needed".into()));
        }
        let mut shapes = Vec::new();
        for (k, r) in file.regions.iter().enumerate() {
            if is_plane {
                shapes.push(region_shape(&report, k, r)?);
            } else {
                let x = line_interval(&report, k, r)?;
                if !(x[0].is_finite() && x[1].is_finite() && x[1] > x[0]) {
                    return Err(bad(
                        &format!("regions[{k}].x"),
                        format!("{x:?} must be an increasing interval"),
                    ));
                }
            }
            for (key, val) in [("u", r.u), ("v", r.v), ("p", r.p)] {
                if !val.is_finite() {
                    return Err(bad(
                        &format!("regions[{k}].{key}"),
                        format!("{val} must be finite"),
                    ));
                }
            }
            if let Some(rho) = r.rho {
                if !(rho.is_finite() && rho > 0.0) {
                    return Err(bad(
                        &format!("regions[{k}].rho"),
                        format!("{rho} must be positive"),
                    ));
                }
            }
        }
        let cover = match &plane {
            Err(grid) => {
                // The region of each cell centre (the last region listed wins).
                let mut region_of = Vec::with_capacity(grid.cells());
                for i in 0..grid.cells() {
                    let x = grid.centre(i);
                    let k = file
                        .regions
                        .iter()
                        .rposition(|r| r.x.is_some_and(|rx| rx[0] <= x && x <= rx[1]))
                        .ok_or_else(|| {
                            bad(
                                "regions",
                                format!("cell {i} at x = {x} m is not covered by any region"),
                            )
                        })?;
                    region_of.push(k);
                }
                Cover::Line(region_of)
            }
            Ok((grid, [x, y])) => {
                let cells = paint(&shapes, grid, [x[0], y[0]], subsamples).map_err(|e| match e {
                    PaintError::Shape(k, e) => bad(&format!("regions[{k}]"), e.to_string()),
                    PaintError::Uncovered {
                        cell: (i, j),
                        covered,
                    } => {
                        let (x, y) = grid.centre(i, j);
                        bad(
                            "regions",
                            format!(
                                "cell ({i}, {j}) centred at (x, y) = ({x}, {y}) m is not covered \
                                 by the regions (covered fraction {covered:.4}, must be 1)"
                            ),
                        )
                    }
                })?;
                Cover::Plane {
                    grid: *grid,
                    cells,
                    regions: file.regions.len(),
                }
            }
        };

        let phase_of = |name: &str| used.iter().position(|(n, _)| n == name).unwrap_or(0);
        let need_rho = |k: usize, r: &RegionSpec| {
            r.rho
                .ok_or_else(|| bad(&format!("regions[{k}].rho"), "required for a fluid".into()))
        };
        let ghost = match n.ghost_fluid {
            GhostFluidKind::Swapped => Some(GhostFluid::Swapped),
            GhostFluidKind::Literal => Some(GhostFluid::Literal),
            GhostFluidKind::Off => None,
        };
        let regions = &file.regions;
        let setup = match used.as_slice() {
            [(_, Material::Fluid { eos, .. })] => {
                let model = Euler::new(*eos);
                let pure = |k: usize| {
                    let r = &regions[k];
                    Ok(Pure {
                        phase: 0,
                        content: Content {
                            alpha: [1.0],
                            rho: [need_rho(k, r)?],
                            p: [r.p],
                            u: r.u,
                            v: r.v,
                        },
                    })
                };
                let states = fill(&model, &cover, eps, &report, pure, |c| {
                    SVector::from([c.rho[0], c.u, c.v, c.p[0]])
                })?;
                Setup::Euler(model, states)
            }
            [
                (
                    n1,
                    Material::Fluid {
                        eos: e1,
                        residual_rho: r1,
                    },
                ),
                (
                    n2,
                    Material::Fluid {
                        eos: e2,
                        residual_rho: r2,
                    },
                ),
            ] => {
                let model = TwoFluid::new(*e1, *e2);
                let default_rho = |name: &str, given: Option<f64>| {
                    given.or_else(|| {
                        regions
                            .iter()
                            .find(|r| r.material == name && r.rho.is_some())
                            .and_then(|r| r.rho)
                    })
                };
                let residual = [default_rho(n1, *r1), default_rho(n2, *r2)];
                let pure = |k: usize| {
                    let r = &regions[k];
                    let rho = need_rho(k, r)?;
                    let phase = phase_of(&r.material);
                    let (alpha, rhos) = if phase == 0 {
                        ([1.0 - eps, eps], [rho, residual[1].unwrap_or(rho)])
                    } else {
                        ([eps, 1.0 - eps], [residual[0].unwrap_or(rho), rho])
                    };
                    Ok(Pure {
                        phase,
                        content: Content {
                            alpha,
                            rho: rhos,
                            p: [r.p, r.p],
                            u: r.u,
                            v: r.v,
                        },
                    })
                };
                let states = fill(&model, &cover, eps, &report, pure, |c| {
                    SVector::from([c.alpha[0], c.rho[0], c.rho[1], c.u, c.v, c.p[0], c.p[1]])
                })?;
                Setup::TwoFluid(model, states)
            }
            [
                (_, Material::Solid(s)),
                (fname, Material::Fluid { eos, residual_rho }),
            ]
            | [
                (fname, Material::Fluid { eos, residual_rho }),
                (_, Material::Solid(s)),
            ] => {
                let mut model = SolidFluid::new(*s, Fluid::new(*eos));
                if n.sliding {
                    model = model
                        .with_sliding(n.alpha_lim, ghost)
                        .map_err(|e| bad("numerics.alpha_lim", e.to_string()))?;
                }
                let fluid_rho = residual_rho.or_else(|| {
                    regions
                        .iter()
                        .find(|r| &r.material == fname && r.rho.is_some())
                        .and_then(|r| r.rho)
                });
                let rho0 = s.reference_density();
                // Phase 0 is the solid, phase 1 the fluid.
                let pure = |k: usize| {
                    let r = &regions[k];
                    let solid = &r.material != fname;
                    let (phase, alpha, rho) = if solid {
                        let rho_s = r.rho.unwrap_or(rho0);
                        (0, [1.0 - eps, eps], [rho_s, fluid_rho.unwrap_or(1.0)])
                    } else {
                        (1, [eps, 1.0 - eps], [rho0, need_rho(k, r)?])
                    };
                    Ok(Pure {
                        phase,
                        content: Content {
                            alpha,
                            rho,
                            p: [r.p, r.p],
                            u: r.u,
                            v: r.v,
                        },
                    })
                };
                let states = fill(&model, &cover, eps, &report, pure, |c| {
                    // Unstrained (isotropic) cobasis for the solid's density: S = 0.
                    let j = (c.rho[0] / rho0).cbrt();
                    SVector::from([
                        c.alpha[0], c.rho[0], c.rho[1], c.u, c.v, c.p[0], c.p[1], j, 0.0, 0.0, j, j,
                    ])
                })?;
                Setup::SolidFluid(model, states)
            }
            [(_, Material::Solid(_))] => {
                return Err(bad(
                    "regions",
                    "a solid needs a fluid material in the scene (the diffuse-interface model has one solid and one fluid phase)".into(),
                ));
            }
            [(_, Material::Solid(_)), (_, Material::Solid(_))] => {
                return Err(bad(
                    "regions",
                    "two solid materials: the diffuse-interface model has one solid and one fluid phase".into(),
                ));
            }
            _ => {
                return Err(bad(
                    "regions",
                    format!(
                        "the regions use {} materials ({}); a scene holds one fluid, two fluids, or one solid and one fluid",
                        used.len(),
                        used.iter()
                            .map(|(n, _)| n.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        };

        let domain = match plane {
            Err(grid) => Domain::Line {
                grid,
                settings: Settings {
                    reconstruction,
                    cfl: t.cfl,
                    boundaries: [boundary(lb), boundary(rb)],
                },
            },
            Ok((grid, extent)) => Domain::Plane {
                grid,
                extent,
                settings: PlaneSettings {
                    reconstruction,
                    cfl: t.cfl,
                    boundaries: PlaneBoundaries {
                        x: [boundary(lb), boundary(rb)],
                        y: [boundary(bb), boundary(tb)],
                    },
                    splitting: match n.splitting {
                        None | Some(SplittingKind::Alternating) => Splitting::Alternating,
                        Some(SplittingKind::Averaged) => Splitting::Averaged,
                    },
                    threads: n.threads,
                    geometry,
                },
            },
        };
        Ok(Scene {
            path: report.path.clone(),
            text: text.to_string(),
            domain,
            t_end: t.end,
            outputs,
            maps,
            safety,
            riemann: n.riemann,
            residual_reset: reset,
            plasticity,
            equilibrium: match n.pressure_equilibrium {
                EquilibriumKind::ClosedForm => EquilibriumMethod::ClosedForm,
                EquilibriumKind::Newton => EquilibriumMethod::Newton,
            },
            setup,
        })
    }

    /// Which model the scene runs: `"euler"`, `"two_fluid"` or `"solid_fluid"`.
    pub fn model_name(&self) -> &'static str {
        match self.setup {
            Setup::Euler(..) => "euler",
            Setup::TwoFluid(..) => "two_fluid",
            Setup::SolidFluid(..) => "solid_fluid",
        }
    }

    /// The grid of a 1D scene; for a 2D scene, its grid along `x` (see
    /// [`Scene::plane_grid`]).
    pub fn grid(&self) -> &Grid<f64> {
        match &self.domain {
            Domain::Line { grid, .. } => grid,
            Domain::Plane { grid, .. } => &grid.x,
        }
    }

    /// The 2D grid of a plane scene (`None` for a 1D scene).
    pub fn plane_grid(&self) -> Option<&Grid2<f64>> {
        match &self.domain {
            Domain::Line { .. } => None,
            Domain::Plane { grid, .. } => Some(grid),
        }
    }

    /// Whether the scene is 2D (its `[domain]` has `y`).
    pub fn is_plane(&self) -> bool {
        matches!(self.domain, Domain::Plane { .. })
    }

    /// Number of cells (2D: `nx ny`).
    pub fn cells(&self) -> usize {
        match &self.domain {
            Domain::Line { grid, .. } => grid.cells(),
            Domain::Plane { grid, .. } => grid.len(),
        }
    }

    /// The output times (s), ascending; the last one is the end time.
    pub fn outputs(&self) -> &[f64] {
        &self.outputs
    }

    /// The initial stored states (t = 0) of every cell, as the run starts from them: 1D
    /// in increasing `x`, 2D row-major with `x` fastest.
    pub fn initial_states(&self) -> StateFields {
        match &self.setup {
            Setup::Euler(_, s) => StateFields::of::<Euler<StiffenedGas>>(s),
            Setup::TwoFluid(_, s) => StateFields::of::<TwoFluid<StiffenedGas>>(s),
            Setup::SolidFluid(_, s) => StateFields::of::<SolidFluid>(s),
        }
    }
}

/// The initial states of every cell: in 1D each cell's region's pure state (`pure`); in
/// 2D a cell of one region likewise, a cut cell the [`mix`] of its regions' pure states.
/// `prim` makes the model's primitive variables of a content.
fn fill<M: Model<f64>, const P: usize>(
    model: &M,
    cover: &Cover,
    eps: f64,
    report: &Report,
    pure: impl Fn(usize) -> Result<Pure<P>>,
    prim: impl Fn(&Content<P>) -> M::Prim,
) -> Result<Vec<M::State>> {
    let state = |c: &Content<P>| model.local(&prim(c)).map(|l| model.state(&l));
    let region_error =
        |k: usize, e: crate::StateError| report.bad(&format!("regions[{k}]"), e.to_string());
    match cover {
        Cover::Line(region_of) => region_of
            .iter()
            .map(|&k| state(&pure(k)?.content).map_err(|e| region_error(k, e)))
            .collect(),
        Cover::Plane {
            grid,
            cells,
            regions,
        } => {
            // Each region's pure content and state, made (and checked) at its first cell.
            let mut made: Vec<Option<(Pure<P>, M::State)>> = vec![None; *regions];
            let ensure = |made: &mut Vec<Option<(Pure<P>, M::State)>>, k: usize| -> Result<()> {
                if made[k].is_none() {
                    let r = pure(k)?;
                    let s = state(&r.content).map_err(|e| region_error(k, e))?;
                    made[k] = Some((r, s));
                }
                Ok(())
            };
            let mut states = Vec::with_capacity(cells.len());
            let (nx, _) = grid.cells();
            for (c, cell) in cells.iter().enumerate() {
                match cell {
                    CellPaint::Pure(k) => {
                        ensure(&mut made, *k)?;
                        if let Some((_, s)) = &made[*k] {
                            states.push(*s);
                        }
                    }
                    CellPaint::Mixed(parts) => {
                        for &(k, _) in parts {
                            ensure(&mut made, k)?;
                        }
                        let mixed: Vec<(f64, &Pure<P>)> = parts
                            .iter()
                            .filter_map(|&(k, w)| made[k].as_ref().map(|(r, _)| (w, r)))
                            .collect();
                        let s = state(&mix(&mixed, eps)).map_err(|e| {
                            let (i, j) = (c % nx, c / nx);
                            let (x, y) = grid.centre(i, j);
                            let names: Vec<String> =
                                parts.iter().map(|(k, _)| format!("regions[{k}]")).collect();
                            report.bad(
                                "regions",
                                format!(
                                    "cell ({i}, {j}) centred at (x, y) = ({x}, {y}) m, cut by {}: {e}",
                                    names.join(", ")
                                ),
                            )
                        })?;
                        states.push(s);
                    }
                }
            }
            Ok(states)
        }
    }
}

/// A grid's error as the scene's: `domain.x` / `domain.y` or `domain.cells`.
fn grid_error(report: &Report, e: Error, key: &str, axis: &str) -> Error {
    match e {
        Error::InvalidParameter {
            parameter,
            value,
            reason,
        } => {
            let (key, parameter) = if parameter == "cells" {
                ("domain.cells", parameter)
            } else {
                (key, parameter.replacen('x', axis, 1))
            };
            report.bad(key, format!("{parameter} = {value}: {reason}"))
        }
        other => other,
    }
}

/// The keys of a region that only a 2D region has, with whether they are given.
fn plane_keys(r: &RegionSpec) -> [(&'static str, bool); 6] {
    [
        ("y", r.y.is_some()),
        ("shape", r.shape.is_some()),
        ("centre", r.centre.is_some()),
        ("radius", r.radius.is_some()),
        ("radii", r.radii.is_some()),
        ("vertices", r.vertices.is_some()),
    ]
}

/// A 1D region's `x`, after rejecting the keys of 2D regions.
fn line_interval(report: &Report, k: usize, r: &RegionSpec) -> Result<[f64; 2]> {
    if let Some((key, _)) = plane_keys(r).into_iter().find(|(_, given)| *given) {
        return Err(report.bad(
            &format!("regions[{k}].{key}"),
            "only a region of a 2D domain (with y) has it; a 1D region is x = [a, b]",
        ));
    }
    r.x.ok_or_else(|| {
        report.bad(
            &format!("regions[{k}].x"),
            "missing: a 1D region needs x = [a, b]",
        )
    })
}

/// A 2D region's shape: its `shape` (default rectangle) with exactly that shape's keys.
fn region_shape(report: &Report, k: usize, r: &RegionSpec) -> Result<Shape> {
    let kind = r.shape.unwrap_or(ShapeKind::Rectangle);
    let given = [
        ("x", r.x.is_some()),
        ("y", r.y.is_some()),
        ("centre", r.centre.is_some()),
        ("radius", r.radius.is_some()),
        ("radii", r.radii.is_some()),
        ("vertices", r.vertices.is_some()),
    ];
    let name = kind.name();
    let takes = kind.keys().join(" and ");
    let implicit = if r.shape.is_none() {
        " (a region without `shape` is a rectangle)"
    } else {
        ""
    };
    for (key, present) in given {
        if present && !kind.keys().contains(&key) {
            return Err(report.bad(
                &format!("regions[{k}].{key}"),
                format!("not a key of a {name} region{implicit}: it takes {takes}"),
            ));
        }
    }
    for key in kind.keys() {
        if given.iter().any(|(g, present)| g == key && !present) {
            return Err(report.bad(
                &format!("regions[{k}].{key}"),
                format!("missing: a {name} region{implicit} needs {takes}"),
            ));
        }
    }
    let shape = match kind {
        ShapeKind::Rectangle => Shape::rectangle(r.x.unwrap_or_default(), r.y.unwrap_or_default()),
        ShapeKind::Disc => Shape::disc(r.centre.unwrap_or_default(), r.radius.unwrap_or_default()),
        ShapeKind::Polygon => Shape::polygon(r.vertices.clone().unwrap_or_default()),
        ShapeKind::Ring => Shape::ring(r.centre.unwrap_or_default(), r.radii.unwrap_or_default()),
    };
    shape.map_err(|e| match e {
        Error::InvalidParameter {
            parameter,
            value,
            reason,
        } => report.bad(
            &format!("regions[{k}].{parameter}"),
            format!("{value}: {reason}"),
        ),
        other => report.bad(&format!("regions[{k}]"), other.to_string()),
    })
}

/// The dotted key and message of a material's error: `materials.NAME.PARAMETER`.
fn material_error(name: &str, e: Error) -> (String, String) {
    match e {
        Error::InvalidParameter {
            parameter,
            value,
            reason,
        } => (
            format!("materials.{name}.{parameter}"),
            format!("{value}: {reason}"),
        ),
        other => (format!("materials.{name}"), other.to_string()),
    }
}

fn material(spec: &MaterialSpec) -> Result<Material> {
    let eos = StiffenedGas::new(spec.gamma, spec.p_inf)?;
    match spec.shear_modulus {
        None => {
            if spec.yield_strength.is_some() {
                return Err(Error::invalid_parameter(
                    "yield_strength",
                    spec.yield_strength.unwrap_or_default(),
                    "only a solid (with shear_modulus) has a yield strength",
                ));
            }
            if let Some(r) = spec.rho0 {
                if !(r.is_finite() && r > 0.0) {
                    return Err(Error::invalid_parameter("rho0", r, "must be positive"));
                }
            }
            Ok(Material::Fluid {
                eos,
                residual_rho: spec.rho0,
            })
        }
        Some(mu) => {
            let rho0 = spec.rho0.ok_or_else(|| {
                Error::invalid_parameter("rho0", "missing", "a solid needs its reference density")
            })?;
            let shear = QuadraticShear::new(mu, rho0).map_err(|e| match e {
                Error::InvalidParameter {
                    parameter,
                    value,
                    reason,
                } if parameter == "mu" => Error::InvalidParameter {
                    parameter: "shear_modulus".into(),
                    value,
                    reason,
                },
                other => other,
            })?;
            Ok(Material::Solid(Solid::new(
                eos,
                shear,
                spec.yield_strength,
            )?))
        }
    }
}
