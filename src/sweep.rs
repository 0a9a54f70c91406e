//! Parameter sweeps (`mstmm sweep`): one model solved at many steps, each step the model with
//! some values replaced (JSON Pointers into its JSON), the modes tracked across the steps by
//! their shapes, in parallel, resumable and in shards. The file format, the tracking rules
//! and the outputs are described in `docs/sweeps.md`.
//!
//! ```
//! use mstmm::sweep::{self, Parameter, RunOptions, Sweep, TargetSpec};
//!
//! // A pinned–pinned beam whose EI goes from 1 to 4: ω₁ = π²·√(EI/m̄) doubles.
//! let model = serde_json::json!({"beams": [{"name": "b", "start": "pinned", "end": "pinned",
//!     "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]});
//! let sweep = Sweep {
//!     name: "EI".into(),
//!     model,
//!     parameters: vec![Parameter {
//!         pointer: "/beams/0/segments/0/EI".into(),
//!         values: vec![1.0.into(), 2.0.into(), 4.0.into()],
//!     }],
//!     combine: Default::default(),
//!     target: TargetSpec::Modes(2),
//!     points: 51,
//!     labels: None,
//! };
//! let plan = sweep.plan()?;
//! let dir = std::env::temp_dir().join(format!("mstmm-sweep-doc-{}", std::process::id()));
//! let report = sweep::run(&plan, &dir, &RunOptions::default())?;
//! let (result, _files) = report.result.expect("not a shard");
//! let first = |s: usize| result.steps[s].modes[0].omega;
//! assert!((first(2) / first(0) - 2.0).abs() < 1e-9);
//! // One branch per mode, straight through the sweep.
//! assert_eq!(result.tracking.branches, 2);
//! assert!(result.tracking.modes.iter().all(|row| row[0].branch == 1 && row[1].branch == 2));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod report;
mod run;
mod spec;
pub mod track;

pub use report::{csv, json, svg};
pub use run::{finalize, merge, run, solve_step, step_path, RunOptions, RunReport};
pub use spec::{Combine, Parameter, Plan, PlanStep, Sweep, TargetSpec, DEFAULT_POINTS, MAX_SAMPLES, MAX_STEPS};
pub use track::{Event, EventKind, Tracked, Tracking};

use crate::files::WriteError;
use mstmm_solver::SolveError;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A sweep failed. [`is_input`](Self::is_input) tells a bad sweep (exit 2) from a failed run
/// (exit 1).
#[derive(Debug, Error)]
pub enum SweepError {
    /// A file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The sweep file (or the model it names) is malformed.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field or parameter.
        message: String,
    },
    /// A pointer names no location in the model.
    #[error("parameter {parameter} `{pointer}`, step {step}: no such location in the model (a pointer must name a value that the model has)")]
    Pointer {
        /// 1-based parameter.
        parameter: usize,
        /// Its pointer.
        pointer: String,
        /// 0-based step.
        step: usize,
    },
    /// The model of a step is invalid.
    #[error(
        "step {step}{}: {parameters} makes the model invalid: {message}",
        label_suffix(label)
    )]
    InvalidStep {
        /// 0-based step.
        step: usize,
        /// Its label.
        label: String,
        /// The parameter(s) and value(s) responsible.
        parameters: String,
        /// The model's error.
        message: String,
    },
    /// The solve of a step failed.
    #[error("step {step}{}: {source}", label_suffix(label))]
    Solve {
        /// 0-based step.
        step: usize,
        /// Its label.
        label: String,
        /// Why.
        source: SolveError,
    },
    /// A folder holds something else than this sweep.
    #[error("{}: {message}", path.display())]
    Folder {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Steps without a file.
    #[error("{}: {} step(s) without a file: {}{}", dir.display(), steps.len(), list(steps), if steps.len() > 10 { ", …" } else { "" })]
    Missing {
        /// The folder.
        dir: PathBuf,
        /// The steps.
        steps: Vec<usize>,
    },
    /// A bad `--shard` or merge argument.
    #[error("shard: {0}")]
    Shard(String),
    /// The thread pool could not be built.
    #[error("threads: {0}")]
    Threads(String),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

fn label_suffix(label: &str) -> String {
    if label.is_empty() {
        String::new()
    } else {
        format!(" ({label})")
    }
}

fn list(steps: &[usize]) -> String {
    steps
        .iter()
        .take(10)
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

impl SweepError {
    /// Whether the sweep's input is at fault (a bad sweep file, model, folder or argument:
    /// exit 2), rather than a solve or a write (exit 1).
    pub fn is_input(&self) -> bool {
        !matches!(
            self,
            SweepError::Solve { .. } | SweepError::Write(_) | SweepError::Threads(_)
        )
    }

    /// The error with `path` as the file of a [`SweepError::File`] that names none yet.
    fn in_file(self, path: &Path) -> Self {
        match self {
            SweepError::File { path: p, message } if p == Path::new("sweep") => SweepError::File {
                path: path.to_path_buf(),
                message,
            },
            e => e,
        }
    }
}

/// One mode of one step, as stored in its step file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepMode {
    /// 1-based index in the step's spectrum.
    pub index: usize,
    /// ω, rad/s ([`mstmm_solver::Mode::omega`]).
    pub omega: f64,
    /// `Re ω²`.
    pub omega_sq_re: f64,
    /// `Im ω²`.
    pub omega_sq_im: f64,
    /// `"stable"`, `"divergence"` or `"flutter"`.
    pub stability: String,
    /// Whether a rigid-body mode.
    pub rigid_body: bool,
    /// 1-based part.
    pub part: usize,
    /// Multiplicity of its root.
    pub multiplicity: usize,
    /// Which copy of a repeated root.
    pub copy: usize,
    /// Estimated error of ω, rad/s.
    pub error: f64,
    /// The mass-weighted shape on the tracking grid: per beam (model order), `points` values
    /// `√(m̄(x)·h)·Y(x)` at `x = L·i/(points−1)` (empty for an unstable mode).
    pub shape: Vec<Vec<f64>>,
}

impl StepMode {
    /// Frequency in Hz.
    pub fn hz(&self) -> f64 {
        self.omega / (2.0 * std::f64::consts::PI)
    }

    /// Symmetry of the shape about the beams' mid-span on the grid,
    /// `Σ u_i·u_{n−1−i} / Σ u_i²` over all beams: about `+1` symmetric, `−1` antisymmetric
    /// (meaningful for a structure symmetric about mid-span); 0 without a shape.
    pub fn symmetry(&self) -> f64 {
        let (mut c, mut s) = (0.0, 0.0);
        for b in &self.shape {
            let n = b.len();
            for i in 0..n {
                c += b[i] * b[n - 1 - i];
                s += b[i] * b[i];
            }
        }
        if s > 0.0 {
            c / s
        } else {
            0.0
        }
    }
}

/// The content of one step file `DIR/steps/NNNNN.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRecord {
    /// 0-based step.
    pub step: usize,
    /// Its label.
    pub label: String,
    /// The parameter values.
    pub values: Vec<Value>,
    /// The modes, ascending.
    pub modes: Vec<StepMode>,
}

/// A finished sweep: the plan, every step and the tracking.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The plan.
    pub plan: Plan,
    /// The steps, in order.
    pub steps: Vec<StepRecord>,
    /// The branches and events.
    pub tracking: Tracking,
}
