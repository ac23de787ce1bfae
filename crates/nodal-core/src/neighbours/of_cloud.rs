//! The stencils of a point cloud, uniform or graded, and its smallest pair distance.

use rayon::prelude::*;

use super::{find_neighbours, find_neighbours_variable, NeighbourError, Neighbours, SearchMethod};
use crate::cloud::PointCloud;

/// The supports `H_i = H h_i / h` of a graded cloud for the support `H` of its nominal spacing
/// `h`; `None` for a uniform cloud.
pub fn graded_supports<const D: usize>(cloud: &PointCloud<D>, support: f64) -> Option<Vec<f64>> {
    let spacings = cloud.node_spacing.as_ref()?;
    Some(
        spacings
            .iter()
            .map(|h| support * (h / cloud.spacing))
            .collect(),
    )
}

/// The stencils `N(i)` of `cloud` for the support `H` of its nominal spacing: one radius on a
/// uniform cloud (by `search`), the variable supports of [`graded_supports`] on a graded one.
///
/// # Errors
/// Those of the search ([`NeighbourError`]).
pub fn cloud_stencils<const D: usize>(
    cloud: &PointCloud<D>,
    support: f64,
    search: SearchMethod,
) -> Result<Neighbours, NeighbourError> {
    match graded_supports(cloud, support) {
        None => find_neighbours(&cloud.points, support, search, true),
        Some(supports) => find_neighbours_variable(&cloud.points, &supports, true),
    }
}

/// `min_{i, j ∈ N(i)} |x_j − x_i| / h` (∞ when no node has a neighbour).
pub fn min_spacing_ratio<const D: usize>(cloud: &PointCloud<D>, neighbours: &Neighbours) -> f64 {
    let min2 = (0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let xi = cloud.points[i];
            neighbours
                .neighbours(i)
                .iter()
                .map(|&j| (cloud.points[j as usize] - xi).norm_squared())
                .fold(f64::INFINITY, f64::min)
        })
        .reduce(|| f64::INFINITY, f64::min);
    min2.sqrt() / cloud.spacing
}
