//! The node metric `P_i` of the compatibility matrix `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ P_i`:
//! `P_i = V_i² I` on fitted clouds (the `D` components decouple into equal systems) and
//! `P_i = M_i M_iᵀ` with the matrix volumes `M_i` of embedded clouds (the components couple,
//! `docs/theory.md` §4). It is the one place where the fitted and the embedded corrections differ.

use nalgebra::SMatrix;

use crate::Point;

/// The node metric `P_i = H_i H_iᵀ` of `S`, with its half `H_i` (`V_i I` or `M_i`).
pub(crate) trait NodeMetric<const D: usize>: Sync {
    /// Whether `P_i` couples the components: then the `D` fields of `μ` are one system of `D N`
    /// unknowns; otherwise `D` independent systems of `N` unknowns with the same matrix.
    const COUPLED: bool;
    /// `w P_i v`.
    fn weighted(&self, i: usize, w: f64, v: Point<D>) -> Point<D>;
    /// The diagonal of `P_i`.
    fn diagonal(&self, i: usize) -> Point<D>;
    /// `λ = w H_iᵀ r`: the multiplier of the pair `(i, j)` with weight `w = W_ij` and residual
    /// `r = r_ij(μ)`.
    fn lambda(&self, i: usize, w: f64, r: Point<D>) -> Point<D>;
    /// The scalar factor of node `i`'s block, applied with the pair weights (`V_i²` uncoupled,
    /// 1 coupled).
    fn block_scale(&self, i: usize) -> f64;
    /// The component coupling of node `i`'s block (`M_i M_iᵀ` coupled; unused uncoupled).
    fn coupling(&self, i: usize) -> SMatrix<f64, D, D>;
}

/// `P_i = V_i² I`: the fitted correction.
pub(crate) struct SquaredVolumes<'a>(pub(crate) &'a [f64]);

impl<const D: usize> NodeMetric<D> for SquaredVolumes<'_> {
    const COUPLED: bool = false;
    fn weighted(&self, i: usize, w: f64, v: Point<D>) -> Point<D> {
        v * (w * self.0[i] * self.0[i])
    }
    fn diagonal(&self, i: usize) -> Point<D> {
        Point::<D>::repeat(self.0[i].powi(2))
    }
    fn lambda(&self, i: usize, w: f64, r: Point<D>) -> Point<D> {
        r * (w * self.0[i])
    }
    fn block_scale(&self, i: usize) -> f64 {
        self.0[i] * self.0[i]
    }
    fn coupling(&self, _: usize) -> SMatrix<f64, D, D> {
        SMatrix::identity()
    }
}

/// `P_i = M_i M_iᵀ` with the matrix volumes `M_i`: the embedded correction.
pub(crate) struct MatrixVolumeProducts<'a, const D: usize> {
    matrix_volumes: &'a [SMatrix<f64, D, D>],
    products: Vec<SMatrix<f64, D, D>>,
}

impl<'a, const D: usize> MatrixVolumeProducts<'a, D> {
    pub(crate) fn new(matrix_volumes: &'a [SMatrix<f64, D, D>]) -> Self {
        Self {
            matrix_volumes,
            products: matrix_volumes.iter().map(|m| m * m.transpose()).collect(),
        }
    }
}

impl<const D: usize> NodeMetric<D> for MatrixVolumeProducts<'_, D> {
    const COUPLED: bool = true;
    fn weighted(&self, i: usize, w: f64, v: Point<D>) -> Point<D> {
        self.products[i] * v * w
    }
    fn diagonal(&self, i: usize) -> Point<D> {
        self.products[i].diagonal()
    }
    fn lambda(&self, i: usize, w: f64, r: Point<D>) -> Point<D> {
        self.matrix_volumes[i].transpose() * r * w
    }
    fn block_scale(&self, _: usize) -> f64 {
        1.0
    }
    fn coupling(&self, i: usize) -> SMatrix<f64, D, D> {
        self.products[i]
    }
}
