//! Validation of cracks and the θ method against Tada's centre-crack factor (docs/validation.md,
//! "centre crack"), by running `cases/centre_crack.toml` through the binary.

mod common;

use common::run_summary;

/// Tada's finite-width factor `F(α) = (1 − 0.025α² + 0.06α⁴) √sec(πα/2)`, `α = 2a/W`.
fn tada(alpha: f64) -> f64 {
    (1.0 - 0.025 * alpha.powi(2) + 0.06 * alpha.powi(4))
        * (1.0 / (std::f64::consts::FRAC_PI_2 * alpha).cos()).sqrt()
}

/// `sif_normalized` of a study and its extrapolation to `h → 0`.
fn study_sif(summary: &serde_json::Value) -> (Vec<f64>, f64) {
    let study = &summary["study"];
    let values = study["sif_normalized"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let limit = study["extrapolated_sif_normalized"]
        .as_f64()
        .expect("the study extrapolates K_I");
    (values, limit)
}

/// Measured errors against Tada at `h` = 0.02, 0.01, 0.005: +8.4 %, +4.0 %, +1.8 % for
/// `α = 0.2`, +7.5 %, +3.2 %, +1.3 % for `α = 0.4`; extrapolated −0.6 % and −0.2 %.
fn assert_converges_to_tada(values: &[f64], limit: f64, alpha: f64) {
    let reference = tada(alpha);
    let errors: Vec<f64> = values.iter().map(|k| k / reference - 1.0).collect();
    assert_eq!(errors.len(), 3, "{values:?}");
    // From above, the error falling at every refinement, within 2 % at h = 0.005.
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2] && errors[2] > 0.0,
        "not monotone from above: {errors:?}"
    );
    assert!(errors[2] <= 0.02, "finest: {values:?} against {reference}");
    // The extrapolation within 1 %, and on the right side of the finest run.
    assert!(
        (limit / reference - 1.0).abs() <= 0.01,
        "{limit} against {reference}"
    );
    assert!(limit < values[2]);
}

/// The shipped centre crack `2a/W = 0.2` (16 s in release at h = 0.005).
#[test]
#[ignore = "a study down to h = 0.005 (8e4 nodes): run in release"]
fn centre_crack_sif_converges_to_tada() {
    let reference = tada(0.2);
    assert!((reference - 1.0245).abs() < 5e-5, "{reference}");
    let summary = run_summary("cases/centre_crack.toml", &[]);
    let (values, limit) = study_sif(&summary);
    assert_converges_to_tada(&values, limit, 0.2);
    // The support is statically determinate and the loads balance: no reaction.
    let study = &summary["study"];
    for key in ["reaction_anchor_left_y", "reaction_anchor_right_y"] {
        for r in study[key].as_array().unwrap() {
            assert!(r.as_f64().unwrap().abs() < 1e-10, "{key}: {r}");
        }
    }
}

/// A crack twice as long, `2a/W = 0.4` (Tada 1.1090), the same ring around its tip at 0.2.
#[test]
#[ignore = "a study down to h = 0.005 (8e4 nodes): run in release"]
fn a_longer_centre_crack_converges_to_tada() {
    let reference = (std::f64::consts::PI * 0.2).sqrt().to_string();
    let summary = run_summary(
        "cases/centre_crack.toml",
        &[
            "--set",
            "cracks=[{start=[-0.2,0.0],end=[0.2,0.0]}]",
            "--set",
            "elasticity.sif.tip=[0.2,0.0]",
            "--set",
            &format!("elasticity.sif.reference={reference}"),
        ],
    );
    let (values, limit) = study_sif(&summary);
    assert_converges_to_tada(&values, limit, 0.4);
}

/// The tip alone (`cases/crack_tip_williams.toml`): Williams' field on the outer edges, `K_I = 1`
/// exactly. Measured 1.073, 1.055, 1.041 at h = 0.025, 0.0125, 0.00625 (the exact correction's
/// change to the gradient near the tip, `docs/theory.md` §7) and, without the correction, 0.975,
/// 0.989, 0.996.
#[test]
#[ignore = "three solves up to 2.6e4 nodes: run in release"]
fn the_tip_of_a_williams_field_converges_to_its_k() {
    let summary = run_summary("cases/crack_tip_williams.toml", &[]);
    let (values, _) = study_sif(&summary);
    assert!(values[0] > values[1] && values[1] > values[2], "{values:?}");
    assert!((values[2] - 1.0).abs() < 0.045, "{values:?}");
    let summary = run_summary(
        "cases/crack_tip_williams.toml",
        &["--set", "operators.correction=none"],
    );
    let (values, _) = study_sif(&summary);
    assert!(values[0] < values[1] && values[1] < values[2], "{values:?}");
    assert!((values[2] - 1.0).abs() < 0.005, "{values:?}");
}

/// The same crack with partition-of-unity volumes and their dual gradient
/// (`cases/centre_crack_volumes.toml`): within 3 % at the finest spacing and the error falling
/// at every refinement (measured 15.5 %, 6.0 %, 2.8 %). About a minute in release.
#[test]
#[ignore = "partition-of-unity volumes at 2e4 nodes: run in release"]
fn centre_crack_with_partition_volumes_converges_to_tada() {
    let summary = run_summary("cases/centre_crack_volumes.toml", &[]);
    let errors: Vec<f64> = summary["study"]["sif_normalized"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| (k.as_f64().unwrap() / tada(0.2) - 1.0).abs())
        .collect();
    println!("errors against Tada: {errors:?}");
    assert_eq!(errors.len(), 3);
    assert!(errors[2] <= 0.03, "finest: {errors:?}");
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "not decreasing: {errors:?}"
    );
}
