//! `problem = "operators"`: nodal volumes, a gradient, its compatibility defect `‖∇*1‖`, and
//! the compatibility correction (`METHOD.md` §1–3).
//!
//! Two boundary models, each changed by the least amount that makes its geometric precondition
//! exact (without it no consistent gradient can be compatible):
//! - **terms at nodes** (fitted clouds, and embedded ones with
//!   `operators.embedded_boundary = "nodes"`): `Γ_j = ∫_{∂Ω ∩ cell_j} n dS` from the Voronoi
//!   cells clipped by Ω; `C_j = Σ_i V_i A_ij − Γ_j`; precondition `Σ_j Γ_j = 0`,
//!   `Σ_j Γ_j ⊗ x_j = (Σ_i V_i) I`;
//! - **boundary points** (embedded clouds, the default): `b = (i, o)` where the segment from an
//!   inside node to a removed lattice site crosses ∂Ω, boundary values extrapolated
//!   `u_b = u_i + ∇_i u·(x_b − x_i)`, matrix volumes `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)`,
//!   `C_j = Σ_i M_i A_ij − Σ_{b∈B(j)} Γ_b` (`METHOD.md` §4, Fougeron & Aubry, CMAME 2019).

use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::{CloudSpec, PointCloud};
use nodal_core::embedded::{
    correct_exact_embedded, embedded_compatibility_vectors, lattice_outside_sites, matrix_volumes,
    BoundaryPoints,
};
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{find_neighbours, Neighbours, SearchMethod};
use nodal_core::operator::{
    build_gradient, compatibility, compatibility_vectors, correct_approximate, correct_exact,
    reverse_pairs, Gradient, PairKernels,
};
use nodal_core::volume::{
    node_boundary_terms, shepard_volumes, Dim, NodeBoundary, VolumeError, VoronoiCells,
    VoronoiCellsIn,
};
use nodal_core::Point;

use super::{node_fields, Evaluation};
use crate::case::schema::{CorrectionName, EmbeddedBoundaryName, VolumesName};
use crate::case::settings::OperatorSettings;
use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// Smallest stencil radius over `h` for the Voronoi construction: the clipped cells of jittered
/// embedded clouds reach about `1.3 h` from their node, and a cell is certified by neighbours
/// within twice that distance.
const VORONOI_RADIUS_RATIO: f64 = 3.2;

/// Voronoi cells, searching a wider stencil when the operator's support cannot certify them.
fn voronoi_cells<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    support: f64,
    domain: &dyn Sdf<D>,
    samples: usize,
    search: SearchMethod,
) -> anyhow::Result<VoronoiCells<D>>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut radius = support;
    let mut own = None;
    if radius < VORONOI_RADIUS_RATIO * cloud.spacing {
        radius = VORONOI_RADIUS_RATIO * cloud.spacing;
        own = Some(find_neighbours(&cloud.points, radius, search, true)?);
    }
    for _ in 0..3 {
        let stencils = own.as_ref().unwrap_or(neighbours);
        match Dim::<D>::voronoi_cells(&cloud.points, stencils, domain, samples) {
            Err(VolumeError::UncertifiedCell { .. }) => {
                radius *= 1.5;
                own = Some(find_neighbours(&cloud.points, radius, search, true)?);
            }
            other => return other.context("Voronoi cells"),
        }
    }
    anyhow::bail!("Voronoi cells are not certified even with stencils of radius {radius} (the cloud is very irregular)")
}

/// Pair radius of the boundary points over `h`: the inside node and the removed lattice site of a
/// boundary point are at most this far apart.
const PAIR_RADIUS_RATIO: f64 = 1.5;

/// Iteration limit of the approximate correction.
const APPROXIMATE_MAX_ITERATIONS: usize = 20_000;

/// What a correction produced, besides the operator.
struct CorrectionReport {
    /// Non-zeros of the factored matrix (exact) or of the operator's pairs (approximate).
    nonzeros: Option<usize>,
    /// Krylov iterations (approximate).
    iterations: Option<usize>,
    /// Whether the target was reached (approximate).
    converged: Option<bool>,
}

/// The boundary discretisation of a run, after the fix of its precondition.
enum BoundaryModel<const D: usize> {
    /// Terms `Γ_j` carried by nodes.
    Nodes(NodeBoundary<D>),
    /// Boundary points with extrapolated values, and the matrix volumes they induce.
    Points {
        points: BoundaryPoints<D>,
        matrix_volumes: Vec<nalgebra::SMatrix<f64, D, D>>,
        node_vectors: Vec<Point<D>>,
        gap_before: f64,
        gap_after: f64,
    },
}

impl<const D: usize> BoundaryModel<D> {
    fn new(
        cloud: &PointCloud<D>,
        spec: Option<&CloudSpec>,
        domain: &dyn Sdf<D>,
        cells: &VoronoiCells<D>,
        volumes: &[f64],
        model: EmbeddedBoundaryName,
    ) -> anyhow::Result<Self> {
        let total: f64 = volumes.iter().sum();
        match (spec, model) {
            (Some(spec), EmbeddedBoundaryName::Points) if cloud.boundary_count() == 0 => {
                let radius = PAIR_RADIUS_RATIO * cloud.spacing;
                let outside =
                    lattice_outside_sites(domain, spec, radius).context("outside lattice sites")?;
                let raw = BoundaryPoints::pair(
                    domain,
                    &cloud.points,
                    &cells.boundary_measure,
                    &outside,
                    radius,
                )
                .context("boundary points")?;
                let points = raw.fixed(total).context("boundary weights")?;
                let gap = |p: &BoundaryPoints<D>| {
                    let g = p.precondition_gap(total);
                    g.zero_order.max(g.first_order)
                };
                let matrix_volumes =
                    matrix_volumes(&cloud.points, volumes, &points).context("matrix volumes")?;
                Ok(Self::Points {
                    node_vectors: points.node_boundary_vectors(cloud.len()),
                    gap_before: gap(&raw),
                    gap_after: gap(&points),
                    points,
                    matrix_volumes,
                })
            }
            _ => Ok(Self::Nodes(
                node_boundary_terms(&cloud.points, &cells.boundary, total)
                    .context("boundary terms")?,
            )),
        }
    }

    /// The compatibility vectors `C_j` of `gradient`.
    fn compatibility_vectors(
        &self,
        gradient: &Gradient<D>,
        neighbours: &Neighbours,
        reverse: &[usize],
        volumes: &[f64],
    ) -> Vec<Point<D>> {
        match self {
            Self::Nodes(b) => {
                compatibility_vectors(gradient, neighbours, reverse, volumes, &b.terms)
            }
            Self::Points {
                matrix_volumes,
                node_vectors,
                ..
            } => embedded_compatibility_vectors(
                gradient,
                neighbours,
                reverse,
                matrix_volumes,
                node_vectors,
            ),
        }
    }

    /// The correction of `gradient` for this boundary model: exact, or approximate to the
    /// target `‖∇̃*1‖_L2 ≤ tolerance` (`Some(tolerance)`).
    #[allow(clippy::too_many_arguments)]
    fn correct(
        &self,
        points: &[Point<D>],
        neighbours: &Neighbours,
        w: &[f64],
        volumes: &[f64],
        gradient: &Gradient<D>,
        c: &[Point<D>],
        tolerance: Option<f64>,
    ) -> anyhow::Result<(Gradient<D>, CorrectionReport)> {
        match (self, tolerance) {
            (Self::Nodes(_), None) => {
                let r = correct_exact(points, neighbours, w, volumes, gradient, c)
                    .context("exact correction")?;
                let report = CorrectionReport {
                    nonzeros: Some(r.matrix_nonzeros),
                    iterations: None,
                    converged: None,
                };
                Ok((r.gradient, report))
            }
            (Self::Nodes(_), Some(tolerance)) => {
                let r = correct_approximate(
                    points,
                    neighbours,
                    w,
                    volumes,
                    gradient,
                    c,
                    tolerance,
                    APPROXIMATE_MAX_ITERATIONS,
                )
                .context("approximate correction")?;
                let report = CorrectionReport {
                    nonzeros: None,
                    iterations: Some(r.iterations),
                    converged: Some(r.converged),
                };
                Ok((r.gradient, report))
            }
            (Self::Points { matrix_volumes, .. }, None) => {
                let r = correct_exact_embedded(points, neighbours, w, matrix_volumes, gradient, c)
                    .context("exact correction with matrix volumes")?;
                let report = CorrectionReport {
                    nonzeros: Some(r.matrix_nonzeros),
                    iterations: None,
                    converged: None,
                };
                Ok((r.gradient, report))
            }
            (Self::Points { .. }, Some(_)) => {
                anyhow::bail!("the approximate correction is not available with boundary points (rejected by Settings)")
            }
        }
    }

    /// Relative precondition gap before and after the fix.
    fn gaps(&self) -> (f64, f64) {
        match self {
            Self::Nodes(b) => (
                b.gap_before.zero_order.max(b.gap_before.first_order),
                b.gap_after.zero_order.max(b.gap_after.first_order),
            ),
            Self::Points {
                gap_before,
                gap_after,
                ..
            } => (*gap_before, *gap_after),
        }
    }

    /// Number of boundary points (0 for terms at nodes).
    fn point_count(&self) -> usize {
        match self {
            Self::Nodes(_) => 0,
            Self::Points { points, .. } => points.len(),
        }
    }
}

/// Max over nodes of `|A_ii + Σ_j a_ij| / Σ_j |a_ij|`: zero-order consistency of the stored
/// coefficients (round-off for the difference form).
fn zero_order_error_max<const D: usize>(gradient: &Gradient<D>, neighbours: &Neighbours) -> f64 {
    (0..neighbours.node_count())
        .map(|i| {
            let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
            let row = &gradient.coefficients[range];
            let scale: f64 = row.iter().map(|a| a.norm()).sum();
            let sum = gradient.diagonal(neighbours, i) + row.iter().sum::<Point<D>>();
            if scale > 0.0 {
                sum.norm() / scale
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// Builds the operators of one run and measures them.
pub fn evaluate<const D: usize>(
    cloud: &PointCloud<D>,
    spec: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    settings: &OperatorSettings,
    search: SearchMethod,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut timings = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |timings: &mut Vec<(String, f64)>, stage: &str| {
        timings.push((stage.to_string(), clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    let points = &cloud.points;
    let neighbours =
        find_neighbours(points, kernel.support(), search, true).context("neighbour search")?;
    let kernels = PairKernels::new(points, &neighbours, kernel);
    lap(&mut timings, "neighbours");
    let cells = voronoi_cells(
        cloud,
        &neighbours,
        kernel.support(),
        domain,
        settings.voronoi_samples,
        search,
    )?;
    let volumes = match settings.volumes {
        VolumesName::Shepard => shepard_volumes(&neighbours, &kernels),
        VolumesName::Voronoi => cells.volumes.clone(),
    };
    let volume_sum: f64 = volumes.iter().sum();
    let boundary = BoundaryModel::new(
        cloud,
        spec,
        domain,
        &cells,
        &volumes,
        settings.embedded_boundary,
    )?;
    lap(&mut timings, "volumes");
    let gradient = build_gradient(settings.gradient, points, &neighbours, &kernels, &volumes)
        .context("gradient (a larger operators.support may help)")?;
    let reverse = reverse_pairs(&neighbours);
    let c = boundary.compatibility_vectors(&gradient, &neighbours, &reverse, &volumes);
    let initial = compatibility(&c, &volumes);
    lap(&mut timings, "gradient");
    let mut metrics = Metrics::new();
    let (gradient, c) = match settings.correction {
        CorrectionName::None => (gradient, c),
        CorrectionName::Exact | CorrectionName::Approximate => {
            let start = Instant::now();
            let tolerance =
                (settings.correction == CorrectionName::Approximate).then_some(settings.tolerance);
            let (corrected, report) = boundary.correct(
                points,
                &neighbours,
                &kernels.value,
                &volumes,
                &gradient,
                &c,
                tolerance,
            )?;
            metrics.insert("correction_seconds".into(), start.elapsed().as_secs_f64());
            if let Some(nonzeros) = report.nonzeros {
                metrics.insert("correction_matrix_nonzeros".into(), nonzeros as f64);
            }
            if let Some(iterations) = report.iterations {
                metrics.insert("correction_iterations".into(), iterations as f64);
            }
            if let Some(converged) = report.converged {
                metrics.insert(
                    "correction_converged".into(),
                    f64::from(u8::from(converged)),
                );
            }
            let c = boundary.compatibility_vectors(&corrected, &neighbours, &reverse, &volumes);
            (corrected, c)
        }
    };
    metrics.entry("correction_seconds".into()).or_insert(0.0);
    lap(&mut timings, "correction");
    let measure = compatibility(&c, &volumes);
    let consistency = gradient.consistency_errors(&neighbours, points);
    metrics.insert("nodes".into(), cloud.len() as f64);
    metrics.insert("boundary_nodes".into(), cloud.boundary_count() as f64);
    metrics.insert("pairs".into(), neighbours.pair_count() as f64);
    metrics.insert(
        "neighbours_mean".into(),
        neighbours.pair_count() as f64 / cloud.len() as f64,
    );
    metrics.insert("compat_error_l2".into(), measure.l2);
    metrics.insert("compat_error_max".into(), measure.max);
    metrics.insert("compat_error_l2_initial".into(), initial.l2);
    metrics.insert("compat_error_max_initial".into(), initial.max);
    metrics.insert(
        "consistency_error_max".into(),
        consistency.iter().copied().fold(0.0, f64::max),
    );
    metrics.insert(
        "zero_order_error_max".into(),
        zero_order_error_max(&gradient, &neighbours),
    );
    metrics.insert("volume_sum".into(), volume_sum);
    metrics.insert(
        "boundary_measure".into(),
        cells.boundary_measure.iter().sum(),
    );
    let (gap_before, gap_after) = boundary.gaps();
    metrics.insert("precondition_gap_initial".into(), gap_before);
    metrics.insert("precondition_gap".into(), gap_after);
    metrics.insert("boundary_points".into(), boundary.point_count() as f64);
    let dual_one: Vec<Point<D>> = c.iter().zip(&volumes).map(|(cj, v)| -cj / *v).collect();
    let mut fields = node_fields(cloud, &neighbours, volumes);
    fields.push(Field::vector("dual_one", &dual_one));
    fields.push(Field::scalar("consistency_error", consistency));
    Ok(Evaluation {
        metrics,
        fields,
        timings,
    })
}
