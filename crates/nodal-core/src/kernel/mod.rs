//! Smoothing kernels `W(r, H)` with compact support radius `H`.
