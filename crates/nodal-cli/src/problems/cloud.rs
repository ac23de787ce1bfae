//! `problem = "cloud"`: the cloud, its stencils and kernel sums, and their statistics.

use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::PointCloud;
use nodal_core::kernel::{lattice_shepard_sums, Kernel};
use nodal_core::neighbours::{cloud_stencils, min_spacing_ratio, Neighbours, SearchMethod};

use super::{neighbour_counts, node_fields, Evaluation};
use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// Stencils, Shepard sums and their statistics for one run.
pub fn evaluate<const D: usize>(
    cloud: &PointCloud<D>,
    kernel: &Kernel<D>,
    search: SearchMethod,
) -> anyhow::Result<Evaluation> {
    let start = Instant::now();
    let neighbours = cloud_stencils(cloud, kernel.support(), search).context("neighbour search")?;
    let search_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let shepard = lattice_shepard_sums(cloud, &neighbours, kernel).context("pair kernels")?;
    let metrics = metrics(cloud, &neighbours, &shepard);
    let fields = fields(cloud, &neighbours, shepard);
    Ok(Evaluation {
        metrics,
        fields,
        timings: vec![
            ("neighbours".into(), search_seconds),
            ("kernel_sums".into(), start.elapsed().as_secs_f64()),
        ],
        pairs: neighbours.pair_count(),
    })
}

/// The figures of a cloud run.
pub fn metrics<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    shepard: &[f64],
) -> Metrics {
    let n = cloud.len() as f64;
    let counts = neighbours.counts();
    let mut m = Metrics::new();
    m.insert("nodes".into(), n);
    m.insert("boundary_nodes".into(), cloud.boundary_count() as f64);
    m.insert("pairs".into(), neighbours.pair_count() as f64);
    m.insert("neighbours_mean".into(), neighbours.pair_count() as f64 / n);
    m.insert(
        "neighbours_min".into(),
        counts.iter().copied().min().unwrap_or(0) as f64,
    );
    m.insert(
        "neighbours_max".into(),
        counts.iter().copied().max().unwrap_or(0) as f64,
    );
    let ratio = min_spacing_ratio(cloud, neighbours);
    if ratio.is_finite() {
        m.insert("min_spacing_ratio".into(), ratio);
    }
    m.insert(
        "shepard_sum_min".into(),
        shepard.iter().copied().fold(f64::INFINITY, f64::min),
    );
    m.insert(
        "shepard_sum_max".into(),
        shepard.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    m.insert("shepard_sum_mean".into(), shepard.iter().sum::<f64>() / n);
    let volume_sum = match &cloud.node_spacing {
        None => n * cloud.spacing.powi(D as i32),
        Some(spacings) => spacings.iter().map(|h| h.powi(D as i32)).sum(),
    };
    m.insert("volume_sum".into(), volume_sum);
    m
}

/// Point-data arrays of a cloud frame.
pub fn fields<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    shepard: Vec<f64>,
) -> Vec<Field> {
    let volumes = (0..cloud.len())
        .map(|i| cloud.spacing_of(i).powi(D as i32))
        .collect();
    let mut fields = node_fields(cloud, neighbour_counts(neighbours), volumes);
    fields.push(Field::scalar("shepard_sum", shepard));
    fields
}
