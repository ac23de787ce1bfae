//! Unit tests on exact lattices (ties at distance exactly `H`) and degenerate clouds.

use super::clouds::lattice;
use super::*;

/// Interior stencil sizes of the unit lattice: ties at `|d| = H` are excluded.
#[test]
fn unit_lattice_excludes_ties() {
    let points = lattice([9, 9], 1.0, 0.0, 0);
    let centre = 4 * 9 + 4;
    // d² < 1: nothing; d² < 4: the 8 at d² ∈ {1, 2}; just above 2: also the 4 at d² = 4.
    for (radius, count) in [(1.0, 0), (1.5, 8), (2.0, 8), (2.0 + 1e-12, 12), (3.0, 24)] {
        let nb = assert_all_agree(&points, radius);
        assert_eq!(nb.neighbours(centre).len(), count, "radius {radius}");
    }
}

#[test]
fn exact_3d_lattice_ties() {
    let points = lattice([6, 6, 6], 0.1, 0.0, 0);
    for k in [1.0, 2.0, 2.6, 3.0] {
        assert_all_agree(&points, k * 0.1);
    }
    let nb = assert_all_agree(&lattice([7, 7, 7], 1.0, 0.0, 0), 2.0);
    // d² ∈ {1, 2, 3}: 6 + 12 + 8 = 26 at the centre.
    assert_eq!(nb.neighbours(3 * 49 + 3 * 7 + 3).len(), 26);
}

#[test]
fn empty_cloud_is_default() {
    let nb = assert_all_agree::<2>(&[], 1.0);
    assert_eq!(nb, Neighbours::default());
    assert_eq!(nb.node_count(), 0);
    assert_variable_agrees::<3>(&[], &[]);
}

#[test]
fn single_point_has_no_neighbours() {
    let nb = assert_all_agree(&[Point::<3>::new(1.0, -2.0, 3.0)], 0.5);
    assert_eq!(nb.node_count(), 1);
    assert_eq!(nb.pair_count(), 0);
    assert_eq!(nb.counts(), vec![0]);
}

#[test]
fn identical_points_are_all_neighbours() {
    let points = vec![Point::<2>::new(0.3, 0.3); 50];
    let nb = assert_all_agree(&points, 1e-3);
    assert!(nb.counts().iter().all(|&c| c == 49));
    assert_variable_agrees(&points, &vec![0.2; 50]);
}

#[test]
fn line_in_3d_and_long_wall() {
    let line: Vec<Point<3>> = (0..200)
        .map(|i| Point::<3>::new(0.5, i as f64 * 0.01, 0.5))
        .collect();
    let nb = assert_all_agree(&line, 0.025);
    assert_eq!(nb.neighbours(100), &[98, 99, 101, 102]);
    let wall = lattice([1, 40, 40], 0.05, 0.0, 0);
    assert_all_agree(&wall, 0.11);
}

#[test]
fn large_cloud_uses_the_chunked_parallel_path() {
    let points = lattice([60, 50], 0.02, 0.25, 7);
    let nb = assert_all_agree(&points, 0.052);
    let mean = nb.pair_count() as f64 / nb.node_count() as f64;
    assert!(mean > 15.0 && mean < 22.0, "mean stencil {mean}");
}

#[test]
fn sparse_domain_caps_cells() {
    // Two far clusters: the naive grid would need ~10¹² cells.
    let mut points = lattice([5, 5], 1.0, 0.1, 1);
    points.extend(
        lattice([5, 5], 1.0, 0.1, 2)
            .iter()
            .map(|p| p.add_scalar(1e6)),
    );
    let list = CellList::new(&points, 1.2).unwrap();
    assert!(list.cell_count() <= 4 * points.len() + 64);
    assert_all_agree(&points, 1.2);
}

#[test]
fn huge_and_tiny_coordinates() {
    let points = vec![
        Point::<2>::new(1e300, 0.0),
        Point::<2>::new(1e300, 1.0),
        Point::<2>::new(-1e300, 0.0),
        Point::<2>::new(1e-300, 1e-300),
    ];
    assert_all_agree(&points, 1.5);
    assert_all_agree(&points, 1e-310);
    // kiddo documents `f64::MAX` as a coordinate it does not check for.
    let at_max = [
        Point::<2>::new(f64::MAX, 0.0),
        Point::<2>::new(f64::MAX, 0.5),
        Point::<2>::new(f64::MAX, 5.0),
        Point::<2>::new(f64::MAX, f64::MAX),
    ];
    assert_all_agree(&at_max, 1.0);
}

#[test]
fn queries_outside_the_box() {
    let points = lattice([10, 10], 1.0, 0.0, 0);
    let list = CellList::new(&points, 1.5).unwrap();
    let tree = KdTreeSearch::new(&points, 1.5).unwrap();
    for x in [
        Point::<2>::new(-1.0, 4.0),
        Point::<2>::new(-1.6, 4.0),
        Point::<2>::new(10.0, 9.5),
        Point::<2>::new(1e9, -1e9),
        Point::<2>::new(f64::NAN, 0.0),
        Point::<2>::new(f64::INFINITY, 0.0),
    ] {
        let mut expected: Vec<u32> = (0..points.len() as u32)
            .filter(|&j| (points[j as usize] - x).norm_squared() < 1.5 * 1.5)
            .collect();
        expected.sort_unstable();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        list.for_each_within(&x, |j| a.push(j));
        tree.for_each_within(&x, |j| b.push(j));
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, expected, "cell list at {x:?}");
        assert_eq!(b, expected, "kd-tree at {x:?}");
    }
}

#[test]
fn variable_support_is_symmetric_mean() {
    // H_0 = 1, H_1 = 3: the pair support is 2, so distance 1.9 pairs them, 2.0 does not.
    let radii = [1.0, 3.0];
    for (d, paired) in [(1.9, true), (2.0, false)] {
        let points = [Point::<2>::zeros(), Point::<2>::new(d, 0.0)];
        let nb = find_neighbours_variable(&points, &radii, false).unwrap();
        assert_eq!(nb.pair_count() == 2, paired, "distance {d}");
        assert_variable_agrees(&points, &radii);
    }
    let points = lattice([12, 12], 0.1, 0.2, 3);
    let radii: Vec<f64> = points.iter().map(|p| 0.12 + 0.2 * p[0]).collect();
    assert_variable_agrees(&points, &radii);
}
