//! Bodies for the tests, built through `nodal_core::discretise` as the CLI builds them.

#![allow(dead_code)]

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal_core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, Discretisation, DiscretisationSpec,
};
use nodal_core::geometry::Cuboid;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_dynamics::{Body, Material, Materials};

/// A box `[0, size]` filled at spacing `h` (fitted, jittered ±`jitter`), RSPH1 at `H = 2.6 h`,
/// Voronoi volumes, boundary terms at nodes, corrected exactly or not, of `material`.
pub fn box_body<const D: usize>(
    size: Point<D>,
    h: f64,
    jitter: f64,
    corrected: bool,
    material: &Material,
) -> (Body<D>, Discretisation<D>)
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let domain = Cuboid::new(Point::<D>::zeros(), size).unwrap();
    let layout = if jitter > 0.0 {
        Layout::Jittered { jitter, seed: 7 }
    } else {
        Layout::Lattice
    };
    let spec = CloudSpec::uniform(h, layout, BoundaryMode::Fitted);
    let cloud = generate(&domain, &spec).unwrap();
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let operators = DiscretisationSpec {
        correction: if corrected {
            CorrectionChoice::Exact
        } else {
            CorrectionChoice::None
        },
        boundary: BoundaryChoice::Nodes,
        voronoi_samples: 8,
        ..DiscretisationSpec::default()
    };
    let disc = discretise(&cloud, Some(&spec), &kernel, &domain, &operators).unwrap();
    let materials = Materials::uniform(*material, cloud.len());
    let body = Body::from_discretisation(cloud.points.clone(), disc.clone(), &materials);
    (body, disc)
}
