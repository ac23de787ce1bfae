//! Voronoi cells cut by cracks in 2D: the node keeps its side, the piece beyond the crack goes
//! to a node that sees it, and the crack faces add `∫ n dS` to the boundary terms.

use super::cell2d::{clip_half_plane, cross, polygon_area};
use super::VolumeError;
use crate::geometry::{crossing, Crack, Sdf};
use crate::Point;

/// A piece of a convex cell cut off by a crack: its polygon relative to the cell's node, and the
/// crack face it carries, `∫_{face ∩ Ω} n dS` (outward of the piece) and its length.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Piece {
    /// Counter-clockwise convex polygon, relative to the cell's node.
    pub polygon: Vec<Point<2>>,
    /// `∫ n dS` over the crack faces of the piece inside `Ω`.
    pub face: Point<2>,
    /// `∫ dS` over the same faces.
    pub face_length: f64,
    /// `∫ (x − x_i) dS` over the same faces, relative to the cell's node (their first moment:
    /// the length times the position of their midpoint).
    pub face_moment: Point<2>,
}

/// The cell of one node after the cuts: the piece on the node's side, and the pieces beyond
/// each crack that crosses it (with the index of that crack).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CutCell {
    /// The node's own piece.
    pub kept: Piece,
    /// The pieces cut off, each with its crack.
    pub beyond: Vec<(usize, Piece)>,
}

/// Cuts the convex cell `cell` (relative to `centre = x_i`) by every crack that **crosses it
/// entirely**: the chord of the cell along the crack line lies inside the crack segment. The cell is split along the line into two convex pieces; the node keeps its side
/// `{σ_i g ≥ 0}` (`g` the signed distance to the crack line, [`Crack::side`],
/// `σ_i = sign g(x_i)`), whose crack face has outward normal `−σ_i n` (`n` the crack's left
/// normal); the piece beyond gets `+σ_i n`. Each face term is `± n ℓ` with `ℓ` the length of the
/// chord inside `Ω` (a chord is assumed to leave `Ω` at most once). A cell with an edge on the
/// crack line (a lattice with the crack between two rows) is not cut, but that edge's part
/// within the crack is a face of the node: `Γ_i −= σ_i n ℓ`.
///
/// A cell holding a crack tip is not cut: its part of the slit has both faces inside the cell,
/// whose normals cancel, so `Γ_i` is unchanged and the tip's cell stays connected around the
/// tip. Cracks are applied in order to the kept piece; pieces beyond are not cut again (cracks
/// must be farther apart than a cell).
///
/// # Errors
/// [`VolumeError::NodeOnCrack`] if a crack must cut the cell of a node on its line.
pub(super) fn cut_by_cracks(
    domain: &dyn Sdf<2>,
    centre: &Point<2>,
    cell: Vec<Point<2>>,
    cracks: &[Crack],
    node: usize,
) -> Result<CutCell, VolumeError> {
    let mut kept = Piece {
        polygon: cell,
        face: Point::zeros(),
        face_length: 0.0,
        face_moment: Point::zeros(),
    };
    let mut beyond = Vec::new();
    let tol = 1e-12 * kept.polygon.iter().map(|v| v.amax()).fold(0.0, f64::max);
    for (k, crack) in cracks.iter().enumerate() {
        let Some(meet) = meeting(&kept.polygon, crack, centre, tol) else {
            continue;
        };
        let g0 = crack.side(centre);
        if g0 == 0.0 {
            return Err(VolumeError::NodeOnCrack { node, crack: k });
        }
        let sigma = g0.signum();
        let n = crack.left_normal();
        let (a, b) = match meet {
            Meeting::Split(a, b) => (a, b),
            Meeting::Faces(faces) => {
                for (a, b) in faces {
                    let (length, middle) = part_inside(domain, centre, &a, &b, node)?;
                    kept.face -= sigma * n * length;
                    kept.face_length += length;
                    kept.face_moment += middle * length;
                }
                continue;
            }
        };
        let (length, middle) = part_inside(domain, centre, &a, &b, node)?;
        kept.face -= sigma * n * length;
        kept.face_length += length;
        kept.face_moment += middle * length;
        let mut own = Vec::with_capacity(kept.polygon.len() + 1);
        let mut other = Vec::with_capacity(kept.polygon.len() + 1);
        clip_half_plane(&kept.polygon, &(-sigma * n), g0.abs(), &mut own);
        clip_half_plane(&kept.polygon, &(sigma * n), -g0.abs(), &mut other);
        kept.polygon = own;
        let piece = Piece {
            polygon: other,
            face: sigma * n * length,
            face_length: length,
            face_moment: middle * length,
        };
        beyond.push((k, piece));
    }
    Ok(CutCell { kept, beyond })
}

/// How a crack meets a convex cell (coordinates relative to the node).
enum Meeting {
    /// The crack line crosses the cell along the chord `[a, b]`, inside the crack segment.
    Split(Point<2>, Point<2>),
    /// Edges of the cell lie on the crack line; each `[a, b]` is the part of one within the
    /// segment.
    Faces(Vec<(Point<2>, Point<2>)>),
}

/// How `crack` meets the convex polygon: vertices within `tol` of the line count as on it.
/// A chord counts when both its ends lie within the segment (to a relative `1e-9`, so a tip on
/// a cell vertex still counts); an edge on the line counts for its part within the segment.
fn meeting(polygon: &[Point<2>], crack: &Crack, centre: &Point<2>, tol: f64) -> Option<Meeting> {
    let g: Vec<f64> = polygon
        .iter()
        .map(|v| {
            let g = crack.side(&(centre + v));
            if g.abs() <= tol {
                0.0
            } else {
                g
            }
        })
        .collect();
    let m = polygon.len();
    let t = crack.end - crack.start;
    let along = |x: &Point<2>| (centre + x - crack.start).dot(&t) / t.norm_squared();
    let slack = 1e-9;
    if g.iter().any(|&x| x > 0.0) && g.iter().any(|&x| x < 0.0) {
        let mut ends = Vec::with_capacity(2);
        for k in 0..m {
            let (p, q, gp, gq) = (polygon[k], polygon[(k + 1) % m], g[k], g[(k + 1) % m]);
            if gp == 0.0 {
                ends.push(p);
            } else if gp * gq < 0.0 {
                ends.push(p + (q - p) * (gp / (gp - gq)));
            }
        }
        let within = |x: &Point<2>| {
            let s = along(x);
            s > -slack && s < 1.0 + slack
        };
        return match ends[..] {
            [a, b] if within(&a) && within(&b) => Some(Meeting::Split(a, b)),
            _ => None,
        };
    }
    // Edges on the line (several when clipping left collinear duplicates), clipped to the crack.
    let at = |s: f64| crack.start + t * s - centre;
    let faces: Vec<(Point<2>, Point<2>)> = (0..m)
        .filter(|&k| g[k] == 0.0 && g[(k + 1) % m] == 0.0)
        .map(|k| {
            let (p, q) = (polygon[k], polygon[(k + 1) % m]);
            (along(&p).clamp(0.0, 1.0), along(&q).clamp(0.0, 1.0))
        })
        .filter(|(sp, sq)| sp != sq)
        .map(|(sp, sq)| (at(sp), at(sq)))
        .collect();
    (!faces.is_empty()).then_some(Meeting::Faces(faces))
}

/// The length of `[a, b] ∩ Ω` and the midpoint of that part, for `a`, `b` relative to
/// `centre` (the midpoint relative to it too), assuming the segment leaves `Ω` at most once.
fn part_inside(
    domain: &dyn Sdf<2>,
    centre: &Point<2>,
    a: &Point<2>,
    b: &Point<2>,
    node: usize,
) -> Result<(f64, Point<2>), VolumeError> {
    let geo = |source| VolumeError::Geometry { node, source };
    let (a, b) = (centre + a, centre + b);
    let (p, q) = match (domain.distance(&a) < 0.0, domain.distance(&b) < 0.0) {
        (true, true) => (a, b),
        (true, false) => (a, crossing(domain, &a, &b).map_err(geo)?),
        (false, true) => (crossing(domain, &b, &a).map_err(geo)?, b),
        (false, false) => return Ok((0.0, Point::zeros())),
    };
    Ok(((q - p).norm(), (p + q) * 0.5 - centre))
}

/// Area centroid `(1 / 6A) Σ_k (p_k + p_{k+1}) (p_k × p_{k+1})` of a polygon (its vertex mean if
/// the area vanishes).
pub(super) fn centroid(polygon: &[Point<2>]) -> Point<2> {
    let m = polygon.len();
    let area = polygon_area(polygon);
    if area.abs() == 0.0 {
        return polygon.iter().sum::<Point<2>>() / m.max(1) as f64;
    }
    (0..m)
        .map(|k| {
            let (p, q) = (polygon[k], polygon[(k + 1) % m]);
            (p + q) * cross(&p, &q)
        })
        .sum::<Point<2>>()
        / (6.0 * area)
}

/// The node that takes a piece cut off the cell of `node` by `crack`: among `candidates`, the
/// nearest to the piece's centroid `c` (absolute) that lies on the other side of that crack from
/// `node` and sees `c` (no crack crosses `[c, x_j]`).
///
/// # Errors
/// [`VolumeError::OrphanPiece`] if no candidate qualifies.
pub(super) fn owner_of_piece(
    points: &[Point<2>],
    candidates: &[u32],
    cracks: &[Crack],
    node: usize,
    crack: usize,
    c: &Point<2>,
) -> Result<usize, VolumeError> {
    let side = cracks[crack].side(&points[node]).signum();
    candidates
        .iter()
        .map(|&j| j as usize)
        .filter(|&j| cracks[crack].side(&points[j]) * side < 0.0)
        .filter(|&j| !cracks.iter().any(|k| k.crosses(c, &points[j])))
        .min_by(|&a, &b| {
            (points[a] - c)
                .norm_squared()
                .total_cmp(&(points[b] - c).norm_squared())
        })
        .ok_or(VolumeError::OrphanPiece { node, crack })
}
