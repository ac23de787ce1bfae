//! Messages a user can read (issue 15): numbers in their shortest form, no parser or type
//! internals, no huge value echoed back, the index of the entry at fault; and point-file and
//! crack checks that name the input.

mod common;

use common::{nodal, stderr};

/// `nodal check CASE --set SET`: its exit status and message.
fn check(case: &str, set: &str) -> (Option<i32>, String) {
    let o = nodal(&["check", case, "-q", "--set", set]);
    (o.status.code(), stderr(&o))
}

#[test]
fn messages_say_numbers_briefly_and_leak_no_internals() {
    let long_name = format!("case.name=\"{} !\"", "a".repeat(100_000));
    let cases = [
        (
            "cases/poisson_square.toml",
            "diffusion.conductivity=-1e300",
            "got -1e300",
        ),
        (
            "cases/poisson_square.toml",
            r#"boundary_conditions=[{region="left", type="dirichlet", value={a=1}}]"#,
            "expected a value (a number, or a string",
        ),
        ("cases/poisson_square.toml", "case=5", "expected a table"),
        (
            "cases/centre_crack.toml",
            "cracks=[{start=[0.0, 0.0], end=[0.0, 0.0]}]",
            "cracks[0].end: must differ from cracks[0].start",
        ),
        (
            "cases/centre_crack.toml",
            "cracks=[{start=[5.0, 5.0], end=[6.0, 5.0]}]",
            "cracks[0]: leaves the domain at [5.0, 5.0]",
        ),
        (
            "cases/oscillating_plate.toml",
            "dynamics.energy_limit=0.5",
            "dynamics.energy_limit: must be a finite factor above 1",
        ),
        (
            "cases/poisson_square.toml",
            &long_name,
            "characters left out",
        ),
    ];
    for (case, set, expected) in cases {
        let (code, message) = check(case, set);
        let set: String = set.chars().take(80).collect();
        assert_eq!(code, Some(2), "{set}: {message}");
        assert!(message.contains(expected), "{set}: {message}");
        for internal in [
            "untagged enum",
            "expected struct",
            "Section",
            "[k]",
            "Parse error",
        ] {
            assert!(!message.contains(internal), "{set}: {message}");
        }
        assert!(message.len() < 2000, "{set}: {} bytes", message.len());
    }
}

/// A point file that is not VTK says what nodal reads, not the parser's rule name.
#[test]
fn a_bad_vtk_point_file_is_explained() {
    let out = tempfile::tempdir().unwrap();
    let file = out.path().join("bad.vtk");
    std::fs::write(
        &file,
        "# vtk DataFile Version 2.0\nbad\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0\n",
    )
    .unwrap();
    let o = common::check_point_file("cases/patch_diffusion_2d.toml", &file);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is not a legacy VTK file nodal can read"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("Alt"), "{}", stderr(&o));
}
