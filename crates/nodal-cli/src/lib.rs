//! `nodal-cli`: the `nodal` command as a library.

use std::process::ExitCode;

/// Entry point of the `nodal` binary.
pub fn main() -> ExitCode {
    ExitCode::SUCCESS
}
