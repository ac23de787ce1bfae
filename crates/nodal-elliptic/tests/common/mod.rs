//! Clouds and operators for the tests, built with nodal-core's public API the way the CLI's
//! `problems/operators.rs` builds them.

#![allow(dead_code)]

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal_core::correction::{correct_exact, correct_exact_embedded};
use nodal_core::embedded::{
    embedded_compatibility_vectors, lattice_outside_sites, matrix_volumes, BoundaryPoints,
};
use nodal_core::geometry::{Ball, Cuboid, Sdf, Shape, Union};
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::neighbours::{find_neighbours, Bodies, Neighbours, SearchMethod};
use nodal_core::operator::{
    build_gradient, compatibility_vectors, reverse_pairs, Gradient, GradientKind, PairKernels,
};
use nodal_core::volume::{node_boundary_terms, Dim, VolumeError, VoronoiCells, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::{BoundarySamples, Discretisation};

/// A cloud with everything a problem needs.
pub struct Fixture<const D: usize> {
    pub points: Vec<Point<D>>,
    pub neighbours: Neighbours,
    pub volumes: Vec<f64>,
    pub gradient: Gradient<D>,
    pub boundary: BoundarySamples<D>,
    pub spacing: f64,
}

impl<const D: usize> Fixture<D> {
    pub fn disc(&self) -> Discretisation<'_, D> {
        Discretisation {
            points: &self.points,
            neighbours: &self.neighbours,
            volumes: &self.volumes,
            gradient: &self.gradient,
            boundary: &self.boundary,
            spacing: self.spacing,
            node_spacing: None,
        }
    }
}

/// Voronoi cells, widening the stencils until every cell is certified.
fn cells<const D: usize>(points: &[Point<D>], h: f64, domain: &dyn Sdf<D>) -> VoronoiCells<D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut radius = 3.2 * h;
    loop {
        let nb = find_neighbours(points, radius, SearchMethod::CellList, true).unwrap();
        match Dim::<D>::voronoi_cells(points, &nb, domain, 8, &[], None) {
            Err(VolumeError::UncertifiedCell { .. }) => radius *= 1.5,
            other => return other.unwrap(),
        }
    }
}

/// The fitted unit box `[0, 1]^D`, jittered ±25 %, Voronoi volumes, boundary terms at nodes
/// fixed to the geometric precondition, and `kind` (RSPH1/MLS) at `H = 2.6 h`, exactly
/// corrected or not.
pub fn fitted_box<const D: usize>(
    h: f64,
    seed: u64,
    kind: GradientKind,
    corrected: bool,
) -> Fixture<D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    fitted_boxes(h, seed, kind, corrected, 1)
}

/// As [`fitted_box`], with `copies` of the box's cloud side by side at `x = 0, 2, 4, …`: a
/// cloud of `copies` bodies (no stencil crosses the gaps), the later copies numbered after.
pub fn fitted_boxes<const D: usize>(
    h: f64,
    seed: u64,
    kind: GradientKind,
    corrected: bool,
    copies: usize,
) -> Fixture<D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let cuboid = |k: usize| {
        let shift = Point::<D>::from_fn(|c, _| if c == 0 { 2.0 * k as f64 } else { 0.0 });
        Cuboid::new(shift, shift + Point::<D>::repeat(1.0)).unwrap()
    };
    let spec = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.25, seed },
        boundary: BoundaryMode::Fitted,
        grading: None,
    };
    let one = generate(&cuboid(0), &spec).unwrap().points;
    let points: Vec<Point<D>> = (0..copies)
        .flat_map(|k| {
            let shift = cuboid(k).min();
            one.iter().map(move |x| x + shift)
        })
        .collect();
    let domain: Box<dyn Sdf<D>> = if copies == 1 {
        Box::new(cuboid(0))
    } else {
        Box::new(
            Union::new(
                (0..copies)
                    .map(|k| Box::new(cuboid(k)) as Shape<D>)
                    .collect(),
            )
            .unwrap(),
        )
    };
    let domain = domain.as_ref();
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let neighbours =
        find_neighbours(&points, kernel.support(), SearchMethod::CellList, true).unwrap();
    let kernels = PairKernels::new(&points, &neighbours, &kernel);
    let cells = cells(&points, h, domain);
    let volumes = cells.volumes.clone();
    let bodies = Bodies::new(&neighbours);
    let terms = node_boundary_terms(&points, &cells.boundary, &bodies, &volumes)
        .unwrap()
        .terms;
    let mut gradient = build_gradient(kind, &points, &neighbours, &kernels, &volumes).unwrap();
    if corrected {
        let reverse = reverse_pairs(&neighbours);
        let c = compatibility_vectors(&gradient, &neighbours, &reverse, &volumes, &terms);
        gradient = correct_exact(
            &points,
            &neighbours,
            &kernels.value,
            &volumes,
            &gradient,
            &c,
        )
        .unwrap()
        .gradient;
    }
    let boundary = BoundarySamples::at_nodes(&points, &terms);
    Fixture {
        points,
        neighbours,
        volumes,
        gradient,
        boundary,
        spacing: h,
    }
}

/// The disk `r = 0.38` at `(0.5, 0.5)` in a ±20 % jittered lattice (embedded), boundary points
/// fixed to the precondition, matrix volumes, `kind` at `H = 3 h`, exactly corrected with
/// extension or not.
pub fn embedded_disk(h: f64, seed: u64, kind: GradientKind, corrected: bool) -> Fixture<2> {
    let domain = Ball::new(Point::<2>::from([0.5, 0.5]), 0.38).unwrap();
    let spec = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.2, seed },
        boundary: BoundaryMode::Embedded,
        grading: None,
    };
    let points = generate(&domain, &spec).unwrap().points;
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * h).unwrap();
    let neighbours =
        find_neighbours(&points, kernel.support(), SearchMethod::CellList, true).unwrap();
    let kernels = PairKernels::new(&points, &neighbours, &kernel);
    let cells = cells(&points, h, &domain);
    let volumes = cells.volumes.clone();
    let radius = 1.5 * h;
    let outside = lattice_outside_sites(&domain, &spec, radius).unwrap();
    let raw =
        BoundaryPoints::pair(&domain, &points, &cells.boundary_measure, &outside, radius).unwrap();
    let fixed = raw.fixed(&Bodies::new(&neighbours), &volumes).unwrap();
    let mut gradient = build_gradient(kind, &points, &neighbours, &kernels, &volumes).unwrap();
    if corrected {
        let mv = matrix_volumes(&points, &volumes, &fixed).unwrap();
        let reverse = reverse_pairs(&neighbours);
        let node_vectors = fixed.node_boundary_vectors(points.len());
        let c =
            embedded_compatibility_vectors(&gradient, &neighbours, &reverse, &mv, &node_vectors);
        gradient = correct_exact_embedded(&points, &neighbours, &kernels.value, &mv, &gradient, &c)
            .unwrap()
            .gradient;
    }
    let boundary = BoundarySamples::from_points(&fixed);
    Fixture {
        points,
        neighbours,
        volumes,
        gradient,
        boundary,
        spacing: h,
    }
}

/// `max_i |u_i − u*_i| / max_i |u*_i|`.
pub fn max_relative(u: &[f64], exact: &[f64]) -> f64 {
    let e = u
        .iter()
        .zip(exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    e / exact.iter().map(|b| b.abs()).fold(0.0, f64::max)
}
