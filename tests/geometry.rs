//! Geometry from files (issue 16): solids bounded by STL surfaces and polygon outlines; the
//! resolution check of the thinnest section.

mod common;

use std::path::Path;

use common::surfaces::{sphere, torus, Surface};
use common::{nodal, read_json, run_summary, run_text, stderr};

/// An operators case on the embedded lattice filling the solid of `stl` at spacing `h`.
fn fill_case(stl: &Path, h: f64, extra: &str) -> String {
    format!(
        r#"
[case]
name = "stl_fill"
problem = "operators"
dimension = 3

[domain]
shape = "mesh"
file = {stl:?}
{extra}

[cloud]
spacing = {h}
layout = "lattice"
boundary = "embedded"

[operators]
gradient = "rsph1"
volumes = "voronoi"
correction = "none"
"#
    )
}

/// The Voronoi volumes of an embedded cloud in the solid of a sphere, a torus (a hole through
/// it) and the shipped bracket (two bolt holes) add up to the volume the surface encloses,
/// within 1 %.
#[test]
fn an_stl_solid_is_filled_to_its_enclosed_volume() {
    let dir = tempfile::tempdir().unwrap();
    let solids: [(&str, Surface, f64); 2] = [
        ("sphere", sphere([0.1, -0.2, 0.3], 0.5, 4), 0.05),
        ("torus", torus([0.0, 0.0, 0.0], 0.6, 0.25, 96, 48), 0.04),
    ];
    for (name, surface, h) in solids {
        let path = dir.path().join(format!("{name}.stl"));
        surface.write_stl(&path);
        let (o, _out, run) = run_text(&fill_case(&path, h, ""), &[]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let m = &read_json(&run.join("summary.json"))["metrics"];
        let sum = m["volume_sum"].as_f64().unwrap();
        let enclosed = surface.volume();
        let gap = sum / enclosed - 1.0;
        eprintln!(
            "{name}: {} triangles, {} nodes, Σ V_i = {sum}, enclosed {enclosed}, gap {gap:+.2e}",
            surface.triangles.len(),
            m["nodes"],
        );
        assert!(
            gap.abs() < 0.01,
            "{name}: Σ V_i = {sum}, enclosed {enclosed}"
        );
    }
}

/// A fitted cloud works on an STL solid too: the jittered lattice of the sphere with nodes
/// projected onto its triangles (measured: 1 322 of 4 915 on the surface), Voronoi volumes
/// summing to the enclosed volume (+2.1e-4), and the exact correction making RSPH1 compatible
/// to round-off (4.4e-13).
#[test]
fn a_fitted_cloud_fills_an_stl_solid() {
    let dir = tempfile::tempdir().unwrap();
    let surface = sphere([0.1, -0.2, 0.3], 0.5, 4);
    let path = dir.path().join("sphere.stl");
    surface.write_stl(&path);
    let case = fill_case(&path, 0.05, "")
        .replace(
            "layout = \"lattice\"",
            "layout = \"jittered\"\njitter = 0.2",
        )
        .replace("boundary = \"embedded\"", "boundary = \"fitted\"")
        .replace("correction = \"none\"", "correction = \"exact\"");
    let (o, _out, run) = run_text(&case, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = &read_json(&run.join("summary.json"))["metrics"];
    let get = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("no {k}"));
    assert!(get("boundary_nodes") > 0.2 * get("nodes"), "{m}");
    let gap = get("volume_sum") / surface.volume() - 1.0;
    assert!(gap.abs() < 0.01, "gap {gap}");
    assert!(get("compat_error_l2") < 1e-10, "{}", get("compat_error_l2"));
}

/// The shipped bracket (`cases/geometry/bracket.stl`, millimetres): its embedded cloud at
/// 1.5 mm sums to the volume its triangles enclose.
#[test]
fn the_bracket_is_filled_to_its_enclosed_volume() {
    let stl = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/geometry/bracket.stl");
    let surface = read_binary_stl(&stl).mapped(0.001);
    let (o, _out, run) = run_text(&fill_case(&stl, 0.0015, "units = \"mm\""), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sum = read_json(&run.join("summary.json"))["metrics"]["volume_sum"]
        .as_f64()
        .unwrap();
    let enclosed = surface.volume();
    eprintln!(
        "bracket: Σ V_i = {sum}, enclosed {enclosed}, gap {:+.2e}",
        sum / enclosed - 1.0
    );
    assert!(
        (sum / enclosed - 1.0).abs() < 0.01,
        "Σ V_i = {sum}, enclosed {enclosed}"
    );
}

/// A binary STL read here, independently of nodal's reader: 80-byte header, a count, then
/// 50 bytes per triangle (normal, three vertices, attribute), vertices not shared.
fn read_binary_stl(path: &Path) -> Surface {
    let bytes = std::fs::read(path).unwrap();
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as f64;
    let mut vertices = Vec::with_capacity(3 * count);
    for t in 0..count {
        let base = 84 + 50 * t + 12;
        for v in 0..3 {
            let at = base + 12 * v;
            vertices.push([f(at), f(at + 4), f(at + 8)]);
        }
    }
    Surface {
        triangles: (0..count).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        vertices,
    }
}

/// A surface file placed by `units`, `scale`, `rotation` and `translation` fills exactly as the
/// same surface written already placed: `x ↦ R(axis, θ)(units · scale · x) + t`, with `R`
/// computed here by Rodrigues' formula.
#[test]
fn a_surface_is_placed_by_units_scale_rotation_and_translation() {
    let dir = tempfile::tempdir().unwrap();
    let drawn = torus([0.0, 0.0, 0.0], 300.0, 120.0, 48, 24); // millimetres
    let (axis, degrees, scale, t) = ([1.0_f64, 1.0, 0.0], 50.0_f64, 2.0, [0.3, -0.1, 0.2]);
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let k = axis.map(|a| a / n);
    let (c, s) = (degrees.to_radians().cos(), degrees.to_radians().sin());
    let place = |x: [f64; 3]| {
        let v = x.map(|a| a * 0.001 * scale);
        let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        let kxv = [
            k[1] * v[2] - k[2] * v[1],
            k[2] * v[0] - k[0] * v[2],
            k[0] * v[1] - k[1] * v[0],
        ];
        [0, 1, 2].map(|i| v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c) + t[i])
    };
    let placed = Surface {
        vertices: drawn.vertices.iter().map(|&x| place(x)).collect(),
        triangles: drawn.triangles.clone(),
    };
    let (raw, ready) = (dir.path().join("drawn.stl"), dir.path().join("placed.stl"));
    drawn.write_stl(&raw);
    placed.write_stl(&ready);
    let placement = format!(
        "units = \"mm\"\nscale = {scale}\nrotation = {{ axis = {axis:?}, degrees = {degrees} }}\ntranslation = {t:?}"
    );
    let metrics = |stl: &Path, extra: &str| {
        let (o, _out, run) = run_text(&fill_case(stl, 0.05, extra), &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        read_json(&run.join("summary.json"))["metrics"].clone()
    };
    let (a, b) = (metrics(&raw, &placement), metrics(&ready, ""));
    assert_eq!(a["nodes"], b["nodes"]);
    let (va, vb) = (
        a["volume_sum"].as_f64().unwrap(),
        b["volume_sum"].as_f64().unwrap(),
    );
    assert!((va / vb - 1.0).abs() < 1e-6, "{va} vs {vb}");
    assert!((vb / placed.volume() - 1.0).abs() < 0.01);
}

/// A surface that bounds no solid is refused with exit 2 before anything is written, naming
/// the key, the file and the first bad edge; so are a mesh in 2D and a bad placement.
#[test]
fn a_surface_that_bounds_no_solid_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut open = sphere([0.0; 3], 0.5, 2);
    open.triangles.remove(7);
    let mut flipped = sphere([0.0; 3], 0.5, 2);
    flipped.triangles[3].swap(0, 1);
    let mut inward = sphere([0.0; 3], 0.5, 2);
    inward.triangles.iter_mut().for_each(|t| t.swap(0, 1));
    let good = dir.path().join("good.stl");
    sphere([0.0; 3], 0.5, 2).write_stl(&good);
    let cases = [
        ("open", open, "", "is not closed: edge"),
        ("flipped", flipped, "", "is not consistently oriented"),
        ("inward", inward, "", "faces inward"),
    ];
    for (name, surface, extra, expected) in cases {
        let path = dir.path().join(format!("{name}.stl"));
        surface.write_stl(&path);
        expect_refusal(
            &fill_case(&path, 0.1, extra),
            &["domain.file", name, expected],
        );
    }
    expect_refusal(
        &fill_case(&good, 0.1, "scale = -1.0"),
        &["domain.scale", "-1"],
    );
    expect_refusal(
        &fill_case(
            &good,
            0.1,
            "rotation = { axis = [0.0, 0.0, 0.0], degrees = 30.0 }",
        ),
        &["domain.rotation", "non-zero axis"],
    );
    expect_refusal(
        &fill_case(&dir.path().join("none.stl"), 0.1, ""),
        &["domain.file", "none.stl", "cannot read"],
    );
    let flat = fill_case(&good, 0.1, "").replace("dimension = 3", "dimension = 2");
    expect_refusal(&flat, &["domain", "3D solid", "polygon"]);
}

/// `nodal check` on `case` exits with 2, its message holding every one of `words`, and
/// `nodal run` writes nothing.
fn expect_refusal(case: &str, words: &[&str]) {
    let (o, _out, run) = run_text(case, &[]);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    for w in words {
        assert!(message.contains(w), "{w:?} not in {message}");
    }
    assert!(!run.exists(), "wrote {}", run.display());
}

/// A 2D outline from a CSV file (a header, commas or blanks, comments) is the polygon it lists;
/// a line that is not two numbers is refused naming the file and the line.
#[test]
fn a_polygon_outline_is_read_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let outline = dir.path().join("outline.csv");
    std::fs::write(
        &outline,
        "x, y\n0, 0\n2.0, 0.0  # corner\n2 1\n\n1, 1.5\n0, 1\n",
    )
    .unwrap();
    let case = |file: &Path| {
        format!(
            r#"
[case]
name = "outline"
problem = "operators"
dimension = 2

[domain]
shape = "polygon"
file = {file:?}

[cloud]
spacing = 0.02
boundary = "embedded"

[operators]
gradient = "rsph1"
volumes = "voronoi"
correction = "none"
"#
        )
    };
    let (o, _out, run) = run_text(&case(&outline), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sum = read_json(&run.join("summary.json"))["metrics"]["volume_sum"]
        .as_f64()
        .unwrap();
    // 2 × 1 rectangle and a triangle of base 2, height 0.5.
    assert!((sum / 2.5 - 1.0).abs() < 0.01, "Σ V_i = {sum}");
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "0, 0\n1, 0\n1, 1, 3\n").unwrap();
    expect_refusal(&case(&bad), &["domain.file", "bad.csv", "line 3"]);
}

/// The shipped STL bracket runs explicit dynamics end to end: bolted through its holes and
/// struck by a 200 g shock along z, it keeps its energy balance and sags at its tip by about
/// twice the static Euler–Bernoulli deflection of a cantilever of the same section,
/// `δ = ρ g L⁴ · 12 / (8 E t²)` with `L` from the bolt rings to the tip (49.5 mm) and `t` = 16 mm
/// (a suddenly applied load overshoots to twice its static deflection). The beam is short
/// (`L/t` ≈ 3, so shear adds to the sag) and the part has holes and a round end: the check is
/// an order of magnitude, ±30 %, not a validation.
#[test]
#[ignore = "release: the STL bracket case end to end (10 s)"]
fn the_stl_bracket_runs_explicit_dynamics_end_to_end() {
    let s = run_summary("cases/bracket_stl.toml", &[]);
    let m = &s["metrics"];
    let get = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("no {k}"));
    assert_eq!(get("bodies"), 1.0);
    assert!(
        get("energy_drift_rel") < 1e-4,
        "{}",
        get("energy_drift_rel")
    );
    assert!(get("min_spacing_ratio") > 0.99);
    let (rho, g, length, e, t) = (2700.0, 1962.0, 0.0495_f64, 7.0e10, 0.016_f64);
    let overshoot = 2.0 * rho * g * length.powi(4) * 12.0 / (8.0 * e * t * t);
    let sag = -get("probe_tip_min");
    eprintln!("bracket: tip sag {sag:.3e} m, twice the beam's static sag {overshoot:.3e} m");
    assert!(
        (sag / overshoot - 1.0).abs() < 0.3,
        "sag {sag}, beam {overshoot}"
    );
    assert!(get("reaction_bolts_z") > 0.0);
}

/// A cantilever with few particles through its thickness warns before the run, saying how
/// many and the error measured on the clamped plate with the case's gradient; ten across only
/// says the count, and so does five across with MLS2. In 3D too: the oscillating plate's
/// cross-section extruded 0.02 deep, 5 across.
#[test]
fn a_thin_section_warns_before_the_run() {
    for (spacing, warns, across) in [
        ("0.004", true, "5.0 particles across"),
        ("0.002", false, "10.0 particles across"),
    ] {
        let o = nodal(&[
            "check",
            "cases/oscillating_plate.toml",
            "--set",
            &format!("cloud.spacing={spacing}"),
        ]);
        let said = stderr(&o);
        assert!(o.status.success(), "{said}");
        assert!(said.contains(across), "{spacing}: {said}");
        assert_eq!(
            said.contains("warning: the thinnest free section"),
            warns,
            "{said}"
        );
        if warns {
            assert!(said.contains("+16.5 % at 5 across"), "{said}");
            assert!(said.contains("operators.gradient = \"mls2\""), "{said}");
        }
    }
    // MLS2 bends within 5 % from 4 across: it warns at 3, with its own measurements.
    for (spacing, warns) in [("0.004", false), ("0.006666666666666667", true)] {
        let o = nodal(&[
            "check",
            "cases/oscillating_plate.toml",
            "--set",
            &format!("cloud.spacing={spacing}"),
            "--set",
            "operators.gradient=mls2",
            "--set",
            "probes=[]",
        ]);
        let said = stderr(&o);
        assert!(o.status.success(), "{said}");
        assert_eq!(
            said.contains("warning: the thinnest free section"),
            warns,
            "mls2 at {spacing}: {said}"
        );
        if warns {
            assert!(
                said.contains("corrected MLS2") && said.contains("+9.9 % at 3 across"),
                "{said}"
            );
        }
    }
    let text = std::fs::read_to_string("cases/oscillating_plate.toml")
        .unwrap()
        .replace("dimension = 2", "dimension = 3")
        .replace("min = [-0.06, -0.01]", "min = [-0.06, -0.01, -0.01]")
        .replace("max = [0.2, 0.01]", "max = [0.2, 0.01, 0.01]")
        .replace("min = [-1.0, -1.0]", "min = [-1.0, -1.0, -1.0]")
        .replace("max = [0.0, 1.0]", "max = [0.0, 1.0, 1.0]")
        .replace("position = [0.2, 0.0]", "position = [0.2, 0.0, 0.0]")
        .replace("spacing = 0.002", "spacing = 0.004");
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("cantilever_3d.toml");
    std::fs::write(&case, text).unwrap();
    let o = nodal(&["check", case.to_str().unwrap()]);
    let said = stderr(&o);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("warning: the thinnest free section is 2.000e-2 thick, 5.0 particles across"),
        "{said}"
    );
}
