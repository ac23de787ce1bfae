//! [`discretise`] on a graded cloud: variable supports, per-node Voronoi reach and pair radii
//! still give a linearly consistent gradient that the exact correction makes compatible.

use super::*;
use crate::cloud::{generate, BoundaryMode, Layout};
use crate::expression::Expression;
use crate::geometry::{Ball, Cuboid, Difference, Shape};
use crate::kernel::KernelKind;

/// `[0, 1]²` minus the disk of radius 0.2 at the origin, a lattice of step 0.1 graded to
/// 0.0125 on the hole.
fn graded_plate() -> (Difference<2>, CloudSpec, PointCloud<2>) {
    let domain = Difference::new(
        Box::new(Cuboid::new(Point::zeros(), Point::repeat(1.0)).unwrap()) as Shape<2>,
        Box::new(Ball::new(Point::zeros(), 0.2).unwrap()),
    )
    .unwrap();
    let grading = "min(1, 0.125 + 1.5*max(sqrt(x^2 + y^2) - 0.2, 0))";
    let spec = CloudSpec {
        grading: Some(Expression::parse(grading).unwrap()),
        ..CloudSpec::uniform(0.1, Layout::Lattice, BoundaryMode::Embedded)
    };
    let cloud = generate(&domain, &spec).unwrap();
    (domain, spec, cloud)
}

fn spec(boundary: BoundaryChoice) -> DiscretisationSpec {
    DiscretisationSpec {
        gradient: GradientKind::Mls,
        volumes: VolumeChoice::Voronoi,
        correction: CorrectionChoice::Exact,
        boundary,
        voronoi_samples: 4,
        search: SearchMethod::CellList,
        cracks: Vec::new(),
    }
}

/// Linear consistency `Σ_j a_ij (x_j − x_i) = I` to 1e-10, `Σ V_i = |Ω|` to 1e-12 (relative),
/// the corrected `max_j |∇*1_j| ≤ 1e-8` (it starts above 1), for both boundary models.
#[test]
fn corrected_operators_of_a_graded_cloud_are_consistent_and_compatible() {
    let (domain, lattice, cloud) = graded_plate();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * cloud.spacing).unwrap();
    for boundary in [BoundaryChoice::Points, BoundaryChoice::Nodes] {
        let d = discretise(&cloud, Some(&lattice), &kernel, &domain, &spec(boundary)).unwrap();
        let area = 1.0 - std::f64::consts::PI * 0.04 / 4.0;
        let total: f64 = d.volumes.iter().sum();
        assert!((total / area - 1.0).abs() < 1e-12, "Σ V = {total}");
        for i in 0..cloud.len() {
            let range = d.neighbours.offsets()[i]..d.neighbours.offsets()[i + 1];
            let moment = d.neighbours.neighbours(i).iter().zip(range).fold(
                nalgebra::Matrix2::zeros(),
                |m, (&j, p)| {
                    m + d.gradient.coefficients[p]
                        * (cloud.points[j as usize] - cloud.points[i]).transpose()
                },
            );
            let error = (moment - nalgebra::Matrix2::identity()).abs().max();
            assert!(error < 1e-10, "node {i}: {error:e}");
        }
        assert!(d.initial_compatibility.max > 1.0, "{boundary:?}");
        assert!(
            d.compatibility.max < 1e-8,
            "{boundary:?}: {:e}",
            d.compatibility.max
        );
    }
}
