//! The sections of the static problems (`"diffusion"`, `"elasticity"`): material, loads, the
//! exact solution, `[[boundary_conditions]]` and `[solver]`.

use serde::{Deserialize, Serialize};

/// A number or an expression of `x, y, z` (e.g. `"sin(pi*x)*exp(y)"`), or `"exact"` where the
/// exact solution supplies the value.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(
    untagged,
    expecting = "expected a number, or a string: an expression of x, y, z (and t), \"exact\" or \"free\""
)]
pub enum ValueSpec {
    /// A constant.
    Number(f64),
    /// An expression, `"exact"`, or (per component of a displacement) `"free"`.
    Text(String),
}

impl ValueSpec {
    /// The value as expression text.
    pub fn text(&self) -> String {
        match self {
            ValueSpec::Number(v) => format!("{v:?}"),
            ValueSpec::Text(s) => s.trim().to_string(),
        }
    }
}

/// One value or one per component.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(
    untagged,
    expecting = "expected a value (a number, or a string: an expression, \"exact\" or \"free\") or a list of one value per component"
)]
pub enum ValuesSpec {
    /// The same value for every component (or the scalar of a diffusion condition).
    One(ValueSpec),
    /// One value per component.
    PerComponent(Vec<ValueSpec>),
}

fn zero() -> ValueSpec {
    ValueSpec::Number(0.0)
}

fn one() -> f64 {
    1.0
}

/// `[diffusion]`: `−∇·(k∇u) = s`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct DiffusionSection {
    /// `diffusion.conductivity`: `k > 0`.
    #[serde(default = "one")]
    pub conductivity: f64,
    /// `diffusion.source`: `s(x)`.
    #[serde(default = "zero")]
    pub source: ValueSpec,
    /// `diffusion.exact`: the exact solution `u*(x)`, for errors and `"exact"` data.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact: Option<String>,
}

/// `elasticity.model`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ElasticityModel {
    /// 2D, `ε_zz = 0`.
    #[default]
    PlaneStrain,
    /// 2D, `σ_zz = 0`.
    PlaneStress,
    /// 3D.
    #[serde(rename = "3d")]
    ThreeD,
}

/// `[elasticity]`: small-strain linear elasticity.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ElasticitySection {
    /// `elasticity.model` (2D: plane strain or plane stress; 3D: `"3d"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ElasticityModel>,
    /// `elasticity.young`: Young's modulus `E > 0`.
    pub young: f64,
    /// `elasticity.poisson`: Poisson's ratio `ν ∈ (−1, 0.5)`.
    pub poisson: f64,
    /// `elasticity.body_force`: `b(x)` per component.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_force: Option<ValuesSpec>,
    /// `elasticity.exact`: the exact displacement `u*(x)` per component.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact: Option<Vec<String>>,
    /// `elasticity.concentration_region`: the region whose largest principal stress, over
    /// `elasticity.nominal_stress`, is `stress_concentration`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concentration_region: Option<String>,
    /// `elasticity.nominal_stress`: the reference stress of `stress_concentration`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nominal_stress: Option<f64>,
    /// `[elasticity.sif]`: the mode-I stress-intensity factor of one crack tip (2D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sif: Option<SifSection>,
}

/// `[elasticity.sif]`: `K_I` of a crack tip by the θ method (`docs/theory.md` §7).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct SifSection {
    /// `elasticity.sif.tip = [x, y]`: the crack tip.
    pub tip: Vec<f64>,
    /// `elasticity.sif.direction = [dx, dy]`: the crack direction at the tip, pointing ahead.
    pub direction: Vec<f64>,
    /// `elasticity.sif.radii = [r_in, r_out]`: `θ = e` inside `r_in`, zero beyond `r_out`.
    pub radii: Vec<f64>,
    /// `elasticity.sif.reference`: the normaliser of `sif_normalized`, e.g. `σ √(π a)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
}

/// `boundary_conditions[k].type`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ConditionKind {
    /// Diffusion: prescribed `u`.
    Dirichlet,
    /// Diffusion: prescribed flux `g = k ∂u/∂n`.
    Neumann,
    /// Elasticity: prescribed displacement components (`"free"` leaves one unprescribed).
    Displacement,
    /// Elasticity: prescribed traction `t = σ n`.
    Traction,
    /// Elasticity: the traction `t = σ n` of a prescribed stress tensor, in Voigt order (2D
    /// `[xx, yy, xy]`, 3D `[xx, yy, zz, yz, xz, xy]`): a remote stress, exact at corners.
    Stress,
    /// A prescribed velocity per component (problem `"dynamics"`; a clamp is zero).
    Velocity,
}

/// One `[[boundary_conditions]]` entry: the boundary samples inside `region` take this
/// condition, unless an earlier entry already took them.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ConditionSpec {
    /// A name of `[regions]`, or `"all"`.
    pub region: String,
    /// What is prescribed.
    #[serde(rename = "type")]
    pub kind: ConditionKind,
    /// The prescribed value(s).
    pub value: ValuesSpec,
}

/// `solver.method`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SolverName {
    /// Sparse Cholesky, LU if Cholesky fails.
    #[default]
    Auto,
    /// Sparse Cholesky.
    Cholesky,
    /// Sparse LU.
    Lu,
    /// Conjugate gradients with a Jacobi preconditioner.
    Cg,
}

/// `solver.dirichlet`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DirichletName {
    /// Eliminate the nodal value (fitted clouds: the sample sits on its node).
    Strong,
    /// Nitsche's method on the extrapolated boundary values.
    Nitsche,
}

fn default_solver_tolerance() -> f64 {
    1e-10
}

fn default_max_iterations() -> i64 {
    20_000
}

fn default_penalty() -> f64 {
    20.0
}

/// `[solver]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct SolverSection {
    /// `solver.method`.
    #[serde(default)]
    pub method: SolverName,
    /// `solver.tolerance`: relative residual target of `"cg"`.
    #[serde(default = "default_solver_tolerance")]
    pub tolerance: f64,
    /// `solver.max_iterations` of `"cg"`.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: i64,
    /// `solver.dirichlet` (default: strong on fitted clouds, Nitsche on embedded ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dirichlet: Option<DirichletName>,
    /// `solver.nitsche_penalty`: `β` of the Nitsche term `β k / h`.
    #[serde(default = "default_penalty")]
    pub nitsche_penalty: f64,
}

impl Default for SolverSection {
    fn default() -> Self {
        Self {
            method: SolverName::default(),
            tolerance: default_solver_tolerance(),
            max_iterations: default_max_iterations(),
            dirichlet: None,
            nitsche_penalty: default_penalty(),
        }
    }
}
