//! Matrix volumes and the defect of the embedded Stokes identity (`docs/theory.md` §4).
//!
//! **The identity.** With boundary values extrapolated from the inside node,
//! `u_b = u_{i(b)} + ∇_{i(b)} u·(x_b − x_{i(b)})` (the discrete `H¹(C)` of `docs/theory.md` §4), the
//! discrete Stokes formula `∮_C ∇u = ∮_∂C u n`, i.e. `Σ_i V_i ∇_i u = Σ_b Γ_b u_b`, reads
//! `Σ_i V_i ∇_i u = Σ_b Γ_b u_{i(b)} + Σ_i [Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)] ∇_i u`
//! (`(a ⊗ c) v = a (c·v)`), that is
//!
//! `Σ_i M_i ∇_i u = Σ_b Γ_b u_{i(b)} = Σ_j G_j u_j`,
//! `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)`, `G_j = Σ_{b∈B(j)} Γ_b`.
//!
//! **The defect.** With `∇_i u = Σ_j A_ij u_j` the left side is `Σ_j (Σ_i M_i A_ij) u_j`, so the
//! identity holds for every `u` iff, for every node `j`,
//!
//! `C_j := Σ_i M_i A_ij − G_j = M_j A_jj + Σ_{i∈N(j)} M_i a_ij − G_j = 0 ∈ R^D`.
//!
//! For `M_i = V_i I` and boundary points at nodes this is the fitted `C_j` of `docs/theory.md` §1.
//! Its size is measured like `‖∇*1‖`: `sqrt(Σ_j V_j |C_j/V_j|²)` by
//! [`compatibility`](crate::operator::compatibility).
//!
//! **Precondition.** Summing `C_j u_j` over `j` for `u = 1` and `u = x` with a zero-order and
//! linearly consistent gradient gives `Σ_j C_j = −Σ_b Γ_b` and
//! `Σ_j C_j ⊗ x_j = Σ_i V_i I − Σ_b Γ_b ⊗ x_b`: the identity can hold only under the geometric
//! precondition of `docs/theory.md` §1 taken at the boundary points, `Σ_b Γ_b = 0`,
//! `Σ_b Γ_b ⊗ x_b = (Σ_i V_i) I`.

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::{BoundaryPoints, EmbeddedError};
use crate::neighbours::Neighbours;
use crate::operator::Gradient;
use crate::Point;

/// Matrix volumes `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)` (`a ⊗ c = a cᵀ`).
///
/// # Errors
/// [`EmbeddedError::LengthMismatch`] if `volumes` and `nodes` differ in length or a boundary
/// point names a node `≥ nodes.len()`.
pub fn matrix_volumes<const D: usize>(
    nodes: &[Point<D>],
    volumes: &[f64],
    boundary: &BoundaryPoints<D>,
) -> Result<Vec<SMatrix<f64, D, D>>, EmbeddedError> {
    check_nodes(nodes.len(), volumes.len(), boundary)?;
    let moments = boundary.node_boundary_moments(nodes);
    Ok(volumes
        .iter()
        .zip(moments)
        .map(|(v, m)| SMatrix::<f64, D, D>::identity() * *v - m)
        .collect())
}

pub(super) fn check_nodes<const D: usize>(
    nodes: usize,
    volumes: usize,
    boundary: &BoundaryPoints<D>,
) -> Result<(), EmbeddedError> {
    if volumes != nodes {
        return Err(EmbeddedError::LengthMismatch {
            what: "volumes",
            len: volumes,
            expected: nodes,
        });
    }
    if let Some(&i) = boundary.inside.iter().find(|&&i| i as usize >= nodes) {
        return Err(EmbeddedError::LengthMismatch {
            what: "boundary point node index",
            len: i as usize,
            expected: nodes,
        });
    }
    Ok(())
}

/// The defects `C_j = Σ_i M_i A_ij − G_j` of the embedded Stokes identity
/// `Σ_i M_i ∇_i u = Σ_j G_j u_j` (module notes), with `M_i` from [`matrix_volumes`],
/// `G_j = Σ_{b∈B(j)} Γ_b` from [`BoundaryPoints::node_boundary_vectors`] and `reverse` from
/// [`reverse_pairs`](crate::operator::reverse_pairs). One gather per node `j` (pair `(i, j)`
/// read through `reverse`): parallel equals serial.
///
/// # Panics
/// If `reverse` (one per pair), `matrix_volumes` or `node_boundary` (one per node) have the
/// wrong length.
pub fn embedded_compatibility_vectors<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    reverse: &[usize],
    matrix_volumes: &[SMatrix<f64, D, D>],
    node_boundary: &[Point<D>],
) -> Vec<Point<D>> {
    let n = neighbours.node_count();
    assert_eq!(reverse.len(), neighbours.pair_count(), "reverse pairs");
    assert_eq!(matrix_volumes.len(), n, "matrix volumes");
    assert_eq!(node_boundary.len(), n, "node boundary vectors");
    let offsets = neighbours.offsets();
    (0..n)
        .into_par_iter()
        .map(|j| {
            let start = offsets[j];
            let diagonal = matrix_volumes[j] * gradient.diagonal(neighbours, j);
            neighbours
                .neighbours(j)
                .iter()
                .zip(&reverse[start..])
                .fold(diagonal, |acc, (&i, &k)| {
                    acc + matrix_volumes[i as usize] * gradient.coefficients[k]
                })
                - node_boundary[j]
        })
        .collect()
}

/// `Σ_j C_j u_j = Σ_i M_i ∇_i u − Σ_b Γ_b u_{i(b)}`, the residual of the identity for one field
/// `u`, evaluated directly from its two sides (an independent check of
/// [`embedded_compatibility_vectors`] and the patch test of the correction).
///
/// # Panics
/// If the lengths do not match the nodes or a boundary point names a node `≥ u.len()`.
pub fn stokes_residual<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    matrix_volumes: &[SMatrix<f64, D, D>],
    boundary: &BoundaryPoints<D>,
    u: &[f64],
) -> Point<D> {
    let grad = gradient.apply(neighbours, u);
    let volume_side = matrix_volumes
        .iter()
        .zip(&grad)
        .fold(Point::<D>::zeros(), |acc, (m, g)| acc + m * g);
    let boundary_side = boundary
        .inside
        .iter()
        .zip(boundary.boundary_vectors())
        .fold(Point::<D>::zeros(), |acc, (&i, g)| acc + g * u[i as usize]);
    volume_side - boundary_side
}
