//! Constructive solid geometry: union, intersection and difference by `min`/`max` of `φ`.
//!
//! The combinations keep the exact sign; the value is a lower bound on the true distance outside a
//! union (inside an intersection) and exact where a single part is active. Gradients are those of
//! the active part. Feature points are the parts' features that lie on the combined boundary,
//! `|φ(p)| ≤ 1e-12 · max(diam, |p|_∞)` with `diam` the largest finite bounding-box extent; new
//! corners created where two part boundaries cross are not detected.

use super::{Aabb, GeometryError, Sdf, Shape};
use crate::Point;

/// Index and value of the part with the smallest (`max = false`) or largest `φ`.
fn active<const D: usize>(parts: &[Shape<D>], x: &Point<D>, max: bool) -> (usize, f64) {
    let mut best = (0, parts[0].distance(x));
    for (k, p) in parts.iter().enumerate().skip(1) {
        let d = p.distance(x);
        if (max && d > best.1) || (!max && d < best.1) {
            best = (k, d);
        }
    }
    best
}

/// Candidates that lie on the boundary of `sdf`, without duplicates.
fn features_on_boundary<const D: usize>(
    sdf: &dyn Sdf<D>,
    candidates: impl IntoIterator<Item = Point<D>>,
) -> Vec<Point<D>> {
    let diam = sdf.bounding_box().finite_diameter();
    let mut kept: Vec<Point<D>> = Vec::new();
    for p in candidates {
        let tol = 1e-12 * diam.max(p.amax());
        if sdf.distance(&p).abs() <= tol && !kept.iter().any(|q| (q - p).amax() <= tol) {
            kept.push(p);
        }
    }
    kept
}

/// `Err(EmptyCsg)` for an empty part list.
fn non_empty<const D: usize>(parts: Vec<Shape<D>>) -> Result<Vec<Shape<D>>, GeometryError> {
    if parts.is_empty() {
        Err(GeometryError::EmptyCsg)
    } else {
        Ok(parts)
    }
}

/// `Ω = ∪_k Ω_k`: `φ = min_k φ_k`.
#[derive(Debug)]
pub struct Union<const D: usize> {
    parts: Vec<Shape<D>>,
}

impl<const D: usize> Union<D> {
    /// `Err(EmptyCsg)` if `parts` is empty.
    pub fn new(parts: Vec<Shape<D>>) -> Result<Self, GeometryError> {
        Ok(Self {
            parts: non_empty(parts)?,
        })
    }
}

impl<const D: usize> Sdf<D> for Union<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        active(&self.parts, x, false).1
    }

    /// `∇φ_k` of the part `k = argmin_k φ_k`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        self.parts[active(&self.parts, x, false).0].gradient(x)
    }

    /// The union of the parts' boxes.
    fn bounding_box(&self) -> Aabb<D> {
        let first = self.parts[0].bounding_box();
        self.parts
            .iter()
            .skip(1)
            .fold(first, |b, p| b.union(&p.bounding_box()))
    }

    fn feature_points(&self) -> Vec<Point<D>> {
        features_on_boundary(self, self.parts.iter().flat_map(|p| p.feature_points()))
    }
}

/// `Ω = ∩_k Ω_k`: `φ = max_k φ_k`.
#[derive(Debug)]
pub struct Intersection<const D: usize> {
    parts: Vec<Shape<D>>,
}

impl<const D: usize> Intersection<D> {
    /// `Err(EmptyCsg)` if `parts` is empty.
    pub fn new(parts: Vec<Shape<D>>) -> Result<Self, GeometryError> {
        Ok(Self {
            parts: non_empty(parts)?,
        })
    }
}

impl<const D: usize> Sdf<D> for Intersection<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        active(&self.parts, x, true).1
    }

    /// `∇φ_k` of the part `k = argmax_k φ_k`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        self.parts[active(&self.parts, x, true).0].gradient(x)
    }

    /// The intersection of the parts' boxes.
    fn bounding_box(&self) -> Aabb<D> {
        let first = self.parts[0].bounding_box();
        self.parts
            .iter()
            .skip(1)
            .fold(first, |b, p| b.intersection(&p.bounding_box()))
    }

    fn feature_points(&self) -> Vec<Point<D>> {
        features_on_boundary(self, self.parts.iter().flat_map(|p| p.feature_points()))
    }
}

/// `Ω = Ω_base \ Ω_minus`: `φ = max(φ_base, −φ_minus)`.
#[derive(Debug)]
pub struct Difference<const D: usize> {
    base: Shape<D>,
    minus: Shape<D>,
}

impl<const D: usize> Difference<D> {
    /// The part of `base` outside `minus`. Infallible today; returns `Result` like every
    /// constructor so that validation can be added without breaking callers.
    pub fn new(base: Shape<D>, minus: Shape<D>) -> Result<Self, GeometryError> {
        Ok(Self { base, minus })
    }
}

impl<const D: usize> Sdf<D> for Difference<D> {
    fn distance(&self, x: &Point<D>) -> f64 {
        self.base.distance(x).max(-self.minus.distance(x))
    }

    /// `∇φ_base` if `φ_base ≥ −φ_minus`, else `−∇φ_minus`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        if self.base.distance(x) >= -self.minus.distance(x) {
            self.base.gradient(x)
        } else {
            -self.minus.gradient(x)
        }
    }

    /// The base's box.
    fn bounding_box(&self) -> Aabb<D> {
        self.base.bounding_box()
    }

    fn feature_points(&self) -> Vec<Point<D>> {
        let cands = self
            .base
            .feature_points()
            .into_iter()
            .chain(self.minus.feature_points());
        features_on_boundary(self, cands)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::assert_gradient_fd;
    use super::super::{inside, normal, Ball, Cuboid, HalfSpace, Polygon};
    use super::*;
    use approx::assert_relative_eq;

    fn p2(x: f64, y: f64) -> Point<2> {
        Point::from([x, y])
    }
    fn cuboid2(a: [f64; 2], b: [f64; 2]) -> Shape<2> {
        Box::new(Cuboid::new(Point::from(a), Point::from(b)).unwrap())
    }
    fn disk(c: [f64; 2], r: f64) -> Shape<2> {
        Box::new(Ball::new(Point::from(c), r).unwrap())
    }

    #[test]
    fn disk_with_hole() {
        let ring = Difference::new(disk([0.0, 0.0], 2.0), disk([0.0, 0.0], 1.0)).unwrap();
        assert!(!inside(&ring, &p2(0.0, 0.0)));
        assert!(inside(&ring, &p2(1.5, 0.0)));
        assert!(!inside(&ring, &p2(2.5, 0.0)));
        assert_relative_eq!(ring.distance(&p2(0.0, 0.25)), 0.75);
        assert_relative_eq!(ring.distance(&p2(0.0, -1.25)), -0.25);
        // normal on the hole points into the hole (out of the ring)
        assert_relative_eq!(normal(&ring, &p2(1.0, 0.0)).unwrap(), p2(-1.0, 0.0));
        assert_relative_eq!(normal(&ring, &p2(0.0, 2.0)).unwrap(), p2(0.0, 1.0));
        assert_gradient_fd(&ring, &p2(0.3, 1.1), 1e-6);
    }

    #[test]
    fn plate_with_hole() {
        let plate =
            Difference::new(cuboid2([0.0, 0.0], [4.0, 2.0]), disk([2.0, 1.0], 0.5)).unwrap();
        assert!(inside(&plate, &p2(0.2, 0.2)));
        assert!(!inside(&plate, &p2(2.0, 1.2)));
        assert_relative_eq!(plate.distance(&p2(2.0, 1.8)), -0.2, epsilon = 1e-15);
        assert_relative_eq!(plate.distance(&p2(2.0, 1.7)), -0.2, epsilon = 1e-15);
        assert_eq!(plate.bounding_box(), Aabb::new(p2(0.0, 0.0), p2(4.0, 2.0)));
        assert_eq!(plate.feature_points().len(), 4);
    }

    #[test]
    fn features_kept_or_dropped() {
        // Two overlapping squares: each keeps the corners outside the other.
        let u = Union::new(vec![
            cuboid2([0.0, 0.0], [2.0, 2.0]),
            cuboid2([1.0, 1.0], [3.0, 3.0]),
        ])
        .unwrap();
        let f = u.feature_points();
        assert_eq!(f.len(), 6, "{f:?}");
        assert!(!f.contains(&p2(2.0, 2.0)) && !f.contains(&p2(1.0, 1.0)));
        let i = Intersection::new(vec![
            cuboid2([0.0, 0.0], [2.0, 2.0]),
            cuboid2([1.0, 1.0], [3.0, 3.0]),
        ])
        .unwrap();
        let f = i.feature_points();
        assert_eq!(f.len(), 2);
        assert!(f.contains(&p2(2.0, 2.0)) && f.contains(&p2(1.0, 1.0)));
        assert_eq!(i.bounding_box(), Aabb::new(p2(1.0, 1.0), p2(2.0, 2.0)));
        assert_eq!(u.bounding_box(), Aabb::new(p2(0.0, 0.0), p2(3.0, 3.0)));
        // Shared corner of touching boxes is kept once.
        let t = Union::new(vec![
            cuboid2([0.0, 0.0], [1.0, 1.0]),
            cuboid2([1.0, 1.0], [2.0, 2.0]),
        ])
        .unwrap();
        assert_eq!(t.feature_points().len(), 7);
        // A hole swallowing a corner drops it.
        let d = Difference::new(cuboid2([0.0, 0.0], [1.0, 1.0]), disk([1.0, 1.0], 0.3)).unwrap();
        assert_eq!(d.feature_points().len(), 3);
    }

    #[test]
    fn extruded_polygon_in_3d() {
        let tri = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
        let slab: Vec<Shape<3>> = vec![
            Box::new(tri),
            Box::new(
                HalfSpace::new(Point::from([0.0, 0.0, 2.0]), Point::from([0.0, 0.0, 1.0])).unwrap(),
            ),
            Box::new(
                HalfSpace::new(Point::from([0.0, 0.0, 0.0]), Point::from([0.0, 0.0, -1.0]))
                    .unwrap(),
            ),
        ];
        let prism = Intersection::new(slab).unwrap();
        let bb = prism.bounding_box();
        assert!(bb.is_finite());
        assert_eq!(
            bb,
            Aabb::new(Point::from([0.0, 0.0, 0.0]), Point::from([1.0, 1.0, 2.0]))
        );
        assert!(inside(&prism, &Point::from([0.2, 0.2, 1.0])));
        assert!(!inside(&prism, &Point::from([0.2, 0.2, 2.5])));
        assert_relative_eq!(
            prism.distance(&Point::from([0.2, 0.2, 1.9])),
            -0.1,
            epsilon = 1e-15
        );
    }

    #[test]
    fn empty_parts_rejected() {
        assert!(matches!(
            Union::<2>::new(vec![]),
            Err(GeometryError::EmptyCsg)
        ));
        assert!(matches!(
            Intersection::<3>::new(vec![]),
            Err(GeometryError::EmptyCsg)
        ));
    }
}
