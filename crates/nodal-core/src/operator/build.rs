//! [`build_gradient`]: the driver that fills a [`Gradient`] row by row, each row by the rule of
//! its [`GradientKind`] reading a [`Stencil`].

use rayon::prelude::*;

use super::{
    mls2_row, mls_row, rsph0_row, rsph1_row, sph_row, Gradient, GradientKind, OperatorError,
    Stencil,
};
use crate::kernel::PairKernels;
use crate::neighbours::Neighbours;
use crate::Point;

/// Builds the gradient of `kind` in difference form `∇_i u = Σ_{j∈N(i)} a_ij (u_j − u_i)`,
/// hence zero-order consistent by construction, from cached pair kernels and nodal volumes.
///
/// The rules (`docs/theory.md` §2) are [`sph_row`], [`rsph0_row`], [`rsph1_row`], [`mls_row`], [`mls2_row`]. Rows
/// are filled in parallel, each node writing only its own row: the result equals the serial one
/// bit for bit.
///
/// # Errors
/// [`OperatorError::LengthMismatch`] if `points`, `volumes` (one per node) or `kernels` (one per
/// pair) do not match `neighbours`; [`OperatorError::InvalidVolume`] for a volume that is not
/// positive and finite; [`OperatorError::SingularMoment`] (lowest failing node) if a moment
/// matrix of RSPH1 or MLS is singular or ill-conditioned (see
/// [`MAX_MOMENT_CONDITION`](crate::kernel::MAX_MOMENT_CONDITION)),
/// [`OperatorError::SingularQuadraticFit`] if the fit of MLS2 is.
pub fn build_gradient<const D: usize>(
    kind: GradientKind,
    points: &[Point<D>],
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
) -> Result<Gradient<D>, OperatorError> {
    build(kind, points, neighbours, kernels, volumes, true)
}

/// [`build_gradient`], serially or on the rayon pool.
pub(super) fn build<const D: usize>(
    kind: GradientKind,
    points: &[Point<D>],
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
    parallel: bool,
) -> Result<Gradient<D>, OperatorError> {
    check_inputs(points, neighbours, kernels, volumes)?;
    let rule = match kind {
        GradientKind::Sph => sph_row::<D>,
        GradientKind::Rsph0 => rsph0_row::<D>,
        GradientKind::Rsph1 => rsph1_row::<D>,
        GradientKind::Mls => mls_row::<D>,
        GradientKind::Mls2 => mls2_row::<D>,
        GradientKind::Volume => return Err(OperatorError::NeedsVolumeDerivatives),
    };
    let mut coefficients = vec![Point::<D>::zeros(); neighbours.pair_count()];
    let rows = neighbours.rows_mut(&mut coefficients);
    let fill = |(i, row): (usize, &mut [Point<D>])| {
        rule(&Stencil::new(i, points, neighbours, kernels, volumes), row).err()
    };
    // The lowest failing node, whatever the scheduling.
    let error = if parallel {
        rows.into_par_iter()
            .enumerate()
            .filter_map(fill)
            .min_by_key(failing_node)
    } else {
        rows.into_iter().enumerate().filter_map(fill).next()
    };
    match error {
        Some(e) => Err(e),
        None => Ok(Gradient { coefficients }),
    }
}

fn failing_node(e: &OperatorError) -> usize {
    match *e {
        OperatorError::SingularMoment { node, .. }
        | OperatorError::SingularQuadraticFit { node, .. }
        | OperatorError::InvalidVolume { node, .. } => node,
        OperatorError::LengthMismatch { .. } | OperatorError::NeedsVolumeDerivatives => 0,
    }
}

fn check_inputs<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
) -> Result<(), OperatorError> {
    let n = neighbours.node_count();
    let p = neighbours.pair_count();
    for (what, expected, found) in [
        ("points", n, points.len()),
        ("volumes", n, volumes.len()),
        ("kernel values", p, kernels.value.len()),
        ("kernel gradients", p, kernels.gradient.len()),
    ] {
        if expected != found {
            return Err(OperatorError::LengthMismatch {
                what,
                expected,
                found,
            });
        }
    }
    match volumes.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        Some(node) => Err(OperatorError::InvalidVolume {
            node,
            volume: volumes[node],
        }),
        None => Ok(()),
    }
}
