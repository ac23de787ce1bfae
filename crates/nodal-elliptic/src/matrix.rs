//! [`SymmetricMatrix`]: a symmetric sparse matrix in CSR, which is also its CSC.

use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use rayon::prelude::*;

use crate::Pattern;

/// A symmetric sparse matrix over `m` degrees of freedom per node, dof `(k, c)` at `m k + c`.
///
/// Stored in CSR with sorted columns; as the matrix is symmetric, the same arrays read as CSC
/// describe it too, which is how [`as_faer`](Self::as_faer) hands it to faer without a copy.
/// The numerical values are symmetric up to round-off (each row is summed on its own).
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetricMatrix {
    dofs_per_node: usize,
    row_ptr: Vec<usize>,
    col_idx: Vec<usize>,
    /// Non-zero values, row by row.
    pub values: Vec<f64>,
}

impl SymmetricMatrix {
    /// The structure of the dof-level matrix of a node-level `pattern` with `m` dofs per node,
    /// values zero: row `(k, c)` holds columns `(l, d)` for `l` in row `k`, `d < m`, in
    /// ascending `m l + d`.
    pub fn zeros(pattern: &Pattern, dofs_per_node: usize) -> Self {
        let m = dofs_per_node;
        let n = pattern.node_count();
        let mut row_ptr = Vec::with_capacity(n * m + 1);
        row_ptr.push(0);
        let mut col_idx = Vec::with_capacity(pattern.nonzeros() * m * m);
        for k in 0..n {
            let row = pattern.row(k);
            for _ in 0..m {
                for &l in row {
                    col_idx.extend((0..m).map(|d| l as usize * m + d));
                }
                row_ptr.push(col_idx.len());
            }
        }
        let values = vec![0.0; col_idx.len()];
        Self {
            dofs_per_node: m,
            row_ptr,
            col_idx,
            values,
        }
    }

    /// Number of rows (= columns), `m × nodes`.
    pub fn dimension(&self) -> usize {
        self.row_ptr.len() - 1
    }

    /// Degrees of freedom per node.
    pub fn dofs_per_node(&self) -> usize {
        self.dofs_per_node
    }

    /// Number of stored entries (both triangles).
    pub fn nonzeros(&self) -> usize {
        self.col_idx.len()
    }

    /// Row starts.
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }

    /// Column indices, row by row.
    pub fn col_idx(&self) -> &[usize] {
        &self.col_idx
    }

    /// The columns and values of row `r`.
    pub fn row(&self, r: usize) -> (&[usize], &[f64]) {
        let range = self.row_ptr[r]..self.row_ptr[r + 1];
        (&self.col_idx[range.clone()], &self.values[range])
    }

    /// The diagonal entry of row `r` (0 if not stored).
    pub fn diagonal(&self, r: usize) -> f64 {
        let (cols, vals) = self.row(r);
        cols.binary_search(&r).map_or(0.0, |p| vals[p])
    }

    /// `K x`, one row per task (parallel equals serial).
    ///
    /// # Panics
    /// If `x` does not have [`dimension`](Self::dimension) entries.
    pub fn mul(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.dimension(), "vector length");
        (0..self.dimension())
            .into_par_iter()
            .map(|r| {
                let (cols, vals) = self.row(r);
                cols.iter().zip(vals).map(|(&c, v)| v * x[c]).sum()
            })
            .collect()
    }

    /// The matrix as a faer CSC view (both triangles; `sp_cholesky(Side::Lower)` reads only the
    /// lower one, `row ≥ column`).
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, f64> {
        let n = self.dimension();
        let symbolic =
            SymbolicSparseColMatRef::new_checked(n, n, &self.row_ptr, None, &self.col_idx);
        SparseColMatRef::new(symbolic, &self.values)
    }

    /// The values split into rows, for one task per row.
    pub(crate) fn rows_mut(&mut self) -> Vec<&mut [f64]> {
        let mut rows = Vec::with_capacity(self.dimension());
        let mut rest = self.values.as_mut_slice();
        for w in self.row_ptr.windows(2) {
            let (row, tail) = rest.split_at_mut(w[1] - w[0]);
            rows.push(row);
            rest = tail;
        }
        rows
    }
}
