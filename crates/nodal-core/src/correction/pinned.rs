//! The common first step of every solve of `S μ = −C`, fitted or embedded, exact or approximate:
//! check that the gradient is linearly consistent and pin `D + 1` nodes in general position per
//! body, which removes the affine null space of `S`.

use super::CorrectionError;
use crate::neighbours::{Bodies, Neighbours};
use crate::operator::Gradient;
use crate::Point;

/// `D + 1` nodes in general position in every body ([`Bodies`]): in each, its lowest node, the
/// node of the body farthest from it, then repeatedly the node of the body farthest from the
/// affine hull of those chosen. Bodies in ascending order, so a connected cloud pins the same
/// nodes, in the same order, as a choice over the whole cloud.
///
/// # Errors
/// [`CorrectionError::Degenerate`] naming the first body with fewer than `D + 1` nodes, or
/// with all its nodes on one line / plane (also for an empty cloud, as body 0 of 0 nodes).
pub(crate) fn pinned_nodes<const D: usize>(
    points: &[Point<D>],
    bodies: &Bodies,
) -> Result<Vec<usize>, CorrectionError> {
    if points.is_empty() {
        return Err(CorrectionError::Degenerate {
            body: 0,
            nodes: 0,
            needed: D + 1,
        });
    }
    let mut pinned = Vec::with_capacity(bodies.count * (D + 1));
    for (body, members) in bodies.members().iter().enumerate() {
        let degenerate = CorrectionError::Degenerate {
            body,
            nodes: members.len(),
            needed: D + 1,
        };
        pinned.extend(body_pinned_nodes(points, members).ok_or(degenerate)?);
    }
    Ok(pinned)
}

/// `D + 1` nodes of `members` (ascending, not empty) in general position, or `None` if the
/// farthest node from the affine hull of those chosen is within `1e-8 ×` the body's extent.
fn body_pinned_nodes<const D: usize>(points: &[Point<D>], members: &[usize]) -> Option<Vec<usize>> {
    let mut chosen = vec![members[0]];
    let origin = points[members[0]];
    let scale = members
        .iter()
        .map(|&k| (points[k] - origin).norm())
        .fold(0.0, f64::max);
    while chosen.len() < D + 1 {
        let basis: Vec<Point<D>> = {
            let mut b: Vec<Point<D>> = Vec::new();
            for &c in &chosen[1..] {
                let mut v = points[c] - origin;
                for e in &b {
                    v -= e * e.dot(&v);
                }
                b.push(v.normalize());
            }
            b
        };
        let distance = |p: &Point<D>| {
            let mut v = p - origin;
            for e in &basis {
                v -= e * e.dot(&v);
            }
            v.norm()
        };
        let (best, far) =
            members
                .iter()
                .map(|&k| (k, distance(&points[k])))
                .fold(
                    (members[0], 0.0),
                    |acc, x| if x.1 > acc.1 { x } else { acc },
                );
        if far.is_nan() || far <= 1e-8 * scale {
            return None;
        }
        chosen.push(best);
    }
    Some(chosen)
}

/// Checks that `gradient` is linearly consistent (`consistency_errors ≤ 1e-8`), then numbers the
/// nodes with the `D + 1` pinned nodes per body of [`pinned_nodes`] removed (`None` for a pinned
/// node): the common first step of every solve of `S μ = −C`, fitted or embedded, exact or
/// approximate.
pub(crate) fn reduced_numbering<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    gradient: &Gradient<D>,
) -> Result<Vec<Option<usize>>, CorrectionError> {
    if let Some((node, error)) = gradient
        .consistency_errors(neighbours, points)
        .into_iter()
        .enumerate()
        .find(|(_, e)| e.is_nan() || *e > 1e-8)
    {
        return Err(CorrectionError::NotLinearlyConsistent { node, error });
    }
    let mut is_pinned = vec![false; points.len()];
    for k in pinned_nodes(points, &Bodies::new(neighbours))? {
        is_pinned[k] = true;
    }
    let mut next = 0;
    Ok(is_pinned
        .iter()
        .map(|&pinned| {
            (!pinned).then(|| {
                next += 1;
                next - 1
            })
        })
        .collect())
}
