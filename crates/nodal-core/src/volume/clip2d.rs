//! Clipping a convex cell by an implicit 2D domain: `cell ∩ Ω` with exact-to-tolerance arcs.

use super::cell2d::cross;
use super::VolumeError;
use crate::geometry::{crossing, Sdf};
use crate::Point;

/// Largest bisection depth of a cell edge when certifying its sign (edge pieces down to
/// `2^-24` of the edge length).
const MAX_EDGE_DEPTH: u32 = 24;
/// Largest subdivision depth of a boundary arc (chords down to `2^-40` of the arc's chord).
const MAX_ARC_DEPTH: u32 = 40;
/// A chord is accepted when its midpoint moves by at most this fraction of the stencil radius `ρ` when projected
/// onto `φ = 0`; the parabolic correction below makes the area error `O(θ⁵)` per chord.
pub(super) const ARC_TOLERANCE: f64 = 1e-6;
/// Newton steps of the projection onto `φ = 0`.
const PROJECTION_STEPS: usize = 12;

/// `cell ∩ Ω` of one node: measure, `∫ n dS` and `∫ dS` over `∂Ω ∩ cell`, farthest vertex.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct ClippedCell {
    pub volume: f64,
    pub boundary: Point<2>,
    pub boundary_measure: f64,
    /// `max |v − x_i|` over the vertices of the clipped polygon (arc points included).
    pub reach: f64,
    /// The crack-face part of `boundary`, `∫ n dS` over the crack faces of the cell.
    pub face: Point<2>,
    /// `∫ dS` over the same faces (part of `boundary_measure`).
    pub face_length: f64,
    /// `∫ x dS` over the same faces (absolute coordinates).
    pub face_moment: Point<2>,
}

/// Clips the convex counter-clockwise polygon `cell` (coordinates relative to `centre = x_i`) by
/// `Ω = {φ < 0}`.
///
/// 1. Every edge is bisected until each piece is certified to keep one sign of `φ`, using that
///    `φ` is 1-Lipschitz (true of exact distances and of their min/max combinations):
///    `φ < 0` on `[p, q]` if `φ(p) + φ(q) + |q − p| < 0`, `φ ≥ 0` if `φ(p) + φ(q) − |q − p| ≥ 0`.
/// 2. Each run of outside vertices (`φ ≥ 0`) is replaced by the boundary arc from the exit point
///    `a` to the entry point `b` ([`crossing`] on the two sign-changing edges), through the
///    domain's feature points inside the cell, ordered by angle about the mean of the inside
///    vertices and crossings.
/// 3. Each arc chord `[p, q]` is refined at its midpoint projected onto `φ = 0` (Newton steps
///    `x ← x − φ ∇φ/|∇φ|²`) until the projection moves the midpoint by at most
///    `ARC_TOLERANCE · ρ`; each accepted chord adds the parabolic segment `⅔ |q − p| σ`
///    (`σ` the signed outward sagitta) to the area and `|q − p| + 8σ²/(3|q − p|)` to the length.
///
/// `Γ_i = Σ_runs R(b − a)` with `R(t) = (t_y, −t_x)` is exact whatever the arc: `∫ n dS` over a
/// curve from `a` to `b` telescopes. A tangential touch deeper than `2^-24` of an edge, a hole
/// entirely inside the cell, and corners that the domain does not list as features are missed.
pub(super) fn clip_cell(
    domain: &dyn Sdf<2>,
    features: &[Point<2>],
    centre: &Point<2>,
    cell: &[Point<2>],
    rho: f64,
    node: usize,
) -> Result<ClippedCell, VolumeError> {
    let verts = certified_vertices(domain, centre, cell);
    let inside: Vec<bool> = verts.iter().map(|(_, phi)| *phi < 0.0).collect();
    let m = verts.len();
    let geo = |source| VolumeError::Geometry { node, source };
    let Some(start) = inside.iter().position(|&b| b) else {
        return Ok(ClippedCell::default());
    };
    // Runs (exit a, entry b) of outside vertices, and the output polygon skeleton.
    let mut out: Vec<Point<2>> = Vec::with_capacity(m + 8);
    let mut runs: Vec<(usize, Point<2>, Point<2>)> = Vec::new(); // (position in `out`, a, b)
    let mut k = 0;
    while k < m {
        let idx = (start + k) % m;
        let v = verts[idx].0;
        out.push(v);
        let nxt = (idx + 1) % m;
        if inside[nxt] {
            k += 1;
            continue;
        }
        let a = crossing(domain, &(centre + v), &(centre + verts[nxt].0)).map_err(geo)? - centre;
        let mut l = k + 1;
        while !inside[(start + l) % m] {
            l += 1;
        }
        let (last_out, next_in) = (verts[(start + l - 1) % m].0, verts[(start + l) % m].0);
        let b = crossing(domain, &(centre + next_in), &(centre + last_out)).map_err(geo)? - centre;
        runs.push((out.len(), a, b));
        k = l;
    }
    let mut result = ClippedCell::default();
    if runs.is_empty() {
        result.volume = super::cell2d::polygon_area(&out);
        result.reach = out.iter().map(|v| v.norm()).fold(0.0, f64::max);
        return Ok(result);
    }
    // Reference point for ordering features along the arcs.
    let refs: Vec<Point<2>> = out
        .iter()
        .copied()
        .chain(runs.iter().flat_map(|r| [r.1, r.2]))
        .collect();
    let c = refs.iter().sum::<Point<2>>() / refs.len() as f64;
    let tol = 1e-12 * rho;
    let local: Vec<Point<2>> = features
        .iter()
        .map(|f| f - centre)
        .filter(|f| strictly_inside(&verts, f, tol))
        .collect();
    let mut polygon: Vec<Point<2>> = Vec::with_capacity(out.len() + 64);
    let mut area_correction = 0.0;
    let mut next_run = 0;
    for (pos, v) in out.iter().enumerate() {
        polygon.push(*v);
        while next_run < runs.len() && runs[next_run].0 == pos + 1 {
            let (_, a, b) = runs[next_run];
            next_run += 1;
            let mut nodes = vec![a];
            nodes.extend(features_on_arc(&local, &c, &a, &b, runs.len() == 1, tol));
            nodes.push(b);
            polygon.push(a);
            for w in nodes.windows(2) {
                let mut arc = Arc {
                    domain,
                    centre,
                    tol: ARC_TOLERANCE * rho,
                    points: &mut polygon,
                    area: 0.0,
                    length: 0.0,
                };
                arc.refine(w[0], w[1], 0);
                area_correction += arc.area;
                result.boundary_measure += arc.length;
            }
            let t = b - a;
            result.boundary += Point::from([t[1], -t[0]]);
        }
    }
    result.volume = super::cell2d::polygon_area(&polygon) + area_correction;
    result.reach = polygon.iter().map(|v| v.norm()).fold(0.0, f64::max);
    Ok(result)
}

/// The cell's vertices (relative to `centre`) with `φ`, edges bisected until each piece keeps a
/// certified sign or straddles a sign change.
fn certified_vertices(
    domain: &dyn Sdf<2>,
    centre: &Point<2>,
    cell: &[Point<2>],
) -> Vec<(Point<2>, f64)> {
    let phi = |p: &Point<2>| domain.distance(&(centre + p));
    let mut out = Vec::with_capacity(2 * cell.len());
    for (k, p) in cell.iter().enumerate() {
        let q = cell[(k + 1) % cell.len()];
        let (fp, fq) = (phi(p), phi(&q));
        out.push((*p, fp));
        split_edge(&phi, (*p, fp), (q, fq), 0, &mut out);
    }
    out
}

/// Pushes the interior split points of `[p, q]` (not `p`, not `q`) in order.
fn split_edge(
    phi: &dyn Fn(&Point<2>) -> f64,
    (p, fp): (Point<2>, f64),
    (q, fq): (Point<2>, f64),
    depth: u32,
    out: &mut Vec<(Point<2>, f64)>,
) {
    let len = (q - p).norm();
    let same_sign = (fp < 0.0) == (fq < 0.0);
    let certified = if fp < 0.0 {
        fp + fq + len < 0.0
    } else {
        fp + fq - len >= 0.0
    };
    if !same_sign || certified || depth >= MAX_EDGE_DEPTH {
        return;
    }
    let m = (p + q) * 0.5;
    let fm = phi(&m);
    split_edge(phi, (p, fp), (m, fm), depth + 1, out);
    out.push((m, fm));
    split_edge(phi, (m, fm), (q, fq), depth + 1, out);
}

/// `f` is inside the convex counter-clockwise polygon by more than `tol` from every edge line.
fn strictly_inside(verts: &[(Point<2>, f64)], f: &Point<2>, tol: f64) -> bool {
    let m = verts.len();
    (0..m).all(|k| {
        let (p, q) = (verts[k].0, verts[(k + 1) % m].0);
        let e = q - p;
        let len = e.norm();
        len == 0.0 || cross(&e, &(f - p)) > tol * len
    })
}

/// Features on the arc from `a` to `b`: counter-clockwise about `c`, strictly between `a` and
/// `b` (all of them when the cell has a single run), sorted by that angle.
fn features_on_arc(
    features: &[Point<2>],
    c: &Point<2>,
    a: &Point<2>,
    b: &Point<2>,
    single_run: bool,
    tol: f64,
) -> Vec<Point<2>> {
    let ra = a - c;
    let angle = |p: &Point<2>| {
        let r = p - c;
        let t = cross(&ra, &r).atan2(ra.dot(&r));
        if t < 0.0 {
            t + std::f64::consts::TAU
        } else {
            t
        }
    };
    let tb = angle(b);
    let mut on: Vec<(f64, Point<2>)> = features
        .iter()
        .filter(|f| (*f - a).norm() > tol && (*f - b).norm() > tol)
        .map(|f| (angle(f), *f))
        .filter(|(t, _)| single_run || *t < tb)
        .collect();
    on.sort_by(|x, y| x.0.total_cmp(&y.0));
    on.into_iter().map(|(_, f)| f).collect()
}

/// Accumulator of one refined arc piece: pushes the points after `p` into `points`.
struct Arc<'a> {
    domain: &'a dyn Sdf<2>,
    centre: &'a Point<2>,
    tol: f64,
    points: &'a mut Vec<Point<2>>,
    area: f64,
    length: f64,
}

impl Arc<'_> {
    /// Refines the chord `[p, q]` (relative coordinates; `p` already pushed) and pushes up to `q`.
    fn refine(&mut self, p: Point<2>, q: Point<2>, depth: u32) {
        let mid = (p + q) * 0.5;
        let projected = project(self.domain, &(self.centre + mid)).map(|x| x - self.centre);
        match projected {
            Some(mp) if (mp - mid).norm() > self.tol && depth < MAX_ARC_DEPTH => {
                self.refine(p, mp, depth + 1);
                self.refine(mp, q, depth + 1);
            }
            _ => {
                let t = q - p;
                let chord = t.norm();
                let sagitta = match projected {
                    Some(mp) if chord > 0.0 => cross(&(mp - mid), &t) / chord,
                    _ => 0.0,
                };
                self.area += 2.0 / 3.0 * chord * sagitta;
                self.length += if chord > 0.0 {
                    chord + 8.0 * sagitta * sagitta / (3.0 * chord)
                } else {
                    0.0
                };
                self.points.push(q);
            }
        }
    }
}

/// Newton projection onto `φ = 0`: `x ← x − φ(x) ∇φ(x)/|∇φ(x)|²`; `None` if `∇φ` vanishes or
/// the iteration does not reach `|φ| ≤ 1e-14 max(1, |x|_∞)`.
fn project(domain: &dyn Sdf<2>, x: &Point<2>) -> Option<Point<2>> {
    let mut x = *x;
    let tol = 1e-14 * x.amax().max(1.0);
    for _ in 0..PROJECTION_STEPS {
        let phi = domain.distance(&x);
        if phi.abs() <= tol {
            return Some(x);
        }
        let g = domain.gradient(&x);
        let g2 = g.norm_squared();
        if !(g2 > 0.0 && g2.is_finite()) {
            return None;
        }
        x -= g * (phi / g2);
    }
    (domain.distance(&x).abs() <= 1e3 * tol).then_some(x)
}
