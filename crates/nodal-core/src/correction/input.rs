//! [`CorrectionInput`]: what every compatibility correction reads, and the checks they share.

use nalgebra::SMatrix;

use super::pinned::reduced_numbering;
use super::CorrectionError;
use crate::neighbours::Neighbours;
use crate::operator::Gradient;
use crate::Point;

/// Largest accepted Frobenius condition number of a matrix volume `M_i`.
pub const MAX_MATRIX_VOLUME_CONDITION: f64 = 1e10;

/// The gradient to correct and the cloud it lives on: the input of every correction, fitted
/// (`matrix_volumes: None`) or embedded, exact or approximate.
#[derive(Clone, Copy, Debug)]
pub struct CorrectionInput<'a, const D: usize> {
    /// Node positions `x_i`.
    pub points: &'a [Point<D>],
    /// The stencils `N(i)` (symmetric).
    pub neighbours: &'a Neighbours,
    /// The pair kernel values `W_ij`, one per pair of `neighbours`: the weights of the
    /// least-change norm `Σ_ij |λ_ij|² / W_ij`.
    pub w: &'a [f64],
    /// Nodal volumes `V_i`: the metric `V_i² I` of a fitted cloud, and the norm
    /// `‖∇̃*1‖_L2² = Σ_j |C̃_j|² / V_j` of the approximate corrections.
    pub volumes: &'a [f64],
    /// The matrix volumes `M_i` of an embedded cloud (boundary points; metric `M_i M_iᵀ`), or
    /// `None` for a fitted cloud (boundary terms at nodes).
    pub matrix_volumes: Option<&'a [SMatrix<f64, D, D>]>,
    /// The linearly consistent gradient `∇` to correct.
    pub gradient: &'a Gradient<D>,
    /// Its compatibility vectors `C_j`: of
    /// [`compatibility_vectors`](crate::operator::compatibility_vectors) on a fitted cloud, of
    /// [`embedded_compatibility_vectors`](crate::embedded::embedded_compatibility_vectors) on an
    /// embedded one.
    pub c: &'a [Point<D>],
}

impl<'a, const D: usize> CorrectionInput<'a, D> {
    /// The input of a fitted cloud (boundary terms at nodes); see the fields.
    pub fn new(
        points: &'a [Point<D>],
        neighbours: &'a Neighbours,
        w: &'a [f64],
        volumes: &'a [f64],
        gradient: &'a Gradient<D>,
        c: &'a [Point<D>],
    ) -> Self {
        Self {
            points,
            neighbours,
            w,
            volumes,
            matrix_volumes: None,
            gradient,
            c,
        }
    }

    /// The same input on an embedded cloud with the matrix volumes `M_i` (boundary points).
    #[must_use]
    pub fn with_matrix_volumes(self, matrix_volumes: &'a [SMatrix<f64, D, D>]) -> Self {
        Self {
            matrix_volumes: Some(matrix_volumes),
            ..self
        }
    }

    /// The first step of every correction: the lengths of the inputs, a linearly consistent
    /// gradient (tolerance 1e-8), `D + 1` pinned nodes per body, and invertible matrix volumes;
    /// returns the numbering of the nodes with the pinned ones removed (`None`).
    ///
    /// # Errors
    /// [`CorrectionError::LengthMismatch`], [`CorrectionError::NotLinearlyConsistent`],
    /// [`CorrectionError::Degenerate`], [`CorrectionError::SingularMatrixVolume`] (some `M_i`
    /// singular or `κ_F(M_i) > MAX_MATRIX_VOLUME_CONDITION`), in that order.
    pub(crate) fn reduced_numbering(&self) -> Result<Vec<Option<usize>>, CorrectionError> {
        self.check_lengths()?;
        let reduced = reduced_numbering(self.points, self.neighbours, self.gradient)?;
        if let Some(m) = self.matrix_volumes {
            check_matrix_volumes(m)?;
        }
        Ok(reduced)
    }

    fn check_lengths(&self) -> Result<(), CorrectionError> {
        let (n, pairs) = (self.points.len(), self.neighbours.pair_count());
        let matrix_volumes = self.matrix_volumes.map(|m| ("matrix volumes", m.len(), n));
        let checks = [
            ("neighbours", self.neighbours.node_count(), n),
            ("volumes", self.volumes.len(), n),
            ("compatibility vectors", self.c.len(), n),
            ("kernel values", self.w.len(), pairs),
            ("gradient", self.gradient.coefficients.len(), pairs),
        ];
        for (what, len, expected) in matrix_volumes.into_iter().chain(checks) {
            if len != expected {
                return Err(CorrectionError::LengthMismatch {
                    what,
                    len,
                    expected,
                });
            }
        }
        Ok(())
    }
}

/// Every `M_i` invertible with `κ_F(M_i) ≤ MAX_MATRIX_VOLUME_CONDITION` (lowest failing node).
fn check_matrix_volumes<const D: usize>(
    matrix_volumes: &[SMatrix<f64, D, D>],
) -> Result<(), CorrectionError> {
    for (node, m) in matrix_volumes.iter().enumerate() {
        let condition = m
            .try_inverse()
            .map_or(f64::INFINITY, |inv| m.norm() * inv.norm());
        if !(condition.is_finite() && condition <= MAX_MATRIX_VOLUME_CONDITION) {
            return Err(CorrectionError::SingularMatrixVolume { node, condition });
        }
    }
    Ok(())
}
