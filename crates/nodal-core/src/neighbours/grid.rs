//! The uniform grid behind [`CellList`](super::CellList): bounding box, cell size, cell index.
//!
//! A point `x` lies in cell `c_k = clamp(⌊(x_k − m_k)/s⌋, 0, n_k − 1)` along each axis `k`, with
//! `m` the lower corner of the bounding box, `s` the (cubic) cell size and
//! `n_k = ⌊e_k/s⌋ + 1` cells for the extent `e_k = max_k − min_k`. Cells are numbered with axis 0
//! fastest, so the `3` cells of a stencil row along axis 0 are contiguous.
//!
//! **Why the cell stencil is complete.** Take `s = H·(1 + δ)`, `δ = 2⁻¹⁶`. If the predicate
//! `|x_j − x_i|² < H²` holds in floating point, then `|x_{j,k} − x_{i,k}| ≤ H(1 + O(ε))` on each
//! axis. The computed scaled coordinates `u = (x_k − m_k)·(1/s)` carry an absolute error of at
//! most `≈ 2ε·n_k`, so `|u_i − u_j| ≤ (1 + O(ε))/(1 + δ) + 4ε·n_k ≤ 1` as long as
//! `n_k < δ/(4ε) ≈ 1.7·10¹⁰` (guaranteed: at most `4N + 64` cells for `N ≤ u32::MAX` nodes).
//! Hence `|⌊u_i⌋ − ⌊u_j⌋| ≤ 1`; clamping is monotone and 1-Lipschitz, so neighbours always lie
//! in the `3^D` cells around the query's clamped cell — even for query points outside the box.
//!
//! **Sparse domains.** The cell count `Π n_k` is capped at `4N + 64`; beyond it `s` grows by
//! factors of 1.5 (larger cells only add candidates, which the exact predicate rejects).
//! Degenerate boxes (one point, all points equal, points on a line) give `n_k = 1` on the flat
//! axes.

use super::NeighbourError;
use crate::Point;

/// Relative safety margin `δ` of the cell size over the support radius.
const CELL_MARGIN: f64 = 1.0 / 65536.0;
/// Growth factor of the cell size while the grid has too many cells.
const CELL_GROWTH: f64 = 1.5;

/// A uniform grid of cubic cells covering a point cloud.
#[derive(Clone, Debug)]
pub(crate) struct Grid<const D: usize> {
    /// Lower corner `m` of the bounding box.
    min: [f64; D],
    /// `1/s`.
    inv_cell: f64,
    /// Cells per axis `n_k ≥ 1`.
    dims: [usize; D],
    /// Linear-index strides: `stride_0 = 1`, `stride_k = stride_{k−1}·n_{k−1}`.
    strides: [usize; D],
}

impl<const D: usize> Grid<D> {
    /// Chooses the grid for `points` and support radius `radius` (assumed finite, `> 0`, with
    /// finite points).
    ///
    /// # Errors
    /// [`NeighbourError::TooManyCells`] if an extent `max_k − min_k` overflows to infinity.
    pub(crate) fn new(points: &[Point<D>], radius: f64) -> Result<Self, NeighbourError> {
        let mut min = [0.0; D];
        let mut max = [0.0; D];
        if let Some(first) = points.first() {
            for k in 0..D {
                min[k] = first[k];
                max[k] = first[k];
            }
        }
        for p in points {
            for k in 0..D {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        let mut extent = [0.0; D];
        for k in 0..D {
            extent[k] = max[k] - min[k];
            if !extent[k].is_finite() {
                return Err(NeighbourError::TooManyCells {
                    axis: k,
                    extent: extent[k],
                });
            }
        }
        let cap = (4 * points.len() + 64) as f64;
        let per_axis = |s: f64| extent.map(|e| (e / s).floor() + 1.0);
        let mut cell = radius * (1.0 + CELL_MARGIN);
        while per_axis(cell).iter().product::<f64>() > cap {
            cell *= CELL_GROWTH;
        }
        // `n_k ≤ cap`, so the casts are exact.
        let dims = per_axis(cell).map(|n| n as usize);
        let mut strides = [1; D];
        for k in 1..D {
            strides[k] = strides[k - 1] * dims[k - 1];
        }
        Ok(Self {
            min,
            inv_cell: 1.0 / cell,
            dims,
            strides,
        })
    }

    /// Total number of cells `Π n_k`.
    pub(crate) fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Cells per axis.
    pub(crate) fn dims(&self) -> &[usize; D] {
        &self.dims
    }

    /// Linear-index strides (axis 0 fastest).
    pub(crate) fn strides(&self) -> &[usize; D] {
        &self.strides
    }

    /// The clamped cell coordinates `c_k` of any `x` (NaN maps to cell 0).
    #[inline]
    pub(crate) fn coords(&self, x: &Point<D>) -> [usize; D] {
        std::array::from_fn(|k| {
            let u = ((x[k] - self.min[k]) * self.inv_cell).floor();
            // `as` saturates: negative and NaN → 0, huge → usize::MAX.
            (u.max(0.0) as usize).min(self.dims[k] - 1)
        })
    }

    /// The linear index of the cell containing `x`.
    #[inline]
    pub(crate) fn linear(&self, x: &Point<D>) -> usize {
        let c = self.coords(x);
        (0..D).map(|k| c[k] * self.strides[k]).sum()
    }
}
