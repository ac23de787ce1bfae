//! `nodal-cli`: the `nodal` command as a library.
//!
//! The pipeline is case file ([`case`]) → geometry → cloud → neighbours → kernel sums
//! ([`problems`]) → output ([`io`]), driven by [`run::execute`]. This crate is the only one that
//! knows about TOML; `nodal-core` works on typed values.

#![warn(missing_docs)]

pub mod case;
pub mod cli;
pub mod error;
pub mod io;
pub mod problems;
pub mod progress;
pub mod run;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::progress::Verbosity;
use crate::run::{execute, RunOptions};

/// Entry point of the `nodal` binary: parses the arguments, runs, prints the error chain and
/// returns the exit status (0 success, 2 bad input, 1 other failure).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let verbosity = if cli.quiet {
        Verbosity::Quiet
    } else if cli.verbose {
        Verbosity::Verbose
    } else {
        Verbosity::Normal
    };
    if let Some(n) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build_global()
        {
            eprintln!("nodal: error: cannot start {n} threads: {e}");
            return ExitCode::from(1);
        }
    }
    // faer's parallel factorisations sum in an order that depends on the thread count; serial
    // factorisations keep results identical for every --threads.
    faer::set_global_parallelism(faer::Par::Seq);
    let (args, write) = match cli.command {
        Command::Run(args) => (args, true),
        Command::Check(args) => (args, false),
        Command::Plot(args) => return plot(&args.options(), verbosity),
    };
    let case = match (&args.case, &args.restart) {
        (Some(case), _) => case.clone(),
        (None, Some(directory)) => directory.join("case.resolved.toml"),
        (None, None) => unreachable!("clap requires CASE.toml or --restart"),
    };
    let options = RunOptions {
        case,
        restart: args.restart,
        overrides: args.overrides,
        out: args.out,
        max_nodes: args.max_nodes,
        max_memory: args.max_memory,
        max_steps: args.max_steps,
        write,
        verbosity,
    };
    match execute(&options) {
        Ok(outcome) => {
            if !write && verbosity > Verbosity::Quiet {
                eprintln!(
                    "nodal: {}: ok ({} nodes)",
                    options.case.display(),
                    outcome.summary.nodes
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("nodal: error: {}", error::message(&e));
            ExitCode::from(error::exit_status(&e))
        }
    }
}

/// `nodal plot`: draws, says what was written, maps an error to its exit status.
fn plot(options: &io::plot::PlotOptions, verbosity: Verbosity) -> ExitCode {
    match io::plot::plot(options) {
        Ok(report) => {
            if verbosity > Verbosity::Quiet {
                eprintln!("nodal: {report}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("nodal: error: {}", error::message(&e));
            ExitCode::from(error::exit_status(&e))
        }
    }
}
