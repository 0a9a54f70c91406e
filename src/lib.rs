//! # mstmm
//!
//! Natural vibration of coupled Euler–Bernoulli beams (a launch-vehicle core with strap-on
//! boosters, or any beams joined by springs) by the transfer matrix method of linear
//! multibody systems (MSTMM), with closed loops opened by *virtual cutting*.
//!
//! This crate gathers the layers of the workspace and adds what the `mstmm` command line and
//! the examples need on top of them:
//!
//! | layer | crate | what it does |
//! |---|---|---|
//! | [`elements`] | `mstmm-elements` | beam, spring, point-element and dummy-body transfer matrices |
//! | [`topology`] | `mstmm-topology` | model files, component graph, root, loops, virtual cuts |
//! | [`compiler`] | `mstmm-compiler` | the symbolic `T`, `G`, `S` rows of `U_all` and a fast evaluator |
//! | [`solver`] | `mstmm-solver` | scaled determinant, certified root search, mode shapes |
//! | [`report`] ([`output`], [`svg`]) | this crate | tables, CSV, JSON, SVG figures |
//! | [`shapes`], [`mac`] | this crate | interpolation and symmetry of a mode shape, MAC between mode sets |
//! | [`sweep`] | this crate | parameter sweeps and flight tables, modes tracked by MAC (crossings, veerings) |
//!
//! ## Tutorial: the seed's two beams and three springs
//!
//! A free–free beam over a pinned–pinned beam under tension `S = 4·EI/L²`, joined by three
//! springs `K = 100·EI/L³` at `ξ = 0.2, 0.5, 0.8` (the seed's Sect. 3). Three springs between
//! two beams close two loops; the analysis cuts each of them at a spring and the reduced
//! matrix is 12 × 12. The dimensionless first frequency `ω̄ = (m̄ω²L⁴/EI)^{1/4}` agrees with
//! an independent finite-element model (2.849384).
//!
//! ```
//! use mstmm::solver::{Solver, Target};
//! use mstmm::topology::{AnalysisOptions, Model};
//!
//! let json = r#"{
//!   "beams": [
//!     {"name": "upper", "start": "free", "end": "free",
//!      "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78}]},
//!     {"name": "lower", "start": "pinned", "end": "pinned",
//!      "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78, "axial_force": 666.68}]}
//!   ],
//!   "springs": [
//!     {"name": "k1", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.2}, "b": {"beam": "lower", "x": 0.2}},
//!     {"name": "k2", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.5}, "b": {"beam": "lower", "x": 0.5}},
//!     {"name": "k3", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.8}, "b": {"beam": "lower", "x": 0.8}}
//!   ]
//! }"#;
//! let model = Model::from_json(json)?;
//! let mut solver = Solver::new(model, &AnalysisOptions::default())?;
//! assert_eq!(solver.analysis.loops(), 2);
//! assert_eq!(solver.analysis.unknowns(), 12);
//!
//! let spectrum = solver.solve(Target::Lowest(3))?;
//! // Every part's argument-principle count agrees with the roots found.
//! assert!(spectrum.checks.iter().all(|c| c.counted as usize == c.found));
//! let (ei, m, l) = (166.67_f64, 0.78_f64, 1.0_f64);
//! let omega_bar = |w: f64| (m * w * w * l.powi(4) / ei).powf(0.25);
//! assert!(!spectrum.modes[0].rigid_body);
//! assert!((omega_bar(spectrum.modes[0].omega) - 2.849384).abs() < 1e-5);
//!
//! // Its mode shape, and its symmetry about mid-span (the first mode is symmetric).
//! let shape = solver.mode_shape(&spectrum.modes[0], 101)?;
//! assert!(mstmm::shapes::symmetry(&shape) > 0.99);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Read a model file with [`read_model`]; its errors name the file and, for a bad model, the
//! offending item (beam, segment, field, or line and column).

pub use mstmm_compiler as compiler;
pub use mstmm_elements as elements;
pub use mstmm_solver as solver;
pub use mstmm_topology as topology;

pub mod files;
pub mod mac;
pub mod report;
pub mod shapes;
pub mod sweep;

/// Text, CSV and JSON renderings of a spectrum and of mode shapes: [`report::text`],
/// [`report::csv`] and [`report::records`] under one path.
pub mod output {
    pub use crate::report::csv::*;
    pub use crate::report::records::*;
    pub use crate::report::text::*;
}

/// The SVG figures: the writer ([`report::svg`]), the chart ([`report::chart`]) and the
/// mode-shape figure ([`report::mode_figure`]) under one path.
pub mod svg {
    pub use crate::report::chart::*;
    pub use crate::report::mode_figure::*;
    pub use crate::report::svg::*;
}

/// The Rust snippets of `README.md`, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

use mstmm_topology::{Model, TopologyError, ValidModel};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A model file could not be read.
#[derive(Debug, Error)]
pub enum Error {
    /// The file could not be opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file was read but the model is malformed or invalid.
    #[error("{}: {source}", path.display())]
    Model {
        /// The file.
        path: PathBuf,
        /// The error, naming the offending item.
        source: TopologyError,
    },
}

/// Reads and validates the model file at `path` (model format v1, JSON); `-` reads standard
/// input.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read, [`Error::Model`] if it is not a valid model;
/// both name the path (`-` for standard input).
pub fn read_model(path: impl AsRef<Path>) -> Result<ValidModel, Error> {
    let path = path.as_ref();
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let text = if path == Path::new("-") {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut text).map_err(io)?;
        text
    } else {
        std::fs::read_to_string(path).map_err(io)?
    };
    Model::from_json(&text).map_err(|source| Error::Model {
        path: path.to_path_buf(),
        source,
    })
}
