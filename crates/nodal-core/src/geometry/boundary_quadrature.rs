//! Quadratures of `∂Ω` for the primitives whose boundary has a parametrisation (boxes and 2D
//! balls, given by their corners and by centre and radius).

use crate::quadrature::gauss_legendre;
use crate::Point;

/// One point of a boundary quadrature `∫_∂Ω f dS ≈ Σ_q w_q f(y_q)`, with the outward unit
/// normal at `y_q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryQuadraturePoint<const D: usize> {
    /// `y_q ∈ ∂Ω`.
    pub position: Point<D>,
    /// `n(y_q)`.
    pub normal: Point<D>,
    /// `w_q`.
    pub weight: f64,
}

/// Gauss–Legendre points and weights on `[0, 1]`.
fn unit_rule(order: usize) -> Vec<(f64, f64)> {
    gauss_legendre(order)
        .into_iter()
        .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
        .collect()
}

/// The faces of the box `[min, max]`, each split into pieces of side at most `length` along every axis of
/// the face, with an `order^(D−1)` tensor Gauss–Legendre rule per piece: exact for polynomials
/// of degree `2 order − 1` on each piece.
pub(super) fn cuboid_quadrature<const D: usize>(
    min: Point<D>,
    max: Point<D>,
    length: f64,
    order: usize,
) -> Vec<BoundaryQuadraturePoint<D>> {
    let rule = unit_rule(order);
    let pieces: [usize; D] =
        std::array::from_fn(|k| (((max[k] - min[k]) / length).ceil() as usize).max(1));
    let mut out = Vec::new();
    for axis in 0..D {
        let others: Vec<usize> = (0..D).filter(|&k| k != axis).collect();
        let per_axis: Vec<usize> = others.iter().map(|&k| pieces[k] * rule.len()).collect();
        let count: usize = per_axis.iter().product();
        for (side, sign) in [(min[axis], -1.0), (max[axis], 1.0)] {
            for mut index in 0..count {
                let mut position = Point::<D>::zeros();
                position[axis] = side;
                let mut weight = 1.0;
                for (&k, &n) in others.iter().zip(&per_axis) {
                    let (piece, point) = ((index % n) / rule.len(), (index % n) % rule.len());
                    index /= n;
                    let step = (max[k] - min[k]) / pieces[k] as f64;
                    let (t, w) = rule[point];
                    position[k] = min[k] + (piece as f64 + t) * step;
                    weight *= w * step;
                }
                let mut normal = Point::<D>::zeros();
                normal[axis] = sign;
                out.push(BoundaryQuadraturePoint {
                    position,
                    normal,
                    weight,
                });
            }
        }
    }
    out
}

/// The circle of a 2D ball (`centre`, `radius`) split into arcs of length at most `length`, a Gauss–Legendre rule
/// in the angle on each; `None` in 3D.
pub(super) fn ball_quadrature<const D: usize>(
    centre: Point<D>,
    radius: f64,
    length: f64,
    order: usize,
) -> Option<Vec<BoundaryQuadraturePoint<D>>> {
    if D != 2 {
        return None;
    }
    let tau = std::f64::consts::TAU;
    let pieces = ((tau * radius / length).ceil() as usize).max(3);
    let step = tau / pieces as f64;
    let rule = unit_rule(order);
    let mut out = Vec::with_capacity(pieces * rule.len());
    for piece in 0..pieces {
        for (t, w) in &rule {
            let angle = (piece as f64 + t) * step;
            let normal = Point::<D>::from_fn(|k, _| if k == 0 { angle.cos() } else { angle.sin() });
            out.push(BoundaryQuadraturePoint {
                position: centre + normal * radius,
                normal,
                weight: w * step * radius,
            });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Ball, Cuboid, Sdf};

    /// `∮ dS`, `∮ n dS = 0` and `∮ x ⊗ n dS = |Ω| I` (the divergence theorem) on a box in 2D and
    /// 3D and on a disk, every point on `∂Ω`.
    fn check<const D: usize>(domain: &dyn Sdf<D>, perimeter: f64, measure: f64, tol: f64) {
        let q = domain.boundary_quadrature(0.1, 3).unwrap();
        let length: f64 = q.iter().map(|p| p.weight).sum();
        assert!((length - perimeter).abs() < tol * perimeter, "{length}");
        let flux: Point<D> = q.iter().map(|p| p.normal * p.weight).sum();
        assert!(flux.norm() < 1e-13, "{flux:?}");
        let moment = q
            .iter()
            .fold(nalgebra::SMatrix::<f64, D, D>::zeros(), |m, p| {
                m + p.position * p.normal.transpose() * p.weight
            });
        let gap = (moment - nalgebra::SMatrix::<f64, D, D>::identity() * measure).norm();
        assert!(gap < tol * measure, "{gap:e}");
        assert!(q.iter().all(|p| domain.distance(&p.position).abs() < 1e-14));
    }

    #[test]
    fn quadratures_integrate_the_divergence_theorem() {
        let square = Cuboid::new(Point::<2>::zeros(), Point::from([2.0, 1.0])).unwrap();
        check(&square, 6.0, 2.0, 1e-14);
        let cube = Cuboid::new(Point::<3>::zeros(), Point::from([1.0, 0.5, 0.25])).unwrap();
        check(&cube, 1.75, 0.125, 1e-14);
        let disk = Ball::new(Point::<2>::from([0.3, -0.2]), 0.7).unwrap();
        let pi = std::f64::consts::PI;
        // 3 Gauss points per arc of 0.1: the circle is exact to the rule's order in the angle.
        check(&disk, 2.0 * pi * 0.7, pi * 0.49, 1e-12);
        assert!(Ball::new(Point::<3>::zeros(), 1.0)
            .unwrap()
            .boundary_quadrature(0.1, 2)
            .is_none());
    }
}
