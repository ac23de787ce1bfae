//! The driver: case file → geometry → cloud → neighbours → kernel sums → output.
//!
//! Everything the user supplied is checked, and every run's cloud is built, before the first
//! file is written, so bad input never leaves a partial output.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::{estimate_node_count, generate, PointCloud};
use nodal_core::geometry::{estimate_measure, Shape};
use nodal_core::kernel::Kernel;
use nodal_core::volume::{Dim, VoronoiCellsIn};

use crate::case::schema::Problem;
use crate::case::settings::cloud_error;
use crate::case::shapes::build_shape;
use crate::case::{load_case, CaseFile, CloudSource, Override, Settings};
use crate::error::InputError;
use crate::io::import::read_points;
use crate::io::plot::write_convergence_png;
use crate::io::resolved::write_resolved_case;
use crate::io::series::Series;
use crate::io::summary::{Metrics, Study, Summary};
use crate::io::vtk::{coordinates, write_frame, Field};
use crate::problems::{adaptation, cloud, diffusion, dynamics, elasticity, operators};
use crate::progress::{Progress, Verbosity};

/// Default of `--max-nodes`.
pub const DEFAULT_MAX_NODES: usize = 20_000_000;

/// What to run and how.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The case file.
    pub case: PathBuf,
    /// `--set` overrides, in order.
    pub overrides: Vec<Override>,
    /// `--out`: replaces `output.directory`.
    pub out: Option<PathBuf>,
    /// `--max-nodes`: refuse runs whose estimated node count exceeds it.
    pub max_nodes: usize,
    /// `false` for `nodal check`: validate, build the clouds, write nothing.
    pub write: bool,
    /// `--restart DIR`: continue the dynamics run saved in `DIR` (the case is
    /// `DIR/case.resolved.toml`, the output goes on in `DIR`).
    pub restart: Option<PathBuf>,
    /// How much to say.
    pub verbosity: Verbosity,
}

/// What a run produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The summary (also written to `summary.json` by `run`).
    pub summary: Summary,
    /// The output directory (`None` for `check`).
    pub directory: Option<PathBuf>,
}

/// The validated geometry of a case in dimension `D`.
struct Geometry<const D: usize> {
    domain: Option<Shape<D>>,
    regions: Vec<(String, Shape<D>)>,
}

/// Runs (or checks) a case.
pub fn execute(options: &RunOptions) -> anyhow::Result<Outcome> {
    let case = load_case(&options.case, &options.overrides)?;
    let mut settings = Settings::from_case(&case, &options.case)?;
    if let Some(out) = &options.out {
        settings.output = out.clone();
    }
    if let Some(directory) = &options.restart {
        if settings.problem != Problem::Dynamics {
            return Err(InputError::file(
                &options.case,
                "--restart continues a \"dynamics\" run; this case is not one",
            )
            .into());
        }
        settings.output = directory.clone();
    }
    match settings.dimension {
        2 => execute_in::<2>(&case, &settings, options),
        _ => execute_in::<3>(&case, &settings, options),
    }
}

fn build_geometry<const D: usize>(case: &CaseFile) -> Result<Geometry<D>, InputError> {
    let domain = case
        .domain
        .as_ref()
        .map(|d| build_shape::<D>(d, "domain"))
        .transpose()?;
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
        .collect::<Result<_, _>>()?;
    Ok(Geometry { domain, regions })
}

/// Builds the cloud of every run, checking node counts before allocating.
fn build_clouds<const D: usize>(
    settings: &Settings,
    geometry: &Geometry<D>,
    max_nodes: usize,
) -> Result<Vec<PointCloud<D>>, InputError> {
    match &settings.source {
        CloudSource::File(path) => {
            if settings.is_study {
                return Err(InputError::key(
                    "study.spacings",
                    "a study needs a generated cloud; it cannot vary the spacing of cloud.file",
                ));
            }
            let (points, kinds) = read_points::<D>(path)?;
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
                            "point {i} at {:?} lies outside [domain]",
                            points[i].as_slice()
                        ),
                    ));
                }
            }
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
            }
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
/// instead, which the problem checks.
fn select_regions<const D: usize>(
    geometry: &Geometry<D>,
    cloud: &PointCloud<D>,
    case: &CaseFile,
) -> Result<Vec<(String, Vec<u8>)>, InputError> {
    let tolerance = 1e-9 * cloud.spacing;
    geometry
        .regions
        .iter()
        .map(|(name, shape)| {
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
            if !on_boundary && flags.iter().all(|f| *f == 0) {
                return Err(InputError::key(
                    &format!("regions.{name}"),
                    format!("selects no node (spacing {})", cloud.spacing),
                ));
            }
            Ok((name.clone(), flags))
        })
        .collect()
}

fn execute_in<const D: usize>(
    case: &CaseFile,
    settings: &Settings,
    options: &RunOptions,
) -> anyhow::Result<Outcome>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let total_start = Instant::now();
    let runs = settings.spacings.len();
    let progress = Progress::new(
        if options.write {
            4 * runs as u64
        } else {
            runs as u64
        },
        options.verbosity,
    );
    for w in &settings.warnings {
        progress.warn(w);
    }
    let mut timings = Metrics::new();
    let mut clock = Instant::now();
    progress.stage("geometry");
    let geometry = build_geometry::<D>(case)?;
    let domain_measure = match &geometry.domain {
        Some(d) if d.bounding_box().is_finite() => {
            Some(estimate_measure(&**d, if D == 2 { 512 } else { 96 })?)
        }
        _ => None,
    };
    lap(&mut timings, "geometry", &mut clock);
    progress.stage("cloud");
    let clouds = build_clouds(settings, &geometry, options.max_nodes)?;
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

    if !options.write {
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
        let summary = summary(
            case,
            settings,
            last.len(),
            last.spacing,
            Metrics::new(),
            None,
            timings,
        );
        return Ok(Outcome {
            summary,
            directory: None,
        });
    }

    // The output directory is created with the first run's output, so a case that fails in its
    // first evaluation (an ill-posed problem, say) leaves nothing behind.
    let directory = settings.output.clone();
    if settings.problem == Problem::Dynamics {
        let domain = geometry.domain.as_deref().expect("checked by Settings");
        let cloud = &clouds[0];
        progress.finish();
        let progress = Progress::new(dynamics::PROGRESS_TICKS, options.verbosity);
        let spec = settings.cloud_spec(cloud.spacing);
        let input = dynamics::Input {
            cloud,
            spec: spec.as_ref(),
            kernel: &kernels[0],
            domain,
            flags: &regions[0],
            case,
            restart: options.restart.is_some(),
        };
        let evaluation = dynamics::run(&input, settings, &directory, &progress)?;
        progress.finish();
        for (stage, seconds) in &evaluation.timings {
            *timings.entry(stage.clone()).or_insert(0.0) += seconds;
        }
        let mut metrics = evaluation.metrics;
        metrics.insert("spacing".into(), cloud.spacing);
        write_resolved_case(case, &directory)?;
        timings.insert("total".into(), total_start.elapsed().as_secs_f64());
        let summary = summary(
            case,
            settings,
            cloud.len(),
            cloud.spacing,
            metrics,
            None,
            timings,
        );
        summary.write(&directory.join("summary.json"))?;
        progress.info(&format!(
            "wrote {} (open {} in ParaView)",
            directory.display(),
            directory.join(format!("{}.pvd", settings.name)).display()
        ));
        return Ok(Outcome {
            summary,
            directory: Some(directory),
        });
    }
    let mut top_series = Series::new(&directory, &settings.name);
    let mut run_metrics = Vec::with_capacity(runs);
    for (k, ((cloud, regions), kernel)) in clouds.iter().zip(&regions).zip(&kernels).enumerate() {
        let run_start = Instant::now();
        let adapted = match &settings.adapt {
            Some(_) => {
                let domain = geometry.domain.as_deref().expect("checked by Settings");
                let spec = settings.cloud_spec(cloud.spacing);
                let label = format!("run {}/{runs}", k + 1);
                let a = adaptation::adapt_cloud(
                    cloud,
                    spec.as_ref(),
                    kernel,
                    domain,
                    settings,
                    &progress,
                    &label,
                )?;
                *timings.entry("adapt".into()).or_insert(0.0) += a.metrics["adapt_seconds"];
                Some(a)
            }
            None => None,
        };
        // The problem runs on the adapted cloud, its regions selected anew.
        let adapted_regions;
        let (cloud, regions) = match &adapted {
            Some(a) => {
                adapted_regions = select_regions(&geometry, &a.cloud, case)?;
                (&a.cloud, &adapted_regions)
            }
            None => (cloud, regions),
        };
        progress.stage(&format!(
            "run {}/{runs}: {}",
            k + 1,
            settings.problem.name()
        ));
        let evaluation = match settings.problem {
            Problem::Cloud => cloud::evaluate(cloud, kernel, settings.search)?,
            Problem::Operators => {
                let domain = geometry.domain.as_deref().expect("checked by Settings");
                let spec = settings.cloud_spec(cloud.spacing);
                operators::evaluate(
                    cloud,
                    spec.as_ref(),
                    kernel,
                    domain,
                    &settings.operators,
                    settings.search,
                )?
            }
            Problem::Diffusion => {
                let domain = geometry.domain.as_deref().expect("checked by Settings");
                let spec = settings.cloud_spec(cloud.spacing);
                diffusion::evaluate(
                    cloud,
                    spec.as_ref(),
                    kernel,
                    domain,
                    &geometry.regions,
                    settings,
                )?
            }
            Problem::Elasticity => {
                let domain = geometry.domain.as_deref().expect("checked by Settings");
                let spec = settings.cloud_spec(cloud.spacing);
                elasticity::evaluate(
                    cloud,
                    spec.as_ref(),
                    kernel,
                    domain,
                    &geometry.regions,
                    regions,
                    settings,
                )?
            }
            other => unreachable!("problem {other:?} is rejected by Settings"),
        };
        for (stage, seconds) in &evaluation.timings {
            *timings.entry(stage.clone()).or_insert(0.0) += seconds;
        }
        let mut metrics = evaluation.metrics;
        let mut fields = evaluation.fields;
        if let Some(a) = &adapted {
            a.report_into(&mut metrics);
        }
        metrics.insert("spacing".into(), cloud.spacing);
        if let Some(spacings) = &cloud.node_spacing {
            let finest = spacings.iter().copied().fold(f64::INFINITY, f64::min);
            metrics.insert("spacing_min".into(), finest);
        }
        if let Some(m) = domain_measure {
            metrics.insert("domain_measure".into(), m);
        }
        for (name, flags) in regions {
            metrics.insert(
                format!("region_{name}_nodes"),
                flags.iter().filter(|f| **f > 0).count() as f64,
            );
            fields.push(Field::flag(&format!("region_{name}"), flags.clone()));
        }
        progress.advance();
        progress.advance();
        clock = Instant::now();
        progress.stage(&format!("run {}/{runs}: output", k + 1));
        let run_dir = if settings.is_study {
            directory.join(format!("run_{k}"))
        } else {
            directory.clone()
        };
        std::fs::create_dir_all(&run_dir)
            .with_context(|| format!("cannot create {}", run_dir.display()))?;
        if let Some(a) = &adapted {
            a.write(&run_dir)?;
        }
        let frame = format!("{}_0000.vtp", settings.name);
        write_frame(
            &run_dir.join(&frame),
            &settings.name,
            coordinates(&cloud.points),
            fields,
        )?;
        if settings.is_study {
            let mut series = Series::new(&run_dir, &settings.name);
            series
                .push(0.0, &frame)
                .with_context(|| format!("cannot write {}", series.path().display()))?;
            let s = summary(
                case,
                settings,
                cloud.len(),
                cloud.spacing,
                metrics.clone(),
                None,
                Metrics::new(),
            );
            s.write(&run_dir.join("summary.json"))?;
            top_series.push(k as f64, &format!("run_{k}/{frame}"))
        } else {
            top_series.push(0.0, &frame)
        }
        .with_context(|| format!("cannot write {}", top_series.path().display()))?;
        progress.advance();
        lap(&mut timings, "output", &mut clock);
        progress.advance();
        progress.info(&format!(
            "run {}/{runs}: h = {}: {} nodes, {:.1} neighbours per node ({:.2} s)",
            k + 1,
            cloud.spacing,
            cloud.len(),
            metrics["neighbours_mean"],
            run_start.elapsed().as_secs_f64()
        ));
        run_metrics.push(metrics);
    }
    let study = settings
        .is_study
        .then(|| Study::from_runs(&settings.spacings, &run_metrics));
    if let Some(plot) = study.as_ref().and_then(Study::convergence_plot) {
        write_convergence_png(
            &directory.join("convergence.png"),
            &settings.name,
            plot.y_label,
            &plot.series,
        )?;
    }
    let last = clouds.last().expect("at least one run");
    write_resolved_case(case, &directory)?;
    timings.insert("total".into(), total_start.elapsed().as_secs_f64());
    let summary = summary(
        case,
        settings,
        last.len(),
        last.spacing,
        run_metrics.pop().unwrap_or_default(),
        study,
        timings,
    );
    summary.write(&directory.join("summary.json"))?;
    progress.finish();
    progress.info(&format!(
        "wrote {} (open {} in ParaView)",
        directory.display(),
        top_series.path().display()
    ));
    Ok(Outcome {
        summary,
        directory: Some(directory),
    })
}

/// Adds the time since `clock` to `timings[stage]` and restarts the clock.
fn lap(timings: &mut Metrics, stage: &str, clock: &mut Instant) {
    *timings.entry(stage.to_string()).or_insert(0.0) += clock.elapsed().as_secs_f64();
    *clock = Instant::now();
}

fn summary(
    case: &CaseFile,
    settings: &Settings,
    nodes: usize,
    spacing: f64,
    metrics: Metrics,
    study: Option<Study>,
    timings: Metrics,
) -> Summary {
    Summary {
        program: "nodal",
        version: env!("CARGO_PKG_VERSION"),
        case: settings.name.clone(),
        description: case.case.description.clone(),
        problem: settings.problem.name().to_string(),
        dimension: settings.dimension,
        nodes,
        spacing,
        threads: rayon::current_num_threads(),
        metrics,
        study,
        timings,
    }
}

/// Path helper for tests and tools: the `summary.json` of an output directory.
pub fn summary_path(directory: &Path) -> PathBuf {
    directory.join("summary.json")
}
