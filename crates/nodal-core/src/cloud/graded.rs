//! Graded lattices: the cell-centred lattice of step `h` whose cells are halved where a spacing
//! field asks for finer nodes (a quadtree in 2D, an octree in 3D), one node per leaf.

use std::f64::consts::SQRT_2;

use rayon::prelude::*;

use super::{CloudError, Lattice};
use crate::expression::Expression;
use crate::Point;

/// Deepest refinement of a root cell: leaves are no smaller than `h / 2^MAX_LEVELS`.
pub const MAX_LEVELS: u32 = 10;

/// The local spacing `h(x) = h · g(x)` of a graded cloud: the nominal spacing `h` (the root
/// lattice step, the coarsest spacing) times the user's relative spacing `g(x)` (dimensionless,
/// an [`Expression`] of `x, y, z`; values `≥ 1` leave the root cell as it is).
#[derive(Clone, Copy, Debug)]
pub struct SpacingField<'a> {
    /// Nominal spacing `h`.
    pub spacing: f64,
    /// Relative spacing `g(x)`.
    pub grading: &'a Expression,
}

/// A cell of the refinement tree: centre, edge length, depth below its root cell.
#[derive(Clone, Copy, Debug)]
struct GradedCell<const D: usize> {
    centre: Point<D>,
    size: f64,
    level: u32,
}

impl<const D: usize> GradedCell<D> {
    /// The `2^D` halves: centres `c + (±s/4, …)`, child `k` taking `+` on axis `a` when bit
    /// `a` of `k` is set.
    fn children(&self) -> impl Iterator<Item = GradedCell<D>> + '_ {
        let quarter = 0.25 * self.size;
        (0..1usize << D).map(move |c| GradedCell {
            centre: Point::<D>::from_fn(|a, _| {
                let sign = if (c >> a) & 1 == 1 { 1.0 } else { -1.0 };
                self.centre[a] + sign * quarter
            }),
            size: 0.5 * self.size,
            level: self.level + 1,
        })
    }
}

impl SpacingField<'_> {
    /// `h(x) = h · g(x)`.
    ///
    /// # Errors
    /// [`CloudError::InvalidGrading`] if `g(x)` is not positive and finite.
    pub fn at<const D: usize>(&self, x: &Point<D>) -> Result<f64, CloudError> {
        let mut coordinates = [0.0; 4];
        for (c, xa) in coordinates.iter_mut().zip(x.iter()) {
            *c = *xa;
        }
        let g = self.grading.eval(coordinates);
        if !(g.is_finite() && g > 0.0) {
            return Err(CloudError::InvalidGrading {
                point: x.iter().copied().collect(),
                value: g,
            });
        }
        Ok(self.spacing * g)
    }

    /// Leaves, in a fixed order, of the cells of `lattice` continued by `layers` cells on every
    /// side, that pass `keep(x, s)` (centre `x`, edge `s`).
    ///
    /// **Refinement rule.** Root cells are the cells of edge `h` centred on the sites
    /// `o + h k` of the cell-centred `lattice`, `k_a ∈ [−layers, n_a + layers)` (computed as in
    /// [`Lattice::site`], so the root sites inside the lattice are bitwise its sites). A cell of
    /// edge `s` and centre `c` is split into its `2^D` children (centres `c ± s/4`, first axis
    /// fastest, `−` first) while `s > √2 · h(c)`, so a leaf's edge is `h(x)` rounded to the
    /// nearest `h / 2^ℓ` in log scale: `s ≤ √2 h(c)` at its centre `c`, and `s > h(c')/√2` at
    /// its parent's centre `c'` (`|c − c'| = s/√2`), unless `s = h`.
    /// A constant `g ≥ 1/√2` splits nothing: the leaves are the lattice's sites. Root cells run
    /// in parallel and the result is collected in root order, each root's leaves depth first:
    /// the same on every thread count.
    ///
    /// # Errors
    /// [`CloudError::InvalidGrading`] if `g` is not positive and finite at a cell centre,
    /// [`CloudError::GradingTooFine`] if a cell would need more than [`MAX_LEVELS`] halvings.
    pub fn leaves<const D: usize>(
        &self,
        lattice: &Lattice<D>,
        layers: usize,
        keep: impl Fn(&Point<D>, f64) -> bool + Sync,
    ) -> Result<Vec<(Point<D>, f64)>, CloudError> {
        let h = lattice.spacing;
        let counts: [usize; D] = std::array::from_fn(|a| lattice.counts[a] + 2 * layers);
        let total: usize = counts.iter().product();
        let rows: Vec<Vec<(Point<D>, f64)>> = (0..total)
            .into_par_iter()
            .map(|l| {
                let mut rest = l;
                let mut centre = lattice.origin;
                for a in 0..D {
                    let k = (rest % counts[a]) as isize - layers as isize;
                    rest /= counts[a];
                    centre[a] += k as f64 * h;
                }
                let mut out = Vec::new();
                let root = GradedCell {
                    centre,
                    size: h,
                    level: 0,
                };
                self.refine(root, &keep, &mut out)?;
                Ok(out)
            })
            .collect::<Result<_, CloudError>>()?;
        Ok(rows.into_iter().flatten().collect())
    }

    /// An estimate of the node count of [`graded_lattice_cloud`] made without refining: every
    /// root site `x` of the lattice over the domain's bounding box inside `Ω` counts
    /// `(h / min(h(x), h))^D`, the leaves its cell would have if `h` were constant over it.
    ///
    /// # Errors
    /// [`CloudError::InvalidGrading`] at the first root site (in lattice order) where `g` is
    /// not positive and finite; the lattice's errors.
    pub fn estimate_leaves<const D: usize>(
        &self,
        domain: &dyn crate::geometry::Sdf<D>,
    ) -> Result<f64, CloudError> {
        let lattice = Lattice::centred(&domain.bounding_box(), self.spacing, false)?;
        let counts: Vec<f64> = (0..lattice.site_count())
            .into_par_iter()
            .map(|l| {
                let x = lattice.site(l);
                if domain.distance(&x) >= 0.0 {
                    return Ok(0.0);
                }
                let h = self.at(&x)?.min(self.spacing);
                Ok((self.spacing / h).powi(D as i32))
            })
            .collect::<Result<_, CloudError>>()?;
        Ok(counts.iter().sum())
    }

    /// Depth-first refinement of `cell` (see [`leaves`](Self::leaves)).
    fn refine<const D: usize>(
        &self,
        cell: GradedCell<D>,
        keep: &(impl Fn(&Point<D>, f64) -> bool + Sync),
        out: &mut Vec<(Point<D>, f64)>,
    ) -> Result<(), CloudError> {
        if cell.size <= SQRT_2 * self.at(&cell.centre)? {
            if keep(&cell.centre, cell.size) {
                out.push((cell.centre, cell.size));
            }
            return Ok(());
        }
        if cell.level == MAX_LEVELS {
            return Err(CloudError::GradingTooFine {
                point: cell.centre.iter().copied().collect(),
                levels: MAX_LEVELS,
            });
        }
        for child in cell.children() {
            self.refine(child, keep, out)?;
        }
        Ok(())
    }
}

/// Interior nodes of a graded embedded cloud and their spacings `h_i` (the leaf edges): the
/// leaves with `φ < 0` of the cell-centred lattice over `bbox`, continued by one layer so that
/// the strip between the lattice and the box (narrower than `h`) is covered too.
///
/// # Errors
/// Those of [`SpacingField::leaves`].
pub fn graded_lattice_cloud<const D: usize>(
    domain: &dyn crate::geometry::Sdf<D>,
    field: &SpacingField<'_>,
) -> Result<(Vec<Point<D>>, Vec<f64>), CloudError> {
    let lattice = Lattice::centred(&domain.bounding_box(), field.spacing, false)?;
    let leaves = field.leaves(&lattice, 1, |x, _| domain.distance(x) < 0.0)?;
    Ok(leaves.into_iter().unzip())
}
