//! [`build_gradient`]: the driver that fills a [`Gradient`] row by row, and the per-node input
//! [`Stencil`] shared by the row rules.

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::{
    mls_row, rsph0_row, rsph1_row, sph_row, Gradient, GradientKind, OperatorError, PairKernels,
};
use crate::neighbours::Neighbours;
use crate::Point;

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

/// Everything a row rule reads at node `i = node`: positions, volumes, the stencil `N(i)` and
/// the cached `W_ij`, `∇W_ij` of its pairs (in the order of `neighbours`).
#[derive(Clone, Copy, Debug)]
pub struct Stencil<'a, const D: usize> {
    /// The node `i`.
    pub node: usize,
    /// All node positions `x_k`.
    pub points: &'a [Point<D>],
    /// All nodal volumes `V_k`.
    pub volumes: &'a [f64],
    /// `N(i)`, ascending, self excluded.
    pub neighbours: &'a [u32],
    /// `W_ij` for `j ∈ N(i)`.
    pub value: &'a [f64],
    /// `∇W_ij = ∇_{x_i} W(|x_i − x_j|)` for `j ∈ N(i)`.
    pub gradient: &'a [Point<D>],
    /// `W(0)`, the self term.
    pub self_value: f64,
}

impl<'a, const D: usize> Stencil<'a, D> {
    /// The stencil of node `i`.
    ///
    /// # Panics
    /// If `i` is not a node of `neighbours` or the arrays are shorter than the stencils need
    /// ([`build_gradient`] checks the lengths first).
    pub fn new(
        i: usize,
        points: &'a [Point<D>],
        neighbours: &'a Neighbours,
        kernels: &'a PairKernels<D>,
        volumes: &'a [f64],
    ) -> Self {
        let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
        Self {
            node: i,
            points,
            volumes,
            neighbours: neighbours.neighbours(i),
            value: &kernels.value[range.clone()],
            gradient: &kernels.gradient[range],
            self_value: kernels.self_value[i],
        }
    }

    /// `(j, x_j − x_i, V_j, W_ij, ∇W_ij)` for every `j ∈ N(i)`, in stencil order.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, Point<D>, f64, f64, Point<D>)> + '_ {
        let xi = self.points[self.node];
        self.neighbours
            .iter()
            .zip(self.value)
            .zip(self.gradient)
            .map(move |((&j, &w), &dw)| {
                let j = j as usize;
                (j, self.points[j] - xi, self.volumes[j], w, dw)
            })
    }

    /// `M⁻¹`, or [`OperatorError::SingularMoment`] at this node if `M` is not invertible or
    /// `κ_F(M) > MAX_MOMENT_CONDITION`.
    pub fn checked_inverse(
        &self,
        m: SMatrix<f64, D, D>,
    ) -> Result<SMatrix<f64, D, D>, OperatorError> {
        conditioned_inverse(&m).map_err(|condition| OperatorError::SingularMoment {
            node: self.node,
            condition,
        })
    }
}

/// Builds the gradient of `kind` in difference form `∇_i u = Σ_{j∈N(i)} a_ij (u_j − u_i)`,
/// hence zero-order consistent by construction, from cached pair kernels and nodal volumes.
///
/// The rules (`docs/theory.md` §2) are [`sph_row`], [`rsph0_row`], [`rsph1_row`], [`mls_row`]. Rows
/// are filled in parallel, each node writing only its own row: the result equals the serial one
/// bit for bit.
///
/// # Errors
/// [`OperatorError::LengthMismatch`] if `points`, `volumes` (one per node) or `kernels` (one per
/// pair) do not match `neighbours`; [`OperatorError::InvalidVolume`] for a volume that is not
/// positive and finite; [`OperatorError::SingularMoment`] (lowest failing node) if a moment
/// matrix of RSPH1 or MLS is singular or ill-conditioned (see [`MAX_MOMENT_CONDITION`]).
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
        OperatorError::SingularMoment { node, .. } | OperatorError::InvalidVolume { node, .. } => {
            node
        }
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
