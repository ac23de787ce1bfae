//! Properties of the operators derived from volumes (`docs/theory.md` §5): compatibility from
//! translation invariance, linear consistency of the partition-of-unity dual gradient, and the
//! primal divergence's affine covariance (similarities only, for Voronoi volumes).

use super::*;
use crate::volume::{
    partition_volumes, shepard_derivatives, shepard_volumes, voronoi_cells_2d,
    voronoi_derivatives_2d, IntegrationGrid, VolumeDerivatives,
};

/// A jittered fitted unit square, its stencils of radius `reach` and its reverse pairs.
fn square(h: f64, reach: f64, seed: u64) -> (PointCloud<2>, Neighbours, Vec<usize>) {
    let domain = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
    let spec = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.25, seed },
        boundary: BoundaryMode::Fitted,
        grading: None,
    };
    let cloud = generate(&domain, &spec).unwrap();
    let nb = find_neighbours(&cloud.points, reach, SearchMethod::CellList, true).unwrap();
    let reverse = reverse_pairs(&nb);
    (cloud, nb, reverse)
}

fn unit_square() -> Cuboid<2> {
    Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap()
}

/// `B_i = −Σ_j ∂V_i/∂x_j`, the boundary terms that the volumes define.
fn domain_terms(nb: &Neighbours, dv: &VolumeDerivatives<2>) -> Vec<Point<2>> {
    (0..nb.node_count())
        .map(|i| -dv.translation_rate(nb, i))
        .collect()
}

/// The three volume families on one cloud: (name, volumes, derivatives, stencils, reverse,
/// boundary terms).
type Family = (
    &'static str,
    Vec<f64>,
    VolumeDerivatives<2>,
    Neighbours,
    Vec<usize>,
    Vec<Point<2>>,
    PointCloud<2>,
);

fn families(h: f64, seed: u64) -> Vec<Family> {
    let domain = unit_square();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, SUPPORT_RATIO * h).unwrap();
    let (cloud, nb, reverse) = square(h, kernel.support(), seed);
    let pk = PairKernels::new(&cloud.points, &nb, &kernel);
    let shepard = shepard_volumes(&nb, &pk);
    let shepard_dv = shepard_derivatives(&nb, &pk, &shepard);
    let cells = voronoi_cells_2d(&cloud.points, &nb, &domain).unwrap();
    let voronoi_dv = voronoi_derivatives_2d(&cloud.points, &nb, &domain).unwrap();
    let (_, wide, wide_reverse) = square(h, 2.0 * kernel.support() * (1.0 + 1e-9), seed);
    let grid = IntegrationGrid {
        cells_per_spacing: 2,
        order: 3,
    };
    let pu = partition_volumes(&cloud.points, &wide, &kernel, &domain, h, grid, &[]).unwrap();
    let zero = vec![Point::<2>::zeros(); cloud.len()];
    let pu_terms = domain_terms(&wide, &pu.derivatives);
    vec![
        (
            "shepard",
            shepard,
            shepard_dv,
            nb.clone(),
            reverse.clone(),
            zero,
            cloud.clone(),
        ),
        (
            "voronoi",
            cells.volumes,
            voronoi_dv,
            nb,
            reverse,
            cells.boundary,
            cloud.clone(),
        ),
        (
            "partition",
            pu.volumes,
            pu.derivatives,
            wide,
            wide_reverse,
            pu_terms,
            cloud,
        ),
    ]
}

#[test]
fn volume_gradients_are_compatible_when_the_volumes_sum_to_a_constant() {
    for (name, volumes, dv, nb, reverse, terms, _) in families(0.125, 3) {
        let gradient = volume_gradient(&nb, &reverse, &volumes, &dv);
        let c = compatibility_vectors(&gradient, &nb, &reverse, &volumes, &terms);
        let worst = c.iter().map(|c| c.norm()).fold(0.0, f64::max);
        if name == "shepard" {
            // Shepard volumes do not sum to a constant: the defect is ∂V_tot/∂x_j.
            assert!(worst > 1e-3 * 0.125, "{name}: {worst:.2e}");
        } else {
            assert!(worst < 1e-14, "{name}: max |C_j| = {worst:.2e}");
        }
    }
}

#[test]
fn only_partition_volumes_give_a_linearly_consistent_dual_gradient() {
    for (name, volumes, dv, nb, reverse, _, cloud) in families(0.125, 5) {
        let gradient = volume_gradient(&nb, &reverse, &volumes, &dv);
        let errors = gradient.consistency_errors(&nb, &cloud.points);
        let worst = errors.iter().copied().fold(0.0, f64::max);
        if name == "partition" {
            assert!(worst < 1e-10, "{name}: {worst:.2e}");
        } else {
            assert!(worst > 1e-2, "{name}: {worst:.2e}");
        }
    }
}

/// Interior Voronoi cells are covariant under similarities, so their primal divergence is
/// exact on dilations and rotations, but not under a stretch; Shepard and partition-of-unity
/// volumes with a fixed radial kernel are covariant under neither. Interior: the volume does
/// see `∂Ω`: nodes farther than the support `H` from it.
#[test]
fn primal_divergence_is_consistent_only_where_the_volumes_are_covariant() {
    let dilation = |x: &Point<2>| *x;
    let rotation = |x: &Point<2>| Point::<2>::new(-x[1], x[0]);
    let stretch = |x: &Point<2>| Point::<2>::new(x[0], 0.0);
    let h = 0.0625;
    let support = SUPPORT_RATIO * h;
    for (name, volumes, dv, nb, _, _, cloud) in families(h, 7) {
        let interior: Vec<usize> = (0..cloud.len())
            .filter(|&i| {
                cloud.points[i]
                    .iter()
                    .all(|&c| c > support && c < 1.0 - support)
            })
            .collect();
        assert!(
            interior.len() > 10,
            "{name}: {} interior nodes",
            interior.len()
        );
        let error = |field: &dyn Fn(&Point<2>) -> Point<2>, trace: f64| {
            let v: Vec<Point<2>> = cloud.points.iter().map(field).collect();
            let div = volume_divergence(&nb, &volumes, &dv, &v);
            interior
                .iter()
                .map(|&i| (div[i] - trace).abs())
                .fold(0.0, f64::max)
        };
        let (dilated, rotated, stretched) = (
            error(&dilation, 2.0),
            error(&rotation, 0.0),
            error(&stretch, 1.0),
        );
        assert!(stretched > 1e-2, "{name}: stretch {stretched:.2e}");
        if name == "voronoi" {
            assert!(
                dilated < 1e-10 && rotated < 1e-10,
                "{name}: {dilated:.2e} {rotated:.2e}"
            );
        } else {
            assert!(dilated > 1e-2, "{name}: dilation {dilated:.2e}");
        }
    }
}
