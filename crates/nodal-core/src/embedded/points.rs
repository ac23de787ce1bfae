//! [`BoundaryPoints`]: inside/outside pairs cut by `∂Ω`, their normals and weights.

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::weights::node_shares;
use super::EmbeddedError;
use crate::geometry::{crossing, normal, Sdf};
use crate::neighbours::{Bodies, CellList};
use crate::volume::{body_precondition_gap, fix_body_boundary_weights, PreconditionGap};
use crate::Point;

/// Boundary points `b = (i, o)` of an embedded cloud (`docs/theory.md` §4; Fougeron & Aubry,
/// CMAME 343, 2019): `x_b` is where the segment `[x_i, x_o]` from an inside node `i` to an
/// outside site `o` crosses `∂Ω`, `n_b = ∇φ(x_b)/|∇φ(x_b)|` the outward unit normal, `s_b` the
/// scalar measure, so that `Σ_b s_b f(x_b) ≈ ∫_∂Ω f dS` and `Γ_b = s_b n_b`.
///
/// Points are stored by ascending inside node `i(b)` (then ascending outside site), so the
/// points of node `i`, `B(i)`, are contiguous ([`offsets`](Self::offsets)).
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryPoints<const D: usize> {
    /// `i(b)`, the inside node of each point, ascending.
    pub inside: Vec<u32>,
    /// `x_b ∈ ∂Ω`.
    pub position: Vec<Point<D>>,
    /// `n_b`, unit outward normal at `x_b`.
    pub normal: Vec<Point<D>>,
    /// `s_b`, the scalar measure.
    pub measure: Vec<f64>,
}

impl<const D: usize> BoundaryPoints<D> {
    /// Pairs every node `i` whose cell touches the boundary (`node_measures[i] = s_i > 0`) with
    /// the outside sites `o` within `pair_radius` (`|x_o − x_i| < pair_radius`), or, if there is
    /// none, with the single nearest outside site; `x_b = crossing(φ, x_i, x_o)`, `n_b` from
    /// `∇φ(x_b)`, and `s_b` from [`node_shares`]: node `i`'s measure `s_i` split over `B(i)`
    /// in proportion to `|n_b·e_b|`, `e_b = (x_o − x_i)/|x_o − x_i|`.
    ///
    /// `nodes` must be inside (`φ < 0`) and `outside` outside (`φ ≥ 0`), e.g. from
    /// [`lattice_outside_sites`](super::lattice_outside_sites). A pair radius about `1.5 h`
    /// (first lattice shell, axis pairs certainly, diagonals mostly) keeps `x_b` near the part of
    /// `∂Ω` owned by node `i`; longer pairs only add grazing points of small share. The node
    /// measures `s_i = |∂Ω ∩ cell_i|` come from
    /// [`voronoi_cells_2d`](crate::volume::voronoi_cells_2d) or
    /// [`voronoi_cells_3d`](crate::volume::voronoi_cells_3d) (`boundary_measure`), so that
    /// `Σ_b s_b = Σ_i s_i` exactly. Per-node work runs on rayon, each node writing its own
    /// points: parallel equals serial.
    ///
    /// # Errors
    /// [`EmbeddedError::LengthMismatch`] (`node_measures` vs `nodes`),
    /// [`EmbeddedError::InvalidRadius`], [`EmbeddedError::NoOutsideSite`] if `outside` is empty
    /// while some `s_i > 0`, [`EmbeddedError::Geometry`] if a pair does not bracket `∂Ω`,
    /// [`EmbeddedError::NoNormal`], and the cell-list errors.
    pub fn pair(
        domain: &dyn Sdf<D>,
        nodes: &[Point<D>],
        node_measures: &[f64],
        outside: &[Point<D>],
        pair_radius: f64,
    ) -> Result<Self, EmbeddedError> {
        let radii = vec![pair_radius; nodes.len()];
        Self::pair_within(domain, nodes, node_measures, outside, &radii)
    }

    /// [`pair`](Self::pair) with a pair radius per node, `|x_o − x_i| < r_i = pair_radii[i]`
    /// (graded clouds: `r_i` proportional to the local spacing `h_i`).
    ///
    /// # Errors
    /// Those of [`pair`](Self::pair); [`EmbeddedError::LengthMismatch`] for `pair_radii` too.
    pub fn pair_within(
        domain: &dyn Sdf<D>,
        nodes: &[Point<D>],
        node_measures: &[f64],
        outside: &[Point<D>],
        pair_radii: &[f64],
    ) -> Result<Self, EmbeddedError> {
        for (what, len) in [
            ("node measures", node_measures.len()),
            ("pair radii", pair_radii.len()),
        ] {
            if len != nodes.len() {
                return Err(EmbeddedError::LengthMismatch {
                    what,
                    len,
                    expected: nodes.len(),
                });
            }
        }
        let mut pair_radius = 0.0_f64;
        for &r in pair_radii {
            if !(r.is_finite() && r > 0.0) {
                return Err(EmbeddedError::InvalidRadius(r));
            }
            pair_radius = pair_radius.max(r);
        }
        if outside.is_empty() {
            return match node_measures.iter().position(|&s| s > 0.0) {
                Some(node) => Err(EmbeddedError::NoOutsideSite { node }),
                None => Ok(Self::empty()),
            };
        }
        if nodes.is_empty() {
            return Ok(Self::empty());
        }
        let sites = CellList::new(outside, pair_radius)?;
        let rows: Vec<Vec<(u32, Point<D>, Point<D>, f64)>> = (0..nodes.len())
            .into_par_iter()
            .map(|i| {
                if node_measures[i] > 0.0 {
                    let r2 = pair_radii[i] * pair_radii[i];
                    node_points(domain, nodes, node_measures[i], outside, &sites, r2, i)
                } else {
                    Ok(Vec::new())
                }
            })
            .collect::<Result<_, _>>()?;
        let mut points = Self::empty();
        for row in rows {
            for (i, x, n, s) in row {
                points.inside.push(i);
                points.position.push(x);
                points.normal.push(n);
                points.measure.push(s);
            }
        }
        Ok(points)
    }

    fn empty() -> Self {
        Self {
            inside: Vec::new(),
            position: Vec::new(),
            normal: Vec::new(),
            measure: Vec::new(),
        }
    }

    /// Number of boundary points.
    pub fn len(&self) -> usize {
        self.inside.len()
    }

    /// `true` without boundary points.
    pub fn is_empty(&self) -> bool {
        self.inside.is_empty()
    }

    /// `B(i) = offsets[i]..offsets[i + 1]` for every node `i < node_count` (`node_count + 1`
    /// entries).
    ///
    /// # Panics
    /// If some `i(b) ≥ node_count`.
    pub fn offsets(&self, node_count: usize) -> Vec<usize> {
        let mut offsets = vec![0usize; node_count + 1];
        for &i in &self.inside {
            offsets[i as usize + 1] += 1;
        }
        for k in 1..offsets.len() {
            offsets[k] += offsets[k - 1];
        }
        offsets
    }

    /// `Σ_b s_b`, the discrete `|∂Ω|`.
    pub fn total_measure(&self) -> f64 {
        self.measure.iter().sum()
    }

    /// `Γ_b = s_b n_b` per point.
    pub fn boundary_vectors(&self) -> Vec<Point<D>> {
        self.normal
            .iter()
            .zip(&self.measure)
            .map(|(n, s)| n * *s)
            .collect()
    }

    /// `G_j = Σ_{b ∈ B(j)} Γ_b` per node: the right-hand side of the embedded Stokes identity
    /// `Σ_i M_i ∇_i u = Σ_b Γ_b u_{i(b)} = Σ_j G_j u_j`.
    ///
    /// # Panics
    /// If some `i(b) ≥ node_count`.
    pub fn node_boundary_vectors(&self, node_count: usize) -> Vec<Point<D>> {
        let mut g = vec![Point::<D>::zeros(); node_count];
        for (&i, gb) in self.inside.iter().zip(self.boundary_vectors()) {
            g[i as usize] += gb;
        }
        g
    }

    /// `Σ_{b ∈ B(i)} Γ_b ⊗ (x_b − x_i)` per node (`a ⊗ b = a bᵀ`), the boundary part of the
    /// matrix volumes of [`matrix_volumes`](super::matrix_volumes).
    ///
    /// # Panics
    /// If some `i(b) ≥ nodes.len()`.
    pub fn node_boundary_moments(&self, nodes: &[Point<D>]) -> Vec<SMatrix<f64, D, D>> {
        let mut m = vec![SMatrix::<f64, D, D>::zeros(); nodes.len()];
        for (b, &i) in self.inside.iter().enumerate() {
            let i = i as usize;
            m[i] += self.normal[b] * (self.position[b] - nodes[i]).transpose() * self.measure[b];
        }
        m
    }

    /// The body of every point, that of its inside node `i(b)`.
    ///
    /// # Panics
    /// If some `i(b)` is not a node of `bodies`.
    fn point_bodies(&self, bodies: &Bodies) -> Vec<u32> {
        self.inside.iter().map(|&i| bodies.of[i as usize]).collect()
    }

    /// The gap to the geometric precondition on every body `B_k` of `bodies` (a point belongs
    /// to the body of `i(b)`), `Σ_{b∈B_k} Γ_b = 0`, `Σ_{b∈B_k} Γ_b ⊗ x_b = V_k I`,
    /// `V_k = Σ_{i∈B_k} V_i` from the nodal `volumes`: the worst body
    /// ([`body_precondition_gap`]).
    ///
    /// # Panics
    /// If `volumes` or `bodies` do not describe the nodes of the points.
    pub fn precondition_gap(&self, bodies: &Bodies, volumes: &[f64]) -> PreconditionGap {
        let point_bodies = self.point_bodies(bodies);
        // The slices have one length by construction and every body is < bodies.count.
        body_precondition_gap(
            &self.position,
            &self.measure,
            &self.normal,
            &point_bodies,
            &bodies.sums(volumes),
        )
        .unwrap_or(PreconditionGap {
            zero_order: f64::NAN,
            first_order: f64::NAN,
        })
    }

    /// The same points with the minimal-norm change of the `s_b` that makes the geometric
    /// precondition exact on every body of `bodies` ([`fix_body_boundary_weights`],
    /// `docs/theory.md` §1; `volumes` as in [`precondition_gap`](Self::precondition_gap)).
    ///
    /// # Errors
    /// [`EmbeddedError::Volume`] if the constraints of some body cannot be met.
    ///
    /// # Panics
    /// If `volumes` or `bodies` do not describe the nodes of the points.
    pub fn fixed(&self, bodies: &Bodies, volumes: &[f64]) -> Result<Self, EmbeddedError> {
        let measure = fix_body_boundary_weights(
            &self.position,
            &self.measure,
            &self.normal,
            &self.point_bodies(bodies),
            &bodies.sums(volumes),
        )?;
        Ok(Self {
            measure,
            ..self.clone()
        })
    }
}

/// The boundary points of node `i`: `(i, x_b, n_b, s_b)` for the outside sites within
/// `√r2` of `x_i` (`sites` holds them within the largest pair radius), in ascending order.
fn node_points<const D: usize>(
    domain: &dyn Sdf<D>,
    nodes: &[Point<D>],
    measure: f64,
    outside: &[Point<D>],
    sites: &CellList<D>,
    r2: f64,
    i: usize,
) -> Result<Vec<(u32, Point<D>, Point<D>, f64)>, EmbeddedError> {
    let xi = nodes[i];
    let mut near: Vec<u32> = Vec::new();
    sites.for_each_within(&xi, |o| {
        if (outside[o as usize] - xi).norm_squared() < r2 {
            near.push(o);
        }
    });
    near.sort_unstable();
    if near.is_empty() {
        // Rare fallback (a boundary cell with no site in the first shell): the nearest site.
        let nearest = outside
            .iter()
            .enumerate()
            .map(|(o, x)| (o, (x - xi).norm_squared()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        near.push(nearest.0 as u32);
    }
    let mut out = Vec::with_capacity(near.len());
    let mut directions = Vec::with_capacity(near.len());
    for &o in &near {
        let xo = outside[o as usize];
        let xb = crossing(domain, &xi, &xo)?;
        let n = normal(domain, &xb).ok_or(EmbeddedError::NoNormal { node: i })?;
        directions.push((xo - xi).normalize());
        out.push((i as u32, xb, n, 0.0));
    }
    let normals: Vec<Point<D>> = out.iter().map(|p| p.2).collect();
    for (p, s) in out
        .iter_mut()
        .zip(node_shares(measure, &normals, &directions))
    {
        p.3 = s;
    }
    Ok(out)
}
