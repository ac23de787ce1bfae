//! Tests of the Voronoi cells cut by a crack: exact tiling, telescoping terms, face normals.

use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use crate::geometry::{Crack, Cuboid};
use crate::neighbours::{find_neighbours, Bodies, SearchMethod};

/// `[−0.5, 0.5] × [−1, 1]`, area 2.
fn plate() -> Cuboid<2> {
    Cuboid::new(Point::from([-0.5, -1.0]), Point::from([0.5, 1.0])).unwrap()
}

/// Cells of the embedded (cell-centred) cloud of `plate()` cut by the crack `y = y0`,
/// `|x| < 0.1`, at `H = 3h`.
fn cracked(h: f64, layout: Layout, y0: f64) -> (PointCloud<2>, VoronoiCells<2>) {
    let spec = CloudSpec {
        spacing: h,
        layout,
        boundary: BoundaryMode::Embedded,
        grading: None,
    };
    let cloud = generate(&plate(), &spec).unwrap();
    let nb = find_neighbours(&cloud.points, 3.0 * h, SearchMethod::CellList, true).unwrap();
    let crack = Crack::new(Point::from([-0.1, y0]), Point::from([0.1, y0]));
    let cells = voronoi_cells_2d_cracked(&cloud.points, &nb, &plate(), &[crack]).unwrap();
    (cloud, cells)
}

fn node_at(cloud: &PointCloud<2>, x: f64, y: f64) -> usize {
    let target = Point::from([x, y]);
    (0..cloud.len())
        .min_by(|&a, &b| {
            (cloud.points[a] - target)
                .norm()
                .total_cmp(&(cloud.points[b] - target).norm())
        })
        .unwrap()
}

fn assert_tiles_and_telescopes(cells: &VoronoiCells<2>) {
    assert!(
        (cells.total_volume() - 2.0).abs() < 1e-12,
        "{}",
        cells.total_volume()
    );
    let sum: Point<2> = cells.boundary.iter().sum();
    assert!(sum.norm() < 1e-13, "Σ Γ = {sum:?}");
}

#[test]
fn crack_between_lattice_rows_is_a_face_of_both_rows() {
    let h = 0.05;
    let (cloud, cells) = cracked(h, Layout::Lattice, 0.0);
    assert_tiles_and_telescopes(&cells);
    for (x, expected) in [(0.025, h), (0.075, h), (-0.075, h), (0.125, 0.0)] {
        let above = node_at(&cloud, x, 0.025);
        let below = node_at(&cloud, x, -0.025);
        assert!((cells.boundary[above] - Point::from([0.0, -expected])).norm() < 1e-14);
        assert!((cells.boundary[below] - Point::from([0.0, expected])).norm() < 1e-14);
        assert!((cells.volumes[above] - h * h).abs() < 1e-15);
    }
}

#[test]
fn crack_through_a_row_of_cells_splits_them() {
    let h = 0.05;
    let (cloud, cells) = cracked(h, Layout::Lattice, 0.01);
    assert_tiles_and_telescopes(&cells);
    let (above, below) = (
        node_at(&cloud, 0.025, 0.025),
        node_at(&cloud, 0.025, -0.025),
    );
    // The node above keeps [0.01, 0.05]; the sliver [0, 0.01] goes to the node below.
    assert!((cells.volumes[above] - h * 0.04).abs() < 1e-15);
    assert!((cells.volumes[below] - h * 0.06).abs() < 1e-15);
    assert!((cells.boundary[above] - Point::from([0.0, -h])).norm() < 1e-14);
    assert!((cells.boundary[below] - Point::from([0.0, h])).norm() < 1e-14);
}

#[test]
fn jittered_cracked_cells_tile_and_meet_the_precondition_after_the_fix() {
    let h = 0.05;
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 3,
    };
    let (cloud, cells) = cracked(h, layout, 0.003);
    assert_tiles_and_telescopes(&cells);
    // Nodes within the crack's extent just above it see it as a face of about their width.
    let near: Vec<usize> = (0..cloud.len())
        .filter(|&i| {
            let p = cloud.points[i];
            p[0].abs() < 0.07 && p[1] > 0.003 && p[1] < 0.003 + 0.5 * h
        })
        .collect();
    assert!(!near.is_empty());
    let faces: f64 = near.iter().map(|&i| -cells.boundary[i][1]).sum();
    assert!(near.iter().all(|&i| cells.boundary[i][1] < -0.3 * h));
    assert!(faces > 0.1, "{faces}");
    let nb = find_neighbours(&cloud.points, 3.0 * h, SearchMethod::CellList, true).unwrap();
    let bodies = Bodies::new(&nb);
    let fixed = node_boundary_terms(
        &cloud.points,
        &cells.boundary,
        &cells.crack_faces,
        &bodies,
        &cells.volumes,
    )
    .unwrap();
    assert!(fixed.gap_after.zero_order < 1e-12 && fixed.gap_after.first_order < 1e-12);
    let sum: Point<2> = fixed.terms.iter().sum();
    assert!(sum.norm() < 1e-12);
    // The precondition of the matrix volumes: Σ_j Γ'_j ⊗ x_j = Σ_j M_j.
    let moment = fixed
        .terms
        .iter()
        .zip(&cloud.points)
        .fold(nalgebra::Matrix2::zeros(), |m, (g, x)| {
            m + g * x.transpose()
        });
    let matrix_volumes = fixed.matrix_volumes.as_ref().unwrap();
    let total = matrix_volumes.iter().sum::<nalgebra::Matrix2<f64>>();
    assert!((moment - total).norm() < 1e-12, "{moment} against {total}");
}

/// On the lattice with the crack between two rows, the crack faces sit on the crack: the two
/// faces' first moments cancel, so the crack adds nothing to the precondition gap of the
/// uncracked plate (whose terms at nodes are `h/2` inside its edges), and the matrix volume of a
/// face node is `V I − Γᶜ ⊗ (x̄ − x) = h² I − (h²/2) n ⊗ n`.
#[test]
fn crack_faces_lie_on_the_crack_and_add_no_precondition_gap() {
    let h = 0.05;
    let (cloud, cells) = cracked(h, Layout::Lattice, 0.0);
    let nb = find_neighbours(&cloud.points, 3.0 * h, SearchMethod::CellList, true).unwrap();
    let bodies = Bodies::new(&nb);
    let terms = |c: &VoronoiCells<2>| {
        node_boundary_terms(
            &cloud.points,
            &c.boundary,
            &c.crack_faces,
            &bodies,
            &c.volumes,
        )
        .unwrap()
    };
    let fixed = terms(&cells);
    let plain = voronoi_cells_2d(&cloud.points, &nb, &plate()).unwrap();
    assert!(plain.crack_faces.is_empty());
    let uncracked = terms(&plain);
    assert!(uncracked.matrix_volumes.is_none());
    let (a, b) = (fixed.gap_before, uncracked.gap_before);
    assert!(b.first_order > 1e-3, "{b:?}");
    assert!(
        (a.first_order - b.first_order).abs() < 1e-12 * b.first_order,
        "{a:?} {b:?}"
    );
    assert_eq!(fixed.crack_faces.len(), 8);
    let above = node_at(&cloud, 0.025, 0.025);
    let face = fixed.crack_faces.iter().find(|f| f.node == above).unwrap();
    assert!((face.centre - Point::from([0.025, 0.0])).norm() < 1e-15);
    let m = fixed.matrix_volumes.as_ref().unwrap()[above];
    let n = Point::from([0.0, 1.0]);
    let expected = nalgebra::Matrix2::identity() * h * h - n * n.transpose() * (0.5 * h * h);
    // The fix leaves the face terms as they are (measured 1.8e-15 h² away): their moments
    // cancel, so the plate's edges take the whole of their own `h/2` gap.
    assert!(
        (m - expected).norm() < 1e-12 * h * h,
        "{m} against {expected}"
    );
    let far = node_at(&cloud, 0.3, 0.5);
    let v = cells.volumes[far];
    assert_eq!(
        fixed.matrix_volumes.as_ref().unwrap()[far],
        nalgebra::Matrix2::identity() * v
    );
}
