//! The first stage of every run: the geometry, the clouds of every run (node counts checked
//! before allocating), the regions' nodes and the kernels.

use std::sync::Arc;
use std::time::Instant;

use nodal_core::cloud::{estimate_node_count, generate, PointCloud};
use nodal_core::geometry::{estimate_measure, Sdf, Shape, Union};
use nodal_core::kernel::Kernel;
use nodal_core::Point;

use super::{lap, memory, Job, Outcome};
use crate::case::settings::cloud_error;
use crate::case::shapes::build_shape;
use crate::case::{CaseFile, CloudSource, Settings};
use crate::error::InputError;
use crate::io::import::read_points;
use crate::io::summary::Metrics;

/// Everything a problem runs on, built and checked before anything is written.
pub struct Prepared<const D: usize> {
    /// The domain and the regions.
    pub geometry: Geometry<D>,
    /// The domain's measure, when it is bounded.
    pub domain_measure: Option<f64>,
    /// One cloud per run.
    pub clouds: Vec<PointCloud<D>>,
    /// Per run, the node flags of each region.
    pub regions: Vec<Vec<(String, Vec<u8>)>>,
    /// Per run, the kernel.
    pub kernels: Vec<Kernel<D>>,
    /// Seconds per stage so far.
    pub timings: Metrics,
}

/// Builds the geometry, the clouds, the regions and the kernels of `job`.
pub fn prepare<const D: usize>(job: &Job<'_>) -> anyhow::Result<Prepared<D>> {
    let (case, settings, progress) = (job.case, job.settings, &job.progress);
    let mut timings = Metrics::new();
    let mut clock = Instant::now();
    progress.stage("geometry");
    let geometry = build_geometry::<D>(case)?;
    if let Some(domain) = &geometry.domain {
        check_cracks(case, &**domain)?;
    }
    let domain_measure = match &geometry.domain {
        Some(d) if d.bounding_box().is_finite() => {
            Some(estimate_measure(&**d, if D == 2 { 512 } else { 96 })?)
        }
        _ => None,
    };
    lap(&mut timings, "geometry", &mut clock);
    progress.stage("cloud");
    let clouds = build_clouds(
        settings,
        &geometry,
        job.options.max_nodes,
        job.options.max_memory,
    )?;
    let regions: Vec<_> = clouds
        .iter()
        .map(|c| select_regions(&geometry, c, case))
        .collect::<Result<_, _>>()?;
    lap(&mut timings, "cloud", &mut clock);
    let kernels: Vec<Kernel<D>> = clouds
        .iter()
        .map(|c| Kernel::new(settings.kernel, settings.support_ratio * c.spacing))
        .collect::<Result<_, _>>()
        .map_err(|e| InputError::key("operators.support", e))?;

    Ok(Prepared {
        geometry,
        domain_measure,
        clouds,
        regions,
        kernels,
        timings,
    })
}

impl<const D: usize> Prepared<D> {
    /// `nodal check`: what each run's cloud holds, and a summary with no metrics.
    pub fn check(self, job: &Job<'_>) -> Outcome {
        let Self {
            clouds,
            regions,
            timings,
            ..
        } = self;
        let progress = &job.progress;
        for (c, r) in clouds.iter().zip(&regions) {
            progress.advance();
            progress.info(&format!(
                "h = {}: {} nodes ({} on the boundary){}",
                c.spacing,
                c.len(),
                c.boundary_count(),
                r.iter()
                    .map(|(n, f)| format!(
                        ", region {n}: {} nodes",
                        f.iter().filter(|x| **x > 0).count()
                    ))
                    .collect::<String>()
            ));
        }
        progress.finish();
        let last = clouds.last().expect("at least one run");
        let summary = job.summary(last.len(), last.spacing, Metrics::new(), None, timings);
        Outcome {
            summary,
            directory: None,
        }
    }
}

/// The validated geometry of a case in dimension `D`.
pub struct Geometry<const D: usize> {
    /// The domain, if the case has one.
    pub domain: Option<Shape<D>>,
    /// The named regions.
    pub regions: Vec<(String, Shape<D>)>,
}

/// The domain (`[domain]`, or the union of the `[[bodies]]` shapes) and the regions (those
/// of `[regions]`, then one per body, of its name).
fn build_geometry<const D: usize>(case: &CaseFile) -> Result<Geometry<D>, InputError> {
    // Each body's shape, built once, is both its region and a part of the union.
    let body_shapes = case
        .bodies
        .iter()
        .enumerate()
        .map(|(k, b)| {
            Ok(Arc::from(build_shape::<D>(
                &b.shape,
                &format!("bodies[{k}].shape"),
            )?))
        })
        .collect::<Result<Vec<Arc<dyn Sdf<D>>>, InputError>>()?;
    let shared = |shape: &Arc<dyn Sdf<D>>| Box::new(Arc::clone(shape)) as Shape<D>;
    let domain = match &case.domain {
        Some(d) => Some(build_shape::<D>(d, "domain")?),
        None if !body_shapes.is_empty() => {
            let parts = body_shapes.iter().map(shared).collect();
            let union = Union::new(parts).map_err(|e| InputError::key("bodies", e))?;
            Some(Box::new(union) as Shape<D>)
        }
        None => None,
    };
    let names = case.bodies.iter().map(|b| b.name.clone());
    let bodies: Vec<_> = names.zip(body_shapes.iter().map(shared)).collect();
    let regions = case
        .regions
        .iter()
        .map(|(name, spec)| {
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(InputError::key(
                    &format!("regions.{name}"),
                    "region names use only letters, digits and '_' (they name output arrays)",
                ));
            }
            Ok((
                name.clone(),
                build_shape::<D>(spec, &format!("regions.{name}"))?,
            ))
        })
        .chain(bodies.into_iter().map(Ok))
        .collect::<Result<_, _>>()?;
    Ok(Geometry { domain, regions })
}

/// Points along a crack at which it must lie in the domain.
const CRACK_SAMPLES: usize = 64;

/// Refuses a crack that leaves the domain: `φ(x) ≤ 1e-9 ℓ` (`ℓ` its length) at
/// [`CRACK_SAMPLES`] + 1 points along it; an edge crack may end on the boundary.
fn check_cracks<const D: usize>(case: &CaseFile, domain: &dyn Sdf<D>) -> Result<(), InputError> {
    for (k, crack) in case.cracks.iter().enumerate() {
        if crack.start.len() != D || crack.end.len() != D {
            continue; // the settings name a crack of the wrong dimension
        }
        let a = Point::<D>::from_column_slice(&crack.start);
        let b = Point::<D>::from_column_slice(&crack.end);
        let tolerance = 1e-9 * (b - a).norm();
        let outside = (0..=CRACK_SAMPLES)
            .map(|s| a + (b - a) * (s as f64 / CRACK_SAMPLES as f64))
            .find(|x| domain.distance(x) > tolerance);
        if let Some(x) = outside {
            return Err(InputError::key(
                &format!("cracks[{k}]"),
                format!(
                    "leaves the domain at {:?}: a crack lies inside [domain] (it may end on its \
                     boundary)",
                    x.as_slice()
                ),
            ));
        }
    }
    Ok(())
}

/// Builds the cloud of every run, checking node counts (per run and in total) and the memory
/// they need ([`memory`]) before allocating.
fn build_clouds<const D: usize>(
    settings: &Settings,
    geometry: &Geometry<D>,
    max_nodes: usize,
    max_memory: Option<u64>,
) -> Result<Vec<PointCloud<D>>, InputError> {
    match &settings.source {
        CloudSource::File(path) => {
            if settings.is_study {
                return Err(InputError::key(
                    "study.spacings",
                    "a study needs a generated cloud; it cannot vary the spacing of cloud.file",
                ));
            }
            let (points, kinds) = read_points::<D>(path, max_nodes)?;
            if points.len() > max_nodes {
                return Err(InputError::file(
                    path,
                    format!(
                        "holds {} points, more than --max-nodes {max_nodes}",
                        points.len()
                    ),
                ));
            }
            if let Some(domain) = &geometry.domain {
                if let Some(i) = points.iter().position(|p| domain.distance(p) > 0.0) {
                    return Err(InputError::file(
                        path,
                        format!(
                            "point {i} at {:?} lies outside the domain",
                            points[i].as_slice()
                        ),
                    ));
                }
            }
            let needed = memory::lower_bound::<D>(settings, &[points.len() as f64]);
            memory::check(needed, max_memory, "cloud.file")?;
            let cloud = PointCloud::from_points(points, kinds, settings.spacings[0])
                .map_err(cloud_error)?;
            Ok(vec![cloud])
        }
        CloudSource::Generate { .. } => {
            let domain = geometry.domain.as_deref().expect("checked by Settings");
            let key = if settings.is_study {
                "study.spacings"
            } else {
                "cloud.spacing"
            };
            let specs: Vec<_> = settings
                .spacings
                .iter()
                .map(|&h| settings.cloud_spec(h).expect("generated source"))
                .collect();
            let mut estimates = Vec::with_capacity(specs.len());
            for spec in &specs {
                let estimate = estimate_node_count(domain, spec).map_err(cloud_error)?;
                if estimate > max_nodes as f64 {
                    let (key, graded) = match spec.grading {
                        Some(_) => ("cloud.grading", " with this grading"),
                        None => (key, ""),
                    };
                    return Err(InputError::key(
                        key,
                        format!(
                            "spacing {}{graded} gives about {estimate:.3e} nodes, more than --max-nodes {max_nodes}",
                            spec.spacing
                        ),
                    ));
                }
                estimates.push(estimate);
            }
            // Every run's cloud is built before the first run: the guard is on their total.
            let total: f64 = estimates.iter().sum();
            if total > max_nodes as f64 {
                return Err(InputError::key(
                    key,
                    format!(
                        "the runs give about {total:.3e} nodes together (every cloud is built \
                         before the first run), more than --max-nodes {max_nodes}"
                    ),
                ));
            }
            memory::check(
                memory::lower_bound::<D>(settings, &estimates),
                max_memory,
                key,
            )?;
            specs
                .iter()
                .map(|spec| generate(domain, spec).map_err(cloud_error))
                .collect()
        }
    }
}

/// Flags of the nodes each region selects (`φ_region(x) ≤ 1e-9 h`); a region that selects no
/// node is an error, unless it is read on the boundary (by boundary conditions or the stress
/// concentration): an embedded cloud has no node there, and such regions hold boundary samples
/// instead, which the problem checks. The regions of the bodies are then made disjoint
/// ([`claim_bodies`]).
pub fn select_regions<const D: usize>(
    geometry: &Geometry<D>,
    cloud: &PointCloud<D>,
    case: &CaseFile,
) -> Result<Vec<(String, Vec<u8>)>, InputError> {
    let mut regions = flag_regions(geometry, cloud, case)?;
    let first_body = regions.len() - case.bodies.len();
    claim_bodies(
        &geometry.regions[first_body..],
        &mut regions[first_body..],
        cloud,
    )?;
    Ok(regions)
}

/// Gives each particle that several bodies hold to the first of them: a particle on the face
/// two bodies share (a fitted cloud puts nodes there) belongs to one. A particle deeper than
/// `h/2` inside two bodies is refused: the bodies overlap; so is a body left with no particle.
fn claim_bodies<const D: usize>(
    shapes: &[(String, Shape<D>)],
    flags: &mut [(String, Vec<u8>)],
    cloud: &PointCloud<D>,
) -> Result<(), InputError> {
    let depth = 0.5 * cloud.spacing;
    for (i, x) in cloud.points.iter().enumerate() {
        let Some(first) = (0..flags.len()).find(|&b| flags[b].1[i] != 0) else {
            continue;
        };
        for b in first + 1..flags.len() {
            if flags[b].1[i] != 0 {
                if shapes[first].1.distance(x) < -depth && shapes[b].1.distance(x) < -depth {
                    return Err(InputError::key(
                        &format!("bodies[{b}].shape"),
                        format!(
                            "overlaps body {:?} (bodies[{first}]): the particle at {:?} lies \
                             inside both; bodies must not overlap (bodies that touch are \
                             bonded, bodies a gap apart meet by dynamics.contact)",
                            shapes[first].0,
                            x.as_slice()
                        ),
                    ));
                }
                flags[b].1[i] = 0;
            }
        }
    }
    if let Some(b) = flags.iter().position(|(_, f)| f.iter().all(|&f| f == 0)) {
        return Err(InputError::key(
            &format!("bodies[{b}].shape"),
            format!(
                "holds no particle at spacing {} (a body thinner than the spacing, or covered by \
                 the bodies listed before it)",
                cloud.spacing
            ),
        ));
    }
    Ok(())
}

/// The flags of every region, before the bodies are made disjoint (an empty body is refused
/// after that, by [`claim_bodies`]).
fn flag_regions<const D: usize>(
    geometry: &Geometry<D>,
    cloud: &PointCloud<D>,
    case: &CaseFile,
) -> Result<Vec<(String, Vec<u8>)>, InputError> {
    let tolerance = 1e-9 * cloud.spacing;
    let named_regions = geometry.regions.len() - case.bodies.len();
    geometry
        .regions
        .iter()
        .enumerate()
        .map(|(k, (name, shape))| {
            let flags: Vec<u8> = cloud
                .points
                .iter()
                .map(|p| u8::from(shape.distance(p) <= tolerance))
                .collect();
            let on_boundary = case.boundary_conditions.iter().any(|c| &c.region == name)
                || case
                    .elasticity
                    .as_ref()
                    .and_then(|e| e.concentration_region.as_ref())
                    == Some(name);
            if k < named_regions && !on_boundary && flags.iter().all(|f| *f == 0) {
                return Err(InputError::key(
                    &format!("regions.{name}"),
                    format!("selects no node (spacing {})", cloud.spacing),
                ));
            }
            Ok((name.clone(), flags))
        })
        .collect()
}
