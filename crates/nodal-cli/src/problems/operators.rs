//! `problem = "operators"`: nodal volumes, a gradient, its compatibility defect `‖∇*1‖`, and
//! the compatibility correction (`METHOD.md` §1–3).
//!
//! Boundary terms are carried by nodes: `Γ_j = ∫_{∂Ω ∩ cell_j} n dS` from the Voronoi cells
//! clipped by Ω (on fitted clouds these are the boundary nodes; on embedded clouds the inside
//! nodes whose cell reaches ∂Ω), then changed by the least amount that makes the geometric
//! precondition `Σ_j Γ_j = 0`, `Σ_j Γ_j ⊗ x_j = (Σ_i V_i) I` exact, without which no consistent
//! gradient can be compatible.

use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::{NodeKind, PointCloud};
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{find_neighbours, Neighbours, SearchMethod};
use nodal_core::operator::{
    build_gradient, compatibility, compatibility_vectors, correct_exact, reverse_pairs, Gradient,
    PairKernels,
};
use nodal_core::volume::{
    node_boundary_terms, shepard_volumes, Dim, VolumeError, VoronoiCells, VoronoiCellsIn,
};
use nodal_core::Point;

use super::Evaluation;
use crate::case::schema::{CorrectionName, VolumesName};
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
    let boundary =
        node_boundary_terms(points, &cells.boundary, volume_sum).context("boundary terms")?;
    lap(&mut timings, "volumes");
    let gradient = build_gradient(settings.gradient, points, &neighbours, &kernels, &volumes)
        .context("gradient (a larger operators.support may help)")?;
    let reverse = reverse_pairs(&neighbours);
    let c = compatibility_vectors(&gradient, &neighbours, &reverse, &volumes, &boundary.terms);
    let initial = compatibility(&c, &volumes);
    lap(&mut timings, "gradient");
    let mut metrics = Metrics::new();
    let (gradient, c) = match settings.correction {
        CorrectionName::None => (gradient, c),
        CorrectionName::Exact | CorrectionName::Approximate => {
            let start = Instant::now();
            let corrected =
                correct_exact(points, &neighbours, &kernels.value, &volumes, &gradient, &c)
                    .context("exact correction")?;
            metrics.insert("correction_seconds".into(), start.elapsed().as_secs_f64());
            metrics.insert(
                "correction_matrix_nonzeros".into(),
                corrected.matrix_nonzeros as f64,
            );
            let c = compatibility_vectors(
                &corrected.gradient,
                &neighbours,
                &reverse,
                &volumes,
                &boundary.terms,
            );
            (corrected.gradient, c)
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
    metrics.insert(
        "precondition_gap_initial".into(),
        boundary.gap_before.first_order,
    );
    metrics.insert(
        "precondition_gap".into(),
        boundary
            .gap_after
            .first_order
            .max(boundary.gap_after.zero_order),
    );
    let dual_one: Vec<Point<D>> = c.iter().zip(&volumes).map(|(cj, v)| -cj / *v).collect();
    let fields = vec![
        Field::count("node_id", (0..cloud.len() as u32).collect()),
        Field::scalar("volume", volumes),
        Field::vector("dual_one", &dual_one),
        Field::scalar("consistency_error", consistency),
        Field::count(
            "neighbour_count",
            neighbours.counts().into_iter().map(|c| c as u32).collect(),
        ),
        Field::flag(
            "boundary",
            cloud
                .kinds
                .iter()
                .map(|k| u8::from(*k == NodeKind::Boundary))
                .collect(),
        ),
    ];
    Ok(Evaluation {
        metrics,
        fields,
        timings,
    })
}
