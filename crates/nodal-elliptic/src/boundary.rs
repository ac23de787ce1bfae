//! [`BoundarySamples`]: where boundary integrals are evaluated.

use nodal_core::embedded::BoundaryPoints;
use nodal_core::Point;

/// Boundary samples `b`: where boundary integrals `Σ_b s_b f_b ≈ ∫_∂Ω f dS` are evaluated.
///
/// - **Fitted clouds** ([`at_nodes`](Self::at_nodes)): a sample sits at a boundary node,
///   `x_b = x_{i(b)}`, with `Γ_b` the node's (fixed) boundary term, `s_b = |Γ_b|` and
///   `n_b = Γ_b / s_b`, so that `s_b n_b = Γ_b` is exactly the term of the discrete Stokes
///   formula `Σ_i V_i ∇_i u = Σ_b Γ_b u_b` (`METHOD.md` §1).
/// - **Embedded clouds** ([`from_points`](Self::from_points)): a sample is a boundary point
///   `b = (i, o)` with `x_b ∈ ∂Ω`; values are extrapolated from the inside node,
///   `u_b = u_i + ∇_i u·(x_b − x_i)` (`METHOD.md` §4).
///
/// Problems always evaluate `u_b` by this extrapolation; at fitted samples the offset is zero and
/// `u_b = u_i`.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundarySamples<const D: usize> {
    /// `i(b)`, the node the sample belongs to.
    pub node: Vec<u32>,
    /// `x_b`.
    pub position: Vec<Point<D>>,
    /// `n_b`, unit outward normal.
    pub normal: Vec<Point<D>>,
    /// `s_b`, the scalar measure.
    pub measure: Vec<f64>,
}

impl<const D: usize> BoundarySamples<D> {
    /// One sample per node with `Γ_j ≠ 0` (ascending `j`): `x_b = x_j`, `s_b = |Γ_j|`,
    /// `n_b = Γ_j / s_b`. `terms` holds `Γ_j` per node, e.g.
    /// [`NodeBoundary::terms`](nodal_core::volume::NodeBoundary::terms).
    ///
    /// # Panics
    /// If `terms` and `points` differ in length.
    pub fn at_nodes(points: &[Point<D>], terms: &[Point<D>]) -> Self {
        assert_eq!(points.len(), terms.len(), "one boundary term per node");
        let mut samples = Self {
            node: Vec::new(),
            position: Vec::new(),
            normal: Vec::new(),
            measure: Vec::new(),
        };
        for (j, (x, gamma)) in points.iter().zip(terms).enumerate() {
            let s = gamma.norm();
            if s > 0.0 {
                samples.node.push(j as u32);
                samples.position.push(*x);
                samples.normal.push(gamma / s);
                samples.measure.push(s);
            }
        }
        samples
    }

    /// The boundary points of an embedded cloud, as they are.
    pub fn from_points(points: &BoundaryPoints<D>) -> Self {
        Self {
            node: points.inside.clone(),
            position: points.position.clone(),
            normal: points.normal.clone(),
            measure: points.measure.clone(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.node.len()
    }

    /// `true` without samples.
    pub fn is_empty(&self) -> bool {
        self.node.is_empty()
    }

    /// `x_b − x_{i(b)}`, the extrapolation offset of sample `b`.
    pub fn offset(&self, b: usize, points: &[Point<D>]) -> Point<D> {
        self.position[b] - points[self.node[b] as usize]
    }

    /// `B(i)` for every node: the samples of node `i` are `order[offsets[i]..offsets[i + 1]]`
    /// (ascending sample index).
    pub(crate) fn by_node(&self, node_count: usize) -> (Vec<usize>, Vec<usize>) {
        let mut offsets = vec![0usize; node_count + 1];
        for &i in &self.node {
            offsets[i as usize + 1] += 1;
        }
        for k in 1..offsets.len() {
            offsets[k] += offsets[k - 1];
        }
        let mut fill = offsets.clone();
        let mut order = vec![0usize; self.len()];
        for (b, &i) in self.node.iter().enumerate() {
            order[fill[i as usize]] = b;
            fill[i as usize] += 1;
        }
        (offsets, order)
    }
}
