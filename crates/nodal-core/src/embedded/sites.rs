//! Outside sites: the generator's own lattice continued beyond `Ω`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::EmbeddedError;
use crate::cloud::{BoundaryMode, CloudSpec, Lattice, Layout};
use crate::geometry::Sdf;
use crate::Point;

/// The sites of the lattice that generated an embedded cloud ([`Layout::Lattice`] or
/// [`Layout::Jittered`]) which fall outside `Ω` within the band `0 ≤ φ < width`.
///
/// **Why the generator's lattice.** A boundary point `b = (i, o)` is meant to be a stencil pair
/// of the *unrestricted* cloud cut by `∂Ω` (`docs/theory.md` §4): the outside end `o` is a node the
/// restriction removed. Regenerating those removed nodes gives pairs with the same length and
/// direction statistics as the interior pairs, independent of how the caller built stencils.
///
/// The lattice is [`Lattice::centred`] on the domain's bounding box exactly as
/// [`generate`](crate::cloud::generate) builds it, continued by `⌈width / h⌉ + 1` layers on every
/// side (a cell-centred lattice has no site beyond the box, yet the box touches `∂Ω`). A site of
/// the original lattice with linear index `l` is moved by the jitter of ChaCha8 stream `l` of the
/// seed, reproducing the generator bit for bit (tested), so inside sites would be exactly the
/// cloud's nodes; a site of the continuation, with linear index `l'` in the continued lattice,
/// uses stream `site_count + l'`. Output order: the continued lattice's (first axis fastest).
///
/// A graded lattice ([`CloudSpec::grading`]) is continued the same way, each root cell of the
/// continuation refined by the rule of [`SpacingField::leaves`](crate::cloud::SpacingField::leaves):
/// the outside sites are the leaves the restriction removed, at the local spacing.
///
/// # Errors
/// [`EmbeddedError::InvalidRadius`] for a `width` that is not positive and finite,
/// [`EmbeddedError::NotALattice`] for [`Layout::PoissonDisk`] (pass its own outside samples to
/// [`BoundaryPoints::pair`](super::BoundaryPoints::pair) instead), and the generator's lattice
/// errors (unbounded domain, too many sites) as [`EmbeddedError::Cloud`].
pub fn lattice_outside_sites<const D: usize>(
    domain: &dyn Sdf<D>,
    spec: &CloudSpec,
    width: f64,
) -> Result<Vec<Point<D>>, EmbeddedError> {
    if !(width.is_finite() && width > 0.0) {
        return Err(EmbeddedError::InvalidRadius(width));
    }
    continued_sites(domain, spec, width, |phi| phi >= 0.0 && phi < width)
}

/// The sites of the continued lattice (see [`lattice_outside_sites`]) whose `φ` passes `keep`.
pub(super) fn continued_sites<const D: usize>(
    domain: &dyn Sdf<D>,
    spec: &CloudSpec,
    width: f64,
    keep: impl Fn(f64) -> bool + Sync,
) -> Result<Vec<Point<D>>, EmbeddedError> {
    let (jitter, seed) = match spec.layout {
        Layout::Lattice => (0.0, 0),
        Layout::Jittered { jitter, seed } => (jitter, seed),
        Layout::PoissonDisk { .. } => return Err(EmbeddedError::NotALattice),
    };
    spec.validate()?;
    let h = spec.spacing;
    let bbox = domain.bounding_box();
    if !bbox.is_finite() {
        return Err(crate::cloud::CloudError::UnboundedDomain.into());
    }
    let lattice = Lattice::centred(&bbox, h, spec.boundary == BoundaryMode::Fitted)?;
    let layers = (width / h).ceil() as usize + 1;
    if let Some(field) = spec.spacing_field() {
        let leaves = field.leaves(&lattice, layers, |x, _| keep(domain.distance(x)))?;
        return Ok(leaves.into_iter().map(|(x, _)| x).collect());
    }
    let counts: [usize; D] = std::array::from_fn(|a| lattice.counts[a] + 2 * layers);
    let total: usize = counts.iter().product();
    let original = lattice.site_count();
    let amplitude = jitter * h;
    let sites = (0..total)
        .into_par_iter()
        .map_init(
            || ChaCha8Rng::seed_from_u64(seed),
            |rng, l| {
                // Multi-index in the continued lattice, shifted back to the original numbering.
                let mut rest = l;
                let mut inside_range = true;
                let mut original_index = 0usize;
                let mut stride = 1usize;
                let mut x = lattice.origin;
                for a in 0..D {
                    let k = (rest % counts[a]) as isize - layers as isize;
                    rest /= counts[a];
                    x[a] += k as f64 * h;
                    if k < 0 || k as usize >= lattice.counts[a] {
                        inside_range = false;
                    } else {
                        original_index += k as usize * stride;
                    }
                    stride *= lattice.counts[a];
                }
                if amplitude > 0.0 {
                    let stream = if inside_range {
                        original_index
                    } else {
                        original + l
                    };
                    rng.set_stream(stream as u64);
                    rng.set_word_pos(0);
                    for a in 0..D {
                        x[a] += amplitude * rng.random_range(-1.0..1.0);
                    }
                }
                keep(domain.distance(&x)).then_some(x)
            },
        )
        .flatten()
        .collect();
    Ok(sites)
}
