//! Rigid-body modes left free by displacement constraints.

use nalgebra::DMatrix;
use nodal_core::Point;

/// Relative singular-value threshold below which a rigid mode counts as unconstrained.
const RANK_TOLERANCE: f64 = 1e-8;

/// The rigid modes of `R^D` evaluated at `x`, component `c`: `D` translations `e_a`, then the
/// rotations (2D: `(−y, x)`; 3D: `e_a × x`).
fn modes<const D: usize>(x: &Point<D>, c: usize) -> Vec<f64> {
    let mut row: Vec<f64> = (0..D).map(|a| f64::from(u8::from(a == c))).collect();
    if D == 2 {
        row.push(if c == 0 { -x[1] } else { x[0] });
    } else {
        // (e_a × x)_c = ε_{c a b} x_b.
        for a in 0..3 {
            row.push(match (a + 3 - c) % 3 {
                0 => 0.0,
                1 => x[3 - a - c],
                _ => -x[3 - a - c],
            });
        }
    }
    row
}

/// Number of rigid modes (`D(D + 1)/2`) that vanish on no constrained component: the nullity of
/// `R`, `R_{(x, c), m} = r_m(x)_c` over the constraints `(x, c)`, with coordinates centred and
/// scaled to unit size, by SVD with relative threshold `1e-8`.
pub(crate) fn free_rigid_modes<const D: usize>(constraints: &[(Point<D>, usize)]) -> usize {
    let count = D * (D + 1) / 2;
    if constraints.is_empty() {
        return count;
    }
    let centre = constraints.iter().map(|(x, _)| x).sum::<Point<D>>() / constraints.len() as f64;
    let size = constraints
        .iter()
        .map(|(x, _)| (x - centre).norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let rows: Vec<Vec<f64>> = constraints
        .iter()
        .map(|(x, c)| modes(&((x - centre) / size), *c))
        .collect();
    let r = DMatrix::from_fn(rows.len(), count, |a, b| rows[a][b]);
    let singular = r.svd(false, false).singular_values;
    let largest = singular.max();
    let rank = singular
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * largest)
        .count();
    count - rank
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_in_3d_are_cross_products() {
        let x = Point::<3>::from([0.3, -0.7, 1.1]);
        for a in 0..3 {
            let e = Point::<3>::from_fn(|k, _| f64::from(u8::from(k == a)));
            let r = e.cross(&x);
            for c in 0..3 {
                assert_eq!(modes(&x, c)[3 + a], r[c], "a = {a}, c = {c}");
            }
        }
    }

    #[test]
    fn counts_free_modes() {
        let p = |x: f64, y: f64| Point::<2>::from([x, y]);
        assert_eq!(free_rigid_modes::<2>(&[]), 3);
        assert_eq!(free_rigid_modes(&[(p(0.0, 0.0), 0), (p(0.0, 0.0), 1)]), 1);
        let line_x: Vec<_> = (0..5).map(|k| (p(0.0, k as f64), 0)).collect();
        assert_eq!(free_rigid_modes(&line_x), 1);
        let clamped: Vec<_> = (0..5)
            .flat_map(|k| [(p(0.0, k as f64), 0), (p(0.0, k as f64), 1)])
            .collect();
        assert_eq!(free_rigid_modes(&clamped), 0);
    }
}
