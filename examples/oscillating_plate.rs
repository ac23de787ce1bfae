//! Explicit dynamics through the library alone (no case file): the oscillating plate of Gray,
//! Monaghan & Swift (2001) at small amplitude, clamped at `x < 0` and released in its first
//! bending mode, stepped to `t = 1 s` (almost four periods) with a VTK frame every 0.02 s. The period read by a probe
//! at the tip is checked against linear thin-plate theory, `T = 2π/ω`,
//! `ω² = E H² k⁴ / (12 ρ (1 − ν²))`, `kL = 1.875`.
//!
//! Run with `cargo run --release --example oscillating_plate [OUTPUT_DIR]` (default
//! `out/example_oscillating_plate`); open `plate.pvd` in ParaView.

use std::path::PathBuf;
use std::process::ExitCode;

use nodal::cli::io::series::Series;
use nodal::cli::io::vtk::{coordinates, write_frame, Field};
use nodal::dynamics::reference::OscillatingPlate;
use nodal::dynamics::stress::{cauchy_stresses, von_mises};
use nodal::dynamics::{Observer, Run};

/// Writes `plate_<k>.vtp` for every scheduled frame and lists it in `plate.pvd`.
struct Frames {
    directory: PathBuf,
    series: Series,
}

impl Observer<2> for Frames {
    type Error = std::io::Error;

    fn frame(&mut self, run: &Run<2>, frame: usize) -> std::io::Result<()> {
        let simulation = &run.simulation;
        let stresses = cauchy_stresses(
            simulation.formulation.materials(),
            simulation.deformation(),
            simulation.plastic_states(),
        );
        let file = format!("plate_{frame:04}.vtp");
        write_frame(
            &self.directory.join(&file),
            "plate",
            coordinates(&simulation.state.positions),
            vec![
                Field::vector("displacement", &simulation.displacements()),
                Field::vector("velocity", &simulation.state.velocities),
                Field::scalar("von_mises", stresses.iter().map(von_mises).collect()),
            ],
        )
        .map_err(std::io::Error::other)?;
        self.series.push(simulation.state.time, &file)
    }
}

fn main() -> ExitCode {
    let directory = std::env::args().nth(1).map_or_else(
        || PathBuf::from("out/example_oscillating_plate"),
        PathBuf::from,
    );
    let plate = OscillatingPlate {
        wave_fraction: 0.001,
        ..OscillatingPlate::default()
    };
    let (cloud, disc, kernel) = plate.discretise().expect("the plate's cloud");
    let end_time = 1.0;
    let mut problem = plate.problem(&cloud, end_time);
    problem.schedule.frames = 50;
    let mut run = problem.start(&cloud, disc, &kernel).expect("a run");
    if let Err(e) = std::fs::create_dir_all(&directory) {
        eprintln!("cannot create {}: {e}", directory.display());
        return ExitCode::FAILURE;
    }
    let mut frames = Frames {
        series: Series::new(&directory, "plate"),
        directory,
    };
    if let Err(e) = run.run_until(end_time, &mut frames) {
        eprintln!("the run failed: {e}");
        return ExitCode::FAILURE;
    }
    let report = run.report();
    let reference = plate.thin_plate_period();
    let Some(period) = report.probes[0].period else {
        eprintln!("the tip did not oscillate");
        return ExitCode::FAILURE;
    };
    let error = period / reference - 1.0;
    println!(
        "{} particles, {} steps: period {period:.4} s against thin-plate theory {reference:.4} s ({:+.1} %), energy drift {:.1e}; frames in {}",
        cloud.len(),
        report.steps,
        100.0 * error,
        report.drift_relative,
        frames.series.path().display()
    );
    if error.abs() > 0.05 {
        eprintln!("the period is more than 5 % from thin-plate theory");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
