//! [`NearestNode`]: the node of a cloud nearest to a point.

use kiddo::{ImmutableKdTree, SquaredEuclidean};

use super::predicate::check_points;
use super::{NeighbourError, Neighbours};
use crate::Point;

/// Nearest-node queries on a cloud with its stencils: `argmin_j |x_j − x|` in `O(log N)` per
/// query, ties to the lowest index among tied nodes joined through the stencils (ties between
/// nodes farther apart than the support are left to kiddo).
///
/// kiddo's nearest point is the start of a descent along the stencils on `(|x_j − x|², j)`,
/// which only moves between tied or closer nodes, so the answer does not depend on how kiddo
/// rounds its distances.
pub struct NearestNode<'a, const D: usize> {
    tree: ImmutableKdTree<f64, D>,
    points: &'a [Point<D>],
    neighbours: &'a Neighbours,
}

impl<'a, const D: usize> NearestNode<'a, D> {
    /// The tree of `points`, whose stencils are `neighbours`.
    ///
    /// # Errors
    /// [`NeighbourError::NonFinitePoint`] (as the searches), [`NeighbourError::InvalidCsr`] if
    /// `neighbours` is not over `points`, [`NeighbourError::KdTree`] for an empty cloud or if
    /// kiddo fails.
    pub fn new(points: &'a [Point<D>], neighbours: &'a Neighbours) -> Result<Self, NeighbourError> {
        check_points(points)?;
        if neighbours.node_count() != points.len() {
            return Err(NeighbourError::InvalidCsr(format!(
                "stencils of {} nodes for a cloud of {}",
                neighbours.node_count(),
                points.len()
            )));
        }
        let coords: Vec<[f64; D]> = points.iter().map(|p| (*p).into()).collect();
        let tree = if coords.is_empty() {
            Err("an empty cloud has no nearest node".to_string())
        } else {
            ImmutableKdTree::<f64, D>::new_from_slice(&coords).map_err(|e| format!("{e:?}"))
        }
        .map_err(NeighbourError::KdTree)?;
        Ok(Self {
            tree,
            points,
            neighbours,
        })
    }

    /// The node nearest to `x`, ties to the lowest index among the stencil-connected ones.
    pub fn nearest(&self, x: &Point<D>) -> usize {
        let q: [f64; D] = (*x).into();
        let mut k = self
            .tree
            .query(&q)
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute()
            .item as usize;
        loop {
            let mut best = ((self.points[k] - x).norm_squared(), k);
            for &j in self.neighbours.neighbours(k) {
                let d = (self.points[j as usize] - x).norm_squared();
                if d < best.0 || (d == best.0 && (j as usize) < best.1) {
                    best = (d, j as usize);
                }
            }
            if best.1 == k {
                return k;
            }
            k = best.1;
        }
    }
}
