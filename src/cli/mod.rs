//! The command implementations of the `mstmm` binary, one module per command, and what they
//! share: the [`Failure`] with its exit code, reading a model into a solver, the limits on
//! `--points` and writing a file in place atomically.

pub(crate) mod det;
pub(crate) mod mac;
pub(crate) mod modes;
pub(crate) mod solve;
pub(crate) mod sweep;
pub(crate) mod topology;

use crate::{ModelArgs, NumberingArg};
use mstmm::files;
use mstmm::solver::{SolveError, Solver};
use mstmm::topology::{seed_booster_options, AnalysisOptions, ValidModel};
use std::path::Path;

/// Why a command failed, with its exit code.
#[derive(Debug)]
pub(crate) enum Failure {
    /// Bad arguments or a bad model: exit 2.
    Input(String),
    /// The solve failed or an output could not be written: exit 1.
    Run(String),
}

impl From<mstmm::Error> for Failure {
    fn from(e: mstmm::Error) -> Self {
        Failure::Input(e.to_string())
    }
}

pub(crate) fn solve_failure(path: &Path, e: SolveError) -> Failure {
    let msg = format!("{}: {e}", path.display());
    match e {
        SolveError::Topology(_)
        | SolveError::Compile(_)
        | SolveError::InvalidOption { .. }
        | SolveError::TooManyRoots { .. } => Failure::Input(msg),
        _ => Failure::Run(msg),
    }
}

pub(crate) fn options(model: &ValidModel, args: &ModelArgs) -> Result<AnalysisOptions, Failure> {
    match args.numbering {
        NumberingArg::Names => Ok(AnalysisOptions::default()),
        NumberingArg::Seed => seed_booster_options(model)
            .map_err(|e| Failure::Input(format!("{}: --numbering seed: {e}", args.model.display()))),
    }
}

pub(crate) fn solver(args: &ModelArgs) -> Result<Solver, Failure> {
    let model = mstmm::read_model(&args.model)?;
    let opts = options(&model, args)?;
    Solver::new(model, &opts).map_err(|e| solve_failure(&args.model, e))
}

/// Largest `--points` of `mstmm modes` (per beam): every sample of every mode is held until
/// the files are written (about 40 bytes each).
pub(crate) const MAX_SHAPE_POINTS: usize = 100_001;

/// Largest number of shape samples (modes × beams × points) of one `mstmm modes` run (about
/// 1 GB).
pub(crate) const MAX_SAMPLES: usize = 25_000_000;

/// Largest `--points` of `mstmm det`: one `Δ` evaluation each.
pub(crate) const MAX_GRID_POINTS: usize = 1_000_000;

/// `--points` within `[2, max]` (memory and time stay bounded).
pub(crate) fn check_points(points: usize, max: usize) -> Result<(), Failure> {
    if (2..=max).contains(&points) {
        Ok(())
    } else {
        Err(Failure::Input(format!(
            "--points: must be from 2 to {max}, got {points}"
        )))
    }
}

/// At most [`MAX_SAMPLES`] shape samples for `modes` modes of `beams` beams at `points` each.
pub(crate) fn check_samples(modes: usize, beams: usize, points: usize) -> Result<(), Failure> {
    let samples = modes.saturating_mul(beams).saturating_mul(points);
    if samples > MAX_SAMPLES {
        return Err(Failure::Input(format!(
            "--points {points} for {modes} modes of {beams} beams: {samples} samples, more than the \
             {MAX_SAMPLES} a run holds; ask for fewer points or modes"
        )));
    }
    Ok(())
}

pub(crate) fn write_file(path: &Path, contents: &str) -> Result<(), Failure> {
    files::write_atomic(path, contents).map_err(|e| Failure::Run(e.to_string()))
}
