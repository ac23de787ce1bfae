//! Clouds and operators for the tests: nodal-core's `discretise` and the library's link from it
//! (`BoundarySamples::from_core`, `Discretisation::from_core`), as a user of both crates would
//! build them.

#![allow(dead_code)]

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal_core::discretise::{discretise, CorrectionChoice, DiscretisationSpec};
use nodal_core::geometry::{Ball, Cuboid, Sdf, Shape, Union};
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::operator::GradientKind;
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::{BoundarySamples, Discretisation};

/// A cloud with everything a problem needs.
pub struct Fixture<const D: usize> {
    /// The nodes and their spacing.
    pub cloud: PointCloud<D>,
    /// The operators `discretise` built on them.
    pub operators: nodal_core::discretise::Discretisation<D>,
    /// The boundary samples of the operators.
    pub boundary: BoundarySamples<D>,
}

impl<const D: usize> Fixture<D> {
    pub fn disc(&self) -> Discretisation<'_, D> {
        Discretisation::from_core(&self.cloud, &self.operators, &self.boundary)
    }
}

/// Voronoi volumes, `kind` at the kernel's support, exactly corrected or not.
fn spec(kind: GradientKind, corrected: bool) -> DiscretisationSpec {
    DiscretisationSpec {
        gradient: kind,
        correction: if corrected {
            CorrectionChoice::Exact
        } else {
            CorrectionChoice::None
        },
        voronoi_samples: 8,
        ..DiscretisationSpec::default()
    }
}

/// `discretise` and the boundary samples of `cloud` (`lattice`: its lattice, for the
/// boundary points of an embedded cloud).
fn fixture<const D: usize>(
    cloud: PointCloud<D>,
    lattice: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
) -> Fixture<D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let operators = discretise(&cloud, lattice, kernel, domain, spec).unwrap();
    let boundary = BoundarySamples::from_core(&cloud, &operators, kernel, domain, spec).unwrap();
    Fixture {
        cloud,
        operators,
        boundary,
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
    let lattice = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.25, seed },
        boundary: BoundaryMode::Fitted,
        grading: None,
    };
    let one = generate(&cuboid(0), &lattice).unwrap();
    let points: Vec<Point<D>> = (0..copies)
        .flat_map(|k| {
            let shift = cuboid(k).min();
            one.points.iter().map(move |x| x + shift)
        })
        .collect();
    let kinds = (0..copies)
        .flat_map(|_| one.kinds.iter().copied())
        .collect();
    let cloud = PointCloud::from_points(points, Some(kinds), h).unwrap();
    let domain: Box<dyn Sdf<D>> = if copies == 1 {
        Box::new(cuboid(0))
    } else {
        let parts = (0..copies).map(|k| Box::new(cuboid(k)) as Shape<D>);
        Box::new(Union::new(parts.collect()).unwrap())
    };
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let spec = spec(kind, corrected);
    fixture(cloud, None, &kernel, domain.as_ref(), &spec)
}

/// The disk `r = 0.38` at `(0.5, 0.5)` in a ±20 % jittered lattice (embedded), boundary points
/// fixed to the precondition, matrix volumes, `kind` at `H = 3 h`, exactly corrected with
/// extension or not.
pub fn embedded_disk(h: f64, seed: u64, kind: GradientKind, corrected: bool) -> Fixture<2> {
    let domain = Ball::new(Point::<2>::from([0.5, 0.5]), 0.38).unwrap();
    let lattice = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.2, seed },
        boundary: BoundaryMode::Embedded,
        grading: None,
    };
    let cloud = generate(&domain, &lattice).unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * h).unwrap();
    let spec = spec(kind, corrected);
    fixture(cloud, Some(&lattice), &kernel, &domain, &spec)
}

/// The verdict of a patch test on one cloud, whose error `error(corrected)` is computed with the
/// corrected gradient and without: exact to 1e-9 with it, wrong by at least 1e-4 without it (so
/// the test can fail both ways).
pub fn only_the_corrected_passes(label: &str, error: impl Fn(bool) -> f64) {
    let (corrected, raw) = (error(true), error(false));
    println!("{label} corrected: {corrected:.3e}, uncorrected: {raw:.3e}");
    assert!(corrected <= 1e-9, "{label} corrected: {corrected:.3e}");
    assert!(raw >= 1e-4, "{label} uncorrected: {raw:.3e}");
}
