//! Validated keys of the static problems: expressions compiled, conditions checked against the
//! regions and the problem, solver options in range. Every error names its key.

use nodal_core::expression::Expression;

use super::schema::{
    CaseFile, ConditionKind, ConditionSpec, DirichletName, ElasticityModel, Problem, SolverName,
    ValueSpec, ValuesSpec,
};
use super::settings_crack::{sif_settings, SifSettings};
use crate::error::InputError;

/// A prescribed value after validation.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// An expression of `x, y, z`.
    Expr(Expression),
    /// Taken from the exact solution.
    Exact,
    /// Not prescribed (a displacement component left free).
    Free,
}

impl Value {
    /// The expression, if this is one.
    pub fn expression(&self) -> Option<&Expression> {
        match self {
            Value::Expr(e) => Some(e),
            _ => None,
        }
    }
}

/// One validated `[[boundary_conditions]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// The region name, `None` for `"all"`.
    pub region: Option<String>,
    /// What is prescribed.
    pub kind: ConditionKind,
    /// One value (diffusion) or one per component (elasticity).
    pub values: Vec<Value>,
}

/// Validated `[diffusion]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionSettings {
    /// `k`.
    pub conductivity: f64,
    /// `s(x)`.
    pub source: Expression,
    /// `u*(x)`.
    pub exact: Option<Expression>,
}

/// Validated `[elasticity]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ElasticitySettings {
    /// Plane strain, plane stress or 3D.
    pub model: ElasticityModel,
    /// `E`.
    pub young: f64,
    /// `ν`.
    pub poisson: f64,
    /// `b(x)` per component.
    pub body_force: Vec<Expression>,
    /// `u*(x)` per component.
    pub exact: Option<Vec<Expression>>,
    /// Region and nominal stress of `stress_concentration`.
    pub concentration: Option<(String, f64)>,
    /// `[elasticity.sif]`.
    pub sif: Option<SifSettings>,
}

/// Validated `[solver]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverSettings {
    /// `solver.method`.
    pub method: SolverName,
    /// `solver.tolerance`.
    pub tolerance: f64,
    /// `solver.max_iterations`.
    pub max_iterations: usize,
    /// `solver.dirichlet`, `None` for the default of the cloud.
    pub dirichlet: Option<DirichletName>,
    /// `solver.nitsche_penalty`.
    pub penalty: f64,
}

/// Validated keys that every static problem has.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSettings {
    /// `[[boundary_conditions]]`, in priority order.
    pub conditions: Vec<Condition>,
    /// `[solver]`.
    pub solver: SolverSettings,
}

fn expression(key: &str, text: &str) -> Result<Expression, InputError> {
    Expression::parse(text).map_err(|e| InputError::key(key, format!("{text:?}: {e}")))
}

fn value(key: &str, spec: &ValueSpec, allow_free: bool) -> Result<Value, InputError> {
    let text = spec.text();
    match text.as_str() {
        "exact" => Ok(Value::Exact),
        "free" if allow_free => Ok(Value::Free),
        "free" => Err(InputError::key(
            key,
            "\"free\" is only meaningful for a displacement component",
        )),
        _ => Ok(Value::Expr(expression(key, &text)?)),
    }
}

/// The `components` values of `key`: one value repeated, or one per component.
pub(crate) fn per_component(
    key: &str,
    values: &ValuesSpec,
    components: usize,
) -> Result<Vec<ValueSpec>, InputError> {
    match values {
        ValuesSpec::One(v) => Ok(vec![v.clone(); components]),
        ValuesSpec::PerComponent(v) if v.len() == components => Ok(v.clone()),
        ValuesSpec::PerComponent(v) => Err(InputError::key(
            key,
            format!("has {} entries, expected {components}", v.len()),
        )),
    }
}

/// The region of condition `key`: `None` for `"all"`, else a name of `[regions]` or of a body
/// (`[[bodies]]`).
pub(crate) fn condition_region(
    case: &CaseFile,
    key: &str,
    name: &str,
) -> Result<Option<String>, InputError> {
    match name {
        "all" => Ok(None),
        name if case.regions.contains_key(name) || case.bodies.iter().any(|b| b.name == name) => {
            Ok(Some(name.to_string()))
        }
        name => {
            let bodies = case.bodies.iter().map(|b| b.name.as_str());
            let known: Vec<&str> = case
                .regions
                .keys()
                .map(String::as_str)
                .chain(bodies)
                .collect();
            Err(InputError::key(
                &format!("{key}.region"),
                format!("{name:?} is not a region; use \"all\" or one of {known:?}"),
            ))
        }
    }
}

/// `v` if positive and finite, else an error naming `key`.
pub(crate) fn positive(key: &str, v: f64) -> Result<f64, InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(InputError::key(
            key,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

/// `[diffusion]`, required by problem `"diffusion"`.
pub fn diffusion_settings(case: &CaseFile) -> Result<DiffusionSettings, InputError> {
    let section = case
        .diffusion
        .as_ref()
        .ok_or_else(|| InputError::key("diffusion", "is required by problem \"diffusion\""))?;
    Ok(DiffusionSettings {
        conductivity: positive("diffusion.conductivity", section.conductivity)?,
        source: expression("diffusion.source", &section.source.text())?,
        exact: section
            .exact
            .as_deref()
            .map(|e| expression("diffusion.exact", e))
            .transpose()?,
    })
}

/// `[elasticity]`, required by problem `"elasticity"`.
pub fn elasticity_settings(
    case: &CaseFile,
    dimension: usize,
) -> Result<ElasticitySettings, InputError> {
    let section = case
        .elasticity
        .as_ref()
        .ok_or_else(|| InputError::key("elasticity", "is required by problem \"elasticity\""))?;
    elasticity_section(section, dimension, case)
}

impl StaticSettings {
    /// Validates the conditions and solver keys of static problem `problem` (dimension
    /// `dimension`); `has_exact` tells whether the problem section gives an exact solution.
    pub fn from_case(
        case: &CaseFile,
        problem: Problem,
        dimension: usize,
        has_exact: bool,
    ) -> Result<Self, InputError> {
        let conditions = case
            .boundary_conditions
            .iter()
            .enumerate()
            .map(|(k, c)| condition(case, problem, dimension, has_exact, k, c))
            .collect::<Result<_, _>>()?;
        let s = &case.solver;
        let solver = SolverSettings {
            method: s.method,
            tolerance: positive("solver.tolerance", s.tolerance)?,
            max_iterations: match s.max_iterations {
                n @ 1..=100_000_000 => n as usize,
                n => {
                    return Err(InputError::key(
                        "solver.max_iterations",
                        format!("must be between 1 and 1e8, got {n}"),
                    ))
                }
            },
            dirichlet: s.dirichlet,
            penalty: positive("solver.nitsche_penalty", s.nitsche_penalty)?,
        };
        Ok(Self { conditions, solver })
    }
}

/// Entry `k` of `[[boundary_conditions]]` of static problem `problem`.
fn condition(
    case: &CaseFile,
    problem: Problem,
    dimension: usize,
    has_exact: bool,
    k: usize,
    c: &ConditionSpec,
) -> Result<Condition, InputError> {
    let key = format!("boundary_conditions[{k}]");
    let region = condition_region(case, &key, &c.region)?;
    let allowed: &[ConditionKind] = match problem {
        Problem::Diffusion => &[ConditionKind::Dirichlet, ConditionKind::Neumann],
        _ => &[
            ConditionKind::Displacement,
            ConditionKind::Traction,
            ConditionKind::Stress,
        ],
    };
    if !allowed.contains(&c.kind) {
        return Err(InputError::key(
            &format!("{key}.type"),
            format!(
                "{:?} does not apply to problem {:?}; use one of {allowed:?}",
                c.kind,
                problem.name()
            ),
        ));
    }
    let components = match (problem, c.kind) {
        (Problem::Diffusion, _) => 1,
        (_, ConditionKind::Stress) => dimension * (dimension + 1) / 2,
        _ => dimension,
    };
    let value_key = format!("{key}.value");
    let specs = per_component(&value_key, &c.value, components)?;
    let allow_free = c.kind == ConditionKind::Displacement;
    let values = specs
        .iter()
        .map(|v| value(&value_key, v, allow_free))
        .collect::<Result<Vec<_>, _>>()?;
    if c.kind == ConditionKind::Stress && values.contains(&Value::Exact) {
        return Err(InputError::key(
            &value_key,
            "a \"stress\" condition takes the stress components; for the exact solution's traction use type = \"traction\", value = \"exact\"",
        ));
    }
    if values.contains(&Value::Exact) && !has_exact {
        return Err(InputError::key(
            &value_key,
            format!(
                "\"exact\" needs {}.exact, the exact solution",
                problem.name()
            ),
        ));
    }
    Ok(Condition {
        region,
        kind: c.kind,
        values,
    })
}

fn elasticity_section(
    s: &super::schema::ElasticitySection,
    dimension: usize,
    case: &CaseFile,
) -> Result<ElasticitySettings, InputError> {
    let model = match (dimension, s.model) {
        (3, None | Some(ElasticityModel::ThreeD)) => ElasticityModel::ThreeD,
        (_, None) => ElasticityModel::PlaneStrain,
        (2, Some(m @ (ElasticityModel::PlaneStrain | ElasticityModel::PlaneStress))) => m,
        (d, Some(m)) => {
            return Err(InputError::key(
                "elasticity.model",
                format!("{m:?} does not apply in {d}D (2D: \"plane_strain\" or \"plane_stress\"; 3D: \"3d\")"),
            ))
        }
    };
    let young = positive("elasticity.young", s.young)?;
    if !(s.poisson.is_finite() && s.poisson > -1.0 && s.poisson < 0.5) {
        return Err(InputError::key(
            "elasticity.poisson",
            format!("must be in (-1, 0.5), got {}", s.poisson),
        ));
    }
    let body_force = match &s.body_force {
        None => vec![Expression::parse("0").expect("constant"); dimension],
        Some(values) => per_component("elasticity.body_force", values, dimension)?
            .iter()
            .map(|v| expression("elasticity.body_force", &v.text()))
            .collect::<Result<_, _>>()?,
    };
    let exact = match &s.exact {
        None => None,
        Some(v) if v.len() == dimension => Some(
            v.iter()
                .map(|e| expression("elasticity.exact", e))
                .collect::<Result<_, _>>()?,
        ),
        Some(v) => {
            return Err(InputError::key(
                "elasticity.exact",
                format!("has {} entries, expected {dimension}", v.len()),
            ))
        }
    };
    let concentration = match (&s.concentration_region, s.nominal_stress) {
        (None, None) => None,
        (Some(region), Some(stress)) => {
            if !case.regions.contains_key(region) {
                return Err(InputError::key(
                    "elasticity.concentration_region",
                    format!("{region:?} is not a region"),
                ));
            }
            Some((
                region.clone(),
                positive("elasticity.nominal_stress", stress)?,
            ))
        }
        _ => {
            return Err(InputError::key(
                "elasticity.concentration_region",
                "and elasticity.nominal_stress go together (stress_concentration = max σ₁ over the region / nominal stress)",
            ))
        }
    };
    Ok(ElasticitySettings {
        model,
        young,
        poisson: s.poisson,
        body_force,
        exact,
        concentration,
        sif: s
            .sif
            .as_ref()
            .map(|sif| sif_settings(sif, dimension))
            .transpose()?,
    })
}
