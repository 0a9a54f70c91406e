//! The `mstmm` command line: topology dump, equations, natural frequencies, mode shapes and
//! the characteristic determinant of a model file.
//!
//! Exit codes: 0 on success; 2 for bad arguments or a bad model (the message on stderr names
//! the offending item; nothing is printed on stdout); 1 when the solve itself fails (for
//! example when the completeness check cannot be passed) or an output file cannot be
//! written. Nothing partial is printed on stdout on failure.

//!
//! This file is the argument parsing and the dispatch; every command is implemented in its
//! module of [`cli`].

mod cli;

use clap::{Args, Parser, Subcommand, ValueEnum};
use cli::Failure;
use mstmm::solver::Target;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "mstmm",
    version,
    about = "Natural vibration of coupled Euler–Bernoulli beams by the transfer matrix method of linear multibody systems (MSTMM) with virtual cutting of closed loops",
    after_help = "Exit codes: 0 success; 2 bad arguments or bad model file; 1 the solve failed or an output could not be written."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The analysed topology: parts, components, root, loops, virtual cuts, boundaries.
    Topology(TopologyArgs),
    /// The overall transfer equation: T, G and S block rows, cut relations, sizes of U_all.
    Equations(EquationsArgs),
    /// Natural frequencies, ascending, with the completeness check of every part.
    Solve(SolveArgs),
    /// Mode shapes: one CSV per mode and one SVG figure of all of them.
    Modes(ModesArgs),
    /// The scaled characteristic determinant |Δ(ω)| on a grid, with the roots marked.
    Det(DetArgs),
    /// The modal assurance criterion between two mode sets: at shared stations (`solve --json`)
    /// or shared sample points (`modes --json`); CSV on stdout, optionally an SVG heat map.
    Mac(MacArgs),
    /// A parameter sweep or flight table: every step solved (in parallel, resumable, in
    /// shards), the modes tracked by MAC into branches; writes DIR/sweep.csv, sweep.json,
    /// sweep.svg. `mstmm sweep merge --out DIR SHARD_DIR...` joins shards.
    Sweep(SweepArgs),
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// Sweep file (JSON; docs/sweeps.md).
    #[arg(value_name = "SWEEP.json", required = true)]
    sweep: Option<PathBuf>,
    /// Output folder (created if missing): plan.json, steps/NNNNN.json, sweep.csv, sweep.json,
    /// sweep.svg.
    #[arg(long, value_name = "DIR", required = true)]
    out: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Keep the step files of an interrupted run of the same sweep and solve only the rest.
    #[arg(long)]
    resume: bool,
    /// Solve only every n-th step, from step i (0 <= i < n), for a job array; no final outputs
    /// (join the shards with `mstmm sweep merge`).
    #[arg(long, value_name = "i/n")]
    shard: Option<String>,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Join the shard folders of one sweep into DIR, then track and write the outputs.
    Merge {
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The shard folders (`--out` of each `--shard` run).
        #[arg(value_name = "SHARD_DIR", required = true)]
        shards: Vec<PathBuf>,
    },
}

#[derive(Debug, Args)]
struct MacArgs {
    /// First mode set (rows): `mstmm solve --json` output with stations, or `mstmm modes --json`'s
    /// modes.json.
    a: PathBuf,
    /// Second mode set (columns), of the same kind.
    b: PathBuf,
    /// Also write the matrix as an SVG heat map.
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum NumberingArg {
    /// Components named after beams, positions and springs (the default rule).
    Names,
    /// The seed paper's numbering 1–19 of the core with two boosters (its Fig. 6).
    Seed,
}

#[derive(Debug, Args)]
struct ModelArgs {
    /// Model file (JSON, model format v1).
    model: PathBuf,
    /// Component numbering, root, cuts and input orders: the default rule or the seed's.
    #[arg(long, value_enum, default_value_t = NumberingArg::Names)]
    numbering: NumberingArg,
}

#[derive(Debug, Args)]
struct TopologyArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Print a JSON summary {root, loops, cuts, boundaries, unknowns, parts}.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct EquationsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// LaTeX instead of plain text.
    #[arg(long)]
    latex: bool,
}

#[derive(Debug, Args)]
struct TargetArgs {
    /// The lowest N natural frequencies, rigid-body modes included (default 10; at most 500
    /// per part).
    #[arg(long, value_name = "N", conflicts_with = "omega_max")]
    modes: Option<usize>,
    /// Every natural frequency up to W rad/s.
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    omega_max: Option<f64>,
}

impl TargetArgs {
    fn target(&self) -> Result<Target, Failure> {
        match (self.modes, self.omega_max) {
            (Some(0), _) => Err(Failure::Input("--modes: must be at least 1".into())),
            (Some(n), _) => Ok(Target::Lowest(n)),
            (None, Some(w)) if !(w.is_finite() && w > 0.0) => Err(Failure::Input(format!(
                "--omega-max: must be a finite number > 0, got {w}"
            ))),
            (None, Some(w)) => Ok(Target::UpTo(w)),
            (None, None) => Ok(Target::Lowest(10)),
        }
    }
}

#[derive(Debug, Args)]
struct SolveArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    target: TargetArgs,
    /// JSON: {"model", "modes": [{index, omega, hz, rigid_body, part, multiplicity, ..., "modal",
    /// "stations"}], "checks", "modal_reference"}.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// CSV: index,omega,hz,rigid_body,part,multiplicity,omega_error.
    #[arg(long)]
    csv: bool,
    /// After the table, the modal summary: effective masses with cumulative percentages, the
    /// generalised stiffness check and the slope at every station.
    #[arg(long, conflicts_with_all = ["csv", "json"])]
    summary: bool,
    /// Reference point of the rotational participation: BEAM:X (m from the beam's start) or
    /// `cg` (the centre of mass, the default).
    #[arg(long, value_name = "BEAM:X", default_value = "cg")]
    reference: String,
}

#[derive(Debug, Args)]
struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    target: TargetArgs,
    /// Output folder (created if missing): mode_NN.csv per mode, modes.csv, modes.svg.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Sample points per beam (2 to 100,001).
    #[arg(long, value_name = "P", default_value_t = 201)]
    points: usize,
    /// Also write DIR/modes.json: {"model", "modes": [{"mode": {...}, "shape": {"omega",
    /// "beams": [{"beam", "x", "y", "theta", "m", "q"}], "residual", "modal_mass"}}]}.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct DetArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Lower end of the ω grid, rad/s.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    omega_min: f64,
    /// Upper end of the ω grid, rad/s.
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    omega_max: f64,
    /// Grid points (2 to 1,000,000).
    #[arg(long, value_name = "P", default_value_t = 1000)]
    points: usize,
    /// Which connected part: a 1-based number or `all`.
    #[arg(long, value_name = "N|all", default_value = "1")]
    part: String,
    /// Output file: .svg (figure) or .csv (part,omega,abs_det,log10_abs_det,sign).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

fn run(cli: &Cli) -> Result<String, Failure> {
    match &cli.command {
        Command::Topology(a) => cli::topology::topology(a),
        Command::Equations(a) => cli::topology::equations(a),
        Command::Solve(a) => cli::solve::solve(a),
        Command::Modes(a) => cli::modes::modes(a),
        Command::Det(a) => cli::det::det(a),
        Command::Mac(a) => cli::mac::mac(a),
        Command::Sweep(a) => cli::sweep::sweep(a),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(out) => {
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(out.as_bytes()).and_then(|_| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: cannot write to stdout: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Run(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
