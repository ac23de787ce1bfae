//! The visibility criterion: pairs that see each other only through a crack are not neighbours.

use super::Neighbours;
use crate::geometry::Crack;
use crate::Point;

/// `neighbours` without the pairs `(i, j)` whose segment `[x_i, x_j]` properly crosses one of
/// the `cracks` ([`Crack::crosses`]): the visibility criterion of meshless fracture
/// (Belytschko, Lu & Gu, 1994), which makes the crack a slit that no stencil reaches across.
///
/// Each unordered pair is decided once, with its lower index first, so the result is symmetric
/// bit for bit; rows stay ascending. Cost `O(P · #cracks)` for `P` pairs.
///
/// # Panics
/// If `points` has fewer entries than `neighbours` has nodes.
pub fn remove_hidden_pairs(
    points: &[Point<2>],
    neighbours: &Neighbours,
    cracks: &[Crack],
) -> Neighbours {
    let hidden = |i: usize, j: usize| {
        let (a, b) = (i.min(j), i.max(j));
        cracks.iter().any(|c| c.crosses(&points[a], &points[b]))
    };
    let n = neighbours.node_count();
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    let mut indices = Vec::with_capacity(neighbours.pair_count());
    for i in 0..n {
        indices.extend(
            neighbours
                .neighbours(i)
                .iter()
                .filter(|&&j| !hidden(i, j as usize)),
        );
        offsets.push(indices.len());
    }
    Neighbours::from_parts_unchecked(offsets, indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::brute_force;

    /// The `O(N²)` reference: all pairs within `radius` that no crack separates.
    fn brute_visible(points: &[Point<2>], radius: f64, cracks: &[Crack]) -> Vec<Vec<u32>> {
        (0..points.len())
            .map(|i| {
                (0..points.len())
                    .filter(|&j| {
                        j != i
                            && (points[j] - points[i]).norm_squared() < radius * radius
                            && !cracks
                                .iter()
                                .any(|c| c.crosses(&points[i.min(j)], &points[i.max(j)]))
                    })
                    .map(|j| j as u32)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_and_stays_symmetric() {
        // A jittered 12×12 lattice (deterministic hash jitter) with two cracks.
        let points: Vec<Point<2>> = (0..144)
            .map(|k| {
                let (a, b) = ((k % 12) as f64, (k / 12) as f64);
                let jx = ((k * 7919 % 101) as f64 / 101.0 - 0.5) * 0.4;
                let jy = ((k * 104_729 % 97) as f64 / 97.0 - 0.5) * 0.4;
                Point::from([(a + jx) / 11.0, (b + jy) / 11.0])
            })
            .collect();
        let cracks = [
            Crack::new(Point::from([0.3, 0.52]), Point::from([0.7, 0.5])),
            Crack::new(Point::from([0.1, 0.1]), Point::from([0.2, 0.4])),
        ];
        let radius = 2.6 / 11.0;
        let all = brute_force(&points, radius);
        let visible = remove_hidden_pairs(&points, &all, &cracks);
        assert!(visible.is_symmetric());
        assert!(visible.pair_count() < all.pair_count());
        let reference = brute_visible(&points, radius, &cracks);
        for (i, row) in reference.iter().enumerate() {
            assert_eq!(visible.neighbours(i), row.as_slice(), "node {i}");
        }
        assert_eq!(remove_hidden_pairs(&points, &all, &[]), all);
    }
}
