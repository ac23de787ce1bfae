//! Probes of the stress, the von Mises stress and the Jacobian (issue 16): the columns of
//! `probes.csv` and the metrics of the chosen signal.

mod common;

use common::{read_json, run_case, stderr};

/// The oscillating plate with a von Mises probe at the clamped root, a shear-stress probe on
/// the axis and a Jacobian probe at the tip: every probe writes its stress columns, von Mises
/// and `J`; the von Mises column is `√(½[(σxx−σyy)² + (σyy−σzz)² + (σzz−σxx)²] + 3σxy²)` of the
/// stress columns beside it; the metrics of each chosen signal bound its column (they see every
/// step, the table a row every few).
#[test]
fn probes_read_the_stress_the_von_mises_stress_and_the_jacobian() {
    let probes = "probes=[\
        {name=\"root\", position=[0.0, -0.009], quantity=\"von_mises\"}, \
        {name=\"shear\", position=[0.0, 0.0], quantity=\"stress\", component=\"xy\"}, \
        {name=\"tip\", position=[0.2, 0.0], quantity=\"jacobian\"}, \
        {name=\"deflection\", position=[0.2, 0.0], component=\"y\"}]";
    let (o, _out, dir) = run_case(
        "cases/oscillating_plate.toml",
        &[
            "--set",
            "dynamics.end_time=0.05",
            "--set",
            "dynamics.frames=1",
            "--set",
            probes,
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 10);
    let column = |name: &str| {
        let k = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"));
        rows.iter().map(|r| r[k]).collect::<Vec<f64>>()
    };
    for p in ["root", "shear", "tip"] {
        let s = |c: &str| column(&format!("{p}_stress_{c}"));
        let (xx, yy, zz, xy) = (s("xx"), s("yy"), s("zz"), s("xy"));
        for (k, vm) in column(&format!("{p}_von_mises")).iter().enumerate() {
            let want = (0.5
                * ((xx[k] - yy[k]).powi(2) + (yy[k] - zz[k]).powi(2) + (zz[k] - xx[k]).powi(2))
                + 3.0 * xy[k].powi(2))
            .sqrt();
            assert!(
                (vm - want).abs() <= 1e-9 * want.max(1.0),
                "{p} row {k}: {vm} vs {want}"
            );
        }
    }
    let m = &read_json(&dir.join("summary.json"))["metrics"];
    let get = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("no {k}"));
    let bounds = |values: Vec<f64>, name: &str| {
        let (lo, hi) = (
            get(&format!("probe_{name}_min")),
            get(&format!("probe_{name}_max")),
        );
        assert!(
            values.iter().all(|v| (lo..=hi).contains(v)),
            "{name}: [{lo}, {hi}]"
        );
        (lo, hi)
    };
    let (_, root_max) = bounds(column("root_von_mises"), "root");
    // The root bends: its stress is a sizeable fraction of E = 2e6 times the strain there.
    assert!(root_max > 1e3, "{root_max}");
    bounds(column("shear_stress_xy"), "shear");
    let (j_lo, j_hi) = bounds(column("tip_jacobian"), "tip");
    assert!(j_lo > 0.99 && j_hi < 1.01, "[{j_lo}, {j_hi}]");
    // The last value of a probe (of the last step, which need not be a table row), and for a
    // displacement probe the particle's coordinate along its component at the end, `X_c + u_c`.
    let tip = get("probe_tip_final");
    assert!((j_lo..=j_hi).contains(&tip), "{tip}");
    assert!(m.get("probe_tip_final_coordinate").is_none(), "{m}");
    let (lo, hi) = bounds(column("deflection_uy"), "deflection");
    let deflection = get("probe_deflection_final");
    assert!(
        (lo..=hi).contains(&deflection) && hi - lo > 1e-4,
        "{deflection} in [{lo}, {hi}]"
    );
    assert_eq!(
        get("probe_deflection_final_coordinate"),
        get("probe_deflection_position_y") + deflection
    );
}

/// A stress probe needs a stress component, a scalar probe takes none: exit 2 naming
/// `probes[k].component`, nothing written.
#[test]
fn a_probe_component_that_does_not_fit_its_quantity_is_named() {
    for (set, said) in [
        (
            "{name=\"s\", position=[0.0, 0.0], quantity=\"stress\", component=\"x\"}",
            "\"x\" is not one of",
        ),
        (
            "{name=\"s\", position=[0.0, 0.0], quantity=\"stress\"}",
            "is required",
        ),
        (
            "{name=\"j\", position=[0.0, 0.0], quantity=\"jacobian\", component=\"x\"}",
            "leave it out",
        ),
    ] {
        let set = format!("probes=[{set}]");
        let (o, _out, dir) = run_case("cases/oscillating_plate.toml", &["--set", &set]);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{set}: {message}");
        assert!(
            message.contains("probes[0].component") && message.contains(said),
            "{message}"
        );
        assert!(!dir.exists());
    }
}
