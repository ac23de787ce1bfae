//! The stretched bar through the library API (no case file): its analytic force against closed
//! forms, and the updated-Lagrangian bar with the uniform pressure against the analytic
//! plane-strain bar. The validations are ignored by default (release, 20–60 s each):
//! `cargo test --release -p nodal-dynamics --test bar -- --ignored`.

use nodal_core::operator::GradientKind;
use nodal_dynamics::reference::StretchedBar;
use nodal_dynamics::{
    Ending, FormulationChoice, Material, MaterialModel, Quiet, Report, GEOMETRY_MISMATCH_LIMIT,
};

/// The bar of `cases/tension_bar_stabilised.toml`: 1 × 0.1, grips 0.03, pulled at 0.5,
/// neo-Hookean `E = 1 MPa`, `ν = 0.3`, `ρ = 1000`, `h = 0.01`.
fn shipped_bar() -> StretchedBar {
    StretchedBar {
        length: 1.0,
        width: 0.1,
        grip: 0.03,
        pull_speed: 0.5,
        material: Material::from_young_poisson(MaterialModel::NeoHookean, 1.0e6, 0.3, 1000.0),
        spacing: 0.01,
    }
}

/// Closed-form plane-strain neo-Hookean bar: the force per unit out-of-plane length at
/// stretch `λ`, the lateral stretch solving `μ(t − 1/t) + λ_L ln(λt)/t = 0` by bisection.
fn neo_hookean_bar_force(young: f64, poisson: f64, stretch: f64, width: f64) -> f64 {
    let lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    let mu = young / (2.0 * (1.0 + poisson));
    let lateral = |t: f64| mu * (t - 1.0 / t) + lambda * (stretch * t).ln() / t;
    let (mut low, mut high) = (0.1, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if lateral(low) * lateral(mid) <= 0.0 {
            high = mid;
        } else {
            low = mid;
        }
    }
    let j = stretch * 0.5 * (low + high);
    (mu * (stretch - 1.0 / stretch) + lambda * j.ln() / stretch) * width
}

#[test]
fn the_analytic_force_is_the_closed_form_bar() {
    let bar = shipped_bar();
    let closed = neo_hookean_bar_force(1.0e6, 0.3, 1.5, 0.1);
    let force = bar.analytic_force::<2>(1.5);
    assert!(
        (force / closed - 1.0).abs() < 1e-10,
        "{force} against {closed}"
    );
    // Small strain, every model: plane-strain uniaxial stress `E/(1 − ν²) ε` in 2D, `E ε` in 3D.
    let strain = 1e-6;
    for model in [
        MaterialModel::LinearElastic,
        MaterialModel::SaintVenantKirchhoff,
        MaterialModel::NeoHookean,
    ] {
        let bar = StretchedBar {
            material: Material::from_young_poisson(model, 1.0e7, 0.45, 1000.0),
            ..shipped_bar()
        };
        let plane = bar.analytic_force::<2>(1.0 + strain) / (0.1 * strain);
        let expected = 1.0e7 / (1.0 - 0.45 * 0.45);
        assert!((plane / expected - 1.0).abs() < 1e-4, "{model:?}: {plane}");
        let solid = bar.analytic_force::<3>(1.0 + strain) / (0.01 * strain);
        assert!((solid / 1.0e7 - 1.0).abs() < 1e-4, "{model:?}: {solid}");
    }
}

/// The updated-Lagrangian RSPH1 formulation with `P_u`.
fn updated(uniform_pressure: f64) -> FormulationChoice {
    FormulationChoice::UpdatedLagrangian {
        gradient: GradientKind::Rsph1,
        skin: 0.2,
        uniform_pressure,
        artificial_stress: None,
    }
}

/// `bar` in `formulation` with `c_hg = hourglass`, stretched to `end` (0.95 s: 50 %), with its
/// end reactions as signed relative errors against the analytic force at the final stretch.
fn stretch(
    bar: &StretchedBar,
    formulation: FormulationChoice,
    hourglass: f64,
    end: f64,
) -> (Report<2>, f64, f64) {
    let (cloud, disc, kernel) = bar.discretise::<2>(&formulation).unwrap();
    let mut run = bar
        .problem(&cloud, formulation, hourglass, end)
        .start(&cloud, disc.clone(), &kernel)
        .unwrap();
    assert_eq!(run.run_until(end, &mut Quiet).unwrap(), Ending::Reached);
    let report = run.report();
    let stretch = 1.0 + bar.pull_speed * report.time / bar.free_length(&cloud);
    let analytic = bar.analytic_force::<2>(stretch);
    let reaction = |name: &str| {
        report
            .reactions
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, r)| r[0])
            .unwrap()
    };
    let held = -reaction("held") / analytic - 1.0;
    let pulled = reaction("pulled") / analytic - 1.0;
    (report, held, pulled)
}

/// The bar held: no clumping, both reactions within 5 % of the analytic force, the energy
/// balanced to `drift`, `F` on the cloud's deformation.
fn assert_holds(report: &Report<2>, held: f64, pulled: f64, drift: f64) {
    assert!(
        report.min_spacing_ratio >= 0.5,
        "{}",
        report.min_spacing_ratio
    );
    for (end, error) in [("held", held), ("pulled", pulled)] {
        assert!(
            error.abs() <= 0.05,
            "{end} reaction {error:+.4} of the analytic force"
        );
    }
    assert!(
        report.drift_relative <= drift,
        "drift {}",
        report.drift_relative
    );
    assert!(
        report.geometry_warning().is_none(),
        "{:?}",
        report.geometry_mismatch_max
    );
}

#[test]
#[ignore = "validation: 5 s in release"]
fn without_stabilisation_the_updated_lagrangian_bar_clumps() {
    // The tension instability: to 20 % the unstabilised bar clumps (and breaks further on).
    let (report, _, _) = stretch(&shipped_bar(), updated(0.0), 0.0, 0.4);
    assert!(
        report.min_spacing_ratio < 0.3,
        "{}",
        report.min_spacing_ratio
    );
}

#[test]
#[ignore = "validation: 25 s in release"]
fn hourglass_control_alone_keeps_the_bar_whole_but_loses_force() {
    // c_hg = 10 removes the pairing modes that break the bar, but F falls behind the geometry
    // (measured: 0.88 h, reactions −31 % / −40 %, mismatch 0.36 — the warning fires).
    let (report, held, pulled) = stretch(&shipped_bar(), updated(0.0), 10.0, 0.95);
    assert!(
        report.min_spacing_ratio >= 0.5,
        "{}",
        report.min_spacing_ratio
    );
    assert!(held < -0.2 && pulled < -0.2, "{held:+.3} / {pulled:+.3}");
    assert!(
        report.geometry_warning().is_some(),
        "{:?}",
        report.geometry_mismatch_max
    );
}

#[test]
#[ignore = "validation: 20 s in release"]
fn the_uniform_pressure_holds_the_shipped_bar() {
    // Measured: 0.785 h, reactions −0.4 % / +1.5 %, drift 6e-5, mismatch 0.018.
    let (report, held, pulled) = stretch(&shipped_bar(), updated(3.0e5), 10.0, 0.95);
    assert_holds(&report, held, pulled, 1e-3);
}

#[test]
#[ignore = "validation: 150 s in release"]
fn the_uniform_pressure_holds_the_shipped_bar_on_a_finer_cloud() {
    // h = 0.005 (4000 particles), P_u unchanged (measured before the move to the library:
    // 0.78 h, reactions 40 033 / 41 306 against 40 267, drift 3.5e-5).
    let fine = StretchedBar {
        spacing: 0.005,
        ..shipped_bar()
    };
    let (report, held, pulled) = stretch(&fine, updated(3.0e5), 10.0, 0.95);
    assert_holds(&report, held, pulled, 1e-3);
}

#[test]
#[ignore = "validation: 10 s in release"]
fn the_total_lagrangian_bar_carries_the_analytic_force() {
    // The cure SPHinXsys uses: reference operators, exactly corrected, c_hg = 0.05.
    let (report, held, pulled) = stretch(
        &shipped_bar(),
        FormulationChoice::TotalLagrangian,
        0.05,
        0.95,
    );
    assert!(report.geometry_mismatch_max.is_none());
    assert_holds(&report, held, pulled, 0.02);
}

#[test]
#[ignore = "validation: 60 s in release"]
fn the_mismatch_warning_fires_on_a_stiffer_bar_with_the_shipped_pressure() {
    // Issue 14: E × 10 with P_u = 3e5 carries −30 % of the force and says nothing; the geometry
    // monitor sees the integrated F leave the cloud (measured 0.22 against 0.018 when it holds).
    let stiff = StretchedBar {
        material: Material::from_young_poisson(MaterialModel::NeoHookean, 1.0e7, 0.3, 1000.0),
        ..shipped_bar()
    };
    let (report, held, pulled) = stretch(&stiff, updated(3.0e5), 10.0, 0.95);
    assert!(held < -0.2 && pulled < -0.2, "{held:+.3} / {pulled:+.3}");
    let mismatch = report.geometry_mismatch_max.unwrap();
    assert!(mismatch > 2.0 * GEOMETRY_MISMATCH_LIMIT, "{mismatch}");
    assert!(report.geometry_warning().is_some());
}
