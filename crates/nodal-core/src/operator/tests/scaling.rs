//! `‖∇*1‖_L2` against `h` on the fitted unit square (`METHOD.md` §1: `∝ h^−1` on perturbed
//! clouds). A rough check: `Γ_j ≈ h^{D−1} n_j` at boundary nodes, not Voronoi weights.

use super::*;

const SPACINGS: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];

/// `‖∇*1‖_L2` per spacing for `kind`, averaged over `seeds`.
fn dual_norms(kind: GradientKind, layout: fn(u64) -> Layout, volumes: Volumes) -> Vec<f64> {
    let seeds = [1, 2, 3];
    SPACINGS
        .iter()
        .map(|&h| {
            seeds
                .iter()
                .map(|&seed| {
                    let s = Setup::<2>::unit_box(h, layout(seed), BoundaryMode::Fitted, volumes);
                    let reverse = reverse_pairs(&s.neighbours);
                    let boundary = s.box_boundary_weights();
                    let g = s.gradient(kind);
                    let c =
                        compatibility_vectors(&g, &s.neighbours, &reverse, &s.volumes, &boundary);
                    compatibility(&c, &s.volumes).l2
                })
                .sum::<f64>()
                / seeds.len() as f64
        })
        .collect()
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
        for kind in GradientKind::ALL {
            let norms = dual_norms(kind, jittered, volumes);
            let p = slope(&norms);
            println!(
                "jittered ±25 %, {volumes:?} volumes, {:>5}: ‖∇*1‖_L2 = {}  slope {p:.2}",
                kind.name(),
                norms.iter().map(|x| format!("{x:7.2}")).collect::<Vec<_>>().join(" ")
            );
            assert!(norms[3] > 2.0 * norms[0], "{kind} {volumes:?}: {norms:?}");
        }
    }
}

#[test]
fn dual_of_one_on_an_exact_lattice_is_a_boundary_layer() {
    for kind in GradientKind::ALL {
        let norms = dual_norms(kind, |_| Layout::Lattice, Volumes::Lattice);
        let p = slope(&norms);
        println!(
            "exact lattice, Lattice volumes, {:>5}: ‖∇*1‖_L2 = {}  slope {p:.2}",
            kind.name(),
            norms.iter().map(|x| format!("{x:7.2}")).collect::<Vec<_>>().join(" ")
        );
        // Weaker growth than on jittered clouds (boundary layer only, ∝ h^−1/2).
        assert!(p > -0.9 && p < 0.0, "{kind}: slope {p}");
    }
}
