//! Property tests: agreement with brute force on random, jittered and walled clouds.

use proptest::prelude::*;

use super::clouds::{jittered_lattice, random_cloud, walls_and_duplicates};
use super::{assert_all_agree, assert_variable_agrees};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_2d_agrees(points in random_cloud::<2>(150), radius in 0.01..1.5_f64) {
        assert_all_agree(&points, radius);
    }

    #[test]
    fn random_3d_agrees(points in random_cloud::<3>(150), radius in 0.01..1.5_f64) {
        assert_all_agree(&points, radius);
    }

    #[test]
    fn jittered_lattice_2d_agrees((points, h) in jittered_lattice::<2>(), k in 0.5..3.5_f64) {
        assert_all_agree(&points, k * h);
    }

    #[test]
    fn jittered_lattice_3d_agrees((points, h) in jittered_lattice::<3>(), k in 0.5..2.5_f64) {
        assert_all_agree(&points, k * h);
    }

    #[test]
    fn walls_and_duplicates_2d_agree(points in walls_and_duplicates::<2>(), radius in 0.02..0.8_f64) {
        assert_all_agree(&points, radius);
    }

    #[test]
    fn walls_and_duplicates_3d_agree(points in walls_and_duplicates::<3>(), radius in 0.02..0.8_f64) {
        assert_all_agree(&points, radius);
    }

    #[test]
    fn exact_lattice_ties_agree(
        n in prop::array::uniform2(1_usize..14),
        h in prop::sample::select(vec![1.0, 0.5, 0.1, 0.3, 0.7, 1e-3]),
        k in prop::sample::select(vec![1.0, 2.0, 3.0, 1.5, std::f64::consts::SQRT_2]),
    ) {
        let points = super::clouds::lattice(n, h, 0.0, 0);
        assert_all_agree(&points, k * h);
    }

    #[test]
    fn variable_support_2d_agrees(
        points in random_cloud::<2>(120),
        seed in any::<u64>(),
        lo in 0.01..0.3_f64,
        spread in 1.0..6.0_f64,
    ) {
        let mut rng = super::clouds::SplitMix(seed);
        let radii: Vec<f64> = points.iter().map(|_| lo * (1.0 + (spread - 1.0) * rng.next_f64())).collect();
        assert_variable_agrees(&points, &radii);
    }

    #[test]
    fn variable_support_3d_agrees(points in walls_and_duplicates::<3>(), seed in any::<u64>()) {
        let mut rng = super::clouds::SplitMix(seed);
        let radii: Vec<f64> = points.iter().map(|_| 0.05 + 0.5 * rng.next_f64()).collect();
        assert_variable_agrees(&points, &radii);
    }
}
