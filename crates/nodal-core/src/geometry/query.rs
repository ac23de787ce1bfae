//! Queries on a signed distance: boundary crossing of a segment and the measure of the domain.

use super::{GeometryError, Sdf};
use crate::Point;
use rayon::prelude::*;

/// Largest number of root-finding iterations in [`crossing`]; the safeguard below halves the
/// bracket at least every third step, so this is never the limiting factor before `2^-66`.
const MAX_ITER: usize = 200;

/// Point where segment [a, b] crosses ∂Ω, for a inside (φ(a) < 0) and b outside (φ(b) ≥ 0).
///
/// Bracketed root of `f(t) = φ(a + t(b − a))` on `[0, 1]` by the Illinois variant of regula falsi
/// (the retained end's `f` is halved when the same end is kept twice), with a bisection step
/// whenever two consecutive steps failed to halve the bracket, so the bracket always shrinks.
/// Stops when `f(t) = 0` or the bracket is shorter than `1e-14` in `t` (i.e. `1e-14 |b − a|` in
/// space), and returns the end of the final bracket with the smaller `|f|`.
/// `Err(GeometryError::NoCrossing{..})` when the endpoints do not bracket a sign change
/// (`φ(a) < 0 ≤ φ(b)` fails, including NaN).
pub fn crossing<const D: usize>(
    sdf: &dyn Sdf<D>,
    a: &Point<D>,
    b: &Point<D>,
) -> Result<Point<D>, GeometryError> {
    let ab = b - a;
    let f = |t: f64| sdf.distance(&(a + ab * t));
    let (phi_a, phi_b) = (f(0.0), f(1.0));
    if !(phi_a < 0.0 && phi_b >= 0.0) {
        return Err(GeometryError::NoCrossing { phi_a, phi_b });
    }
    if phi_b == 0.0 {
        return Ok(*b);
    }
    // Bracket [lo, hi] with f(lo) < 0 < f(hi); fl, fh possibly scaled by Illinois.
    let (mut lo, mut hi, mut fl, mut fh) = (0.0f64, 1.0f64, phi_a, phi_b);
    let (mut f_lo, mut f_hi) = (phi_a, phi_b); // unscaled values at the ends
    let mut side = 0i8; // −1: last step moved lo, +1: moved hi
    let mut slow = 0u8;
    for _ in 0..MAX_ITER {
        let width = hi - lo;
        if width <= 1e-14 {
            break;
        }
        let t = if slow >= 2 {
            slow = 0;
            0.5 * (lo + hi)
        } else {
            let t = lo - fl * width / (fh - fl);
            if t > lo && t < hi {
                t
            } else {
                0.5 * (lo + hi)
            }
        };
        let ft = f(t);
        if ft == 0.0 {
            return Ok(a + ab * t);
        }
        if ft < 0.0 {
            lo = t;
            fl = ft;
            f_lo = ft;
            if side == -1 {
                fh *= 0.5;
            }
            side = -1;
        } else {
            hi = t;
            fh = ft;
            f_hi = ft;
            if side == 1 {
                fl *= 0.5;
            }
            side = 1;
        }
        slow = if hi - lo > 0.5 * width { slow + 1 } else { 0 };
    }
    let t = if f_lo.abs() <= f_hi.abs() { lo } else { hi };
    Ok(a + ab * t)
}

/// Estimate of |Ω| (area/volume): midpoint sampling of the bounding box on a grid with
/// `cells_per_axis` cells along each axis, counting cells whose centre is inside.
///
/// With box `[m, M]`, `n = cells_per_axis`, cell size `δ_k = (M_k − m_k)/n` and centres
/// `c_α = m + (α + ½) ⊙ δ`: `|Ω| ≈ Π_k δ_k · #{α : φ(c_α) < 0}`. Only cells whose centre is
/// within `|δ|/2` of `∂Ω` can be wrong, so the error is at most the measure of the band
/// `{x : dist(x, ∂Ω) ≤ |δ|}` (about `2 |∂Ω| |δ|`). Runs in parallel over cells.
///
/// Errors: `Unbounded` if the bounding box is not finite, `InvalidCellCount` if
/// `cells_per_axis = 0` or `n^D` overflows `usize`.
pub fn estimate_measure<const D: usize>(
    sdf: &dyn Sdf<D>,
    cells_per_axis: usize,
) -> Result<f64, GeometryError> {
    let bb = sdf.bounding_box();
    if !bb.is_finite() {
        return Err(GeometryError::Unbounded {
            min: bb.min.iter().copied().collect(),
            max: bb.max.iter().copied().collect(),
        });
    }
    let n = cells_per_axis;
    let total = u32::try_from(D)
        .ok()
        .and_then(|d| n.checked_pow(d))
        .filter(|&t| t > 0)
        .ok_or(GeometryError::InvalidCellCount(n))?;
    if bb.is_empty() {
        return Ok(0.0);
    }
    let delta = bb.extent() / n as f64;
    let count = (0..total)
        .into_par_iter()
        .filter(|&idx| {
            let mut rest = idx;
            let c = Point::<D>::from_fn(|k, _| {
                let a = rest % n;
                rest /= n;
                bb.min[k] + (a as f64 + 0.5) * delta[k]
            });
            sdf.distance(&c) < 0.0
        })
        .count();
    Ok(count as f64 * delta.iter().product::<f64>())
}

#[cfg(test)]
mod tests {
    use super::super::{Ball, Cuboid, Difference, HalfSpace, Polygon, Shape};
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    #[test]
    fn crossing_disk_exact_point() {
        let d = Ball::new(Point::from([0.0, 0.0]), 1.0).unwrap();
        let x = crossing(&d, &Point::from([0.0, 0.0]), &Point::from([3.0, 0.0])).unwrap();
        assert!((x - Point::from([1.0, 0.0])).norm() < 1e-13);
        // b exactly on the boundary is returned as is
        let b = Point::from([0.0, 1.0]);
        assert_eq!(crossing(&d, &Point::from([0.0, 0.5]), &b), Ok(b));
    }

    #[test]
    fn crossing_errors_without_bracket() {
        let d = Ball::new(Point::from([0.0, 0.0]), 1.0).unwrap();
        let e = crossing(&d, &Point::from([2.0, 0.0]), &Point::from([3.0, 0.0])).unwrap_err();
        assert_eq!(
            e,
            GeometryError::NoCrossing {
                phi_a: 1.0,
                phi_b: 2.0
            }
        );
        let e = crossing(&d, &Point::from([0.0, 0.0]), &Point::from([0.5, 0.0])).unwrap_err();
        assert_eq!(
            e,
            GeometryError::NoCrossing {
                phi_a: -1.0,
                phi_b: -0.5
            }
        );
    }

    proptest! {
        #[test]
        fn crossing_on_boundary_and_segment(
            ax in 0.05..1.95f64, ay in 0.05..0.95f64, th in 0.0..std::f64::consts::TAU, len in 0.1..3.0f64,
        ) {
            // plate with hole: the segment may cross several times; any crossing is valid.
            let plate = Difference::new(
                Box::new(Cuboid::new(Point::from([0.0, 0.0]), Point::from([2.0, 1.0])).unwrap()) as Shape<2>,
                Box::new(Ball::new(Point::from([1.0, 0.5]), 0.25).unwrap()),
            ).unwrap();
            let a = Point::from([ax, ay]);
            let b = a + Point::from([th.cos(), th.sin()]) * len;
            prop_assume!(plate.distance(&a) < 0.0 && plate.distance(&b) >= 0.0);
            let x = crossing(&plate, &a, &b).unwrap();
            prop_assert!(plate.distance(&x).abs() <= 1e-12, "φ(x) = {}", plate.distance(&x));
            // on the segment: collinear and between the ends
            let t = (x - a).dot(&(b - a)) / (b - a).norm_squared();
            prop_assert!((0.0..=1.0).contains(&t));
            prop_assert!((x - (a + (b - a) * t)).norm() <= 1e-14 * len);
        }
    }

    /// Measure of `{x : dist(x, C) ≤ w}` for a circle `C` of radius `r` (w ≤ r): `4π r w`.
    fn circle_band(r: f64, w: f64) -> f64 {
        4.0 * PI * r * w
    }

    #[test]
    fn measure_of_disk_within_band_bound() {
        // Box [−1, 1]², n = 400: δ = 0.005, |δ| = δ√2. The error bound is the band of half-width
        // |δ| around the circle, 4π·1·0.00707 ≈ 0.089 (2.8 % of π); actual errors are far smaller.
        let d = Ball::new(Point::from([0.0, 0.0]), 1.0).unwrap();
        let n = 400;
        let est = estimate_measure(&d, n).unwrap();
        let w = 2.0 / n as f64 * 2f64.sqrt();
        assert!((est - PI).abs() <= circle_band(1.0, w), "est {est}");
        // Regression check, not a bound: the observed error is 3.1e-4, far below the band bound.
        assert!((est - PI).abs() <= 1e-3, "est {est}");
    }

    #[test]
    fn measure_of_plate_with_hole() {
        // Grid cells tile the plate exactly (its box is the bounding box), so only the circle
        // contributes error: ≤ 4π r |δ| with |δ| = √2·(2/n) for n = 400 on [0,2]×[0,1]
        // (δ = (0.005, 0.0025), |δ| ≈ 0.0056): bound ≈ 0.0176.
        let plate = Difference::new(
            Box::new(Cuboid::new(Point::from([0.0, 0.0]), Point::from([2.0, 1.0])).unwrap())
                as Shape<2>,
            Box::new(Ball::new(Point::from([1.0, 0.5]), 0.25).unwrap()),
        )
        .unwrap();
        let n = 400;
        let est = estimate_measure(&plate, n).unwrap();
        let exact = 2.0 - PI * 0.0625;
        let w = (2.0f64 / n as f64).hypot(1.0 / n as f64);
        assert!(
            (est - exact).abs() <= circle_band(0.25, w),
            "est {est} vs {exact}"
        );
    }

    #[test]
    fn measure_of_ball_and_polygon() {
        let b = Ball::new(Point::from([0.0, 0.0, 0.0]), 1.0).unwrap();
        let n = 100;
        let est = estimate_measure(&b, n).unwrap();
        // Band around the unit sphere of half-width w = √3·δ: 4π((1+w)³ − (1−w)³)/3.
        let w = 3f64.sqrt() * 2.0 / n as f64;
        let band = 4.0 * PI * ((1.0 + w).powi(3) - (1.0 - w).powi(3)) / 3.0;
        assert!((est - 4.0 * PI / 3.0).abs() <= band);
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ])
        .unwrap();
        // The L's edges lie on cell faces for even n: exact up to round-off of the cell area.
        assert!((estimate_measure::<2>(&l, 10).unwrap() - 3.0).abs() < 1e-14);
    }

    #[test]
    fn measure_errors() {
        let h = HalfSpace::new(Point::from([0.0, 0.0]), Point::from([1.0, 0.0])).unwrap();
        assert!(matches!(
            estimate_measure(&h, 10),
            Err(GeometryError::Unbounded { .. })
        ));
        let d = Ball::new(Point::from([0.0, 0.0]), 1.0).unwrap();
        assert_eq!(
            estimate_measure(&d, 0),
            Err(GeometryError::InvalidCellCount(0))
        );
        assert_eq!(
            estimate_measure(&d, usize::MAX),
            Err(GeometryError::InvalidCellCount(usize::MAX))
        );
    }
}
