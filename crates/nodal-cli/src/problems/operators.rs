//! `problem = "operators"`: nodal volumes, a gradient, its compatibility defect `‖∇*1‖`, and
//! the compatibility correction (`docs/theory.md` §1–3), built by [`discretise`] and measured.

use nodal_core::cloud::{CloudSpec, PointCloud};
use nodal_core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, Discretisation, DiscretisationSpec, VolumeChoice,
};
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{Neighbours, SearchMethod};
use nodal_core::operator::{compatibility_over, Gradient};
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;

use super::{neighbour_counts, node_fields, Evaluation};
use crate::case::schema::{CorrectionName, EmbeddedBoundaryName, VolumesName};
use crate::case::settings::OperatorSettings;
use crate::io::summary::Metrics;
use crate::io::vtk::Field;

impl OperatorSettings {
    /// The discretisation these settings ask for.
    pub fn spec(&self, search: SearchMethod) -> DiscretisationSpec {
        DiscretisationSpec {
            gradient: self.gradient,
            volumes: match self.volumes {
                VolumesName::Shepard => VolumeChoice::Shepard,
                VolumesName::Voronoi => VolumeChoice::Voronoi,
                VolumesName::Integrated => VolumeChoice::Integrated(self.integration),
            },
            correction: match self.correction {
                CorrectionName::None => CorrectionChoice::None,
                CorrectionName::Exact => CorrectionChoice::Exact,
                CorrectionName::Approximate => CorrectionChoice::Approximate {
                    tolerance: self.tolerance,
                },
            },
            boundary: match self.embedded_boundary {
                EmbeddedBoundaryName::Points => BoundaryChoice::Points,
                EmbeddedBoundaryName::Nodes => BoundaryChoice::Nodes,
            },
            voronoi_samples: self.voronoi_samples,
            search,
            cracks: self.cracks.clone(),
            factor_memory: None,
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

/// The figures every problem built on a [`Discretisation`] reports: sizes, compatibility
/// before and after the correction, consistency, volumes, the precondition gap.
pub fn discretisation_metrics<const D: usize>(
    cloud: &PointCloud<D>,
    discretisation: &Discretisation<D>,
) -> Metrics {
    let d = discretisation;
    let mut metrics = Metrics::new();
    let seconds = d.correction.as_ref().map_or(0.0, |r| r.seconds);
    metrics.insert("correction_seconds".into(), seconds);
    if let Some(report) = &d.correction {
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
    }
    let consistency = d.gradient.consistency_errors(&d.neighbours, &cloud.points);
    metrics.insert("nodes".into(), cloud.len() as f64);
    metrics.insert("boundary_nodes".into(), cloud.boundary_count() as f64);
    metrics.insert("pairs".into(), d.neighbours.pair_count() as f64);
    metrics.insert(
        "neighbours_mean".into(),
        d.neighbours.pair_count() as f64 / cloud.len() as f64,
    );
    metrics.insert("compat_error_l2".into(), d.compatibility.l2);
    metrics.insert("compat_error_max".into(), d.compatibility.max);
    metrics.insert("compat_error_l2_initial".into(), d.initial_compatibility.l2);
    metrics.insert(
        "compat_error_max_initial".into(),
        d.initial_compatibility.max,
    );
    metrics.insert(
        "consistency_error_max".into(),
        consistency.iter().copied().fold(0.0, f64::max),
    );
    metrics.insert(
        "zero_order_error_max".into(),
        zero_order_error_max(&d.gradient, &d.neighbours),
    );
    metrics.insert("volume_sum".into(), d.volumes.iter().sum());
    metrics.insert(
        "boundary_measure".into(),
        d.cells.boundary_measure.iter().sum(),
    );
    let (gap_before, gap_after) = d.boundary.gaps();
    metrics.insert("precondition_gap_initial".into(), gap_before);
    metrics.insert("precondition_gap".into(), gap_after);
    metrics.insert("boundary_points".into(), d.boundary.point_count() as f64);
    metrics
}

/// `‖∇*1‖` over the interior nodes, farther than `2H` from `∂Ω` (`H` the support radius):
/// the dual at such a node sums rows whose stencils do not reach the boundary, so this is the
/// defect of the jittered arrangement alone. Near the boundary the defect of SPH and RSPH0
/// (whose rows are not linearly consistent there) is `O(1/h)` over a layer of width `~H`,
/// which contributes only `h^{-1/2}` to the L2 norm; the interior part is the one that grows
/// like `h⁻¹`. Metrics (of the final operator, as `compat_error_l2`):
/// `compat_error_rms_interior = sqrt(Σ_j V_j |∇*1_j|² / Σ_j V_j)` over the interior nodes (a
/// mean, because the interior grows as `h` falls), `compat_error_max_interior`, and
/// `interior_nodes` (all three zero when `2H` exceeds the inradius: not a perfect operator,
/// no interior; a study then reports no rate for them).
fn interior_metrics<const D: usize>(
    metrics: &mut Metrics,
    cloud: &PointCloud<D>,
    d: &Discretisation<D>,
    domain: &dyn Sdf<D>,
    support: f64,
) {
    let interior: Vec<bool> = cloud
        .points
        .iter()
        .map(|x| domain.distance(x) < -2.0 * support)
        .collect();
    let measure = compatibility_over(&d.compatibility_vectors, &d.volumes, &interior);
    let measure_of_interior: f64 = d
        .volumes
        .iter()
        .zip(&interior)
        .filter_map(|(v, k)| k.then_some(v))
        .sum();
    let rms = if measure_of_interior > 0.0 {
        measure.l2 / measure_of_interior.sqrt()
    } else {
        0.0
    };
    metrics.insert("compat_error_rms_interior".into(), rms);
    metrics.insert("compat_error_max_interior".into(), measure.max);
    metrics.insert(
        "interior_nodes".into(),
        interior.iter().filter(|k| **k).count() as f64,
    );
}

/// The per-node arrays of a [`Discretisation`]: the common ones, `dual_one`, `consistency_error`.
pub fn discretisation_fields<const D: usize>(
    cloud: &PointCloud<D>,
    discretisation: &Discretisation<D>,
) -> Vec<Field> {
    let d = discretisation;
    let mut fields = node_fields(cloud, neighbour_counts(&d.neighbours), d.volumes.clone());
    fields.push(Field::vector("dual_one", &d.dual_one()));
    fields.push(Field::scalar(
        "consistency_error",
        d.gradient.consistency_errors(&d.neighbours, &cloud.points),
    ));
    fields
}

/// Builds the operators of one run and measures them.
pub fn evaluate<const D: usize>(
    cloud: &PointCloud<D>,
    spec: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    operators: &DiscretisationSpec,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let d = discretise(cloud, spec, kernel, domain, operators)
        .map_err(|e| super::discretise_error(e, cloud, spec.is_some()))?;
    let mut metrics = discretisation_metrics(cloud, &d);
    interior_metrics(&mut metrics, cloud, &d, domain, kernel.support());
    Ok(Evaluation {
        metrics,
        fields: discretisation_fields(cloud, &d),
        timings: d
            .timings
            .iter()
            .map(|(stage, s)| (stage.to_string(), *s))
            .collect(),
        pairs: d.neighbours.pair_count(),
    })
}
