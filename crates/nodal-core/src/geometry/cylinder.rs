//! Exact signed distance of a finite solid cylinder with flat caps.

use super::{check_finite, Aabb, GeometryError, Sdf};
use crate::Point;

/// The solid cylinder of radius `R` around the axis segment `[a, b]`, with flat caps (in 2D: the
/// rectangle of half-width `R` around the segment).
///
/// With `c = (a + b)/2`, `L = |b − a|`, `u = (b − a)/L`, `y = x − c`, axial coordinate `t = y·u`,
/// radial vector `ρ = y − t u`, `d_r = |ρ| − R` and `d_a = |t| − L/2`:
/// `φ(x) = |(max(d_r, 0), max(d_a, 0))| + min(max(d_r, d_a), 0)` (exact).
#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder<const D: usize> {
    a: Point<D>,
    b: Point<D>,
    radius: f64,
    centre: Point<D>,
    axis: Point<D>,
    half_length: f64,
}

/// Distances and directions of a point relative to the cylinder.
struct Local<const D: usize> {
    d_r: f64,
    d_a: f64,
    /// Unit radial direction `ρ/|ρ|` (zero on the axis).
    e_r: Point<D>,
    /// `sign(t) u`.
    e_a: Point<D>,
}

impl<const D: usize> Cylinder<D> {
    /// `Err(NonFinitePoint)` for non-finite ends, `Err(ZeroAxis)` if `a = b`,
    /// `Err(NonPositiveRadius)` unless `0 < radius < ∞`.
    pub fn new(a: Point<D>, b: Point<D>, radius: f64) -> Result<Self, GeometryError> {
        check_finite(&a)?;
        check_finite(&b)?;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(GeometryError::NonPositiveRadius(radius));
        }
        let len = (b - a).norm();
        if !(len > 0.0 && len.is_finite()) {
            return Err(GeometryError::ZeroAxis(a.iter().copied().collect()));
        }
        Ok(Self {
            a,
            b,
            radius,
            centre: (a + b) * 0.5,
            axis: (b - a) / len,
            half_length: 0.5 * len,
        })
    }

    fn local(&self, x: &Point<D>) -> Local<D> {
        let y = x - self.centre;
        let t = y.dot(&self.axis);
        let rho = y - self.axis * t;
        let r = rho.norm();
        Local {
            d_r: r - self.radius,
            d_a: t.abs() - self.half_length,
            e_r: if r > 0.0 { rho / r } else { Point::zeros() },
            e_a: if t >= 0.0 { self.axis } else { -self.axis },
        }
    }
}

impl<const D: usize> Sdf<D> for Cylinder<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        let l = self.local(x);
        l.d_r.max(0.0).hypot(l.d_a.max(0.0)) + l.d_r.max(l.d_a).min(0.0)
    }

    /// Outside: `(max(d_r, 0) e_r + max(d_a, 0) e_a) / φ`; inside: `e_r` if `d_r > d_a`, else
    /// `e_a = sign(t) u`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        let l = self.local(x);
        let (pr, pa) = (l.d_r.max(0.0), l.d_a.max(0.0));
        let out = pr.hypot(pa);
        if out > 0.0 {
            (l.e_r * pr + l.e_a * pa) / out
        } else if l.d_r > l.d_a {
            l.e_r
        } else {
            l.e_a
        }
    }

    /// `[min(a, b) − R s, max(a, b) + R s]` with `s_k = √(1 − u_k²)`, the half-extent along `e_k`
    /// of a cap (a disk, or in 2D a segment, of radius `R` orthogonal to `u`): tight.
    fn bounding_box(&self) -> Aabb<D> {
        let s = self
            .axis
            .map(|u| (1.0 - u * u).max(0.0).sqrt() * self.radius);
        Aabb::new(self.a.inf(&self.b) - s, self.a.sup(&self.b) + s)
    }

    /// In 2D the four corners `a ± R n`, `b ± R n` (`n ⊥ u`); in 3D the cap rims are curves,
    /// not points: none.
    fn feature_points(&self) -> Vec<Point<D>> {
        if D != 2 {
            return Vec::new();
        }
        let mut n = Point::<D>::zeros();
        n[0] = -self.axis[1];
        n[1] = self.axis[0];
        let off = n * self.radius;
        vec![self.a - off, self.a + off, self.b + off, self.b - off]
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::assert_gradient_fd;
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn rectangle_in_2d_tilted() {
        // Axis from (0,0) to (3,4) (length 5), half-width 1: a rotated 5 × 2 rectangle.
        let c = Cylinder::new(Point::from([0.0, 0.0]), Point::from([3.0, 4.0]), 1.0).unwrap();
        let u = Point::from([0.6, 0.8]);
        let n = Point::from([-0.8, 0.6]);
        let mid = Point::from([1.5, 2.0]);
        assert_relative_eq!(c.distance(&mid), -1.0, epsilon = 1e-14);
        assert_relative_eq!(c.distance(&(mid + n * 3.0)), 2.0, epsilon = 1e-14);
        assert_relative_eq!(c.distance(&(mid + u * 2.4)), -0.1, epsilon = 1e-14);
        // beyond the corner b + n: Euclidean distance to the corner
        let p = Point::from([3.0, 4.0]) + n * 5.0 + u * 3.0;
        assert_relative_eq!(c.distance(&p), 5.0, epsilon = 1e-14);
        for f in c.feature_points() {
            assert!(c.distance(&f).abs() < 1e-14);
        }
        let bb = c.bounding_box();
        assert_relative_eq!(bb.min, Point::from([-0.8, -0.6]), epsilon = 1e-14);
        assert_relative_eq!(bb.max, Point::from([3.8, 4.6]), epsilon = 1e-14);
    }

    #[test]
    fn capped_cylinder_in_3d_tilted() {
        let a = Point::from([1.0, 1.0, 1.0]);
        let u = Point::from([1.0, 2.0, 2.0]) / 3.0;
        let b = a + u * 6.0;
        let c = Cylinder::new(a, b, 0.5).unwrap();
        let mid = a + u * 3.0;
        let e = Point::from([2.0, -1.0, 0.0]) / 5f64.sqrt(); // ⊥ u
        assert_relative_eq!(c.distance(&mid), -0.5, epsilon = 1e-14);
        assert_relative_eq!(c.distance(&(mid + e * 2.0)), 1.5, epsilon = 1e-14);
        assert_relative_eq!(c.distance(&(b + u * 0.25)), 0.25, epsilon = 1e-14);
        assert_relative_eq!(c.distance(&(a + u * 0.1)), -0.1, epsilon = 1e-14);
        // beyond the rim of cap a: distance to the rim circle
        assert_relative_eq!(c.distance(&(a - u * 3.0 + e * 4.5)), 5.0, epsilon = 1e-14);
        assert!(c.feature_points().is_empty());
        // The box contains samples of the rims and is tight in each direction.
        let bb = c.bounding_box();
        let v = u.cross(&e);
        for i in 0..64 {
            let th = i as f64 * std::f64::consts::TAU / 64.0;
            let rim = (e * th.cos() + v * th.sin()) * 0.5;
            assert!(
                bb.expanded(1e-12).contains(&(a + rim)) && bb.expanded(1e-12).contains(&(b + rim))
            );
        }
        let s = u.map(|uk| (1.0 - uk * uk).sqrt() * 0.5);
        assert_relative_eq!(bb.min, a.inf(&b) - s);
    }

    #[test]
    fn invalid_inputs() {
        let p = Point::from([1.0, 2.0]);
        assert_eq!(
            Cylinder::new(p, p, 1.0),
            Err(GeometryError::ZeroAxis(vec![1.0, 2.0]))
        );
        assert_eq!(
            Cylinder::new(p, p * 2.0, f64::NAN).unwrap_err().to_string(),
            GeometryError::NonPositiveRadius(f64::NAN).to_string()
        );
    }

    proptest! {
        #[test]
        fn gradient_unit_and_matches_fd(x in -2.0..5.0f64, y in -2.0..5.0f64, z in -2.0..5.0f64) {
            let c = Cylinder::new(Point::from([0.0, 0.5, 0.0]), Point::from([2.0, 1.0, 3.0]), 0.7).unwrap();
            let p = Point::from([x, y, z]);
            let l = c.local(&p);
            // Away from the medial set (axis, the cone d_r = d_a inside, the rims) φ is smooth.
            prop_assume!(l.d_r.abs() > 1e-3 && l.d_a.abs() > 1e-3 && (l.d_r - l.d_a).abs() > 1e-3);
            prop_assume!(l.d_r + 0.7 > 1e-3);
            prop_assert!((c.gradient(&p).norm() - 1.0).abs() < 1e-12);
            assert_gradient_fd(&c, &p, 1e-6);
        }
    }
}
