//! The per-node rules of the adaptation: how far a node wants to move (the uniform-pressure
//! flow), and where the domain lets it go (free interior nodes kept off ∂Ω, boundary nodes
//! sliding on ∂Ω, sharp boundary points fixed). Every function is a map over nodes in which
//! node `i` writes only its own result, so parallel results equal serial ones bit for bit.

use rayon::prelude::*;

use crate::cloud::{project_to_level, NodeKind, PointCloud};
use crate::geometry::{normal, Sdf};
use crate::Point;

/// Offset of the probes that detect a sharp boundary point, over `h_i`.
const SHARP_PROBE: f64 = 1e-3;

/// A boundary node is fixed when two of its probe normals differ by more than this angle
/// (cosine of about 8°): corners and edges, where sliding would round the shape off.
const SHARP_COSINE: f64 = 0.99;

/// Tolerance of the projections onto a level set, over `h_i`.
const PROJECTION_TOLERANCE: f64 = 1e-12;

/// Halvings of a move that would take an interior node past its limit, before it stays put.
const SCALE_BACK_HALVINGS: usize = 30;

/// How the domain lets a node move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// An interior node: any move that keeps it inside, away from ∂Ω by the margin.
    Free,
    /// A boundary node on a smooth part of ∂Ω: the tangential part of its move, then a
    /// projection back onto `φ = 0`.
    Slide,
    /// A boundary node at a sharp point of ∂Ω (a corner, an edge): it does not move.
    Fixed,
}

/// The motion of every node: interior nodes are [`Motion::Free`]; a boundary node is
/// [`Motion::Fixed`] when the unit normals `∇φ/|∇φ|` at the `2D` probes `x_i ± 10⁻³ h_i e_k`
/// are not all within about 8° of each other (or one is undefined), [`Motion::Slide`]
/// otherwise. On a box this fixes the corners (and in 3D the edges); on a disk nothing.
pub fn motions<const D: usize>(cloud: &PointCloud<D>, domain: &dyn Sdf<D>) -> Vec<Motion> {
    (0..cloud.len())
        .into_par_iter()
        .map(|i| match cloud.kinds[i] {
            NodeKind::Interior => Motion::Free,
            NodeKind::Boundary => {
                if is_sharp(domain, &cloud.points[i], SHARP_PROBE * cloud.spacing_of(i)) {
                    Motion::Fixed
                } else {
                    Motion::Slide
                }
            }
        })
        .collect()
}

/// Whether the normal of ∂Ω turns by more than about 8° within `probe` of `x`.
fn is_sharp<const D: usize>(domain: &dyn Sdf<D>, x: &Point<D>, probe: f64) -> bool {
    let mut normals = Vec::with_capacity(2 * D);
    for k in 0..D {
        for sign in [-1.0, 1.0] {
            let mut p = *x;
            p[k] += sign * probe;
            match normal(domain, &p) {
                Some(n) => normals.push(n),
                None => return true,
            }
        }
    }
    normals
        .iter()
        .enumerate()
        .any(|(a, n)| normals[a + 1..].iter().any(|m| n.dot(m) < SHARP_COSINE))
}

/// The proposed moves of the uniform-pressure flow, `δx_i = −α h_i² (∇*1)_i = α h_i² C_i / V_i`
/// (`docs/theory.md` §6: the force `−V_i ∇*_i P_u` of a uniform pressure, per unit volume, which
/// with Shepard volumes and the volume-derived dual is `P_u V_i⁻¹ ∂V_tot/∂x_i`), each shortened
/// to at most `max_move · h_i`.
pub fn proposed_moves<const D: usize>(
    cloud: &PointCloud<D>,
    compatibility_vectors: &[Point<D>],
    volumes: &[f64],
    step: f64,
    max_move: f64,
) -> Vec<Point<D>> {
    (0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let h = cloud.spacing_of(i);
            let delta = compatibility_vectors[i] * (step * h * h / volumes[i]);
            let length = delta.norm();
            let cap = max_move * h;
            if length > cap {
                delta * (cap / length)
            } else {
                delta
            }
        })
        .collect()
}

/// The positions after the moves `delta`, as the domain allows them:
/// - [`Motion::Free`]: `x_i + δ_i` if it stays at `φ ≤ ℓ_i = max(−margin · h_i, φ(x_i))` (a
///   node never ends closer to ∂Ω than the margin, or than it already was); otherwise that
///   point projected onto `φ = ℓ_i` (it slides along the limit), and if the projection fails
///   the move halved until the limit holds (at most 30 times, then no move);
/// - [`Motion::Slide`]: the tangential move `δ_i − (δ_i·n_i) n_i` projected back onto ∂Ω
///   (to `−10⁻¹² h_i ≤ φ ≤ 0`); no move if the projection fails, ends outside (`φ > 0`) or lands
///   farther than twice the tangential move (it jumped to another part of ∂Ω);
/// - [`Motion::Fixed`]: no move.
pub fn constrained_positions<const D: usize>(
    cloud: &PointCloud<D>,
    motions: &[Motion],
    delta: &[Point<D>],
    domain: &dyn Sdf<D>,
    margin: f64,
) -> Vec<Point<D>> {
    (0..cloud.len())
        .into_par_iter()
        .map(|i| {
            let x = cloud.points[i];
            let h = cloud.spacing_of(i);
            let tolerance = PROJECTION_TOLERANCE * h;
            match motions[i] {
                Motion::Fixed => x,
                Motion::Free => {
                    let limit = (-margin * h).max(domain.distance(&x));
                    free_move(domain, x, delta[i], limit, tolerance)
                }
                Motion::Slide => slide(domain, x, delta[i], tolerance),
            }
        })
        .collect()
}

/// An interior node's move under the limit `φ ≤ limit` (see [`constrained_positions`]).
fn free_move<const D: usize>(
    domain: &dyn Sdf<D>,
    x: Point<D>,
    delta: Point<D>,
    limit: f64,
    tolerance: f64,
) -> Point<D> {
    let target = x + delta;
    if domain.distance(&target) <= limit {
        return target;
    }
    // Aim a little inside the limit so that the projection's tolerance cannot put it past.
    let level = limit - 2.0 * tolerance;
    if let Some(p) = project_to_level(domain, target, level, tolerance) {
        if domain.distance(&p) <= limit && (p - x).norm() <= 2.0 * delta.norm() {
            return p;
        }
    }
    let mut t = 0.5;
    for _ in 0..SCALE_BACK_HALVINGS {
        let p = x + delta * t;
        if domain.distance(&p) <= limit {
            return p;
        }
        t *= 0.5;
    }
    x
}

/// A boundary node's tangential move, projected back onto ∂Ω (see [`constrained_positions`]).
/// The projection aims at `φ = −tolerance`, so that the node ends at `−2 tolerance ≤ φ ≤ 0`
/// (on ∂Ω, never outside); a node that does not move is projected the same way when it sits
/// outside by round-off.
fn slide<const D: usize>(
    domain: &dyn Sdf<D>,
    x: Point<D>,
    delta: Point<D>,
    tolerance: f64,
) -> Point<D> {
    let onto = |p: Point<D>| {
        project_to_level(domain, p, -tolerance, tolerance).filter(|q| domain.distance(q) <= 0.0)
    };
    let moved = normal(domain, &x).and_then(|n| {
        let tangential = delta - n * delta.dot(&n);
        onto(x + tangential).filter(|p| (p - x).norm() <= 2.0 * tangential.norm())
    });
    match moved {
        Some(p) => p,
        None if domain.distance(&x) > 0.0 => onto(x).unwrap_or(x),
        None => x,
    }
}
