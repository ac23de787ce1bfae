//! The dynamics run: one cloud, the library's run driven by [`crate::problems::dynamics`], and the
//! summary.

use nodal_core::volume::{Dim, VoronoiCellsIn};

use super::prepare::Prepared;
use super::{Job, Outcome};
use crate::case::settings_dynamics::DynamicsSettings;
use crate::io::resolved::write_resolved_case;
use crate::problems;
use crate::progress::Progress;

/// Runs (or restarts) the dynamics case of `job`, with keys `dynamics`, on its prepared cloud.
pub fn run<const D: usize>(
    job: &Job<'_>,
    dynamics: &DynamicsSettings,
    prepared: Prepared<D>,
) -> anyhow::Result<Outcome>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (case, settings, options) = (job.case, job.settings, job.options);
    let Prepared {
        geometry,
        clouds,
        regions,
        kernels,
        mut timings,
        ..
    } = prepared;
    let directory = settings.output.clone();
    let domain = geometry.domain.as_deref().expect("checked by Settings");
    let cloud = &clouds[0];
    job.progress.finish();
    let progress = Progress::new(problems::dynamics::PROGRESS_TICKS, options.verbosity);
    let spec = settings.cloud_spec(cloud.spacing);
    let input = problems::dynamics::Input {
        on: problems::RunCloud {
            cloud,
            spec: spec.as_ref(),
            kernel: &kernels[0],
            domain,
            region_nodes: &regions[0],
        },
        case,
        restart: options.restart.is_some(),
        max_steps: options.max_steps,
    };
    let evaluation = problems::dynamics::run(&input, dynamics, settings, &directory, &progress)?;
    progress.finish();
    for (stage, seconds) in &evaluation.timings {
        *timings.entry(stage.clone()).or_insert(0.0) += seconds;
    }
    let mut metrics = evaluation.metrics;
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
