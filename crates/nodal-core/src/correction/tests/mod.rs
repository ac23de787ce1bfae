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
