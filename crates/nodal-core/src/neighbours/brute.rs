//! The `O(N²)` reference searches every fast search is tested against.

use super::predicate::{pair_radius_squared, within};
use super::Neighbours;
use crate::Point;

/// All pairs with `|x_j − x_i|² < H²`, `j ≠ i`, by testing every pair: `O(N²)`.
///
/// This is the reference: deliberately the simplest loop, independent of the row driver used by
/// the fast searches. It never fails; a non-positive or NaN radius or a non-finite point simply
/// yields no pairs for the affected nodes, because the predicate is false.
///
/// # Panics
/// If `points.len() > u32::MAX` (which would take ~10¹⁹ distance evaluations anyway; the
/// checked entry point is [`find_neighbours`](super::find_neighbours)).
pub fn brute_force<const D: usize>(points: &[Point<D>], radius: f64) -> Neighbours {
    let r2 = radius * radius;
    brute_force_by(points, |_, _| r2)
}

/// All pairs with `|x_j − x_i|² < ((H_i + H_j)/2)²`, `j ≠ i`, by testing every pair: `O(N²)`;
/// the reference for [`find_neighbours_variable`](super::find_neighbours_variable).
///
/// Radii missing for some nodes (`radii` shorter than `points`) count as NaN, i.e. those nodes
/// get no neighbours.
///
/// # Panics
/// If `points.len() > u32::MAX`, as [`brute_force`].
pub fn brute_force_variable<const D: usize>(points: &[Point<D>], radii: &[f64]) -> Neighbours {
    let h = |i: usize| radii.get(i).copied().unwrap_or(f64::NAN);
    brute_force_by(points, |i, j| pair_radius_squared(h(i), h(j)))
}

/// The double loop, with the squared pair support `r2(i, j)`.
fn brute_force_by<const D: usize>(
    points: &[Point<D>],
    r2: impl Fn(usize, usize) -> f64,
) -> Neighbours {
    let mut offsets = Vec::with_capacity(points.len() + 1);
    offsets.push(0);
    let mut indices = Vec::new();
    for (i, xi) in points.iter().enumerate() {
        for (j, xj) in points.iter().enumerate() {
            if j != i && within(xi, xj, r2(i, j)) {
                indices.push(u32::try_from(j).expect("more than u32::MAX points"));
            }
        }
        offsets.push(indices.len());
    }
    Neighbours::from_parts_unchecked(offsets, indices)
}

/// The row of node `i` by a linear scan, for the `BruteForce` method of the row driver.
pub(crate) fn brute_row<const D: usize>(
    points: &[Point<D>],
    r2: f64,
    i: usize,
    out: &mut Vec<u32>,
) {
    let xi = &points[i];
    out.extend(
        points
            .iter()
            .enumerate()
            .filter(|&(j, xj)| j != i && within(xi, xj, r2))
            .map(|(j, _)| j as u32),
    );
}
