//! Poisson-disk sampling of an implicit domain (Bridson 2007, "Fast Poisson disk sampling in
//! arbitrary dimensions", SIGGRAPH sketches), seeded and deterministic.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::hash::SpatialHash;
use super::{CloudError, Lattice};
use crate::geometry::Sdf;
use crate::Point;

/// Minimal distance `r = POISSON_RADIUS_FACTOR[D] · h` of a Poisson-disk cloud of nominal
/// spacing `h` (index = dimension).
///
/// A Bridson sampling (k = 30 attempts) of minimal distance `r` has a number density of about `0.62 r^−2`
/// in 2D and `0.61 r^−3` in 3D (measured by the test `poisson_density_matches_spacing`), so these
/// factors make the density close to that of a lattice of step `h`, `h^−D`.
pub const POISSON_RADIUS_FACTOR: [f64; 4] = [0.0, 1.0, 0.788, 0.85];

/// Candidates tried around an active sample before it retires (Bridson's `k`).
const ATTEMPTS: usize = 30;

/// Poisson-disk nodes in `{φ < −margin}`, at distance `≥ r` from each other and from `fixed`
/// (boundary nodes, not returned).
///
/// Bridson's active-list growth, restarted from every site of a lattice of step `r` that is still
/// clear, so that every connected component of the domain is filled. Candidates are drawn
/// uniformly in the shell `r ≤ |d| < 2r` by rejection from the cube `[−2r, 2r]^D`. One ChaCha8
/// stream of `seed` drives everything, in a fixed order: the cloud is the same on every machine.
pub fn poisson_disk_cloud<const D: usize>(
    domain: &dyn Sdf<D>,
    spacing: f64,
    seed: u64,
    margin: f64,
    fixed: &[Point<D>],
) -> Result<Vec<Point<D>>, CloudError> {
    let r = POISSON_RADIUS_FACTOR[D] * spacing;
    let admissible = |x: &Point<D>| domain.distance(x) < -margin;
    let mut samples = SpatialHash::new(r);
    for x in fixed {
        samples.insert(*x);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let starts = Lattice::centred(&domain.bounding_box(), r, false)?;
    let mut active: Vec<usize> = Vec::new();
    for l in 0..starts.site_count() {
        let start = starts.site(l);
        if !(admissible(&start) && samples.is_clear(&start)) {
            continue;
        }
        active.push(samples.points().len());
        samples.insert(start);
        while !active.is_empty() {
            let slot = rng.random_range(0..active.len());
            let centre = samples.points()[active[slot]];
            let mut grown = false;
            for _ in 0..ATTEMPTS {
                let candidate = centre + shell_offset(&mut rng, r);
                if admissible(&candidate) && samples.is_clear(&candidate) {
                    active.push(samples.points().len());
                    samples.insert(candidate);
                    grown = true;
                    break;
                }
            }
            if !grown {
                active.swap_remove(slot);
            }
        }
    }
    let mut points = samples.into_points();
    points.drain(..fixed.len());
    Ok(points)
}

/// A uniform random offset in the shell `r ≤ |d| < 2r`.
fn shell_offset<const D: usize>(rng: &mut ChaCha8Rng, r: f64) -> Point<D> {
    loop {
        let d = Point::<D>::from_fn(|_, _| rng.random_range(-2.0 * r..2.0 * r));
        let n2 = d.norm_squared();
        if n2 >= r * r && n2 < 4.0 * r * r {
            return d;
        }
    }
}
