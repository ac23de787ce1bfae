//! The case's validated dynamics settings as a [`Problem`]: node sets from the region flags,
//! conditions, probes and numerics as library types.

use std::path::Path;

use nodal_core::Point;
use nodal_dynamics::{
    Action, Condition, ContactScale, NodeSet, Numerics, Part, ProbeSpec, Problem, Quantity,
    Schedule, SetupError, Tensor, Wall,
};
use nodal_elliptic::voigt_pairs;

use super::CHECKPOINT;
use crate::case::schema::{ConditionKind, ProbeQuantity};
use crate::case::settings_dynamics::DynamicsSettings;
use crate::error::InputError;

fn point<const D: usize>(v: &[f64]) -> Point<D> {
    Point::<D>::from_iterator(v.iter().copied())
}

/// A symmetric tensor from Voigt components ([`voigt_pairs`] order).
fn voigt_tensor<const D: usize>(v: &[f64]) -> Tensor<D> {
    let mut t = Tensor::<D>::zeros();
    for (&(a, b), value) in voigt_pairs(D).iter().zip(v) {
        t[(a, b)] = *value;
        t[(b, a)] = *value;
    }
    t
}

/// The problem of `dynamics` on a cloud of `n` nodes with region `flags` (a body's particles
/// are the region of its name).
pub fn problem<const D: usize>(
    dynamics: &DynamicsSettings,
    flags: &[(String, Vec<u8>)],
    n: usize,
) -> Problem<D> {
    let nodes = |region: &Option<String>| match region {
        None => NodeSet::all(n),
        Some(name) => flags.iter().find(|(f, _)| f == name).map_or_else(
            || NodeSet {
                name: Some(name.clone()),
                nodes: Vec::new(),
            },
            |(_, f)| NodeSet::flagged(name, f),
        ),
    };
    let conditions = dynamics
        .conditions
        .iter()
        .map(|c| {
            let action = match c.kind {
                ConditionKind::Velocity => {
                    let mut velocity: [_; D] = std::array::from_fn(|_| None);
                    for (slot, v) in velocity.iter_mut().zip(&c.values) {
                        slot.clone_from(v);
                    }
                    Action::Velocity(velocity)
                }
                kind => {
                    // Tractions and stresses are constants (checked by the settings).
                    let values: Vec<f64> = c
                        .values
                        .iter()
                        .map(|v| v.as_ref().map_or(0.0, |f| f.at(0.0)))
                        .collect();
                    if kind == ConditionKind::Stress {
                        Action::Stress(voigt_tensor::<D>(&values))
                    } else {
                        Action::Traction(point::<D>(&values))
                    }
                }
            };
            Condition {
                nodes: nodes(&c.region),
                action,
            }
        })
        .collect();
    let probes = dynamics
        .probes
        .iter()
        .map(|p| ProbeSpec {
            name: p.name.clone(),
            position: point(&p.position),
            quantity: match p.quantity {
                ProbeQuantity::Displacement => Quantity::Displacement,
                ProbeQuantity::Velocity => Quantity::Velocity,
                ProbeQuantity::Stress => Quantity::Stress,
                ProbeQuantity::VonMises => Quantity::VonMises,
                ProbeQuantity::Jacobian => Quantity::Jacobian,
            },
            component: p.component,
        })
        .collect();
    let parts: Vec<Part> = dynamics
        .bodies
        .iter()
        .map(|b| Part {
            nodes: nodes(&Some(b.name.clone())),
            material: b.material,
            initial_velocity: b.initial_velocity.clone(),
        })
        .collect();
    Problem {
        material: dynamics.material,
        parts,
        formulation: dynamics.formulation,
        hourglass: dynamics.hourglass,
        gravity: point(&dynamics.gravity),
        conditions,
        initial_velocity: dynamics.initial_velocity.clone(),
        contact: dynamics.contact.map(|(distance, stiffness)| ContactScale {
            distance,
            stiffness,
        }),
        walls: dynamics
            .walls
            .iter()
            .map(|(p, n, friction)| {
                Wall::new(point(p), point(n))
                    .expect("checked by the settings")
                    .with_friction(*friction)
            })
            .collect(),
        artificial_viscosity: dynamics.artificial_viscosity,
        probes,
        numerics: Numerics {
            cfl: dynamics.cfl,
            time_step: dynamics.time_step,
            damping: dynamics.damping,
            energy_limit: dynamics.energy_limit,
            bounds: dynamics.bounds.as_ref().map(|(a, b)| (point(a), point(b))),
        },
        schedule: Schedule {
            end_time: dynamics.end_time,
            frames: dynamics.frames,
        },
    }
}

/// A set-up error as bad input naming the case key (or the checkpoint in `directory`).
pub fn setup_error(e: SetupError, spacing: f64, directory: &Path) -> InputError {
    match e {
        SetupError::EmptyCondition {
            index,
            region,
            on_boundary,
        } => InputError::key(
            &format!("boundary_conditions[{index}].region"),
            format!(
                "{} holds no particle{} at spacing {spacing}",
                region.map_or("the whole body".to_string(), |r| format!("region \"{r}\"")),
                if on_boundary { " on the boundary" } else { "" }
            ),
        ),
        SetupError::Mismatch(message) => InputError::file(&directory.join(CHECKPOINT), message),
        SetupError::PastTheEnd { time, end_time } => InputError::key(
            "dynamics.end_time",
            format!(
                "is {end_time}, but {} is at t = {time}: a restart goes on to a later end time",
                directory.join(CHECKPOINT).display()
            ),
        ),
        SetupError::ProbeOutside {
            index,
            distance,
            spacing,
        } => InputError::key(
            &format!("probes[{index}].position"),
            format!(
                "is {distance:.3e} from the nearest particle, more than the spacing {spacing}: a \
                 probe reads the particle nearest to it, so it must lie on the body (within one \
                 spacing of a particle)"
            ),
        ),
        other => InputError::new(other),
    }
}
