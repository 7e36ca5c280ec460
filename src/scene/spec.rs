//! The TOML schema of a scene file (documented key by key in `docs/scenes.md`).

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Unexpected, Visitor};
use std::collections::BTreeMap;
use std::fmt;

/// A scene file as written (before validation).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[domain]`: extent, cells, boundaries.
    pub domain: DomainSpec,
    /// `[time]`: end time, CFL, output times.
    pub time: TimeSpec,
    /// `[numerics]`: solver choices (all optional).
    #[serde(default)]
    pub numerics: NumericsSpec,
    /// `[materials.NAME]`: the materials the regions refer to.
    pub materials: BTreeMap<String, MaterialSpec>,
    /// `[[regions]]`: initial states on intervals (1D) or shapes (2D) of the domain.
    pub regions: Vec<RegionSpec>,
}

/// `[domain]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// `x = [x_min, x_max]` (m).
    pub x: [f64; 2],
    /// `y = [y_min, y_max]` (m): present for a 2D (plane) domain only.
    pub y: Option<[f64; 2]>,
    /// Number of cells: `N` (1D) or `[nx, ny]` (2D).
    pub cells: CellsSpec,
    /// `boundary = { left = ..., right = ... }` (2D: also `bottom`, `top`), default
    /// transmissive on every side.
    #[serde(default)]
    pub boundary: BoundarySpec,
    /// `geometry = "planar" | "axisymmetric"` (2D only, default planar): plane strain,
    /// or axisymmetric with `x` the axis and `y` the radius.
    pub geometry: Option<GeometryKind>,
}

/// The geometry of a 2D domain by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GeometryKind {
    /// `"planar"`: plane strain in `(x, y)`.
    Planar,
    /// `"axisymmetric"`: `x` axial, `y` the radius `r >= 0`.
    Axisymmetric,
}

/// `cells` as written: one count (1D) or a list of counts (2D when it is a pair; any
/// other length is rejected by the validation with a message naming `domain.cells`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CellsSpec {
    /// `cells = N`.
    Line(usize),
    /// `cells = [nx, ny, ...]`, as written.
    List(Vec<usize>),
}

impl<'de> Deserialize<'de> for CellsSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Cells;
        impl<'de> Visitor<'de> for Cells {
            type Value = CellsSpec;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a cell count N (1D) or a pair of counts [nx, ny] (2D)")
            }
            fn visit_u64<E: de::Error>(self, n: u64) -> Result<CellsSpec, E> {
                usize::try_from(n)
                    .map(CellsSpec::Line)
                    .map_err(|_| E::invalid_value(Unexpected::Unsigned(n), &self))
            }
            fn visit_i64<E: de::Error>(self, n: i64) -> Result<CellsSpec, E> {
                match u64::try_from(n) {
                    Ok(n) => self.visit_u64(n),
                    Err(_) => Err(E::invalid_value(Unexpected::Signed(n), &self)),
                }
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<CellsSpec, A::Error> {
                let mut counts = Vec::new();
                while let Some(n) = seq.next_element::<usize>()? {
                    counts.push(n);
                }
                Ok(CellsSpec::List(counts))
            }
        }
        deserializer.deserialize_any(Cells)
    }
}

/// The boundary conditions of the sides.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// At `x_min`.
    #[serde(default)]
    pub left: BoundaryKind,
    /// At `x_max`.
    #[serde(default)]
    pub right: BoundaryKind,
    /// At `y_min` (2D only; default transmissive).
    pub bottom: Option<BoundaryKind>,
    /// At `y_max` (2D only; default transmissive).
    pub top: Option<BoundaryKind>,
}

impl Default for BoundarySpec {
    fn default() -> Self {
        BoundarySpec {
            left: BoundaryKind::Transmissive,
            right: BoundaryKind::Transmissive,
            bottom: None,
            top: None,
        }
    }
}

/// A boundary condition by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryKind {
    /// `"transmissive"`: zero-gradient ghosts.
    #[default]
    Transmissive,
    /// `"wall"`: rigid free-slip wall.
    Wall,
    /// `"no_slip_wall"`: rigid wall that also stops the tangential velocity.
    NoSlipWall,
    /// `"periodic"` (both sides).
    Periodic,
}

/// `[time]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// `end` (s).
    pub end: f64,
    /// `cfl`, default 0.8.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// `outputs` (s), default `[end]`.
    #[serde(default)]
    pub outputs: Vec<f64>,
    /// `maps`: the fields drawn as PNG colour maps at each output of a 2D scene (names
    /// of `scene::PLANE_FIELDS`), default `["rho"]`.
    pub maps: Option<Vec<String>>,
}

fn default_cfl() -> f64 {
    0.8
}

/// `[numerics]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSpec {
    /// `riemann = "hllc" | "hll"`.
    pub riemann: RiemannKind,
    /// `reconstruction = "muscl" | "first_order"`.
    pub reconstruction: ReconstructionKind,
    /// `limiter = "minmod" | "van_leer" | "mc"`.
    pub limiter: LimiterKind,
    /// `residual_volume_fraction`: the other phase's volume fraction in a pure region.
    pub residual_volume_fraction: f64,
    /// `pressure_equilibrium = "closed_form" | "newton"`.
    pub pressure_equilibrium: EquilibriumKind,
    /// `sliding`: `sigma*_12 = 0` at solid–fluid contacts (solid–fluid scenes).
    pub sliding: bool,
    /// `alpha_lim`: solid threshold of the sliding switch.
    pub alpha_lim: f64,
    /// `ghost_fluid = "swapped" | "literal" | "off"`.
    pub ghost_fluid: GhostFluidKind,
    /// `residual_solid_reset`: solid volume fraction below which the residual solid's
    /// cobasis is reset to the unstrained one each step (solid–fluid scenes; 0 = off).
    pub residual_solid_reset: f64,
    /// `plasticity = "instantaneous" | "small_strain" | "ode"`: the plastic relaxation
    /// of a solid with a yield strength.
    pub plasticity: PlasticityKind,
    /// `tau0` (s): relaxation time constant of `"small_strain"` and `"ode"`.
    pub tau0: f64,
    /// `relaxation_exponent`: the exponent `n` of the relaxation time (22) (`"ode"`).
    pub relaxation_exponent: f64,
    /// `splitting = "alternating" | "averaged"` (2D only): how the two sweeps make a step.
    pub splitting: Option<SplittingKind>,
    /// `threads` (2D only): worker threads of the sweeps; default rayon's.
    pub threads: Option<usize>,
    /// `subsamples` (2D only): sub-cell samples per direction in cells cut by a region
    /// boundary; default 8.
    pub subsamples: Option<usize>,
    /// `retries`: retries of a failed step with the CFL number halved each time
    /// (`scheme::Safety::halvings`); default 0.
    pub retries: u32,
    /// `first_order_retry`: one more retry of a failed step at first order
    /// (`scheme::Safety::first_order`); default false.
    pub first_order_retry: bool,
}

/// Dimensional splitting by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SplittingKind {
    /// `"alternating"`: `x, y` then `y, x` on alternate steps.
    Alternating,
    /// `"averaged"`: the mean of both orders each step.
    Averaged,
}

/// Plastic relaxation variant by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlasticityKind {
    /// `"instantaneous"`: onto the yield surface each step (radial return).
    Instantaneous,
    /// `"small_strain"`: the closed form (25) with `tau0`.
    SmallStrain,
    /// `"ode"`: direct integration of (20) with (22), `tau0` and `relaxation_exponent`.
    Ode,
}

impl Default for NumericsSpec {
    fn default() -> Self {
        NumericsSpec {
            riemann: RiemannKind::Hllc,
            reconstruction: ReconstructionKind::Muscl,
            limiter: LimiterKind::Minmod,
            residual_volume_fraction: 1e-6,
            pressure_equilibrium: EquilibriumKind::ClosedForm,
            sliding: true,
            alpha_lim: 0.5,
            ghost_fluid: GhostFluidKind::Swapped,
            residual_solid_reset: 0.01,
            plasticity: PlasticityKind::Instantaneous,
            tau0: 1e-12,
            relaxation_exponent: 1.0,
            splitting: None,
            threads: None,
            subsamples: None,
            retries: 0,
            first_order_retry: false,
        }
    }
}

/// Riemann solver by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RiemannKind {
    /// `"hllc"`.
    Hllc,
    /// `"hll"`.
    Hll,
}

/// Reconstruction by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReconstructionKind {
    /// `"first_order"`.
    FirstOrder,
    /// `"muscl"`.
    Muscl,
}

/// Limiter by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimiterKind {
    /// `"minmod"`.
    Minmod,
    /// `"van_leer"`.
    VanLeer,
    /// `"mc"` (monotonized central).
    Mc,
}

/// Pressure-equilibrium method by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EquilibriumKind {
    /// `"closed_form"`.
    ClosedForm,
    /// `"newton"`.
    Newton,
}

/// Ghost-fluid reading by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GhostFluidKind {
    /// `"swapped"` (recommended).
    Swapped,
    /// `"literal"` (the paper's wording; for comparison).
    Literal,
    /// `"off"`: the `sigma*_12 = 0` switch alone.
    Off,
}

/// `[materials.NAME]`: a stiffened gas; with `shear_modulus` (and `rho0`) a solid.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// `eos = "stiffened_gas"`.
    pub eos: EosKind,
    /// `gamma` (> 1).
    pub gamma: f64,
    /// `p_inf` (Pa, >= 0), default 0.
    #[serde(default)]
    pub p_inf: f64,
    /// `rho0` (kg m⁻³): reference density of a solid; for a fluid, its density as a
    /// residual phase.
    pub rho0: Option<f64>,
    /// `shear_modulus` (Pa): makes the material a solid.
    pub shear_modulus: Option<f64>,
    /// `yield_strength` (Pa): optional von Mises yield strength of a solid.
    pub yield_strength: Option<f64>,
}

/// EOS family by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EosKind {
    /// `"stiffened_gas"` (an ideal gas is `p_inf = 0`).
    StiffenedGas,
}

/// `[[regions]]`: a material and its initial state on `x = [a, b]` (1D) or on a shape
/// (2D).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// `x = [a, b]` (m): the interval of a 1D region; the `x` extent of a 2D rectangle.
    pub x: Option<[f64; 2]>,
    /// `y = [a, b]` (m): the `y` extent of a 2D rectangle.
    pub y: Option<[f64; 2]>,
    /// `shape` (2D): `"rectangle"` (the default when `x` and `y` are given), `"disc"`,
    /// `"polygon"`, `"ring"`.
    pub shape: Option<ShapeKind>,
    /// `centre = [x, y]` (m) of a disc or ring.
    pub centre: Option<[f64; 2]>,
    /// `radius` (m) of a disc.
    pub radius: Option<f64>,
    /// `radii = [inner, outer]` (m) of a ring.
    pub radii: Option<[f64; 2]>,
    /// `vertices = [[x, y], ...]` (m) of a polygon.
    pub vertices: Option<Vec<[f64; 2]>>,
    /// `material`: a key of `[materials]`.
    pub material: String,
    /// `rho` (kg m⁻³): required for a fluid; a solid defaults to `rho0` (unstrained).
    pub rho: Option<f64>,
    /// `u` (m s⁻¹), default 0.
    #[serde(default)]
    pub u: f64,
    /// `v` (m s⁻¹, tangential), default 0.
    #[serde(default)]
    pub v: f64,
    /// `p` (Pa).
    pub p: f64,
}

/// A 2D region's shape by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// `"rectangle"`: `x`, `y`.
    Rectangle,
    /// `"disc"`: `centre`, `radius`.
    Disc,
    /// `"polygon"`: `vertices`.
    Polygon,
    /// `"ring"`: `centre`, `radii`.
    Ring,
}

impl ShapeKind {
    /// The name as written in a scene file.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Rectangle => "rectangle",
            ShapeKind::Disc => "disc",
            ShapeKind::Polygon => "polygon",
            ShapeKind::Ring => "ring",
        }
    }

    /// The geometry keys the shape takes.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Rectangle => &["x", "y"],
            ShapeKind::Disc => &["centre", "radius"],
            ShapeKind::Polygon => &["vertices"],
            ShapeKind::Ring => &["centre", "radii"],
        }
    }
}
