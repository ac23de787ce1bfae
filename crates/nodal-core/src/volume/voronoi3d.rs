//! Approximate 3D Voronoi volumes and boundary weights on a background sub-grid.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;

use super::{check_inputs, VolumeError, VoronoiCells};
use crate::geometry::{normal, Sdf};
use crate::neighbours::Neighbours;
use crate::Point;

/// Largest number of sub-cells of the background grid.
const MAX_SUBCELLS: f64 = 4.0e9;

/// Voronoi cells restricted to `Ω` in 3D, approximated on a background grid:
/// `V_i ≈ |cell_i ∩ Ω|`, `Γ_i ≈ ∫_{∂Ω ∩ cell_i} n dS`, `s_i ≈ ∫_{∂Ω ∩ cell_i} dS`.
///
/// **Grid.** Step `δ = h / samples_per_spacing`, `h` the median over nodes of the distance to
/// the nearest stencil neighbour (exactly `h` on a lattice), over the domain's bounding box
/// grown by `2δ` and aligned with its lower corner (box faces fall on sub-cell faces).
///
/// **Volumes.** Each sub-cell of centre `c` is assigned to the node nearest to `c` (kd-tree,
/// then a walk on the stencils so that ties go to the lowest index) with the volume fraction
/// `F = clamp(½ − φ(c)/w, 0, 1) δ³`, `w = δ |n|_1`, `n = ∇φ/|∇φ|`: the fraction of a cube cut by
/// the plane `{φ = 0}` is a smooth ramp of width `w` in `φ`, of which `F` is the linear
/// interpolant, exact at `0`, `½` and `1`. Faces, edges and corners of boxes aligned with the
/// grid are therefore exact; on curved boundaries the error is `O(δ²)` per unit area with
/// cancelling signs.
///
/// **Boundary.** A smeared surface delta: each sub-cell with `|φ(c)| < w` carries the surface
/// measure `ds = (1 − |φ|/w)/w · δ³` (a hat of half-width `w` in `φ`, which sums to the area
/// exactly for planes aligned with the grid) and `dΓ = n ds`, assigned to the node nearest to the
/// projection `c − φ n` onto `∂Ω`.
///
/// **Accuracy**, measured in this module's tests (fitted clouds, `h` the spacing, `m` =
/// `samples_per_spacing`): lattice cube — volumes exact to round-off for even `m`,
/// `Σ_i Γ_i = 0` and `Σ_i Γ_i ⊗ x_i = V I` to round-off; unit ball at `h = 0.2` —
/// see the test `ball_volume_error_decreases` for `|Σ V − 4π/3|` against `m`.
///
/// Parallel over `z`-slabs of the grid; contributions are summed in grid order afterwards, so
/// the result does not depend on the thread count.
///
/// # Errors
/// [`VolumeError::InvalidSamples`] for `samples_per_spacing = 0`, [`VolumeError::NoNeighbours`]
/// if no node has a neighbour, [`VolumeError::UnboundedDomain`], [`VolumeError::TooManySubcells`]
/// beyond `4e9` sub-cells, and the input checks of [`voronoi_cells_2d`](super::voronoi_cells_2d).
pub fn voronoi_cells_3d(
    points: &[Point<3>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<3>,
    samples_per_spacing: usize,
) -> Result<VoronoiCells<3>, VolumeError> {
    check_inputs(points, neighbours)?;
    if samples_per_spacing == 0 {
        return Err(VolumeError::InvalidSamples(0));
    }
    let h = median_spacing(points, neighbours).ok_or(VolumeError::NoNeighbours)?;
    let delta = h / samples_per_spacing as f64;
    let bbox = domain.bounding_box();
    if !bbox.is_finite() {
        return Err(VolumeError::UnboundedDomain);
    }
    let origin = bbox.min.add_scalar(-2.0 * delta);
    let counts: [usize; 3] =
        std::array::from_fn(|k| ((bbox.max[k] - bbox.min[k]) / delta).ceil() as usize + 4);
    let cells = counts.iter().map(|&n| n as f64).product::<f64>();
    if cells > MAX_SUBCELLS {
        return Err(VolumeError::TooManySubcells { cells });
    }
    let coords: Vec<[f64; 3]> = points.iter().map(|p| (*p).into()).collect();
    let tree = ImmutableKdTree::<f64, 3>::new_from_slice(&coords)
        .map_err(|_| VolumeError::NoNeighbours)?;
    let nearest = |x: &Point<3>| nearest_node(&tree, points, neighbours, x);
    let sqrt3 = 3f64.sqrt();
    let dv = delta.powi(3);
    let slabs: Vec<Slab> = (0..counts[2])
        .into_par_iter()
        .map(|iz| {
            let mut slab = Slab::default();
            for iy in 0..counts[1] {
                for ix in 0..counts[0] {
                    let idx = [ix, iy, iz];
                    let c = Point::<3>::from_fn(|k, _| origin[k] + (idx[k] as f64 + 0.5) * delta);
                    let phi = domain.distance(&c);
                    if phi >= sqrt3 * delta {
                        continue;
                    }
                    let n = (phi.abs() < sqrt3 * delta)
                        .then(|| normal(domain, &c))
                        .flatten();
                    let fraction = match n {
                        _ if phi <= -0.5 * sqrt3 * delta => 1.0,
                        Some(n) => (0.5 - phi / (delta * n.lp_norm(1))).clamp(0.0, 1.0),
                        None => f64::from(u8::from(phi < 0.0)),
                    };
                    if fraction > 0.0 {
                        slab.volume.push((nearest(&c), fraction * dv));
                    }
                    if let Some(n) = n {
                        let w = delta * n.lp_norm(1);
                        if phi.abs() < w {
                            let ds = (1.0 - phi.abs() / w) / w * dv;
                            slab.surface.push((nearest(&(c - n * phi)), ds, n));
                        }
                    }
                }
            }
            slab
        })
        .collect();
    let mut out = VoronoiCells {
        volumes: vec![0.0; points.len()],
        boundary: vec![Point::zeros(); points.len()],
        boundary_measure: vec![0.0; points.len()],
    };
    for slab in &slabs {
        for &(i, v) in &slab.volume {
            out.volumes[i] += v;
        }
        for &(i, ds, n) in &slab.surface {
            out.boundary_measure[i] += ds;
            out.boundary[i] += n * ds;
        }
    }
    Ok(out)
}

/// Contributions of one `z`-slab of sub-cells, in grid order.
#[derive(Default)]
struct Slab {
    volume: Vec<(usize, f64)>,
    surface: Vec<(usize, f64, Point<3>)>,
}

/// Median over nodes with neighbours of `min_{j ∈ N(i)} |x_j − x_i|`.
fn median_spacing(points: &[Point<3>], neighbours: &Neighbours) -> Option<f64> {
    let mut d: Vec<f64> = (0..points.len())
        .into_par_iter()
        .filter_map(|i| {
            neighbours
                .neighbours(i)
                .iter()
                .map(|&j| (points[j as usize] - points[i]).norm())
                .min_by(f64::total_cmp)
        })
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// The node nearest to `x`, ties to the lowest index: kiddo's answer, then a descent along the
/// stencils on `(|x_j − x|², j)` (which only moves between tied or closer nodes).
fn nearest_node(
    tree: &ImmutableKdTree<f64, 3>,
    points: &[Point<3>],
    neighbours: &Neighbours,
    x: &Point<3>,
) -> usize {
    let q: [f64; 3] = (*x).into();
    let mut k = tree.query(&q).nearest_one::<SquaredEuclidean<f64>>()
        .execute()
        .item as usize;
    loop {
        let mut best = ((points[k] - x).norm_squared(), k);
        for &j in neighbours.neighbours(k) {
            let d = (points[j as usize] - x).norm_squared();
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
