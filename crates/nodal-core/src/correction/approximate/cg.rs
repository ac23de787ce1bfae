//! Preconditioned conjugate gradients or conjugate residuals on the pinned `S`, `D` right-hand
//! sides at once (as `D` independent systems when the node metric does not couple the
//! components, as one system of `D N` unknowns when it does), stopped on the compatibility
//! defect itself.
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

use super::super::metric::NodeMetric;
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

/// The Krylov inner products: componentwise `(Σ_j a_j^c b_j^c)_c` for decoupled systems, their
/// sum `Σ_c Σ_j a_j^c b_j^c` in every component for a coupled one.
fn dot<const D: usize, P: NodeMetric<D>>(a: &[Point<D>], b: &[Point<D>]) -> Point<D> {
    let by_component = chunked_sum(a.len(), |j| a[j].component_mul(&b[j]));
    if P::COUPLED {
        Point::<D>::repeat(by_component.sum())
    } else {
        by_component
    }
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
pub(crate) struct Solution<const D: usize> {
    pub(crate) mu: Vec<Point<D>>,
    pub(crate) iterations: usize,
    /// `‖∇̃*1‖_L2` of the true residual `C̃ = C + S μ` at exit.
    pub(crate) defect: f64,
}

/// The Krylov method of the approximate correction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Krylov {
    /// Preconditioned conjugate gradients: minimise the `S`-norm of the error over the
    /// Krylov space (`α = (r, z) / (p, S p)`, `β = (r', z') / (r, z)`).
    ConjugateGradient,
    /// Preconditioned conjugate residuals: minimise `rᵀ P r` over the same space
    /// (`α = (z, S z) / (S p, P S p)`, `β = (z', S z') / (z, S z)`), monotone in that norm; with
    /// `P = diag(S)⁻¹` close to the stopping norm `Σ_j |r_j|² / V_j`.
    #[default]
    ConjugateResidual,
}

/// The masked preconditioner: `z = P(r)` with `r` zeroed on the pinned nodes.
struct Masked<'a, const D: usize, F> {
    pinned: &'a [bool],
    precondition: F,
}

impl<const D: usize, F: Fn(&[Point<D>]) -> Vec<Point<D>>> Masked<'_, D, F> {
    fn apply(&self, r: &[Point<D>]) -> Vec<Point<D>> {
        let free: Vec<Point<D>> = r
            .iter()
            .zip(self.pinned)
            .map(|(r, &p)| if p { Point::<D>::zeros() } else { *r })
            .collect();
        (self.precondition)(&free)
    }
}

/// `x += α y` componentwise.
fn axpy<const D: usize>(x: &mut [Point<D>], alpha: &Point<D>, y: &[Point<D>]) {
    x.par_iter_mut()
        .zip(y)
        .for_each(|(x, y)| *x += y.component_mul(alpha));
}

/// `p = z + β p` componentwise.
fn xpay<const D: usize>(p: &mut [Point<D>], beta: &Point<D>, z: &[Point<D>]) {
    p.par_iter_mut()
        .zip(z)
        .for_each(|(p, z)| *p = z + p.component_mul(beta));
}

/// Iterations of `method` from `(μ, r)` until the recurrence residual meets `tolerance` or the
/// iteration count reaches `max_iterations`.
#[allow(clippy::too_many_arguments)]
fn sweep<const D: usize, P: NodeMetric<D>, F: Fn(&[Point<D>]) -> Vec<Point<D>>>(
    method: Krylov,
    s: &CompatibilityOperator<'_, D, P>,
    p_inv: &Masked<'_, D, F>,
    mu: &mut [Point<D>],
    r: &mut [Point<D>],
    iterations: &mut usize,
    tolerance: f64,
    max_iterations: usize,
) {
    let mut z = p_inv.apply(r);
    let mut p = z.clone();
    let done =
        |r: &[Point<D>], k: usize| defect_norm(r, s.volumes) <= tolerance || k >= max_iterations;
    match method {
        Krylov::ConjugateGradient => {
            let mut rz = dot::<D, P>(r, &z);
            while !done(r, *iterations) {
                let q = s.apply(&p);
                let alpha = ratio(&rz, &dot::<D, P>(&p, &q));
                axpy(mu, &alpha, &p);
                axpy(r, &-alpha, &q);
                *iterations += 1;
                z = p_inv.apply(r);
                let rz_new = dot::<D, P>(r, &z);
                xpay(&mut p, &ratio(&rz_new, &rz), &z);
                rz = rz_new;
            }
        }
        Krylov::ConjugateResidual => {
            let mut sz = s.apply(&z);
            let mut sp = sz.clone();
            let mut zsz = dot::<D, P>(&z, &sz);
            while !done(r, *iterations) {
                let psp = p_inv.apply(&sp);
                let alpha = ratio(&zsz, &dot::<D, P>(&sp, &psp));
                axpy(mu, &alpha, &p);
                axpy(r, &-alpha, &sp);
                axpy(&mut z, &-alpha, &psp);
                *iterations += 1;
                sz = s.apply(&z);
                let zsz_new = dot::<D, P>(&z, &sz);
                let beta = ratio(&zsz_new, &zsz);
                xpay(&mut p, &beta, &z);
                xpay(&mut sp, &beta, &sz);
                zsz = zsz_new;
            }
        }
    }
}

/// `method` for `S μ = −C` with `μ = 0` on `pinned`, preconditioner `z = P(r)` (applied to `r`
/// zeroed on the pinned nodes; it must keep them zero), until `‖∇̃*1‖_L2 ≤ tolerance` or
/// `max_iterations` iterations.
pub(super) fn solve<const D: usize, P: NodeMetric<D>>(
    method: Krylov,
    s: &CompatibilityOperator<'_, D, P>,
    c: &[Point<D>],
    pinned: &[bool],
    precondition: impl Fn(&[Point<D>]) -> Vec<Point<D>>,
    tolerance: f64,
    max_iterations: usize,
) -> Solution<D> {
    let p_inv = Masked {
        pinned,
        precondition,
    };
    let mut mu = vec![Point::<D>::zeros(); c.len()];
    let mut r: Vec<Point<D>> = c.iter().map(|c| -c).collect();
    let mut iterations = 0;
    loop {
        sweep(
            method,
            s,
            &p_inv,
            &mut mu,
            &mut r,
            &mut iterations,
            tolerance,
            max_iterations,
        );
        let s_mu = s.apply(&mu);
        r = c.iter().zip(&s_mu).map(|(c, s)| -(c + s)).collect();
        let defect = defect_norm(&r, s.volumes);
        if defect <= tolerance || iterations >= max_iterations {
            return Solution {
                mu,
                iterations,
                defect,
            };
        }
    }
}
