//! Kernel values cached once per neighbour update (one entry per directed pair).

use std::convert::Infallible;

use rayon::prelude::*;

use super::{Kernel, KernelError};
use crate::neighbours::Neighbours;
use crate::Point;

/// `W_ij` and `∇W_ij = ∇_{x_i} W(|x_i − x_j|, H_ij)` for every directed pair `k = (i, j)` of a
/// stencil set, in CSR order, plus `W_ii = W(0, H_i)` for the self terms. Operators read these;
/// they never re-evaluate the kernel.
///
/// With one support `H` ([`new`](Self::new)) `H_ij = H_i = H`; with per-node supports
/// ([`variable`](Self::variable)) `H_ij = (H_i + H_j)/2`, the pair support of
/// [`find_neighbours_variable`](crate::neighbours::find_neighbours_variable). Either way
/// `W_ij = W_ji` and `∇W_ij = −∇W_ji` exactly: `x_i − x_j` is the exact negation of
/// `x_j − x_i`, its norm is the same, and `H_i + H_j = H_j + H_i` in floating point.
#[derive(Clone, Debug, PartialEq)]
pub struct PairKernels<const D: usize> {
    /// `W_ij` per pair.
    pub value: Vec<f64>,
    /// `∇W_ij` per pair.
    pub gradient: Vec<Point<D>>,
    /// `W_ii = W(0, H_i)` per node.
    pub self_value: Vec<f64>,
}

impl<const D: usize> PairKernels<D> {
    /// Evaluates `kernel` on every pair of `neighbours` (parallel; identical to serial).
    pub fn new(points: &[Point<D>], neighbours: &Neighbours, kernel: &Kernel<D>) -> Self {
        let mut kernels = Self {
            value: Vec::new(),
            gradient: Vec::new(),
            self_value: Vec::new(),
        };
        kernels.update(points, neighbours, kernel);
        kernels
    }

    /// [`new`](Self::new) in place: re-evaluates `kernel` at `points` on the pairs of
    /// `neighbours`, reusing the storage (no allocation once it is large enough, beyond an
    /// index of row slices), so a formulation that moves its points every step does not
    /// reallocate these arrays.
    pub fn update(&mut self, points: &[Point<D>], neighbours: &Neighbours, kernel: &Kernel<D>) {
        self.self_value.clear();
        self.self_value
            .resize(neighbours.node_count(), kernel.value(0.0));
        self.fill(neighbours, |i, j| {
            Ok::<_, Infallible>(kernel.value_and_gradient(&(points[i] - points[j])))
        })
        .unwrap_or_else(|e| match e {});
    }

    /// Evaluates the kind of `kernel` with the pair support `H_ij = (H_i + H_j)/2`,
    /// `H_i = supports[i]`, on every pair of `neighbours`, and `W(0, H_i)` at every node
    /// (parallel; identical to serial).
    ///
    /// # Errors
    /// [`KernelError::InvalidSupport`] for an `H_i` that is not positive and finite.
    ///
    /// # Panics
    /// If `supports` or `points` is shorter than the node count of `neighbours`.
    pub fn variable(
        points: &[Point<D>],
        neighbours: &Neighbours,
        kernel: &Kernel<D>,
        supports: &[f64],
    ) -> Result<Self, KernelError> {
        let self_value = supports
            .iter()
            .map(|&h| kernel.with_support(h).map(|k| k.value(0.0)))
            .collect::<Result<_, _>>()?;
        let mut kernels = Self {
            value: Vec::new(),
            gradient: Vec::new(),
            self_value,
        };
        kernels.fill(neighbours, |i, j| {
            let pair = kernel.with_support(0.5 * (supports[i] + supports[j]))?;
            Ok(pair.value_and_gradient(&(points[i] - points[j])))
        })?;
        Ok(kernels)
    }

    /// Sets `(W_ij, ∇W_ij)` to `pair(i, j)` for every directed pair, in CSR order, in parallel
    /// over the rows, in the existing storage.
    fn fill<E: Send>(
        &mut self,
        neighbours: &Neighbours,
        pair: impl Fn(usize, usize) -> Result<(f64, Point<D>), E> + Sync,
    ) -> Result<(), E> {
        let count = neighbours.pair_count();
        self.value.resize(count, 0.0);
        self.gradient.resize(count, Point::<D>::zeros());
        let offsets = neighbours.offsets();
        let mut rows = Vec::with_capacity(neighbours.node_count());
        let (mut values, mut gradients) = (self.value.as_mut_slice(), self.gradient.as_mut_slice());
        for i in 0..neighbours.node_count() {
            let length = offsets[i + 1] - offsets[i];
            let (value, rest_values) = values.split_at_mut(length);
            let (gradient, rest_gradients) = gradients.split_at_mut(length);
            rows.push((value, gradient));
            (values, gradients) = (rest_values, rest_gradients);
        }
        rows.into_par_iter()
            .enumerate()
            .try_for_each(|(i, (value, gradient))| {
                for ((&j, w), g) in neighbours.neighbours(i).iter().zip(value).zip(gradient) {
                    (*w, *g) = pair(i, j as usize)?;
                }
                Ok(())
            })
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::kernel::KernelKind;
    use crate::neighbours::find_neighbours_variable;
    use crate::operator::reverse_pairs;

    /// 300 random points of the unit square with supports `H_i ∈ [0.08, 0.3)`.
    fn random_cloud() -> (Vec<Point<2>>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        (0..300)
            .map(|_| {
                let x = Point::<2>::from([rng.random::<f64>(), rng.random::<f64>()]);
                (x, rng.random_range(0.08..0.3))
            })
            .unzip()
    }

    #[test]
    fn variable_pair_kernels_are_symmetric_and_their_gradients_antisymmetric() {
        let (points, supports) = random_cloud();
        let neighbours = find_neighbours_variable(&points, &supports, true).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 1.0).unwrap();
        let k = PairKernels::variable(&points, &neighbours, &kernel, &supports).unwrap();
        let reverse = reverse_pairs(&neighbours);
        for (p, &q) in reverse.iter().enumerate() {
            assert_eq!(k.value[p], k.value[q]);
            assert_eq!(k.gradient[p], -k.gradient[q]);
            assert!(k.value[p] > 0.0, "pair {p} is inside its support");
        }
        for (i, &h) in supports.iter().enumerate() {
            assert_eq!(k.self_value[i], kernel.with_support(h).unwrap().value(0.0));
        }
        let i = 17;
        let start = neighbours.offsets()[i];
        for (n, &j) in neighbours.neighbours(i).iter().enumerate() {
            let pair = Kernel::<2>::new(
                KernelKind::WendlandC2,
                0.5 * (supports[i] + supports[j as usize]),
            )
            .unwrap();
            let expected = pair.value_and_gradient(&(points[i] - points[j as usize]));
            assert_eq!((k.value[start + n], k.gradient[start + n]), expected);
        }
    }

    #[test]
    fn one_support_gives_the_uniform_pair_kernels() {
        let (points, _) = random_cloud();
        let supports = vec![0.15; points.len()];
        let neighbours = find_neighbours_variable(&points, &supports, false).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::QuinticSpline, 0.15).unwrap();
        let variable = PairKernels::variable(&points, &neighbours, &kernel, &supports).unwrap();
        assert_eq!(variable, PairKernels::new(&points, &neighbours, &kernel));
        let mut bad = supports;
        bad[3] = -1.0;
        assert_eq!(
            PairKernels::variable(&points, &neighbours, &kernel, &bad),
            Err(KernelError::InvalidSupport(-1.0))
        );
    }
}
