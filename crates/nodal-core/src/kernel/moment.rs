//! The conditioned inverse of kernel moment matrices (RSPH1 `B_i⁻¹`, MLS `M_i`, the MLS shape
//! functions of partition-of-unity volumes): one threshold for every consumer.

use nalgebra::SMatrix;

/// Largest accepted condition number of a moment matrix (RSPH1 `B_i⁻¹`, MLS `M_i`), measured in
/// the Frobenius norm, `κ_F(M) = ‖M‖_F ‖M⁻¹‖_F` (`κ_2 ≤ κ_F ≤ D κ_2`).
///
/// Inverting a matrix of condition `κ` loses about `log10 κ` digits, so `10¹⁰` still leaves about
/// six correct digits in `a_ij` while rejecting matrices that are singular up to round-off
/// (collinear stencils, isolated nodes). On healthy clouds (±25 % jitter, `H = 2.6 h`, fitted or
/// embedded, 2D and 3D) the measured worst `κ_F` is about 6 (test
/// `moment_matrices_of_healthy_clouds_are_far_from_the_threshold`); a value near the threshold
/// means a degenerate stencil and a gradient that should not be trusted, so it is an error
/// rather than a warning.
pub const MAX_MOMENT_CONDITION: f64 = 1e10;

/// `M⁻¹` if its Frobenius condition `κ_F(M) = ‖M‖_F ‖M⁻¹‖_F` is at most
/// [`MAX_MOMENT_CONDITION`]; otherwise `Err(κ_F)` (`inf` when `M` is not invertible).
pub(crate) fn conditioned_inverse<const D: usize>(
    m: &SMatrix<f64, D, D>,
) -> Result<SMatrix<f64, D, D>, f64> {
    let inverse = m.try_inverse().ok_or(f64::INFINITY)?;
    let condition = m.norm() * inverse.norm();
    if condition.is_finite() && condition <= MAX_MOMENT_CONDITION {
        Ok(inverse)
    } else {
        Err(condition)
    }
}
