//! The dynamics run: one cloud, the library's run driven by [`crate::problems::dynamics`], and the
//! summary.

use nodal_core::volume::{Dim, VoronoiCellsIn};

use nodal_core::cloud::CloudSpec;

use nodal_core::cloud::PointCloud;

use super::prepare::{select_regions, Prepared};
use super::{Job, Outcome};
use crate::case::settings_dynamics::DynamicsSettings;
use crate::io::resolved::write_resolved_case;
use crate::problems;
use crate::problems::adaptation;
use crate::progress::Progress;

/// `nodal check` of the dynamics case of `job`: what the run checks before its first step
/// ([`problems::dynamics::check`]), on its prepared cloud.
pub fn check<const D: usize>(
    job: &Job<'_>,
    dynamics: &DynamicsSettings,
    prepared: &Prepared<D>,
) -> anyhow::Result<()>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let settings = job.settings;
    let spec = settings.cloud_spec(prepared.clouds[0].spacing);
    let input = input(
        job,
        prepared,
        &prepared.clouds[0],
        &prepared.regions[0],
        spec.as_ref(),
    );
    problems::dynamics::check(&input, dynamics, settings, &settings.output, &job.progress)
}

/// The run's input: `cloud` (that of `prepared`, or it adapted) with its region flags
/// `regions`, its lattice `spec`, and the options of `job`.
fn input<'a, const D: usize>(
    job: &'a Job<'_>,
    prepared: &'a Prepared<D>,
    cloud: &'a PointCloud<D>,
    regions: &'a [(String, Vec<u8>)],
    spec: Option<&'a CloudSpec>,
) -> problems::dynamics::Input<'a, D> {
    problems::dynamics::Input {
        on: problems::RunCloud {
            cloud,
            spec,
            kernel: &prepared.kernels[0],
            domain: prepared
                .geometry
                .domain
                .as_deref()
                .expect("checked by Settings"),
            region_nodes: regions,
        },
        case: job.case,
        restart: job.options.restart.is_some(),
        max_steps: job.options.max_steps,
    }
}

/// Runs (or restarts) the dynamics case of `job`, with keys `dynamics`, on its prepared cloud.
pub fn run<const D: usize>(
    job: &Job<'_>,
    dynamics: &DynamicsSettings,
    prepared: &Prepared<D>,
) -> anyhow::Result<Outcome>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (case, settings, options) = (job.case, job.settings, job.options);
    let directory = settings.output.clone();
    let cloud = &prepared.clouds[0];
    job.progress.finish();
    let progress = Progress::new(problems::dynamics::PROGRESS_TICKS, options.verbosity);
    let spec = settings.cloud_spec(cloud.spacing);
    let mut timings = prepared.timings.clone();
    // With `[adapt]`, the run starts from the adapted cloud, its regions selected anew (a
    // restart adapts again: the flow is deterministic, so it finds the same cloud).
    let adapted = match &settings.adapt {
        Some(parameters) => {
            let on = input(job, prepared, cloud, &prepared.regions[0], spec.as_ref()).on;
            let operators = problems::dynamics::operators(settings);
            let a = adaptation::adapt_cloud(&on, &operators, parameters, &progress, "dynamics")?;
            timings.insert("adapt".into(), a.seconds);
            let regions = select_regions(&prepared.geometry, &a.cloud, case)?;
            Some((a, regions))
        }
        None => None,
    };
    let (cloud, regions) = adapted
        .as_ref()
        .map_or((cloud, &prepared.regions[0]), |(a, r)| (&a.cloud, r));
    let input = input(job, prepared, cloud, regions, spec.as_ref());
    let evaluation = problems::dynamics::run(&input, dynamics, settings, &directory, &progress)?;
    progress.finish();
    for (stage, seconds) in &evaluation.timings {
        *timings.entry(stage.clone()).or_insert(0.0) += seconds;
    }
    let mut metrics = evaluation.metrics;
    if let Some((a, _)) = &adapted {
        a.report_into(&mut metrics);
        a.write(&directory)?;
    }
    metrics.insert("spacing".into(), cloud.spacing);
    write_resolved_case(case, &directory)?;
    timings.insert("total".into(), job.start.elapsed().as_secs_f64());
    let summary = job.summary(cloud.len(), cloud.spacing, metrics, None, timings);
    summary.write(&directory.join("summary.json"))?;
    progress.info(&format!(
        "wrote {} (open {} in ParaView)",
        directory.display(),
        directory.join(format!("{}.pvd", settings.name)).display()
    ));
    Ok(Outcome {
        summary,
        directory: Some(directory),
    })
}
