//! Tests of the corrections: the fitted ones (`exact`, `approximate`, `approximate_table`) on the
//! clouds of the operator tests, the embedded ones (`embedded`) on those of the embedded tests.

mod approximate;
mod approximate_table;
mod embedded;
mod exact;

use super::*;
use crate::cloud::{BoundaryMode, NodeKind};
use crate::operator::tests::{jittered, random_scalars, random_vectors, Setup, Volumes};
use crate::operator::{
    compatibility, compatibility_vectors, reverse_pairs, Gradient, GradientKind,
};
use crate::Point;

/// The correction input of the fitted cloud of `setup` for `gradient` and its defects `c`.
fn fitted<'a, const D: usize>(
    setup: &'a Setup<D>,
    gradient: &'a Gradient<D>,
    c: &'a [Point<D>],
) -> CorrectionInput<'a, D> {
    let (points, w) = (&setup.cloud.points, &setup.kernels.value);
    CorrectionInput::new(points, &setup.neighbours, w, &setup.volumes, gradient, c)
}
