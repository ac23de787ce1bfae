//! The case file, as typed data: every key of `docs/case-format.md` is a field here.
//!
//! Unknown keys are rejected (`deny_unknown_fields`), so a typo is an error naming the expected
//! keys, never a silently ignored setting.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nodal_core::volume::IntegrationGrid;
use serde::{Deserialize, Serialize};

pub use super::schema_dynamics::{
    ArtificialStressSpec, BoundsSpec, ContactSpec, DynamicsSection, FormulationName,
    InitialVelocitySpec, MaterialName, ModeName, PlasticitySpec, ProbeQuantity, ProbeSpec,
    WallSpec,
};
pub use super::schema_solve::{
    ConditionKind, ConditionSpec, DiffusionSection, DirichletName, ElasticityModel,
    ElasticitySection, SifSection, SolverName, SolverSection, ValueSpec, ValuesSpec,
};

/// A whole case file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct CaseFile {
    /// `[case]`: what is solved.
    pub case: CaseSection,
    /// `[domain]`: the body Ω, a shape tree (optional with `cloud.layout = "file"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<ShapeSpec>,
    /// `[cloud]`: how Ω is filled with nodes.
    pub cloud: CloudSection,
    /// `[operators]`: kernel and support.
    #[serde(default)]
    pub operators: OperatorsSection,
    /// `[neighbours]`: the search method.
    #[serde(default)]
    pub neighbours: NeighboursSection,
    /// `[regions.<name>]`: named node sets, each a shape.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub regions: BTreeMap<String, ShapeSpec>,
    /// `[[bodies]]`: the bodies of problem `"dynamics"`, each with its shape and material; their
    /// union is the domain unless `[domain]` is given.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodySpec>,
    /// `[[cracks]]`: straight slits of a 2D domain.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cracks: Vec<CrackSpec>,
    /// `[diffusion]` (problem `"diffusion"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diffusion: Option<DiffusionSection>,
    /// `[elasticity]` (problem `"elasticity"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elasticity: Option<ElasticitySection>,
    /// `[[boundary_conditions]]` of the static problems, in priority order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundary_conditions: Vec<ConditionSpec>,
    /// `[solver]` of the static problems.
    #[serde(default)]
    pub solver: SolverSection,
    /// `[dynamics]` (problem `"dynamics"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<DynamicsSection>,
    /// `[[walls]]` (problem `"dynamics"`): rigid planes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<WallSpec>,
    /// `[[probes]]` (problem `"dynamics"`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<ProbeSpec>,
    /// `[adapt]`: move the nodes by the uniform-pressure flow before the problem runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adapt: Option<AdaptSection>,
    /// `[study]`: run once per spacing and fit convergence rates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<StudySection>,
    /// `[output]`: where results go.
    #[serde(default)]
    pub output: OutputSection,
}

/// One `[[cracks]]` entry: the segment from `start` to `end` (2D), traction-free on both faces.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct CrackSpec {
    /// `cracks[k].start = [x, y]`.
    pub start: Vec<f64>,
    /// `cracks[k].end = [x, y]`.
    pub end: Vec<f64>,
}

/// `[case]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct CaseSection {
    /// `case.name`: names the output files.
    pub name: String,
    /// `case.problem`.
    pub problem: Problem,
    /// `case.dimension`: 2 or 3.
    pub dimension: i64,
    /// `case.description`: free text copied to `summary.json`.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
}

/// `case.problem`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Problem {
    /// Build the cloud and its neighbourhoods, report their statistics.
    Cloud,
    /// Meshless operators: volumes, gradient, compatibility, correction.
    Operators,
    /// Static diffusion `−∇·(k∇u) = s`.
    Diffusion,
    /// Static small-strain linear elasticity.
    Elasticity,
    /// Explicit dynamics (planned).
    Dynamics,
}

impl Problem {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Problem::Cloud => "cloud",
            Problem::Operators => "operators",
            Problem::Diffusion => "diffusion",
            Problem::Elasticity => "elasticity",
            Problem::Dynamics => "dynamics",
        }
    }
}

/// A shape of the domain or of a region: a primitive or a CSG combination, tagged by `shape`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(
    tag = "shape",
    rename_all = "snake_case",
    deny_unknown_fields,
    expecting = "a shape table (shape = \"box\", \"disk\", \"polygon\", …)"
)]
pub enum ShapeSpec {
    /// Axis-aligned box `[min, max]`.
    Box {
        /// Lower corner.
        min: Vec<f64>,
        /// Upper corner.
        max: Vec<f64>,
    },
    /// Ball (a disk in 2D).
    #[serde(alias = "disk", alias = "sphere")]
    Ball {
        /// Centre.
        centre: Vec<f64>,
        /// Radius.
        radius: f64,
    },
    /// Half-space `(x − point)·normal < 0`.
    HalfSpace {
        /// A point of the bounding plane.
        point: Vec<f64>,
        /// Outward normal.
        normal: Vec<f64>,
    },
    /// Capped cylinder around the segment `[start, end]` (a rectangle in 2D).
    Cylinder {
        /// First end of the axis.
        start: Vec<f64>,
        /// Second end of the axis.
        end: Vec<f64>,
        /// Radius (half-width in 2D).
        radius: f64,
    },
    /// Simple polygon in the (x, y) plane (an infinite prism along z in 3D), given by its
    /// vertices or by a file of them.
    Polygon {
        /// Vertices `[[x, y], …]`, either orientation.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vertices: Option<Vec<[f64; 2]>>,
        /// A CSV file of the vertices, one `x, y` per line (a header line is allowed),
        /// relative to the case file.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        file: Option<PathBuf>,
    },
    /// The solid bounded by a closed triangle surface read from an STL or OBJ file (3D), placed by
    /// `x ↦ R(axis, degrees) (units · scale · x) + translation`.
    Mesh {
        /// The STL (binary or ASCII) or OBJ file, relative to the case file.
        file: PathBuf,
        /// The length unit of the file's coordinates.
        #[serde(default)]
        units: LengthUnit,
        /// A factor applied after the units.
        #[serde(default = "unit_scale")]
        scale: f64,
        /// A rotation about an axis through the origin, applied after scaling.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rotation: Option<RotationSpec>,
        /// A translation, applied last.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        translation: Option<Vec<f64>>,
    },
    /// Union of parts.
    Union {
        /// The parts.
        parts: Vec<ShapeSpec>,
    },
    /// Intersection of parts.
    Intersection {
        /// The parts.
        parts: Vec<ShapeSpec>,
    },
    /// `base` minus every shape of `minus`.
    Difference {
        /// The shape cut from.
        base: std::boxed::Box<ShapeSpec>,
        /// The shapes removed.
        minus: Vec<ShapeSpec>,
    },
}

fn unit_scale() -> f64 {
    1.0
}

/// `units` of a surface file: the length its coordinates are counted in.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    /// Metres.
    #[default]
    M,
    /// Centimetres.
    Cm,
    /// Millimetres (the usual unit of CAD exports).
    Mm,
    /// Micrometres.
    Um,
    /// Inches.
    In,
}

impl LengthUnit {
    /// The length of one unit in the case's length unit (metres).
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 1e-2,
            LengthUnit::Mm => 1e-3,
            LengthUnit::Um => 1e-6,
            LengthUnit::In => 0.0254,
        }
    }
}

/// `rotation = { axis = [ax, ay, az], degrees = θ }`: the right-handed rotation by `θ` about
/// the axis through the origin.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a table { axis = [x, y, z], degrees = angle }"
)]
pub struct RotationSpec {
    /// The axis direction (any length but zero).
    pub axis: Vec<f64>,
    /// The angle in degrees.
    pub degrees: f64,
}

/// `[cloud]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct CloudSection {
    /// `cloud.spacing`: nominal node spacing `h` (length).
    pub spacing: f64,
    /// `cloud.layout`.
    #[serde(default)]
    pub layout: LayoutName,
    /// `cloud.jitter`: jitter amplitude as a fraction of `h` (jittered layout).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
    /// `cloud.seed`: random seed (jittered and Poisson-disk layouts).
    #[serde(default)]
    pub seed: u64,
    /// `cloud.boundary`.
    #[serde(default)]
    pub boundary: BoundaryName,
    /// `cloud.file`: a CSV or VTK point file (layout `"file"`), relative to the case file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    /// `cloud.grading`: relative local spacing `g(x, y, z)`, local spacing `h(x) = h · g(x)`
    /// (embedded lattice only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grading: Option<String>,
}

/// `cloud.layout`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LayoutName {
    /// Cartesian lattice.
    #[default]
    Lattice,
    /// Jittered lattice.
    Jittered,
    /// Poisson-disk sampling.
    PoissonDisk,
    /// Points read from `cloud.file`.
    File,
}

/// `cloud.boundary`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryName {
    /// No node on the boundary.
    #[default]
    Embedded,
    /// Nodes on the boundary.
    Fitted,
}

/// `[operators]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct OperatorsSection {
    /// `operators.kernel`.
    #[serde(default)]
    pub kernel: KernelName,
    /// `operators.support`: support radius `H` over spacing `h`.
    #[serde(default = "default_support")]
    pub support: f64,
    /// `operators.gradient` (problem `"operators"`).
    #[serde(default)]
    pub gradient: GradientName,
    /// `operators.volumes` (problem `"operators"`).
    #[serde(default)]
    pub volumes: VolumesName,
    /// `operators.correction` (default `"none"` for problem `"operators"`, `"exact"` for the
    /// static problems).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correction: Option<CorrectionName>,
    /// `operators.correction_tolerance`: target `‖∇̃*1‖_L2` of the approximate correction.
    #[serde(default = "default_tolerance")]
    pub correction_tolerance: f64,
    /// `operators.embedded_boundary`: boundary model of embedded clouds.
    #[serde(default)]
    pub embedded_boundary: EmbeddedBoundaryName,
    /// `operators.voronoi_samples`: sub-cells per spacing of the 3D Voronoi approximation.
    #[serde(default = "default_voronoi_samples")]
    pub voronoi_samples: i64,
    /// `operators.integration_cells`: integration cells per spacing of `"integrated"` volumes.
    #[serde(default = "default_integration_cells")]
    pub integration_cells: i64,
    /// `operators.integration_order`: Gauss points per cell and axis of `"integrated"` volumes.
    #[serde(default = "default_integration_order")]
    pub integration_order: i64,
}

fn default_integration_cells() -> i64 {
    IntegrationGrid::default().cells_per_spacing as i64
}

fn default_integration_order() -> i64 {
    IntegrationGrid::default().order as i64
}

fn default_tolerance() -> f64 {
    1.0
}

fn default_voronoi_samples() -> i64 {
    4
}

/// `operators.gradient`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GradientName {
    /// SPH.
    Sph,
    /// Shepard-renormalised SPH.
    Rsph0,
    /// Linearly corrected SPH (Randles–Libersky, Bonet–Lok).
    #[default]
    Rsph1,
    /// Moving least squares, order 1, diffuse derivative.
    Mls,
    /// Moving least squares, order 2, diffuse derivative.
    Mls2,
    /// The dual gradient of the nodal volumes, `a_ji = −(∂V_i/∂x_j)/V_j`.
    Volume,
}

/// `operators.volumes`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum VolumesName {
    /// `V_i = 1 / Σ_j W_ij`.
    Shepard,
    /// Voronoi cells clipped by the domain.
    #[default]
    Voronoi,
    /// Partition-of-unity volumes `V_i = ∫_Ω φ_i` on an integration grid.
    Integrated,
}

/// `operators.embedded_boundary`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum EmbeddedBoundaryName {
    /// Boundary points on inside/outside pairs, extrapolated values, matrix volumes.
    #[default]
    Points,
    /// Boundary terms carried by the nodes whose Voronoi cell reaches the boundary.
    Nodes,
}

/// `operators.correction`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CorrectionName {
    /// The classical operator as it is.
    #[default]
    None,
    /// The exact compatibility correction.
    Exact,
    /// A cheaper correction to `operators.correction_tolerance`.
    Approximate,
}

fn default_support() -> f64 {
    2.6
}

impl Default for OperatorsSection {
    fn default() -> Self {
        Self {
            kernel: KernelName::default(),
            support: default_support(),
            gradient: GradientName::default(),
            volumes: VolumesName::default(),
            correction: None,
            correction_tolerance: default_tolerance(),
            embedded_boundary: EmbeddedBoundaryName::default(),
            voronoi_samples: default_voronoi_samples(),
            integration_cells: default_integration_cells(),
            integration_order: default_integration_order(),
        }
    }
}

/// `operators.kernel`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum KernelName {
    /// Cubic B-spline (M4).
    CubicSpline,
    /// Quintic B-spline (M6).
    QuinticSpline,
    /// Wendland C2.
    #[default]
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
}

/// `[neighbours]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct NeighboursSection {
    /// `neighbours.search`.
    #[serde(default)]
    pub search: SearchName,
}

/// `neighbours.search`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SearchName {
    /// Uniform cell list.
    #[default]
    CellList,
    /// kiddo's immutable k-d tree.
    KdTree,
    /// O(N²) reference.
    BruteForce,
}

/// `[adapt]`: cloud adaptation by the uniform-pressure flow `δx_i = −α h_i² (∇*1)_i`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct AdaptSection {
    /// `adapt.step`: `α`.
    #[serde(default = "default_adapt_step")]
    pub step: f64,
    /// `adapt.iterations`: the largest number of accepted iterations.
    #[serde(default = "default_adapt_iterations")]
    pub iterations: i64,
    /// `adapt.target`: stop when `‖∇*1‖_L2 ≤ target`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<f64>,
    /// `adapt.max_move`: the largest move of a node per iteration, over `h`.
    #[serde(default = "default_adapt_max_move")]
    pub max_move: f64,
    /// `adapt.margin`: interior nodes end at `φ ≤ −margin · h`.
    #[serde(default = "default_adapt_margin")]
    pub margin: f64,
}

fn default_adapt_step() -> f64 {
    nodal_core::adapt::AdaptSpec::default().step
}

fn default_adapt_iterations() -> i64 {
    nodal_core::adapt::AdaptSpec::default().iterations as i64
}

fn default_adapt_max_move() -> f64 {
    nodal_core::adapt::AdaptSpec::default().max_move
}

fn default_adapt_margin() -> f64 {
    nodal_core::adapt::AdaptSpec::default().margin
}

/// `[study]`: a spatial study (`spacings`) or a parameter study (`key` and `values`).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct StudySection {
    /// `study.spacings`: one run per spacing, overriding `cloud.spacing`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacings: Option<Vec<f64>>,
    /// `study.key`: the dotted key a parameter study sets, e.g. `dynamics.uniform_pressure`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
    /// `study.values`: one run per value of `study.key`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<toml::Value>>,
    /// `[study.reference]`: reference values of metrics; each run of a parameter study reports
    /// `error_<metric> = metric / reference − 1`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub reference: BTreeMap<String, f64>,
}

/// `[output]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct OutputSection {
    /// `output.directory` (default `out/<case.name>`, relative to the working directory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub directory: Option<PathBuf>,
}

/// One `[[bodies]]` entry: a body of problem `"dynamics"` with its own shape, material and
/// initial velocity; the keys it omits are those of `[dynamics]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct BodySpec {
    /// The body's name (a region of that name selects its particles).
    pub name: String,
    /// Its shape.
    pub shape: ShapeSpec,
    /// Its constitutive law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialName>,
    /// Its Young's modulus `E`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub young: Option<f64>,
    /// Its Poisson's ratio `ν`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// Its reference density `ρ₀`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Its J2 plasticity (with `material = "hencky"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plasticity: Option<PlasticitySpec>,
    /// Its initial velocity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity: Option<InitialVelocitySpec>,
}
