//! Validated keys of problem `"dynamics"`: material, time integration, initial velocity,
//! conditions and probes. Every error names its key.

use nodal_core::expression::Expression;
use nodal_core::operator::GradientKind;
use nodal_dynamics::probe::stress_components;
use nodal_dynamics::{
    FormulationChoice, InitialVelocity, Material, TimeFunction, ViscosityCoefficients,
};

use super::schema::{
    CaseFile, ConditionKind, DynamicsSection, FormulationName, ProbeQuantity, ProbeSpec, ValueSpec,
};
use super::settings_bodies::{self, initial_velocity, BodySettings};
use super::settings_solve::{condition_region, per_component, positive};
use crate::error::InputError;

/// One `[[boundary_conditions]]` entry of a dynamics case.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicCondition {
    /// The region, `None` for `"all"`.
    pub region: Option<String>,
    /// `velocity`, `traction` or `stress`.
    pub kind: ConditionKind,
    /// Per component (a stress in Voigt order); `None` is `"free"`. Velocities may be
    /// expressions of `t`; tractions and stresses are constants.
    pub values: Vec<Option<TimeFunction>>,
}

/// One validated `[[probes]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeSettings {
    /// `name`.
    pub name: String,
    /// `position`.
    pub position: Vec<f64>,
    /// `quantity`.
    pub quantity: ProbeQuantity,
    /// `component` as an axis index.
    pub component: usize,
}

/// `dynamics.checkpoint_every`: how often a checkpoint is written between the frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CheckpointEvery {
    /// Every this many steps.
    Steps(u64),
    /// Every this many seconds of wall-clock time.
    Seconds(f64),
}

impl CheckpointEvery {
    const KEY: &'static str = "dynamics.checkpoint_every";

    /// A positive integer (steps) or a string `"<number> s|min|h"` (wall-clock time).
    fn from_value(value: &toml::Value) -> Result<Self, InputError> {
        let refuse = |got: String| {
            InputError::key(
                Self::KEY,
                format!(
                    "must be a number of steps (a positive integer such as 1000) or a wall-clock \
                     interval (a string such as \"30 s\", \"10 min\" or \"2 h\"), got {got}"
                ),
            )
        };
        match value {
            toml::Value::Integer(n) if *n >= 1 => Ok(Self::Steps(*n as u64)),
            toml::Value::String(text) => {
                let (number, unit) = text
                    .trim()
                    .split_once(char::is_whitespace)
                    .ok_or_else(|| refuse(format!("{text:?}")))?;
                let scale = match unit.trim() {
                    "s" => 1.0,
                    "min" => 60.0,
                    "h" => 3600.0,
                    _ => return Err(refuse(format!("{text:?}"))),
                };
                match number.parse::<f64>() {
                    Ok(x) if x.is_finite() && x > 0.0 => Ok(Self::Seconds(x * scale)),
                    _ => Err(refuse(format!("{text:?}"))),
                }
            }
            other => Err(refuse(other.to_string())),
        }
    }
}

/// `dynamics.bounds`: the least and the largest coordinate on every axis.
pub type Bounds = (Vec<f64>, Vec<f64>);

/// A wall: a point of the plane, its unit normal and its Coulomb friction coefficient.
pub type Plane = (Vec<f64>, Vec<f64>, f64);

/// Validated keys of problem `"dynamics"`.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsSettings {
    /// The material of `[dynamics]` (the first body's when `[dynamics]` lacks one of its keys
    /// and the bodies make the domain).
    pub material: Material,
    /// `dynamics.end_time`.
    pub end_time: f64,
    /// `dynamics.cfl`.
    pub cfl: f64,
    /// `dynamics.time_step`.
    pub time_step: Option<f64>,
    /// `dynamics.formulation` with `operators.gradient`, `dynamics.skin`,
    /// `dynamics.uniform_pressure` and `dynamics.artificial_stress` (`(ε, n)`).
    pub formulation: FormulationChoice,
    /// `dynamics.artificial_viscosity`: `(α, β)`.
    pub artificial_viscosity: Option<ViscosityCoefficients>,
    /// `dynamics.hourglass`.
    pub hourglass: f64,
    /// `dynamics.damping`.
    pub damping: f64,
    /// `dynamics.energy_limit`.
    pub energy_limit: f64,
    /// `dynamics.gravity`, one entry per axis.
    pub gravity: Vec<f64>,
    /// `dynamics.bounds`.
    pub bounds: Option<Bounds>,
    /// `dynamics.frames`.
    pub frames: usize,
    /// `dynamics.checkpoint_every`.
    pub checkpoint_every: Option<CheckpointEvery>,
    /// `dynamics.contact`: distance over `h`, stiffness over `E h^{d−2}`.
    pub contact: Option<(f64, f64)>,
    /// `[dynamics.initial_velocity]`.
    pub initial_velocity: InitialVelocity,
    /// `[[bodies]]`.
    pub bodies: Vec<BodySettings>,
    /// `[[walls]]`.
    pub walls: Vec<Plane>,
    /// `[[boundary_conditions]]`, in priority order.
    pub conditions: Vec<DynamicCondition>,
    /// `[[probes]]`.
    pub probes: Vec<ProbeSettings>,
}

fn vector(key: &str, v: &[f64], dimension: usize) -> Result<Vec<f64>, InputError> {
    if v.len() != dimension || !v.iter().all(|x| x.is_finite()) {
        return Err(InputError::key(
            key,
            format!("needs {dimension} finite numbers, got {v:?}"),
        ));
    }
    Ok(v.to_vec())
}

impl DynamicsSettings {
    /// Validates the keys of problem `"dynamics"` in `case`.
    pub fn from_case(
        case: &CaseFile,
        dimension: usize,
        gradient: GradientKind,
    ) -> Result<Self, InputError> {
        let s: &DynamicsSection = case
            .dynamics
            .as_ref()
            .ok_or_else(|| InputError::key("dynamics", "is required by problem \"dynamics\""))?;
        let (material, bodies) = settings_bodies::materials(case, s, dimension)?;
        let cfl = positive("dynamics.cfl", s.cfl)?;
        if cfl > 1.0 {
            return Err(InputError::key(
                "dynamics.cfl",
                format!("must be at most 1 (explicit stability), got {cfl}"),
            ));
        }
        let frames = match s.frames {
            n @ 1..=100_000 => n as usize,
            n => {
                return Err(InputError::key(
                    "dynamics.frames",
                    format!("must be between 1 and 100000, got {n}"),
                ))
            }
        };
        let formulation = formulation(s, gradient)?;
        Ok(Self {
            material,
            end_time: positive("dynamics.end_time", s.end_time)?,
            cfl,
            time_step: s
                .time_step
                .map(|dt| positive("dynamics.time_step", dt))
                .transpose()?,
            formulation,
            artificial_viscosity: s
                .artificial_viscosity
                .as_ref()
                .map(|a| {
                    Ok::<_, InputError>(ViscosityCoefficients {
                        alpha: non_negative("dynamics.artificial_viscosity.alpha", a.alpha)?,
                        beta: non_negative("dynamics.artificial_viscosity.beta", a.beta)?,
                    })
                })
                .transpose()?,
            hourglass: match s.hourglass {
                Some(c) => non_negative("dynamics.hourglass", c)?,
                None => formulation.default_hourglass(),
            },
            damping: non_negative("dynamics.damping", s.damping)?,
            energy_limit: energy_limit(s.energy_limit)?,
            gravity: match &s.gravity {
                Some(g) => vector("dynamics.gravity", g, dimension)?,
                None => vec![0.0; dimension],
            },
            bounds: bounds(s, dimension)?,
            frames,
            checkpoint_every: s
                .checkpoint_every
                .as_ref()
                .map(CheckpointEvery::from_value)
                .transpose()?,
            contact: s
                .contact
                .as_ref()
                .map(|c| {
                    Ok::<_, InputError>((
                        positive("dynamics.contact.distance", c.distance)?,
                        positive("dynamics.contact.stiffness", c.stiffness)?,
                    ))
                })
                .transpose()?,
            initial_velocity: match &s.initial_velocity {
                Some(v) => {
                    let key = "dynamics.initial_velocity";
                    if v.wave_fraction.is_some()
                        && bodies.iter().any(|b| b.initial_velocity.is_none())
                    {
                        return Err(InputError::key(
                            &format!("{key}.wave_fraction"),
                            "is relative to one material's wave speed, which bodies of several \
                             materials do not share: give each body its own initial_velocity \
                             (or a tip_velocity here)",
                        ));
                    }
                    initial_velocity(v, key, &material, dimension)?
                }
                None => InitialVelocity::Rest,
            },
            bodies,
            walls: walls(case, dimension)?,
            conditions: conditions(case, dimension)?,
            probes: probes(case, dimension)?,
        })
    }
}

/// `dynamics.energy_limit`, a factor above 1: the run stops when the energy exceeds it times
/// `|E(0)| + |W_ext| + …`, so a factor of 1 or less would stop a run that conserves its energy.
fn energy_limit(v: f64) -> Result<f64, InputError> {
    if v.is_finite() && v > 1.0 {
        Ok(v)
    } else {
        Err(InputError::key(
            "dynamics.energy_limit",
            format!(
                "must be a finite factor above 1 (the run stops when kinetic + stored energy \
                 exceeds it times the initial energy and the external work, so a factor of 1 \
                 or less stops a run that conserves its energy), got {v}"
            ),
        ))
    }
}

/// `v` if zero or positive and finite, else an error naming `key`.
fn non_negative(key: &str, v: f64) -> Result<f64, InputError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(InputError::key(
            key,
            format!("must be zero or positive, got {v}"),
        ))
    }
}

/// `dynamics.formulation` and the keys of the updated Lagrangian, with operators `gradient`.
fn formulation(
    s: &DynamicsSection,
    gradient: GradientKind,
) -> Result<FormulationChoice, InputError> {
    if s.formulation == FormulationName::TotalLagrangian && s.artificial_stress.is_some() {
        return Err(InputError::key(
                "dynamics.artificial_stress",
                "acts in the updated-Lagrangian formulation only (set dynamics.formulation = \"updated_lagrangian\")",
            ));
    }
    if s.formulation == FormulationName::TotalLagrangian && s.uniform_pressure != 0.0 {
        return Err(InputError::key(
                "dynamics.uniform_pressure",
                "acts in the updated-Lagrangian formulation only (set dynamics.formulation = \"updated_lagrangian\")",
            ));
    }
    let formulation = match s.formulation {
        FormulationName::TotalLagrangian => FormulationChoice::TotalLagrangian,
        FormulationName::UpdatedReference => FormulationChoice::UpdatedReference {
            update_strain: positive("dynamics.update_strain", s.update_strain)?,
            uniform_pressure: non_negative("dynamics.uniform_pressure", s.uniform_pressure)?,
        },
        FormulationName::UpdatedLagrangian => FormulationChoice::UpdatedLagrangian {
            gradient,
            uniform_pressure: non_negative("dynamics.uniform_pressure", s.uniform_pressure)?,
            skin: positive("dynamics.skin", s.skin)?,
            artificial_stress: s
                .artificial_stress
                .as_ref()
                .map(|a| {
                    Ok::<_, InputError>((
                        positive("dynamics.artificial_stress.epsilon", a.epsilon)?,
                        positive("dynamics.artificial_stress.exponent", a.exponent)?,
                    ))
                })
                .transpose()?,
        },
    };
    formulation
        .check()
        .map_err(|e| InputError::key("operators.gradient", e))?;
    Ok(formulation)
}

/// `dynamics.bounds`: the box outside which the run stops.
fn bounds(s: &DynamicsSection, dimension: usize) -> Result<Option<Bounds>, InputError> {
    s.bounds
        .as_ref()
        .map(|b| {
            let min = vector("dynamics.bounds.min", &b.min, dimension)?;
            let max = vector("dynamics.bounds.max", &b.max, dimension)?;
            if min.iter().zip(&max).any(|(a, b)| a >= b) {
                return Err(InputError::key(
                    "dynamics.bounds",
                    format!("min {min:?} must be below max {max:?} on every axis"),
                ));
            }
            Ok((min, max))
        })
        .transpose()
}

/// `[[walls]]`: a point and a non-zero normal of `dimension` finite numbers each, and a finite
/// friction coefficient `≥ 0`.
fn walls(case: &CaseFile, dimension: usize) -> Result<Vec<Plane>, InputError> {
    case.walls
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let point = vector(&format!("walls[{k}].point"), &w.point, dimension)?;
            let key = format!("walls[{k}].normal");
            let normal = vector(&key, &w.normal, dimension)?;
            // Scaled by its largest component first, so that neither a huge nor a tiny normal
            // over- or underflows when squared.
            let largest = normal.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
            if largest == 0.0 {
                return Err(InputError::key(&key, "is zero: a wall needs a direction"));
            }
            let normal: Vec<f64> = normal.iter().map(|c| c / largest).collect();
            let length = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
            if !(w.friction.is_finite() && w.friction >= 0.0) {
                return Err(InputError::key(
                    &format!("walls[{k}].friction"),
                    format!(
                        "is {}: a Coulomb friction coefficient is a finite number ≥ 0 (0: frictionless)",
                        w.friction
                    ),
                ));
            }
            let normal = normal.iter().map(|c| c / length).collect();
            Ok((point, normal, w.friction))
        })
        .collect()
}

fn conditions(case: &CaseFile, dimension: usize) -> Result<Vec<DynamicCondition>, InputError> {
    let mut out = Vec::with_capacity(case.boundary_conditions.len());
    for (k, c) in case.boundary_conditions.iter().enumerate() {
        let key = format!("boundary_conditions[{k}]");
        let region = condition_region(case, &key, &c.region)?;
        if !matches!(
            c.kind,
            ConditionKind::Velocity | ConditionKind::Traction | ConditionKind::Stress
        ) {
            return Err(InputError::key(
                &format!("{key}.type"),
                format!(
                    "{:?} does not apply to problem \"dynamics\"; use \"velocity\" (a clamp is value = 0), \"traction\" or \"stress\"",
                    c.kind
                ),
            ));
        }
        let components = if c.kind == ConditionKind::Stress {
            dimension * (dimension + 1) / 2
        } else {
            dimension
        };
        let value_key = format!("{key}.value");
        let specs = per_component(&value_key, &c.value, components)?;
        let velocity = c.kind == ConditionKind::Velocity;
        let values = specs
            .iter()
            .map(|v| match v {
                ValueSpec::Number(x) if x.is_finite() => Ok(Some(TimeFunction::Constant(*x))),
                ValueSpec::Text(t) if velocity && t.trim() == "free" => Ok(None),
                ValueSpec::Text(t) if velocity => velocity_of_time(t, &value_key).map(Some),
                other => Err(InputError::key(
                    &value_key,
                    format!("{:?}: tractions and stresses take numbers", other.text()),
                )),
            })
            .collect::<Result<_, _>>()?;
        out.push(DynamicCondition {
            region,
            kind: c.kind,
            values,
        });
    }
    Ok(out)
}

/// A prescribed velocity component given as text: an expression of `t` only.
fn velocity_of_time(text: &str, key: &str) -> Result<TimeFunction, InputError> {
    let f =
        Expression::parse(text).map_err(|err| InputError::key(key, format!("{text:?}: {err}")))?;
    if let Some(name) = ["x", "y", "z"].into_iter().find(|name| f.uses(name)) {
        return Err(InputError::key(
            key,
            format!("{text:?} uses {name}: a prescribed velocity is a number, \"free\" or an expression of t"),
        ));
    }
    Ok(TimeFunction::OfTime(f))
}

fn probes(case: &CaseFile, dimension: usize) -> Result<Vec<ProbeSettings>, InputError> {
    let mut out: Vec<ProbeSettings> = Vec::with_capacity(case.probes.len());
    for (k, p) in case.probes.iter().enumerate() {
        let key = format!("probes[{k}]");
        let name = p.name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(InputError::key(
                &format!("{key}.name"),
                format!(
                    "{:?} must use only letters, digits and '_' (it names metrics)",
                    p.name
                ),
            ));
        }
        if out.iter().any(|q| q.name == name) {
            return Err(InputError::key(
                &format!("{key}.name"),
                format!("{name:?} is used by another probe"),
            ));
        }
        let component = probe_component(p, dimension, &format!("{key}.component"))?;
        out.push(ProbeSettings {
            name: name.to_string(),
            position: vector(&format!("{key}.position"), &p.position, dimension)?,
            quantity: p.quantity,
            component,
        });
    }
    Ok(out)
}

/// The index of `probe.component` among the components of its quantity: an axis of the
/// displacement or velocity, a stress component in the order of the probe table
/// ([`stress_components`]); none (0) for the scalars.
fn probe_component(probe: &ProbeSpec, dimension: usize, key: &str) -> Result<usize, InputError> {
    let names: Vec<&str> = match probe.quantity {
        ProbeQuantity::Displacement | ProbeQuantity::Velocity => {
            ["x", "y", "z"][..dimension].to_vec()
        }
        ProbeQuantity::Stress => stress_components(dimension).iter().map(|c| c.2).collect(),
        ProbeQuantity::VonMises | ProbeQuantity::Jacobian => {
            return match &probe.component {
                None => Ok(0),
                Some(c) => Err(InputError::key(
                    key,
                    format!(
                        "{c:?} given, but {:?} has one component: leave it out",
                        probe.quantity
                    ),
                )),
            }
        }
    };
    let given = probe.component.as_deref().ok_or_else(|| {
        InputError::key(
            key,
            format!("is required for {:?}: one of {names:?}", probe.quantity),
        )
    })?;
    names
        .iter()
        .position(|n| *n == given.trim())
        .ok_or_else(|| InputError::key(key, format!("{given:?} is not one of {names:?}")))
}
