//! The dual gradient `∇*`, the divergence and the compatibility vectors `C_j` (`docs/theory.md` §1),
//! for boundary weights carried by the nodes (fitted clouds).
//!
//! With `A_ij = a_ij` (`j ≠ i`) and `A_ii = −Σ_j a_ij`, the discrete integration by parts
//! `Σ_i V_i f_i (∇·v)_i + Σ_j V_j v_j·(∇*f)_j = Σ_j f_j Γ_j·v_j` holds for every `f`, `v` by
//! definition of `∇*`. Every function here is a gather over the output node (pair `(j, i)` is
//! read through [`reverse_pairs`]), so parallel results equal serial ones bit for bit.

use rayon::prelude::*;

use super::Gradient;
use crate::neighbours::Neighbours;
use crate::Point;

/// For every directed pair `k = (i, j)` (CSR order), the index of the pair `(j, i)`.
///
/// # Panics
/// If `neighbours` is not symmetric (some `j ∈ N(i)` without `i ∈ N(j)`).
pub fn reverse_pairs(neighbours: &Neighbours) -> Vec<usize> {
    let offsets = neighbours.offsets();
    (0..neighbours.node_count())
        .into_par_iter()
        .flat_map_iter(|i| {
            neighbours.neighbours(i).iter().map(move |&j| {
                let j = j as usize;
                let position = neighbours
                    .neighbours(j)
                    .binary_search(&(i as u32))
                    .unwrap_or_else(|_| {
                        panic!("stencils are not symmetric: {j} ∈ N({i}), {i} ∉ N({j})")
                    });
                offsets[j] + position
            })
        })
        .collect()
}

/// `Σ_i w_i A_ij` for every column `j` (`A_jj` included): `w_j A_jj + Σ_{i∈N(j)} w_i a_ij`.
fn weighted_column_sums<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    reverse: &[usize],
    weights: &[f64],
) -> Vec<Point<D>> {
    assert_eq!(reverse.len(), neighbours.pair_count(), "reverse pairs");
    assert_eq!(weights.len(), neighbours.node_count(), "nodal weights");
    let offsets = neighbours.offsets();
    (0..neighbours.node_count())
        .into_par_iter()
        .map(|j| {
            let start = offsets[j];
            let diagonal = gradient.diagonal(neighbours, j) * weights[j];
            neighbours
                .neighbours(j)
                .iter()
                .zip(&reverse[start..])
                .fold(diagonal, |acc, (&i, &k)| {
                    acc + gradient.coefficients[k] * weights[i as usize]
                })
        })
        .collect()
}

/// Compatibility vectors `C_j = Σ_i V_i A_ij − Γ_j` (`A_jj` included; `boundary[j] = Γ_j`, zero
/// at interior nodes). `C_j = 0` for all `j` ⇔ `∇*1 = 0` ⇔ the discrete Stokes formula
/// `Σ_i V_i (∇·v)_i = Σ_j Γ_j·v_j` holds for every `v`; `C_j = −V_j (∇*1)_j`.
///
/// # Panics
/// If `reverse` (one per pair), `volumes` or `boundary` (one per node) have the wrong length.
pub fn compatibility_vectors<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    reverse: &[usize],
    volumes: &[f64],
    boundary: &[Point<D>],
) -> Vec<Point<D>> {
    assert_eq!(boundary.len(), neighbours.node_count(), "boundary weights");
    let mut c = weighted_column_sums(gradient, neighbours, reverse, volumes);
    c.iter_mut().zip(boundary).for_each(|(c, g)| *c -= g);
    c
}

/// The dual gradient, `V_j (∇*f)_j = f_j Γ_j − Σ_i V_i f_i A_ij` (`A_jj` included), defined by
/// `Σ_i V_i f_i (∇·v)_i + Σ_j V_j v_j·(∇*f)_j = Σ_j f_j Γ_j·v_j` for all `f`, `v`.
///
/// # Panics
/// If `reverse` (one per pair), `volumes`, `boundary` or `f` (one per node) have the wrong
/// length.
pub fn dual_gradient<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    reverse: &[usize],
    volumes: &[f64],
    boundary: &[Point<D>],
    f: &[f64],
) -> Vec<Point<D>> {
    assert_eq!(boundary.len(), neighbours.node_count(), "boundary weights");
    assert_eq!(f.len(), neighbours.node_count(), "nodal field");
    let weights: Vec<f64> = volumes.iter().zip(f).map(|(v, f)| v * f).collect();
    let sums = weighted_column_sums(gradient, neighbours, reverse, &weights);
    sums.into_iter()
        .zip(boundary)
        .zip(volumes.iter().zip(f))
        .map(|((s, g), (v, f))| (g * *f - s) / *v)
        .collect()
}

/// The primal divergence `(∇·v)_i = Σ_j A_ij·v_j = Σ_{j∈N(i)} a_ij·(v_j − v_i)`.
///
/// # Panics
/// If `v` does not have one entry per node.
pub fn divergence<const D: usize>(
    gradient: &Gradient<D>,
    neighbours: &Neighbours,
    v: &[Point<D>],
) -> Vec<f64> {
    assert_eq!(v.len(), neighbours.node_count(), "nodal vector field");
    let offsets = neighbours.offsets();
    (0..neighbours.node_count())
        .into_par_iter()
        .map(|i| {
            neighbours
                .neighbours(i)
                .iter()
                .zip(&gradient.coefficients[offsets[i]..])
                .map(|(&j, a)| a.dot(&(v[j as usize] - v[i])))
                .sum()
        })
        .collect()
}

/// Size of the compatibility defect `∇*1 = −C/V`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compatibility {
    /// `‖∇*1‖_L2 = sqrt(Σ_j V_j |C_j/V_j|²)`.
    pub l2: f64,
    /// `max_j |C_j/V_j|`.
    pub max: f64,
}

/// `‖∇*1‖_L2 = sqrt(Σ_j V_j |C_j/V_j|²)` and `max_j |C_j/V_j|` from the compatibility vectors
/// of [`compatibility_vectors`] (`(∇*1)_j = −C_j/V_j`).
///
/// # Panics
/// If `c` and `volumes` differ in length.
pub fn compatibility<const D: usize>(c: &[Point<D>], volumes: &[f64]) -> Compatibility {
    assert_eq!(c.len(), volumes.len(), "compatibility vectors and volumes");
    norms(c.iter().zip(volumes))
}

/// [`compatibility`] over the nodes `j` with `keep[j]` only (zero when there is none), e.g. the
/// nodes far enough from the boundary that no row of the dual at `j` sees it.
///
/// # Panics
/// If `c`, `volumes` and `keep` differ in length.
pub fn compatibility_over<const D: usize>(
    c: &[Point<D>],
    volumes: &[f64],
    keep: &[bool],
) -> Compatibility {
    assert_eq!(c.len(), volumes.len(), "compatibility vectors and volumes");
    assert_eq!(c.len(), keep.len(), "compatibility vectors and selection");
    norms(
        c.iter()
            .zip(volumes)
            .zip(keep)
            .filter_map(|(cv, k)| k.then_some(cv)),
    )
}

fn norms<'a, const D: usize>(
    terms: impl Iterator<Item = (&'a Point<D>, &'a f64)>,
) -> Compatibility {
    let (sum, max) = terms.fold((0.0, 0.0_f64), |(sum, max), (c, v)| {
        let n2 = c.norm_squared();
        (sum + n2 / v, max.max(n2.sqrt() / v))
    });
    Compatibility {
        l2: sum.sqrt(),
        max,
    }
}
