//! [`CellList`]: a uniform cell list built by counting sort, queried through the `3^D` stencil.

use std::ops::Range;

use super::gather::build_rows;
use super::grid::Grid;
use super::predicate::{check_points, check_radius, within};
use super::{NeighbourError, Neighbours};
use crate::Point;

/// A uniform cell list for support radius `H`: build once, then query any point or all nodes.
///
/// The cloud is bucketed into cubic cells of size `s ≥ H` (see the grid rules below) by a
/// counting sort: count points per cell, prefix-sum the counts into `cell_start`, scatter the
/// point indices (stably, so each cell lists its points in ascending index order). A copy of the
/// positions in cell order keeps the inner loop streaming through memory.
///
/// A query at `x` scans the `3^D` cells around the cell of `x` — as `3^{D−1}` contiguous runs,
/// since cells are numbered with axis 0 fastest — and keeps the points with
/// `|x_j − x|² < H²`, the exact predicate of [`brute_force`](super::brute_force).
///
/// Grid rules: `s = H(1 + 2⁻¹⁶)` (the margin absorbs rounding in the cell index), at most
/// `4N + 64` cells (sparse domains get larger cells), one cell along flat axes of the bounding
/// box.
#[derive(Clone, Debug)]
pub struct CellList<const D: usize> {
    grid: Grid<D>,
    r2: f64,
    /// Points of cell `c` are `order[cell_start[c]..cell_start[c + 1]]`.
    cell_start: Vec<u32>,
    /// Point indices in cell order.
    order: Vec<u32>,
    /// Positions in cell order: `sorted[k] = points[order[k]]`.
    sorted: Vec<Point<D>>,
}

impl<const D: usize> CellList<D> {
    /// Builds the cell list of `points` for support radius `radius` in `O(N + cells)`.
    ///
    /// # Errors
    /// [`NeighbourError::InvalidRadius`] unless `radius` is finite and `> 0`;
    /// [`NeighbourError::NonFinitePoint`]; [`NeighbourError::TooManyNodes`];
    /// [`NeighbourError::TooManyCells`] if the bounding box overflows `f64`.
    pub fn new(points: &[Point<D>], radius: f64) -> Result<Self, NeighbourError> {
        let r2 = check_radius(radius)?;
        check_points(points)?;
        let grid = Grid::new(points, radius)?;
        let cells: Vec<usize> = points.iter().map(|p| grid.linear(p)).collect();
        // Counting sort: `cell_start[c + 1]` counts cell `c`, then prefix sums.
        let mut cell_start = vec![0_u32; grid.cell_count() + 1];
        for &c in &cells {
            cell_start[c + 1] += 1;
        }
        for c in 1..cell_start.len() {
            cell_start[c] += cell_start[c - 1];
        }
        let mut cursor = cell_start.clone();
        let mut order = vec![0_u32; points.len()];
        for (i, &c) in cells.iter().enumerate() {
            order[cursor[c] as usize] = i as u32;
            cursor[c] += 1;
        }
        let sorted = order.iter().map(|&i| points[i as usize]).collect();
        Ok(Self {
            grid,
            r2,
            cell_start,
            order,
            sorted,
        })
    }

    /// Number of points in the list.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether the list holds no points.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Number of cells `Π n_k` of the grid.
    pub fn cell_count(&self) -> usize {
        self.grid.cell_count()
    }

    /// Calls `f(j)` for every stored point with `|x_j − x|² < H²`, in cell order (not sorted).
    ///
    /// `x` may be any point, inside the bounding box or not; a stored point equal to `x` is
    /// reported too (there is no self to exclude). A non-finite `x` matches nothing.
    pub fn for_each_within(&self, x: &Point<D>, mut f: impl FnMut(u32)) {
        if !x.iter().all(|c| c.is_finite()) {
            return;
        }
        self.for_each_candidate_run(x, |run| {
            for k in run {
                if within(x, &self.sorted[k], self.r2) {
                    f(self.order[k]);
                }
            }
        });
    }

    /// The stencils of all nodes, serially.
    ///
    /// `points` must be the cloud the list was built from: row `i` lists the stored `j ≠ i`
    /// within `H` of `points[i]`, for `i < points.len()`. Equal to
    /// [`brute_force`](super::brute_force)`(points, H)`.
    pub fn neighbours(&self, points: &[Point<D>]) -> Neighbours {
        self.rows_for(points, false)
    }

    /// The stencils of all nodes on the rayon pool; identical to [`neighbours`](Self::neighbours)
    /// bit for bit (each node writes only its own row).
    pub fn par_neighbours(&self, points: &[Point<D>]) -> Neighbours {
        self.rows_for(points, true)
    }

    /// Shared body of [`neighbours`](Self::neighbours) and
    /// [`par_neighbours`](Self::par_neighbours).
    pub(crate) fn rows_for(&self, points: &[Point<D>], parallel: bool) -> Neighbours {
        build_rows(points.len(), parallel, |i, out| {
            let xi = &points[i];
            self.for_each_candidate_run(xi, |run| {
                // Branch-free filter: write every candidate, advance only past the kept ones
                // (a hit rate of 15–35 % makes a branch mispredict often).
                let base = out.len();
                out.resize(base + run.len(), 0);
                let dst = &mut out[base..];
                let mut kept = 0;
                for (&j, xj) in self.order[run.clone()].iter().zip(&self.sorted[run]) {
                    dst[kept] = j;
                    kept += usize::from((j as usize != i) & within(xi, xj, self.r2));
                }
                out.truncate(base + kept);
            });
        })
    }

    /// Calls `f` with the `3^{D−1}` runs of `sorted` that cover the `3^D` cells around the
    /// cell of `x`, clamped to the grid.
    #[inline]
    fn for_each_candidate_run(&self, x: &Point<D>, mut f: impl FnMut(Range<usize>)) {
        if D == 0 {
            f(0..self.order.len());
            return;
        }
        let dims = self.grid.dims();
        let strides = self.grid.strides();
        let c = self.grid.coords(x);
        let lo: [usize; D] = std::array::from_fn(|k| c[k].saturating_sub(1));
        let hi: [usize; D] = std::array::from_fn(|k| (c[k] + 1).min(dims[k] - 1));
        let mut cur = lo;
        loop {
            let base: usize = (1..D).map(|k| cur[k] * strides[k]).sum();
            let start = self.cell_start[base + lo[0]] as usize;
            let end = self.cell_start[base + hi[0] + 1] as usize;
            f(start..end);
            // Odometer over axes 1..D.
            let mut k = 1;
            loop {
                if k >= D {
                    return;
                }
                if cur[k] < hi[k] {
                    cur[k] += 1;
                    break;
                }
                cur[k] = lo[k];
                k += 1;
            }
        }
    }
}
