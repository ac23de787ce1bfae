//! Invalid input is reported, never a panic.

use super::*;

#[test]
fn invalid_radius() {
    let points = [Point::<2>::zeros()];
    for radius in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        for method in [
            SearchMethod::CellList,
            SearchMethod::KdTree,
            SearchMethod::BruteForce,
        ] {
            match find_neighbours(&points, radius, method, false) {
                Err(NeighbourError::InvalidRadius(r)) => {
                    assert!(r.to_bits() == radius.to_bits())
                }
                other => panic!("{method:?} with radius {radius}: {other:?}"),
            }
        }
    }
    assert!(matches!(
        CellList::new(&points, -2.0),
        Err(NeighbourError::InvalidRadius(r)) if r == -2.0
    ));
}

#[test]
fn non_finite_point_names_the_index() {
    let points = [
        Point::<3>::zeros(),
        Point::<3>::new(0.0, 1.0, 0.0),
        Point::<3>::new(0.0, f64::INFINITY, 2.0),
    ];
    for method in [
        SearchMethod::CellList,
        SearchMethod::KdTree,
        SearchMethod::BruteForce,
    ] {
        let err = find_neighbours(&points, 1.0, method, true).unwrap_err();
        assert_eq!(
            err,
            NeighbourError::NonFinitePoint {
                index: 2,
                coordinates: vec![0.0, f64::INFINITY, 2.0]
            }
        );
        assert!(err.to_string().contains("node 2"));
    }
    assert!(matches!(
        find_neighbours_variable(&points, &[1.0; 3], false),
        Err(NeighbourError::NonFinitePoint { index: 2, .. })
    ));
}

#[test]
fn variable_radii_are_checked() {
    let points = [Point::<2>::zeros(), Point::<2>::new(1.0, 0.0)];
    assert_eq!(
        find_neighbours_variable(&points, &[1.0], false),
        Err(NeighbourError::RadiusCount {
            points: 2,
            radii: 1
        })
    );
    assert_eq!(
        find_neighbours_variable(&points, &[1.0, 0.0], false),
        Err(NeighbourError::InvalidNodeRadius {
            index: 1,
            radius: 0.0
        })
    );
}

#[test]
fn overflowing_bounding_box() {
    let points = [
        Point::<2>::new(-1.5e308, 0.0),
        Point::<2>::new(1.5e308, 0.0),
    ];
    assert!(matches!(
        find_neighbours(&points, 1.0, SearchMethod::CellList, false),
        Err(NeighbourError::TooManyCells { axis: 0, .. })
    ));
    // The kd-tree and brute force still work there.
    let reference = brute_force(&points, 1.0);
    assert_eq!(
        find_neighbours(&points, 1.0, SearchMethod::KdTree, false).unwrap(),
        reference
    );
}
