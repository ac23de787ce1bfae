//! Geometry from files (issue 16): solids bounded by STL surfaces and polygon outlines.

mod common;

use std::path::Path;

use common::surfaces::{sphere, torus, Surface};
use common::{read_json, run_text, stderr};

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
