//! [`discretise`]: the three choices of the nodal framework (`docs/theory.md` §1) made for one cloud —
//! nodal volumes `V_i`, boundary weights `Γ_b`, a gradient `A_ij` — and the compatibility
//! correction of that gradient (§3–4), in the order of the pipeline:
//! neighbours → pair kernels → Voronoi cells → volumes → boundary model → gradient → correction.
//!
//! Problems (the operator study, the static solver, the dynamics) start from a
//! [`Discretisation`] rather than repeating these steps.

mod boundary;
mod error;
#[cfg(test)]
mod tests;

use std::time::Instant;

pub use boundary::{BoundaryChoice, BoundaryModel};
pub use error::DiscretiseError;

use crate::cloud::{CloudSpec, PointCloud};
use crate::correction::{
    correct_approximate, correct_exact, CorrectionError, CorrectionInput, Solver,
};
use crate::geometry::{Crack, Sdf};
use crate::kernel::{Kernel, KernelError, PairKernels};
use crate::neighbours::{
    find_neighbours, find_neighbours_variable, remove_hidden_pairs, Bodies, Neighbours,
    SearchMethod,
};
use crate::operator::{
    build_gradient, compatibility, reverse_pairs, volume_gradient, Compatibility, Gradient,
    GradientKind,
};
use crate::volume::{
    node_boundary_terms, partition_volumes, shepard_derivatives, shepard_volumes, Dim,
    IntegrationGrid, VolumeDerivatives, VolumeError, VoronoiCells, VoronoiCellsIn,
};
use crate::Point;

/// Nodal volumes `V_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VolumeChoice {
    /// `V_i = 1 / Σ_j W_ij`.
    Shepard,
    /// Voronoi cells clipped by the domain.
    #[default]
    Voronoi,
    /// Partition-of-unity volumes `V_i = ∫_Ω φ_i` on an integration grid
    /// ([`partition_volumes`]); their boundary terms are the domain terms
    /// `B_i = −Σ_j ∂V_i/∂x_j` at nodes, whatever the cloud, and the stencils reach `2H`.
    Integrated(IntegrationGrid),
}

/// The compatibility correction of the gradient.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum CorrectionChoice {
    /// The classical operator as it is.
    #[default]
    None,
    /// The exact correction, `∇̃*1 = 0` to round-off.
    Exact,
    /// A cheaper correction to the target `‖∇̃*1‖_L2 ≤ tolerance`.
    Approximate {
        /// The target of `‖∇̃*1‖_L2`.
        tolerance: f64,
    },
}

/// Everything [`discretise`] needs besides the cloud, the kernel and the domain.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscretisationSpec {
    /// The classical gradient.
    pub gradient: GradientKind,
    /// The nodal volumes.
    pub volumes: VolumeChoice,
    /// The correction.
    pub correction: CorrectionChoice,
    /// The boundary model of embedded clouds.
    pub boundary: BoundaryChoice,
    /// Sub-cells per spacing of the 3D Voronoi approximation.
    pub voronoi_samples: usize,
    /// The neighbour search.
    pub search: SearchMethod,
    /// Cracks (2D only): slits that no stencil reaches across and whose faces are boundary.
    pub cracks: Vec<Crack>,
    /// The most memory, in bytes, the exact correction's Cholesky factor may take (checked by
    /// its symbolic analysis, before the factor is allocated); `None`: no limit.
    pub factor_memory: Option<u64>,
}

impl Default for DiscretisationSpec {
    /// Consistency and compatibility: the linearly consistent RSPH1 gradient on Voronoi volumes,
    /// corrected exactly so that `∇̃*1 = 0`; embedded boundaries as boundary points; 4 sub-cells
    /// per spacing for 3D cells; the cell-list search; no cracks. The defaults of a case file.
    fn default() -> Self {
        Self {
            gradient: GradientKind::Rsph1,
            volumes: VolumeChoice::Voronoi,
            correction: CorrectionChoice::Exact,
            boundary: BoundaryChoice::Points,
            voronoi_samples: 4,
            search: SearchMethod::CellList,
            cracks: Vec::new(),
            factor_memory: None,
        }
    }
}

/// A combination of choices that [`discretise`] refuses whatever the cloud.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SpecConflict {
    /// A correction of the volume gradient.
    #[error("the volume gradient is compatible by construction: no correction applies")]
    CorrectedVolumeGradient,
    /// A correction of a gradient that is not linearly consistent.
    #[error(
        "the correction makes a linearly consistent gradient compatible: use \"rsph1\" or \"mls\""
    )]
    CorrectionNeedsLinearConsistency,
    /// Partition-of-unity volumes on a graded cloud.
    #[error("partition-of-unity volumes need one support: the cloud is graded")]
    IntegratedVolumesGraded,
}

impl DiscretisationSpec {
    /// The combinations refused whatever the cloud (`graded`: the cloud has per-node spacings):
    /// a correction of the volume gradient (compatible by construction), a correction of a
    /// gradient that is not linearly consistent, and partition-of-unity volumes on a graded
    /// cloud (they need one support). [`discretise`] checks them too; a front end may call this
    /// first, before any cloud is built.
    ///
    /// # Errors
    /// The [`SpecConflict`] (which [`discretise`] reports as [`DiscretiseError::Conflict`]).
    pub fn check(&self, graded: bool) -> Result<(), SpecConflict> {
        if self.gradient == GradientKind::Volume && self.correction != CorrectionChoice::None {
            return Err(SpecConflict::CorrectedVolumeGradient);
        }
        if self.correction != CorrectionChoice::None && !self.gradient.is_linearly_consistent() {
            return Err(SpecConflict::CorrectionNeedsLinearConsistency);
        }
        if matches!(self.volumes, VolumeChoice::Integrated(_)) && graded {
            return Err(SpecConflict::IntegratedVolumesGraded);
        }
        Ok(())
    }
}

/// What a correction cost.
#[derive(Clone, Debug, PartialEq)]
pub struct CorrectionReport {
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Non-zeros of the factored matrix (exact).
    pub nonzeros: Option<usize>,
    /// Krylov iterations (approximate).
    pub iterations: Option<usize>,
    /// Whether the target was reached (approximate).
    pub converged: Option<bool>,
}

/// The discrete operators of one cloud.
#[derive(Clone, Debug)]
pub struct Discretisation<const D: usize> {
    /// Stencils `N(i)` at the kernel support.
    pub neighbours: Neighbours,
    /// The bodies: connected parts of the stencil graph, each corrected and given the
    /// geometric precondition separately.
    pub bodies: Bodies,
    /// `W_ij` per pair (CSR order; the kernel gradients `∇W_ij` are dropped once the gradient
    /// is built).
    pub kernel_values: Vec<f64>,
    /// The Voronoi cells clipped by Ω (boundary terms and measures come from them).
    pub cells: VoronoiCells<D>,
    /// The chosen `V_i`.
    pub volumes: Vec<f64>,
    /// `Γ` at nodes or at boundary points.
    pub boundary: BoundaryModel<D>,
    /// The gradient, corrected when asked.
    pub gradient: Gradient<D>,
    /// For each pair `(i, j)`, the index of `(j, i)`.
    pub reverse: Vec<usize>,
    /// `C_j` of [`gradient`](Self::gradient).
    pub compatibility_vectors: Vec<Point<D>>,
    /// `‖∇*1‖` of the classical gradient, before any correction.
    pub initial_compatibility: Compatibility,
    /// `‖∇*1‖` of [`gradient`](Self::gradient).
    pub compatibility: Compatibility,
    /// The correction's cost, if one ran.
    pub correction: Option<CorrectionReport>,
    /// Wall-clock seconds per stage, in order.
    pub timings: Vec<(&'static str, f64)>,
}

impl<const D: usize> Discretisation<D> {
    /// The input of a compatibility correction of this discretisation's gradient (its current
    /// defects, its boundary model's metric) on the nodes `points` it was built on.
    pub fn correction_input<'a>(&'a self, points: &'a [Point<D>]) -> CorrectionInput<'a, D> {
        let (w, c) = (&self.kernel_values, &self.compatibility_vectors);
        CorrectionInput {
            matrix_volumes: self.boundary.matrix_volumes(),
            ..CorrectionInput::new(
                points,
                &self.neighbours,
                w,
                &self.volumes,
                &self.gradient,
                c,
            )
        }
    }

    /// `∇*1_j = −C_j / V_j` per node.
    pub fn dual_one(&self) -> Vec<Point<D>> {
        self.compatibility_vectors
            .iter()
            .zip(&self.volumes)
            .map(|(c, v)| -c / *v)
            .collect()
    }
}

/// Smallest stencil radius over `h` for the Voronoi construction: the clipped cells of jittered
/// embedded clouds reach about `1.3 h` from their node, and a cell is certified by neighbours
/// within twice that distance.
const VORONOI_RADIUS_RATIO: f64 = 3.2;

/// Iteration limit of the approximate correction.
const APPROXIMATE_MAX_ITERATIONS: usize = 20_000;

/// The stencils of support `H_i = H · s_i` (`s_i = 1` without `scales`), and for variable
/// support their reach `ρ_i = (H_i + min_j H_j)/2` (every node within `ρ_i` of `x_i` is in
/// `N(i)`).
fn stencils<const D: usize>(
    points: &[Point<D>],
    support: f64,
    scales: Option<&[f64]>,
    search: SearchMethod,
) -> Result<(Neighbours, Option<Vec<f64>>), DiscretiseError> {
    let Some(scales) = scales else {
        return Ok((find_neighbours(points, support, search, true)?, None));
    };
    let supports: Vec<f64> = scales.iter().map(|s| support * s).collect();
    let neighbours = find_neighbours_variable(points, &supports, true)?;
    let smallest = supports.iter().copied().fold(f64::INFINITY, f64::min);
    let reach = supports.iter().map(|h| 0.5 * (h + smallest)).collect();
    Ok((neighbours, Some(reach)))
}

/// Voronoi cells, searching a wider stencil when the operator's support cannot certify them.
/// `scales` are `h_i / h` of a graded cloud.
fn voronoi_cells<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    support: f64,
    scales: Option<&[f64]>,
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
) -> Result<VoronoiCells<D>, DiscretiseError>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut radius = support;
    let mut own = None;
    if radius < VORONOI_RADIUS_RATIO * cloud.spacing {
        radius = VORONOI_RADIUS_RATIO * cloud.spacing;
        own = Some(stencils(&cloud.points, radius, scales, spec.search)?);
    } else if let Some(scales) = scales {
        let (_, reach) = stencils(&cloud.points, radius, Some(scales), spec.search)?;
        own = Some((neighbours.clone(), reach));
    }
    for _ in 0..3 {
        let (stencils_used, reach) = match &own {
            Some((n, reach)) => (n, reach.as_deref()),
            None => (neighbours, None),
        };
        let samples = spec.voronoi_samples;
        let points = &cloud.points;
        match Dim::<D>::voronoi_cells(points, stencils_used, domain, samples, &spec.cracks, reach) {
            Err(VolumeError::UncertifiedCell { .. }) => {
                radius *= 1.5;
                own = Some(stencils(&cloud.points, radius, scales, spec.search)?);
            }
            other => return Ok(other?),
        }
    }
    Err(DiscretiseError::UncertifiedCells { radius })
}

/// The stencils without the pairs that a crack separates ([`remove_hidden_pairs`]); `None`
/// without cracks (the stencils are `neighbours` themselves).
fn visible<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    cracks: &[Crack],
) -> Result<Option<Neighbours>, DiscretiseError> {
    if cracks.is_empty() {
        return Ok(None);
    }
    if D != 2 {
        return Err(DiscretiseError::Unsupported(
            "cracks are supported in 2D only",
        ));
    }
    let planar: Vec<Point<2>> = points.iter().map(|p| Point::from([p[0], p[1]])).collect();
    Ok(Some(remove_hidden_pairs(&planar, neighbours, cracks)))
}

/// `∂V_i/∂x_j` of Shepard or (2D, uncracked) Voronoi volumes on `neighbours`.
fn classical_volume_derivatives<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
) -> Result<VolumeDerivatives<D>, DiscretiseError>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    match spec.volumes {
        VolumeChoice::Shepard => Ok(shepard_derivatives(neighbours, kernels, volumes)),
        VolumeChoice::Voronoi => Ok(Dim::<D>::voronoi_derivatives(
            &cloud.points,
            neighbours,
            domain,
            &spec.cracks,
        )?),
        VolumeChoice::Integrated(_) => unreachable!("integrated volumes carry their derivatives"),
    }
}

/// The combinations of `spec` that [`discretise`] refuses for `cloud` (`lattice`: see there).
fn check_supported<const D: usize>(
    cloud: &PointCloud<D>,
    lattice: Option<&CloudSpec>,
    spec: &DiscretisationSpec,
) -> Result<(), DiscretiseError> {
    let embedded_points = lattice.is_some() && cloud.boundary_count() == 0;
    let integrated_volumes = matches!(spec.volumes, VolumeChoice::Integrated(_));
    if !spec.cracks.is_empty()
        && embedded_points
        && spec.boundary == BoundaryChoice::Points
        && !integrated_volumes
    {
        return Err(DiscretiseError::Unsupported(
            "cracks need boundary terms at nodes: embedded boundary points do not see crack faces",
        ));
    }
    Ok(spec.check(cloud.node_spacing.is_some())?)
}

/// `W_ij`, `∇W_ij` of `kernel` on `neighbours`: one support, or `H_i = H scales[i]`.
fn pair_kernels<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    kernel: &Kernel<D>,
    scales: Option<&[f64]>,
) -> Result<PairKernels<D>, KernelError> {
    Ok(match scales {
        None => PairKernels::new(points, neighbours, kernel),
        Some(scales) => {
            let supports: Vec<f64> = scales.iter().map(|s| kernel.support() * s).collect();
            PairKernels::variable(points, neighbours, kernel, &supports)?
        }
    })
}

/// The gradient `spec.gradient` before any correction: built from the kernels, or the volume
/// gradient from the derivatives of the volumes (`integrated` for partition-of-unity volumes,
/// computed here otherwise).
fn base_gradient<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
    integrated: Option<VolumeDerivatives<D>>,
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
) -> Result<Gradient<D>, DiscretiseError>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    if spec.gradient != GradientKind::Volume {
        return Ok(build_gradient(
            spec.gradient,
            &cloud.points,
            neighbours,
            kernels,
            volumes,
        )?);
    }
    let derivatives = match integrated {
        Some(d) => d,
        None => classical_volume_derivatives(cloud, neighbours, kernels, volumes, domain, spec)?,
    };
    Ok(volume_gradient(
        neighbours,
        &reverse_pairs(neighbours),
        volumes,
        &derivatives,
    ))
}

/// `input.gradient` corrected as `choice` asks (`None`: no correction), and what it cost.
fn correct<const D: usize>(
    choice: CorrectionChoice,
    factor_memory: Option<u64>,
    input: &CorrectionInput<'_, D>,
) -> Result<Option<(Gradient<D>, CorrectionReport)>, CorrectionError> {
    let start = Instant::now();
    let r = match choice {
        CorrectionChoice::None => return Ok(None),
        CorrectionChoice::Exact => correct_exact(input, factor_memory)?,
        CorrectionChoice::Approximate { tolerance } => correct_approximate(
            input,
            tolerance,
            APPROXIMATE_MAX_ITERATIONS,
            Solver::default(),
        )?,
    };
    let report = CorrectionReport {
        seconds: start.elapsed().as_secs_f64(),
        nonzeros: r.matrix_nonzeros,
        iterations: r.iterations,
        converged: r.iterations.map(|_| r.converged),
    };
    Ok(Some((r.gradient, report)))
}

/// Builds the operators of `cloud` (`spec` of its lattice, needed for the boundary points of an
/// embedded cloud) and corrects the gradient as `spec` asks.
///
/// `kernel` has the support `H` of the nominal spacing `h`. On a graded cloud (local spacings
/// `h_i`, [`PointCloud::node_spacing`]) node `i` has support `H_i = H h_i / h`, a pair the
/// support `H_ij = (H_i + H_j)/2` ([`find_neighbours_variable`], [`PairKernels::variable`]),
/// the Voronoi stencils are certified node by node and the boundary points pair within
/// `1.5 h_i`; a uniform cloud gives exactly the operators of one support `H`.
///
/// With `spec.cracks`, the stencils follow the visibility criterion (no pair across a crack)
/// and the Voronoi cells are cut by the cracks, whose faces join the boundary terms at nodes
/// ([`voronoi_cells_2d_cracked`](crate::volume::voronoi_cells_2d_cracked)); the crack faces are
/// then traction-free unless a condition is put on them. Only terms at nodes see the crack
/// faces, so an embedded cloud with cracks needs [`BoundaryChoice::Nodes`]. No node may lie on
/// a crack.
///
/// # Errors
/// [`DiscretiseError`], naming the stage that failed.
pub fn discretise<const D: usize>(
    cloud: &PointCloud<D>,
    lattice: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
) -> Result<Discretisation<D>, DiscretiseError>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut timings = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |timings: &mut Vec<(&'static str, f64)>, stage: &'static str| {
        timings.push((stage, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    let points = &cloud.points;
    check_supported(cloud, lattice, spec)?;
    let scales: Option<Vec<f64>> = cloud
        .node_spacing
        .as_ref()
        .map(|hi| hi.iter().map(|h| h / cloud.spacing).collect());
    let scales = scales.as_deref();
    let integrated = match spec.volumes {
        VolumeChoice::Integrated(grid) => Some(grid),
        _ => None,
    };
    // Partition-of-unity volumes couple every pair of nodes whose supports overlap.
    let reach = match integrated {
        Some(_) => 2.0 * kernel.support() * (1.0 + 1e-9),
        None => kernel.support(),
    };
    let (geometric, _) = stencils(points, reach, scales, spec.search)?;
    // Partition-of-unity volumes see cracks through their shape functions, point by point.
    let cut = match integrated {
        Some(_) => None,
        None => visible(points, &geometric, &spec.cracks)?,
    };
    let neighbours = cut.as_ref().unwrap_or(&geometric);
    let kernels = pair_kernels(points, neighbours, kernel, scales)?;
    let bodies = Bodies::new(neighbours);
    lap(&mut timings, "neighbours");
    let cells = voronoi_cells(cloud, &geometric, kernel.support(), scales, domain, spec)?;
    let (volumes, integrated_derivatives) = match spec.volumes {
        VolumeChoice::Shepard => (shepard_volumes(neighbours, &kernels), None),
        VolumeChoice::Voronoi => (cells.volumes.clone(), None),
        VolumeChoice::Integrated(grid) => {
            let (h, cracks) = (cloud.spacing, &spec.cracks);
            let pu = partition_volumes(points, neighbours, kernel, domain, h, grid, cracks)?;
            (pu.volumes, Some(pu.derivatives))
        }
    };
    let boundary = match &integrated_derivatives {
        Some(derivatives) => {
            let terms: Vec<Point<D>> = (0..points.len())
                .map(|i| -derivatives.translation_rate(neighbours, i))
                .collect();
            BoundaryModel::Nodes(node_boundary_terms(points, &terms, &[], &bodies, &volumes)?)
        }
        None => BoundaryModel::new(
            cloud,
            lattice,
            domain,
            &cells,
            &volumes,
            &bodies,
            spec.boundary,
        )?,
    };
    lap(&mut timings, "volumes");
    let gradient = base_gradient(
        cloud,
        neighbours,
        &kernels,
        &volumes,
        integrated_derivatives,
        domain,
        spec,
    )?;
    let reverse = reverse_pairs(neighbours);
    let c = boundary.compatibility_vectors(&gradient, neighbours, &reverse, &volumes);
    let initial_compatibility = compatibility(&c, &volumes);
    lap(&mut timings, "gradient");
    // The kernel gradients have served: only the values enter the correction and the run.
    let kernel_values = kernels.value;
    drop(kernels.gradient);
    let input = CorrectionInput {
        matrix_volumes: boundary.matrix_volumes(),
        ..CorrectionInput::new(points, neighbours, &kernel_values, &volumes, &gradient, &c)
    };
    let (gradient, compatibility_vectors, correction) =
        match correct(spec.correction, spec.factor_memory, &input)? {
            None => (gradient, c, None),
            Some((corrected, report)) => {
                let c = boundary.compatibility_vectors(&corrected, neighbours, &reverse, &volumes);
                (corrected, c, Some(report))
            }
        };
    let measure = compatibility(&compatibility_vectors, &volumes);
    lap(&mut timings, "correction");
    Ok(Discretisation {
        neighbours: cut.unwrap_or(geometric),
        bodies,
        kernel_values,
        cells,
        volumes,
        boundary,
        gradient,
        reverse,
        compatibility_vectors,
        initial_compatibility,
        compatibility: measure,
        correction,
        timings,
    })
}
