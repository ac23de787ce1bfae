//! The pair predicates and the input checks shared by every search.
//!
//! Every search method evaluates exactly the same floating-point expressions, so that all of
//! them agree with [`brute_force`](super::brute_force) bit for bit, ties included (points at
//! exactly distance `H` on a lattice are *not* neighbours on every path):
//!
//! * uniform support: `j ∈ N(i) ⇔ j ≠ i ∧ |x_j − x_i|² < H²`, evaluated as
//!   `(x_j − x_i).norm_squared() < r2` with `r2 = H·H`;
//! * variable support: `j ∈ N(i) ⇔ j ≠ i ∧ |x_j − x_i|² < ((H_i + H_j)/2)²`.
//!
//! Both are symmetric in floating point: `x_i − x_j` is the exact negation of `x_j − x_i`,
//! and `H_i + H_j = H_j + H_i`.

use super::NeighbourError;
use crate::Point;

/// `|b − a|² < r2`: the uniform-support predicate, with `r2 = H·H` precomputed.
#[inline(always)]
pub(crate) fn within<const D: usize>(a: &Point<D>, b: &Point<D>, r2: f64) -> bool {
    (b - a).norm_squared() < r2
}

/// `((H_i + H_j)/2)²`: the squared support of a pair under variable support.
#[inline(always)]
pub(crate) fn pair_radius_squared(hi: f64, hj: f64) -> f64 {
    let h = (hi + hj) * 0.5;
    h * h
}

/// Checks that `H` is finite and `> 0`; returns `H²`.
pub(crate) fn check_radius(radius: f64) -> Result<f64, NeighbourError> {
    if radius.is_finite() && radius > 0.0 {
        Ok(radius * radius)
    } else {
        Err(NeighbourError::InvalidRadius(radius))
    }
}

/// Checks every `H_i` (finite, `> 0`) and the count; returns `max_i H_i` (0 for no nodes).
pub(crate) fn check_radii(points: usize, radii: &[f64]) -> Result<f64, NeighbourError> {
    if radii.len() != points {
        return Err(NeighbourError::RadiusCount {
            points,
            radii: radii.len(),
        });
    }
    let mut max = 0.0_f64;
    for (index, &radius) in radii.iter().enumerate() {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(NeighbourError::InvalidNodeRadius { index, radius });
        }
        max = max.max(radius);
    }
    Ok(max)
}

/// Checks that the cloud is addressable with `u32` indices and that every coordinate is finite.
pub(crate) fn check_points<const D: usize>(points: &[Point<D>]) -> Result<(), NeighbourError> {
    if u32::try_from(points.len()).is_err() {
        return Err(NeighbourError::TooManyNodes(points.len()));
    }
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(index) => Err(NeighbourError::NonFinitePoint {
            index,
            coordinates: points[index].iter().copied().collect(),
        }),
        None => Ok(()),
    }
}
