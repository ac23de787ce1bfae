//! Cartesian lattices over a domain's bounding box, optionally jittered.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::{BoundaryMode, CloudError};
use crate::geometry::{Aabb, Sdf};
use crate::Point;

/// Largest lattice that may be enumerated (sites over the bounding box).
const MAX_SITES: f64 = 1.0e12;

/// A Cartesian lattice `x_k = o + h k`, `k ∈ Π_a [0, n_a)`, centred on a bounding box.
///
/// Along each axis of extent `L_a`, `m_a = ⌊L_a / h⌋` steps fit (an exact multiple within 1e-9 is
/// taken as exact). A *vertex* lattice has `m_a + 1` sites and, when `L_a = m_a h`, sites on both
/// faces: fitted clouds use it so that box faces carry nodes. A *cell-centred* lattice has `m_a`
/// sites at `h/2` from the faces: embedded clouds use it so that no node lies on a box face.
/// Sites are numbered with the first axis fastest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice<const D: usize> {
    /// First site `o`.
    pub origin: Point<D>,
    /// Step `h`.
    pub spacing: f64,
    /// Sites per axis `n_a`.
    pub counts: [usize; D],
}

impl<const D: usize> Lattice<D> {
    /// The lattice of step `h` centred on `bbox`, vertex- or cell-centred.
    pub fn centred(bbox: &Aabb<D>, spacing: f64, vertex: bool) -> Result<Self, CloudError> {
        let mut origin = Point::<D>::zeros();
        let mut counts = [0usize; D];
        let mut sites = 1.0f64;
        for a in 0..D {
            let extent = bbox.max[a] - bbox.min[a];
            let ratio = extent / spacing;
            let steps = if (ratio - ratio.round()).abs() < 1e-9 {
                ratio.round()
            } else {
                ratio.floor()
            };
            let n = if vertex { steps + 1.0 } else { steps.max(1.0) };
            sites *= n;
            if sites > MAX_SITES {
                return Err(CloudError::TooManySites { sites });
            }
            let centre = 0.5 * (bbox.min[a] + bbox.max[a]);
            origin[a] = centre - 0.5 * (n - 1.0) * spacing;
            counts[a] = n as usize;
        }
        Ok(Self {
            origin,
            spacing,
            counts,
        })
    }

    /// Number of sites `Π n_a`.
    pub fn site_count(&self) -> usize {
        self.counts.iter().product()
    }

    /// Position of the site with linear index `l` (first axis fastest).
    pub fn site(&self, mut l: usize) -> Point<D> {
        let mut x = self.origin;
        for a in 0..D {
            let k = l % self.counts[a];
            l /= self.counts[a];
            x[a] += k as f64 * self.spacing;
        }
        x
    }
}

/// Nodes of the lattice over `domain`'s bounding box that satisfy `φ(x) < −margin`, after an
/// optional jitter: each site `l` moves by `δ ∈ [−jitter·h, jitter·h]^D` drawn from the ChaCha8
/// stream `l` of `seed`, so a node's offset depends only on its site and the seed (never on
/// thread count or on which other sites are inside).
///
/// Fitted clouds use the vertex lattice, embedded ones the cell-centred lattice (see [`Lattice`]).
pub fn lattice_cloud<const D: usize>(
    domain: &dyn Sdf<D>,
    spacing: f64,
    jitter: f64,
    seed: u64,
    boundary: BoundaryMode,
    margin: f64,
) -> Result<Vec<Point<D>>, CloudError> {
    let vertex = boundary == BoundaryMode::Fitted;
    let lattice = Lattice::centred(&domain.bounding_box(), spacing, vertex)?;
    let amplitude = jitter * spacing;
    let nodes = (0..lattice.site_count())
        .into_par_iter()
        .map_init(
            || ChaCha8Rng::seed_from_u64(seed),
            |rng, l| {
                let mut x = lattice.site(l);
                if amplitude > 0.0 {
                    rng.set_stream(l as u64);
                    rng.set_word_pos(0);
                    for a in 0..D {
                        x[a] += amplitude * rng.random_range(-1.0..1.0);
                    }
                }
                (domain.distance(&x) < -margin).then_some(x)
            },
        )
        .flatten()
        .collect();
    Ok(nodes)
}
