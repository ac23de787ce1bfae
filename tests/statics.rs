//! The static solver end to end against outside references (`docs/validation.md`): patch tests
//! (exact with a compatible gradient, visibly wrong without), manufactured Poisson convergence
//! rates, the plate with a hole against Peterson's handbook value, ill-posed cases refused.

mod common;

use common::{nodal, run_case, run_summary, stderr};

const PATCH_CASES: [&str; 7] = [
    "cases/patch_diffusion_2d.toml",
    "cases/patch_diffusion_2d_embedded.toml",
    "cases/patch_elasticity_2d.toml",
    "cases/patch_elasticity_2d_embedded.toml",
    "cases/patch_elasticity_2d_crack.toml",
    "cases/patch_elasticity_3d.toml",
    "cases/patch_elasticity_3d_embedded.toml",
];

fn metric(s: &serde_json::Value, name: &str) -> f64 {
    s["metrics"][name]
        .as_f64()
        .unwrap_or_else(|| panic!("metric {name}"))
}

fn study(s: &serde_json::Value, name: &str) -> Vec<f64> {
    s["study"][name]
        .as_array()
        .unwrap_or_else(|| panic!("study column {name}"))
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn patch_tests_are_exact_when_corrected_and_wrong_when_not() {
    for case in PATCH_CASES {
        let corrected = run_summary(case, &[]);
        let error = metric(&corrected, "error_max_rel");
        assert!(error <= 1e-9, "{case}: corrected max error {error:.3e}");
        assert!(metric(&corrected, "residual_rel") <= 1e-10, "{case}");
        let plain = run_summary(case, &["--set", "operators.correction=none"]);
        let error = metric(&plain, "error_max_rel");
        assert!(error >= 1e-2, "{case}: uncorrected max error {error:.3e}");
    }
}

/// MLS2 (exact on quadratics, not compatible before the correction) passes the elasticity patch
/// tests once corrected, as the linear gradients do: measured 1.7e-14 (2D), 4.3e-14 (3D),
/// 5.1e-14 (embedded), 2.3e-12 (across a crack).
#[test]
fn the_quadratic_gradient_passes_the_patch_tests_when_corrected() {
    for case in PATCH_CASES.iter().filter(|c| c.contains("elasticity")) {
        let corrected = run_summary(case, &["--set", "operators.gradient=mls2"]);
        let error = metric(&corrected, "error_max_rel");
        assert!(error <= 1e-9, "{case}: corrected max error {error:.3e}");
    }
}

/// The embedded patch tests on graded lattices (2D: spacing `h/4` on the line `x = 0.5`, growing
/// to `h` at `|x − 0.5| = 3/8`; 3D: `h/2` there, growing to `h`): per-node supports `H_i`, pair
/// supports `(H_i + H_j)/2`, per-node Voronoi reach and pair radii keep the corrected operators
/// exact (measured 4e-14, 6e-14, 1e-12), and without the correction the error is 19 %, 20 %
/// and 410 %.
#[test]
fn graded_patch_tests_are_exact_when_corrected_and_wrong_when_not() {
    for (case, grading, nodes) in [
        (
            "cases/patch_diffusion_2d_embedded.toml",
            "min(1, 0.25 + 2*abs(x - 0.5))",
            926.0,
        ),
        (
            "cases/patch_elasticity_2d_embedded.toml",
            "min(1, 0.25 + 2*abs(x - 0.5))",
            926.0,
        ),
        (
            "cases/patch_elasticity_3d_embedded.toml",
            "min(1, 0.5 + abs(x - 0.5))",
            912.0,
        ),
    ] {
        let grading = format!("cloud.grading={grading:?}");
        let graded = ["--set", "cloud.layout=lattice", "--set", &grading];
        let corrected = run_summary(case, &graded);
        assert_eq!(metric(&corrected, "nodes"), nodes, "{case}");
        let error = metric(&corrected, "error_max_rel");
        assert!(error <= 1e-9, "{case}: corrected max error {error:.3e}");
        let mut plain_args = graded.to_vec();
        plain_args.extend(["--set", "operators.correction=none"]);
        let plain = run_summary(case, &plain_args);
        let error = metric(&plain, "error_max_rel");
        assert!(error >= 1e-2, "{case}: uncorrected max error {error:.3e}");
    }
}

/// `docs/validation.md`: corrected L2 rate ≥ 1.7 and H1 rate ≥ 0.85; uncorrected error > 30 % at the
/// finest spacing or L2 rate < 0.8.
#[test]
fn poisson_converges_optimally_only_when_corrected() {
    for case in [
        "cases/poisson_square.toml",
        "cases/poisson_disk_embedded.toml",
    ] {
        let corrected = run_summary(case, &[]);
        let l2 = corrected["study"]["rate_error_l2_rel"].as_f64().unwrap();
        let h1 = corrected["study"]["rate_error_h1_rel"].as_f64().unwrap();
        assert!(l2 >= 1.7, "{case}: corrected L2 rate {l2}");
        assert!(h1 >= 0.85, "{case}: corrected H1 rate {h1}");
        let plain = run_summary(case, &["--set", "operators.correction=none"]);
        let rate = plain["study"]["rate_error_l2_rel"].as_f64().unwrap();
        let finest = *study(&plain, "error_l2_rel").last().unwrap();
        assert!(
            finest > 0.3 || rate < 0.8,
            "{case}: uncorrected finest error {finest}, rate {rate}"
        );
    }
}

/// Peterson's fit for a finite plate with `d/W = 0.2`: `K_tn = 3 − 3.13t + 3.66t² − 1.53t³`,
/// `K_tg = K_tn / (1 − t)`.
fn peterson_gross(t: f64) -> f64 {
    (3.0 - 3.13 * t + 3.66 * t * t - 1.53 * t * t * t) / (1.0 - t)
}

/// The issue's acceptance point: `cases/plate_with_hole.toml`, a lattice graded as
/// `h(r) = r/16` from the hole (`h_min = R/16`) to the far-field `0.05`, has at most 1300 nodes
/// (967) and `K_tg` within 2.3 % of Peterson's 3.135 (measured 3.0845, −1.6 %). The uniform
/// cloud of 1187 nodes gives 1.957 (−38 %). The margin is not large: other gradings of the same
/// budget scatter by several per cent (see the case file), so this checks the case as given.
#[test]
fn plate_with_hole_graded_meets_the_issue_budget() {
    let reference = peterson_gross(0.2);
    let s = run_summary("cases/plate_with_hole.toml", &[]);
    let nodes = metric(&s, "nodes");
    assert!(nodes <= 1300.0, "{nodes} nodes");
    let k = metric(&s, "stress_concentration");
    assert!(
        (k / reference - 1.0).abs() <= 0.023,
        "K = {k} with {nodes} nodes"
    );
    let uniform = run_summary("cases/plate_with_hole.toml", &UNIFORM_1187);
    assert_eq!(metric(&uniform, "nodes"), 1187.0);
    let k = metric(&uniform, "stress_concentration");
    assert!((k / reference - 1.0).abs() > 0.3, "uniform K = {k}");
}

/// The lattice of the same case at `h = 0.025` (1187 nodes), through the graded path with `g = 1`
/// (K = 1.957, equal to the uniform path to 1e-12).
const UNIFORM_1187: [&str; 4] = [
    "--set",
    "cloud.spacing=0.025",
    "--set",
    r#"cloud.grading="1""#,
];

/// The plate with a hole converges: the error against the converged FE value for this geometry
/// (3.1525, curved P2 on 2.6e5 nodes, `docs/validation.md`) falls at every refinement of the graded
/// cloud (the grading of `plate_with_hole.toml` at every spacing, 236 to 63k nodes), and the
/// finest run is within 1 % of Peterson's handbook fit (3.135). Heavy: run with
/// `cargo test --release --test statics -- --ignored`.
#[test]
#[ignore = "heavy: 63k nodes, run in release"]
fn plate_with_hole_converges_to_the_handbook_value() {
    let reference = peterson_gross(0.2);
    assert!((reference - 3.135).abs() < 1e-3);
    let s = run_summary("cases/plate_with_hole_study.toml", &[]);
    let k = study(&s, "stress_concentration");
    let converged_fe = 3.1525;
    let errors: Vec<f64> = k.iter().map(|k| (k / converged_fe - 1.0).abs()).collect();
    assert!(
        errors.windows(2).all(|w| w[1] < w[0]),
        "errors do not fall: {errors:?} (K = {k:?})"
    );
    let finest = *k.last().unwrap();
    assert!((finest / reference - 1.0).abs() <= 0.01, "K = {k:?}");
}

#[test]
fn ill_posed_conditions_are_refused_with_exit_2() {
    for (case, set) in [
        (
            "cases/patch_diffusion_2d.toml",
            r#"boundary_conditions=[{region="all", type="neumann", value="exact"}]"#,
        ),
        (
            "cases/patch_elasticity_2d.toml",
            r#"boundary_conditions=[{region="left", type="displacement", value=["exact", "free"]}, {region="all", type="traction", value="exact"}]"#,
        ),
    ] {
        let (o, _out, dir) = run_case(case, &["--set", set]);
        assert_eq!(o.status.code(), Some(2), "{case}: {}", stderr(&o));
        assert!(stderr(&o).contains("boundary_conditions"), "{}", stderr(&o));
        assert!(!dir.exists(), "{case}: output written");
    }
}

#[test]
fn bad_static_keys_name_the_key() {
    for (set, key) in [
        ("diffusion.source=\"sin(q)\"", "diffusion.source"),
        ("diffusion.conductivity=-1", "diffusion.conductivity"),
        (
            r#"boundary_conditions=[{region="nowhere", type="dirichlet", value=0}]"#,
            "boundary_conditions[0].region",
        ),
        (
            r#"boundary_conditions=[{region="all", type="traction", value=0}]"#,
            "boundary_conditions[0].type",
        ),
        ("solver.nitsche_penalty=0", "solver.nitsche_penalty"),
    ] {
        let o = nodal(&["check", "cases/patch_diffusion_2d.toml", "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains(key), "{set}: {}", stderr(&o));
    }
}
