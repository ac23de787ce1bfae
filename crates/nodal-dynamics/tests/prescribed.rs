//! Velocities prescribed as functions of time: a bar pulled with a ramp ends where `∫ v̂ dt`
//! says, and the energy balance closes with the reactions' work and the kinetic energy the
//! ramp gives the pulled particles.

mod common;

use common::box_body;
use nodal_core::expression::Expression;
use nodal_core::Point;
use nodal_dynamics::{
    Formulation, Loads, Material, MaterialModel, Materials, PrescribedVelocity, Settings,
    Simulation, TimeFunction, TotalLagrangian,
};

#[test]
fn a_ramped_pull_ends_where_the_integral_of_the_velocity_says() {
    let (h, length) = (0.05, 1.0);
    let material = Material::from_young_poisson(MaterialModel::NeoHookean, 1.0e6, 0.3, 1000.0);
    let (body, _) = box_body(Point::<2>::new(length, 0.2), h, 0.0, true, &material);
    let materials = Materials::uniform(material, body.len());
    let nodes = |keep: &dyn Fn(f64) -> bool| -> Vec<usize> {
        (0..body.len())
            .filter(|&i| keep(body.reference[i][0]))
            .collect()
    };
    let (held, pulled) = (nodes(&|x| x < 0.03), nodes(&|x| x > length - 0.03));
    let ramp = Expression::parse("0.5*min(t/0.05, 1)").unwrap();
    let loads = Loads {
        prescribed: vec![
            PrescribedVelocity {
                nodes: held,
                velocity: [Some(TimeFunction::Constant(0.0)), None],
            },
            PrescribedVelocity {
                nodes: pulled.clone(),
                velocity: [Some(TimeFunction::OfTime(ramp)), None],
            },
        ],
        ..Loads::default()
    };
    // A fixed step that divides the ramp time, below the CFL step (0.4 h / c ≈ 5.4e-4): the
    // midpoint rule of x(t + Δt) = x(t) + Δt v̂(t + Δt/2) is then exact on each linear piece.
    let (dt, steps) = (0.05 / 200.0, 400);
    let settings = Settings {
        spacing: h,
        cfl: 0.4,
        time_step: Some(dt),
        damping: 0.0,
        energy_limit: 100.0,
        bounds: None,
    };
    let formulation: Box<dyn Formulation<2>> =
        Box::new(TotalLagrangian::new(body, materials, 0.05));
    let velocities = vec![Point::<2>::zeros(); formulation.reference().len()];
    let mut simulation = Simulation::new(formulation, None, &loads, settings, velocities);
    for _ in 0..steps {
        simulation.step().unwrap();
    }
    let t = simulation.state.time;
    // ∫₀ᵗ 0.5 min(s/0.05, 1) ds = 0.5 (t − 0.025) for t ≥ 0.05.
    let expected = 0.5 * (t - 0.025);
    let displacements = simulation.displacements();
    let worst = pulled
        .iter()
        .map(|&i| (displacements[i][0] - expected).abs())
        .fold(0.0, f64::max);
    println!("t = {t}, u = {expected}, largest error {worst:e}");
    // Round-off: one rounding of x ≈ 1 per step (measured 1.4e-14); the velocity of the step's
    // start or end instead of its midpoint would be off by Δt/2 · 0.5 = 6e-5.
    let round_off = steps as f64 * f64::EPSILON * (length + expected);
    assert!(worst < round_off, "pulled end off by {worst} > {round_off}");
    for &i in &pulled {
        assert_eq!(simulation.state.velocities[i][0], 0.5);
    }
    // The balance K + U − W = E(0) = 0, relative to the work done.
    let e = simulation.energies;
    let error = e.total().abs() / e.external_work.abs();
    println!(
        "W = {}, K + U − W = {:e}, relative {error:e}",
        e.external_work,
        e.total()
    );
    // Measured 2.8e-6; without the kinetic energy of the pulled end (½ m v̂² ≈ 1.6) it is 1e-2.
    assert!(error < 1e-4, "energy balance off by {error}");
}
