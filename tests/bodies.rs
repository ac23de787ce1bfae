//! Several bodies and materials (`[[bodies]]`): each body's material, mass and initial velocity
//! reach its particles, bodies a gap apart meet by contact with the momentum and the energy
//! conserved (`cases/ring_on_block.toml`), bodies that touch are bonded and pass a wave across
//! their interface as the one-dimensional wave equation says (`cases/bonded_bar.toml`), and
//! bad bodies are refused naming their key.

mod common;

use common::{nodal, read_json, run_summary, run_text, stderr};

/// Two boxes 10 × 5 mm at h = 1 mm: "left" from x = 0 (E = 1 MPa, ρ = 1000, moving at +1 m/s)
/// and "right" from x = `right` (E = 8 MPa, ρ = 2000, at rest), to t = `end_time`, without
/// hourglass control. `[dynamics]` gives a third material, E = 50 MPa, that no body uses.
fn two_boxes(right: &str, end_time: f64) -> String {
    let end: f64 = right.parse::<f64>().unwrap() + 0.01;
    format!(
        r#"
[case]
name = "two_boxes"
problem = "dynamics"
dimension = 2

[[bodies]]
name = "left"
shape = {{ shape = "box", min = [0.0, 0.0], max = [0.01, 0.005] }}
young = 1.0e6
initial_velocity = {{ value = ["1", "0"] }}

[[bodies]]
name = "right"
shape = {{ shape = "box", min = [{right}, 0.0], max = [{end}, 0.005] }}
young = 8.0e6
density = 2000.0

[cloud]
spacing = 0.001

[operators]
gradient = "rsph1"
correction = "exact"

[dynamics]
young = 5.0e7
poisson = 0.3
density = 1000.0
hourglass = 0.0
end_time = {end_time}
frames = 2
contact = {{ distance = 1.0, stiffness = 1.0 }}
"#
    )
}

#[test]
fn each_body_has_its_own_material_mass_and_velocity() {
    let (o, _dir, out) = run_text(&two_boxes("0.014", 1e-5), &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = &read_json(&out.join("summary.json"))["metrics"];
    let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    assert_eq!(metric("bodies"), 2.0);
    // Masses ρ A per unit thickness: 1000 × 5e-5 and 2000 × 5e-5 (the Voronoi volumes of each
    // box sum to its area).
    assert!((metric("body_left_mass") - 0.05).abs() < 1e-9, "{m}");
    assert!((metric("body_right_mass") - 0.1).abs() < 1e-9, "{m}");
    // Apart, each body keeps its velocity: the left one its own, the right one at rest.
    assert!((metric("body_left_velocity_x") - 1.0).abs() < 1e-9, "{m}");
    assert!(metric("body_right_velocity_x").abs() < 1e-9, "{m}");
    assert!((metric("body_left_kinetic") - 0.025).abs() < 1e-9, "{m}");
    // The time step is that of the stiffer body, c_d = √((λ + 2μ)/ρ) of E = 8 MPa, ρ = 2000 (not
    // that of the unused, stiffer material of [dynamics]; no hourglass term adds to it), with
    // the contact springs' c_c = h ω_c / 2, ω_c = √2 √(k/m) = √2 √(E/ρ) / h (k = E, m = ρ h²):
    // c = √(c_d² + E/(2ρ)).
    let (e, nu, rho): (f64, f64, f64) = (8.0e6, 0.3, 2000.0);
    let c_d2 = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / rho;
    let c = (c_d2 + e / (2.0 * rho)).sqrt();
    assert!((metric("wave_speed") / c - 1.0).abs() < 1e-9, "{m}");
}

#[test]
fn a_condition_names_a_body() {
    let held = format!(
        "{}\n[[boundary_conditions]]\nregion = \"left\"\ntype = \"velocity\"\nvalue = [0.0, 0.0]\n",
        two_boxes("0.014", 1e-5)
    );
    let (o, _dir, out) = run_text(&held, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = &read_json(&out.join("summary.json"))["metrics"];
    assert_eq!(m["body_left_velocity_x"].as_f64(), Some(0.0), "{m}");
}

#[test]
fn touching_bodies_are_bonded_and_say_so() {
    let o = check_text(&two_boxes("0.01", 1e-5));
    assert!(o.status.success(), "{}", stderr(&o));
    let said = stderr(&o);
    assert!(
        said.contains("body \"left\" and body \"right\" are bonded"),
        "{said}"
    );
    let apart = check_text(&two_boxes("0.014", 1e-5));
    assert!(apart.status.success(), "{}", stderr(&apart));
    assert!(!stderr(&apart).contains("bonded"), "{}", stderr(&apart));
}

/// `nodal check` of a case given as text (not quiet: warnings are what some tests read).
fn check_text(text: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, text).unwrap();
    nodal(&["check", path.to_str().unwrap()])
}

#[test]
fn bad_bodies_are_refused_naming_the_key() {
    let base = two_boxes("0.014", 1e-5);
    let no_young = base.replace("young = 5.0e7\n", "");
    let refusals: [(String, &[&str]); 10] = [
        (
            base.replace("min = [0.014, 0.0]", "min = [0.005, 0.0]"),
            &["bodies[1].shape", "overlaps body \"left\""],
        ),
        (
            base.replace("problem = \"dynamics\"", "problem = \"operators\""),
            &["bodies", "problem \"dynamics\" only"],
        ),
        (
            no_young.replace("young = 1.0e6\n", ""),
            &["bodies[0].young", "here or in [dynamics]"],
        ),
        (
            base.replace("name = \"right\"", "name = \"all\""),
            &["bodies[1].name", "reserved"],
        ),
        (
            base.replace("max = [0.024, 0.005]", "max = [0.024, 0.0001]"),
            &["bodies[1].shape", "holds no particle"],
        ),
        (
            format!("{base}\n[dynamics.initial_velocity]\nmode = \"cantilever_bending\"\nroot = 0.0\nlength = 0.01\nwave_fraction = 0.01\n"),
            &["dynamics.initial_velocity.wave_fraction", "its own initial_velocity"],
        ),
        (
            base.replace("name = \"right\"", "name = \"left\""),
            &["bodies[1].name", "names two bodies"],
        ),
        (
            base.replace("name = \"right\"", "name = \"my block\""),
            &["bodies[1].name", "letters, digits"],
        ),
        (
            format!(
                "{base}\n[regions.left]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [0.001, 0.001]\n"
            ),
            &["bodies[0].name", "[regions] name"],
        ),
        (
            format!(
                "{no_young}\n[domain]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [0.03, 0.005]\n"
            ),
            &["dynamics.young", "outside every body"],
        ),
    ];
    for (text, words) in refusals {
        assert_refused(&text, words);
    }
}

/// `nodal check` of `text` exits with status 2, without a panic, saying every one of `words`.
fn assert_refused(text: &str, words: &[&str]) {
    let o = check_text(text);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{words:?}: {e}");
    assert!(!e.contains("panicked"), "{e}");
    for w in words {
        assert!(e.contains(w), "{w:?} not in: {e}");
    }
}

/// The shipped ring on the block: Σ m v is conserved exactly (only pair forces act), the energy
/// closes within 1e-5 (measured 1.1e-6; acceptance: 1 %), and the ring bounces off the block.
#[test]
#[ignore = "release: about 10 s (the ring on the block)"]
fn a_soft_ring_bounces_off_a_stiff_block() {
    let s = run_summary("cases/ring_on_block.toml", &[]);
    let m = &s["metrics"];
    let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    assert_eq!(metric("bodies"), 2.0);
    // Masses ρ A: the ring π(0.04² − 0.024²) × 1100, the block 0.12 × 0.03 × 1200.
    let ring = std::f64::consts::PI * (0.04f64.powi(2) - 0.024f64.powi(2)) * 1100.0;
    let (m_ring, m_block) = (metric("body_ring_mass"), metric("body_block_mass"));
    assert!(
        (m_ring / ring - 1.0).abs() < 1e-5,
        "ring mass {m_ring} against {ring}"
    );
    assert!((m_block / 4.32 - 1.0).abs() < 1e-9, "block mass {m_block}");
    let initial = -10.0 * m_ring;
    let momentum =
        m_ring * metric("body_ring_velocity_y") + m_block * metric("body_block_velocity_y");
    assert!(
        (momentum - initial).abs() < 1e-12 * initial.abs(),
        "Σ m v_y = {momentum}, started at {initial}"
    );
    assert!(metric("energy_drift_rel") < 1e-5, "{m}");
    // Bounced: the ring moves up relative to the block, and they are apart again.
    assert!(
        metric("body_ring_velocity_y") > metric("body_block_velocity_y") + 5.0,
        "{m}"
    );
    assert!(metric("body_gap_ratio") > 1.0, "{m}");
}

/// The shipped bonded bar, and the same with the materials swapped: the transmitted (and, from
/// soft to stiff, the reflected) particle velocity against the impedance ratios of the
/// one-dimensional wave equation, `2Z₁/(Z₁ + Z₂)` and `(Z₁ − Z₂)/(Z₁ + Z₂)` with `Z₂/Z₁ = 2`
/// and `1/2`, to 1 % (transmitted) and 2 % (reflected). Measured at h = 0.625 mm: −0.3 % and
/// +1.4 %; swapped, 0.0 %.
#[test]
#[ignore = "release: about 8 s (two runs of the bonded bar)"]
fn a_pulse_crosses_a_bonded_interface_as_the_wave_equation_says() {
    let v0 = 0.01;
    let soft_to_stiff = run_summary("cases/bonded_bar.toml", &[]);
    let m = &soft_to_stiff["metrics"];
    let metric = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
    let transmitted = metric(m, "probe_transmitted_max") / v0;
    let reflected = metric(m, "probe_incident_min") / v0;
    assert!(
        (transmitted / (2.0 / 3.0) - 1.0).abs() < 0.01,
        "transmitted {transmitted}"
    );
    assert!(
        (reflected / (-1.0 / 3.0) - 1.0).abs() < 0.02,
        "reflected {reflected}"
    );
    assert!(metric(m, "energy_drift_rel") < 1e-3, "{m}");
    let swapped = run_summary(
        "cases/bonded_bar.toml",
        &[
            "--set",
            "dynamics.young=4e6",
            "--set",
            "bodies[1].young=1e6",
        ],
    );
    let m = &swapped["metrics"];
    let transmitted = metric(m, "probe_transmitted_max") / v0;
    assert!(
        (transmitted / (4.0 / 3.0) - 1.0).abs() < 0.01,
        "swapped: transmitted {transmitted}"
    );
}

/// The shipped bar on the wall: the 1D impact solution says it leaves the wall at its impact
/// speed with its energy; measured −1.1 % (the rest of the energy is vibration, the energy
/// balance closes to 1e-4), the wall never crossed (the deepest overlap 0.0125 h).
#[test]
#[ignore = "release: about 4 s (the bar on the wall)"]
fn an_elastic_bar_bounces_off_a_rigid_wall_at_its_impact_speed() {
    let s = run_summary("cases/bar_on_wall.toml", &[]);
    let m = &s["metrics"];
    let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    let rebound = metric("body_0_velocity_x");
    assert!(
        (rebound - 1.0).abs() < 0.02,
        "rebound {rebound} m/s against 1"
    );
    // The energy it keeps (kinetic and stored, against the initial): the balance to 1e-3 says
    // more than the 99 % asked.
    assert!(metric("energy_drift_rel") < 1e-3, "{m}");
    assert!(metric("wall_penetration_max") < 0.1, "{m}");
    // Off the wall at the end: it exerts no force.
    assert_eq!(metric("wall_0_force_x"), 0.0, "{m}");
}

/// The block on the rough floor: Coulomb's law for a rigid block says it stops after
/// `v₀²/(2 μ_f g)` = 101.94 mm, its kinetic energy all taken by friction (`μ_f m g d`).
/// Measured: 101.96 mm (+0.02 %), 98.4 % of the energy in friction (the rest is the vibration the
/// viscosity damps), the balance to 3.5e-5.
#[test]
#[ignore = "release: about 10 s (the block on the rough floor)"]
fn a_block_on_a_rough_floor_slides_as_far_as_coulomb_says() {
    let s = run_summary("cases/block_on_rough_floor.toml", &[]);
    let m = &s["metrics"];
    let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    let (v0, mu, g) = (1.0, 0.5, 9.81);
    let coulomb = v0 * v0 / (2.0 * mu * g);
    // The block's centre starts at x = 20 mm.
    let travel = metric("body_0_centre_x") - 0.02;
    assert!(
        (travel / coulomb - 1.0).abs() < 0.002,
        "slid {travel} m against {coulomb}"
    );
    assert!(metric("body_0_velocity_x").abs() < 1e-3, "{m}");
    let kinetic = 0.5 * metric("body_0_mass") * v0 * v0;
    let friction = metric("energy_dissipated");
    assert!(
        (friction / kinetic - 1.0).abs() < 0.03,
        "friction took {friction} J of {kinetic}"
    );
    assert!(metric("energy_drift_rel") < 1e-4, "{m}");
    assert!(metric("wall_penetration_max") < 0.1, "{m}");
    // At rest on the floor: the wall carries the weight, and little friction is left (an end
    // snapshot of a block not quite still, v_x = −1.9e-5 m/s: 1.2 % of the weight measured;
    // 0.3 % with the one-sided hourglass misfit of earlier versions).
    let weight = metric("body_0_mass") * g;
    assert!(
        (metric("wall_0_force_y") / weight - 1.0).abs() < 0.01,
        "{m}"
    );
    assert!(metric("wall_0_force_x").abs() < 0.02 * weight, "{m}");
}

/// The same block at rest on slopes, as gravity tilted by `θ`: Coulomb's law holds it when
/// `tan θ < μ_f` and lets it slide at `a = g (sin θ − μ_f cos θ)` when `tan θ > μ_f`. Measured
/// over 0.2 s: at `tan θ = 0.3` it moves 1.9 µm (without the other forces in the cap it crept
/// 63 µm); at `tan θ = 0.7` it reaches 0.3250 m/s against 0.3215 (+1.1 %).
#[test]
#[ignore = "release: about 8 s (the block on two slopes)"]
fn a_block_on_a_slope_sticks_or_slides_as_coulomb_says() {
    let (mu, g, time) = (0.5_f64, 9.81_f64, 0.2);
    for slope in [0.3_f64, 0.7] {
        let theta = slope.atan();
        let gravity = format!(
            "dynamics.gravity=[{}, {}]",
            g * theta.sin(),
            -g * theta.cos()
        );
        let s = run_summary(
            "cases/block_on_rough_floor.toml",
            &[
                "--set",
                &gravity,
                "--set",
                "dynamics.initial_velocity={ value = [\"0\", \"0\"] }",
                "--set",
                "dynamics.end_time=0.2",
                "--set",
                "dynamics.frames=2",
            ],
        );
        let m = &s["metrics"];
        let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
        let speed = metric("body_0_velocity_x");
        if slope < mu {
            let moved = metric("body_0_centre_x") - 0.02;
            assert!(moved.abs() < 1e-5, "tan θ = {slope}: moved {moved} m");
            assert!(speed.abs() < 1e-5, "tan θ = {slope}: {speed} m/s");
        } else {
            let coulomb = g * (theta.sin() - mu * theta.cos()) * time;
            assert!(
                (speed / coulomb - 1.0).abs() < 0.02,
                "tan θ = {slope}: {speed} m/s against {coulomb}"
            );
        }
        assert!(metric("wall_penetration_max") < 0.1, "{m}");
    }
}

#[test]
fn bad_walls_are_refused_naming_the_key() {
    let base = two_boxes("0.014", 1e-5);
    let wall = |point: &str, normal: &str| {
        format!("{base}\n[[walls]]\npoint = {point}\nnormal = {normal}\n")
    };
    let refusals: [(String, &[&str]); 4] = [
        (
            wall("[0.0, 0.0]", "[0.0, 0.0]"),
            &["walls[0].normal", "is zero"],
        ),
        (
            wall("[0.0, 0.0]", "[1.0, 0.0]\nfriction = -0.1"),
            &["walls[0].friction", "is -0.1", "≥ 0"],
        ),
        (
            wall("[0.0, 0.0, 0.0]", "[1.0, 0.0]"),
            &["walls[0].point", "2 finite numbers"],
        ),
        (
            wall("[0.0, 0.0]", "[1.0, 0.0]")
                .replace("problem = \"dynamics\"", "problem = \"operators\""),
            &["walls", "only problem \"dynamics\""],
        ),
    ];
    for (text, words) in refusals {
        assert_refused(&text, words);
    }
    // A huge or a tiny normal is a direction like any other (squared, it used to overflow or
    // underflow: a panic or a refusal; found by tests/fuzz.rs).
    for normal in ["[0.0, 1e200]", "[1e-200, 0.0]"] {
        let dir = tempfile::tempdir().unwrap();
        let case = dir.path().join("case.toml");
        std::fs::write(&case, wall("[0.0, -1.0]", normal)).unwrap();
        let o = nodal(&["check", case.to_str().unwrap(), "-q"]);
        assert_eq!(o.status.code(), Some(0), "{normal}: {}", stderr(&o));
    }
}
