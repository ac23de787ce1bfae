//! The unclipped Voronoi cell of one node in 2D: a square cut by the bisectors of its stencil.

use crate::neighbours::Neighbours;
use crate::Point;

/// 2D cross product `a × b = a_x b_y − a_y b_x`.
pub(super) fn cross(a: &Point<2>, b: &Point<2>) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Stencil radius `ρ_i = max_{j ∈ N(i)} |x_j − x_i|` (0 without neighbours).
///
/// For a uniform search radius `H`, every node outside the stencil is at distance `≥ H > ρ_i`,
/// so `ρ_i` is a safe stand-in for `H` in the certification of the cell.
pub(super) fn stencil_radius<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    i: usize,
) -> f64 {
    neighbours
        .neighbours(i)
        .iter()
        .map(|&j| (points[j as usize] - points[i]).norm())
        .fold(0.0, f64::max)
}

/// `ρ = max_i ρ_i`, the longest pair of the stencil set: the half-width of every node's square
/// in the uniform-reach construction.
pub(super) fn largest_stencil_radius<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
) -> f64 {
    use rayon::prelude::*;
    (0..points.len())
        .into_par_iter()
        .map(|i| stencil_radius(points, neighbours, i))
        .reduce(|| 0.0, f64::max)
}

/// The cell `{y ∈ Q : |y − x_i| ≤ |y − x_j| ∀ j ∈ N(i)}` as a counter-clockwise convex polygon
/// in coordinates relative to `x_i`, where `Q` is the square of half-width `half_width` centred
/// on `x_i`.
///
/// Each bisector is the half-plane `y·e ≤ |e|²/2` with `e = x_j − x_i`, applied by one
/// Sutherland–Hodgman pass; neighbours are taken nearest first, and a half-plane whose line is
/// farther from `x_i` (`|e|/2`) than every current vertex is skipped.
pub(super) fn bisector_cell(
    points: &[Point<2>],
    neighbours: &Neighbours,
    i: usize,
    half_width: f64,
) -> Vec<Point<2>> {
    let w = half_width;
    let mut poly = vec![
        Point::from([-w, -w]),
        Point::from([w, -w]),
        Point::from([w, w]),
        Point::from([-w, w]),
    ];
    let mut offsets: Vec<Point<2>> = neighbours
        .neighbours(i)
        .iter()
        .map(|&j| points[j as usize] - points[i])
        .collect();
    offsets.sort_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()));
    let mut reach2 = 2.0 * w * w;
    let mut next = Vec::with_capacity(16);
    for e in &offsets {
        let e2 = e.norm_squared();
        if 0.25 * e2 >= reach2 {
            break; // offsets are sorted: no later bisector can cut either
        }
        clip_half_plane(&poly, e, 0.5 * e2, &mut next);
        std::mem::swap(&mut poly, &mut next);
        reach2 = poly.iter().map(|v| v.norm_squared()).fold(0.0, f64::max);
    }
    poly
}

/// One Sutherland–Hodgman pass: keeps `{y : y·e ≤ c}` of the convex polygon `poly`.
pub(super) fn clip_half_plane(poly: &[Point<2>], e: &Point<2>, c: f64, out: &mut Vec<Point<2>>) {
    out.clear();
    let m = poly.len();
    for k in 0..m {
        let (p, q) = (poly[k], poly[(k + 1) % m]);
        let (gp, gq) = (p.dot(e) - c, q.dot(e) - c);
        if gp <= 0.0 {
            out.push(p);
        }
        if (gp < 0.0 && gq > 0.0) || (gp > 0.0 && gq < 0.0) {
            out.push(p + (q - p) * (gp / (gp - gq)));
        }
    }
}

/// Shoelace area `½ Σ_k p_k × p_{k+1}` of a closed polygon (positive when counter-clockwise).
pub(super) fn polygon_area(poly: &[Point<2>]) -> f64 {
    let m = poly.len();
    0.5 * (0..m)
        .map(|k| cross(&poly[k], &poly[(k + 1) % m]))
        .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_cell_is_the_unit_square() {
        // 3×3 lattice of step 1, node 4 in the middle, full stencil.
        let points: Vec<Point<2>> = (0..9)
            .map(|k| Point::from([(k % 3) as f64, (k / 3) as f64]))
            .collect();
        let nb = crate::neighbours::brute_force(&points, 1.5);
        let cell = bisector_cell(&points, &nb, 4, stencil_radius(&points, &nb, 4));
        assert!((polygon_area(&cell) - 1.0).abs() < 1e-15);
        assert!(cell
            .iter()
            .all(|v| (v.abs() - Point::from([0.5, 0.5])).amax() < 1e-15));
    }
}
