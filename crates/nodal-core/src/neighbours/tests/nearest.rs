//! [`NearestNode`] against a brute-force `argmin_j (|x_j − x|², j)`.

use super::clouds::{lattice, SplitMix};
use super::*;

fn brute_nearest<const D: usize>(points: &[Point<D>], x: &Point<D>) -> usize {
    (0..points.len())
        .min_by(|&a, &b| {
            (points[a] - x)
                .norm_squared()
                .total_cmp(&(points[b] - x).norm_squared())
        })
        .unwrap()
}

fn check<const D: usize>(points: &[Point<D>], h: f64, queries: &[Point<D>]) {
    let neighbours = brute_force(points, 2.0 * h);
    let tree = NearestNode::new(points, &neighbours).unwrap();
    for x in queries {
        assert_eq!(tree.nearest(x), brute_nearest(points, x), "at {x:?}");
    }
}

/// Random queries in and around jittered lattices; on the exact lattice, queries at cell
/// centres tie between `2^D` nodes and must return the lowest index.
#[test]
fn nearest_node_equals_brute_force_ties_included() {
    let mut rng = SplitMix(3);
    let queries = |rng: &mut SplitMix, n: usize, extent: f64| -> Vec<Point<2>> {
        (0..n)
            .map(|_| Point::<2>::from_fn(|_, _| (1.4 * rng.next_f64() - 0.2) * extent))
            .collect()
    };
    for jitter in [0.0, 0.25] {
        let points = lattice([12, 9], 0.1, jitter, 5);
        check(&points, 0.1, &queries(&mut rng, 500, 1.1));
    }
    let exact = lattice([6, 5], 0.5, 0.0, 0);
    let centres: Vec<Point<2>> = (0..5)
        .flat_map(|i| {
            (0..4).map(move |j| Point::<2>::new(0.25 + 0.5 * i as f64, 0.25 + 0.5 * j as f64))
        })
        .collect();
    check(&exact, 0.5, &centres);
    let points = lattice([6, 5, 4], 0.2, 0.25, 7);
    let queries: Vec<Point<3>> = (0..300)
        .map(|_| Point::<3>::from_fn(|_, _| 1.2 * rng.next_f64() - 0.1))
        .collect();
    check(&points, 0.2, &queries);
}

#[test]
fn nearest_node_of_an_empty_cloud_is_an_error() {
    let neighbours = brute_force::<2>(&[], 1.0);
    assert!(matches!(
        NearestNode::<2>::new(&[], &neighbours),
        Err(NeighbourError::KdTree(_))
    ));
}
