//! `problem = "cloud"`: the cloud, its stencils and kernel sums, and their statistics.

use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::PointCloud;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{find_neighbours, find_neighbours_variable, Neighbours, SearchMethod};
use nodal_core::operator::PairKernels;
use rayon::prelude::*;

use super::{node_fields, Evaluation};
use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// Stencils, Shepard sums and their statistics for one run.
pub fn evaluate<const D: usize>(
    cloud: &PointCloud<D>,
    kernel: &Kernel<D>,
    search: SearchMethod,
) -> anyhow::Result<Evaluation> {
    let start = Instant::now();
    let neighbours = match supports(cloud, kernel) {
        None => find_neighbours(&cloud.points, kernel.support(), search, true),
        Some(supports) => find_neighbours_variable(&cloud.points, &supports, true),
    }
    .context("neighbour search")?;
    let search_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let shepard = shepard_sums(cloud, &neighbours, kernel)?;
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

/// `H_i = H h_i / h` of a graded cloud (`kernel` has the support `H` of the nominal `h`).
fn supports<const D: usize>(cloud: &PointCloud<D>, kernel: &Kernel<D>) -> Option<Vec<f64>> {
    let spacings = cloud.node_spacing.as_ref()?;
    Some(
        spacings
            .iter()
            .map(|h| kernel.support() * (h / cloud.spacing))
            .collect(),
    )
}

/// Shepard sums `σ_i = Σ_{j ∈ N(i) ∪ {i}} V W_ij` with the lattice volume `V = h^D` (a
/// placeholder until nodal volumes exist): about 1 inside a uniform cloud, about 1/2 on a flat
/// boundary. On a graded cloud `σ_i = Σ_{j ∈ N(i) ∪ {i}} h_j^D W(r_ij, H_ij)`. One gather per
/// node, so serial and parallel results are identical.
pub fn shepard_sums<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    kernel: &Kernel<D>,
) -> anyhow::Result<Vec<f64>> {
    if let Some(supports) = supports(cloud, kernel) {
        let pairs = PairKernels::variable(&cloud.points, neighbours, kernel, &supports)
            .context("pair kernels")?;
        let volume = |i: usize| cloud.spacing_of(i).powi(D as i32);
        return Ok((0..cloud.len())
            .into_par_iter()
            .map(|i| {
                let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
                let sum: f64 = neighbours
                    .neighbours(i)
                    .iter()
                    .zip(&pairs.value[range])
                    .map(|(&j, w)| volume(j as usize) * w)
                    .sum();
                volume(i) * pairs.self_value[i] + sum
            })
            .collect());
    }
    let volume = cloud.spacing.powi(D as i32);
    let w0 = kernel.value(0.0);
    Ok((0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let xi = cloud.points[i];
            let sum: f64 = neighbours
                .neighbours(i)
                .iter()
                .map(|&j| kernel.value((cloud.points[j as usize] - xi).norm()))
                .sum();
            volume * (w0 + sum)
        })
        .collect())
}

/// Smallest pair distance over `h` (∞ when no node has a neighbour).
pub fn min_spacing_ratio<const D: usize>(cloud: &PointCloud<D>, neighbours: &Neighbours) -> f64 {
    let min2 = (0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let xi = cloud.points[i];
            neighbours
                .neighbours(i)
                .iter()
                .map(|&j| (cloud.points[j as usize] - xi).norm_squared())
                .fold(f64::INFINITY, f64::min)
        })
        .reduce(|| f64::INFINITY, f64::min);
    min2.sqrt() / cloud.spacing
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
    let mut fields = node_fields(cloud, neighbours, volumes);
    fields.push(Field::scalar("shepard_sum", shepard));
    fields
}
