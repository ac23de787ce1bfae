//! Boundary terms carried by nodes: `Γ_j` from the clipped cells, fixed to the precondition.

use nalgebra::SMatrix;

use super::{
    body_precondition_gap, fix_body_boundary_weights, CrackFace, PreconditionGap, VolumeError,
};
use crate::neighbours::Bodies;
use crate::Point;

/// Boundary terms at nodes that satisfy the geometric precondition, and its gap before the fix.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeBoundary<const D: usize> {
    /// `Γ'_j` per node (zero where the cell does not touch `∂Ω`), crack faces included.
    pub terms: Vec<Point<D>>,
    /// The crack-face parts of the `Γ'_j`, after the fix, at the centres of their faces.
    pub crack_faces: Vec<CrackFace<D>>,
    /// With crack faces, the matrix volumes `M_j = V_j I − Γᶜ'_j ⊗ (x̄_j − x_j)` of the nodes
    /// (`V_j I` where a node has no crack face); `None` without.
    pub matrix_volumes: Option<Vec<SMatrix<f64, D, D>>>,
    /// The gap of the unfixed terms (worst body).
    pub gap_before: PreconditionGap,
    /// The gap after the fix (worst body).
    pub gap_after: PreconditionGap,
}

/// One weighted normal of the fix: the outer part of node `node`'s term (at `x_j`) or its
/// crack-face part (at the faces' centre `x̄_j`).
struct Part<const D: usize> {
    node: usize,
    crack: bool,
    position: Point<D>,
    term: Point<D>,
}

/// Writes every `Γ_j` as its outer part `Γ_j − Γᶜ_j`, located at the node, plus its crack-face
/// part `Γᶜ_j` of `crack_faces`, located at the centre `x̄_j` of the faces; writes each part as
/// `s n` (`s = |part|`) and applies [`fix_body_boundary_weights`] so that on every body `B_k`
/// (`bodies`), `Σ Γ' = 0` and `Σ Γ' ⊗ x = V_k I` over the parts at their locations,
/// `V_k = Σ_{i∈B_k} V_i` for the chosen nodal `volumes`.
///
/// Locating a crack face on the face matters: the two faces of a crack coincide, so their
/// first moments cancel, while at the nodes beside the crack, `h/2` off it on either side, they
/// would miss `Γᶜ ⊗ (x̄ − x_j)` per node, a gap the fix could only move to other boundaries.
/// The identity that the located parts satisfy is that of extrapolated boundary values,
/// `u(x̄_j) = u_j + ∇_j u·(x̄_j − x_j)`, hence the matrix volumes `M_j` of
/// [`NodeBoundary::matrix_volumes`] (`docs/theory.md` §4 and §7).
///
/// # Errors
/// Those of [`fix_body_boundary_weights`].
///
/// # Panics
/// If `cell_terms`, `volumes` or `bodies` do not hold one entry per point, or a crack face
/// names a node out of range.
pub fn node_boundary_terms<const D: usize>(
    points: &[Point<D>],
    cell_terms: &[Point<D>],
    crack_faces: &[CrackFace<D>],
    bodies: &Bodies,
    volumes: &[f64],
) -> Result<NodeBoundary<D>, VolumeError> {
    assert_eq!(cell_terms.len(), points.len(), "cell terms");
    assert_eq!(bodies.of.len(), points.len(), "bodies");
    let body_volumes = bodies.sums(volumes);
    let mut crack_part = vec![None; points.len()];
    for face in crack_faces {
        crack_part[face.node] = Some(face);
    }
    let mut parts = Vec::new();
    for (j, (x, gamma)) in points.iter().zip(cell_terms).enumerate() {
        let crack = crack_part[j].map_or(Point::<D>::zeros(), |f| f.term);
        let outer = gamma - crack;
        if outer.norm() > 0.0 {
            parts.push(Part {
                node: j,
                crack: false,
                position: *x,
                term: outer,
            });
        }
        if let Some(face) = crack_part[j].filter(|f| f.term.norm() > 0.0) {
            parts.push(Part {
                node: j,
                crack: true,
                position: face.centre,
                term: face.term,
            });
        }
    }
    let positions: Vec<Point<D>> = parts.iter().map(|p| p.position).collect();
    let measures: Vec<f64> = parts.iter().map(|p| p.term.norm()).collect();
    let normals: Vec<Point<D>> = parts.iter().map(|p| p.term / p.term.norm()).collect();
    let point_bodies: Vec<u32> = parts.iter().map(|p| bodies.of[p.node]).collect();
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
    let mut fixed_faces = Vec::with_capacity(crack_faces.len());
    for ((part, s), n) in parts.iter().zip(&fixed).zip(&normals) {
        terms[part.node] += n * *s;
        if part.crack {
            fixed_faces.push(CrackFace {
                node: part.node,
                term: n * *s,
                centre: part.position,
            });
        }
    }
    let matrix_volumes = (!fixed_faces.is_empty()).then(|| {
        let mut m: Vec<SMatrix<f64, D, D>> = volumes
            .iter()
            .map(|&v| SMatrix::<f64, D, D>::identity() * v)
            .collect();
        for face in &fixed_faces {
            m[face.node] -= face.term * (face.centre - points[face.node]).transpose();
        }
        m
    });
    Ok(NodeBoundary {
        terms,
        crack_faces: fixed_faces,
        matrix_volumes,
        gap_before,
        gap_after,
    })
}
