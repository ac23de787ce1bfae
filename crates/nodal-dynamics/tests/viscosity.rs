//! The artificial viscosity in a run: its work is a dissipation that the energy balance
//! `K + U + D − W` counts, so the balance still closes.

mod common;

use common::box_body;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::Point;
use nodal_dynamics::{
    ArtificialViscosity, Formulation, Loads, Material, MaterialModel, Materials, Settings,
    Simulation, TotalLagrangian, ViscosityCoefficients,
};

/// A free plate started with a rough velocity field, without and with the viscosity.
fn run(viscosity: bool) -> Simulation<2> {
    let h = 0.1;
    let material = Material::from_young_poisson(MaterialModel::NeoHookean, 2.0e6, 0.3975, 1000.0);
    let (body, disc) = box_body(Point::<2>::new(1.0, 1.0), h, 0.0, true, &material);
    let materials = Materials::uniform(material, body.len());
    let velocities = (0..body.len())
        .map(|i| {
            let s = ((i * 7919 % 13) as f64 / 13.0 - 0.5) * 1e-2;
            Point::<2>::new(s, -s)
        })
        .collect();
    let settings = Settings {
        spacing: h,
        cfl: 0.4,
        time_step: None,
        damping: 0.0,
        energy_limit: 100.0,
        bounds: None,
    };
    let formulation: Box<dyn Formulation<2>> =
        Box::new(TotalLagrangian::new(body, materials.clone(), 0.05));
    let mut simulation =
        Simulation::new(formulation, None, &Loads::default(), settings, velocities);
    if viscosity {
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
        let coefficients = ViscosityCoefficients {
            alpha: 1.0,
            beta: 2.0,
        };
        simulation = simulation.with_viscosity(ArtificialViscosity::new(
            coefficients,
            disc.neighbours.clone(),
            kernel,
            h,
            &materials,
        ));
    }
    for _ in 0..500 {
        simulation.step().unwrap();
    }
    simulation
}

#[test]
fn the_viscosity_dissipates_and_the_energy_balance_closes() {
    let (free, damped) = (run(false), run(true));
    let e = damped.energies;
    let balance = (e.total() - damped.initial_energy).abs();
    println!(
        "E(0) = {:e}; without: K + U = {:e}; with: K + U = {:e}, W = {:e}, balance error {balance:e}",
        free.initial_energy,
        free.energies.kinetic + free.energies.stored,
        e.kinetic + e.stored,
        e.external_work
    );
    // The viscosity has taken energy out (its work is negative) ...
    assert!(e.external_work < -0.1 * damped.initial_energy);
    assert!(e.kinetic + e.stored < free.energies.kinetic + free.energies.stored);
    // ... and the balance counts it: the error is small against what it took.
    // Measured: W = −8.25e-3 of E(0) = 8.40e-3, error 4.1e-5 (0.5 % of W; the run without
    // viscosity drifts by 5.1e-5).
    assert!(
        balance < 0.02 * e.external_work.abs(),
        "balance off by {balance}"
    );
}
