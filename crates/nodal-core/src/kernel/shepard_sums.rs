//! Shepard sums with the lattice volumes: the kernel-side quality figure of a cloud.

use rayon::prelude::*;

use super::{Kernel, KernelError, PairKernels};
use crate::cloud::PointCloud;
use crate::neighbours::{graded_supports, Neighbours};

/// Shepard sums `σ_i = Σ_{j ∈ N(i) ∪ {i}} V W_ij` with the lattice volume `V = h^D`: about 1
/// inside a uniform cloud, about 1/2 on a flat boundary. On a graded cloud
/// `σ_i = Σ_{j ∈ N(i) ∪ {i}} h_j^D W(r_ij, H_ij)` with the supports of [`graded_supports`]. One
/// gather per node, so serial and parallel results are identical.
///
/// # Errors
/// Those of the variable-support pair kernels of a graded cloud ([`KernelError`]).
pub fn lattice_shepard_sums<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    kernel: &Kernel<D>,
) -> Result<Vec<f64>, KernelError> {
    if let Some(supports) = graded_supports(cloud, kernel.support()) {
        let pairs = PairKernels::variable(&cloud.points, neighbours, kernel, &supports)?;
        let volume = |i: usize| cloud.spacing_of(i).powi(D as i32);
        return Ok((0..cloud.len())
            .into_par_iter()
            .map(|i| {
                let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
                let sum: f64 = neighbours
                    .neighbours(i)
                    .iter()
                    .zip(&pairs.value[range])
                    .map(|(&j, w)| volume(j as usize) * w)
                    .sum();
                volume(i) * pairs.self_value[i] + sum
            })
            .collect());
    }
    let volume = cloud.spacing.powi(D as i32);
    let w0 = kernel.value(0.0);
    Ok((0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let xi = cloud.points[i];
            let sum: f64 = neighbours
                .neighbours(i)
                .iter()
                .map(|&j| kernel.value((cloud.points[j as usize] - xi).norm()))
                .sum();
            volume * (w0 + sum)
        })
        .collect())
}
