//! The entry points [`find_neighbours`] and [`find_neighbours_variable`].

use super::brute::brute_row;
use super::gather::build_rows;
use super::kdtree::{variable, KdTreeSearch};
use super::predicate::{check_points, check_radius};
use super::{CellList, NeighbourError, Neighbours};
use crate::Point;

/// Which algorithm [`find_neighbours`] uses; all give the same [`Neighbours`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SearchMethod {
    /// Uniform cell list ([`CellList`]): `O(N)` build and query on uniform clouds. The default.
    #[default]
    CellList,
    /// kiddo kd-tree ([`KdTreeSearch`]): `O(N log N)` build; robust on sparse, clustered clouds.
    KdTree,
    /// Every pair, `O(N²)`: the reference, for tiny clouds and tests.
    BruteForce,
}

/// All stencils `N(i) = {j ≠ i : |x_j − x_i|² < H²}` for uniform support `H = radius`.
///
/// `parallel` runs the per-node gather on the rayon pool; the result is identical (bit for bit,
/// same order) to the serial one, and equal to [`brute_force`](super::brute_force) for every
/// method.
///
/// # Errors
/// [`NeighbourError::InvalidRadius`] unless `radius` is finite and `> 0`;
/// [`NeighbourError::NonFinitePoint`] naming the first bad node;
/// [`NeighbourError::TooManyNodes`] beyond `u32::MAX` nodes; for the cell list
/// [`NeighbourError::TooManyCells`] if the bounding box overflows `f64`; for the kd-tree
/// [`NeighbourError::KdTree`] if kiddo fails.
pub fn find_neighbours<const D: usize>(
    points: &[Point<D>],
    radius: f64,
    method: SearchMethod,
    parallel: bool,
) -> Result<Neighbours, NeighbourError> {
    match method {
        SearchMethod::CellList => {
            let list = CellList::new(points, radius)?;
            Ok(list.rows_for(points, parallel))
        }
        SearchMethod::KdTree => {
            let tree = KdTreeSearch::build(points, check_radius(radius)?, parallel)?;
            Ok(if parallel {
                tree.par_neighbours()
            } else {
                tree.neighbours()
            })
        }
        SearchMethod::BruteForce => {
            let r2 = check_radius(radius)?;
            check_points(points)?;
            Ok(build_rows(points.len(), parallel, |i, out| {
                brute_row(points, r2, i, out)
            }))
        }
    }
}

/// Variable support: `j ∈ N(i) ⇔ j ≠ i ∧ |x_j − x_i|² < ((H_i + H_j)/2)²`, symmetric by
/// construction, with `H_i = radii[i]`. Uses the kd-tree: each node queries the radius
/// `(H_i + H_max)/2`, then the exact predicate filters. Equal to
/// [`brute_force_variable`](super::brute_force_variable); `parallel` as in [`find_neighbours`].
///
/// # Errors
/// [`NeighbourError::RadiusCount`] if `radii.len() != points.len()`;
/// [`NeighbourError::InvalidNodeRadius`] for a radius that is not finite and `> 0`; otherwise as
/// [`find_neighbours`].
pub fn find_neighbours_variable<const D: usize>(
    points: &[Point<D>],
    radii: &[f64],
    parallel: bool,
) -> Result<Neighbours, NeighbourError> {
    variable(points, radii, parallel)
}
