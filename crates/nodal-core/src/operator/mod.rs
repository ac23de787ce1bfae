//! Meshless operators on a cloud, as per-pair coefficients on the stencils.
//!
//! A gradient is stored in difference form, `∇_i u = Σ_{j ∈ N(i)} a_ij (u_j − u_i)`, one vector
//! `a_ij ∈ R^D` per directed pair of the CSR list (self excluded). In the notation of
//! `METHOD.md`, `A_ij = a_ij` for `j ≠ i` and `A_ii = −Σ_j a_ij`, so every operator of this form
//! is zero-order consistent by construction.

mod correction;
mod gradient;
mod pair_kernels;

pub use correction::{correct_exact, corrected_coefficients, Corrected, CorrectionError};
pub use gradient::Gradient;
pub use pair_kernels::PairKernels;
