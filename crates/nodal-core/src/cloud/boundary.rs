//! Nodes sampled on the boundary ∂Ω of an implicit domain, for fitted clouds.

use rayon::prelude::*;

use super::hash::SpatialHash;
use super::{CloudError, Lattice};
use crate::geometry::Sdf;
use crate::Point;

/// Smallest distance between two boundary nodes, as a fraction of `h`.
///
/// Candidates come from a lattice of step `h/2`; with a threshold between `h/√2` and `h`, the
/// greedy thinning keeps every other candidate on a flat face aligned with the lattice, i.e. a
/// node every `h`, and in 3D a square sub-lattice of step `h` on axis-aligned faces.
const MIN_DISTANCE_FACTOR: f64 = 0.8;

/// Newton projection steps onto the zero level set.
const PROJECTION_STEPS: usize = 8;

/// Nodes on ∂Ω at spacing ≈ `h`.
///
/// 1. The domain's feature points (corners) that lie on ∂Ω come first.
/// 2. Candidates: sites of a lattice of step `h/2` over the bounding box (grown by `h`) within
///    the band `|φ| < h/2`, each projected onto `φ = 0` by Newton steps
///    `x ← x − φ(x) ∇φ(x) / |∇φ(x)|²`; a candidate that does not reach `|φ| ≤ 1e-10 h` (at a
///    re-entrant corner, say) is dropped.
/// 3. Greedy thinning in that order: a point is kept if no kept point lies within `0.8 h`.
///
/// The result is deterministic (the candidate order is the lattice order, whatever the thread
/// count).
pub fn sample_boundary<const D: usize>(
    domain: &dyn Sdf<D>,
    spacing: f64,
) -> Result<Vec<Point<D>>, CloudError> {
    let h = spacing;
    let tolerance = 1e-10 * h;
    let bbox = domain.bounding_box().expanded(h);
    let candidates = Lattice::centred(&bbox, 0.5 * h, true)?;
    let projected: Vec<Point<D>> = (0..candidates.site_count())
        .into_par_iter()
        .filter_map(|l| {
            let x = candidates.site(l);
            (domain.distance(&x).abs() < 0.5 * h)
                .then(|| project(domain, x, tolerance))
                .flatten()
        })
        .collect();
    let features = domain
        .feature_points()
        .into_iter()
        .filter(|x| domain.distance(x).abs() <= tolerance);
    Ok(thin(features.chain(projected), MIN_DISTANCE_FACTOR * h))
}

/// Newton projection onto the zero level set; `None` if it does not converge.
fn project<const D: usize>(domain: &dyn Sdf<D>, x: Point<D>, tolerance: f64) -> Option<Point<D>> {
    project_to_level(domain, x, 0.0, tolerance)
}

/// Newton projection onto the level set `φ = level`, `x ← x − (φ(x) − level) ∇φ(x) / |∇φ(x)|²`
/// (at most 8 steps), stopped when `|φ(x) − level| ≤ tolerance`; `None` if it does not get
/// there (a vanishing gradient, a re-entrant corner).
pub(crate) fn project_to_level<const D: usize>(
    domain: &dyn Sdf<D>,
    mut x: Point<D>,
    level: f64,
    tolerance: f64,
) -> Option<Point<D>> {
    for _ in 0..PROJECTION_STEPS {
        let phi = domain.distance(&x) - level;
        if phi.abs() <= tolerance {
            return Some(x);
        }
        let g = domain.gradient(&x);
        let g2 = g.norm_squared();
        if !(g2.is_finite() && g2 > 0.0) {
            return None;
        }
        x -= g * (phi / g2);
    }
    ((domain.distance(&x) - level).abs() <= tolerance).then_some(x)
}

/// Greedy thinning: keeps, in order, the points at distance ≥ `radius` from all kept ones.
fn thin<const D: usize>(points: impl Iterator<Item = Point<D>>, radius: f64) -> Vec<Point<D>> {
    let mut kept = SpatialHash::new(radius);
    for x in points {
        if kept.is_clear(&x) {
            kept.insert(x);
        }
    }
    kept.into_points()
}
