//! Smoothing kernels `W(r, H)` with compact support radius `H`.
//!
//! Every kernel is written in the normalised distance `q = r/H ∈ [0, 1]` as
//! `W(r) = (σ_D / H^D) f(q)` with a piecewise polynomial shape `f` (zero for `q ≥ 1`) and
//! `σ_D` chosen so that `∫_{R^D} W dV = 1`, i.e. `σ_D = 1 / (|S^{D−1}| ∫_0^1 f(q) q^{D−1} dq)`.
//! [`KernelKind`] names the shape; [`Kernel`] is the `Copy` evaluator for one support radius.
//! [`PairKernels`] caches `W_ij`, `∇W_ij` on the pairs of a stencil set, which every operator and
//! volume reads; [`MAX_MOMENT_CONDITION`] bounds the condition of the kernel moment matrices they
//! invert.

mod error;
mod kind;
mod moment;
mod pairs;
mod radial;
mod shepard_sums;

pub use error::KernelError;
pub use kind::KernelKind;
pub(crate) use moment::conditioned_inverse;
pub use moment::MAX_MOMENT_CONDITION;
pub use pairs::PairKernels;
pub use radial::Kernel;
pub use shepard_sums::lattice_shepard_sums;

#[cfg(test)]
mod tests;
