//! Case files: the TOML schema ([`schema`]), reading with overrides ([`load`]), and the checks
//! that turn a parsed file into validated settings ([`settings`]) and shapes ([`shapes`]).

pub mod load;
pub mod schema;
mod schema_dynamics;
mod schema_solve;
pub mod settings;
pub mod settings_adapt;
pub mod settings_bodies;
pub mod settings_crack;
pub mod settings_dynamics;
pub mod settings_solve;
mod shape_files;
pub mod shapes;

pub use load::{load_case, load_study_run, parse_case, Override};
pub use schema::CaseFile;
pub use settings::{CloudSource, ProblemSettings, Settings};
