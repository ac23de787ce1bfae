//! The embedded correction.
