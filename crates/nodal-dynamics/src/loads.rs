//! [`Loads`]: what acts on a body besides its internal forces.

use nodal_core::expression::Expression;
use nodal_core::Point;

/// A prescribed value as a function of time `t`: a constant, or an expression of `t`.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeFunction {
    /// The same value at every time.
    Constant(f64),
    /// `f(t)`, evaluated at `(x, y, z) = 0` (the caller checks that it uses `t` only).
    OfTime(Expression),
}

impl TimeFunction {
    /// The value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Self::Constant(value) => *value,
            Self::OfTime(f) => f.eval([0.0, 0.0, 0.0, t]),
        }
    }
}

/// A velocity prescribed on some components of some nodes (a clamp prescribes zero on all).
#[derive(Clone, Debug, PartialEq)]
pub struct PrescribedVelocity<const D: usize> {
    /// The nodes.
    pub nodes: Vec<usize>,
    /// The velocity per component as a function of time; `None` leaves the component free.
    pub velocity: [Option<TimeFunction>; D],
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

/// The prescribed velocities of a run: per node and component, which function of time (if any)
/// prescribes it, as an index into the functions.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Prescribed<const D: usize> {
    /// Per node, per component, the index of its function.
    pub table: Vec<[Option<usize>; D]>,
    /// The functions, one per prescribed component of each condition.
    functions: Vec<TimeFunction>,
}

impl<const D: usize> Prescribed<D> {
    /// The table of `loads` on `nodes` nodes.
    pub fn new(loads: &Loads<D>, nodes: usize) -> Self {
        let mut table = vec![[None; D]; nodes];
        let mut functions = Vec::new();
        for condition in &loads.prescribed {
            for (c, value) in condition.velocity.iter().enumerate() {
                let Some(value) = value else { continue };
                functions.push(value.clone());
                for &node in &condition.nodes {
                    table[node][c].get_or_insert(functions.len() - 1);
                }
            }
        }
        Self { table, functions }
    }

    /// Whether component `c` of node `i` is prescribed.
    pub fn is_prescribed(&self, i: usize, c: usize) -> bool {
        self.table[i][c].is_some()
    }

    /// The value of every function at time `t`, in the order of the table's indices.
    pub fn values_at(&self, t: f64) -> Vec<f64> {
        self.functions.iter().map(|f| f.at(t)).collect()
    }

    /// Sets the prescribed components of `v`, node `i`, to `values` (of [`values_at`]).
    ///
    /// [`values_at`]: Self::values_at
    pub fn apply(&self, i: usize, v: &mut Point<D>, values: &[f64]) {
        for (c, index) in self.table[i].iter().enumerate() {
            if let Some(index) = index {
                v[c] = values[*index];
            }
        }
    }
}

/// The constant external force per node: `m_i g` plus the nodal forces.
pub(crate) fn external_forces<const D: usize>(loads: &Loads<D>, masses: &[f64]) -> Vec<Point<D>> {
    let mut forces: Vec<Point<D>> = masses.iter().map(|m| loads.gravity * *m).collect();
    for (node, force) in &loads.nodal_forces {
        forces[*node] += force;
    }
    forces
}
