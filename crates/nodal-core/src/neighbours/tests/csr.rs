//! [`Neighbours::from_csr`] accepts exactly the valid symmetric CSR pair lists.

use super::*;

#[test]
fn round_trip_of_a_search() {
    let points = super::clouds::lattice([7, 5], 1.0, 0.2, 11);
    let nb = brute_force(&points, 1.6);
    let back = Neighbours::from_csr(nb.offsets().to_vec(), nb.indices().to_vec()).unwrap();
    assert_eq!(back, nb);
    assert_eq!(nb.counts().iter().sum::<usize>(), nb.pair_count());
    assert_eq!(nb.neighbours(points.len()), &[] as &[u32]);
    assert_eq!(
        Neighbours::from_csr(vec![], vec![]).unwrap(),
        Neighbours::default()
    );
}

#[test]
fn rejects_broken_invariants() {
    let cases: [(Vec<usize>, Vec<u32>, &str); 8] = [
        (vec![], vec![0], "empty offsets"),
        (vec![1, 1], vec![0], "offsets[0]"),
        (vec![0, 1], vec![], "offsets[1]"),
        (vec![0, 2, 1, 2], vec![1, 2], "decrease"),
        (vec![0, 1, 1], vec![5], "there are 2 nodes"),
        (vec![0, 1, 2], vec![0, 0], "itself"),
        (vec![0, 2, 3, 4], vec![2, 1, 0, 0], "ascending"),
        (vec![0, 1, 1], vec![1], "does not list"),
    ];
    for (offsets, indices, what) in cases {
        match Neighbours::from_csr(offsets.clone(), indices.clone()) {
            Err(NeighbourError::InvalidCsr(msg)) => assert!(msg.contains(what), "{msg}"),
            other => panic!("{offsets:?} {indices:?}: {other:?}"),
        }
    }
}
