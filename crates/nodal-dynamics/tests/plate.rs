//! The oscillating plate through the library API (no case file): the period of its first
//! bending mode against linear thin-plate theory at small amplitude, at four and five particles
//! across with MLS2, and against SPHinXsys at `V_f = 0.05`; a run split in two that equals the
//! whole run bit for bit, and the observer's events in order. The validations are ignored by
//! default (release, 15 to 30 s each):
//! `cargo test --release -p nodal-dynamics --test plate -- --ignored`.

use nodal_core::operator::GradientKind;
use nodal_dynamics::reference::OscillatingPlate;
use nodal_dynamics::{Control, Ending, Observer, Quiet, Report, Resumed, Run, Saved, SetupError};

/// The plate run to `end_time` with its figures.
fn run_plate(plate: &OscillatingPlate, end_time: f64) -> Report<2> {
    let (cloud, disc, kernel) = plate.discretise().unwrap();
    let mut run = plate
        .problem(&cloud, end_time)
        .start(&cloud, disc.clone(), &kernel)
        .unwrap();
    assert_eq!(
        run.run_until(end_time, &mut Quiet).unwrap(),
        Ending::Reached
    );
    run.report()
}

#[test]
#[ignore = "validation: 30 s in release"]
fn small_amplitude_plate_has_the_thin_plate_period() {
    let plate = OscillatingPlate {
        wave_fraction: 0.001,
        ..OscillatingPlate::default()
    };
    let reference = plate.thin_plate_period();
    assert!((reference - 0.254).abs() < 1e-3, "{reference}");
    let report = run_plate(&plate, 1.0);
    let period = report.probes[0].period.unwrap();
    let error = (period / reference - 1.0).abs();
    assert!(
        error <= 0.05,
        "period {period} against {reference}: {error}"
    );
    assert!(report.drift_relative <= 0.02, "{}", report.drift_relative);
}

#[test]
#[ignore = "validation: 30 s in release"]
fn large_amplitude_plate_matches_sphinxsys() {
    // SPHinXsys (docs/validation.md): T ≈ 0.2745 s, tip peak ≈ 0.113 at V_f = 0.05.
    let report = run_plate(&OscillatingPlate::default(), 1.0);
    let period = report.probes[0].period.unwrap();
    assert!((period / 0.2745 - 1.0).abs() <= 0.05, "period {period}");
    let peak = report.probes[0].max;
    assert!((peak / 0.113 - 1.0).abs() <= 0.1, "tip peak {peak}");
    assert!(report.drift_relative <= 0.02, "{}", report.drift_relative);
}

/// Five and four particles through the thickness: the quadratically consistent MLS2 gradient
/// (with the exact correction) bends within 5 % of thin-plate theory where corrected RSPH1 is
/// more than 10 % too soft, and its energy balance is as good.
#[test]
#[ignore = "validation: 15 s in release"]
fn a_plate_few_particles_thick_bends_right_with_mls2() {
    for spacing in [0.004, 0.005] {
        let plate = |gradient| OscillatingPlate {
            wave_fraction: 0.001,
            spacing,
            gradient,
            ..OscillatingPlate::default()
        };
        let reference = plate(GradientKind::Mls2).thin_plate_period();
        let quadratic = run_plate(&plate(GradientKind::Mls2), 1.0);
        let linear = run_plate(&plate(GradientKind::Rsph1), 1.0);
        let error = |r: &Report<2>| r.probes[0].period.unwrap() / reference - 1.0;
        let (e2, e1) = (error(&quadratic), error(&linear));
        eprintln!("h = {spacing}: period error MLS2 {e2:+.4}, RSPH1 {e1:+.4}");
        assert!(e2.abs() <= 0.05, "h = {spacing}: MLS2 {e2}");
        assert!(e1 > 0.1, "h = {spacing}: RSPH1 {e1}");
        assert!(
            quadratic.drift_relative <= 1.5 * linear.drift_relative,
            "h = {spacing}: drift {} against {}",
            quadratic.drift_relative,
            linear.drift_relative
        );
    }
}

/// Records the frames told and stops after `stop_after` steps.
struct Recorder {
    frames: Vec<(usize, u64)>,
    steps: u64,
    stop_after: u64,
}

impl Recorder {
    /// A recorder that stops the run after `stop_after` steps.
    fn until(stop_after: u64) -> Self {
        Self {
            frames: Vec::new(),
            steps: 0,
            stop_after,
        }
    }
}

impl Observer<2> for Recorder {
    type Error = ();
    fn frame(&mut self, run: &Run<2>, frame: usize) -> Result<(), ()> {
        self.frames.push((frame, run.simulation.state.step));
        Ok(())
    }
    fn step(&mut self, _run: &Run<2>) -> Result<Control, ()> {
        self.steps += 1;
        Ok(if self.steps == self.stop_after {
            Control::Stop
        } else {
            Control::Continue
        })
    }
}

/// What a checkpoint of `run` holds (no viscosity).
fn saved(run: &Run<2>) -> Resumed<2> {
    let simulation = &run.simulation;
    Resumed {
        state: Saved {
            state: simulation.state.clone(),
            variables: simulation.formulation.state_variables(),
            energies: simulation.energies,
            initial_energy: simulation.initial_energy,
        },
        history: run.history.clone(),
        probes: run.probes.clone(),
        viscous_forces: None,
        friction_forces: None,
    }
}

#[test]
fn a_run_stopped_and_resumed_equals_the_whole_run() {
    let plate = OscillatingPlate {
        spacing: 0.004,
        ..OscillatingPlate::default()
    };
    let (cloud, disc, kernel) = plate.discretise().unwrap();
    let end_time = 0.004;
    let mut problem = plate.problem(&cloud, end_time);
    problem.schedule.frames = 4;
    let mut whole = problem.start(&cloud, disc.clone(), &kernel).unwrap();
    let mut all = Recorder::until(u64::MAX);
    assert_eq!(
        whole.run_until(end_time, &mut all).unwrap(),
        Ending::Reached
    );
    // Frame 0 at the start, then one per quarter of the run, each once.
    let told: Vec<usize> = all.frames.iter().map(|f| f.0).collect();
    assert_eq!(told, [0, 1, 2, 3, 4]);
    assert!(all.steps > 20, "{}", all.steps);

    let mut first = problem.start(&cloud, disc.clone(), &kernel).unwrap();
    let mut half = Recorder::until(all.steps / 2);
    assert_eq!(
        first.run_until(end_time, &mut half).unwrap(),
        Ending::Stopped
    );
    let mut second = problem
        .resume(&cloud, disc.clone(), &kernel, saved(&first))
        .unwrap();
    let mut rest = Recorder::until(u64::MAX);
    assert_eq!(
        second.run_until(end_time, &mut rest).unwrap(),
        Ending::Reached
    );
    assert_eq!(half.steps + rest.steps, all.steps);
    let mut frames = half.frames.clone();
    frames.extend(&rest.frames);
    assert_eq!(frames, all.frames);
    assert_eq!(second.simulation.state, whole.simulation.state);
    assert_eq!(second.history, whole.history);
    assert_eq!(second.report(), whole.report());
}

/// A finished run resumed with a later end time goes on to the new end: the frames of the new
/// schedule after the old end are told, in order (the same number of frames over twice the time:
/// frames 3 and 4), and the state is the one of a run made to the new end at once. A restart
/// with an end before the saved time is refused.
#[test]
fn a_finished_run_resumed_with_a_later_end_goes_on_to_it() {
    let plate = OscillatingPlate {
        spacing: 0.004,
        ..OscillatingPlate::default()
    };
    let (cloud, disc, kernel) = plate.discretise().unwrap();
    let end_time = 0.002;
    let mut short = plate.problem(&cloud, end_time);
    short.schedule.frames = 4;
    let mut first = short.start(&cloud, disc.clone(), &kernel).unwrap();
    assert_eq!(
        first.run_until(end_time, &mut Quiet).unwrap(),
        Ending::Reached
    );
    let mut long = plate.problem(&cloud, 2.0 * end_time);
    long.schedule.frames = 4;
    let mut whole = long.start(&cloud, disc.clone(), &kernel).unwrap();
    let mut all = Recorder::until(u64::MAX);
    whole.run_until(2.0 * end_time, &mut all).unwrap();
    let mut extended = long
        .resume(&cloud, disc.clone(), &kernel, saved(&first))
        .unwrap();
    let mut rest = Recorder::until(u64::MAX);
    assert_eq!(
        extended.run_until(2.0 * end_time, &mut rest).unwrap(),
        Ending::Reached
    );
    let told: Vec<usize> = rest.frames.iter().map(|f| f.0).collect();
    assert_eq!(told, [3, 4]);
    assert_eq!(rest.frames[..], all.frames[3..]);
    assert_eq!(extended.simulation.state, whole.simulation.state);

    let mut shorter = plate.problem(&cloud, 0.5 * end_time);
    shorter.schedule.frames = 4;
    let refused = shorter.resume(&cloud, disc.clone(), &kernel, saved(&first));
    assert!(
        matches!(refused, Err(nodal_dynamics::SetupError::PastTheEnd { .. })),
        "{refused:?}"
    );
}

/// A probe off the body is refused by `Problem::check`, which needs only the cloud (the CLI
/// calls it before building the operators), and again by `start`; a probe on the body passes.
#[test]
fn a_probe_off_the_body_is_refused_before_the_operators_are_built() {
    let plate = OscillatingPlate {
        spacing: 0.004,
        ..OscillatingPlate::default()
    };
    let (cloud, disc, kernel) = plate.discretise().unwrap();
    let mut problem = plate.problem(&cloud, 0.01);
    assert!(problem.check(&cloud).is_ok());
    problem.probes[0].position = nodal_core::Point::<2>::new(0.3, 0.0);
    let refused = |e: SetupError| matches!(e, SetupError::ProbeOutside { index: 0, .. });
    assert!(problem.check(&cloud).is_err_and(refused));
    assert!(problem.start(&cloud, disc, &kernel).is_err_and(refused));
}
