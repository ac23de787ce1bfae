//! The dual gradient: reverse pairs, integration by parts, compatibility vectors.

use proptest::prelude::*;

use super::*;

/// Random `Γ_j` at the boundary nodes (zero at interior nodes).
fn random_boundary<const D: usize>(cloud: &PointCloud<D>, seed: u64) -> Vec<Point<D>> {
    let mut g = random_vectors::<D>(cloud.len(), seed);
    for (g, kind) in g.iter_mut().zip(&cloud.kinds) {
        if *kind == NodeKind::Interior {
            *g = Point::<D>::zeros();
        }
    }
    g
}

/// `Σ_i V_i f_i (∇·v)_i + Σ_j V_j v_j·(∇*f)_j − Σ_j f_j Γ_j·v_j`, relative to the largest term.
fn integration_by_parts_defect<const D: usize>(
    s: &Setup<D>,
    g: &Gradient<D>,
    boundary: &[Point<D>],
    seed: u64,
) -> f64 {
    let n = s.cloud.len();
    let f = random_scalars(n, seed);
    let v = random_vectors::<D>(n, seed + 1);
    let reverse = reverse_pairs(&s.neighbours);
    let div = divergence(g, &s.neighbours, &v);
    let dual = dual_gradient(g, &s.neighbours, &reverse, &s.volumes, boundary, &f);
    let terms: Vec<f64> = (0..n)
        .flat_map(|i| {
            [
                s.volumes[i] * f[i] * div[i],
                s.volumes[i] * v[i].dot(&dual[i]),
                -f[i] * boundary[i].dot(&v[i]),
            ]
        })
        .collect();
    let scale = terms.iter().map(|t| t.abs()).sum::<f64>();
    terms.iter().sum::<f64>().abs() / scale
}

#[test]
fn reverse_pairs_is_an_involution_onto_the_transposed_pair() {
    let s = Setup::<2>::unit_box(0.07, jittered(3), BoundaryMode::Fitted, Volumes::Lattice);
    let nb = &s.neighbours;
    let reverse = reverse_pairs(nb);
    assert_eq!(reverse.len(), nb.pair_count());
    for i in 0..nb.node_count() {
        for (l, &j) in nb.neighbours(i).iter().enumerate() {
            let k = nb.offsets()[i] + l;
            let r = reverse[k];
            assert_eq!(nb.indices()[r] as usize, i);
            assert!((nb.offsets()[j as usize]..nb.offsets()[j as usize + 1]).contains(&r));
            assert_eq!(reverse[r], k);
        }
    }
}

#[test]
fn integration_by_parts_in_3d() {
    for boundary_mode in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
        let s = Setup::<3>::unit_box(0.125, jittered(8), boundary_mode, Volumes::Shepard);
        let boundary = random_boundary(&s.cloud, 99);
        for kind in GradientKind::CLASSICAL {
            let defect = integration_by_parts_defect(&s, &s.gradient(kind), &boundary, 5);
            assert!(defect <= 1e-12, "{kind} {boundary_mode:?}: {defect:e}");
        }
    }
}

#[test]
fn compatibility_vectors_are_minus_volume_times_dual_of_one() {
    for seed in [1, 2] {
        let s = Setup::<2>::unit_box(0.05, jittered(seed), BoundaryMode::Fitted, Volumes::Shepard);
        let reverse = reverse_pairs(&s.neighbours);
        let boundary = s.box_boundary_weights();
        let ones = vec![1.0; s.cloud.len()];
        for kind in GradientKind::CLASSICAL {
            let g = s.gradient(kind);
            let c = compatibility_vectors(&g, &s.neighbours, &reverse, &s.volumes, &boundary);
            let dual = dual_gradient(&g, &s.neighbours, &reverse, &s.volumes, &boundary, &ones);
            let scale = c.iter().map(|c| c.norm()).fold(0.0, f64::max);
            for j in 0..c.len() {
                let expected = -dual[j] * s.volumes[j];
                assert!((c[j] - expected).norm() <= 1e-13 * scale, "{kind} node {j}");
            }
            let m = compatibility(&c, &s.volumes);
            let (l2, max) = c
                .iter()
                .zip(&s.volumes)
                .fold((0.0, 0.0_f64), |(l2, max), (c, v)| {
                    (l2 + v * (c / *v).norm_squared(), max.max(dual_norm(c, *v)))
                });
            assert!((m.l2 - l2.sqrt()).abs() <= 1e-12 * m.l2);
            assert_eq!(m.max, max);
        }
    }
}

fn dual_norm<const D: usize>(c: &Point<D>, v: f64) -> f64 {
    c.norm() / v
}

#[test]
fn interior_compatibility_vanishes_on_an_exact_lattice() {
    // Uniform volumes on a lattice: a node whose stencil, and the stencils of its neighbours,
    // are full symmetric lattice stencils has C_j = 0 up to round-off. SPH needs only its own
    // stencil (C_j = −2V² Σ_i ∇W_ji); the others read their neighbours' rows.
    let h = 0.04;
    let s = Setup::<2>::unit_box(h, Layout::Lattice, BoundaryMode::Embedded, Volumes::Lattice);
    let support = SUPPORT_RATIO * h;
    let reverse = reverse_pairs(&s.neighbours);
    let zero = vec![Point::<2>::zeros(); s.cloud.len()];
    for kind in GradientKind::CLASSICAL {
        let g = s.gradient(kind);
        let c = compatibility_vectors(&g, &s.neighbours, &reverse, &s.volumes, &zero);
        let margin = if kind == GradientKind::Sph { 1.0 } else { 2.0 } * support;
        let scale = c
            .iter()
            .zip(&s.volumes)
            .map(|(c, v)| c.norm() / v)
            .fold(0.0, f64::max);
        let mut interior = 0;
        for (j, x) in s.cloud.points.iter().enumerate() {
            if x.min() > margin && x.max() < 1.0 - margin {
                interior += 1;
                let defect = c[j].norm() / s.volumes[j];
                assert!(
                    defect <= 1e-10 * scale,
                    "{kind} node {j}: {defect:e} vs {scale:e}"
                );
            }
        }
        assert!(interior > 30, "{interior}");
        // The boundary layer does not cancel.
        assert!(scale > 1.0, "{kind}: {scale}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The discrete integration by parts is an algebraic identity: it holds for every gradient,
    /// cloud, volumes and boundary weights.
    #[test]
    fn integration_by_parts_holds_for_any_cloud(
        seed in 0u64..10_000,
        jitter in 0.0..0.45f64,
        fitted in any::<bool>(),
        shepard in any::<bool>(),
        kind in prop::sample::select(GradientKind::CLASSICAL.to_vec()),
    ) {
        let boundary_mode = if fitted { BoundaryMode::Fitted } else { BoundaryMode::Embedded };
        let volumes = if shepard { Volumes::Shepard } else { Volumes::Lattice };
        let layout = Layout::Jittered { jitter, seed };
        let s = Setup::<2>::unit_box(0.08, layout, boundary_mode, volumes);
        let boundary = random_boundary(&s.cloud, seed + 7);
        let defect = integration_by_parts_defect(&s, &s.gradient(kind), &boundary, seed + 3);
        prop_assert!(defect <= 1e-12, "{kind}: {defect:e}");
    }

    /// Random Γ anywhere (not only at boundary nodes) and random positive volumes.
    #[test]
    fn integration_by_parts_with_arbitrary_weights(seed in 0u64..10_000) {
        let mut s =
            Setup::<2>::unit_box(0.1, jittered(seed), BoundaryMode::Fitted, Volumes::Lattice);
        let r = random_scalars(s.cloud.len(), seed);
        s.volumes = r.iter().map(|r| 0.01 * (1.5 + r)).collect();
        let boundary = random_vectors::<2>(s.cloud.len(), seed + 11);
        for kind in GradientKind::CLASSICAL {
            let defect = integration_by_parts_defect(&s, &s.gradient(kind), &boundary, seed + 5);
            prop_assert!(defect <= 1e-12, "{kind}: {defect:e}");
        }
    }
}
