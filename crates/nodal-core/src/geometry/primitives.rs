//! Exact signed distances of the axis-aligned box, the ball and the half-space.

use super::{check_finite, Aabb, BoundaryQuadraturePoint, GeometryError, Sdf};
use crate::Point;

/// The axis-aligned box `(min, max)`. With centre `c = (min + max)/2`, half-extent
/// `e = (max − min)/2` and `q = |x − c| − e` (componentwise):
/// `φ(x) = |max(q, 0)| + min(max_k q_k, 0)` (exact: Euclidean distance outside, the nearest
/// face inside).
#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid<const D: usize> {
    min: Point<D>,
    max: Point<D>,
}

impl<const D: usize> Cuboid<D> {
    /// The lower corner.
    pub fn min(&self) -> Point<D> {
        self.min
    }

    /// The upper corner.
    pub fn max(&self) -> Point<D> {
        self.max
    }

    /// The box `Π_k (min_k, max_k)`. `Err(InvalidBox)` unless both corners are finite and
    /// `min_k < max_k` for every `k`.
    pub fn new(min: Point<D>, max: Point<D>) -> Result<Self, GeometryError> {
        let ok = (0..D).all(|k| min[k].is_finite() && max[k].is_finite() && min[k] < max[k]);
        if !ok {
            return Err(GeometryError::InvalidBox {
                min: min.iter().copied().collect(),
                max: max.iter().copied().collect(),
            });
        }
        Ok(Self { min, max })
    }

    /// `(c, q)` with `c = (min + max)/2` and `q = |x − c| − (max − min)/2`.
    fn centre_and_q(&self, x: &Point<D>) -> (Point<D>, Point<D>) {
        let c = (self.min + self.max) * 0.5;
        let e = (self.max - self.min) * 0.5;
        let q = (x - c).abs() - e;
        (c, q)
    }
}

impl<const D: usize> Sdf<D> for Cuboid<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        let (_, q) = self.centre_and_q(x);
        q.sup(&Point::zeros()).norm() + q.max().min(0.0)
    }

    /// Outside: `sign(x − c) ⊙ max(q, 0) / |max(q, 0)|`; inside: `sign(x_k − c_k) e_k` for the
    /// nearest face `k = argmax q_k`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        let (c, q) = self.centre_and_q(x);
        let s = Point::<D>::from_fn(|k, _| if x[k] >= c[k] { 1.0 } else { -1.0 });
        let out = q.sup(&Point::zeros());
        let len = out.norm();
        if len > 0.0 {
            s.component_mul(&out) / len
        } else {
            let k = q.imax();
            let mut g = Point::zeros();
            g[k] = s[k];
            g
        }
    }

    fn bounding_box(&self) -> Aabb<D> {
        Aabb::new(self.min, self.max)
    }

    fn boundary_quadrature(
        &self,
        length: f64,
        order: usize,
    ) -> Option<Vec<BoundaryQuadraturePoint<D>>> {
        Some(super::boundary_quadrature::cuboid_quadrature(
            self.min, self.max, length, order,
        ))
    }

    /// The `2^D` corners; bit `k` of the corner index selects `max_k` over `min_k`.
    fn feature_points(&self) -> Vec<Point<D>> {
        (0..1usize << D)
            .map(|bits| {
                Point::from_fn(|k, _| {
                    if bits >> k & 1 == 1 {
                        self.max[k]
                    } else {
                        self.min[k]
                    }
                })
            })
            .collect()
    }
}

/// The open ball (disk in 2D) `|x − c| < R`: `φ(x) = |x − c| − R`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ball<const D: usize> {
    centre: Point<D>,
    radius: f64,
}

impl<const D: usize> Ball<D> {
    /// The centre.
    pub fn centre(&self) -> Point<D> {
        self.centre
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// `Err(NonFinitePoint)` for a non-finite centre, `Err(NonPositiveRadius)` unless
    /// `0 < radius < ∞`.
    pub fn new(centre: Point<D>, radius: f64) -> Result<Self, GeometryError> {
        check_finite(&centre)?;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(GeometryError::NonPositiveRadius(radius));
        }
        Ok(Self { centre, radius })
    }
}

impl<const D: usize> Sdf<D> for Ball<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        (x - self.centre).norm() - self.radius
    }

    /// `∇φ = (x − c)/|x − c|`; zero at the centre (where `φ` is not differentiable).
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        let y = x - self.centre;
        let r = y.norm();
        if r > 0.0 {
            y / r
        } else {
            Point::zeros()
        }
    }

    fn bounding_box(&self) -> Aabb<D> {
        Aabb::new(
            self.centre.add_scalar(-self.radius),
            self.centre.add_scalar(self.radius),
        )
    }

    fn boundary_quadrature(
        &self,
        length: f64,
        order: usize,
    ) -> Option<Vec<BoundaryQuadraturePoint<D>>> {
        super::boundary_quadrature::ball_quadrature(self.centre, self.radius, length, order)
    }
}

/// The open half-space `{(x − p)·n < 0}` with unit outward normal `n`: `φ(x) = (x − p)·n`.
#[derive(Clone, Debug, PartialEq)]
pub struct HalfSpace<const D: usize> {
    point: Point<D>,
    normal: Point<D>,
}

impl<const D: usize> HalfSpace<D> {
    /// The half-space behind the plane through `point` with outward `normal` (normalised here).
    /// `Err(NonFinitePoint)` for a non-finite point, `Err(ZeroNormal)` for a zero or non-finite
    /// normal.
    pub fn new(point: Point<D>, normal: Point<D>) -> Result<Self, GeometryError> {
        check_finite(&point)?;
        let len = normal.norm();
        if !(len > 0.0 && len.is_finite()) {
            return Err(GeometryError::ZeroNormal(normal.iter().copied().collect()));
        }
        Ok(Self {
            point,
            normal: normal / len,
        })
    }

    /// The unit outward normal `n`.
    pub fn normal(&self) -> Point<D> {
        self.normal
    }
}

impl<const D: usize> Sdf<D> for HalfSpace<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        (x - self.point).dot(&self.normal)
    }

    fn gradient(&self, _x: &Point<D>) -> Point<D> {
        self.normal
    }

    /// Unbounded, except that for an axis normal `n = ±e_k` (all other components exactly zero)
    /// the `k`-th side is bounded by `p_k`.
    fn bounding_box(&self) -> Aabb<D> {
        let mut b = Aabb::everything();
        let n = &self.normal;
        if let Some(k) =
            (0..D).find(|&k| n.iter().enumerate().all(|(i, v)| (i == k) == (*v != 0.0)))
        {
            if self.normal[k] > 0.0 {
                b.max[k] = self.point[k];
            } else {
                b.min[k] = self.point[k];
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::assert_gradient_fd;
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn unit_box2() -> Cuboid<2> {
        Cuboid::new(Point::from([0.0, 0.0]), Point::from([2.0, 1.0])).unwrap()
    }

    #[test]
    fn cuboid_distances_by_hand() {
        let b = unit_box2();
        // inside: nearest face
        assert_relative_eq!(b.distance(&Point::from([1.0, 0.5])), -0.5);
        assert_relative_eq!(b.distance(&Point::from([0.2, 0.5])), -0.2);
        // outside, face region
        assert_relative_eq!(b.distance(&Point::from([3.0, 0.5])), 1.0);
        // outside, corner region: Euclidean distance to (2, 1)
        assert_relative_eq!(b.distance(&Point::from([5.0, 5.0])), 5.0);
        assert_eq!(b.distance(&Point::from([2.0, 0.3])), 0.0);
        let b3 = Cuboid::new(Point::from([0.0; 3]), Point::from([1.0; 3])).unwrap();
        assert_relative_eq!(b3.distance(&Point::from([2.0, 2.0, 2.0])), 3f64.sqrt());
        assert_relative_eq!(
            b3.distance(&Point::from([0.5, 0.5, 0.9])),
            -0.1,
            epsilon = 1e-15
        );
    }

    #[test]
    fn cuboid_features_are_corners() {
        let f = unit_box2().feature_points();
        assert_eq!(f.len(), 4);
        for c in [[0.0, 0.0], [2.0, 0.0], [0.0, 1.0], [2.0, 1.0]] {
            assert!(f.contains(&Point::from(c)));
        }
        let b3 = Cuboid::new(Point::from([0.0; 3]), Point::from([1.0; 3])).unwrap();
        assert_eq!(b3.feature_points().len(), 8);
    }

    #[test]
    fn ball_and_half_space_by_hand() {
        let d = Ball::new(Point::from([1.0, 1.0]), 2.0).unwrap();
        assert_relative_eq!(d.distance(&Point::from([1.0, 1.0])), -2.0);
        assert_relative_eq!(d.distance(&Point::from([4.0, 5.0])), 3.0);
        assert_eq!(d.gradient(&Point::from([1.0, 1.0])), Point::<2>::zeros());
        assert_eq!(
            d.bounding_box(),
            Aabb::new(Point::from([-1.0, -1.0]), Point::from([3.0, 3.0]))
        );
        let h = HalfSpace::new(Point::from([0.0, 0.0, 1.0]), Point::from([0.0, 0.0, 2.0])).unwrap();
        assert_relative_eq!(h.distance(&Point::from([5.0, -3.0, 0.25])), -0.75);
        assert_eq!(h.normal(), Point::from([0.0, 0.0, 1.0]));
        let bb = h.bounding_box();
        assert_eq!(bb.max[2], 1.0);
        assert!(!bb.is_finite());
        let tilted = HalfSpace::new(Point::from([0.0, 0.0]), Point::from([1.0, 1.0])).unwrap();
        assert_relative_eq!(tilted.distance(&Point::from([1.0, 1.0])), 2f64.sqrt());
        assert_eq!(tilted.bounding_box(), Aabb::everything());
    }

    #[test]
    fn invalid_inputs() {
        let e = Cuboid::new(Point::from([0.0, 1.0]), Point::from([1.0, 1.0])).unwrap_err();
        assert_eq!(
            e,
            GeometryError::InvalidBox {
                min: vec![0.0, 1.0],
                max: vec![1.0, 1.0]
            }
        );
        assert!(matches!(
            Cuboid::new(Point::from([0.0, f64::NAN]), Point::from([1.0, 1.0])),
            Err(GeometryError::InvalidBox { .. })
        ));
        assert_eq!(
            Ball::new(Point::<2>::zeros(), -1.0),
            Err(GeometryError::NonPositiveRadius(-1.0))
        );
        assert_eq!(
            Ball::new(Point::<2>::zeros(), 0.0),
            Err(GeometryError::NonPositiveRadius(0.0))
        );
        assert!(matches!(
            Ball::new(Point::from([f64::INFINITY, 0.0]), 1.0),
            Err(GeometryError::NonFinitePoint(_))
        ));
        assert_eq!(
            HalfSpace::new(Point::<2>::zeros(), Point::zeros()),
            Err(GeometryError::ZeroNormal(vec![0.0, 0.0]))
        );
    }

    proptest! {
        #[test]
        fn cuboid_gradient_unit_and_matches_fd(x in -2.0..4.0f64, y in -2.0..3.0f64, z in -2.0..3.0f64) {
            let b = Cuboid::new(Point::from([0.0, 0.0, 0.0]), Point::from([2.0, 1.0, 1.5])).unwrap();
            let p = Point::from([x, y, z]);
            let g = b.gradient(&p);
            prop_assert!((g.norm() - 1.0).abs() < 1e-12);
            // Away from the medial axis and the boundary the SDF is smooth.
            let q = (p - Point::from([1.0, 0.5, 0.75])).abs() - Point::from([1.0, 0.5, 0.75]);
            let mut s: Vec<f64> = q.iter().copied().collect();
            s.sort_by(f64::total_cmp);
            let smooth = if s[2] < 0.0 { s[2] - s[1] > 1e-3 } else { q.iter().all(|v| v.abs() > 1e-3) };
            if smooth {
                assert_gradient_fd(&b, &p, 1e-6);
            }
        }

        #[test]
        fn ball_gradient_unit_and_matches_fd(x in -3.0..3.0f64, y in -3.0..3.0f64) {
            let d = Ball::new(Point::from([0.5, -0.5]), 1.5).unwrap();
            let p = Point::from([x, y]);
            prop_assume!((p - Point::from([0.5, -0.5])).norm() > 1e-2);
            prop_assert!((d.gradient(&p).norm() - 1.0).abs() < 1e-12);
            assert_gradient_fd(&d, &p, 1e-6);
        }
    }
}
