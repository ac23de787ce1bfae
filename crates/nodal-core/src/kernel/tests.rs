//! Whole-kernel checks: unit integral by exact quadrature and the support-ratio floor.

use super::{Kernel, KernelKind};
use crate::quadrature::gauss_legendre;

/// `∫_{R^D} W dV = |S^{D−1}| Σ_pieces ∫ W(r) r^{D−1} dr`, Gauss–Legendre with 12 points on each
/// polynomial piece: the integrand has degree ≤ 13 + (D − 1) ≤ 23 = 2·12 − 1, so the rule is
/// exact and only round-off remains.
fn integral<const D: usize>(k: &Kernel<D>) -> f64 {
    let sphere = match D {
        2 => 2.0 * std::f64::consts::PI,
        3 => 4.0 * std::f64::consts::PI,
        _ => f64::NAN,
    };
    let gl = gauss_legendre(12);
    let h = k.support();
    let b = k.kind().breakpoints();
    let mut sum = 0.0;
    for piece in b.windows(2) {
        let (lo, hi) = (piece[0] * h, piece[1] * h);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for &(x, w) in &gl {
            let r = mid + half * x;
            sum += w * half * k.value(r) * r.powi(D as i32 - 1);
        }
    }
    sphere * sum
}

#[test]
fn quadrature_is_exact_on_monomials() {
    let gl = gauss_legendre(12);
    for deg in 0..24 {
        let exact = if deg % 2 == 0 {
            2.0 / (deg as f64 + 1.0)
        } else {
            0.0
        };
        let q: f64 = gl.iter().map(|&(x, w)| w * x.powi(deg)).sum();
        assert!((q - exact).abs() < 1e-14, "degree {deg}: {q} vs {exact}");
    }
}

#[test]
fn unit_integral_2d_and_3d() {
    for kind in KernelKind::ALL {
        for h in [1.0, 0.37, 5.0] {
            let i2 = integral(&Kernel::<2>::new(kind, h).unwrap());
            let i3 = integral(&Kernel::<3>::new(kind, h).unwrap());
            assert!((i2 - 1.0).abs() <= 1e-12, "{kind:?} 2D H = {h}: {i2}");
            assert!((i3 - 1.0).abs() <= 1e-12, "{kind:?} 3D H = {h}: {i3}");
        }
    }
}

/// On the lattice `h Z^D` (every node sees the same offsets), count the neighbours `k ≠ 0` with
/// `W(|k| h) > 1e-3 W(0)` at `H = min_support_ratio · h`.
fn weighted_lattice_neighbours<const D: usize>(kind: KernelKind) -> usize {
    let h = 0.1;
    let k = Kernel::<D>::new(kind, kind.min_support_ratio() * h).unwrap();
    let w0 = k.value(0.0);
    let m = 3i64; // offsets in [−3, 3]^D cover the support (ratio < 3)
    let side = (2 * m + 1) as usize;
    (0..side.pow(D as u32))
        .filter(|&idx| {
            let (mut rest, mut r2, mut zero) = (idx, 0.0, true);
            for _ in 0..D {
                let o = (rest % side) as i64 - m;
                rest /= side;
                r2 += (o as f64 * h).powi(2);
                zero &= o == 0;
            }
            !zero && k.value(r2.sqrt()) > 1e-3 * w0
        })
        .count()
}

#[test]
fn min_support_ratio_weights_the_first_shell() {
    for kind in KernelKind::ALL {
        let n2 = weighted_lattice_neighbours::<2>(kind);
        let n3 = weighted_lattice_neighbours::<3>(kind);
        // At least the 2D axis neighbours — in fact the whole first shell, 3^D − 1 nodes.
        assert!(n2 >= 4 && n3 >= 6, "{kind:?}: {n2}, {n3}");
        assert!(n2 >= 8 && n3 >= 26, "{kind:?}: {n2}, {n3}");
        // The rule picks the smallest one-decimal ratio: 0.1 less misses the body diagonal.
        let k = Kernel::<3>::new(kind, (kind.min_support_ratio() - 0.1) * 0.1).unwrap();
        assert!(
            k.value(3f64.sqrt() * 0.1) <= 1e-3 * k.value(0.0),
            "{kind:?}"
        );
    }
}
