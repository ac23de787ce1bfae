//! Validation of cracks and the θ method against Tada's centre-crack factor (docs/validation.md,
//! "centre crack"), by running `cases/centre_crack.toml` through the binary.

mod common;

use common::run_summary;

/// Tada's finite-width factor `F(α) = (1 − 0.025α² + 0.06α⁴) √sec(πα/2)`, `α = 2a/W`.
fn tada(alpha: f64) -> f64 {
    (1.0 - 0.025 * alpha.powi(2) + 0.06 * alpha.powi(4))
        * (1.0 / (std::f64::consts::FRAC_PI_2 * alpha).cos()).sqrt()
}

#[test]
fn centre_crack_sif_converges_to_tada() {
    let summary = run_summary("cases/centre_crack.toml", &[]);
    let study = &summary["study"];
    let values: Vec<f64> = study["sif_normalized"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let reference = tada(0.2);
    assert!((reference - 1.0245).abs() < 5e-5, "{reference}");
    let errors: Vec<f64> = values.iter().map(|k| (k / reference - 1.0).abs()).collect();
    assert_eq!(errors.len(), 3, "{values:?}");
    // Acceptance: within 3 % at the finest spacing, the error falling under refinement.
    assert!(errors[2] <= 0.03, "finest: {values:?} against {reference}");
    assert!(
        errors[0] > errors[1] && errors[1] > errors[2],
        "not decreasing: {errors:?}"
    );
    // The support is statically determinate and the loads balance: no reaction.
    for key in ["reaction_anchor_left_y", "reaction_anchor_right_y"] {
        for r in study[key].as_array().unwrap() {
            assert!(r.as_f64().unwrap().abs() < 1e-10, "{key}: {r}");
        }
    }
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
