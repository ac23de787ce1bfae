//! [`Discretisation`]: the discrete operators a problem is assembled from.

use nodal_core::neighbours::{Bodies, Neighbours};
use nodal_core::operator::Gradient;
use nodal_core::Point;

use crate::{BoundarySamples, EllipticError};

/// The discrete operators a problem is assembled from (`docs/theory.md` §1): nodes `x_i`, stencils
/// `N(i)`, volumes `V_i`, a gradient `∇_i u = Σ_j a_ij (u_j − u_i)` and the boundary samples.
/// `spacing` is the nominal `h` (strong-Dirichlet tolerance); the Nitsche penalty `β/h_i` takes
/// the local spacing `h_i` of the sample's node ([`spacing_at`](Self::spacing_at)).
#[derive(Clone, Copy, Debug)]
pub struct Discretisation<'a, const D: usize> {
    /// Node positions `x_i`.
    pub points: &'a [Point<D>],
    /// Symmetric stencils `N(i)`.
    pub neighbours: &'a Neighbours,
    /// Nodal volumes `V_i`.
    pub volumes: &'a [f64],
    /// The gradient, one `a_ij` per directed pair of `neighbours`.
    pub gradient: &'a Gradient<D>,
    /// Where boundary integrals are evaluated.
    pub boundary: &'a BoundarySamples<D>,
    /// Nominal spacing `h`.
    pub spacing: f64,
    /// Local spacing `h_i` per node of a graded cloud; `None`: `h` everywhere.
    pub node_spacing: Option<&'a [f64]>,
}

impl<const D: usize> Discretisation<'_, D> {
    /// `h_i`, the local spacing at node `i` (`h` without [`node_spacing`](Self::node_spacing)).
    pub fn spacing_at(&self, i: usize) -> f64 {
        self.node_spacing.map_or(self.spacing, |s| s[i])
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.points.len()
    }

    /// The number of bodies (the connected parts of the stencil graph, numbered as
    /// [`Bodies`]) and the body of every boundary sample's node. `K` is block diagonal over the
    /// bodies, so each needs its own Dirichlet conditions.
    pub(crate) fn sample_bodies(&self) -> (usize, Vec<usize>) {
        let bodies = Bodies::new(self.neighbours);
        let of = self
            .boundary
            .node
            .iter()
            .map(|&i| bodies.of[i as usize] as usize)
            .collect();
        (bodies.count, of)
    }

    /// Checks lengths and the spacing.
    ///
    /// # Errors
    /// [`EllipticError::LengthMismatch`] or [`EllipticError::InvalidParameter`].
    pub fn check(&self) -> Result<(), EllipticError> {
        let n = self.points.len();
        let lengths = [
            ("neighbours", self.neighbours.node_count(), n),
            ("volumes", self.volumes.len(), n),
            (
                "gradient coefficients",
                self.gradient.coefficients.len(),
                self.neighbours.pair_count(),
            ),
            (
                "boundary positions",
                self.boundary.position.len(),
                self.boundary.len(),
            ),
            (
                "boundary normals",
                self.boundary.normal.len(),
                self.boundary.len(),
            ),
            (
                "boundary measures",
                self.boundary.measure.len(),
                self.boundary.len(),
            ),
        ];
        EllipticError::check_lengths(lengths)?;
        if let Some(&i) = self.boundary.node.iter().find(|&&i| i as usize >= n) {
            return Err(EllipticError::LengthMismatch {
                what: "boundary sample node index (as a node count)",
                len: i as usize + 1,
                expected: n,
            });
        }
        if let Some(h) = self.node_spacing {
            if h.len() != n {
                return Err(EllipticError::LengthMismatch {
                    what: "node spacings",
                    len: h.len(),
                    expected: n,
                });
            }
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(EllipticError::InvalidParameter {
                what: "spacing",
                expected: "positive and finite",
                value: self.spacing,
            });
        }
        Ok(())
    }

    /// The local node list `[i, N(i)…]` of node `i`'s integration point.
    pub(crate) fn stencil(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::once(i).chain(self.neighbours.neighbours(i).iter().map(|&j| j as usize))
    }

    /// The row `G_i` of node `i` as `D × (1 + |N(i)|)` columns over `[i, N(i)…]`:
    /// `A_ii = −Σ_j a_ij` on `i`, `a_ij` on `j`.
    pub(crate) fn gradient_row(&self, i: usize) -> Vec<Point<D>> {
        let start = self.neighbours.offsets()[i];
        let count = self.neighbours.neighbours(i).len();
        let mut row = Vec::with_capacity(count + 1);
        row.push(self.gradient.diagonal(self.neighbours, i));
        row.extend_from_slice(&self.gradient.coefficients[start..start + count]);
        row
    }
}
