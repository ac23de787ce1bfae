//! The embedded corrections on the embedded clouds of the embedded tests (boundary points,
//! matrix volumes).

mod approximate;
mod exact;

use nalgebra::SMatrix;

use crate::correction::*;
use crate::embedded::tests::{ball, disk, plate, setup_2d, setup_3d, Setup};
use crate::embedded::{embedded_compatibility_vectors, stokes_residual, BoundaryPoints};
use crate::operator::{Gradient, GradientKind};
use crate::Point;

/// The correction input of the embedded cloud of `s` for `gradient` and its embedded defects
/// `c`.
fn embedded<'a, const D: usize>(
    s: &'a Setup<D>,
    gradient: &'a Gradient<D>,
    c: &'a [Point<D>],
) -> CorrectionInput<'a, D> {
    let (points, w) = (&s.cloud.points, &s.kernels.value);
    CorrectionInput::new(points, &s.neighbours, w, &s.cells.volumes, gradient, c)
        .with_matrix_volumes(&s.matrix_volumes)
}
