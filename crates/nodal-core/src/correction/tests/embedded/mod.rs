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
