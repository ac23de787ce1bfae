//! Dimension dispatch for the Voronoi cells: exact clipping in 2D, a sub-grid in 3D.

use super::{
    voronoi_cells_2d_cracked, voronoi_cells_2d_reach, voronoi_cells_3d, voronoi_derivatives_2d,
    VolumeDerivatives, VolumeError, VoronoiCells,
};
use crate::geometry::{Crack, Sdf};
use crate::neighbours::Neighbours;
use crate::Point;

/// The dimension `D` as a type, for the few algorithms whose method differs with `D`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dim<const D: usize>;

/// Voronoi cells clipped by `Ω` in dimension `D`: [`voronoi_cells_2d_cracked`] (exact; the
/// sample count is ignored), or [`voronoi_cells_2d_reach`] when `reach` gives the per-node
/// reach of variable-support stencils; [`voronoi_cells_3d`] (sub-grid of `samples_per_spacing`
/// cells per spacing, owners by a global nearest-node search, so `reach` is not needed; cracks
/// are 2D only and give [`VolumeError::CracksIn3d`]).
pub trait VoronoiCellsIn<const D: usize> {
    /// See the trait documentation.
    fn voronoi_cells(
        points: &[Point<D>],
        neighbours: &Neighbours,
        domain: &dyn Sdf<D>,
        samples_per_spacing: usize,
        cracks: &[Crack],
        reach: Option<&[f64]>,
    ) -> Result<VoronoiCells<D>, VolumeError>;

    /// `∂V_i/∂x_j` of the cells: [`voronoi_derivatives_2d`] in 2D without cracks,
    /// [`VolumeError::NoVoronoiDerivatives`] otherwise.
    fn voronoi_derivatives(
        points: &[Point<D>],
        neighbours: &Neighbours,
        domain: &dyn Sdf<D>,
        cracks: &[Crack],
    ) -> Result<VolumeDerivatives<D>, VolumeError>;
}

impl VoronoiCellsIn<2> for Dim<2> {
    fn voronoi_cells(
        points: &[Point<2>],
        neighbours: &Neighbours,
        domain: &dyn Sdf<2>,
        _samples_per_spacing: usize,
        cracks: &[Crack],
        reach: Option<&[f64]>,
    ) -> Result<VoronoiCells<2>, VolumeError> {
        match reach {
            Some(reach) => voronoi_cells_2d_reach(points, neighbours, domain, cracks, reach),
            None => voronoi_cells_2d_cracked(points, neighbours, domain, cracks),
        }
    }

    fn voronoi_derivatives(
        points: &[Point<2>],
        neighbours: &Neighbours,
        domain: &dyn Sdf<2>,
        cracks: &[Crack],
    ) -> Result<VolumeDerivatives<2>, VolumeError> {
        if !cracks.is_empty() {
            return Err(VolumeError::NoVoronoiDerivatives("cells cut by cracks"));
        }
        voronoi_derivatives_2d(points, neighbours, domain)
    }
}

impl VoronoiCellsIn<3> for Dim<3> {
    fn voronoi_cells(
        points: &[Point<3>],
        neighbours: &Neighbours,
        domain: &dyn Sdf<3>,
        samples_per_spacing: usize,
        cracks: &[Crack],
        _reach: Option<&[f64]>,
    ) -> Result<VoronoiCells<3>, VolumeError> {
        if !cracks.is_empty() {
            return Err(VolumeError::CracksIn3d);
        }
        voronoi_cells_3d(points, neighbours, domain, samples_per_spacing)
    }

    fn voronoi_derivatives(
        _points: &[Point<3>],
        _neighbours: &Neighbours,
        _domain: &dyn Sdf<3>,
        _cracks: &[Crack],
    ) -> Result<VolumeDerivatives<3>, VolumeError> {
        Err(VolumeError::NoVoronoiDerivatives(
            "3D cells (a sub-grid approximation)",
        ))
    }
}
