//! Progress on the terminal: a bar with an ETA when standard error is a terminal, plain log
//! lines otherwise; `-q` silences both, `-v` adds one line per stage.

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// How much to say.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Verbosity {
    /// Errors only.
    Quiet,
    /// Warnings, one line per run and the result.
    Normal,
    /// Also one line per stage.
    Verbose,
}

/// Reports the progress of a run of `total` steps.
pub struct Progress {
    bar: Option<ProgressBar>,
    verbosity: Verbosity,
}

impl Progress {
    /// A reporter for `total` steps.
    pub fn new(total: u64, verbosity: Verbosity) -> Self {
        let bar = (verbosity > Verbosity::Quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg} (ETA {eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        Self { bar, verbosity }
    }

    /// Starts a stage: shown on the bar, logged with `-v`.
    pub fn stage(&self, message: &str) {
        match &self.bar {
            Some(bar) => bar.set_message(message.to_string()),
            None if self.verbosity >= Verbosity::Verbose => eprintln!("nodal: {message}"),
            None => {}
        }
    }

    /// One step done.
    pub fn advance(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    /// A line for the user (not in quiet mode).
    pub fn info(&self, message: &str) {
        if self.verbosity == Verbosity::Quiet {
            return;
        }
        match &self.bar {
            Some(bar) => bar.println(format!("nodal: {message}")),
            None => eprintln!("nodal: {message}"),
        }
    }

    /// A warning (shown unless quiet).
    pub fn warn(&self, message: &str) {
        self.info(&format!("warning: {message}"));
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
