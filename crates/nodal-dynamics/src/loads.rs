//! [`Loads`]: what acts on a body besides its internal forces.

use nodal_core::Point;

/// A velocity prescribed on some components of some nodes (a clamp prescribes zero on all).
#[derive(Clone, Debug, PartialEq)]
pub struct PrescribedVelocity<const D: usize> {
    /// The nodes.
    pub nodes: Vec<usize>,
    /// The velocity per component; `None` leaves the component free.
    pub velocity: [Option<f64>; D],
}

/// External actions: a uniform acceleration (gravity), dead nodal forces (a traction `t` on a
/// boundary region becomes `t s_k` at the nodes `k` that carry the boundary measure `s_k`), and
/// prescribed velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Loads<const D: usize> {
    /// Body acceleration `g` (force per unit mass).
    pub gravity: Point<D>,
    /// Constant external forces `(node, f)`.
    pub nodal_forces: Vec<(usize, Point<D>)>,
    /// Prescribed velocities; the first one that fixes a component of a node wins.
    pub prescribed: Vec<PrescribedVelocity<D>>,
}

impl<const D: usize> Default for Loads<D> {
    fn default() -> Self {
        Self {
            gravity: Point::<D>::zeros(),
            nodal_forces: Vec::new(),
            prescribed: Vec::new(),
        }
    }
}

/// Per node and component, the prescribed velocity if any.
pub(crate) fn prescribed_table<const D: usize>(
    loads: &Loads<D>,
    nodes: usize,
) -> Vec<[Option<f64>; D]> {
    let mut table = vec![[None; D]; nodes];
    for condition in &loads.prescribed {
        for &node in &condition.nodes {
            for (slot, value) in table[node].iter_mut().zip(condition.velocity) {
                if slot.is_none() {
                    *slot = value;
                }
            }
        }
    }
    table
}

/// The constant external force per node: `m_i g` plus the nodal forces.
pub(crate) fn external_forces<const D: usize>(loads: &Loads<D>, masses: &[f64]) -> Vec<Point<D>> {
    let mut forces: Vec<Point<D>> = masses.iter().map(|m| loads.gravity * *m).collect();
    for (node, force) in &loads.nodal_forces {
        forces[*node] += force;
    }
    forces
}
