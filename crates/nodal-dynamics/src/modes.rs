//! Named initial velocity fields.

/// `kL` of the first bending mode of a clamped–free beam (root of `1 + cos kL cosh kL = 0`).
pub const CANTILEVER_FIRST_MODE_KL: f64 = 1.875_104_068_711_961;

/// The first bending mode of a clamped–free beam of length `L`, as a function of the distance
/// `s` from the clamp: `f(s) = cos ks − cosh ks − Q (sin ks − sinh ks)`, `kL = 1.875104`,
/// `Q = (cos kL + cosh kL)/(sin kL + sinh kL)` (Gray, Monaghan & Swift 2001).
pub fn cantilever_bending(length: f64) -> impl Fn(f64) -> f64 {
    let kl = CANTILEVER_FIRST_MODE_KL;
    let k = kl / length;
    let q = (kl.cos() + kl.cosh()) / (kl.sin() + kl.sinh());
    move |s: f64| (k * s).cos() - (k * s).cosh() - q * ((k * s).sin() - (k * s).sinh())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mode_is_clamped_at_the_root_and_free_at_the_tip() {
        let length = 0.2;
        let f = cantilever_bending(length);
        let step = 1e-5;
        let slope = |s: f64| (f(s + step) - f(s - step)) / (2.0 * step);
        let curvature = |s: f64| (f(s + step) - 2.0 * f(s) + f(s - step)) / (step * step);
        assert!(f(0.0).abs() < 1e-15);
        assert!(slope(step).abs() < 1e-3 * slope(length - step).abs());
        // Zero bending moment at the free end.
        assert!(curvature(length - step).abs() < 1e-3 * curvature(step).abs());
        assert!(1.0 + CANTILEVER_FIRST_MODE_KL.cos() * CANTILEVER_FIRST_MODE_KL.cosh() < 1e-12);
    }
}
