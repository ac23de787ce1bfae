//! Neighbour search: stencils `N(i) = {j ≠ i : |x_j − x_i| < H}` as symmetric CSR pair lists.
