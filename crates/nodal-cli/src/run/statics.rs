//! A series of static runs (one, or one per spacing of a study): per run the optional cloud
//! adaptation, the problem's evaluation, a frame and, for a study, a summary of its own; then
//! the study, its convergence plot and the summary.

use std::time::Instant;

use anyhow::Context;
use nodal_core::volume::{Dim, VoronoiCellsIn};

use nodal_core::cloud::PointCloud;
use nodal_core::kernel::Kernel;

use super::prepare::{select_regions, Geometry, Prepared};
use super::{lap, Job, Outcome};
use crate::case::ProblemSettings;
use crate::error::exit_status;
use crate::io::plot::write_convergence_png;
use crate::io::resolved::write_resolved_case;
use crate::io::series::Series;
use crate::io::summary::{first_non_finite_metric, Metrics, Study};
use crate::io::vtk::{coordinates, first_non_finite_field, write_frame, Field};
use crate::problems::adaptation::AdaptedCloud;
use crate::problems::statics::StaticRun;
use crate::problems::{adaptation, cloud, diffusion, elasticity, operators, Evaluation, RunCloud};

/// One run computed, not yet written.
struct Computed<const D: usize> {
    adapted: Option<AdaptedCloud<D>>,
    metrics: Metrics,
    fields: Vec<Field>,
    pairs: usize,
    seconds: f64,
}

/// Runs every run of `job`, then writes their output. Every run is computed before the first
/// file is written, so a run that finds bad input (exit 2) leaves nothing behind; a run that
/// fails otherwise (exit 1) leaves the output of the runs before it.
pub fn run<const D: usize>(job: &Job<'_>, prepared: &Prepared<D>) -> anyhow::Result<Outcome>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (case, settings, progress) = (job.case, job.settings, &job.progress);
    let mut timings = prepared.timings.clone();
    let directory = settings.output.clone();
    let mut computed = Vec::with_capacity(settings.spacings.len());
    let mut failure = None;
    for k in 0..settings.spacings.len() {
        match compute(job, prepared, k, &mut timings) {
            Ok(c) => computed.push(c),
            Err(e) if exit_status(&e) == 2 => return Err(e),
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    let mut top_series = Series::new(&directory, &settings.name);
    let mut run_metrics = Vec::with_capacity(computed.len());
    for (k, c) in computed.into_iter().enumerate() {
        let mut clock = Instant::now();
        let label = format!("run {}/{}", k + 1, settings.spacings.len());
        progress.stage(&format!("{label}: output"));
        let cloud = c.adapted.as_ref().map_or(&prepared.clouds[k], |a| &a.cloud);
        write_run(
            job,
            k,
            cloud,
            c.adapted.as_ref(),
            &c.metrics,
            c.fields,
            &mut top_series,
        )?;
        progress.advance();
        lap(&mut timings, "output", &mut clock);
        progress.advance();
        progress.info(&run_line(&label, cloud, c.pairs, c.seconds));
        run_metrics.push(c.metrics);
    }
    if let Some(e) = failure {
        return Err(e);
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
    let last = prepared.clouds.last().expect("at least one run");
    write_resolved_case(case, &directory)?;
    timings.insert("total".into(), job.start.elapsed().as_secs_f64());
    let summary = job.summary(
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

/// `nodal check`: every run's operators built and its problem checked, as `run` does before it
/// solves (on the clouds before any `[adapt]`), nothing solved or written.
pub fn check<const D: usize>(job: &Job<'_>, prepared: &Prepared<D>) -> anyhow::Result<()>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let Prepared {
        geometry,
        clouds,
        regions,
        kernels,
        ..
    } = prepared;
    for (k, ((cloud, regions), kernel)) in clouds.iter().zip(regions).zip(kernels).enumerate() {
        let label = format!("run {}/{}", k + 1, clouds.len());
        job.progress.stage(&format!("{label}: check"));
        evaluate(job, geometry, cloud, regions, kernel, true)?;
    }
    Ok(())
}

/// Run `k` of `job`: the optional adaptation, then the problem on the (adapted) cloud, its
/// result checked finite.
fn compute<const D: usize>(
    job: &Job<'_>,
    prepared: &Prepared<D>,
    k: usize,
    timings: &mut Metrics,
) -> anyhow::Result<Computed<D>>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (case, settings, progress) = (job.case, job.settings, &job.progress);
    let geometry = &prepared.geometry;
    let (cloud, regions, kernel) = (
        &prepared.clouds[k],
        &prepared.regions[k],
        &prepared.kernels[k],
    );
    let run_start = Instant::now();
    let label = format!("run {}/{}", k + 1, settings.spacings.len());
    let adapted = match &settings.adapt {
        Some(parameters) => {
            let lattice = settings.cloud_spec(cloud.spacing);
            let on = RunCloud {
                cloud,
                spec: lattice.as_ref(),
                kernel,
                domain: geometry.domain.as_deref().expect("checked by Settings"),
                region_nodes: regions,
            };
            let operators = settings.discretisation_spec();
            let a = adaptation::adapt_cloud(&on, &operators, parameters, progress, &label)?;
            *timings.entry("adapt".into()).or_insert(0.0) += a.seconds;
            Some(a)
        }
        None => None,
    };
    // The problem runs on the adapted cloud, its regions selected anew.
    let adapted_regions;
    let (cloud, regions) = match &adapted {
        Some(a) => {
            adapted_regions = select_regions(geometry, &a.cloud, case)?;
            (&a.cloud, &adapted_regions)
        }
        None => (cloud, regions),
    };
    progress.stage(&format!("{label}: {}", settings.problem.name()));
    let evaluation = evaluate(job, geometry, cloud, regions, kernel, false)?;
    for (stage, seconds) in &evaluation.timings {
        *timings.entry(stage.clone()).or_insert(0.0) += seconds;
    }
    let pairs = evaluation.pairs;
    let (metrics, fields) = with_run_figures(
        evaluation,
        adapted.as_ref(),
        cloud,
        regions,
        prepared.domain_measure,
    );
    check_finite(&fields, &metrics, &label)?;
    progress.advance();
    progress.advance();
    Ok(Computed {
        adapted,
        metrics,
        fields,
        pairs,
        seconds: run_start.elapsed().as_secs_f64(),
    })
}

/// The evaluation of `job`'s static problem on one run's `cloud` with its region flags and
/// kernel; with `check_only`, the operators and the problem's checks only
/// ([`StaticRun::check_only`]).
fn evaluate<const D: usize>(
    job: &Job<'_>,
    geometry: &Geometry<D>,
    cloud: &PointCloud<D>,
    regions: &[(String, Vec<u8>)],
    kernel: &Kernel<D>,
    check_only: bool,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let settings = job.settings;
    let domain = || geometry.domain.as_deref().expect("checked by Settings");
    let spec = settings.cloud_spec(cloud.spacing);
    let run = || StaticRun {
        on: RunCloud {
            cloud,
            spec: spec.as_ref(),
            kernel,
            domain: domain(),
            region_nodes: regions,
        },
        regions: &geometry.regions,
        operators: settings.discretisation_spec(),
        check_only,
    };
    Ok(match &settings.problem {
        ProblemSettings::Cloud => cloud::evaluate(cloud, kernel, settings.search)?,
        ProblemSettings::Operators => operators::evaluate(
            cloud,
            spec.as_ref(),
            kernel,
            domain(),
            &settings.discretisation_spec(),
        )?,
        ProblemSettings::Diffusion(problem, statics) => {
            diffusion::evaluate(&run(), problem, statics)?
        }
        ProblemSettings::Elasticity(problem, statics) => {
            elasticity::evaluate(&run(), problem, statics)?
        }
        ProblemSettings::Dynamics(_) => unreachable!("a dynamics case is run by run::dynamics"),
    })
}

/// Writes run `k`'s frame (and, with adaptation, its history) into its folder — `run_k/` of a
/// study, with a series and a summary of its own — and lists it in the top series.
fn write_run<const D: usize>(
    job: &Job<'_>,
    k: usize,
    cloud: &PointCloud<D>,
    adapted: Option<&AdaptedCloud<D>>,
    metrics: &Metrics,
    fields: Vec<Field>,
    top_series: &mut Series,
) -> anyhow::Result<()> {
    let settings = job.settings;
    let run_dir = if settings.is_study {
        settings.output.join(format!("run_{k}"))
    } else {
        settings.output.clone()
    };
    std::fs::create_dir_all(&run_dir)
        .with_context(|| format!("cannot create {}", run_dir.display()))?;
    if let Some(a) = adapted {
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
        let s = job.summary(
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
    Ok(())
}

/// The metrics and fields of an evaluation with the run's own: the adaptation's, `spacing`,
/// `spacing_min` (graded clouds), `domain_measure`, and per region `region_<name>_nodes` and its
/// flags.
fn with_run_figures<const D: usize>(
    evaluation: Evaluation,
    adapted: Option<&AdaptedCloud<D>>,
    cloud: &PointCloud<D>,
    regions: &[(String, Vec<u8>)],
    domain_measure: Option<f64>,
) -> (Metrics, Vec<Field>) {
    let mut metrics = evaluation.metrics;
    let mut fields = evaluation.fields;
    if let Some(a) = adapted {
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
    (metrics, fields)
}

/// Stops `run` (exit 1) when a field or a metric of its result is not finite, naming it.
fn check_finite(fields: &[Field], metrics: &Metrics, run: &str) -> anyhow::Result<()> {
    match first_non_finite_field(fields).or_else(|| first_non_finite_metric(metrics)) {
        None => Ok(()),
        Some(what) => anyhow::bail!(
            "{run}: the result is not finite: {what}; nothing of this run was written. An \
             expression may divide by zero or overflow (a source, a condition, an exact \
             solution), or a parameter may be out of the floating-point range (a modulus or a \
             conductivity near 1e308)"
        ),
    }
}

/// The progress line of a finished run: its spacing, nodes, neighbours per node and seconds.
fn run_line<const D: usize>(
    run: &str,
    cloud: &PointCloud<D>,
    pairs: usize,
    seconds: f64,
) -> String {
    let per_node = pairs as f64 / cloud.len() as f64;
    format!(
        "{run}: h = {}: {} nodes, {per_node:.1} neighbours per node ({seconds:.2} s)",
        cloud.spacing,
        cloud.len()
    )
}
