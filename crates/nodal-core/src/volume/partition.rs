//! Partition-of-unity volumes `V_i = ∫_Ω φ_i dV` on a background integration grid, with their
//! exact derivatives `∂V_i/∂x_j` (`docs/theory.md` §5).

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::{VolumeDerivatives, VolumeError};
use crate::geometry::{Crack, Sdf};
use crate::kernel::conditioned_inverse;
use crate::kernel::Kernel;
use crate::neighbours::Neighbours;
use crate::quadrature::gauss_legendre;
use crate::Point;

/// The background grid that integrates `φ_i`: cubic cells of side `h / cells_per_spacing`
/// tiling the bounding box of Ω from its lower corner, `order^D` Gauss–Legendre points per
/// cell, and a point kept iff `φ_Ω(y) < 0` (the grid clipped by the signed distance). Cells
/// whose faces lie on `∂Ω` (a box domain aligned with the grid) are integrated to the order of
/// the rule; cells cut by a curved boundary keep their inside points only, an `O(cell)`
/// error on the boundary layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegrationGrid {
    /// Cells per cloud spacing `h` along each axis.
    pub cells_per_spacing: usize,
    /// Gauss–Legendre points per cell along each axis.
    pub order: usize,
}

impl Default for IntegrationGrid {
    /// Four cells per spacing and a 3-point rule: the patch test of
    /// `nodal-elliptic/tests/partition_volumes.rs` (`h = 1/8`, Wendland C4, `H = 2.6 h`) is then
    /// exact to 1.4e-7; 4 × 8 gives 2.5e-10 (that file lists the convergence).
    fn default() -> Self {
        Self {
            cells_per_spacing: 4,
            order: 3,
        }
    }
}

/// Partition-of-unity volumes and what the operators need of them.
#[derive(Clone, Debug, PartialEq)]
pub struct PartitionVolumes<const D: usize> {
    /// `V_i = Σ_q w_q φ_i(y_q)`.
    pub volumes: Vec<f64>,
    /// `∂V_i/∂x_j = Σ_q w_q ∂φ_i(y_q)/∂x_j` on the stencils of radius `2H` it was built on.
    pub derivatives: VolumeDerivatives<D>,
    /// `Σ_q w_q`, the measure of Ω the grid integrates (`Σ_i V_i` equals it to round-off:
    /// `Σ_i φ_i = 1`).
    pub grid_measure: f64,
    /// Quadrature points kept inside Ω.
    pub quadrature_points: usize,
}

/// The moving-least-squares shape functions of order 1 (Lancaster & Salkauskas 1981),
/// `φ_k(y) = W_k p_kᵀ M(y)⁻¹ e_1` with `p_k = [1, x_k − y]`, `W_k = W(|x_k − y|)` and
/// `M(y) = Σ_k W_k p_k p_kᵀ`, integrated over Ω: `V_i = ∫_Ω φ_i dV`. They reproduce linear
/// fields, `Σ_k φ_k(y) f(x_k) = f(y)`, so `Σ_i V_i = |Ω|` and the dual gradient
/// `V_j (∇*f)_j = −Σ_i f_i ∂V_i/∂x_j` is exact for linear `f` whatever the quadrature: the
/// identity `Σ_i f(x_i) ∂φ_i(y)/∂x_j = −∇f(x_j) φ_j(y)` holds at every point `y`.
///
/// With the centred moments `m_0 = Σ W_k`, `d̄ = Σ W_k d_k / m_0` (`d_k = x_k − y`) and
/// `S = Σ W_k (d_k − d̄)(d_k − d̄)ᵀ`, block elimination gives `φ_k = W_k q_k`,
/// `q_k = 1/m_0 − (d_k − d̄)·c` with `c = S⁻¹ d̄`, and the derivative of `M⁻¹` gives
///
/// `∂φ_i/∂x_j = δ_ij (∇W_i q_i − W_i c) − ∇W_j r_ij q_j − W_j (g_i q_j − r_ij c)`,
///
/// where `g_i = W_i S⁻¹ (d_i − d̄)`, `r_ij = φ_i + g_i·d_j` and `∇W_k = ∇_{x_k} W(|x_k − y|)`.
/// `V_i` and its derivatives are gathered node by node over the quadrature points within the
/// support `H` of `x_i`; the nodes active at such a point lie within `2H` of `x_i`, so
/// `neighbours` must hold every pair closer than `2H` (`H = kernel.support()`).
///
/// With `cracks` (2D), `φ_k(y)` involves only the nodes that see `y` (the segment `[x_k, y]`
/// crosses no crack, the visibility criterion): the shape functions are cut along the cracks,
/// whose faces become boundary, and `neighbours` must be the stencils *before* the visibility
/// criterion (a node may see `y` without seeing `x_i`).
///
/// Every task writes only its node's entries: the result is identical to a serial run.
///
/// # Errors
/// [`VolumeError::UnboundedDomain`], [`VolumeError::InvalidGrid`] for zero cells or order, [`VolumeError::TooManyQuadraturePoints`], and
/// [`VolumeError::NoPartitionOfUnity`] at a point of Ω that fewer than `D + 1` nodes in general
/// position cover, [`VolumeError::CracksIn3d`].
pub fn partition_volumes<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    spacing: f64,
    grid: IntegrationGrid,
    cracks: &[Crack],
) -> Result<PartitionVolumes<D>, VolumeError> {
    super::check_inputs(points, neighbours)?;
    let sees = visibility(cracks)?;
    let layout = GridLayout::new(domain, spacing, grid)?;
    let offsets = neighbours.offsets();
    let rows: Vec<NodeIntegral<D>> = (0..points.len())
        .into_par_iter()
        .map(|i| {
            let stencil = neighbours.neighbours(i);
            let mut row = NodeIntegral::new(stencil.len());
            let mut active = Vec::with_capacity(stencil.len() + 1);
            for (y, weight) in layout.points_near(&points[i], kernel.support(), domain) {
                if !sees(&points[i], &y) {
                    continue;
                }
                active.clear();
                active.push(Active::at(None, &points[i], &y, kernel));
                for (local, &j) in stencil.iter().enumerate() {
                    let x = &points[j as usize];
                    if (x - y).norm() < kernel.support() && sees(x, &y) {
                        active.push(Active::at(Some(local), x, &y, kernel));
                    }
                }
                row.add(&active, weight, &y)?;
            }
            Ok(row)
        })
        .collect::<Result<_, VolumeError>>()?;
    let volumes = rows.iter().map(|r| r.volume).collect();
    let diagonal = rows.iter().map(|r| r.diagonal).collect();
    let mut pairs = Vec::with_capacity(neighbours.pair_count());
    for (i, row) in rows.into_iter().enumerate() {
        debug_assert_eq!(row.pairs.len(), offsets[i + 1] - offsets[i]);
        pairs.extend(row.pairs);
    }
    let (grid_measure, quadrature_points) = layout.measure(domain);
    Ok(PartitionVolumes {
        volumes,
        derivatives: VolumeDerivatives { diagonal, pairs },
        grid_measure,
        quadrature_points,
    })
}

/// A node active at a quadrature point `y`: `d = x_k − y`, `W_k`, `∇_{x_k} W_k`, and its
/// position in the stencil of the node being integrated (`None`: that node itself).
struct Active<const D: usize> {
    local: Option<usize>,
    d: Point<D>,
    w: f64,
    grad: Point<D>,
}

impl<const D: usize> Active<D> {
    fn at(local: Option<usize>, x: &Point<D>, y: &Point<D>, kernel: &Kernel<D>) -> Self {
        let d = x - y;
        let (w, grad) = kernel.value_and_gradient(&d);
        Self { local, d, w, grad }
    }
}

/// The running sums of one node: `V_i`, `∂V_i/∂x_i`, `∂V_i/∂x_j` per stencil entry.
struct NodeIntegral<const D: usize> {
    volume: f64,
    diagonal: Point<D>,
    pairs: Vec<Point<D>>,
}

impl<const D: usize> NodeIntegral<D> {
    fn new(stencil: usize) -> Self {
        Self {
            volume: 0.0,
            diagonal: Point::zeros(),
            pairs: vec![Point::zeros(); stencil],
        }
    }

    /// Adds `weight · (φ_i, ∂φ_i/∂x_j)` at the point `y`; `active[0]` is node `i`.
    fn add(&mut self, active: &[Active<D>], weight: f64, y: &Point<D>) -> Result<(), VolumeError> {
        let moments = Moments::new(active, y)?;
        let own = &active[0];
        let q_i = moments.q(own);
        let phi = own.w * q_i;
        let g = moments.inverse * (own.d - moments.centroid) * own.w;
        let c = moments.c;
        self.volume += weight * phi;
        self.diagonal += (own.grad * q_i - c * own.w) * weight;
        for a in active {
            let r = phi + g.dot(&a.d);
            let q_j = moments.q(a);
            let term = (a.grad * (r * q_j) + (g * q_j - c * r) * a.w) * weight;
            match a.local {
                None => self.diagonal -= term,
                Some(p) => self.pairs[p] -= term,
            }
        }
        Ok(())
    }
}

/// The centred moments of the nodes active at `y`: `m_0`, `d̄`, `S⁻¹` and `c = S⁻¹ d̄`.
struct Moments<const D: usize> {
    m0: f64,
    centroid: Point<D>,
    inverse: SMatrix<f64, D, D>,
    c: Point<D>,
}

impl<const D: usize> Moments<D> {
    fn new(active: &[Active<D>], y: &Point<D>) -> Result<Self, VolumeError> {
        let m0: f64 = active.iter().map(|a| a.w).sum();
        let centroid = active
            .iter()
            .fold(Point::<D>::zeros(), |s, a| s + a.d * a.w)
            / m0;
        let schur = active.iter().fold(SMatrix::<f64, D, D>::zeros(), |s, a| {
            let e = a.d - centroid;
            s + e * e.transpose() * a.w
        });
        let inverse = conditioned_inverse(&schur).map_err(|_| VolumeError::NoPartitionOfUnity {
            point: y.iter().copied().collect(),
        })?;
        Ok(Self {
            m0,
            centroid,
            inverse,
            c: inverse * centroid,
        })
    }

    /// `q_k = 1/m_0 − (d_k − d̄)·c`, so that `φ_k = W_k q_k`.
    fn q(&self, a: &Active<D>) -> f64 {
        1.0 / self.m0 - (a.d - self.centroid).dot(&self.c)
    }
}

/// The shape functions of [`partition_volumes`] at a point `y`: `(k, φ_k(y))` for every node
/// `k` of `candidates` within the support of `y` (the candidates must include all of them, e.g.
/// the stencil of radius `H` of the node nearest to `y` together with that node). Boundary
/// integrals of data, `∫_∂Ω φ_k g dS`, are sums of these at boundary quadrature points.
///
/// With `cracks`, only the nodes that see `y` take part, as in [`partition_volumes`].
///
/// # Errors
/// [`VolumeError::NoPartitionOfUnity`] if fewer than `D + 1` nodes in general position cover `y`,
/// [`VolumeError::CracksIn3d`].
pub fn shape_functions<const D: usize>(
    points: &[Point<D>],
    candidates: impl IntoIterator<Item = usize>,
    kernel: &Kernel<D>,
    y: &Point<D>,
    cracks: &[Crack],
) -> Result<Vec<(usize, f64)>, VolumeError> {
    let sees = visibility(cracks)?;
    let mut nodes = Vec::new();
    let mut active = Vec::new();
    for k in candidates {
        if (points[k] - y).norm() < kernel.support() && sees(&points[k], y) {
            nodes.push(k);
            active.push(Active::at(None, &points[k], y, kernel));
        }
    }
    let moments = Moments::new(&active, y)?;
    Ok(nodes
        .into_iter()
        .zip(&active)
        .map(|(k, a)| (k, a.w * moments.q(a)))
        .collect())
}

/// `sees(x, y)`: the segment `[x, y]` crosses none of the (2D) `cracks`.
fn visibility<const D: usize>(
    cracks: &[Crack],
) -> Result<impl Fn(&Point<D>, &Point<D>) -> bool + Sync + '_, VolumeError> {
    if D != 2 && !cracks.is_empty() {
        return Err(VolumeError::CracksIn3d);
    }
    let planar = |x: &Point<D>| Point::<2>::from([x[0], x[1]]);
    Ok(move |x: &Point<D>, y: &Point<D>| cracks.iter().all(|c| !c.crosses(&planar(x), &planar(y))))
}

/// The integration grid laid on the bounding box of Ω.
struct GridLayout<const D: usize> {
    origin: Point<D>,
    cell: f64,
    cells: [usize; D],
    /// Gauss–Legendre points and weights on `[0, 1]`.
    rule: Vec<(f64, f64)>,
}

impl<const D: usize> GridLayout<D> {
    fn new(domain: &dyn Sdf<D>, spacing: f64, grid: IntegrationGrid) -> Result<Self, VolumeError> {
        if grid.cells_per_spacing == 0 || grid.order == 0 {
            return Err(VolumeError::InvalidGrid {
                cells_per_spacing: grid.cells_per_spacing,
                order: grid.order,
            });
        }
        let bounds = domain.bounding_box();
        if !(bounds.min.iter().chain(bounds.max.iter())).all(|c| c.is_finite()) {
            return Err(VolumeError::UnboundedDomain);
        }
        let cell = spacing / grid.cells_per_spacing as f64;
        let cells = std::array::from_fn(|a| {
            (((bounds.max[a] - bounds.min[a]) / cell).ceil() as usize).max(1)
        });
        let total: f64 = cells.iter().map(|&n| n as f64).product();
        let points = total * (grid.order as f64).powi(D as i32);
        if points > MAX_QUADRATURE_POINTS {
            return Err(VolumeError::TooManyQuadraturePoints { points });
        }
        let rule = gauss_legendre(grid.order)
            .into_iter()
            .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
            .collect();
        Ok(Self {
            origin: bounds.min,
            cell,
            cells,
            rule,
        })
    }

    /// The quadrature points `(y_q, w_q)` inside Ω within `radius` of `x`, in a fixed order.
    fn points_near<'a>(
        &'a self,
        x: &Point<D>,
        radius: f64,
        domain: &'a dyn Sdf<D>,
    ) -> impl Iterator<Item = (Point<D>, f64)> + 'a {
        let lower: [usize; D] = std::array::from_fn(|a| {
            (((x[a] - radius - self.origin[a]) / self.cell)
                .floor()
                .max(0.0) as usize)
                .min(self.cells[a])
        });
        let upper: [usize; D] = std::array::from_fn(|a| {
            (((x[a] + radius - self.origin[a]) / self.cell)
                .ceil()
                .max(0.0) as usize)
                .min(self.cells[a])
        });
        let x = *x;
        self.cells_in(lower, upper)
            .flat_map(move |cell| self.cell_points(cell))
            .filter(move |(y, _)| (y - x).norm() < radius && domain.distance(y) < 0.0)
    }

    /// `(Σ_q w_q, count)` over the points inside Ω.
    fn measure(&self, domain: &dyn Sdf<D>) -> (f64, usize) {
        self.cells_in([0; D], self.cells)
            .flat_map(|cell| self.cell_points(cell))
            .filter(|(y, _)| domain.distance(y) < 0.0)
            .fold((0.0, 0), |(s, n), (_, w)| (s + w, n + 1))
    }

    /// Cell indices in the box `[lower, upper)`, lexicographic.
    fn cells_in(&self, lower: [usize; D], upper: [usize; D]) -> impl Iterator<Item = [usize; D]> {
        let count: usize = (0..D).map(|a| upper[a].saturating_sub(lower[a])).product();
        (0..count).map(move |mut k| {
            std::array::from_fn(|a| {
                let n = upper[a] - lower[a];
                let c = lower[a] + k % n;
                k /= n;
                c
            })
        })
    }

    /// The `order^D` Gauss points of one cell with their weights.
    fn cell_points(&self, cell: [usize; D]) -> impl Iterator<Item = (Point<D>, f64)> + '_ {
        let n = self.rule.len();
        let volume = self.cell.powi(D as i32);
        (0..n.pow(D as u32)).map(move |mut k| {
            let mut y = Point::<D>::zeros();
            let mut w = volume;
            for a in 0..D {
                let (t, wt) = self.rule[k % n];
                k /= n;
                y[a] = self.origin[a] + (cell[a] as f64 + t) * self.cell;
                w *= wt;
            }
            (y, w)
        })
    }
}

/// Refuse grids beyond this many quadrature points (memory is not the limit, time is).
const MAX_QUADRATURE_POINTS: f64 = 2e9;
