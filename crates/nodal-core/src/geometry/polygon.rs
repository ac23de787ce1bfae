//! Exact signed distance of a simple polygon (a prism along `x_2, …` for `D > 2`).

use super::{Aabb, GeometryError, Sdf};
use crate::Point;

/// A simple polygon in the `(x_0, x_1)` plane. For `D = 2` it is the polygon itself; for `D ≥ 3`
/// it is the infinite prism `{x : (x_0, x_1) ∈ P}` (intersect it with a slab or box to extrude).
///
/// `φ(x) = ± min_k dist((x_0, x_1), e_k)` over the edges `e_k = [v_k, v_{k+1}]`, negative where the
/// crossing number of `(x_0, x_1)` is odd (inside): exact.
///
/// # Panics
///
/// The `Sdf<D>` methods index `x_0` and `x_1`, so they panic for `D < 2` (there is no stable way
/// to bound `D ≥ 2` in the type system).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Vertices in counter-clockwise order.
    v: Vec<[f64; 2]>,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
/// Orientation of `c` relative to the line `a → b`: sign of `(b − a) × (c − a)`.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    cross(sub(b, a), sub(c, a))
}
/// `c` collinear with `[a, b]` lies within its bounding box (so on the closed segment).
fn on_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    (0..2).all(|k| a[k].min(b[k]) <= c[k] && c[k] <= a[k].max(b[k]))
}
/// Closed segments `[p1, p2]` and `[q1, q2]` share a point.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (o1, o2) = (orient(p1, p2, q1), orient(p1, p2, q2));
    let (o3, o4) = (orient(q1, q2, p1), orient(q1, q2, p2));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && on_segment(p1, p2, q1))
        || (o2 == 0.0 && on_segment(p1, p2, q2))
        || (o3 == 0.0 && on_segment(q1, q2, p1))
        || (o4 == 0.0 && on_segment(q1, q2, p2))
}

impl Polygon {
    /// A simple polygon from its vertices, in either orientation (stored counter-clockwise).
    ///
    /// Errors: `TooFewVertices` (< 3), `NonFiniteVertex`, `RepeatedVertex`, `DegeneratePolygon`
    /// (shoelace area `A = ½ Σ_k v_k × v_{k+1}` with `|A| ≤ 1e-12 · diam²`) and
    /// `SelfIntersectingPolygon` (two non-adjacent edges meet, or adjacent edges fold back onto
    /// each other). The check is `O(n²)`.
    pub fn new(mut vertices: Vec<[f64; 2]>) -> Result<Self, GeometryError> {
        let n = vertices.len();
        if n < 3 {
            return Err(GeometryError::TooFewVertices(n));
        }
        if let Some(index) = vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(GeometryError::NonFiniteVertex {
                index,
                vertex: vertices[index],
            });
        }
        for i in 0..n {
            if let Some(j) = (i + 1..n).find(|&j| vertices[j] == vertices[i]) {
                return Err(GeometryError::RepeatedVertex {
                    first: i,
                    second: j,
                    vertex: vertices[i],
                });
            }
        }
        let area = 0.5
            * (0..n)
                .map(|k| cross(vertices[k], vertices[(k + 1) % n]))
                .sum::<f64>();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for v in &vertices {
            for k in 0..2 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        let diam = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        if area.is_nan() || area.abs() <= 1e-12 * diam * diam {
            return Err(GeometryError::DegeneratePolygon { area });
        }
        let edge = |k: usize| (vertices[k], vertices[(k + 1) % n]);
        for a in 0..n {
            // Adjacent edges a and a + 1 share v_{a+1}: they overlap iff collinear and folding back.
            let (p, q) = edge(a);
            let (_, r) = edge((a + 1) % n);
            if orient(p, q, r) == 0.0 && dot(sub(q, p), sub(r, q)) < 0.0 {
                return Err(GeometryError::SelfIntersectingPolygon {
                    edge_a: a,
                    edge_b: (a + 1) % n,
                });
            }
            for b in a + 2..n {
                if a == 0 && b == n - 1 {
                    continue; // adjacent through v_0
                }
                let (s, t) = edge(b);
                if segments_meet(p, q, s, t) {
                    return Err(GeometryError::SelfIntersectingPolygon {
                        edge_a: a,
                        edge_b: b,
                    });
                }
            }
        }
        if area < 0.0 {
            vertices.reverse();
        }
        Ok(Self { v: vertices })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.v
    }

    /// `(φ, ∇φ)` in the plane: the nearest edge point `c`, `φ = ±|p − c|`,
    /// `∇φ = ±(p − c)/|p − c|`, or the nearest edge's outward normal when `p` is on the edge.
    fn eval(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        let n = self.v.len();
        let mut best = (f64::INFINITY, [0.0; 2], 0);
        let mut inside = false;
        for k in 0..n {
            let (a, b) = (self.v[k], self.v[(k + 1) % n]);
            let (e, w) = (sub(b, a), sub(p, a));
            let t = (dot(w, e) / dot(e, e)).clamp(0.0, 1.0);
            let d = [w[0] - t * e[0], w[1] - t * e[1]];
            let d2 = dot(d, d);
            if d2 < best.0 {
                best = (d2, d, k);
            }
            // Crossing number: half-open rule on the edge's x_1 range.
            if (a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / e[1] * e[0] {
                inside = !inside;
            }
        }
        let s = if inside { -1.0 } else { 1.0 };
        let dist = best.0.sqrt();
        let g = if dist > 0.0 {
            [s * best.1[0] / dist, s * best.1[1] / dist]
        } else {
            let (a, b) = (self.v[best.2], self.v[(best.2 + 1) % n]);
            let e = sub(b, a);
            let len = dot(e, e).sqrt();
            [e[1] / len, -e[0] / len]
        };
        (s * dist, g)
    }
}

impl<const D: usize> Sdf<D> for Polygon {
    fn distance(&self, x: &Point<D>) -> f64 {
        self.eval([x[0], x[1]]).0
    }

    /// `(∂_0 φ, ∂_1 φ, 0, …)`, see the type's formula.
    fn gradient(&self, x: &Point<D>) -> Point<D> {
        let g = self.eval([x[0], x[1]]).1;
        let mut out = Point::zeros();
        out[0] = g[0];
        out[1] = g[1];
        out
    }

    /// The vertices' box in `(x_0, x_1)`, `±∞` in the other components.
    fn bounding_box(&self) -> Aabb<D> {
        let mut b = Aabb::<D>::everything();
        for k in 0..2 {
            b.min[k] = self.v.iter().map(|v| v[k]).fold(f64::INFINITY, f64::min);
            b.max[k] = self
                .v
                .iter()
                .map(|v| v[k])
                .fold(f64::NEG_INFINITY, f64::max);
        }
        b
    }

    /// For `D = 2` the vertices that are true corners (edges not collinear); for `D ≥ 3` none
    /// (the prism's edges are lines).
    fn feature_points(&self) -> Vec<Point<D>> {
        if D != 2 {
            return Vec::new();
        }
        let n = self.v.len();
        (0..n)
            .filter(|&k| {
                let (p, q, r) = (self.v[(k + n - 1) % n], self.v[k], self.v[(k + 1) % n]);
                let (e1, e2) = (sub(q, p), sub(r, q));
                cross(e1, e2).abs() > 1e-12 * dot(e1, e1).sqrt() * dot(e2, e2).sqrt()
            })
            .map(|k| Point::from_fn(|i, _| if i < 2 { self.v[k][i] } else { 0.0 }))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::assert_gradient_fd;
    use super::super::Cuboid;
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// L-shape: [0,2]² minus [1,2]², clockwise to exercise reorientation.
    fn l_shape() -> Polygon {
        Polygon::new(vec![
            [0.0, 0.0],
            [0.0, 2.0],
            [1.0, 2.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 0.0],
        ])
        .unwrap()
    }

    #[test]
    fn l_shape_by_hand() {
        let l = l_shape();
        let d = |x: f64, y: f64| Sdf::<2>::distance(&l, &Point::from([x, y]));
        assert_relative_eq!(d(0.5, 0.5), -0.5);
        assert_relative_eq!(d(1.5, 0.8), -0.2, epsilon = 1e-15);
        // in the notch: distance to the nearest notch edge; beyond a convex corner: to the corner
        assert_relative_eq!(d(1.3, 1.4), 0.3, epsilon = 1e-15);
        assert_relative_eq!(d(2.3, 1.4), 0.5, epsilon = 1e-15);
        assert_relative_eq!(d(1.5, 1.2), 0.2, epsilon = 1e-15);
        assert_relative_eq!(d(-3.0, 6.0), 5.0);
        assert_eq!(d(0.0, 1.0), 0.0);
        assert_eq!(Sdf::<2>::feature_points(&l).len(), 6);
        assert!(Sdf::<3>::feature_points(&l).is_empty());
        let g = Sdf::<2>::gradient(&l, &Point::from([0.0, 1.0]));
        assert_relative_eq!(g, Point::from([-1.0, 0.0]));
    }

    #[test]
    fn prism_in_3d() {
        let l = l_shape();
        let x = Point::from([2.3, 1.4, -17.0]);
        assert_relative_eq!(Sdf::<3>::distance(&l, &x), 0.5, epsilon = 1e-15);
        let bb = Sdf::<3>::bounding_box(&l);
        assert_eq!((bb.min[1], bb.max[0]), (0.0, 2.0));
        assert!(bb.min[2] == f64::NEG_INFINITY && bb.max[2] == f64::INFINITY);
        assert_eq!(Sdf::<3>::gradient(&l, &x)[2], 0.0);
    }

    #[test]
    fn collinear_vertex_is_not_a_feature() {
        let p = Polygon::new(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [0.0, 1.0],
        ])
        .unwrap();
        assert_eq!(Sdf::<2>::feature_points(&p).len(), 4);
    }

    #[test]
    fn invalid_inputs() {
        use GeometryError as E;
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0]]),
            Err(E::TooFewVertices(2))
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]),
            Err(E::RepeatedVertex {
                first: 0,
                second: 2,
                vertex: [0.0, 0.0]
            })
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),
            Err(E::DegeneratePolygon { area: 0.0 })
        );
        assert!(matches!(
            Polygon::new(vec![[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]),
            Err(E::NonFiniteVertex { index: 1, .. })
        ));
        // bow-tie
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]]),
            Err(E::SelfIntersectingPolygon {
                edge_a: 0,
                edge_b: 2
            })
        );
        // a spike folding back along its own edge
        assert!(matches!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [3.0, 1.0],
                [0.0, 1.0]
            ]),
            Err(E::SelfIntersectingPolygon { .. })
        ));
        // a vertex touching another edge
        assert!(matches!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 2.0],
                [1.0, 0.0],
                [0.0, 2.0]
            ]),
            Err(E::SelfIntersectingPolygon { .. })
        ));
    }

    proptest! {
        #[test]
        fn square_agrees_with_cuboid(x in -2.0..3.0f64, y in -2.0..3.0f64) {
            let sq = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
            let cb = Cuboid::new(Point::from([0.0, 0.0]), Point::from([1.0, 1.0])).unwrap();
            let p = Point::from([x, y]);
            prop_assert!((Sdf::<2>::distance(&sq, &p) - cb.distance(&p)).abs() < 1e-14);
        }

        #[test]
        fn l_shape_gradient_unit_and_matches_fd(x in -1.0..3.0f64, y in -1.0..3.0f64) {
            let l = l_shape();
            let p = Point::from([x, y]);
            let phi = Sdf::<2>::distance(&l, &p);
            // Stay off the boundary and the medial axis: the nearest edge point must be unique
            // by a margin (edges meeting at the same nearest vertex count once).
            let n = l.v.len();
            let mut near: Vec<(f64, [f64; 2])> = (0..n).map(|k| {
                let (a, b) = (l.v[k], l.v[(k + 1) % n]);
                let (e, w) = (sub(b, a), sub([x, y], a));
                let t = (dot(w, e) / dot(e, e)).clamp(0.0, 1.0);
                let c = [a[0] + t * e[0], a[1] + t * e[1]];
                let d = sub([x, y], c);
                (dot(d, d).sqrt(), c)
            }).collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            let c0 = near[0].1;
            let second = near.iter().skip(1).find(|(_, c)| dot(sub(*c, c0), sub(*c, c0)) > 1e-18);
            let gap = second.map_or(f64::INFINITY, |s| s.0 - near[0].0);
            prop_assume!(phi.abs() > 1e-3 && gap > 1e-3);
            prop_assert!((Sdf::<2>::gradient(&l, &p).norm() - 1.0).abs() < 1e-12);
            assert_gradient_fd::<2>(&l, &p, 1e-6);
        }
    }
}
