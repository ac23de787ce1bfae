//! The sections of problem `"dynamics"`: `[dynamics]` (material, time integration, output
//! rate), `[dynamics.initial_velocity]` and `[[probes]]`. Conditions are
//! `[[boundary_conditions]]` of type `velocity` (a clamp is a zero velocity) or `traction`.

use serde::{Deserialize, Serialize};

use super::schema_solve::ValueSpec;

/// `[dynamics]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct DynamicsSection {
    /// `"total_lagrangian"` (default) or `"updated_lagrangian"`.
    #[serde(default)]
    pub formulation: FormulationName,
    /// The constitutive law.
    #[serde(default)]
    pub material: MaterialName,
    /// Young's modulus `E` (optional when every `[[bodies]]` entry gives its own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub young: Option<f64>,
    /// Poisson's ratio `ν` (as `young`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// Reference density `ρ₀` (as `young`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// J2 plasticity (with `material = "hencky"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plasticity: Option<PlasticitySpec>,
    /// Simulated time.
    pub end_time: f64,
    /// CFL number of `Δt = cfl · h / (c + max |v|)`.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// A fixed time step instead of the CFL condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// Uniform pressure `P_u` of the updated-Lagrangian stabilisation.
    #[serde(default)]
    pub uniform_pressure: f64,
    /// Monaghan–Gray artificial stress (updated Lagrangian).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_stress: Option<ArtificialStressSpec>,
    /// Monaghan–Gingold artificial viscosity `(α, β)`.
    pub artificial_viscosity: Option<ArtificialViscositySpec>,
    /// Neighbour-list skin over the support (updated Lagrangian).
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// Green strain of the stencils beyond which the reference moves (updated reference).
    #[serde(default = "default_update_strain")]
    pub update_strain: f64,
    /// Hourglass coefficient `c_hg` (modulus `c_hg μ`); the formulation's default when absent.
    #[serde(default)]
    pub hourglass: Option<f64>,
    /// Mass-proportional damping `ζ` (1/time).
    #[serde(default)]
    pub damping: f64,
    /// Stop when kinetic + stored energy exceeds this factor times the energy scale.
    #[serde(default = "default_energy_limit")]
    pub energy_limit: f64,
    /// Body acceleration (gravity), one number per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Vec<f64>>,
    /// A box no particle may leave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsSpec>,
    /// Frames written over the run, besides the initial one.
    #[serde(default = "default_frames")]
    pub frames: i64,
    /// Checkpoints between frames: a step count (an integer) or a wall-clock interval (a
    /// string such as `"10 min"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<toml::Value>,
    /// Initial velocity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity: Option<InitialVelocitySpec>,
    /// Contact between bodies (the connected parts of the reference cloud).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactSpec>,
}

/// One `[[walls]]` entry: a rigid plane of problem `"dynamics"`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct WallSpec {
    /// A point of the plane.
    pub point: Vec<f64>,
    /// Its normal, toward the particles.
    pub normal: Vec<f64>,
    /// The Coulomb friction coefficient `μ_f` (0, the default: frictionless).
    #[serde(default)]
    pub friction: f64,
}

/// `dynamics.artificial_stress`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ArtificialStressSpec {
    /// `ε`.
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
    /// `n`.
    #[serde(default = "default_exponent")]
    pub exponent: f64,
}

/// `dynamics.artificial_viscosity`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ArtificialViscositySpec {
    /// `α`.
    #[serde(default = "one")]
    pub alpha: f64,
    /// `β`.
    #[serde(default = "two")]
    pub beta: f64,
}

fn two() -> f64 {
    2.0
}

fn default_epsilon() -> f64 {
    0.3
}

fn default_exponent() -> f64 {
    4.0
}

/// `dynamics.contact`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ContactSpec {
    /// Contact distance over the finest spacing `h`.
    #[serde(default = "one")]
    pub distance: f64,
    /// Pair stiffness over `E h^{d−2}`.
    #[serde(default = "one")]
    pub stiffness: f64,
}

fn one() -> f64 {
    1.0
}

fn default_cfl() -> f64 {
    0.4
}

fn default_skin() -> f64 {
    0.2
}

fn default_update_strain() -> f64 {
    0.4
}

fn default_energy_limit() -> f64 {
    100.0
}

fn default_frames() -> i64 {
    50
}

/// `dynamics.formulation`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FormulationName {
    /// Operators of the reference configuration, built once.
    #[default]
    TotalLagrangian,
    /// Operators of the current configuration.
    UpdatedLagrangian,
    /// Operators of a reference configuration moved to the current one when stretched.
    UpdatedReference,
}

/// `dynamics.material`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MaterialName {
    /// Small-strain linear elasticity.
    LinearElastic,
    /// Saint Venant–Kirchhoff.
    SaintVenantKirchhoff,
    /// Compressible neo-Hookean.
    #[default]
    NeoHookean,
    /// Hencky (logarithmic strain), the elastic law of `plasticity`.
    Hencky,
}

/// `dynamics.plasticity` (or a body's): von Mises yield with isotropic hardening,
/// `σ_y = σ_y0 + H ε̄ᵖ (+ (σ_∞ − σ_y0)(1 − e^{−δ ε̄ᵖ}))`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct PlasticitySpec {
    /// `σ_y0 > 0`.
    pub yield_stress: f64,
    /// `H ≥ 0` (default 0, perfect plasticity).
    #[serde(default)]
    pub hardening_modulus: f64,
    /// `σ_∞ ≥ σ_y0` of the saturation term (with `saturation_exponent`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub saturation_stress: Option<f64>,
    /// `δ > 0` of the saturation term (with `saturation_stress`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub saturation_exponent: Option<f64>,
}

/// `dynamics.bounds`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct BoundsSpec {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// `[dynamics.initial_velocity]`: either `value` (one expression of `x, y, z` per axis) or a
/// named `mode` with its parameters.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct InitialVelocitySpec {
    /// One number or expression per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<Vec<ValueSpec>>,
    /// `"cantilever_bending"`: the first bending mode of a beam along x clamped at `root`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<ModeName>,
    /// x of the clamped end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root: Option<f64>,
    /// Free length of the beam.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Transverse velocity of the tip.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_velocity: Option<f64>,
    /// Transverse tip velocity over `c₀ = √(K/ρ₀)` (Gray et al. 2001's `V_f`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_fraction: Option<f64>,
}

/// Named initial velocity fields.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ModeName {
    /// `v_y = A f(x − root)/f(L)`, `f(s) = cos ks − cosh ks − Q (sin ks − sinh ks)`,
    /// `kL = 1.875`, `Q = (cos kL + cosh kL)/(sin kL + sinh kL)`.
    CantileverBending,
}

/// `[[probes]]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, expecting = "a table")]
pub struct ProbeSpec {
    /// Name (metrics `probe_<name>_*`).
    pub name: String,
    /// Reference position; the nearest particle is followed.
    pub position: Vec<f64>,
    /// What the metrics read (default `"displacement"`).
    #[serde(default)]
    pub quantity: ProbeQuantity,
    /// The component of the metrics: `"x"`, `"y"`, `"z"` (displacement, velocity), `"xx"`,
    /// `"yy"`, `"zz"`, `"xy"` (and in 3D `"yz"`, `"xz"`) for the stress; none for the von Mises
    /// stress and the Jacobian.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub component: Option<String>,
}

/// What a probe's metrics read.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ProbeQuantity {
    /// `u = x − X`.
    #[default]
    Displacement,
    /// `v`.
    Velocity,
    /// The Cauchy stress.
    Stress,
    /// The von Mises stress.
    VonMises,
    /// `J = det F`.
    Jacobian,
}
