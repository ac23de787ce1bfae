//! Exact 2D Voronoi volumes clipped by the domain, and their boundary weights.

use rayon::prelude::*;

use super::cell2d::{bisector_cell, largest_stencil_radius};
use super::clip2d::{clip_cell, ClippedCell};
use super::crack2d::{centroid, cut_by_cracks, owner_of_piece};
use super::{check_inputs, CrackFace, VolumeError, VoronoiCells};
use crate::geometry::{Crack, Sdf};
use crate::neighbours::Neighbours;
use crate::Point;

/// Voronoi cells of the nodes restricted to `Ω`, in 2D: `V_i = |cell_i ∩ Ω|`,
/// `Γ_i = ∫_{∂Ω ∩ cell_i} n dS`, `s_i = ∫_{∂Ω ∩ cell_i} dS`.
///
/// **Cell.** `cell_i = {y : |y − x_i| ≤ |y − x_j| ∀ j ∈ N(i)}`, built by cutting the square of
/// half-width `ρ = max_{i, j ∈ N(i)} |x_j − x_i|` (the stencil radius: the longest pair of the
/// stencil set) centred on `x_i` with the bisectors of the stencil. The cell is **certified**
/// when every vertex of `cell_i ∩ Ω` lies within `ρ / 2` of `x_i`: then every point of it is
/// closer to `x_i` than to any node outside the stencil (for a uniform search radius `H`, as
/// [`find_neighbours`](crate::neighbours::find_neighbours) makes, those are at distance
/// `≥ H > ρ`), so it is the true Voronoi cell restricted to `Ω`. The square is larger than that
/// disk, so a certified cell never touches it and its size does not matter beyond `ρ / 2`;
/// taking it no larger than `ρ` keeps the outward part of boundary cells short (fewer sign
/// changes of `φ` along an edge). Cells that reach the square fail certification. At
/// `H = 2.6 h` lattice and fitted clouds certify; embedded clouds with jitter may not (a cell
/// along the boundary reaches about `1.3 h` from its node), so use `H ≥ 3 h` there.
///
/// **Clipping by Ω** (see the module notes): outside runs of the polygon are replaced by the
/// boundary arc between the two crossings, through the domain's corner features, and curved arcs
/// are refined until the projection of each chord midpoint moves by at most `1e-6 ρ`, with a
/// parabolic correction of each chord's segment. Measured: `Σ V_i` within `3e-13` relative of the
/// exact area for the disk and the plate with a hole (fitted and embedded clouds).
/// `Γ_i` is exact up to the crossings' accuracy: `∫ n dS` over an arc from `a` to `b` is
/// `R(b − a)`, `R(t) = (t_y, −t_x)`, so `Σ_i Γ_i = 0` to round-off.
///
/// For fitted clouds, `Γ_b` and `s_b` of the boundary nodes are the boundary weights of
/// `docs/theory.md` §1 (boundary nodes own the whole boundary, since interior nodes are at least `h/2`
/// inside). Per-node work is independent (rayon), so the result equals the serial one.
///
/// # Errors
/// [`VolumeError::LengthMismatch`] if `points` and `neighbours` disagree on the node count,
/// [`VolumeError::NonFinitePoint`], [`VolumeError::UncertifiedCell`] naming the first node (in
/// index order) whose cell is not certified, [`VolumeError::Geometry`] if a crossing fails.
pub fn voronoi_cells_2d(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
) -> Result<VoronoiCells<2>, VolumeError> {
    voronoi_cells_2d_cracked(points, neighbours, domain, &[])
}

/// [`voronoi_cells_2d`] of a domain with straight `cracks` (slits): the cells of the uncracked
/// domain tile `Ω`; each cell that a crack crosses entirely is split along it, the node keeps
/// its side and the piece beyond goes to the nearest node of `N(i)` on the other side that sees
/// the piece's centroid. The pieces still tile `Ω`, so `Σ_i V_i = |Ω|`; the crack faces add
/// `∫_{crack ∩ cell_j} n dS` (normal away from node `j`'s side) to `Γ_j` and their length to
/// `s_j`, and since both faces of every chord are counted once each, `Σ_i Γ_i = 0` still
/// telescopes. Cells holding a crack tip are not cut (both faces of their part of the slit are
/// inside and cancel). See `crack2d.rs` for the cut.
///
/// `neighbours` are the geometric stencils (before the visibility criterion): they certify
/// the uncracked cells.
///
/// # Errors
/// Those of [`voronoi_cells_2d`], [`VolumeError::NodeOnCrack`], [`VolumeError::OrphanPiece`].
pub fn voronoi_cells_2d_cracked(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
    cracks: &[Crack],
) -> Result<VoronoiCells<2>, VolumeError> {
    check_inputs(points, neighbours)?;
    let rho = largest_stencil_radius(points, neighbours);
    voronoi_cells_2d_reach(points, neighbours, domain, cracks, &vec![rho; points.len()])
}

/// [`voronoi_cells_2d_cracked`] of stencils whose reach differs from node to node: every node
/// within `reach[i] = ρ_i` of `x_i` is in `N(i)` (variable-support stencils
/// `|x_j − x_i| < (H_i + H_j)/2` have `ρ_i = (H_i + min_j H_j)/2`). Node `i`'s cell is cut
/// from the square of half-width `ρ_i` and certified when it lies within `ρ_i / 2` of `x_i`
/// (any node outside `N(i)` is at least `ρ_i` away, so its bisector is beyond `ρ_i / 2`).
/// [`voronoi_cells_2d_cracked`] is this with `ρ_i = ρ` for every node.
///
/// # Errors
/// Those of [`voronoi_cells_2d_cracked`], and [`VolumeError::LengthMismatch`] if `reach` and
/// `points` differ in length.
pub fn voronoi_cells_2d_reach(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
    cracks: &[Crack],
    reach: &[f64],
) -> Result<VoronoiCells<2>, VolumeError> {
    check_inputs(points, neighbours)?;
    if reach.len() != points.len() {
        return Err(VolumeError::LengthMismatch {
            what: "stencil reach",
            len: reach.len(),
            expected: points.len(),
        });
    }
    let features: Vec<Point<2>> = domain
        .feature_points()
        .into_iter()
        .filter(|f| domain.distance(f).abs() <= 1e-12 * f.amax().max(1.0))
        .collect();
    let pieces: Vec<(ClippedCell, Vec<Beyond>)> = (0..points.len())
        .into_par_iter()
        .map(|i| cell_of(points, neighbours, domain, &features, cracks, reach[i], i))
        .collect::<Result<_, _>>()?;
    let mut cells: Vec<ClippedCell> = pieces.iter().map(|p| p.0).collect();
    for (i, (_, beyond)) in pieces.iter().enumerate() {
        for b in beyond {
            let candidates = neighbours.neighbours(i);
            let j = owner_of_piece(points, candidates, cracks, i, b.crack, &b.centroid)?;
            cells[j].volume += b.cell.volume;
            cells[j].boundary += b.cell.boundary;
            cells[j].boundary_measure += b.cell.boundary_measure;
            cells[j].face += b.cell.face;
            cells[j].face_length += b.cell.face_length;
            cells[j].face_moment += b.cell.face_moment;
        }
    }
    let crack_faces = cells
        .iter()
        .enumerate()
        .filter(|(_, c)| c.face_length > 0.0)
        .map(|(node, c)| CrackFace {
            node,
            term: c.face,
            centre: c.face_moment / c.face_length,
        })
        .collect();
    Ok(VoronoiCells {
        volumes: cells.iter().map(|c| c.volume).collect(),
        boundary: cells.iter().map(|c| c.boundary).collect(),
        boundary_measure: cells.iter().map(|c| c.boundary_measure).collect(),
        crack_faces,
    })
}

/// A clipped piece of a cell beyond a crack, to be handed to another node.
struct Beyond {
    crack: usize,
    centroid: Point<2>,
    cell: ClippedCell,
}

/// The clipped, certified cell of node `i` cut by the cracks, and the clipped pieces beyond.
fn cell_of(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
    features: &[Point<2>],
    cracks: &[Crack],
    rho: f64,
    i: usize,
) -> Result<(ClippedCell, Vec<Beyond>), VolumeError> {
    let uncertified = |distance| VolumeError::UncertifiedCell {
        node: i,
        distance,
        limit: 0.5 * rho,
    };
    if neighbours.neighbours(i).is_empty() {
        return Err(uncertified(f64::INFINITY));
    }
    let cell = bisector_cell(points, neighbours, i, rho);
    let cut = cut_by_cracks(domain, &points[i], cell, cracks, i)?;
    let clip = |piece: &super::crack2d::Piece| {
        clip_cell(domain, features, &points[i], &piece.polygon, rho, i).map(|mut c| {
            c.boundary += piece.face;
            c.boundary_measure += piece.face_length;
            c.face = piece.face;
            c.face_length = piece.face_length;
            c.face_moment = points[i] * piece.face_length + piece.face_moment;
            c
        })
    };
    let clipped = clip(&cut.kept)?;
    if clipped.reach >= 0.5 * rho {
        return Err(uncertified(clipped.reach));
    }
    let mut beyond = Vec::with_capacity(cut.beyond.len());
    for (crack, piece) in &cut.beyond {
        let cell = clip(piece)?;
        if cell.volume > 0.0 {
            beyond.push(Beyond {
                crack: *crack,
                centroid: points[i] + centroid(&piece.polygon),
                cell,
            });
        }
    }
    Ok((clipped, beyond))
}
