//! The thinnest section of a body: how many particles a cloud puts across its thinnest part.

use rayon::prelude::*;

use super::Sdf;
use crate::Point;

/// The thinnest place of a body found by [`thinnest_section`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section<const D: usize> {
    /// The thickness `T` there.
    pub thickness: f64,
    /// The sample point the thinnest chord starts from.
    pub at: Point<D>,
}

/// The thinnest section of `Ω = {φ < 0}` seen from the sample points `points` that lie within
/// `band` of the boundary (`−band < φ(x) < 0`; the others are skipped).
///
/// From such a point `x` the chord runs along `d = −∇φ(x)/|∇φ(x)|`, away from the nearest wall,
/// to where it leaves `Ω`: `T(x) = |φ(x)| + s*`, with `s*` found by sphere tracing
/// (`s ← s + |φ(x + s d)|`, which never steps past the boundary because `|φ|` is at most the
/// distance to it) until `|φ| < tol`. Through a plate `T` is its thickness; beside a hole, the
/// ligament's width. The result is the smallest `T` (the first point in the list on ties), or
/// `None` when no point is in the band. Parallel over the points; the result does not depend
/// on the thread count.
pub fn thinnest_section<const D: usize>(
    domain: &dyn Sdf<D>,
    points: &[Point<D>],
    band: f64,
    tol: f64,
) -> Option<Section<D>> {
    let chords: Vec<(f64, usize)> = points
        .par_iter()
        .enumerate()
        .filter_map(|(i, x)| {
            let phi = domain.distance(x);
            if !(phi < 0.0 && phi > -band) {
                return None;
            }
            let g = domain.gradient(x);
            let norm = g.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return None;
            }
            Some((phi.abs() + exit_distance(domain, x, &(-g / norm), tol), i))
        })
        .collect();
    chords
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(thickness, i)| Section {
            thickness,
            at: points[i],
        })
}

/// The distance from `x` along the unit direction `d` to where the ray leaves `Ω`, by sphere
/// tracing to `|φ| < tol` (at most 256 steps; the distance reached then, a lower bound). The
/// march starts `2 tol` along the ray, so that a point closer than `tol` to the wall it moves
/// away from is not taken to have left already.
fn exit_distance<const D: usize>(domain: &dyn Sdf<D>, x: &Point<D>, d: &Point<D>, tol: f64) -> f64 {
    let mut s = 2.0 * tol;
    for _ in 0..256 {
        let phi = domain.distance(&(x + d * s));
        if phi >= -tol || !phi.is_finite() {
            break;
        }
        s -= phi;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Ball, Cuboid, Difference};

    fn lattice(min: [f64; 2], max: [f64; 2], h: f64) -> Vec<Point<2>> {
        let n = [0, 1].map(|k| ((max[k] - min[k]) / h).round() as usize);
        (0..n[0])
            .flat_map(|i| (0..n[1]).map(move |j| (i, j)))
            .map(|(i, j)| {
                Point::<2>::new(min[0] + (i as f64 + 0.5) * h, min[1] + (j as f64 + 0.5) * h)
            })
            .collect()
    }

    #[test]
    fn a_plate_is_as_thick_as_it_is_and_a_ligament_as_wide() {
        let h = 0.01;
        let plate = Cuboid::new(Point::<2>::new(0.0, 0.0), Point::<2>::new(1.0, 0.05)).unwrap();
        let points = lattice([0.0, 0.0], [1.0, 0.05], h);
        let s = thinnest_section(&plate, &points, h, 1e-3 * h).unwrap();
        assert!((s.thickness - 0.05).abs() < 1e-3 * h, "{s:?}");
        // A hole of radius 0.3 in a 1 × 1 square leaves ligaments 0.2 wide.
        let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::new(1.0, 1.0)).unwrap();
        let hole = Ball::new(Point::<2>::new(0.5, 0.5), 0.3).unwrap();
        let ring = Difference::new(Box::new(square), Box::new(hole)).unwrap();
        let points: Vec<Point<2>> = lattice([0.0, 0.0], [1.0, 1.0], h)
            .into_iter()
            .filter(|x| ring.distance(x) < 0.0)
            .collect();
        let s = thinnest_section(&ring, &points, h, 1e-3 * h).unwrap();
        assert!((s.thickness - 0.2).abs() < 0.5 * h, "{s:?}");
        assert!(thinnest_section(&ring, &points[..0], h, 1e-3 * h).is_none());
        // A point a hair's breadth inside a wall (an embedded lattice has them) sees the whole
        // chord, not a zero one.
        let near_wall = [
            Point::<2>::new(0.5, 1e-9),
            Point::<2>::new(0.5, 0.05 - 1e-9),
        ];
        let s = thinnest_section(&plate, &near_wall, h, 1e-3 * h).unwrap();
        assert!((s.thickness - 0.05).abs() < 1e-3 * h, "{s:?}");
    }
}
