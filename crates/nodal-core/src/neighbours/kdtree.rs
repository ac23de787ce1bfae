//! [`KdTreeSearch`]: neighbour queries on a kiddo `ImmutableKdTree`, uniform or variable support.
//!
//! kiddo evaluates its own distances, which may round differently from ours. Every query
//! therefore asks kiddo for the inflated squared radius `r²(1 + 10⁻⁹)` and keeps only the
//! candidates that pass the exact predicate of [`brute_force`](super::brute_force), so the
//! result equals brute force bit for bit, ties included.

use kiddo::{ImmutableKdTree, SquaredEuclidean};

use super::gather::build_rows;
use super::predicate::{check_points, check_radii, check_radius, pair_radius_squared, within};
use super::{NeighbourError, Neighbours};
use crate::Point;

/// Relative inflation of the squared query radius handed to kiddo.
const QUERY_INFLATION: f64 = 1.0 + 1e-9;

/// A kd-tree over a cloud with support radius `H` (kiddo `ImmutableKdTree`, buckets of 32).
///
/// Prefer [`CellList`](super::CellList) for uniform clouds; the tree earns its place for
/// variable support ([`find_neighbours_variable`](super::find_neighbours_variable)) and very
/// sparse or clustered domains.
pub struct KdTreeSearch<const D: usize> {
    /// `None` for an empty cloud (kiddo needs at least one point).
    tree: Option<ImmutableKdTree<f64, D>>,
    /// The cloud, for the exact predicate on kiddo's candidates.
    points: Vec<Point<D>>,
    r2: f64,
}

impl<const D: usize> std::fmt::Debug for KdTreeSearch<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KdTreeSearch")
            .field("points", &self.points.len())
            .field("r2", &self.r2)
            .finish_non_exhaustive()
    }
}

impl<const D: usize> KdTreeSearch<D> {
    /// Builds the tree of `points` for support radius `radius` (serial construction).
    ///
    /// # Errors
    /// As [`CellList::new`](super::CellList::new), or [`NeighbourError::KdTree`] if kiddo
    /// fails.
    pub fn new(points: &[Point<D>], radius: f64) -> Result<Self, NeighbourError> {
        Self::build(points, check_radius(radius)?, false)
    }

    /// As [`new`](Self::new), with kiddo's parallel construction on the rayon pool (the tree
    /// is the same; only the build is faster on large clouds).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn par_new(points: &[Point<D>], radius: f64) -> Result<Self, NeighbourError> {
        Self::build(points, check_radius(radius)?, true)
    }

    /// Checks the points and builds the tree for squared radius `r2`.
    pub(crate) fn build(
        points: &[Point<D>],
        r2: f64,
        parallel: bool,
    ) -> Result<Self, NeighbourError> {
        check_points(points)?;
        let tree = if points.is_empty() {
            None
        } else {
            let coords: Vec<[f64; D]> = points.iter().map(|p| (*p).into()).collect();
            let tree = if parallel {
                ImmutableKdTree::<f64, D>::new_from_slice_parallel(&coords)
            } else {
                ImmutableKdTree::<f64, D>::new_from_slice(&coords)
            };
            Some(tree.map_err(|e| NeighbourError::KdTree(format!("{e:?}")))?)
        };
        Ok(Self {
            tree,
            points: points.to_vec(),
            r2,
        })
    }

    /// Number of points in the tree.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree holds no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Calls `f(j)` for every stored point with `|x_j − x|² < H²`, in tree order (not sorted).
    /// A non-finite `x` matches nothing.
    pub fn for_each_within(&self, x: &Point<D>, mut f: impl FnMut(u32)) {
        if !x.iter().all(|c| c.is_finite()) {
            return;
        }
        self.for_each_candidate(x, self.r2, |j| {
            if within(x, &self.points[j as usize], self.r2) {
                f(j);
            }
        });
    }

    /// The stencils of all stored nodes, serially; equal to
    /// [`brute_force`](super::brute_force)`(points, H)`.
    pub fn neighbours(&self) -> Neighbours {
        self.rows(false)
    }

    /// The stencils of all stored nodes on the rayon pool; identical to
    /// [`neighbours`](Self::neighbours).
    pub fn par_neighbours(&self) -> Neighbours {
        self.rows(true)
    }

    /// Shared body of [`neighbours`](Self::neighbours) and
    /// [`par_neighbours`](Self::par_neighbours).
    fn rows(&self, parallel: bool) -> Neighbours {
        let pts = &self.points;
        build_rows(pts.len(), parallel, |i, out| {
            let xi = &pts[i];
            self.for_each_candidate(xi, self.r2, |j| {
                if j as usize != i && within(xi, &pts[j as usize], self.r2) {
                    out.push(j);
                }
            });
        })
    }

    /// Variable-support stencils `|x_j − x_i|² < ((H_i + H_j)/2)²`: each node queries the
    /// radius `(H_i + H_max)/2 ≥ (H_i + H_j)/2`, then the exact predicate filters.
    pub(crate) fn variable_rows(&self, radii: &[f64], h_max: f64, parallel: bool) -> Neighbours {
        let pts = &self.points;
        build_rows(pts.len(), parallel, |i, out| {
            let (xi, hi) = (&pts[i], radii[i]);
            self.for_each_candidate(xi, pair_radius_squared(hi, h_max), |j| {
                let j_ = j as usize;
                if j_ != i && within(xi, &pts[j_], pair_radius_squared(hi, radii[j_])) {
                    out.push(j);
                }
            });
        })
    }

    /// kiddo's fastest radius query (unsorted visitor) for squared radius `r2`, inflated.
    #[inline]
    fn for_each_candidate(&self, x: &Point<D>, r2: f64, mut f: impl FnMut(u32)) {
        if let Some(tree) = &self.tree {
            let q: [f64; D] = (*x).into();
            tree.query(&q)
                .within::<SquaredEuclidean<f64>>(r2 * QUERY_INFLATION)
                .unsorted()
                .visit(|nb| f(nb.item));
        }
    }
}

/// Variable-support search (see [`find_neighbours_variable`](super::find_neighbours_variable)).
pub(crate) fn variable<const D: usize>(
    points: &[Point<D>],
    radii: &[f64],
    parallel: bool,
) -> Result<Neighbours, NeighbourError> {
    let h_max = check_radii(points.len(), radii)?;
    let search = KdTreeSearch::build(points, pair_radius_squared(h_max, h_max), parallel)?;
    Ok(search.variable_rows(radii, h_max, parallel))
}
