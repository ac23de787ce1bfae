//! `∂V_i/∂x_j` of 2D Voronoi volumes clipped by a fixed domain (Serrano & Español 2001).

use rayon::prelude::*;

use super::cell2d::{bisector_cell, largest_stencil_radius};
use super::{check_inputs, VolumeDerivatives, VolumeError};
use crate::geometry::{crossing, Sdf};
use crate::neighbours::Neighbours;
use crate::Point;

/// A polygon edge lies on the bisector of `e` when both its ends satisfy `|v·e − |e|²/2|` below
/// this fraction of `|e|²`.
const ON_BISECTOR: f64 = 1e-10;

/// The derivatives of the Voronoi volumes `V_i = |cell_i ∩ Ω|` of
/// [`voronoi_cells_2d`](super::voronoi_cells_2d) with Ω fixed. Moving `x_j` moves only the face `f_ij` between
/// the cells of `i` and `j` (the bisector of `x_i`, `x_j`), whose points `y` travel along the
/// normal `n_ij = (x_j − x_i)/r_ij` at the rate `(x_j − y)·δx_j / r_ij`; hence, with `A_ij`
/// the length of `f_ij ∩ Ω` and `c_ij` its midpoint,
///
/// `∂V_i/∂x_j = A_ij (x_j − c_ij) / r_ij`,  `∂V_i/∂x_i = Σ_j A_ij (c_ij − x_i) / r_ij`.
///
/// Writing `x_j − c_ij = (r_ij/2) n_ij + (m_ij − c_ij)` (`m_ij` the midpoint of the pair) gives
/// the Serrano–Español form. Their sum `Σ_j A_ij n_ij = −Γ_i` is the translation rate of
/// [`VolumeDerivatives`]: interior cells are translation invariant without Ω.
///
/// The faces are those of the bisector cells of [`voronoi_cells_2d`](super::voronoi_cells_2d)
/// on the same stencils (which certifies them); a face is clipped to Ω at the crossing of its
/// end points, so a face that leaves and re-enters Ω inside one cell (a non-convex notch smaller
/// than a cell) is mis-measured. Cracks are not supported.
///
/// # Errors
/// [`VolumeError::LengthMismatch`], [`VolumeError::NonFinitePoint`], and
/// [`VolumeError::Geometry`] if a crossing fails.
pub fn voronoi_derivatives_2d(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
) -> Result<VolumeDerivatives<2>, VolumeError> {
    check_inputs(points, neighbours)?;
    let rho = largest_stencil_radius(points, neighbours);
    let rows: Vec<(Point<2>, Vec<Point<2>>)> = (0..points.len())
        .into_par_iter()
        .map(|i| node_derivatives(points, neighbours, domain, rho, i))
        .collect::<Result<_, _>>()?;
    let mut derivatives = VolumeDerivatives {
        diagonal: Vec::with_capacity(points.len()),
        pairs: Vec::with_capacity(neighbours.pair_count()),
    };
    for (diagonal, pairs) in rows {
        derivatives.diagonal.push(diagonal);
        derivatives.pairs.extend(pairs);
    }
    Ok(derivatives)
}

/// `(∂V_i/∂x_i, [∂V_i/∂x_j for j ∈ N(i)])`.
fn node_derivatives(
    points: &[Point<2>],
    neighbours: &Neighbours,
    domain: &dyn Sdf<2>,
    rho: f64,
    i: usize,
) -> Result<(Point<2>, Vec<Point<2>>), VolumeError> {
    let x = points[i];
    let cell = bisector_cell(points, neighbours, i, rho);
    let mut diagonal = Point::<2>::zeros();
    let mut pairs = Vec::with_capacity(neighbours.neighbours(i).len());
    for &j in neighbours.neighbours(i) {
        let e = points[j as usize] - x;
        let r = e.norm();
        let half = 0.5 * e.norm_squared();
        let on_face = |v: &Point<2>| (v.dot(&e) - half).abs() <= ON_BISECTOR * e.norm_squared();
        let mut derivative = Point::<2>::zeros();
        for k in 0..cell.len() {
            let (p, q) = (cell[k], cell[(k + 1) % cell.len()]);
            if !(on_face(&p) && on_face(&q)) {
                continue;
            }
            let Some((a, b)) = clip_segment(domain, &(x + p), &(x + q))
                .map_err(|source| VolumeError::Geometry { node: i, source })?
            else {
                continue;
            };
            let length = (b - a).norm();
            let midpoint = 0.5 * (a + b);
            derivative += (points[j as usize] - midpoint) * (length / r);
            diagonal += (midpoint - x) * (length / r);
        }
        pairs.push(derivative);
    }
    Ok((diagonal, pairs))
}

/// The part of the segment `[a, b]` in the closed domain `φ ≤ 0`, found from the signs at its
/// ends (one crossing at most); `None` when both ends are outside or on `∂Ω` with the other out.
fn clip_segment(
    domain: &dyn Sdf<2>,
    a: &Point<2>,
    b: &Point<2>,
) -> Result<Option<(Point<2>, Point<2>)>, crate::geometry::GeometryError> {
    let (phi_a, phi_b) = (domain.distance(a), domain.distance(b));
    Ok(match (phi_a <= 0.0, phi_b <= 0.0) {
        (true, true) => Some((*a, *b)),
        (true, false) if phi_a < 0.0 => Some((*a, crossing(domain, a, b)?)),
        (false, true) if phi_b < 0.0 => Some((crossing(domain, b, a)?, *b)),
        _ => None,
    })
}
