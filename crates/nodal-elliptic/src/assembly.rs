//! Gather-style assembly of `K = Σ_i L_iᵀ C_i L_i` and `f = Σ_i f_i` over per-node local forms.
//!
//! Every node `i` is an integration point whose local degrees of freedom are the `m` components
//! of the nodes `[i, N(i)…]` (local dof `m q + c` for local node `q`). Its contribution is a
//! [`LocalForm`]: rows `L_i` (`r × m(1 + |N(i)|)`: gradient or strain rows, and for Nitsche the
//! extrapolated-value and flux rows of the samples of `i`), a symmetric weight `C_i` (`r × r`)
//! and a load `f_i`. Row `(k, c)` of the global matrix is then
//! `K_(k,c),(l,d) = Σ_{i ∈ {k} ∪ N(k)} (C_i L_i[:, p_k c])·L_i[:, q_l d]`, computed by one rayon
//! task in a fixed order (ascending `i` after `i = k`), so the parallel result equals the serial
//! one bit for bit and no triplet list is ever built.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::{Discretisation, Pattern, SymmetricMatrix};

/// The contribution of one integration node `i`: `K_i = Lᵀ C L`, load `f_i`.
#[derive(Clone, Debug)]
pub(crate) struct LocalForm {
    /// `L_i`, `r × m n_i`.
    pub rows: DMatrix<f64>,
    /// `C_i`, `r × r`, symmetric.
    pub weight: DMatrix<f64>,
    /// `f_i`, `m n_i`.
    pub load: Vec<f64>,
}

/// Builds a [`LocalForm`] block by block: `C` is block-diagonal over the pushed row groups.
pub(crate) struct LocalBuilder {
    width: usize,
    rows: Vec<Vec<f64>>,
    blocks: Vec<(usize, DMatrix<f64>)>,
    /// The local load `f_i`, `m n_i` entries.
    pub load: Vec<f64>,
}

impl LocalBuilder {
    /// An empty form over `width = m n_i` local dofs.
    pub fn new(width: usize) -> Self {
        Self {
            width,
            rows: Vec::new(),
            blocks: Vec::new(),
            load: vec![0.0; width],
        }
    }

    /// Adds `Σ_{r,s} weight_rs (row_r·u)(row_s·v)` to the form.
    pub fn push(&mut self, rows: Vec<Vec<f64>>, weight: DMatrix<f64>) {
        debug_assert_eq!(weight.nrows(), rows.len());
        debug_assert!(rows.iter().all(|r| r.len() == self.width));
        self.blocks.push((self.rows.len(), weight));
        self.rows.extend(rows);
    }

    /// Adds `scale · row` to the load.
    pub fn add_load(&mut self, scale: f64, row: &[f64]) {
        for (f, r) in self.load.iter_mut().zip(row) {
            *f += scale * r;
        }
    }

    /// The finished form.
    pub fn finish(self) -> LocalForm {
        let r = self.rows.len();
        let rows = DMatrix::from_fn(r, self.width, |a, b| self.rows[a][b]);
        let mut weight = DMatrix::zeros(r, r);
        for (start, block) in self.blocks {
            weight
                .view_mut((start, start), block.shape())
                .copy_from(&block);
        }
        LocalForm {
            rows,
            weight,
            load: self.load,
        }
    }
}

/// Assembles `K` on the 2-ring `pattern` and `f` from one local form per node.
pub(crate) fn assemble<const D: usize>(
    disc: &Discretisation<'_, D>,
    pattern: &Pattern,
    dofs_per_node: usize,
    forms: &[LocalForm],
) -> (SymmetricMatrix, Vec<f64>) {
    let m = dofs_per_node;
    let mut matrix = SymmetricMatrix::zeros(pattern, m);
    let n = disc.node_count();
    // One task per node: its m rows of K and m entries of f.
    let mut rows = matrix.rows_mut().into_iter();
    let node_rows: Vec<Vec<&mut [f64]>> = (0..n).map(|_| rows.by_ref().take(m).collect()).collect();
    // Per-thread scratch: `slot_of[l]` is the position of node `l` in the row being assembled
    // (valid for the columns of that row only), and the buffers of one task.
    let rhs: Vec<Vec<f64>> = node_rows
        .into_par_iter()
        .enumerate()
        .map_init(
            || Scratch::new(n),
            |scratch, (k, mut out)| assemble_node(disc, pattern, m, forms, k, &mut out, scratch),
        )
        .collect();
    (matrix, rhs.concat())
}

/// The reusable buffers of one assembly task.
struct Scratch {
    /// Position of each node in the current row's columns.
    slot_of: Vec<u32>,
    /// Slots of the current stencil in the row.
    slots: Vec<usize>,
    /// `C_i L_i[:, a]`.
    weighted: DVector<f64>,
}

impl Scratch {
    fn new(nodes: usize) -> Self {
        Self {
            slot_of: vec![0; nodes],
            slots: Vec::new(),
            weighted: DVector::zeros(0),
        }
    }
}

/// Rows `(k, 0..m)` of `K` into `out`, and returns `f_(k, 0..m)`.
fn assemble_node<const D: usize>(
    disc: &Discretisation<'_, D>,
    pattern: &Pattern,
    m: usize,
    forms: &[LocalForm],
    k: usize,
    out: &mut [&mut [f64]],
    scratch: &mut Scratch,
) -> Vec<f64> {
    let columns = pattern.row(k);
    for (t, &l) in columns.iter().enumerate() {
        scratch.slot_of[l as usize] = t as u32;
    }
    let mut rhs = vec![0.0; m];
    let integration_nodes =
        std::iter::once(k).chain(disc.neighbours.neighbours(k).iter().map(|&i| i as usize));
    for i in integration_nodes {
        let form = &forms[i];
        let p = if i == k {
            0
        } else {
            match disc.neighbours.neighbours(i).binary_search(&(k as u32)) {
                Ok(t) => t + 1,
                Err(_) => unreachable!("stencils are symmetric"),
            }
        };
        // Every l of the stencil of i is in the 2-ring row of k (i is k or one of its
        // neighbours), so slot_of[l] was set above for this row.
        scratch.slots.clear();
        scratch.slots.extend(disc.stencil(i).map(|l| {
            let t = scratch.slot_of[l] as usize;
            match columns.get(t) {
                Some(&c) if c as usize == l => t,
                _ => unreachable!("the 2-ring pattern holds every stencil pair"),
            }
        }));
        if scratch.weighted.len() != form.weight.nrows() {
            scratch.weighted = DVector::zeros(form.weight.nrows());
        }
        for c in 0..m {
            let a = p * m + c;
            rhs[c] += form.load[a];
            form.weight
                .mul_to(&form.rows.column(a), &mut scratch.weighted);
            let w = &scratch.weighted;
            let row = &mut *out[c];
            for (q, &t) in scratch.slots.iter().enumerate() {
                for d in 0..m {
                    row[t * m + d] += w.dot(&form.rows.column(q * m + d));
                }
            }
        }
    }
    rhs
}

/// A scalar row over local nodes spread onto component `c` of `m` (local dof `m q + c`).
pub(crate) fn on_component(row: &[f64], m: usize, c: usize) -> Vec<f64> {
    let mut out = vec![0.0; row.len() * m];
    for (q, v) in row.iter().enumerate() {
        out[q * m + c] = *v;
    }
    out
}
