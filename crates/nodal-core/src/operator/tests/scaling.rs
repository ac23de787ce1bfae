//! `‖∇*1‖_L2` against `h` on the fitted unit square (`docs/theory.md` §1: `∝ h^−1` on perturbed
//! clouds). A rough check: `Γ_j ≈ h^{D−1} n_j` at boundary nodes, not Voronoi weights.

use super::*;

const SPACINGS: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];

/// `‖∇*1‖_L2` per spacing for `kind`, averaged over `seeds`: over the whole cloud (of area 1),
/// and its root mean square `‖∇*1‖_L2 / sqrt(Σ V_j)` over the deep interior only (nodes farther
/// than `margin · H` from ∂Ω; at `margin = 2` their `C_j` reads full stencils only; NaN if there
/// is none), whose area grows as `h` decreases.
fn dual_norms(
    kind: GradientKind,
    layout: fn(u64) -> Layout,
    volumes: Volumes,
    margin: f64,
) -> (Vec<f64>, Vec<f64>) {
    let seeds = [1, 2, 3];
    SPACINGS
        .iter()
        .map(|&h| {
            let margin = margin * SUPPORT_RATIO * h;
            let (all, deep) = seeds
                .iter()
                .map(|&seed| {
                    let s = Setup::<2>::unit_box(h, layout(seed), BoundaryMode::Fitted, volumes);
                    let reverse = reverse_pairs(&s.neighbours);
                    let boundary = s.box_boundary_weights();
                    let g = s.gradient(kind);
                    let c =
                        compatibility_vectors(&g, &s.neighbours, &reverse, &s.volumes, &boundary);
                    let deep: Vec<usize> = (0..s.cloud.len())
                        .filter(|&j| {
                            let x = s.cloud.points[j];
                            x.min() > margin && x.max() < 1.0 - margin
                        })
                        .collect();
                    let c_deep: Vec<Point<2>> = deep.iter().map(|&j| c[j]).collect();
                    let v_deep: Vec<f64> = deep.iter().map(|&j| s.volumes[j]).collect();
                    (
                        compatibility(&c, &s.volumes).l2,
                        compatibility(&c_deep, &v_deep).l2 / v_deep.iter().sum::<f64>().sqrt(),
                    )
                })
                .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
            let count = seeds.len() as f64;
            (all / count, deep / count)
        })
        .unzip()
}

fn row(values: &[f64]) -> String {
    values
        .iter()
        .map(|x| format!("{x:7.2}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Least-squares slope of `log y` against `log h`.
fn slope(y: &[f64]) -> f64 {
    let xs: Vec<f64> = SPACINGS.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = y.iter().map(|y| y.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / 4.0, ys.iter().sum::<f64>() / 4.0);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

#[test]
fn dual_of_one_grows_as_h_decreases_on_jittered_clouds() {
    for volumes in [Volumes::Lattice, Volumes::Shepard] {
        for kind in GradientKind::CLASSICAL {
            let (norms, deep) = dual_norms(kind, jittered, volumes, 1.0);
            println!(
                "jittered ±25 %, {volumes:?} volumes, {:>5}: ‖∇*1‖_L2 = {} slope {:.2}; \
                 deep-interior RMS {} slope {:.2}",
                kind.name(),
                row(&norms),
                slope(&norms),
                row(&deep),
                slope(&deep),
            );
            assert!(norms[3] > 2.0 * norms[0], "{kind} {volumes:?}: {norms:?}");
            assert!(slope(&deep) < -0.8, "{kind} {volumes:?}: {deep:?}");
            assert!(slope(&deep) > -1.2, "{kind} {volumes:?}: {deep:?}");
        }
    }
}

#[test]
fn dual_of_one_on_an_exact_lattice_is_a_boundary_layer() {
    for kind in GradientKind::CLASSICAL {
        let (norms, deep) = dual_norms(kind, |_| Layout::Lattice, Volumes::Lattice, 2.0);
        let p = slope(&norms);
        println!(
            "exact lattice, Lattice volumes, {:>5}: ‖∇*1‖_L2 = {} slope {p:.2}; \
             deep-interior RMS {}",
            kind.name(),
            row(&norms),
            row(&deep),
        );
        assert!(
            deep[1..].iter().all(|d| *d <= 1e-9 * norms[3]),
            "{kind}: {deep:?}"
        );
        // Weaker growth than on jittered clouds (boundary layer only, ∝ h^−1/2).
        assert!(p > -0.9 && p < 0.0, "{kind}: slope {p}");
    }
}
