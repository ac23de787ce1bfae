//! The updated-reference formulation on the stretched-bar family of issue 14, against the
//! analytic plane-strain bar, with nothing chosen per case: the formulation's default
//! `c_hg = 0.5`, no uniform pressure, the reference moved at a stencil strain of 0.4 (the default). Ignored
//! by default (release, 30 s):
//! `cargo test --release -p nodal-dynamics --test updated_reference -- --ignored`.

use nodal_dynamics::reference::StretchedBar;
use nodal_dynamics::{Ending, FormulationChoice, Material, MaterialModel, Quiet};

/// The bar of `cases/tension_bar_stabilised.toml` in `model` with `E`, `ν`: 1 × `width`, grips
/// 0.03, pulled at `speed`, `h = 0.01`.
fn bar(model: MaterialModel, young: f64, poisson: f64, speed: f64, width: f64) -> StretchedBar {
    StretchedBar {
        length: 1.0,
        width,
        grip: 0.03,
        pull_speed: speed,
        material: Material::from_young_poisson(model, young, poisson, 1000.0),
        spacing: 0.01,
    }
}

/// What a stretch to 50 % gives: the relative errors of the held and pulled reactions against
/// the analytic force, at the end and averaged over the second half of the run, the smallest
/// spacing over `h` and the energy drift.
struct Outcome {
    end: [f64; 2],
    mean: [f64; 2],
    min_spacing_ratio: f64,
    drift: f64,
}

fn stretch<const D: usize>(bar: &StretchedBar) -> Outcome
where
    nodal_core::volume::Dim<D>: nodal_core::volume::VoronoiCellsIn<D>,
{
    let formulation = FormulationChoice::UpdatedReference {
        update_strain: 0.4,
        uniform_pressure: 0.0,
    };
    let end_time = 0.475 / bar.pull_speed;
    let (cloud, disc, kernel) = bar.discretise::<D>(&formulation).unwrap();
    let mut run = bar
        .problem(
            &cloud,
            formulation,
            formulation.default_hourglass(),
            end_time,
        )
        .start(&cloud, disc.clone(), &kernel)
        .unwrap();
    assert_eq!(
        run.run_until(end_time, &mut Quiet).unwrap(),
        Ending::Reached
    );
    let free_length = bar.free_length(&cloud);
    // Rows: time, the held reaction's D components, then the pulled one's.
    let errors = |row: &[f64]| {
        let analytic = bar.analytic_force::<D>(1.0 + bar.pull_speed * row[0] / free_length);
        [-row[1] / analytic - 1.0, row[1 + D] / analytic - 1.0]
    };
    let rows = &run.history.reaction_rows;
    let second_half: Vec<[f64; 2]> = rows
        .iter()
        .filter(|r| r[0] >= 0.5 * end_time)
        .map(|r| errors(r))
        .collect();
    let mean = |k: usize| second_half.iter().map(|e| e[k]).sum::<f64>() / second_half.len() as f64;
    let report = run.report();
    Outcome {
        end: errors(rows.last().unwrap()),
        mean: [mean(0), mean(1)],
        min_spacing_ratio: report.min_spacing_ratio,
        drift: report.drift_relative,
    }
}

#[test]
#[ignore = "validation: 30 s in release"]
fn the_bar_family_holds_with_nothing_chosen_per_case() {
    use MaterialModel::{NeoHookean, SaintVenantKirchhoff};
    // Measured (end held/pulled, mean over the second half held/pulled, spacing, drift):
    // shipped                 +1.2/+4.4 %, +1.3/+1.2 %, 0.817, 1.3e-6
    // E × 10                  +1.7/+1.2 %, +1.2/+1.2 %, 0.817, 1.2e-6
    // ν = 0.45                +0.7/+3.8 %, +2.0/+2.1 %, 0.690, 5.0e-7
    // Saint Venant–Kirchhoff  +2.4/−1.2 %, +1.2/+1.3 %, 0.665, 2.9e-6
    // speed × 2               −0.1/+4.998 %, +1.2/+1.0 %, 0.811, 1.8e-6
    // width × 2               +0.2/+3.3 %, +1.4/+1.3 %, 0.813, 1.5e-6
    // The end value of the pulled reaction carries the ringing of the sudden start (the
    // total-Lagrangian bar rings as much: speed × 2 ends at +3.6 % with c_hg = 0.05, +4.5 %
    // with 0.5), the means do not; speed × 2 sits at the edge of the 5 %.
    let family = [
        ("shipped", bar(NeoHookean, 1e6, 0.3, 0.5, 0.1)),
        ("E × 10", bar(NeoHookean, 1e7, 0.3, 0.5, 0.1)),
        ("ν = 0.45", bar(NeoHookean, 1e6, 0.45, 0.5, 0.1)),
        (
            "Saint Venant–Kirchhoff",
            bar(SaintVenantKirchhoff, 1e6, 0.3, 0.5, 0.1),
        ),
        ("speed × 2", bar(NeoHookean, 1e6, 0.3, 1.0, 0.1)),
        ("width × 2", bar(NeoHookean, 1e6, 0.3, 0.5, 0.2)),
    ];
    for (name, bar) in family {
        holds(name, &stretch::<2>(&bar));
    }
}

fn holds(name: &str, o: &Outcome) {
    let figures = format!(
        "{name}: end {:+.5}/{:+.5}, mean {:+.5}/{:+.5}, spacing {:.3}, drift {:.2e}",
        o.end[0], o.end[1], o.mean[0], o.mean[1], o.min_spacing_ratio, o.drift
    );
    println!("{figures}");
    assert!(o.mean.iter().all(|e| e.abs() <= 0.05), "{figures}");
    assert!(o.end.iter().all(|e| e.abs() <= 0.05), "{figures}");
    assert!(o.min_spacing_ratio >= 0.5, "{figures}");
    assert!(o.drift <= 1e-5, "{figures}");
}

#[test]
#[ignore = "validation: 15 s in release"]
fn the_bar_holds_in_3d() {
    // 1 × 0.1 × 0.1 at h = 0.02 (5 particles across, 1300 in all). Measured +1.3/+2.5 % at the
    // end, +1.9/+2.2 % as means, spacing 0.877, drift 5.0e-7.
    let bar = StretchedBar {
        spacing: 0.02,
        ..bar(MaterialModel::NeoHookean, 1e6, 0.3, 0.5, 0.1)
    };
    holds("3D", &stretch::<3>(&bar));
}

#[test]
#[ignore = "validation: 25 s in release"]
fn the_bar_holds_on_a_finer_cloud() {
    // Measured −1.4/+3.1 % at the end, +0.8/+0.7 % as means, spacing 0.816, drift 7.6e-7.
    let bar = StretchedBar {
        spacing: 0.005,
        ..bar(MaterialModel::NeoHookean, 1e6, 0.3, 0.5, 0.1)
    };
    holds("h = 0.005", &stretch::<2>(&bar));
}
