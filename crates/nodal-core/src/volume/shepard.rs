//! Shepard volumes `V_i = 1 / Σ_j W_ij`.

use rayon::prelude::*;

use crate::kernel::PairKernels;
use crate::neighbours::Neighbours;

/// Shepard (number-density) volumes `V_i = 1 / (W_ii + Σ_{j ∈ N(i)} W_ij)`.
///
/// The sum runs over the stencil, self term included (`W_ii = kernels.self_value[i]`). On an
/// infinite lattice of step `h` this is `h^D` up to the kernel's discretisation error; near a
/// free boundary the missing neighbours make `V_i` too large. One gather per node, summed in CSR
/// order: the parallel result equals the serial one bit for bit.
///
/// # Panics
/// If `kernels` was not built from `neighbours` (fewer values than pairs).
pub fn shepard_volumes<const D: usize>(
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
) -> Vec<f64> {
    let offsets = neighbours.offsets();
    (0..neighbours.node_count())
        .into_par_iter()
        .map(|i| {
            let sum: f64 = kernels.value[offsets[i]..offsets[i + 1]].iter().sum();
            1.0 / (kernels.self_value[i] + sum)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Cuboid;
    use crate::kernel::{Kernel, KernelKind};
    use crate::neighbours::{find_neighbours, SearchMethod};
    use crate::Point;

    #[test]
    fn shepard_volumes_on_a_lattice() {
        let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
        let h = 0.05;
        let cloud = crate::cloud::generate(
            &square,
            &crate::cloud::CloudSpec {
                spacing: h,
                layout: crate::cloud::Layout::Lattice,
                boundary: crate::cloud::BoundaryMode::Embedded,
                grading: None,
            },
        )
        .unwrap();
        let support = 2.6 * h;
        let nb = find_neighbours(&cloud.points, support, SearchMethod::CellList, true).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, support).unwrap();
        let pk = PairKernels::new(&cloud.points, &nb, &kernel);
        let v = shepard_volumes(&nb, &pk);
        // Serial reference, same summation order.
        for (i, vi) in v.iter().enumerate() {
            let s: f64 = nb
                .neighbours(i)
                .iter()
                .map(|&j| kernel.value((cloud.points[i] - cloud.points[j as usize]).norm()))
                .sum();
            assert_eq!(*vi, 1.0 / (kernel.value(0.0) + s));
        }
        // Deep interior: within 2 % of h² (kernel sum on a lattice of step h/H = 1/2.6).
        let centre = cloud
            .points
            .iter()
            .position(|p| (p - Point::from([0.525, 0.525])).norm() < 1e-9)
            .unwrap();
        assert!(
            (v[centre] / (h * h) - 1.0).abs() < 2e-2,
            "{}",
            v[centre] / (h * h)
        );
        // Corner node (h/2 from both edges): the missing outside neighbours make V larger
        // (measured 1.60 h²), the known bias of Shepard volumes at free boundaries.
        assert!(
            v[0] > 1.5 * h * h && v[0] < 2.0 * h * h,
            "{}",
            v[0] / (h * h)
        );
    }
}
