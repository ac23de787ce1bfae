//! The kernel evaluator `W(r, H)` for one kind and support radius.

use super::{KernelError, KernelKind};
use crate::Point;

/// W(r, H) with compact support radius H (W = 0 for r ≥ H), normalised so ∫_{R^D} W dV = 1.
///
/// `W(r) = (σ_D / H^D) f(r/H)`, `dW/dr = (σ_D / H^{D+1}) f'(r/H)` with the shape `f` and
/// constant `σ_D` of [`KernelKind`]. Small and `Copy`: build one per support radius and pass it
/// by value. Only `D = 2` and `D = 3` have normalisation constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel<const D: usize> {
    kind: KernelKind,
    /// `σ_D`.
    sigma: f64,
    support: f64,
    inv_support: f64,
    /// `σ_D / H^D`.
    norm: f64,
    /// `σ_D / H^{D+1}`.
    norm_deriv: f64,
}

impl<const D: usize> Kernel<D> {
    /// The kernel of `kind` with support radius `H = support`.
    /// Err(KernelError::InvalidSupport(H)) for H ≤ 0 or non-finite;
    /// Err(KernelError::UnsupportedDimension(D)) unless D is 2 or 3.
    pub fn new(kind: KernelKind, support: f64) -> Result<Self, KernelError> {
        if !(support > 0.0 && support.is_finite()) {
            return Err(KernelError::InvalidSupport(support));
        }
        let sigma = kind.sigma(D).ok_or(KernelError::UnsupportedDimension(D))?;
        Ok(Self::scaled(kind, sigma, support))
    }

    /// The same kind with support radius `H = support`: equal to
    /// `Kernel::new(self.kind(), support)`, without looking `σ_D` up again (for per-pair
    /// supports `H_ij`).
    ///
    /// # Errors
    /// [`KernelError::InvalidSupport`] for `H ≤ 0` or non-finite.
    pub fn with_support(&self, support: f64) -> Result<Self, KernelError> {
        if !(support > 0.0 && support.is_finite()) {
            return Err(KernelError::InvalidSupport(support));
        }
        Ok(Self::scaled(self.kind, self.sigma, support))
    }

    fn scaled(kind: KernelKind, sigma: f64, support: f64) -> Self {
        let inv_support = 1.0 / support;
        let norm = sigma * inv_support.powi(D as i32);
        Self {
            kind,
            sigma,
            support,
            inv_support,
            norm,
            norm_deriv: norm * inv_support,
        }
    }

    /// The kernel shape.
    pub fn kind(&self) -> KernelKind {
        self.kind
    }

    /// The support radius `H`.
    pub fn support(&self) -> f64 {
        self.support
    }

    /// `W(r) = (σ_D / H^D) f(|r|/H)` (`0` for `|r| ≥ H`).
    #[inline]
    pub fn value(&self, r: f64) -> f64 {
        self.norm * self.kind.shape(r.abs() * self.inv_support).0
    }

    /// `dW/dr = (σ_D / H^{D+1}) f'(r/H)` for `r ≥ 0` (odd extension for `r < 0`).
    #[inline]
    pub fn derivative(&self, r: f64) -> f64 {
        self.norm_deriv * self.kind.shape(r.abs() * self.inv_support).1 * r.signum()
    }

    /// ∇_{x_i} W(|x_i − x_j|) with `xij = x_i − x_j`: W'(r) xij / r (0 at r = 0).
    #[inline]
    pub fn gradient(&self, xij: &Point<D>) -> Point<D> {
        self.value_and_gradient(xij).1
    }

    /// (W, ∇W) in one evaluation, for pair loops: `(W(r), W'(r) xij / r)` with `r = |xij|`.
    #[inline]
    pub fn value_and_gradient(&self, xij: &Point<D>) -> (f64, Point<D>) {
        let r = xij.norm();
        let (f, df) = self.kind.shape(r * self.inv_support);
        let scale = if r > 0.0 {
            self.norm_deriv * df / r
        } else {
            0.0
        };
        (self.norm * f, xij * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn invalid_support_is_rejected() {
        for h in [0.0, -1.0, f64::INFINITY] {
            assert_eq!(
                Kernel::<2>::new(KernelKind::WendlandC2, h),
                Err(KernelError::InvalidSupport(h))
            );
        }
        let e = Kernel::<3>::new(KernelKind::CubicSpline, f64::NAN).unwrap_err();
        assert!(matches!(e, KernelError::InvalidSupport(v) if v.is_nan()));
        assert!(e.to_string().contains("NaN"));
        assert_eq!(
            Kernel::<4>::new(KernelKind::CubicSpline, 1.0),
            Err(KernelError::UnsupportedDimension(4))
        );
    }

    #[test]
    fn with_support_equals_new() {
        let k = Kernel::<2>::new(KernelKind::WendlandC2, 1.0).unwrap();
        assert_eq!(
            k.with_support(0.37),
            Kernel::<2>::new(KernelKind::WendlandC2, 0.37)
        );
        assert_eq!(k.with_support(0.0), Err(KernelError::InvalidSupport(0.0)));
    }

    #[test]
    fn accessors() {
        let k = Kernel::<3>::new(KernelKind::QuinticSpline, 0.3).unwrap();
        assert_eq!((k.kind(), k.support()), (KernelKind::QuinticSpline, 0.3));
    }

    fn check_support_and_monotone<const D: usize>() {
        for kind in KernelKind::ALL {
            let k = Kernel::<D>::new(kind, 0.7).unwrap();
            for r in [0.7, 0.7 * (1.0 + 1e-15), 1.0, 100.0] {
                assert_eq!(
                    (k.value(r), k.derivative(r)),
                    (0.0, 0.0),
                    "{kind:?} r = {r}"
                );
            }
            let mut x = Point::<D>::zeros();
            x[0] = 0.7;
            assert_eq!(k.value_and_gradient(&x), (0.0, Point::<D>::zeros()));
            assert_eq!(k.gradient(&Point::zeros()), Point::<D>::zeros());
            assert!(k.derivative(0.0).abs() <= 1e-14 * k.value(0.0) / 0.7);
            let n = 2000;
            let mut prev = f64::INFINITY;
            for i in 0..n {
                let r = 0.7 * i as f64 / n as f64;
                let w = k.value(r);
                assert!(
                    w > 0.0 && w < prev,
                    "{kind:?} D = {D} r = {r}: {w} vs {prev}"
                );
                assert!(i == 0 || k.derivative(r) < 0.0, "{kind:?} D = {D} r = {r}");
                prev = w;
            }
        }
    }

    #[test]
    fn compact_support_positive_decreasing() {
        check_support_and_monotone::<2>();
        check_support_and_monotone::<3>();
    }

    #[test]
    fn continuity_at_breakpoints() {
        for kind in KernelKind::ALL {
            let k = Kernel::<2>::new(kind, 1.0).unwrap();
            let (w0, dmax) = (k.value(0.0), 10.0 * k.value(0.0));
            for &b in kind.breakpoints().iter().skip(1) {
                let (lo, hi) = (b * (1.0 - 1e-12), b * (1.0 + 1e-12));
                assert!(
                    (k.value(lo) - k.value(hi)).abs() <= 1e-10 * w0,
                    "{kind:?} W at {b}"
                );
                let jump = (k.derivative(lo) - k.derivative(hi)).abs();
                assert!(jump <= 1e-10 * dmax, "{kind:?} W' at {b}: jump {jump}");
            }
            // W → 0 continuously at the support edge (no step).
            assert!(k.value(1.0 - 1e-6) < 1e-9 * w0);
        }
    }

    /// `|∇W − ∇_FD W| ≤ 1e-6 max(|∇W|, 1e-3 W(0)/H)`, central differences with step `1e-6 H`.
    fn check_gradient_fd<const D: usize>(
        kind: KernelKind,
        x: Point<D>,
    ) -> Result<(), TestCaseError> {
        let h = 1.3;
        let k = Kernel::<D>::new(kind, h).unwrap();
        let (w, g) = k.value_and_gradient(&x);
        prop_assert_eq!(w, k.value(x.norm()));
        let step = 1e-6 * h;
        let fd = Point::<D>::from_fn(|c, _| {
            let mut e = Point::<D>::zeros();
            e[c] = step;
            (k.value((x + e).norm()) - k.value((x - e).norm())) / (2.0 * step)
        });
        let scale = g.norm().max(1e-3 * k.value(0.0) / h);
        prop_assert!(
            (g - fd).norm() <= 1e-6 * scale,
            "{:?}: {:?} vs {:?}",
            kind,
            g,
            fd
        );
        Ok(())
    }

    proptest! {
        #[test]
        fn gradient_matches_fd_2d(x in -1.4..1.4f64, y in -1.4..1.4f64, kind in 0usize..4) {
            check_gradient_fd::<2>(KernelKind::ALL[kind], Point::from([x, y]))?;
        }

        #[test]
        fn gradient_matches_fd_3d(
            x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64, kind in 0usize..4,
        ) {
            check_gradient_fd::<3>(KernelKind::ALL[kind], Point::from([x, y, z]))?;
        }
    }
}
