//! Tests of the neighbour search: every fast path against [`brute_force`].

mod clouds;
mod csr;
mod errors;
mod exact;
mod nearest;
mod properties;

use super::*;
use crate::Point;

/// Asserts that every method, serial and parallel, and every reusable structure equals
/// [`brute_force`] exactly, and that the result is symmetric.
fn assert_all_agree<const D: usize>(points: &[Point<D>], radius: f64) -> Neighbours {
    let reference = brute_force(points, radius);
    assert!(reference.is_symmetric());
    for method in [
        SearchMethod::CellList,
        SearchMethod::KdTree,
        SearchMethod::BruteForce,
    ] {
        for parallel in [false, true] {
            let got = find_neighbours(points, radius, method, parallel).unwrap();
            assert_eq!(got, reference, "{method:?}, parallel = {parallel}");
        }
    }
    let list = CellList::new(points, radius).unwrap();
    assert_eq!(list.neighbours(points), reference);
    assert_eq!(list.par_neighbours(points), reference);
    let tree = KdTreeSearch::par_new(points, radius).unwrap();
    assert_eq!(tree.neighbours(), reference);
    assert_eq!(tree.par_neighbours(), reference);
    // Point queries at the nodes: the stencil plus the node itself (unless `H²` underflows).
    for (i, x) in points.iter().enumerate().step_by(points.len() / 16 + 1) {
        let mut from_list = Vec::new();
        list.for_each_within(x, |j| from_list.push(j));
        let mut from_tree = Vec::new();
        tree.for_each_within(x, |j| from_tree.push(j));
        from_list.sort_unstable();
        from_tree.sort_unstable();
        let mut expected = reference.neighbours(i).to_vec();
        if 0.0 < radius * radius {
            expected.push(i as u32);
        }
        expected.sort_unstable();
        assert_eq!(from_list, expected, "cell list query at node {i}");
        assert_eq!(from_tree, expected, "kd-tree query at node {i}");
    }
    reference
}

/// Asserts that the variable-support search, serial and parallel, equals
/// [`brute_force_variable`] exactly.
fn assert_variable_agrees<const D: usize>(points: &[Point<D>], radii: &[f64]) {
    let reference = brute_force_variable(points, radii);
    assert!(reference.is_symmetric());
    for parallel in [false, true] {
        let got = find_neighbours_variable(points, radii, parallel).unwrap();
        assert_eq!(got, reference, "parallel = {parallel}");
    }
}
