//! The `nodal` binary: a thin wrapper around [`nodal_cli::main`].
fn main() -> std::process::ExitCode {
    nodal_cli::main()
}
