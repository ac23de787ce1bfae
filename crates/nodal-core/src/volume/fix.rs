//! The geometric precondition on boundary weights and its minimal-norm fix (`docs/theory.md` §1).

use nalgebra::{DMatrix, DVector, SMatrix};

use super::VolumeError;
use crate::Point;

/// Relative singular-value cut-off of the constraint matrix (smaller ones count as zero).
const RANK_TOLERANCE: f64 = 1e-12;
/// Largest relative residual of the constraints accepted after the fix.
const RESIDUAL_TOLERANCE: f64 = 1e-10;

/// How far boundary weights are from the geometric precondition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreconditionGap {
    /// `|Σ_b s_b n_b| / Σ_b s_b` (zero order).
    pub zero_order: f64,
    /// `‖Σ_b s_b n_b ⊗ x_b − V I‖_F / (V √D)` (first order), `V` the total volume.
    pub first_order: f64,
}

/// The gap of `(x_b, s_b, n_b)` to the geometric precondition `Σ_b s_b n_b = 0`,
/// `Σ_b s_b n_b ⊗ x_b = V I` (`(n ⊗ x)_{kl} = n_k x_l`), with `V = total_volume`.
///
/// # Errors
/// [`VolumeError::LengthMismatch`] if the three slices differ in length.
pub fn precondition_gap<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
    total_volume: f64,
) -> Result<PreconditionGap, VolumeError> {
    check_lengths(positions, measures, normals)?;
    let mut first = SMatrix::<f64, D, D>::zeros();
    let mut zero = Point::<D>::zeros();
    for ((x, s), n) in positions.iter().zip(measures).zip(normals) {
        zero += n * *s;
        first += n * x.transpose() * *s;
    }
    let total: f64 = measures.iter().map(|s| s.abs()).sum();
    let target = SMatrix::<f64, D, D>::identity() * total_volume;
    Ok(PreconditionGap {
        zero_order: zero.norm() / total,
        first_order: (first - target).norm() / (total_volume.abs() * (D as f64).sqrt()),
    })
}

/// New scalar boundary measures `s'_b` closest to `s_b` that satisfy the geometric precondition.
///
/// Solves `min Σ_b (s'_b − s_b)²` subject to the `D + D²` linear constraints
/// `Σ_b s'_b n_b = 0` and `Σ_b s'_b n_b ⊗ (x_b − x̄) = V I` (`x̄` the mean position; with the
/// first constraint this equals the uncentred form, and centring improves the conditioning).
/// Writing them `A s' = c` (`A` of size `(D + D²) × B`), the answer is
/// `s' = s + A⁺ (c − A s)`, `A⁺` the pseudo-inverse from the SVD of `A` with singular values
/// below `1e-12 σ_max` dropped. Such rank deficiency is common: with radial normals (a disk),
/// `Σ s n ⊗ x` is symmetric for every `s` and the antisymmetric rows of `A` vanish.
///
/// The weights may change sign if the input is far from the precondition; callers who need
/// `s'_b > 0` should check. Use [`precondition_gap`] to report the gap before and after.
///
/// # Errors
/// [`VolumeError::LengthMismatch`] if the slices differ in length;
/// [`VolumeError::InconsistentPrecondition`] (with the relative residual and the rank) if the
/// constraints cannot be met to `1e-10` relative by changing the `s_b` alone (e.g. normals that
/// do not span `R^D`).
pub fn fix_boundary_weights<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
    total_volume: f64,
) -> Result<Vec<f64>, VolumeError> {
    check_lengths(positions, measures, normals)?;
    let nb = positions.len();
    let rows = D + D * D;
    let mean = positions.iter().sum::<Point<D>>() / nb.max(1) as f64;
    let a = DMatrix::<f64>::from_fn(rows, nb, |r, b| {
        let n = &normals[b];
        if r < D {
            n[r]
        } else {
            let (k, l) = ((r - D) / D, (r - D) % D);
            n[k] * (positions[b][l] - mean[l])
        }
    });
    let c = DVector::<f64>::from_fn(rows, |r, _| {
        if r >= D && (r - D) / D == (r - D) % D {
            total_volume
        } else {
            0.0
        }
    });
    let s = DVector::<f64>::from_column_slice(measures);
    let residual = &c - &a * &s;
    let svd = a.clone().svd(true, true);
    let sigma_max = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let cut = RANK_TOLERANCE * sigma_max;
    let rank = svd.singular_values.iter().filter(|&&v| v > cut).count();
    let inconsistent = |residual| VolumeError::InconsistentPrecondition { residual, rank };
    let delta = svd
        .solve(&residual, cut)
        .map_err(|_| inconsistent(f64::INFINITY))?;
    let fixed = s + delta;
    let scale = c.norm().max(f64::MIN_POSITIVE);
    let after = (&a * &fixed - &c).norm() / scale;
    if after.is_nan() || after > RESIDUAL_TOLERANCE {
        return Err(inconsistent(after));
    }
    Ok(fixed.iter().copied().collect())
}

/// The gap to the geometric precondition on every body `k` separately,
/// `Σ_{b∈k} s_b n_b = 0`, `Σ_{b∈k} s_b n_b ⊗ x_b = V_k I` ([`precondition_gap`] of each body's
/// points), the worst over the bodies of each order: `point_bodies[b]` is the body of point `b`
/// (e.g. that of its node, [`Bodies`](crate::neighbours::Bodies)), `body_volumes[k] = V_k`. A
/// body without boundary points has the zero-order gap `0/0`, which is skipped; its first-order
/// gap, 1, still reports it.
///
/// # Errors
/// [`VolumeError::LengthMismatch`] if the slices differ in length or a body is
/// `≥ body_volumes.len()`.
pub fn body_precondition_gap<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
    point_bodies: &[u32],
    body_volumes: &[f64],
) -> Result<PreconditionGap, VolumeError> {
    let mut worst = PreconditionGap {
        zero_order: 0.0,
        first_order: 0.0,
    };
    let worse = |a: f64, b: f64| if a.is_nan() || b > a { b } else { a };
    for (members, volume) in body_points(positions, measures, normals, point_bodies, body_volumes)?
        .iter()
        .zip(body_volumes)
    {
        let (x, s, n) = select(members, positions, measures, normals);
        let gap = precondition_gap(&x, &s, &n, *volume)?;
        worst.zero_order = worse(gap.zero_order, worst.zero_order);
        worst.first_order = worse(gap.first_order, worst.first_order);
    }
    Ok(worst)
}

/// [`fix_boundary_weights`] on every body separately: the `s'_b` closest to `s_b` such that
/// `Σ_{b∈k} s'_b n_b = 0` and `Σ_{b∈k} s'_b n_b ⊗ x_b = V_k I` for every body `k`
/// (`point_bodies[b]` the body of point `b`, `body_volumes[k] = V_k`). No stencil joins two
/// bodies, so the compatibility correction needs the precondition on each
/// ([`correct_exact`](crate::correction::correct_exact)); the global one is their sum. The
/// constraints of different bodies involve disjoint weights, so the minimal-norm change is the
/// one of each body. With one body it is [`fix_boundary_weights`] exactly.
///
/// # Errors
/// Those of [`fix_boundary_weights`] for the first body that fails (a body without boundary
/// points cannot meet `V_k I`), and [`VolumeError::LengthMismatch`] as [`body_precondition_gap`].
pub fn fix_body_boundary_weights<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
    point_bodies: &[u32],
    body_volumes: &[f64],
) -> Result<Vec<f64>, VolumeError> {
    let mut fixed = measures.to_vec();
    for (members, volume) in body_points(positions, measures, normals, point_bodies, body_volumes)?
        .iter()
        .zip(body_volumes)
    {
        let (x, s, n) = select(members, positions, measures, normals);
        for (&b, value) in members
            .iter()
            .zip(fix_boundary_weights(&x, &s, &n, *volume)?)
        {
            fixed[b] = value;
        }
    }
    Ok(fixed)
}

/// The points of every body, ascending, after the length checks.
fn body_points<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
    point_bodies: &[u32],
    body_volumes: &[f64],
) -> Result<Vec<Vec<usize>>, VolumeError> {
    check_lengths(positions, measures, normals)?;
    if point_bodies.len() != positions.len() {
        return Err(VolumeError::LengthMismatch {
            what: "point bodies",
            len: point_bodies.len(),
            expected: positions.len(),
        });
    }
    let mut members = vec![Vec::new(); body_volumes.len()];
    for (b, &k) in point_bodies.iter().enumerate() {
        members
            .get_mut(k as usize)
            .ok_or(VolumeError::LengthMismatch {
                what: "body volumes",
                len: body_volumes.len(),
                expected: k as usize + 1,
            })?
            .push(b);
    }
    Ok(members)
}

/// The positions, measures and normals of the points `members`.
fn select<const D: usize>(
    members: &[usize],
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
) -> (Vec<Point<D>>, Vec<f64>, Vec<Point<D>>) {
    (
        members.iter().map(|&b| positions[b]).collect(),
        members.iter().map(|&b| measures[b]).collect(),
        members.iter().map(|&b| normals[b]).collect(),
    )
}

/// The three per-boundary-point slices have one length.
fn check_lengths<const D: usize>(
    positions: &[Point<D>],
    measures: &[f64],
    normals: &[Point<D>],
) -> Result<(), VolumeError> {
    let expected = positions.len();
    for (what, len) in [("measures", measures.len()), ("normals", normals.len())] {
        if len != expected {
            return Err(VolumeError::LengthMismatch {
                what,
                len,
                expected,
            });
        }
    }
    Ok(())
}
