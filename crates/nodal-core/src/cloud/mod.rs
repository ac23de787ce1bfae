//! Point clouds that fill a domain Ω at spacing `h`.
//!
//! Two boundary modes (see [`BoundaryMode`]): `embedded` clouds have no node on ∂Ω (the lattice
//! restricted to `φ < 0`; boundaries are later represented by boundary points on inside/outside
//! pairs), `fitted` clouds also carry nodes sampled on ∂Ω. Three layouts (see [`Layout`]): lattice,
//! jittered lattice and Poisson-disk sampling. A lattice may be *graded* ([`CloudSpec::grading`]):
//! its cells are halved where a relative spacing `g(x)` asks for finer nodes (see [`graded`]).
//! Every generator is deterministic: the same domain, spec and seed give the same cloud, bit for
//! bit, on every machine and thread count.

mod boundary;
pub mod graded;
mod hash;
mod lattice;
mod poisson;

use crate::expression::Expression;
use crate::geometry::{estimate_measure, GeometryError, Sdf};
use crate::Point;

pub(crate) use boundary::project_to_level;
pub use boundary::sample_boundary;

/// Two points of a cloud closer than this fraction of `h` coincide.
pub const COINCIDENCE_RATIO: f64 = 1e-9;
pub use graded::{graded_lattice_cloud, SpacingField};
pub use lattice::{lattice_cloud, Lattice};
pub use poisson::{poisson_disk_cloud, POISSON_RADIUS_FACTOR};

/// What a node stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A node strictly inside Ω.
    Interior,
    /// A node on ∂Ω (fitted clouds only).
    Boundary,
}

/// Where the boundary lives in the discretisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BoundaryMode {
    /// No node on ∂Ω: the cloud is the layout restricted to `φ < 0`.
    #[default]
    Embedded,
    /// Nodes on ∂Ω (corners first, then a sampling at spacing ≈ `h`), interior nodes at least
    /// `h/2` inside (`φ < −h/2`).
    Fitted,
}

/// How interior nodes are placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Layout {
    /// Cartesian lattice of step `h` (see [`Lattice`] for its origin).
    Lattice,
    /// Lattice nodes moved by independent uniform offsets in `[−jitter·h, jitter·h]^D`,
    /// drawn from a ChaCha8 stream keyed by `(seed, lattice index)`.
    Jittered {
        /// Amplitude as a fraction of `h`, in `[0, 0.5)`.
        jitter: f64,
        /// Seed of the random stream.
        seed: u64,
    },
    /// Maximal Poisson-disk sampling (Bridson 2007) with minimal distance
    /// `POISSON_RADIUS_FACTOR[D] · h`, chosen so that the number density is close to `h^−D`.
    PoissonDisk {
        /// Seed of the random stream.
        seed: u64,
    },
}

/// Everything a generator needs besides the domain.
#[derive(Clone, Debug, PartialEq)]
pub struct CloudSpec {
    /// Nominal spacing `h` (length): the step of the lattice, the coarsest spacing of a graded
    /// one.
    pub spacing: f64,
    /// Placement of interior nodes.
    pub layout: Layout,
    /// Embedded or fitted boundary.
    pub boundary: BoundaryMode,
    /// Relative local spacing `g(x)` of a graded cloud, local spacing `h(x) = h · g(x)`
    /// ([`SpacingField`]); `None` for a uniform cloud. Embedded [`Layout::Lattice`] only.
    pub grading: Option<Expression>,
}

/// A set of nodes `x_i` with their kinds and spacing: nominal `h`, and per node `h_i` for a
/// graded cloud.
#[derive(Clone, Debug, PartialEq)]
pub struct PointCloud<const D: usize> {
    /// Node positions `x_i`.
    pub points: Vec<Point<D>>,
    /// Kind of each node, parallel to `points`.
    pub kinds: Vec<NodeKind>,
    /// Nominal spacing `h` (the largest `h_i` of a graded cloud).
    pub spacing: f64,
    /// Local spacing `h_i` per node (graded clouds: the edge of the node's leaf cell); `None`
    /// when every node has spacing `h`.
    pub node_spacing: Option<Vec<f64>>,
}

/// Why a cloud could not be made.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CloudError {
    /// `h` must be positive and finite.
    #[error("spacing must be positive and finite, got {0}")]
    InvalidSpacing(f64),
    /// Jitter outside `[0, 0.5)`.
    #[error("jitter must be in [0, 0.5) (a fraction of the spacing), got {0}")]
    InvalidJitter(f64),
    /// The domain's bounding box is unbounded.
    #[error("the domain is unbounded (its bounding box is infinite); intersect it with a box")]
    UnboundedDomain,
    /// The spacing leaves fewer than three nodes across the domain: `h > e/2`, `e` the
    /// smallest extent of its bounding box.
    #[error(
        "spacing {spacing} leaves fewer than three nodes across the domain's smallest extent \
         {extent} (the spacing must be at most half of it)"
    )]
    SpacingTooLarge {
        /// Requested `h`.
        spacing: f64,
        /// Smallest extent of the bounding box.
        extent: f64,
    },
    /// No node fell inside the domain.
    #[error("the domain is empty: no node of spacing {spacing} falls inside it")]
    EmptyDomain {
        /// Requested `h`.
        spacing: f64,
    },
    /// A coordinate is NaN or infinite.
    #[error("node {index} has a non-finite coordinate")]
    NonFinitePoint {
        /// Index of the offending node.
        index: usize,
    },
    /// The lattice over the bounding box would be too large to index.
    #[error(
        "the lattice over the bounding box has too many sites ({sites:.3e}); increase the spacing"
    )]
    TooManySites {
        /// Number of lattice sites.
        sites: f64,
    },
    /// The points do not span the space: fewer than `D + 1`, or all on one line (a plane in
    /// 3D), within [`COINCIDENCE_RATIO`] `× h`. No gradient is consistent on such a cloud.
    #[error(
        "the {points} point(s) do not span {dimension}D space: they {span}; a cloud needs at \
         least {} points not all on one line{}",
        dimension + 1,
        if *dimension == 3 { " or plane" } else { "" }
    )]
    Degenerate {
        /// The number of points.
        points: usize,
        /// The space dimension `D`.
        dimension: usize,
        /// Where they are: `"are one point"`, `"lie on a line"` or `"lie on a plane"`.
        span: &'static str,
    },
    /// Two points coincide (within [`COINCIDENCE_RATIO`] `× h`): each would get a full volume.
    #[error("points {first} and {second} coincide (closer than {COINCIDENCE_RATIO:e} h)")]
    CoincidentPoints {
        /// The first point.
        first: usize,
        /// A later point at the same place.
        second: usize,
    },
    /// The relative spacing `g(x)` is not positive and finite somewhere.
    #[error("the grading must be positive and finite, got {value} at {point:?}")]
    InvalidGrading {
        /// Where `g` was evaluated.
        point: Vec<f64>,
        /// `g` there.
        value: f64,
    },
    /// The grading asks for cells smaller than `h / 2^levels`.
    #[error("the grading asks for a spacing below h/2^{levels} near {point:?}")]
    GradingTooFine {
        /// A cell centre where refinement went too deep.
        point: Vec<f64>,
        /// [`graded::MAX_LEVELS`].
        levels: u32,
    },
    /// A combination of layout, boundary and grading that is not available.
    #[error("{0}")]
    GradingUnsupported(&'static str),
    /// A geometry query failed.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

impl CloudSpec {
    /// A uniform cloud (no grading).
    pub fn uniform(spacing: f64, layout: Layout, boundary: BoundaryMode) -> Self {
        Self {
            spacing,
            layout,
            boundary,
            grading: None,
        }
    }

    /// Checks `h > 0`, `jitter ∈ [0, 0.5)`, and that a grading comes with an embedded lattice.
    pub fn validate(&self) -> Result<(), CloudError> {
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(CloudError::InvalidSpacing(self.spacing));
        }
        if let Layout::Jittered { jitter, .. } = self.layout {
            if !(jitter.is_finite() && (0.0..0.5).contains(&jitter)) {
                return Err(CloudError::InvalidJitter(jitter));
            }
        }
        if self.grading.is_some() {
            if self.layout != Layout::Lattice {
                return Err(CloudError::GradingUnsupported(
                    "a graded cloud needs the lattice layout",
                ));
            }
            if self.boundary != BoundaryMode::Embedded {
                return Err(CloudError::GradingUnsupported(
                    "a graded cloud needs an embedded boundary",
                ));
            }
        }
        Ok(())
    }

    /// The spacing field `h(x) = h · g(x)` of a graded spec.
    pub fn spacing_field(&self) -> Option<SpacingField<'_>> {
        self.grading.as_ref().map(|grading| SpacingField {
            spacing: self.spacing,
            grading,
        })
    }
}

/// Checks the spec against the domain (bounded, `h` at most half of the smallest extent).
fn check_domain<const D: usize>(domain: &dyn Sdf<D>, spec: &CloudSpec) -> Result<(), CloudError> {
    spec.validate()?;
    let bbox = domain.bounding_box();
    if !bbox.is_finite() {
        return Err(CloudError::UnboundedDomain);
    }
    let extent = bbox.extent().min();
    if bbox.is_empty() || extent <= 0.0 {
        return Err(CloudError::EmptyDomain {
            spacing: spec.spacing,
        });
    }
    if spec.spacing > 0.5 * extent {
        return Err(CloudError::SpacingTooLarge {
            spacing: spec.spacing,
            extent,
        });
    }
    Ok(())
}

/// An estimate of the node count, cheap and made before anything is allocated:
/// `|Ω| / h^D` (measure by [`estimate_measure`] on a 64^D grid) plus, for fitted clouds, the node
/// count of the boundary of a cube of the same measure, `2D (|Ω|^{1/D} / h)^{D−1}`. A graded
/// cloud: [`SpacingField::estimate_leaves`].
pub fn estimate_node_count<const D: usize>(
    domain: &dyn Sdf<D>,
    spec: &CloudSpec,
) -> Result<f64, CloudError> {
    check_domain(domain, spec)?;
    if let Some(field) = spec.spacing_field() {
        return field.estimate_leaves(domain);
    }
    let measure = estimate_measure(domain, 64)?;
    let h = spec.spacing;
    let interior = measure / h.powi(D as i32);
    let boundary = match spec.boundary {
        BoundaryMode::Embedded => 0.0,
        BoundaryMode::Fitted => {
            2.0 * D as f64 * (measure.powf(1.0 / D as f64) / h).powi(D as i32 - 1)
        }
    };
    Ok(interior + boundary)
}

/// Fills `domain` with nodes according to `spec`.
///
/// # Errors
/// Invalid spec, unbounded domain, spacing not smaller than the domain, or no node inside.
pub fn generate<const D: usize>(
    domain: &dyn Sdf<D>,
    spec: &CloudSpec,
) -> Result<PointCloud<D>, CloudError> {
    check_domain(domain, spec)?;
    let h = spec.spacing;
    if let Some(field) = spec.spacing_field() {
        let (points, spacings) = graded_lattice_cloud(domain, &field)?;
        if points.is_empty() {
            return Err(CloudError::EmptyDomain { spacing: h });
        }
        let mut cloud = PointCloud::with_kinds(points, NodeKind::Interior, h);
        cloud.node_spacing = Some(spacings);
        return Ok(cloud);
    }
    let boundary_nodes = match spec.boundary {
        BoundaryMode::Embedded => Vec::new(),
        BoundaryMode::Fitted => sample_boundary(domain, h)?,
    };
    // Interior nodes keep φ < −margin: 0 for embedded clouds, h/2 for fitted ones.
    let margin = match spec.boundary {
        BoundaryMode::Embedded => 0.0,
        BoundaryMode::Fitted => 0.5 * h,
    };
    let interior = match spec.layout {
        Layout::Lattice => lattice_cloud(domain, h, 0.0, 0, spec.boundary, margin)?,
        Layout::Jittered { jitter, seed } => {
            lattice_cloud(domain, h, jitter, seed, spec.boundary, margin)?
        }
        Layout::PoissonDisk { seed } => {
            poisson_disk_cloud(domain, h, seed, margin, &boundary_nodes)?
        }
    };
    let mut cloud = PointCloud::with_kinds(boundary_nodes, NodeKind::Boundary, h);
    cloud
        .kinds
        .extend(std::iter::repeat_n(NodeKind::Interior, interior.len()));
    cloud.points.extend(interior);
    if cloud.points.is_empty() {
        return Err(CloudError::EmptyDomain { spacing: h });
    }
    Ok(cloud)
}

/// Refuses points that do not span `D`-space: the rank of their spread is the number of
/// principal axes along which the points' standard deviation `√λ_k` (`λ_k` the eigenvalues of
/// the covariance `C = (1/N) Σ (x − x̄)(x − x̄)ᵀ`) exceeds [`COINCIDENCE_RATIO`] `× h`.
fn check_span<const D: usize>(points: &[Point<D>], spacing: f64) -> Result<(), CloudError> {
    let n = points.len() as f64;
    let mean = points.iter().fold(Point::<D>::zeros(), |s, p| s + p) / n;
    let covariance = points
        .iter()
        .fold(nalgebra::SMatrix::<f64, D, D>::zeros(), |c, p| {
            let d = p - mean;
            c + d * d.transpose()
        })
        / n;
    let threshold = (COINCIDENCE_RATIO * spacing).powi(2);
    let rank = nalgebra::DMatrix::from_column_slice(D, D, covariance.as_slice())
        .symmetric_eigenvalues()
        .iter()
        .filter(|&&l| l > threshold)
        .count();
    if points.len() > D && rank == D {
        return Ok(());
    }
    Err(CloudError::Degenerate {
        points: points.len(),
        dimension: D,
        span: ["are one point", "lie on a line", "lie on a plane"][rank.min(D - 1).min(2)],
    })
}

impl<const D: usize> PointCloud<D> {
    fn with_kinds(points: Vec<Point<D>>, kind: NodeKind, spacing: f64) -> Self {
        let kinds = vec![kind; points.len()];
        Self {
            points,
            kinds,
            spacing,
            node_spacing: None,
        }
    }

    /// A cloud of user-supplied points, all [`NodeKind::Interior`] unless `kinds` says otherwise.
    ///
    /// # Errors
    /// Non-finite coordinates (naming the node), invalid spacing, no point, two points closer
    /// than [`COINCIDENCE_RATIO`] `× h` ([`CloudError::CoincidentPoints`]), points that do not
    /// span the space ([`CloudError::Degenerate`]).
    pub fn from_points(
        points: Vec<Point<D>>,
        kinds: Option<Vec<NodeKind>>,
        spacing: f64,
    ) -> Result<Self, CloudError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(CloudError::InvalidSpacing(spacing));
        }
        if let Some(index) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(CloudError::NonFinitePoint { index });
        }
        if points.is_empty() {
            return Err(CloudError::EmptyDomain { spacing });
        }
        let mut seen = hash::SpatialHash::new(COINCIDENCE_RATIO * spacing);
        for (second, x) in points.iter().enumerate() {
            if let Some(first) = seen.within(x) {
                return Err(CloudError::CoincidentPoints { first, second });
            }
            seen.insert(*x);
        }
        check_span(&points, spacing)?;
        let kinds = kinds.unwrap_or_else(|| vec![NodeKind::Interior; points.len()]);
        Ok(Self {
            points,
            kinds,
            spacing,
            node_spacing: None,
        })
    }

    /// `h_i`: the local spacing of node `i` (`h` for uniform clouds).
    pub fn spacing_of(&self, i: usize) -> f64 {
        self.node_spacing.as_ref().map_or(self.spacing, |s| s[i])
    }

    /// Number of nodes `N`.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// `true` when the cloud has no node.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Number of [`NodeKind::Boundary`] nodes.
    pub fn boundary_count(&self) -> usize {
        self.kinds
            .iter()
            .filter(|k| **k == NodeKind::Boundary)
            .count()
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_graded;
