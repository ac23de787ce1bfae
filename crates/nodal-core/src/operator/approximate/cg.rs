//! Preconditioned conjugate gradients on the pinned `S`, `D` right-hand sides at once, stopped
//! on the compatibility defect itself.
//!
//! The iterate `μ` is zero at the pinned nodes and so are the search directions; the residual
//! `r = −C − S μ = −C̃` is kept on *all* nodes (the pinned rows are never used by the
//! iteration, only by the stopping test), so `‖∇̃*1‖_L2² = Σ_j |r_j|² / V_j` is known at every
//! step without forming `∇̃`. When the recurrence says the target is met, the true residual is
//! recomputed; if it is not met after all, the iteration restarts from it.
//!
//! Every reduction is a sum of fixed chunks of [`CHUNK`] nodes, the partial sums added in
//! chunk order: the result does not depend on the number of threads.

use rayon::prelude::*;

use super::operator::CompatibilityOperator;
use crate::Point;

/// Nodes per partial sum of a deterministic reduction.
const CHUNK: usize = 2048;

/// `Σ_j f(j)` over `0..n` as chunked partial sums added in a fixed order.
pub(super) fn chunked_sum<const D: usize>(
    n: usize,
    f: impl Fn(usize) -> Point<D> + Sync,
) -> Point<D> {
    let partial: Vec<Point<D>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| (c * CHUNK..n.min((c + 1) * CHUNK)).fold(Point::<D>::zeros(), |s, j| s + f(j)))
        .collect();
    partial.into_iter().fold(Point::<D>::zeros(), |s, x| s + x)
}

/// Componentwise inner products `(Σ_j a_j^c b_j^c)_c`.
fn dot<const D: usize>(a: &[Point<D>], b: &[Point<D>]) -> Point<D> {
    chunked_sum(a.len(), |j| a[j].component_mul(&b[j]))
}

/// `‖∇̃*1‖_L2 = sqrt(Σ_j |C̃_j|² / V_j)` from `r = ±C̃`.
pub(super) fn defect_norm<const D: usize>(r: &[Point<D>], volumes: &[f64]) -> f64 {
    chunked_sum::<1>(r.len(), |j| {
        Point::<1>::new(r[j].norm_squared() / volumes[j])
    })[0]
        .sqrt()
}

/// `a / b` componentwise, 0 where `b` is not positive (a converged or broken-down component).
fn ratio<const D: usize>(a: &Point<D>, b: &Point<D>) -> Point<D> {
    Point::<D>::from_fn(|c, _| if b[c] > 0.0 { a[c] / b[c] } else { 0.0 })
}

/// Outcome of [`solve`].
pub(super) struct Solution<const D: usize> {
    pub(super) mu: Vec<Point<D>>,
    pub(super) iterations: usize,
    /// `‖∇̃*1‖_L2` of the true residual `C̃ = C + S μ` at exit.
    pub(super) defect: f64,
}

/// PCG for `S μ = −C` with `μ = 0` on `pinned`, preconditioner `z = P(r)` (which must vanish
/// on the pinned nodes), until `‖∇̃*1‖_L2 ≤ tolerance` or `max_iterations` products.
pub(super) fn solve<const D: usize>(
    s: &CompatibilityOperator<'_, D>,
    c: &[Point<D>],
    pinned: &[bool],
    precondition: impl Fn(&[Point<D>]) -> Vec<Point<D>>,
    tolerance: f64,
    max_iterations: usize,
) -> Solution<D> {
    let n = c.len();
    let mut mu = vec![Point::<D>::zeros(); n];
    let mut r: Vec<Point<D>> = c.iter().map(|c| -c).collect();
    let mut iterations = 0;
    loop {
        // (Re)start from the residual `r`.
        let free = |r: &[Point<D>]| -> Vec<Point<D>> {
            r.iter()
                .zip(pinned)
                .map(|(r, &p)| if p { Point::<D>::zeros() } else { *r })
                .collect()
        };
        let mut z = precondition(&free(&r));
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        while defect_norm(&r, s.volumes) > tolerance && iterations < max_iterations {
            let q = s.apply(&p);
            let alpha = ratio(&rz, &dot(&p, &q));
            mu.par_iter_mut()
                .zip(&p)
                .for_each(|(m, p)| *m += p.component_mul(&alpha));
            r.par_iter_mut()
                .zip(&q)
                .for_each(|(r, q)| *r -= q.component_mul(&alpha));
            iterations += 1;
            z = precondition(&free(&r));
            let rz_new = dot(&r, &z);
            let beta = ratio(&rz_new, &rz);
            rz = rz_new;
            p.par_iter_mut()
                .zip(&z)
                .for_each(|(p, z)| *p = z + p.component_mul(&beta));
        }
        let s_mu = s.apply(&mu);
        let c_tilde: Vec<Point<D>> = c.iter().zip(&s_mu).map(|(c, s)| c + s).collect();
        let defect = defect_norm(&c_tilde, s.volumes);
        if defect <= tolerance || iterations >= max_iterations {
            return Solution {
                mu,
                iterations,
                defect,
            };
        }
        r = c_tilde.iter().map(|c| -c).collect();
    }
}
