//! Discrete error norms weighted by the nodal volumes.
//!
//! Relative L2: `‖u − u*‖ / ‖u*‖` with `‖u‖² = Σ_i V_i |u_i|²`. Relative H1 *seminorm*:
//! `sqrt(Σ_i V_i |∇_i u − ∇u*(x_i)|²) / sqrt(Σ_i V_i |∇u*(x_i)|²)`, where `∇_i u` is the computed
//! solution's gradient by the discretisation's own operator (as in the `docs/theory.md` prototype)
//! and `∇u*` the exact gradient at the nodes. Relative maximum: `max_i |u_i − u*_i| / max_i |u*_i|`
//! (Euclidean norm `|·|` of vectors).

use nalgebra::SMatrix;
use nodal_core::Point;

/// `sqrt(Σ V_i e_i) / sqrt(Σ V_i r_i)` for per-node squared error `e_i` and reference `r_i`.
fn ratio(volumes: &[f64], pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (e, r) = volumes
        .iter()
        .zip(pairs)
        .fold((0.0, 0.0), |(e, r), (v, (ei, ri))| (e + v * ei, r + v * ri));
    (e / r).sqrt()
}

/// Relative L2 error of a scalar field.
pub fn relative_l2(volumes: &[f64], u: &[f64], exact: &[f64]) -> f64 {
    ratio(
        volumes,
        u.iter().zip(exact).map(|(a, b)| ((a - b) * (a - b), b * b)),
    )
}

/// Relative L2 error of a vector field.
pub fn relative_l2_vector<const D: usize>(
    volumes: &[f64],
    u: &[Point<D>],
    exact: &[Point<D>],
) -> f64 {
    ratio(
        volumes,
        u.iter()
            .zip(exact)
            .map(|(a, b)| ((a - b).norm_squared(), b.norm_squared())),
    )
}

/// Relative H1 seminorm error of a scalar field from its nodal gradients.
pub fn relative_h1_seminorm<const D: usize>(
    volumes: &[f64],
    gradient: &[Point<D>],
    exact: &[Point<D>],
) -> f64 {
    relative_l2_vector(volumes, gradient, exact)
}

/// Relative H1 seminorm error of a vector field from its nodal gradients `(∇u)_cd = ∂u_c/∂x_d`
/// (Frobenius norm).
pub fn relative_h1_seminorm_vector<const D: usize>(
    volumes: &[f64],
    gradient: &[SMatrix<f64, D, D>],
    exact: &[SMatrix<f64, D, D>],
) -> f64 {
    ratio(
        volumes,
        gradient
            .iter()
            .zip(exact)
            .map(|(a, b)| ((a - b).norm_squared(), b.norm_squared())),
    )
}

/// `max_i |u_i − u*_i| / max_i |u*_i|` of a scalar field.
pub fn max_relative(u: &[f64], exact: &[f64]) -> f64 {
    let largest = u
        .iter()
        .zip(exact)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    largest / exact.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// `max_i |u_i − u*_i| / max_i |u*_i|` of a vector field (Euclidean norms).
pub fn max_relative_vector<const D: usize>(u: &[Point<D>], exact: &[Point<D>]) -> f64 {
    let largest = u
        .iter()
        .zip(exact)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).norm()));
    largest / exact.iter().fold(0.0_f64, |m, v| m.max(v.norm()))
}
