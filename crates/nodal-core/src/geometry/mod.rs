//! Implicit geometry: domains given by a signed distance `φ` (`φ < 0` inside).
//!
//! A domain `Ω ⊂ R^D` is described by `φ : R^D → R` with `Ω = {φ < 0}`, `∂Ω = {φ = 0}` and the
//! outward unit normal `n = ∇φ / |∇φ|` on `∂Ω`. Primitives ([`Cuboid`], [`Ball`], [`HalfSpace`],
//! [`Cylinder`], [`Polygon`], and in 3D [`SurfaceMesh`], a solid bounded by a closed triangle surface
//! read for example by [`read_stl`]) give the exact signed distance; CSG combinations ([`Union`],
//! [`Intersection`], [`Difference`]) use `min`/`max`, which keeps the exact sign and gives a lower
//! bound on the distance. Queries: [`inside`], [`normal`], [`crossing`] (where a segment leaves
//! `Ω`) and [`estimate_measure`] (`|Ω|` by grid sampling).

mod aabb;
mod boundary_quadrature;
mod crack;
mod csg;
mod cylinder;
mod error;
mod mesh_topology;
mod polygon;
mod primitives;
mod query;
mod section;
mod stl;
mod surface_mesh;
#[cfg(test)]
mod tests_surface_mesh;

pub use aabb::Aabb;
pub use boundary_quadrature::BoundaryQuadraturePoint;
pub use crack::Crack;
pub use csg::{Difference, Intersection, Union};
pub use cylinder::Cylinder;
pub use error::GeometryError;
pub use polygon::Polygon;
pub use primitives::{Ball, Cuboid, HalfSpace};
pub use query::{crossing, estimate_measure};
pub use section::{thinnest_section, Section};
pub use stl::{read_obj, read_stl, read_surface, TriangleSurface};
pub use surface_mesh::SurfaceMesh;

use crate::Point;

/// A domain given by its signed distance function `φ`.
pub trait Sdf<const D: usize>: Send + Sync + std::fmt::Debug {
    /// Signed distance φ(x): < 0 inside, > 0 outside, 0 on ∂Ω. Exact for primitives;
    /// for CSG it is the usual min/max combination (exact sign, a bound on the distance).
    fn distance(&self, x: &Point<D>) -> f64;

    /// ∇φ(x). Analytic in primitives; the default is [`fd_gradient`], central finite differences
    /// with step `δ = ε^{1/3} max(1, |x|_∞)`.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        let step = f64::EPSILON.cbrt() * x.amax().max(1.0);
        fd_gradient(self, x, step)
    }

    /// An axis-aligned box containing {φ < 0}; components may be ±∞ (half-space).
    fn bounding_box(&self) -> Aabb<D>;

    /// Sharp feature points of the boundary (box corners, polygon vertices), for cloud
    /// generators that must put a node on corners. CSG keeps only features of its parts that
    /// lie on its own boundary (|φ| ≤ 1e-12·scale). Default: none.
    fn feature_points(&self) -> Vec<Point<D>> {
        Vec::new()
    }

    /// A quadrature of `∂Ω` with pieces of size at most `length` and an `order`-point
    /// Gauss–Legendre rule per piece and direction, for the shapes whose boundary has a
    /// parametrisation (boxes, 2D balls); `None` for the others (the default).
    fn boundary_quadrature(
        &self,
        _length: f64,
        _order: usize,
    ) -> Option<Vec<BoundaryQuadraturePoint<D>>> {
        None
    }
}

/// A boxed shape, what CSG nodes hold.
pub type Shape<const D: usize> = Box<dyn Sdf<D>>;

/// A shared shape is the shape it shares: one shape (a surface mesh and its tree, say) can
/// stand in several places, such as a CSG union and a region, built once.
impl<const D: usize, T: Sdf<D> + ?Sized> Sdf<D> for std::sync::Arc<T> {
    fn distance(&self, x: &Point<D>) -> f64 {
        (**self).distance(x)
    }

    fn gradient(&self, x: &Point<D>) -> Point<D> {
        (**self).gradient(x)
    }

    fn bounding_box(&self) -> Aabb<D> {
        (**self).bounding_box()
    }

    fn feature_points(&self) -> Vec<Point<D>> {
        (**self).feature_points()
    }

    fn boundary_quadrature(
        &self,
        length: f64,
        order: usize,
    ) -> Option<Vec<BoundaryQuadraturePoint<D>>> {
        (**self).boundary_quadrature(length, order)
    }
}

/// x is inside Ω iff φ(x) < 0.
pub fn inside<const D: usize>(sdf: &dyn Sdf<D>, x: &Point<D>) -> bool {
    sdf.distance(x) < 0.0
}

/// Unit outward normal n = ∇φ/|∇φ| (None if |∇φ| is 0 or not finite).
pub fn normal<const D: usize>(sdf: &dyn Sdf<D>, x: &Point<D>) -> Option<Point<D>> {
    let g = sdf.gradient(x);
    let len = g.norm();
    (len > 0.0 && len.is_finite()).then(|| g / len)
}

/// Central finite-difference gradient `∂_k φ ≈ (φ(x + δ e_k) − φ(x − δ e_k)) / (2δ)`.
pub fn fd_gradient<const D: usize, S: Sdf<D> + ?Sized>(
    sdf: &S,
    x: &Point<D>,
    step: f64,
) -> Point<D> {
    Point::from_fn(|k, _| {
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += step;
        xm[k] -= step;
        (sdf.distance(&xp) - sdf.distance(&xm)) / (2.0 * step)
    })
}

/// `Err(NonFinitePoint)` unless every coordinate of `p` is finite.
pub(crate) fn check_finite<const D: usize>(p: &Point<D>) -> Result<(), GeometryError> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(GeometryError::NonFinitePoint(p.iter().copied().collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk that only implements `distance`, to exercise the trait defaults.
    #[derive(Debug)]
    struct BareDisk;

    impl Sdf<2> for BareDisk {
        fn distance(&self, x: &Point<2>) -> f64 {
            x.norm() - 1.0
        }
        fn bounding_box(&self) -> Aabb<2> {
            Aabb::new(Point::from([-1.0, -1.0]), Point::from([1.0, 1.0]))
        }
    }

    #[test]
    fn default_gradient_and_queries() {
        let x = Point::from([0.6, 0.8]);
        assert!((BareDisk.gradient(&x) - x).norm() < 1e-9);
        assert!((normal(&BareDisk, &(x * 3.0)).unwrap() - x).norm() < 1e-9);
        assert!(BareDisk.feature_points().is_empty());
        assert!(inside(&BareDisk, &(x * 0.5)) && !inside(&BareDisk, &x));
        assert_eq!(
            normal(
                &Ball::new(Point::zeros(), 1.0).unwrap(),
                &Point::<2>::zeros()
            ),
            None
        );
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::*;

    /// Asserts that the analytic gradient matches central differences to `tol` at `x`.
    pub fn assert_gradient_fd<const D: usize>(s: &dyn Sdf<D>, x: &Point<D>, tol: f64) {
        let g = s.gradient(x);
        let fd = fd_gradient(s, x, 1e-6);
        assert!(
            (g - fd).norm() <= tol,
            "x = {x:?}: analytic {g:?} vs FD {fd:?}"
        );
    }
}
