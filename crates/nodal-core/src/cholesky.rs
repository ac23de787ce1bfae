//! Sparse Cholesky `P A Pᵀ = L Lᵀ` in two stages (faer): the symbolic analysis (fill-reducing
//! ordering and the pattern of `L`) first, so that the memory of the factor is known before any
//! of it is allocated, then the numeric factorisation on that same analysis. Used by the exact
//! correction and the static solvers, which refuse a factor larger than the memory they are
//! given rather than be killed by the allocator.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{self, LltRef};
use faer::sparse::SparseColMatRef;
use faer::{Conj, Mat, Par, Side};

/// A factor that would need more memory than the caller allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "its factor needs {} bytes (the values of L and the factorisation's workspace), more than the {} bytes allowed",
    needed,
    limit
)]
pub struct FactorTooLarge {
    /// Bytes of the factor: the values of `L` and the numeric factorisation's workspace.
    pub needed: u64,
    /// Bytes allowed.
    pub limit: u64,
}

/// The symbolic analysis of a sparse symmetric matrix given by its lower triangle.
#[derive(Debug)]
pub struct SymbolicCholesky {
    inner: cholesky::SymbolicCholesky<usize>,
}

impl SymbolicCholesky {
    /// Orders (AMD) and analyses `lower`: the pattern of `L`, no numeric work.
    ///
    /// # Errors
    /// faer's message when the analysis fails (index overflow, out of memory).
    pub fn analyse(lower: SparseColMatRef<'_, usize, f64>) -> Result<Self, String> {
        cholesky::factorize_symbolic_cholesky(
            lower.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map(|inner| Self { inner })
        .map_err(|e| format!("{e:?}"))
    }

    /// Stored entries of `L` (`nnz(L)`, the supernodes' dense blocks included).
    pub fn factor_entries(&self) -> usize {
        self.inner.len_val()
    }

    /// Bytes the numeric factorisation allocates: `8 nnz(L)` for the values of `L`, plus its
    /// workspace (the permuted copy of `A` and, for a supernodal factor, the largest update
    /// matrix).
    pub fn factor_bytes(&self) -> u64 {
        let workspace = self
            .inner
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .size_bytes();
        (8 * self.factor_entries() + workspace) as u64
    }

    /// `Ok` when [`factor_bytes`](Self::factor_bytes) is within `limit` (`None`: no limit).
    ///
    /// # Errors
    /// [`FactorTooLarge`] with both figures.
    pub fn check_memory(&self, limit: Option<u64>) -> Result<(), FactorTooLarge> {
        let needed = self.factor_bytes();
        match limit {
            Some(limit) if needed > limit => Err(FactorTooLarge { needed, limit }),
            _ => Ok(()),
        }
    }

    /// The numeric factorisation of `lower`, which must have the pattern analysed, with faer's
    /// global parallelism.
    ///
    /// # Errors
    /// faer's message when `lower` is not numerically positive definite.
    pub fn factorise(
        &self,
        lower: SparseColMatRef<'_, usize, f64>,
    ) -> Result<Cholesky<'_>, String> {
        let par = faer::get_global_parallelism();
        let mut values = vec![0.0; self.factor_entries()];
        let mut workspace = MemBuffer::new(
            self.inner
                .factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        );
        self.inner
            .factorize_numeric_llt(
                &mut values,
                lower,
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut workspace),
                Default::default(),
            )
            .map_err(|e| format!("{e:?}"))?;
        Ok(Cholesky {
            symbolic: self,
            values,
        })
    }
}

/// A numeric Cholesky factor `L` on its analysis.
#[derive(Debug)]
pub struct Cholesky<'a> {
    symbolic: &'a SymbolicCholesky,
    values: Vec<f64>,
}

impl Cholesky<'_> {
    /// `A⁻¹ B`, column by column.
    pub fn solve(&self, mut rhs: Mat<f64>) -> Mat<f64> {
        let par = faer::get_global_parallelism();
        let symbolic = &self.symbolic.inner;
        let mut workspace =
            MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(rhs.ncols(), par));
        LltRef::new(symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs.as_mut(),
            par,
            MemStack::new(&mut workspace),
        );
        rhs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// The 1D Laplacian tridiag(−1, 2, −1) of order `n`, lower triangle.
    fn laplacian(n: usize) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            t.push(Triplet::new(i, i, 2.0));
            if i + 1 < n {
                t.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn solves_the_laplacian_and_counts_its_factor() {
        let n = 50;
        let a = laplacian(n);
        let symbolic = SymbolicCholesky::analyse(a.as_ref()).unwrap();
        // The Cholesky factor of a tridiagonal matrix is bidiagonal: 2n − 1 entries.
        assert_eq!(symbolic.factor_entries(), 2 * n - 1);
        assert!(symbolic.factor_bytes() >= 8 * (2 * n as u64 - 1));
        // u_i = i(n + 1 − i)/2 (indices from 1) solves A u = 1.
        let x = symbolic
            .factorise(a.as_ref())
            .unwrap()
            .solve(Mat::from_fn(n, 1, |_, _| 1.0));
        for i in 0..n {
            let k = (i + 1) as f64;
            let exact = k * (n as f64 + 1.0 - k) / 2.0;
            assert!((x[(i, 0)] - exact).abs() < 1e-10 * exact, "{i}");
        }
    }

    #[test]
    fn refuses_a_factor_beyond_the_limit() {
        let symbolic = SymbolicCholesky::analyse(laplacian(100).as_ref()).unwrap();
        let needed = symbolic.factor_bytes();
        assert_eq!(symbolic.check_memory(None), Ok(()));
        assert_eq!(symbolic.check_memory(Some(needed)), Ok(()));
        assert_eq!(
            symbolic.check_memory(Some(needed - 1)),
            Err(FactorTooLarge {
                needed,
                limit: needed - 1
            })
        );
    }

    #[test]
    fn an_indefinite_matrix_fails_to_factorise() {
        let t = [
            Triplet::new(0, 0, 1.0),
            Triplet::new(1, 0, 2.0),
            Triplet::new(1, 1, 1.0),
        ];
        let a = SparseColMat::try_new_from_triplets(2, 2, &t).unwrap();
        let symbolic = SymbolicCholesky::analyse(a.as_ref()).unwrap();
        assert!(symbolic.factorise(a.as_ref()).is_err());
    }
}
