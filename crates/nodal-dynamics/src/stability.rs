//! The stable time step of the hourglass control: a bound on its highest frequency.
//!
//! The one-sided hourglass energy `E_hg = ½ Σ_i G_i Σ_j w_ij |r_ij|²`, `r_ij = (x_j − x_i) − F_i ΔX_ij`,
//! `F_i = I + Σ_l (x_l − x_i) ⊗ a_il` (linearised, as in the total-Lagrangian formulation), is
//! quadratic in the positions and acts on each component alike:
//! `r_ij = Σ_k β_ij,k x_k` with the scalar coefficients
//! `β_ij = (e_j − e_i) − Σ_l c_ijl (e_l − e_i)`, `c_ijl = a_il · ΔX_ij`,
//! so its stiffness is `K = Σ_i G_i Σ_j w_ij β_ij β_ijᵀ` (times the identity of `ℝᴰ`). Its
//! frequencies `ω²`, the eigenvalues of `M⁻¹ K`, are bounded by Gershgorin's theorem:
//!
//! `ω_hg² ≤ max_k (1/m_k) Σ_i G_i Σ_j w_ij |β_ij,k| ‖β_ij‖₁`.
//!
//! A chain of springs `k` between masses `m` at spacing `h` has `ω_max = 2√(k/m) = 2c/h`, for
//! which the bound is exact; the same relation turns the bound into the wave speed
//! `c_hg = h ω_hg / 2` of the CFL condition, and since the frequencies of a sum of stiffnesses
//! are bounded by the sum of their squares, the step uses `√(c² + c_hg²)`.
//!
//! The forces use the pair misfit `½ (r_ij^(i) + r_ij^(j))` of both ends' `F`; by convexity its
//! energy is at most that of the one-sided misfits with the weights `(G_i w_ij + G_j w_ji)/2`
//! ([`half_pair_weights`]), so the same bound holds with those weights in place of `G_i w_ij`.

use rayon::prelude::*;

use nodal_core::Point;

/// `√(max_k (1/m_k) Σ_i Σ_j g_ij |β_ij,k| ‖β_ij‖₁)`, the Gershgorin bound of the highest
/// hourglass frequency `ω_hg` (module documentation), for the pairs `(i, j)` of row `i` =
/// `neighbours[offsets[i]..offsets[i + 1]]` with gradient coefficients `a_ij` and hourglass
/// stiffnesses `g_ij = scale × weights[k]` in the same order (`G_i w_ij` for the one-sided
/// misfit; for the pair misfit the [`half_pair_weights`], or the pair stiffnesses `c_ij` with
/// `scale = ½`), reference positions `X_i` and masses `m_i`.
/// Rows are bounded in parallel and scattered in order: the same bits for every thread count.
///
/// # Panics
/// If the lengths disagree.
pub fn hourglass_frequency<const D: usize>(
    reference: &[Point<D>],
    masses: &[f64],
    offsets: &[usize],
    neighbours: &[u32],
    gradient: &[Point<D>],
    weights: &[f64],
    scale: f64,
) -> f64 {
    let n = reference.len();
    assert_eq!(masses.len(), n, "masses");
    assert_eq!(offsets.len(), n + 1, "offsets");
    assert_eq!(gradient.len(), neighbours.len(), "gradient coefficients");
    assert_eq!(weights.len(), neighbours.len(), "hourglass weights");
    // Per row i: Σ_j w_ij |β_ij,k| ‖β_ij‖₁ for k = i, then for k = the neighbours of i.
    let rows: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let range = offsets[i]..offsets[i + 1];
            let (row, a) = (&neighbours[range.clone()], &gradient[range.clone()]);
            let mut sums = vec![0.0; row.len() + 1];
            let mut beta = vec![0.0; row.len() + 1];
            for (m, (&j, w)) in row.iter().zip(&weights[range]).enumerate() {
                let offset = reference[j as usize] - reference[i];
                beta[0] = -1.0;
                for (l, a_il) in a.iter().enumerate() {
                    let c = a_il.dot(&offset);
                    beta[l + 1] = -c;
                    beta[0] += c;
                }
                beta[m + 1] += 1.0;
                let norm: f64 = beta.iter().map(|b| b.abs()).sum();
                let w = scale * w;
                for (s, b) in sums.iter_mut().zip(&beta) {
                    *s += w * b.abs() * norm;
                }
            }
            sums
        })
        .collect();
    let mut totals = vec![0.0; n];
    for (i, sums) in rows.iter().enumerate() {
        totals[i] += sums[0];
        for (&k, s) in neighbours[offsets[i]..offsets[i + 1]]
            .iter()
            .zip(&sums[1..])
        {
            totals[k as usize] += s;
        }
    }
    let bound = totals
        .iter()
        .zip(masses)
        .map(|(s, m)| s / m)
        .fold(0.0, f64::max);
    bound.sqrt()
}

/// `c_ij / 2 = (G_i w_ij + G_j w_ji) / 2` on every pair of row `i` =
/// `neighbours[offsets[i]..offsets[i + 1]]`, given `(w_ij, w_ji)` in the same order and the
/// moduli `G_i`: the stiffnesses under which [`hourglass_frequency`] bounds the control on the
/// pair misfit `r_ij = ½ (r_ij^(i) + r_ij^(j))` of the forces' energy, whose stiffness is at
/// most, by convexity of `|·|²`, that of the one-sided misfits `r_ij^(i) = Δx − F_i ΔX_ij`
/// with these stiffnesses.
pub fn half_pair_weights(
    offsets: &[usize],
    neighbours: &[u32],
    weights: &[(f64, f64)],
    moduli: &[f64],
) -> Vec<f64> {
    (0..offsets.len() - 1)
        .flat_map(|i| {
            let range = offsets[i]..offsets[i + 1];
            neighbours[range.clone()].iter().zip(&weights[range]).map(
                move |(&j, &(w, w_reverse))| 0.5 * (moduli[i] * w + moduli[j as usize] * w_reverse),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A periodic chain of `n` unit masses at unit spacing, springs `w` between neighbours and
    /// no gradient (`a = 0`, so `β_ij = e_j − e_i`): `ω_max² = 4 · 2w G` (each directed pair
    /// counts once, the two directions of a spring twice), the bound is exact.
    #[test]
    fn the_bound_is_exact_on_a_chain_of_springs() {
        let n = 8;
        let reference: Vec<Point<1>> = (0..n).map(|i| Point::<1>::new(i as f64)).collect();
        let offsets: Vec<usize> = (0..=n).map(|i| 2 * i).collect();
        let neighbours: Vec<u32> = (0..n)
            .flat_map(|i| [(i + n - 1) % n, (i + 1) % n])
            .map(|j| j as u32)
            .collect();
        let gradient = vec![Point::<1>::zeros(); 2 * n];
        let (w, modulus) = (0.3, 2.0);
        let omega = hourglass_frequency(
            &reference,
            &vec![1.0; n],
            &offsets,
            &neighbours,
            &gradient,
            &vec![modulus; 2 * n],
            w,
        );
        assert!((omega * omega - 8.0 * w * modulus).abs() < 1e-12);
    }
}
