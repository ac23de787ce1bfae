//! Files: atomic writes, VTK frames and `.pvd` series, `summary.json`, point-cloud import.

pub mod atomic;
pub mod import;
pub mod series;
pub mod summary;
pub mod vtk;
