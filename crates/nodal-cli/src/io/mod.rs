//! Files: atomic writes (listed in the output folder's manifest), VTK frames and `.pvd` series, `summary.json`, the convergence
//! plot, point-cloud import.

pub mod atomic;
pub mod import;
pub mod lock;
pub mod manifest;
pub mod plot;
pub mod resolved;
pub mod series;
pub mod summary;
pub mod table;
pub mod vtk;
