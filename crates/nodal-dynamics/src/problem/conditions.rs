//! [`Condition`]: what the boundary and the volume of a body are subjected to, on named node
//! sets, and [`loads`]: the [`Loads`] they make on a discretised body.

use nodal_core::discretise::{BoundaryModel, Discretisation};
use nodal_core::Point;

use super::SetupError;
use crate::loads::{Loads, PrescribedVelocity, TimeFunction};
use crate::Tensor;

/// The nodes a condition acts on: a named region of the cloud, or every node.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeSet {
    /// The region's name (`None` for the whole body); reactions are reported per name.
    pub name: Option<String>,
    /// The nodes, in increasing order.
    pub nodes: Vec<usize>,
}

impl NodeSet {
    /// Every node of a body of `n` nodes.
    pub fn all(n: usize) -> Self {
        Self {
            name: None,
            nodes: (0..n).collect(),
        }
    }

    /// The nodes `i` with `flags[i] > 0`, named `name`.
    pub fn flagged(name: &str, flags: &[u8]) -> Self {
        Self {
            name: Some(name.to_string()),
            nodes: (0..flags.len()).filter(|&i| flags[i] > 0).collect(),
        }
    }
}

/// What acts on a node set.
#[derive(Clone, Debug, PartialEq)]
pub enum Action<const D: usize> {
    /// A velocity per component as a function of time; `None` leaves the component free (a
    /// clamp is zero on every component).
    Velocity([Option<TimeFunction>; D]),
    /// A dead traction `t` (force per boundary measure): `t |Γ_k|` at the nodes `k` of the set
    /// that carry a boundary term `Γ_k = s_k n_k`.
    Traction(Point<D>),
    /// A prescribed stress `σ`: `σ Γ_k` at the nodes of the set that carry a boundary term
    /// (exact at corners, where `Γ_k` sums the measures of two sides).
    Stress(Tensor<D>),
}

/// One boundary condition: an [`Action`] on a [`NodeSet`].
#[derive(Clone, Debug, PartialEq)]
pub struct Condition<const D: usize> {
    /// Where.
    pub nodes: NodeSet,
    /// What.
    pub action: Action<D>,
}

/// The loads of `conditions` (in priority order: the first velocity that fixes a component of a
/// node wins) and gravity `g` on a body discretised with boundary terms at its nodes.
///
/// # Errors
/// [`SetupError::EmptyCondition`] when a velocity's node set is empty or a traction's or
/// stress's set holds no node with a boundary term; [`SetupError::BoundaryPoints`] when the
/// discretisation has embedded boundary points instead of terms at nodes.
pub fn loads<const D: usize>(
    disc: &Discretisation<D>,
    conditions: &[Condition<D>],
    gravity: Point<D>,
) -> Result<Loads<D>, SetupError> {
    let BoundaryModel::Nodes(boundary) = &disc.boundary else {
        return Err(SetupError::BoundaryPoints);
    };
    let terms = &boundary.terms;
    let mut loads = Loads {
        gravity,
        ..Loads::default()
    };
    for (index, condition) in conditions.iter().enumerate() {
        let empty = |on_boundary| SetupError::EmptyCondition {
            index,
            region: condition.nodes.name.clone(),
            on_boundary,
        };
        let nodes = &condition.nodes.nodes;
        match &condition.action {
            Action::Velocity(velocity) => {
                if nodes.is_empty() {
                    return Err(empty(false));
                }
                loads.prescribed.push(PrescribedVelocity {
                    nodes: nodes.clone(),
                    velocity: velocity.clone(),
                });
            }
            action => {
                let loaded: Vec<usize> = nodes
                    .iter()
                    .copied()
                    .filter(|&i| terms[i].norm() > 0.0)
                    .collect();
                if loaded.is_empty() {
                    return Err(empty(true));
                }
                for i in loaded {
                    let force = match action {
                        Action::Stress(stress) => stress * terms[i],
                        Action::Traction(traction) => traction * terms[i].norm(),
                        Action::Velocity(_) => unreachable!("matched above"),
                    };
                    loads.nodal_forces.push((i, force));
                }
            }
        }
    }
    Ok(loads)
}

/// The named node sets of the velocity conditions (each name once, first occurrence), whose
/// reactions a run reports.
pub fn reaction_sets<const D: usize>(conditions: &[Condition<D>]) -> Vec<(String, Vec<usize>)> {
    let mut sets: Vec<(String, Vec<usize>)> = Vec::new();
    for condition in conditions {
        if let (Action::Velocity(_), Some(name)) = (&condition.action, &condition.nodes.name) {
            if !sets.iter().any(|(n, _)| n == name) {
                sets.push((name.clone(), condition.nodes.nodes.clone()));
            }
        }
    }
    sets
}
