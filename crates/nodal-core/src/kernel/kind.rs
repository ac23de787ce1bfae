//! The kernel shapes `f(q)`, their derivatives and normalisation constants.

/// Which kernel. All are radial, non-negative, decreasing on `[0, H)` and vanish for `r ≥ H`.
///
/// Shapes in `q = r/H` (`(·)_+ = max(·, 0)`):
/// - `CubicSpline` (Monaghan & Lattanzio 1985, M4 with support `H = 2h`):
///   `f = 1 − 6q² + 6q³` on `[0, ½]`, `2(1 − q)³` on `[½, 1]`; `σ_2 = 40/(7π)`, `σ_3 = 8/π`.
/// - `QuinticSpline` (Morris 1996, M6 with support `H = 3h`):
///   `f = (1 − q)⁵_+ − 6(⅔ − q)⁵_+ + 15(⅓ − q)⁵_+`; `σ_2 = 3²·243·7/(478π)`,
///   `σ_3 = 3³·243/(120π)` (the M6 constants `7/(478π)`, `1/(120π)` rescaled from `h` to `H`).
/// - `WendlandC2` (Wendland 1995): `f = (1 − q)⁴_+ (1 + 4q)`; `σ_2 = 7/π`, `σ_3 = 21/(2π)`.
/// - `WendlandC4` (Wendland 1995): `f = (1 − q)⁶_+ (1 + 6q + 35q²/3)`; `σ_2 = 9/π`,
///   `σ_3 = 495/(32π)` (Dehnen & Aly 2012, Table 1).
///
/// The constants were checked by 30-digit quadrature of `|S^{D−1}| ∫_0^1 f q^{D−1} dq` and are
/// re-checked by the unit-integral tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelKind {
    /// Cubic B-spline M4.
    CubicSpline,
    /// Quintic B-spline M6.
    QuinticSpline,
    /// Wendland `C²` function `ψ_{3,1}` (positive definite in `R^D`, `D ≤ 3`).
    WendlandC2,
    /// Wendland `C⁴` function `ψ_{3,2}`.
    WendlandC4,
}

const PI: f64 = std::f64::consts::PI;

impl KernelKind {
    /// Every kind, in declaration order.
    pub const ALL: [KernelKind; 4] = [
        KernelKind::CubicSpline,
        KernelKind::QuinticSpline,
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
    ];

    /// snake_case name: "cubic_spline", "quintic_spline", "wendland_c2", "wendland_c4".
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::QuinticSpline => "quintic_spline",
            KernelKind::WendlandC2 => "wendland_c2",
            KernelKind::WendlandC4 => "wendland_c4",
        }
    }

    /// The kind whose [`name`](Self::name) is `s` (exact match), if any.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Smallest support ratio H/h accepted for a cloud of spacing h.
    ///
    /// Rule, the same for every kernel: the smallest ratio, rounded up to one decimal, at which
    /// the whole first lattice shell *in 3D* — axis neighbours at `h`, face diagonals at `√2 h`,
    /// body diagonals at `√3 h` — carries weight `W > 10⁻³ W(0)`. With `q*` the root of
    /// `f(q*) = 10⁻³ f(0)`, that is `H/h ≥ √3 / q*`:
    /// - cubic spline: `q* = 0.9206`, `√3/q* = 1.881` → **1.9**;
    /// - quintic spline: `q* = 0.8065`, `√3/q* = 2.148` → **2.2** (M6 decays faster: its last
    ///   third carries little weight);
    /// - Wendland C2: `q* = 0.8780`, `√3/q* = 1.973` → **2.0**;
    /// - Wendland C4: `q* = 0.7941`, `√3/q* = 2.181` → **2.2** (`(1 − q)⁶` is flat at the edge).
    ///
    /// Why the full shell and not only the `2D` axis neighbours at `h`: the moment matrices of
    /// RSPH1 (`Σ_j V_j ∇W_ij ⊗ x_ji`) and MLS (`Σ_j W_ij p_j p_jᵀ`) need weighted neighbours
    /// spread in all directions, and jitter moves neighbours outwards. If every node is moved by
    /// at most `a h` along each axis, an axis neighbour ends within `|(1 + 2a, 2a, 2a)| h`; for
    /// `a = 0.25` that is `1.66 h < √3 h`, so its `2D` axis neighbours stay weighted. For
    /// `a = 0.5` (±50 % jitter) the worst case (`√(4 + 2) h` in 3D) is not covered, only the
    /// typical one; invertibility is then an empirical property to be checked per cloud. This is
    /// a floor, not a recommendation: accuracy usually wants more (`H ≈ 2.6 h` for Wendland C2,
    /// docs/theory.md).
    pub fn min_support_ratio(self) -> f64 {
        match self {
            KernelKind::CubicSpline => 1.9,
            KernelKind::QuinticSpline => 2.2,
            KernelKind::WendlandC2 => 2.0,
            KernelKind::WendlandC4 => 2.2,
        }
    }

    /// Normalisation `σ_D` of the shape `f` (see the type's table); `None` unless `d` is 2 or 3.
    pub(crate) fn sigma(self, d: usize) -> Option<f64> {
        let s = match (self, d) {
            (KernelKind::CubicSpline, 2) => 40.0 / (7.0 * PI),
            (KernelKind::CubicSpline, 3) => 8.0 / PI,
            (KernelKind::QuinticSpline, 2) => 9.0 * 243.0 * 7.0 / (478.0 * PI),
            (KernelKind::QuinticSpline, 3) => 27.0 * 243.0 / (120.0 * PI),
            (KernelKind::WendlandC2, 2) => 7.0 / PI,
            (KernelKind::WendlandC2, 3) => 21.0 / (2.0 * PI),
            (KernelKind::WendlandC4, 2) => 9.0 / PI,
            (KernelKind::WendlandC4, 3) => 495.0 / (32.0 * PI),
            _ => return None,
        };
        Some(s)
    }

    /// `(f(q), f'(q))` for `q ≥ 0`; both are `0` for `q ≥ 1`.
    ///
    /// Derivatives: cubic `−12q + 18q²` on `[0, ½]`, `−6(1 − q)²` on `[½, 1]`; quintic
    /// `−5[(1 − q)⁴_+ − 6(⅔ − q)⁴_+ + 15(⅓ − q)⁴_+]`; Wendland C2 `−20q(1 − q)³_+`;
    /// Wendland C4 `−(56/3) q (1 − q)⁵_+ (1 + 5q)`.
    #[inline]
    pub(crate) fn shape(self, q: f64) -> (f64, f64) {
        let a = (1.0 - q).max(0.0);
        match self {
            KernelKind::CubicSpline => {
                if q <= 0.5 {
                    (1.0 + q * q * (6.0 * q - 6.0), q * (18.0 * q - 12.0))
                } else {
                    (2.0 * a * a * a, -6.0 * a * a)
                }
            }
            KernelKind::QuinticSpline => {
                let b = (2.0 / 3.0 - q).max(0.0);
                let c = (1.0 / 3.0 - q).max(0.0);
                let (a4, b4, c4) = (a * a * a * a, b * b * b * b, c * c * c * c);
                (
                    a4 * a - 6.0 * b4 * b + 15.0 * c4 * c,
                    -5.0 * (a4 - 6.0 * b4 + 15.0 * c4),
                )
            }
            KernelKind::WendlandC2 => {
                let a3 = a * a * a;
                (a3 * a * (1.0 + 4.0 * q), -20.0 * q * a3)
            }
            KernelKind::WendlandC4 => {
                let a5 = a * a * a * a * a;
                (
                    a5 * a * (1.0 + q * (6.0 + q * 35.0 / 3.0)),
                    -56.0 / 3.0 * q * a5 * (1.0 + 5.0 * q),
                )
            }
        }
    }

    /// Breakpoints of the piecewise polynomial `f` in `[0, 1]`, ends included.
    #[cfg(test)]
    pub(crate) fn breakpoints(self) -> &'static [f64] {
        match self {
            KernelKind::CubicSpline => &[0.0, 0.5, 1.0],
            KernelKind::QuinticSpline => &[0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0],
            KernelKind::WendlandC2 | KernelKind::WendlandC4 => &[0.0, 1.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for k in KernelKind::ALL {
            assert_eq!(KernelKind::from_name(k.name()), Some(k));
        }
        assert_eq!(KernelKind::from_name("wendland"), None);
        assert_eq!(KernelKind::from_name("Cubic_Spline"), None);
        assert_eq!(KernelKind::WendlandC4.name(), "wendland_c4");
    }

    #[test]
    fn shape_is_zero_beyond_one_and_derivative_matches() {
        for k in KernelKind::ALL {
            for q in [1.0, 1.0 + 1e-12, 1.5, 10.0] {
                assert_eq!(k.shape(q), (0.0, 0.0), "{k:?} q = {q}");
            }
            // f'(0) = 0 (smooth peak), up to the rounding of ⅓ and ⅔ in the quintic.
            assert!(
                k.shape(0.0).1.abs() <= 1e-15,
                "{k:?}: f'(0) = {}",
                k.shape(0.0).1
            );
            for i in 1..200 {
                let q = i as f64 / 200.0 + 1e-3;
                let eps = 1e-6;
                let fd = (k.shape(q + eps).0 - k.shape(q - eps).0) / (2.0 * eps);
                assert!((fd - k.shape(q).1).abs() < 1e-8, "{k:?} q = {q}");
            }
        }
    }
}
