//! Boundary terms carried by nodes: `Γ_j` from the clipped cells, fixed to the precondition.

use super::{fix_boundary_weights, precondition_gap, PreconditionGap, VolumeError};
use crate::Point;

/// Boundary terms at nodes that satisfy the geometric precondition, and its gap before the fix.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeBoundary<const D: usize> {
    /// `Γ'_j = s'_j n_j` per node (zero where the cell does not touch `∂Ω`).
    pub terms: Vec<Point<D>>,
    /// The gap of the unfixed terms.
    pub gap_before: PreconditionGap,
    /// The gap after the fix.
    pub gap_after: PreconditionGap,
}

/// Writes the cell terms as `Γ_j = s_j n_j` with `s_j = |Γ_j|`, `n_j = Γ_j / s_j` on the nodes
/// with `Γ_j ≠ 0`, and applies [`fix_boundary_weights`] so that `Σ_j Γ'_j = 0` and
/// `Σ_j Γ'_j ⊗ x_j = V I` for the total volume `V` of the chosen nodal volumes.
///
/// # Errors
/// Those of [`fix_boundary_weights`].
pub fn node_boundary_terms<const D: usize>(
    points: &[Point<D>],
    cell_terms: &[Point<D>],
    total_volume: f64,
) -> Result<NodeBoundary<D>, VolumeError> {
    let nodes: Vec<usize> = (0..points.len())
        .filter(|&j| cell_terms[j].norm() > 0.0)
        .collect();
    let positions: Vec<Point<D>> = nodes.iter().map(|&j| points[j]).collect();
    let measures: Vec<f64> = nodes.iter().map(|&j| cell_terms[j].norm()).collect();
    let normals: Vec<Point<D>> = nodes
        .iter()
        .map(|&j| cell_terms[j] / cell_terms[j].norm())
        .collect();
    let gap_before = precondition_gap(&positions, &measures, &normals, total_volume)?;
    let fixed = fix_boundary_weights(&positions, &measures, &normals, total_volume)?;
    let gap_after = precondition_gap(&positions, &fixed, &normals, total_volume)?;
    let mut terms = vec![Point::<D>::zeros(); points.len()];
    for ((&j, s), n) in nodes.iter().zip(&fixed).zip(&normals) {
        terms[j] = n * *s;
    }
    Ok(NodeBoundary {
        terms,
        gap_before,
        gap_after,
    })
}
