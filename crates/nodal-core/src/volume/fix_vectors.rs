//! The geometric precondition on nodal boundary vectors, met by their smallest relative change
//! (`docs/theory.md` §1 and §6).

use nalgebra::SMatrix;

use super::VolumeError;
use crate::Point;

/// Boundary vectors `Γ'_j = Γ_j + δ_j` closest to `Γ_j` that meet the geometric precondition on
/// every body `k`: `Σ_{j∈k} Γ'_j = 0` and `Σ_{j∈k} Γ'_j ⊗ x_j = V_k I` (`(Γ ⊗ x)_{kl} = Γ_k x_l`).
///
/// "Closest" is `min Σ_j |δ_j|² / |Γ_j|`, so a node's vector changes in proportion to its size
/// (interior nodes, `Γ_j = 0`, keep it). With one multiplier `a` for the first constraint and
/// `B` for the second, `δ_j = |Γ_j| (a + B y_j)`, `y_j = x_j − x̄` about the weighted mean
/// `x̄ = Σ |Γ_j| x_j / Σ |Γ_j|`, which decouples them:
/// `a = −Σ Γ_j / Σ |Γ_j|`, `B = (V I − Σ Γ_j ⊗ y_j) M⁻¹`, `M = Σ |Γ_j| y_j ⊗ y_j`.
/// The relative change is thus an affine function of position on each body. Where the vectors
/// come from an affine map of vectors that met the precondition (Nanson's formula under a
/// uniform `F`), they meet it already and nothing changes.
///
/// `bodies[j]` is the body of node `j`, `body_volumes[k] = V_k`.
///
/// # Errors
/// [`VolumeError::LengthMismatch`] if the slices differ in length or a body is
/// `≥ body_volumes.len()`; [`VolumeError::FlatBoundary`] if a body's carriers of a boundary
/// vector lie in a hyperplane (`M` singular), so no change of this form meets it.
pub fn fix_boundary_vectors<const D: usize>(
    positions: &[Point<D>],
    vectors: &[Point<D>],
    bodies: &[u32],
    body_volumes: &[f64],
) -> Result<Vec<Point<D>>, VolumeError> {
    for (what, len) in [
        ("boundary vectors", vectors.len()),
        ("bodies", bodies.len()),
    ] {
        if len != positions.len() {
            return Err(VolumeError::LengthMismatch {
                what,
                len,
                expected: positions.len(),
            });
        }
    }
    if let Some(&k) = bodies.iter().find(|&&k| k as usize >= body_volumes.len()) {
        return Err(VolumeError::LengthMismatch {
            what: "body volumes",
            len: body_volumes.len(),
            expected: k as usize + 1,
        });
    }
    let count = body_volumes.len();
    let weight = |j: usize| vectors[j].norm();
    let mut total_weight = vec![0.0; count];
    let mut weighted_position = vec![Point::<D>::zeros(); count];
    for j in 0..positions.len() {
        let k = bodies[j] as usize;
        total_weight[k] += weight(j);
        weighted_position[k] += positions[j] * weight(j);
    }
    let mean: Vec<Point<D>> = weighted_position
        .iter()
        .zip(&total_weight)
        .map(|(x, w)| if *w > 0.0 { x / *w } else { *x })
        .collect();
    let mut sum = vec![Point::<D>::zeros(); count];
    let mut first_moment = vec![SMatrix::<f64, D, D>::zeros(); count];
    let mut second_moment = vec![SMatrix::<f64, D, D>::zeros(); count];
    for j in 0..positions.len() {
        let k = bodies[j] as usize;
        let y = positions[j] - mean[k];
        sum[k] += vectors[j];
        first_moment[k] += vectors[j] * y.transpose();
        second_moment[k] += y * y.transpose() * weight(j);
    }
    let mut multipliers = Vec::with_capacity(count);
    for k in 0..count {
        let target = SMatrix::<f64, D, D>::identity() * body_volumes[k];
        let inverse = second_moment[k]
            .try_inverse()
            .ok_or(VolumeError::FlatBoundary { body: k })?;
        multipliers.push((
            -sum[k] / total_weight[k],
            (target - first_moment[k]) * inverse,
        ));
    }
    Ok((0..positions.len())
        .map(|j| {
            let k = bodies[j] as usize;
            let (a, b) = &multipliers[k];
            vectors[j] + (a + b * (positions[j] - mean[k])) * weight(j)
        })
        .collect())
}
