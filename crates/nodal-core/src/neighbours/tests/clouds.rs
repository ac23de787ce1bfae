//! Point clouds for the tests: deterministic generators and proptest strategies.

use proptest::prelude::*;

use crate::Point;

/// A tiny deterministic generator (SplitMix64) for reproducible clouds.
pub(super) struct SplitMix(pub u64);

impl SplitMix {
    /// Uniform in `[0, 1)`.
    pub(super) fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1_u64 << 53) as f64
    }
}

/// The lattice `x = h·(i_0, …, i_{D−1})`, `0 ≤ i_k < n[k]`, each coordinate jittered by up to
/// `± jitter·h`.
pub(super) fn lattice<const D: usize>(
    n: [usize; D],
    h: f64,
    jitter: f64,
    seed: u64,
) -> Vec<Point<D>> {
    let mut rng = SplitMix(seed);
    let total: usize = n.iter().product();
    (0..total)
        .map(|mut flat| {
            Point::<D>::from_fn(|k, _| {
                let i = flat % n[k];
                flat /= n[k];
                let shake = if jitter > 0.0 {
                    jitter * h * (2.0 * rng.next_f64() - 1.0)
                } else {
                    0.0
                };
                i as f64 * h + shake
            })
        })
        .collect()
}

/// Random clouds of up to `max` points in `[−1, 1]^D`.
pub(super) fn random_cloud<const D: usize>(max: usize) -> impl Strategy<Value = Vec<Point<D>>> {
    prop::collection::vec(prop::array::uniform::<_, D>(-1.0..1.0_f64), 0..max)
        .prop_map(|v| v.into_iter().map(Point::<D>::from).collect())
}

/// Jittered lattices (up to 10 per axis) with spacing `h` and the spacing itself.
pub(super) fn jittered_lattice<const D: usize>() -> impl Strategy<Value = (Vec<Point<D>>, f64)> {
    (
        prop::array::uniform::<_, D>(1_usize..10),
        0.05..2.0_f64,
        0.0..0.3_f64,
        any::<u64>(),
    )
        .prop_map(|(n, h, jitter, seed)| (lattice(n, h, jitter, seed), h))
}

/// Clouds with duplicates and walls: random points, some repeated, plus a wall of points that
/// share coordinate 0 (and, half the time, a line sharing all but one coordinate).
pub(super) fn walls_and_duplicates<const D: usize>() -> impl Strategy<Value = Vec<Point<D>>> {
    (
        random_cloud::<D>(40),
        33_usize..60,
        -1.0..1.0_f64,
        any::<u64>(),
    )
        .prop_map(|(mut cloud, wall, x0, seed)| {
            let mut rng = SplitMix(seed);
            let line = seed % 2 == 0;
            for m in 0..wall {
                let p = Point::<D>::from_fn(|k, _| match (k, line) {
                    (0, _) => x0,
                    (1, true) => m as f64 * 0.05 - 1.0,
                    (_, true) => 0.25,
                    _ => 2.0 * rng.next_f64() - 1.0,
                });
                cloud.push(p);
            }
            let copies: Vec<_> = cloud.iter().step_by(3).copied().collect();
            cloud.extend(copies);
            cloud
        })
}
