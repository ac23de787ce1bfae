//! How a node's boundary measure is shared among its boundary points.

use crate::Point;

/// Shares of a node's boundary measure `s_i` among its boundary points:
/// `s_b = s_i c_b / Σ_{b' ∈ B(i)} c_b'`, `c_b = |n_b·e_b|`, `e_b` the unit pair direction
/// (equal shares if every `c_b = 0`).
///
/// **Why.** `s_i = |∂Ω ∩ cell_i|` from the clipped Voronoi cells is exact in 2D and robust on any
/// cloud and in 3D, so `Σ_b s_b = Σ_i s_i = |∂Ω|` whatever the pairs; only the split inside one
/// node is a choice. On lattice axis pairs the lattice rule of `docs/theory.md` §4,
/// `s_b = h^{D−1} |n_b·e_k|`, splits a node's measure in the proportions `|n_b·e_k|`; the rule
/// here keeps those proportions for any direction. It also favours pairs along the normal, whose
/// crossing lies on the part of `∂Ω` nearest to `x_i` (inside `cell_i`), over grazing pairs
/// whose crossing is far away, which keeps the matrix volumes
/// `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)` close to their continuous value and every
/// `s_b ≥ 0`. The vector `Σ_{b∈B(i)} s_b n_b` approximates `Γ_i = ∫_{∂Ω∩cell_i} n dS` only to
/// `O(s_i κ h)` (curvature `κ`); the global fix of the geometric precondition absorbs that.
pub fn node_shares<const D: usize>(
    measure: f64,
    normals: &[Point<D>],
    directions: &[Point<D>],
) -> Vec<f64> {
    let c: Vec<f64> = normals
        .iter()
        .zip(directions)
        .map(|(n, e)| n.dot(e).abs())
        .collect();
    let total: f64 = c.iter().sum();
    if total > 0.0 {
        c.iter().map(|ck| measure * ck / total).collect()
    } else {
        vec![measure / c.len().max(1) as f64; c.len()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_sum_to_the_measure_and_follow_the_cosine() {
        let n = Point::<2>::from([1.0, 0.0]);
        let e1 = Point::<2>::from([1.0, 0.0]);
        let e2 = Point::<2>::from([1.0, 1.0]).normalize();
        let s = node_shares(3.0, &[n, n], &[e1, e2]);
        assert!((s[0] + s[1] - 3.0).abs() < 1e-15);
        assert!((s[0] / s[1] - std::f64::consts::SQRT_2).abs() < 1e-14);
        let tangent = Point::<2>::from([0.0, 1.0]);
        assert_eq!(
            node_shares(2.0, &[n, n], &[tangent, tangent]),
            vec![1.0, 1.0]
        );
    }
}
