//! [`BoundarySamples`]: where boundary integrals are evaluated.

use nodal_core::embedded::BoundaryPoints;
use nodal_core::geometry::{BoundaryQuadraturePoint, Crack};
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{NearestNode, Neighbours};
use nodal_core::volume::{shape_functions, CrackFace, NodeBoundary, VolumeError};
use nodal_core::Point;
use rayon::prelude::*;

/// Boundary samples `b`: where boundary integrals `Σ_b s_b f_b ≈ ∫_∂Ω f dS` are evaluated.
///
/// - **Fitted clouds** ([`at_nodes`](Self::at_nodes)): a sample sits at a boundary node,
///   `x_b = x_{i(b)}`, with `Γ_b` the node's (fixed) boundary term, `s_b = |Γ_b|` and
///   `n_b = Γ_b / s_b`, so that `s_b n_b = Γ_b` is exactly the term of the discrete Stokes
///   formula `Σ_i V_i ∇_i u = Σ_b Γ_b u_b` (`docs/theory.md` §1).
/// - **Embedded clouds** ([`from_points`](Self::from_points)): a sample is a boundary point
///   `b = (i, o)` with `x_b ∈ ∂Ω`; values are extrapolated from the inside node,
///   `u_b = u_i + ∇_i u·(x_b − x_i)` (`docs/theory.md` §4).
///
/// - **Interpolated samples** ([`interpolated`](Self::interpolated)): a point of a quadrature
///   of `∂Ω` with `u_b = Σ_k φ_k(x_b) u_k`, the shape functions of partition-of-unity volumes
///   (`docs/theory.md` §5), so boundary data are integrated against the same functions as the volumes.
///
/// Problems evaluate `u_b` by the sample's [`rows`](Self::rows) when given, by the extrapolation
/// otherwise; at fitted samples the offset is zero and `u_b = u_i`.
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
    /// Per sample, `u_b` as a row over the stencil `[i(b), N(i(b))…]` of its node; `None`: the
    /// extrapolation `u_b = u_i + ∇_i u·(x_b − x_i)`.
    pub rows: Option<Vec<Vec<f64>>>,
}

impl<const D: usize> BoundarySamples<D> {
    /// One sample per node with `Γ_j ≠ 0` (ascending `j`): `x_b = x_j`, `s_b = |Γ_j|`,
    /// `n_b = Γ_j / s_b`. `terms` holds `Γ_j` per node, e.g.
    /// [`NodeBoundary::terms`](nodal_core::volume::NodeBoundary::terms).
    ///
    /// # Panics
    /// If `terms` and `points` differ in length.
    pub fn at_nodes(points: &[Point<D>], terms: &[Point<D>]) -> Self {
        Self::from_terms(points, terms, &[])
    }

    /// The samples of terms at nodes `boundary`: per node with `Γ_j ≠ 0` (ascending `j`), its
    /// outer part `Γ_j − Γᶜ_j` at `x_j` and its crack-face part `Γᶜ_j` at the centre `x̄_j` of
    /// its faces ([`NodeBoundary::crack_faces`](nodal_core::volume::NodeBoundary)), each with
    /// `s_b = |part|`, `n_b = part / s_b`; values at `x̄_j` are extrapolated from the node, as
    /// the matrix volumes of the crack faces assume. Without crack faces this is
    /// [`at_nodes`](Self::at_nodes).
    ///
    /// # Panics
    /// If `boundary` does not hold one term per point.
    pub fn from_node_boundary(points: &[Point<D>], boundary: &NodeBoundary<D>) -> Self {
        Self::from_terms(points, &boundary.terms, &boundary.crack_faces)
    }

    /// [`from_node_boundary`](Self::from_node_boundary) of `terms` and `faces` (ascending nodes).
    fn from_terms(points: &[Point<D>], terms: &[Point<D>], faces: &[CrackFace<D>]) -> Self {
        assert_eq!(points.len(), terms.len(), "one boundary term per node");
        let mut samples = Self {
            node: Vec::new(),
            position: Vec::new(),
            normal: Vec::new(),
            measure: Vec::new(),
            rows: None,
        };
        let mut push = |j: usize, x: Point<D>, part: Point<D>| {
            let s = part.norm();
            if s > 0.0 {
                samples.node.push(j as u32);
                samples.position.push(x);
                samples.normal.push(part / s);
                samples.measure.push(s);
            }
        };
        let mut faces = faces.iter().peekable();
        for (j, (x, gamma)) in points.iter().zip(terms).enumerate() {
            let face = faces.next_if(|f| f.node == j);
            let crack = face.map_or(Point::<D>::zeros(), |f| f.term);
            push(j, *x, gamma - crack);
            if let Some(f) = face {
                push(j, f.centre, f.term);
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
            rows: None,
        }
    }

    /// The points of a boundary quadrature of `∂Ω` as samples of the partition-of-unity
    /// shape functions of `kernel` ([`shape_functions`]): sample `b` belongs to the node
    /// nearest to `x_b`, and its row holds `φ_k(x_b)` at the position of `k` in that node's
    /// stencil. `neighbours` must be the stencils of radius `2H` of the partition-of-unity
    /// volumes, which hold every node within `H` of a point whose nearest node is within `H`;
    /// with `cracks` only the nodes that see the point take part.
    ///
    /// The nearest node is found with a k-d tree ([`NearestNode`]), `O(log N)` per point.
    ///
    /// # Errors
    /// [`VolumeError::NoPartitionOfUnity`] where too few nodes cover a quadrature point;
    /// [`VolumeError::NearestNodes`] if the nearest nodes cannot be searched (an empty cloud, a
    /// non-finite node, stencils of another cloud).
    pub fn interpolated(
        points: &[Point<D>],
        neighbours: &Neighbours,
        kernel: &Kernel<D>,
        quadrature: &[BoundaryQuadraturePoint<D>],
        cracks: &[Crack],
    ) -> Result<Self, VolumeError> {
        if quadrature.is_empty() {
            return Ok(Self {
                node: Vec::new(),
                position: Vec::new(),
                normal: Vec::new(),
                measure: Vec::new(),
                rows: Some(Vec::new()),
            });
        }
        let tree = NearestNode::new(points, neighbours)
            .map_err(|e| VolumeError::NearestNodes(e.to_string()))?;
        let rows: Vec<(usize, Vec<f64>)> = quadrature
            .par_iter()
            .map(|q| {
                let i = tree.nearest(&q.position);
                let stencil = neighbours.neighbours(i);
                let candidates = std::iter::once(i).chain(stencil.iter().map(|&j| j as usize));
                let mut row = vec![0.0; stencil.len() + 1];
                for (k, phi) in shape_functions(points, candidates, kernel, &q.position, cracks)? {
                    let position = match stencil.binary_search(&(k as u32)) {
                        Ok(p) => p + 1,
                        Err(_) => 0,
                    };
                    row[position] = phi;
                }
                Ok((i, row))
            })
            .collect::<Result<_, VolumeError>>()?;
        Ok(Self {
            node: rows.iter().map(|(i, _)| *i as u32).collect(),
            position: quadrature.iter().map(|q| q.position).collect(),
            normal: quadrature.iter().map(|q| q.normal).collect(),
            measure: quadrature.iter().map(|q| q.weight).collect(),
            rows: Some(rows.into_iter().map(|(_, r)| r).collect()),
        })
    }

    /// The row of `u_b` over `[i(b), N(i(b))…]`: the sample's own row, or the extrapolation
    /// `δ_q0 + G_i[:, q]·(x_b − x_i)` from the gradient row `G_i` of its node.
    pub(crate) fn value_row(
        &self,
        b: usize,
        gradient_row: &[Point<D>],
        points: &[Point<D>],
    ) -> Vec<f64> {
        match &self.rows {
            Some(rows) => rows[b].clone(),
            None => {
                let offset = self.offset(b, points);
                let mut row: Vec<f64> = gradient_row.iter().map(|a| a.dot(&offset)).collect();
                row[0] += 1.0;
                row
            }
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
