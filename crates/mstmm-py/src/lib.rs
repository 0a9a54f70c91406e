//! # mstmm-py
//!
//! The Python module `mstmm` (PyO3, stable ABI from Python 3.9, built with maturin from
//! `crates/mstmm-py/pyproject.toml`): models read from a file or a `dict`, spectra with their
//! completeness checks and modal quantities as numpy arrays, mode shapes, and the sweeps of
//! [`mstmm::sweep`]. Everything is computed by the Rust library; this crate only converts, so
//! a spectrum read through Python is the library's bit for bit (`python/tests`). The GIL is
//! released while a model is compiled and solved, while modal quantities or mode shapes are
//! computed and while a sweep runs, so Python threads (and Dask's threaded workers) solve in
//! parallel.
//!
//! Errors become Python exceptions whose message is the command line's (naming the file and
//! the offending item): [`exceptions::ModelError`] for a bad model, [`exceptions::SolveError`]
//! for a failed solve, [`exceptions::SweepError`] for a bad or failed sweep, all subclasses of
//! [`exceptions::MstmmError`]; an argument out of range raises `ValueError`, an unreadable
//! file `OSError`.
//!
//! The Python side is documented in `docs/python.md` and typed by `mstmm.pyi`. The crate is
//! only an extension module when built with the `pyo3/extension-module` feature (maturin turns
//! it on); `cargo build` and `cargo clippy` build it as a plain library.

use mstmm::solver;
use mstmm::sweep::SweepError as RsSweepError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// The Python exception classes of the module.
pub mod exceptions {
    use pyo3::create_exception;
    use pyo3::exceptions::PyException;

    create_exception!(
        mstmm,
        MstmmError,
        PyException,
        "Base class of the errors of mstmm: a bad model, a failed solve, a bad or failed sweep."
    );
    create_exception!(
        mstmm,
        ModelError,
        MstmmError,
        "The model is malformed or invalid; the message names the file (if any) and the offending \
         item (beam, segment, field, spring, or line and column), as the command line's does."
    );
    create_exception!(
        mstmm,
        SolveError,
        MstmmError,
        "The solve failed: for example the argument-principle count disagrees with the roots \
         found, or fewer modes than asked lie below the search limit. Never a partial result."
    );
    create_exception!(
        mstmm,
        SweepError,
        MstmmError,
        "A sweep is malformed (file, parameter, pointer, step) or one of its steps failed."
    );
}

mod model;
mod spectrum;
mod sweep;

use exceptions::{ModelError, MstmmError, SolveError, SweepError};
pub use model::Model;
pub use spectrum::Spectrum;
use sweep::{merge_sweep, run_sweep};

/// Sample points per beam of the mode shapes behind the modal quantities (as `mstmm solve
/// --json`).
pub(crate) const MODAL_POINTS: usize = 201;

/// Largest `points` of a mode shape (as `mstmm modes --points`).
pub(crate) const MAX_SHAPE_POINTS: usize = 100_001;

/// `path: message` when the model came from a file, as the command line prints it.
pub(crate) fn prefixed(origin: &Option<PathBuf>, message: impl std::fmt::Display) -> String {
    match origin {
        Some(p) => format!("{}: {message}", p.display()),
        None => message.to_string(),
    }
}

/// The Python exception of a solver error: the model's (exit 2 on the command line) is a
/// `ModelError`, an option out of range a `ValueError`, the rest a `SolveError`.
pub(crate) fn solve_error(origin: &Option<PathBuf>, e: solver::SolveError) -> PyErr {
    let msg = prefixed(origin, &e);
    match e {
        solver::SolveError::Topology(_) | solver::SolveError::Compile(_) => ModelError::new_err(msg),
        solver::SolveError::InvalidOption { .. } => PyValueError::new_err(msg),
        _ => SolveError::new_err(msg),
    }
}

pub(crate) fn sweep_error(e: RsSweepError) -> PyErr {
    SweepError::new_err(e.to_string())
}

/// A Python object from JSON text (`json.loads`).
pub(crate) fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python object from a serialisable value, through JSON (floats round-trip exactly).
pub(crate) fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    loads(py, &text)
}

/// A fresh one-dimensional numpy array of `dtype` from its little-endian bytes.
pub(crate) fn ndarray<'py>(py: Python<'py>, bytes: &[u8], dtype: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    np.call_method1("frombuffer", (PyBytes::new(py, bytes), dtype))?
        .call_method0("copy")
}

pub(crate) fn f64_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = f64>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().flat_map(f64::to_le_bytes).collect();
    ndarray(py, &bytes, "<f8")
}

pub(crate) fn i64_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = usize>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().flat_map(|v| (v as i64).to_le_bytes()).collect();
    ndarray(py, &bytes, "<i8")
}

pub(crate) fn bool_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = bool>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().map(u8::from).collect();
    ndarray(py, &bytes, "?")
}

/// Natural vibration of coupled Euler–Bernoulli beams (a launch-vehicle core stage with
/// strap-on boosters, or any beams joined by springs) by the transfer matrix method of linear
/// multibody systems (MSTMM), with every spectrum checked complete by the argument principle.
///
/// ```python
/// import mstmm
/// model = mstmm.Model.from_json("examples/models/triple_beam_booster.json")
/// spectrum = model.solve(modes=12)          # the GIL is released while solving
/// spectrum.hz                               # numpy array, Hz
/// spectrum.rigid_body                       # numpy bool array
/// spectrum.effective_mass_translation       # modal quantities, on demand
/// shapes = spectrum.mode_shapes(points=101) # per mode: beams -> x, Y, Theta, M, Q arrays
/// ```
///
/// Classes: `Model` (read, validate, to_dict, solve), `Spectrum` (numpy arrays, checks,
/// modal quantities, mode shapes). Functions: `run_sweep`, `merge_sweep`. Exceptions:
/// `MstmmError` and its subclasses `ModelError`, `SolveError`, `SweepError`. Documentation:
/// docs/python.md.
#[pymodule]
#[pyo3(name = "mstmm")]
fn mstmm_py(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Model>()?;
    m.add_class::<Spectrum>()?;
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(merge_sweep, m)?)?;
    m.add("MstmmError", py.get_type::<MstmmError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SolveError", py.get_type::<SolveError>())?;
    m.add("SweepError", py.get_type::<SweepError>())?;
    Ok(())
}
