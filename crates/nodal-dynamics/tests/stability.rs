//! The CFL condition bounds the hourglass control: with a large hourglass modulus the old step
//! (elastic waves only) blows up and the default one does not; without the control the step is
//! the elastic one exactly.

mod common;

use common::box_body;
use nodal_core::Point;
use nodal_dynamics::{
    Formulation, Loads, Material, MaterialModel, Materials, Settings, Simulation, TotalLagrangian,
};

const H: f64 = 0.1;

fn material() -> Material {
    Material::from_young_poisson(MaterialModel::NeoHookean, 2.0e6, 0.3975, 1000.0)
}

fn settings(time_step: Option<f64>) -> Settings<2> {
    Settings {
        spacing: H,
        cfl: 0.4,
        time_step,
        damping: 0.0,
        energy_limit: 100.0,
        bounds: None,
    }
}

/// A free square plate with hourglass coefficient `c_hg`, started with a rough velocity field.
fn plate(hourglass: f64, time_step: Option<f64>) -> Simulation<2> {
    let (body, _) = box_body(Point::<2>::new(1.0, 1.0), H, 0.0, true, &material());
    let materials = Materials::uniform(material(), body.len());
    let velocities = (0..body.len())
        .map(|i| {
            let s = ((i * 7919 % 13) as f64 / 13.0 - 0.5) * 1e-2;
            Point::<2>::new(s, -s)
        })
        .collect();
    let formulation: Box<dyn Formulation<2>> =
        Box::new(TotalLagrangian::new(body, materials, hourglass));
    Simulation::new(
        formulation,
        None,
        &Loads::default(),
        settings(time_step),
        velocities,
    )
}

/// Steps until `steps` or the first failure, which it returns with the step count.
fn run(simulation: &mut Simulation<2>, steps: u64) -> Result<(), (u64, String)> {
    for _ in 0..steps {
        simulation
            .step()
            .map_err(|e| (simulation.state.step, e.to_string()))?;
    }
    Ok(())
}

#[test]
fn the_default_step_is_stable_with_a_large_hourglass_modulus_and_the_elastic_one_is_not() {
    // On this lattice plate the elastic step still holds at c_hg = 30 (measured, 3000 steps);
    // at c_hg = 100 it blows up within a few steps.
    let hourglass = 100.0;
    let elastic_step = 0.4 * H / material().wave_speed();
    let mut old = plate(hourglass, Some(elastic_step));
    let blow_up = run(&mut old, 2000).expect_err("the elastic step is unstable at c_hg = 100");
    let mut new = plate(hourglass, None);
    let step = new.time_step();
    println!(
        "c_d = {}, c = {}, elastic step {elastic_step:e}, default step {step:e}, old run: {blow_up:?}",
        material().wave_speed(),
        new.wave_speed()
    );
    assert!(step < elastic_step);
    let steps = (2000.0 * elastic_step / step).ceil() as u64;
    run(&mut new, steps).expect("the default step is stable");
    let drift = (new.energies.total() - new.initial_energy).abs() / new.initial_energy;
    println!(
        "{steps} steps to t = {}, relative energy drift {drift:e}",
        new.state.time
    );
    // Stable: the energy stays within 5 % of E(0) (measured 1.8 % after 10 190 steps), where
    // the elastic step had it grow past 100 E(0) in 4 steps.
    assert!(drift < 0.05, "energy drift {drift}");
}

#[test]
fn without_hourglass_control_the_step_is_the_elastic_one() {
    let simulation = plate(0.0, None);
    assert_eq!(simulation.wave_speed(), material().wave_speed());
    let speed = simulation
        .state
        .velocities
        .iter()
        .map(|v| v.norm_squared())
        .fold(0.0, f64::max)
        .sqrt();
    let elastic = 0.4 * H / (material().wave_speed() + speed);
    assert_eq!(simulation.time_step(), elastic);
}
