//! Approximate 3D Voronoi volumes and boundary weights on a background sub-grid.

use rayon::prelude::*;

use super::{check_inputs, VolumeError, VoronoiCells};
use crate::geometry::{normal, Sdf};
use crate::neighbours::{NearestNode, Neighbours};
use crate::Point;

/// Largest number of sub-cells of the background grid.
const MAX_SUBCELLS: f64 = 4.0e9;

/// Voronoi cells restricted to `Ω` in 3D, approximated on a background grid:
/// `V_i ≈ |cell_i ∩ Ω|`, `Γ_i ≈ ∫_{∂Ω ∩ cell_i} n dS`, `s_i ≈ ∫_{∂Ω ∩ cell_i} dS`.
///
/// **Grid.** Steps `δ_k = L_k / ⌈L_k / δ⌉ ≤ δ`, `δ = h / samples_per_spacing`, `h` the median
/// over nodes of the distance to the nearest stencil neighbour (exactly `h` on a lattice), so
/// that sub-cells tile the domain's bounding box `Π_k L_k` exactly, plus two layers outside.
///
/// **Volumes.** Each sub-cell `c` (centre `x_c`) near or inside `Ω` is owned by the node nearest
/// to `x_c` (kd-tree, then a walk on the stencils so that ties go to the lowest index); `D_i` is
/// the union of the sub-cells of node `i`. Its fraction inside `Ω` is
/// `F_c = clamp(½ − φ(x_c)/w, 0, 1)`, `w = Σ_k δ_k |n_k|`, `n = ∇φ/|∇φ|`: a box cut by the plane
/// `{φ = 0}` has an inside fraction that ramps from 1 to 0 over a width `w` of `φ`, and `F_c`
/// is its linear interpolant (exact at `0`, `½`, `1`). `V_i = Σ_{c ∈ D_i} F_c |c|`. Faces, edges
/// and corners of boxes aligned with the grid are exact; curved boundaries give an `O(δ²)` error.
///
/// **Boundary vector.** `Γ_i = −Σ_{f ⊂ ∂D_i} F_f n_f A_f`, the sum over the grid faces `f`
/// between a sub-cell of `i` and one of another node, with `n_f` the normal out of `D_i`, `A_f`
/// the face area and `F_f` the mean fraction of the two sub-cells: the discrete form of
/// `∫_{∂Ω ∩ cell_i} n dS = −∫_{∂cell_i ∩ Ω} n dS` (the divergence theorem on `cell_i ∩ Ω`).
/// Interior faces cancel in pairs, so `Σ_i Γ_i = 0` to round-off, and on grid-aligned boxes
/// `Γ_i` is exact.
///
/// **Boundary measure.** A smeared surface delta: each sub-cell with `|φ| < w` carries
/// `ds = (1 − |φ|/w)/w · |c|` (a hat of half-width `w`, exact in sum for planes aligned with the
/// grid), owned by the node nearest to the projection `x_c − φ n` onto `∂Ω`.
///
/// **Accuracy**, measured in the tests (fitted clouds, `m = samples_per_spacing`):
/// lattice cube `h = 1/8`, even `m`: every `V_i` exact to round-off, `Σ_i Γ_i = 0` and
/// `Σ_i Γ_i ⊗ x_i = V I` to round-off, `Σ s_i − 6 = −0.085 (m = 2), −0.049 (m = 4)` (the hat
/// misses part of the area along edges: `O(δ)`); ball `R = ½`, `h = 0.1`: relative error of
/// `Σ V_i` `3.5e-3, 1.0e-3, 2.6e-4` and of `Σ s_i` `4.6e-3, 1.4e-3, 3.6e-4` for `m = 2, 4, 8`
/// (second order), `|Σ Γ_i| / Σ s_i ≤ 3e-16`.
///
/// Parallel over `z`-slabs of the grid; contributions are summed in grid order afterwards, so
/// the result does not depend on the thread count. Memory: 12 bytes per sub-cell.
///
/// # Errors
/// [`VolumeError::InvalidSamples`] for `samples_per_spacing = 0`, [`VolumeError::NoNeighbours`]
/// if no node has a neighbour, [`VolumeError::UnboundedDomain`], [`VolumeError::TooManySubcells`]
/// beyond `4e9` sub-cells, [`VolumeError::DistanceJump`] where the domain's signed distance is
/// not one at the scale of the grid, and the input checks of
/// [`voronoi_cells_2d`](super::voronoi_cells_2d).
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
    let bbox = domain.bounding_box();
    if !bbox.is_finite() {
        return Err(VolumeError::UnboundedDomain);
    }
    let grid = Grid::new(&bbox, h / samples_per_spacing as f64)?;
    let tree = NearestNode::new(points, neighbours).map_err(|_| VolumeError::NoNeighbours)?;
    let nearest = |x: &Point<3>| tree.nearest(x) as u32;
    let d = grid.step;
    let (dv, d_max) = (d.iter().product::<f64>(), d.max());
    let layer = grid.counts[0] * grid.counts[1];
    // Pass 1: fraction, owner and smeared surface measure of every sub-cell, slab by slab.
    let slabs: Vec<Slab> = (0..grid.counts[2])
        .into_par_iter()
        .map(|iz| {
            let mut slab = Slab {
                fraction: vec![0.0; layer],
                owner: vec![NONE; layer],
                surface: Vec::new(),
            };
            for l in 0..layer {
                let c = grid.centre([l % grid.counts[0], l / grid.counts[0], iz]);
                let phi = domain.distance(&c);
                if phi >= 2.0 * d_max {
                    continue;
                }
                slab.owner[l] = nearest(&c);
                let n = (phi.abs() < 2.0 * d_max)
                    .then(|| normal(domain, &c))
                    .flatten();
                let w = n.map_or(d_max, |n| n.abs().dot(&d));
                slab.fraction[l] = match n {
                    _ if phi <= -0.5 * d.sum() => 1.0,
                    Some(_) => (0.5 - phi / w).clamp(0.0, 1.0),
                    None => f64::from(u8::from(phi < 0.0)),
                };
                if let Some(n) = n.filter(|_| phi.abs() < w) {
                    let ds = (1.0 - phi.abs() / w) / w * dv;
                    slab.surface.push((nearest(&(c - n * phi)) as usize, ds, n));
                }
            }
            slab
        })
        .collect();
    // Pass 2: Γ_i = −Σ_{faces f of ∂D_i} F_f n_f A_f over faces between sub-cells of two owners.
    let (fraction, owner): (Vec<f64>, Vec<u32>) = slabs
        .iter()
        .flat_map(|s| s.fraction.iter().copied().zip(s.owner.iter().copied()))
        .unzip();
    let area = [d[1] * d[2], d[0] * d[2], d[0] * d[1]];
    // A face with a fraction on one side and no owner on the other (more than 2δ outside) means
    // that φ jumped across the layer: the first such face in grid order is reported.
    let fluxes: Vec<Result<Fluxes, [usize; 3]>> = (0..grid.counts[2])
        .into_par_iter()
        .map(|iz| {
            let mut out = Vec::new();
            for l in 0..layer {
                let idx = [l % grid.counts[0], l / grid.counts[0], iz];
                let a = iz * layer + l;
                for k in 0..3 {
                    if idx[k] + 1 >= grid.counts[k] {
                        continue;
                    }
                    let b = a + [1, grid.counts[0], layer][k];
                    let face = 0.5 * (fraction[a] + fraction[b]);
                    if owner[a] != owner[b] && face > 0.0 {
                        if owner[a] == NONE || owner[b] == NONE {
                            return Err(idx);
                        }
                        out.push((owner[a], k, -face * area[k]));
                        out.push((owner[b], k, face * area[k]));
                    }
                }
            }
            Ok(out)
        })
        .collect();
    let fluxes: Vec<Fluxes> = fluxes
        .into_iter()
        .collect::<Result<_, _>>()
        .map_err(|idx| VolumeError::DistanceJump {
            point: grid.centre(idx).as_slice().to_vec(),
        })?;
    let mut out = VoronoiCells {
        volumes: vec![0.0; points.len()],
        boundary: vec![Point::zeros(); points.len()],
        boundary_measure: vec![0.0; points.len()],
        crack_faces: Vec::new(),
    };
    for (&f, &o) in fraction.iter().zip(&owner) {
        if f > 0.0 {
            out.volumes[o as usize] += f * dv;
        }
    }
    for &(i, k, g) in fluxes.iter().flatten() {
        out.boundary[i as usize][k] += g;
    }
    for &(i, ds, _) in slabs.iter().flat_map(|s| &s.surface) {
        out.boundary_measure[i] += ds;
    }
    Ok(out)
}

/// The boundary fluxes `(owner, axis, F_f n_f A_f)` of one slab's faces.
type Fluxes = Vec<(u32, usize, f64)>;

/// Owner of a sub-cell too far outside to matter.
const NONE: u32 = u32::MAX;

/// The background grid: `counts[k]` sub-cells of size `step[k]` from `origin`.
struct Grid {
    origin: Point<3>,
    step: Point<3>,
    counts: [usize; 3],
}

impl Grid {
    /// Steps `δ_k = L_k / ⌈L_k / δ⌉ ≤ δ` that tile the box exactly, plus two layers outside.
    fn new(bbox: &crate::geometry::Aabb<3>, delta: f64) -> Result<Self, VolumeError> {
        let extent = bbox.extent();
        let inner: [f64; 3] = std::array::from_fn(|k| (extent[k] / delta).ceil().max(1.0));
        let cells = inner.iter().map(|n| n + 4.0).product::<f64>();
        if cells.is_nan() || cells > MAX_SUBCELLS {
            return Err(VolumeError::TooManySubcells { cells });
        }
        let step = Point::<3>::from_fn(|k, _| extent[k] / inner[k]);
        Ok(Self {
            origin: bbox.min - step * 2.0,
            step,
            counts: std::array::from_fn(|k| inner[k] as usize + 4),
        })
    }

    /// Centre of sub-cell `idx`.
    fn centre(&self, idx: [usize; 3]) -> Point<3> {
        Point::from_fn(|k, _| self.origin[k] + (idx[k] as f64 + 0.5) * self.step[k])
    }
}

/// One `z`-slab of sub-cells: fractions and owners in grid order, surface contributions.
struct Slab {
    fraction: Vec<f64>,
    owner: Vec<u32>,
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
