//! [`DirichletMethod`] and the bookkeeping of strongly imposed values.

use crate::{Discretisation, EllipticError};

/// Largest `|x_b − x_{i(b)}| / h` at which a sample counts as sitting at its node.
pub const ON_NODE_TOLERANCE: f64 = 1e-12;

/// How Dirichlet conditions are imposed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DirichletMethod {
    /// Eliminate the constrained degrees of freedom (`u_i = g`), lifting `f_free −= K_fc u_c`.
    /// Only for samples at their node (`|x_b − x_{i(b)}| ≤ 1e-12 h`), i.e. fitted clouds.
    /// Several samples fixing the same dof must agree to `1e-12` (relative), otherwise
    /// [`EllipticError::ConflictingDirichlet`].
    Strong,
    /// Symmetric Nitsche on the extrapolated values `u_b = u_i + ∇_i u·(x_b − x_i)`
    /// (`docs/theory.md` §4), penalty `β` (`penalty`) times `k/h` (diffusion) or `E/h`
    /// (elasticity). `β ≈ 20` works; too small a `β` makes `K` indefinite.
    Nitsche {
        /// The dimensionless penalty `β > 0`.
        penalty: f64,
    },
}

impl DirichletMethod {
    /// Checks `β > 0`.
    pub(crate) fn check(self) -> Result<(), EllipticError> {
        match self {
            Self::Nitsche { penalty } if !(penalty.is_finite() && penalty > 0.0) => {
                Err(EllipticError::InvalidParameter {
                    what: "Nitsche penalty β",
                    expected: "positive and finite",
                    value: penalty,
                })
            }
            _ => Ok(()),
        }
    }
}

/// Strongly imposed values, one slot per dof, first writer recorded.
pub(crate) struct Constraints {
    dofs_per_node: usize,
    slots: Vec<Option<(f64, usize)>>,
}

impl Constraints {
    pub fn new(node_count: usize, dofs_per_node: usize) -> Self {
        Self {
            dofs_per_node,
            slots: vec![None; node_count * dofs_per_node],
        }
    }

    /// Fixes component `c` of the node of sample `b` to `value`, after checking that the sample
    /// sits at its node and agrees with earlier samples.
    pub fn fix<const D: usize>(
        &mut self,
        disc: &Discretisation<'_, D>,
        b: usize,
        c: usize,
        value: f64,
    ) -> Result<(), EllipticError> {
        let node = disc.boundary.node[b] as usize;
        let distance = disc.boundary.offset(b, disc.points).norm();
        let tolerance = ON_NODE_TOLERANCE * disc.spacing;
        if distance > tolerance {
            return Err(EllipticError::StrongDirichletOffNode {
                sample: b,
                node,
                distance,
                tolerance,
            });
        }
        let slot = &mut self.slots[node * self.dofs_per_node + c];
        match *slot {
            None => *slot = Some((value, b)),
            Some((first_value, first)) => {
                let scale = first_value.abs().max(value.abs()).max(f64::MIN_POSITIVE);
                if (first_value - value).abs() > 1e-12 * scale {
                    return Err(EllipticError::ConflictingDirichlet {
                        node,
                        component: c,
                        first,
                        first_value,
                        second: b,
                        second_value: value,
                    });
                }
            }
        }
        Ok(())
    }

    /// `(dof, value)` pairs, ascending dof.
    pub fn finish(self) -> Vec<(usize, f64)> {
        self.slots
            .into_iter()
            .enumerate()
            .filter_map(|(dof, s)| s.map(|(v, _)| (dof, v)))
            .collect()
    }
}
