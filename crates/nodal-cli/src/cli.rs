//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::case::Override;
use crate::io::plot::{FrameChoice, PlotOptions};
use crate::run::{DEFAULT_MAX_NODES, DEFAULT_MAX_STEPS};

const EXAMPLES: &str = "\
Examples:
  nodal run cases/cloud_square.toml
  nodal run cases/cloud_square.toml --set cloud.spacing=0.01 --out out/fine
  nodal run cases/cloud_disk_embedded.toml --set operators.kernel=cubic_spline --set 'study.spacings=[0.1, 0.05, 0.025]'
  nodal check cases/cloud_box_3d.toml --set cloud.layout=poisson_disk
  nodal run cases/cloud_box_3d.toml --threads 1 -q
  nodal run --restart out/oscillating_plate --set dynamics.end_time=2.0
  nodal plot out/oscillating_plate --frame peak --out plate.png

Results go to output.directory (default out/<case.name>): <name>.pvd (open it in ParaView),
one .vtp frame per run (dynamics: per output time, with energy.csv, probes.csv, their pictures energy.png and probes.png, and
checkpoint.json), summary.json and case.resolved.toml. Exit status: 0 success,
2 bad input (the message names the key or file), 130 interrupted by Ctrl-C or SIGTERM (a
dynamics run saves a frame and a checkpoint first), 1 any other failure.
Every key is documented in docs/case-format.md.";

/// Meshless discretisation with nodal integration: TOML cases in, VTK series and summary.json out.
#[derive(Debug, Parser)]
#[command(name = "nodal", version, about, after_help = EXAMPLES)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
    /// Say nothing but errors.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Say more: one line per stage.
    #[arg(short, long, global = true)]
    pub verbose: bool,
    /// Worker threads (default: one per core).
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

/// `nodal run`, `nodal check` or `nodal plot`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case and write its results.
    Run(CaseArgs),
    /// Validate a case (and build its clouds) without writing anything.
    Check(CaseArgs),
    /// Draw a frame of an output directory as a PNG (and the energies of a dynamics run).
    #[command(alias = "render", after_help = PLOT_HELP)]
    Plot(PlotArgs),
}

const PLOT_HELP: &str = "\
The frame's particles are drawn at their positions (2D: x-y; 3D: the two axes of largest extent,
nearer particles over farther ones) on axes of equal scale, coloured by the field (viridis),
with a colour bar spanning the field's range over the frame. With DIR/energy.csv (a dynamics
run) a second panel shows the kinetic, stored and total energy and the external work against
time, with the time of the frame marked.

Examples:
  nodal plot out/oscillating_plate
  nodal plot out/oscillating_plate --frame peak --out plate.png
  nodal plot out/oscillating_plate --field displacement.y --frame 10 --no-energy
  nodal plot out/cloud_square --field shepard_sum

Exit status: 0 success, 2 bad input (a missing DIR, no .pvd in it, an unknown field or frame;
the message names it), 1 any other failure.";

/// Arguments shared by `run` and `check`.
#[derive(Debug, Args)]
pub struct CaseArgs {
    /// The case file (TOML); with --restart, DIR/case.resolved.toml.
    #[arg(value_name = "CASE.toml", required_unless_present = "restart")]
    pub case: Option<PathBuf>,
    /// Continue the dynamics run saved in DIR (its checkpoint.json, written with every frame,
    /// every dynamics.checkpoint_every and on Ctrl-C or SIGTERM); the output goes on in DIR.
    /// Overrides still apply (e.g. a later dynamics.end_time).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["case", "out"])]
    pub restart: Option<PathBuf>,
    /// Override a key by its dotted path; the value is TOML, or a plain string
    /// (e.g. --set cloud.spacing=0.01 --set operators.kernel=cubic_spline). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<Override>,
    /// Output directory (replaces output.directory).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Refuse a run whose node count (estimated before anything is allocated) exceeds N.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_NODES)]
    pub max_nodes: usize,
    /// Refuse a case that needs more memory than SIZE (8G, 512M; bounded from below by its
    /// neighbour pairs before anything is allocated, and a direct factor by its symbolic
    /// analysis before it is) [default: the memory available].
    #[arg(long, value_name = "SIZE", value_parser = crate::run::memory::parse_size)]
    pub max_memory: Option<u64>,
    /// Refuse a dynamics run that needs more than N steps (counted from its time step before
    /// the first one).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
}

/// Arguments of `plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Output directory of `nodal run` (with its .pvd series).
    #[arg(value_name = "DIR")]
    pub directory: PathBuf,
    /// The PNG to write [default: DIR/CASE.png]; its folder is created.
    #[arg(long, value_name = "FILE.png")]
    pub out: Option<PathBuf>,
    /// Point field to colour by: a name (a vector gives its magnitude) or NAME.x, .y, .z
    /// [default: von_mises, else displacement, else the first scalar].
    #[arg(long, value_name = "NAME")]
    pub field: Option<String>,
    /// Frame to draw: K (from 0, as the frame files are numbered), last, or peak (the frame
    /// of largest displacement).
    #[arg(long, value_name = "K|last|peak", default_value_t = FrameChoice::Last)]
    pub frame: FrameChoice,
    /// Leave out the energy panel of a dynamics run.
    #[arg(long)]
    pub no_energy: bool,
}

impl PlotArgs {
    /// The options of [`crate::io::plot::plot`].
    pub fn options(&self) -> PlotOptions {
        PlotOptions {
            directory: self.directory.clone(),
            out: self.out.clone(),
            field: self.field.clone(),
            frame: self.frame,
            energy: !self.no_energy,
        }
    }
}
