//! Boundary terms carried by nodes: `Γ_j` from the clipped cells, fixed to the precondition.

use super::{body_precondition_gap, fix_body_boundary_weights, PreconditionGap, VolumeError};
use crate::neighbours::Bodies;
use crate::Point;

/// Boundary terms at nodes that satisfy the geometric precondition, and its gap before the fix.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeBoundary<const D: usize> {
    /// `Γ'_j = s'_j n_j` per node (zero where the cell does not touch `∂Ω`).
    pub terms: Vec<Point<D>>,
    /// The gap of the unfixed terms (worst body).
    pub gap_before: PreconditionGap,
    /// The gap after the fix (worst body).
    pub gap_after: PreconditionGap,
}

/// Writes the cell terms as `Γ_j = s_j n_j` with `s_j = |Γ_j|`, `n_j = Γ_j / s_j` on the nodes
/// with `Γ_j ≠ 0`, and applies [`fix_body_boundary_weights`] so that on every body `B_k`
/// (`bodies`), `Σ_{j∈B_k} Γ'_j = 0` and `Σ_{j∈B_k} Γ'_j ⊗ x_j = V_k I`, `V_k = Σ_{i∈B_k} V_i`
/// the volume of the body for the chosen nodal `volumes`.
///
/// # Errors
/// Those of [`fix_body_boundary_weights`].
///
/// # Panics
/// If `cell_terms`, `volumes` or `bodies` do not hold one entry per point.
pub fn node_boundary_terms<const D: usize>(
    points: &[Point<D>],
    cell_terms: &[Point<D>],
    bodies: &Bodies,
    volumes: &[f64],
) -> Result<NodeBoundary<D>, VolumeError> {
    assert_eq!(cell_terms.len(), points.len(), "cell terms");
    assert_eq!(bodies.of.len(), points.len(), "bodies");
    let body_volumes = bodies.sums(volumes);
    let nodes: Vec<usize> = (0..points.len())
        .filter(|&j| cell_terms[j].norm() > 0.0)
        .collect();
    let positions: Vec<Point<D>> = nodes.iter().map(|&j| points[j]).collect();
    let measures: Vec<f64> = nodes.iter().map(|&j| cell_terms[j].norm()).collect();
    let normals: Vec<Point<D>> = nodes
        .iter()
        .map(|&j| cell_terms[j] / cell_terms[j].norm())
        .collect();
    let point_bodies: Vec<u32> = nodes.iter().map(|&j| bodies.of[j]).collect();
    let gap =
        |s: &[f64]| body_precondition_gap(&positions, s, &normals, &point_bodies, &body_volumes);
    let gap_before = gap(&measures)?;
    let fixed = fix_body_boundary_weights(
        &positions,
        &measures,
        &normals,
        &point_bodies,
        &body_volumes,
    )?;
    let gap_after = gap(&fixed)?;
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
