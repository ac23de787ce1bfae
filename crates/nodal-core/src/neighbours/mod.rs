//! Neighbour search: stencils `N(i) = {j ≠ i : |x_j − x_i| < H}` as symmetric CSR pair lists.
//!
//! * [`find_neighbours`] — one entry point for uniform support `H`, with a choice of
//!   [`SearchMethod`] (cell list by default, kd-tree, brute force) and optional rayon;
//! * [`find_neighbours_variable`] — variable support, pair `(i, j)` iff
//!   `|x_j − x_i| < (H_i + H_j)/2`;
//! * [`brute_force`], [`brute_force_variable`] — the `O(N²)` references;
//! * [`remove_hidden_pairs`] — the visibility criterion: no pair across a crack;
//! * [`CellList`], [`KdTreeSearch`] — reusable search structures (build once, query any point);
//! * [`Bodies`] — the connected components of the stencil graph.
//!
//! Every method evaluates the same floating-point predicate `(x_j − x_i).norm_squared() < H²`
//! (or `< ((H_i + H_j)/2)²`), so all results are equal as values of [`Neighbours`], including
//! ties on exact lattices, and the parallel results equal the serial ones bit for bit.

mod bodies;
mod brute;
mod cell_list;
mod csr;
mod error;
mod gather;
mod grid;
mod kdtree;
mod nearest;
mod of_cloud;
mod predicate;
mod search;
#[cfg(test)]
mod tests;
mod visibility;

pub use bodies::Bodies;
pub use brute::{brute_force, brute_force_variable};
pub use cell_list::CellList;
pub use csr::Neighbours;
pub use error::NeighbourError;
pub use kdtree::KdTreeSearch;
pub use nearest::NearestNode;
pub use of_cloud::{cloud_stencils, graded_supports, min_spacing_ratio};
pub use search::{find_neighbours, find_neighbours_variable, SearchMethod};
pub use visibility::remove_hidden_pairs;
