//! Boundaries without boundary nodes (`docs/theory.md` §4; G. Fougeron, D. Aubry, *Imposition of
//! boundary conditions for elliptic equations in the context of non boundary fitted meshless
//! methods*, CMAME 343 (2019) 506–529).
//!
//! The cloud is the generator's layout restricted to `φ < 0`; the boundary is carried by
//! boundary points `b = (i, o)` on segments from an inside node `i` to an outside site `o`.
//! The pipeline:
//!
//! 1. [`lattice_outside_sites`]: the sites of the generator's lattice that the restriction
//!    removed (or any outside samples of the caller's choice);
//! 2. [`BoundaryPoints::pair`]: `x_b = crossing(φ, x_i, x_o)`, `n_b = ∇φ/|∇φ|` at `x_b`, and the
//!    weights `s_b` that split each node's clipped-Voronoi boundary measure `s_i`
//!    ([`node_shares`]); [`BoundaryPoints::fixed`] then enforces the geometric precondition;
//! 3. [`matrix_volumes`] `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)` and
//!    [`embedded_compatibility_vectors`], the defects `C_j = Σ_i M_i A_ij − G_j` of the embedded
//!    Stokes identity `Σ_i M_i ∇_i u = Σ_b Γ_b u_{i(b)}`;
//! 4. [`correct_exact`](crate::correction::correct_exact) with matrix volumes: the least-change
//!    correction `λ_ij = W_ij M_iᵀ r_ij(μ)` with one coupled `DN × DN` solve, or
//!    [`correct_approximate`](crate::correction::correct_approximate), its iteration to a
//!    target defect (both in [`correction`](crate::correction)).

mod compat;
mod error;
mod points;
mod sites;
mod weights;

#[cfg(test)]
pub(crate) mod tests;

pub use compat::{embedded_compatibility_vectors, matrix_volumes, stokes_residual};
pub use error::EmbeddedError;
pub use points::BoundaryPoints;
pub use sites::lattice_outside_sites;
pub use weights::node_shares;
