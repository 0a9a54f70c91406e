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

use mstmm::output::{CheckRecord, SpectrumRecord};
use mstmm::solver::modal::{self, ModalAnalysis, Reference};
use mstmm::solver::{self, Mode, ModeShape, SearchOptions, Solver, Stability, Target};
use mstmm::sweep::{self as rsweep, RunOptions, Sweep, SweepError as RsSweepError};
use mstmm::topology::{seed_booster_options, AnalysisOptions, Model as RsModel, ValidModel};
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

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

use exceptions::{ModelError, MstmmError, SolveError, SweepError};

/// Sample points per beam of the mode shapes behind the modal quantities (as `mstmm solve
/// --json`).
const MODAL_POINTS: usize = 201;

/// Largest `points` of a mode shape (as `mstmm modes --points`).
const MAX_SHAPE_POINTS: usize = 100_001;

/// `path: message` when the model came from a file, as the command line prints it.
fn prefixed(origin: &Option<PathBuf>, message: impl std::fmt::Display) -> String {
    match origin {
        Some(p) => format!("{}: {message}", p.display()),
        None => message.to_string(),
    }
}

/// The Python exception of a solver error: the model's (exit 2 on the command line) is a
/// `ModelError`, an option out of range a `ValueError`, the rest a `SolveError`.
fn solve_error(origin: &Option<PathBuf>, e: solver::SolveError) -> PyErr {
    let msg = prefixed(origin, &e);
    match e {
        solver::SolveError::Topology(_) | solver::SolveError::Compile(_) => ModelError::new_err(msg),
        solver::SolveError::InvalidOption { .. } => PyValueError::new_err(msg),
        _ => SolveError::new_err(msg),
    }
}

fn sweep_error(e: RsSweepError) -> PyErr {
    SweepError::new_err(e.to_string())
}

/// A Python object from JSON text (`json.loads`).
fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python object from a serialisable value, through JSON (floats round-trip exactly).
fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    loads(py, &text)
}

/// A fresh one-dimensional numpy array of `dtype` from its little-endian bytes.
fn ndarray<'py>(py: Python<'py>, bytes: &[u8], dtype: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    np.call_method1("frombuffer", (PyBytes::new(py, bytes), dtype))?
        .call_method0("copy")
}

fn f64_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = f64>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().flat_map(f64::to_le_bytes).collect();
    ndarray(py, &bytes, "<f8")
}

fn i64_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = usize>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().flat_map(|v| (v as i64).to_le_bytes()).collect();
    ndarray(py, &bytes, "<i8")
}

fn bool_array<'py>(py: Python<'py>, values: impl IntoIterator<Item = bool>) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.into_iter().map(u8::from).collect();
    ndarray(py, &bytes, "?")
}

/// A model (format v1), validated: beams of property segments, springs, point elements,
/// stations.
///
/// Build one with `Model.from_json(path)` or `Model.from_dict(d)`; `to_dict()` gives it back
/// as plain Python data (change it and `from_dict` it again for a variant). `solve()` finds its
/// natural frequencies.
#[pyclass(module = "mstmm", frozen)]
pub struct Model {
    model: ValidModel,
    /// The file it was read from (error messages name it, as the command line's do).
    origin: Option<PathBuf>,
}

impl Model {
    fn target(modes: Option<usize>, omega_max: Option<f64>) -> PyResult<Target> {
        match (modes, omega_max) {
            (Some(_), Some(_)) => Err(PyValueError::new_err("give `modes` or `omega_max`, not both")),
            (Some(n), None) => Ok(Target::Lowest(n)),
            (None, Some(w)) => Ok(Target::UpTo(w)),
            (None, None) => Ok(Target::Lowest(10)),
        }
    }

    fn analysis_options(&self, numbering: &str) -> PyResult<AnalysisOptions> {
        match numbering {
            "names" => Ok(AnalysisOptions::default()),
            "seed" => seed_booster_options(&self.model)
                .map_err(|e| ModelError::new_err(prefixed(&self.origin, format!("numbering seed: {e}")))),
            other => Err(PyValueError::new_err(format!(
                "numbering: must be \"names\" or \"seed\", got {other:?}"
            ))),
        }
    }
}

#[pymethods]
impl Model {
    /// Reads and validates the model file at `path` (JSON, model format v1).
    ///
    /// Raises `ModelError` for a malformed or invalid model (the message names the file and
    /// the offending item, as `mstmm solve` does) and `OSError` if the file cannot be read.
    #[staticmethod]
    fn from_json(py: Python<'_>, path: PathBuf) -> PyResult<Model> {
        let result = py.allow_threads(|| mstmm::read_model(&path));
        match result {
            Ok(model) => Ok(Model {
                model,
                origin: Some(path),
            }),
            Err(e @ mstmm::Error::Io { .. }) => Err(PyOSError::new_err(e.to_string())),
            Err(e @ mstmm::Error::Model { .. }) => Err(ModelError::new_err(e.to_string())),
        }
    }

    /// Validates a model given as plain Python data (what `json.load` of a model file gives:
    /// dicts, lists, strings, numbers). Floats are passed on exactly.
    ///
    /// Raises `ModelError` naming the offending item (an unknown field, a bad value, an item
    /// that is not an object, a beam a spring names that does not exist, …).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Model> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("allow_nan", false)?;
        let text: String = py
            .import("json")?
            .call_method("dumps", (d,), Some(&kwargs))
            .map_err(|e| ModelError::new_err(format!("the model is not JSON data: {e}")))?
            .extract()?;
        let model = py
            .allow_threads(|| RsModel::from_json(&text))
            .map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(Model { model, origin: None })
    }

    /// The model as plain Python data (dicts and lists, as in a model file); `Model.from_dict`
    /// reads it back to the same model.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.model.spec)
    }

    /// The model's name (`""` when it has none).
    #[getter]
    fn name(&self) -> &str {
        &self.model.spec.name
    }

    /// The beam names, in file order.
    #[getter]
    fn beams(&self) -> Vec<String> {
        self.model.beams.iter().map(|b| b.name.clone()).collect()
    }

    /// The names of the springs between two beams, in file order.
    #[getter]
    fn springs(&self) -> Vec<String> {
        self.model.springs.iter().map(|s| s.name.clone()).collect()
    }

    /// The file the model was read from, or `None`.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.origin.clone()
    }

    /// Natural frequencies, ascending, with the completeness check of every part.
    ///
    /// `modes`: the lowest N, rigid-body modes included (default 10); or `omega_max`: every
    /// natural frequency up to W rad/s (not both). `omega_limit`: with `modes`, search no
    /// higher than this (rad/s; fewer modes below it raise `SolveError`). `reference`: the
    /// point of the rotational participation, `"cg"` (the centre of mass) or `"BEAM:X"`.
    /// `numbering`: `"names"` (the default rule) or `"seed"` (the seed paper's numbering of
    /// the core with two boosters; the root and cuts change, not the roots).
    ///
    /// Raises `ValueError` for an option out of range, `ModelError` when the model cannot be
    /// analysed, `SolveError` when the solve fails. The GIL is released during the solve.
    #[pyo3(signature = (modes=None, omega_max=None, *, omega_limit=None, reference="cg", numbering="names"))]
    fn solve(
        &self,
        py: Python<'_>,
        modes: Option<usize>,
        omega_max: Option<f64>,
        omega_limit: Option<f64>,
        reference: &str,
        numbering: &str,
    ) -> PyResult<Spectrum> {
        let target = Self::target(modes, omega_max)?;
        let reference_point = Reference::parse(reference)
            .map_err(|e| PyValueError::new_err(format!("reference: {}", invalid_reason(e))))?;
        // A reference point off the model is a bad argument, found before the solve.
        modal::geometry(&self.model, &reference_point)
            .map_err(|e| PyValueError::new_err(prefixed(&self.origin, format!("reference {reference}: {e}"))))?;
        let options = self.analysis_options(numbering)?;
        let model = self.model.clone();
        let search = SearchOptions { omega_limit };
        let (solver, spectrum) = py
            .allow_threads(move || {
                let mut solver = Solver::new(model, &options)?;
                let spectrum = solver.solve_with(target, &search)?;
                Ok((solver, spectrum))
            })
            .map_err(|e| solve_error(&self.origin, e))?;
        Ok(Spectrum {
            spectrum,
            reference: reference_point,
            origin: self.origin.clone(),
            state: Mutex::new(State { solver, modal: None }),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, beams={}, springs={})",
            self.model.spec.name,
            self.model.beams.len(),
            self.model.springs.len()
        )
    }

    /// Pickling (for Dask and multiprocessing): a model travels as its `to_dict()`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let py = slf.py();
        let from_dict = py.get_type::<Model>().getattr("from_dict")?;
        Ok((from_dict, (slf.get().to_dict(py)?,)))
    }
}

/// The reason of an `InvalidOption`, else the error's text.
fn invalid_reason(e: solver::SolveError) -> String {
    match e {
        solver::SolveError::InvalidOption { reason, .. } => reason,
        e => e.to_string(),
    }
}

/// What a spectrum keeps for the quantities computed on demand.
struct State {
    solver: Solver,
    modal: Option<ModalAnalysis>,
}

impl State {
    /// Computes the modal analysis of `modes` once.
    fn ensure_modal(&mut self, modes: &[Mode], reference: &Reference) -> Result<(), solver::SolveError> {
        if self.modal.is_none() {
            self.modal = Some(modal::analyse_modes(&mut self.solver, modes, reference, MODAL_POINTS)?);
        }
        Ok(())
    }
}

/// The natural modes of a model, ascending, each root listed once per multiplicity, with the
/// argument-principle check of every connected part.
///
/// Per-mode fields are numpy arrays (one entry per mode): `omega` (rad/s), `hz`,
/// `omega_sq_re`, `omega_sq_im`, `omega_error`, `rigid_body`, `multiplicity`, `copy`, `part`,
/// `index`, `stability`, `stable`. The modal quantities (generalised mass and stiffness,
/// participation factors, effective masses and their cumulative fractions, for translation and
/// for rotation about the reference point) are computed from the mass-normalised shapes on
/// first access, as `mstmm solve --json` computes them (201 points per beam); they are NaN for
/// an unstable mode. `to_dict()` is the `mstmm solve --json` document.
#[pyclass(module = "mstmm", frozen)]
pub struct Spectrum {
    spectrum: solver::Spectrum,
    reference: Reference,
    origin: Option<PathBuf>,
    state: Mutex<State>,
}

impl Spectrum {
    fn modes(&self) -> &[Mode] {
        &self.spectrum.modes
    }

    /// Runs `f` on the modal analysis (computed once, with the GIL released).
    fn with_modal<R: Send>(&self, py: Python<'_>, f: impl FnOnce(&ModalAnalysis) -> R + Send) -> PyResult<R> {
        py.allow_threads(|| {
            let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
            state.ensure_modal(&self.spectrum.modes, &self.reference)?;
            Ok(f(state.modal.as_ref().unwrap_or_else(|| unreachable!("just computed"))))
        })
        .map_err(|e| solve_error(&self.origin, e))
    }

    /// One modal quantity per mode, NaN for an unstable mode.
    fn modal_column<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&modal::ModalProperties) -> f64 + Send + Sync,
    ) -> PyResult<Bound<'py, PyAny>> {
        let values = self.with_modal(py, |m| {
            m.modes
                .iter()
                .map(|p| p.as_ref().map_or(f64::NAN, &f))
                .collect::<Vec<f64>>()
        })?;
        f64_array(py, values)
    }

    fn shapes(&self, py: Python<'_>, which: &[usize], points: usize) -> PyResult<Vec<Option<ModeShape>>> {
        if !(2..=MAX_SHAPE_POINTS).contains(&points) {
            return Err(PyValueError::new_err(format!(
                "points: must be from 2 to {MAX_SHAPE_POINTS}, got {points}"
            )));
        }
        py.allow_threads(|| {
            let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
            which
                .iter()
                .map(|&k| {
                    let m = &self.spectrum.modes[k];
                    if m.stability == Stability::Stable {
                        state.solver.mode_shape(m, points).map(Some)
                    } else {
                        Ok(None)
                    }
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(|e| solve_error(&self.origin, e))
    }
}

/// A mode shape as `{"index", "omega", "residual", "modal_mass", "beams": {NAME: {"x", "Y",
/// "Theta", "M", "Q"}}}` with numpy arrays.
fn shape_dict<'py>(py: Python<'py>, mode: &Mode, shape: &ModeShape) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", mode.index)?;
    d.set_item("omega", shape.omega)?;
    d.set_item("residual", shape.residual)?;
    d.set_item("modal_mass", shape.modal_mass)?;
    let beams = PyDict::new(py);
    for b in &shape.beams {
        let e = PyDict::new(py);
        e.set_item("x", f64_array(py, b.x.iter().copied())?)?;
        e.set_item("Y", f64_array(py, b.y.iter().copied())?)?;
        e.set_item("Theta", f64_array(py, b.theta.iter().copied())?)?;
        e.set_item("M", f64_array(py, b.m.iter().copied())?)?;
        e.set_item("Q", f64_array(py, b.q.iter().copied())?)?;
        beams.set_item(&b.beam, e)?;
    }
    d.set_item("beams", beams)?;
    Ok(d)
}

#[pymethods]
impl Spectrum {
    fn __len__(&self) -> usize {
        self.spectrum.modes.len()
    }

    fn __repr__(&self) -> String {
        let hz: Vec<String> = self.modes().iter().map(|m| format!("{:.6}", m.hz())).collect();
        format!(
            "Spectrum(modes={}, complete={}, hz=[{}])",
            self.spectrum.modes.len(),
            if self.complete() { "True" } else { "False" },
            hz.join(", ")
        )
    }

    /// Angular frequencies, rad/s (`Re √ω²` for an unstable root).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.omega))
    }

    /// Frequencies, Hz.
    #[getter]
    fn hz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(Mode::hz))
    }

    /// `Re ω²` (rad²/s²): negative for a divergence.
    #[getter]
    fn omega_sq_re<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.omega_sq_re))
    }

    /// `Im ω²` (rad²/s²): nonzero for a flutter root.
    #[getter]
    fn omega_sq_im<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.omega_sq_im))
    }

    /// Estimated error of `omega`, rad/s (0 for rigid-body modes).
    #[getter]
    fn omega_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.error))
    }

    /// Whether each mode is a rigid-body mode (`ω = 0`).
    #[getter]
    fn rigid_body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        bool_array(py, self.modes().iter().map(|m| m.rigid_body))
    }

    /// Whether each mode is stable (real `ω² ≥ 0`).
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        bool_array(py, self.modes().iter().map(|m| m.stability == Stability::Stable))
    }

    /// `"stable"`, `"divergence"` (real `ω² < 0`) or `"flutter"` (complex `ω²`) per mode, as a
    /// numpy array of strings.
    #[getter]
    fn stability<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let names: Vec<&str> = self.modes().iter().map(|m| m.stability.name()).collect();
        py.import("numpy")?
            .call_method1("array", (PyList::new(py, names)?, "<U10"))
    }

    /// Multiplicity of each mode's root (a root is listed that many times).
    #[getter]
    fn multiplicity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        i64_array(py, self.modes().iter().map(|m| m.multiplicity))
    }

    /// Which copy of a repeated root each mode is (0-based).
    #[getter]
    fn copy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        i64_array(py, self.modes().iter().map(|m| m.copy))
    }

    /// The 1-based connected part of each mode.
    #[getter]
    fn part<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        i64_array(py, self.modes().iter().map(|m| m.part))
    }

    /// The 1-based index of each mode.
    #[getter]
    fn index<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        i64_array(py, self.modes().iter().map(|m| m.index))
    }

    /// The completeness check of every connected part, as `mstmm solve --json` prints them:
    /// `{"part", "counted", "found", "complete", "omega_sq_left", "omega_sq_right",
    /// "omega_sq_height", "omega_limit", "worst_rounding"}`.
    #[getter]
    fn checks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let records: Vec<CheckRecord> = self.spectrum.checks.iter().map(CheckRecord::from).collect();
        to_py(py, &records)
    }

    /// Whether every part's argument-principle count equals the roots found (always true for
    /// a spectrum that was returned: a disagreement raises `SolveError`).
    #[getter]
    fn complete(&self) -> bool {
        self.spectrum.checks.iter().all(|c| CheckRecord::from(c).complete)
    }

    /// Real `Δ` evaluations of the search.
    #[getter]
    fn real_evaluations(&self) -> usize {
        self.spectrum.real_evaluations
    }

    /// Complex `Δ` evaluations of the completeness checks.
    #[getter]
    fn complex_evaluations(&self) -> usize {
        self.spectrum.complex_evaluations
    }

    /// Generalised mass of each mode's mass-normalised shape (1 up to rounding); NaN for an
    /// unstable mode.
    #[getter]
    fn generalized_mass<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.generalized_mass)
    }

    /// Generalised stiffness (the Rayleigh numerator, `ω²` times the generalised mass for an
    /// exact mode).
    #[getter]
    fn generalized_stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.generalized_stiffness)
    }

    /// Participation factor for lateral translation, kg (mass-normalised shapes).
    #[getter]
    fn participation_translation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.participation.translation)
    }

    /// Participation factor for rotation about the reference point, kg·m.
    #[getter]
    fn participation_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.participation.rotation)
    }

    /// Effective mass for lateral translation, kg.
    #[getter]
    fn effective_mass_translation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.effective_mass.translation)
    }

    /// Effective mass for rotation about the reference point, kg·m².
    #[getter]
    fn effective_mass_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.effective_mass.rotation)
    }

    /// Cumulative translational effective-mass fraction up to each mode (of the total mass).
    #[getter]
    fn cumulative_translation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.cumulative.translation)
    }

    /// Cumulative rotational effective-mass fraction up to each mode (of the inertia about the
    /// reference point).
    #[getter]
    fn cumulative_rotation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.modal_column(py, |p| p.cumulative.rotation)
    }

    /// Per mode, every modal quantity as `mstmm solve --json` gives it (`generalized_mass`,
    /// `generalized_stiffness`, `stiffness_terms`, `participation`, `effective_mass`,
    /// `cumulative`, `energy`, `stations`), or `None` for an unstable mode.
    #[getter]
    fn modal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.with_modal(py, |m| serde_json::to_string(&m.modes))?;
        loads(py, &text.map_err(|e| PyValueError::new_err(e.to_string()))?)
    }

    /// What the rotational quantities refer to, as `mstmm solve --json`'s `modal_reference`:
    /// `{"reference", "z", "centre_of_mass", "total_mass", "inertia", "axial_offsets",
    /// "consistent"}`.
    #[getter]
    fn modal_reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py, true)?.get_item("modal_reference")
    }

    /// The `mstmm solve --json` document: `{"model", "modes": [...], "checks": [...],
    /// "modal_reference"}`; without the modal quantities (and faster) when `modal` is false.
    #[pyo3(signature = (modal=true))]
    fn to_dict<'py>(&self, py: Python<'py>, modal: bool) -> PyResult<Bound<'py, PyAny>> {
        let text = py
            .allow_threads(|| {
                let mut state = self.state.lock().unwrap_or_else(|p| p.into_inner());
                if modal {
                    state.ensure_modal(&self.spectrum.modes, &self.reference)?;
                }
                let State { solver, modal } = &*state;
                let model = &solver.analysis.model;
                let record = match modal {
                    Some(m) => SpectrumRecord::with_modal(model, &self.spectrum, m),
                    None => SpectrumRecord::new(&model.spec.name, &self.spectrum),
                };
                Ok(serde_json::to_string(&record).unwrap_or_else(|e| unreachable!("a record serialises: {e}")))
            })
            .map_err(|e| solve_error(&self.origin, e))?;
        loads(py, &text)
    }

    /// The mode shapes, mass-normalised (unit generalised mass) with the sign rule of `mstmm
    /// modes`, sampled with about `points` points per beam: one dict per mode, `{"index",
    /// "omega", "residual", "modal_mass", "beams": {NAME: {"x", "Y", "Theta", "M", "Q"}}}` with
    /// numpy arrays (`x` from the beam's start; a point where `M` or `Q` jumps appears twice),
    /// or `None` for an unstable mode. The GIL is released while they are computed.
    #[pyo3(signature = (points=201))]
    fn mode_shapes<'py>(&self, py: Python<'py>, points: usize) -> PyResult<Bound<'py, PyList>> {
        let which: Vec<usize> = (0..self.spectrum.modes.len()).collect();
        let shapes = self.shapes(py, &which, points)?;
        let list = PyList::empty(py);
        for (m, s) in self.spectrum.modes.iter().zip(&shapes) {
            match s {
                Some(s) => list.append(shape_dict(py, m, s)?)?,
                None => list.append(py.None())?,
            }
        }
        Ok(list)
    }

    /// The shape of mode `index` (1-based), as one entry of `mode_shapes`.
    #[pyo3(signature = (index, points=201))]
    fn mode_shape<'py>(&self, py: Python<'py>, index: usize, points: usize) -> PyResult<Bound<'py, PyAny>> {
        let n = self.spectrum.modes.len();
        if !(1..=n).contains(&index) {
            return Err(PyValueError::new_err(format!(
                "index: must be from 1 to {n}, got {index}"
            )));
        }
        let shapes = self.shapes(py, &[index - 1], points)?;
        match &shapes[0] {
            Some(s) => Ok(shape_dict(py, &self.spectrum.modes[index - 1], s)?.into_any()),
            None => Ok(py.None().into_bound(py)),
        }
    }
}

/// A unique temporary folder for a sweep run without an output folder.
fn temp_dir() -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    std::env::temp_dir().join(format!(
        "mstmm-py-sweep-{}-{}-{nanos}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

/// A sweep from a path or from plain Python data.
fn read_sweep(py: Python<'_>, sweep: &Bound<'_, PyAny>) -> PyResult<Sweep> {
    if sweep.is_instance_of::<PyDict>() {
        let kwargs = PyDict::new(py);
        kwargs.set_item("allow_nan", false)?;
        let text: String = py
            .import("json")?
            .call_method("dumps", (sweep,), Some(&kwargs))
            .map_err(|e| SweepError::new_err(format!("sweep: not JSON data: {e}")))?
            .extract()?;
        py.allow_threads(|| Sweep::from_json(&text, Path::new(".")))
            .map_err(sweep_error)
    } else if sweep.is_instance_of::<PyString>() || sweep.hasattr("__fspath__")? {
        let path: PathBuf = sweep.extract()?;
        py.allow_threads(|| Sweep::read(&path)).map_err(sweep_error)
    } else {
        Err(PyTypeError::new_err(
            "sweep: must be a path (str or os.PathLike) or a dict (the sweep file's content)",
        ))
    }
}

/// Runs a parameter sweep (docs/sweeps.md): every step solved in parallel (the GIL released),
/// the modes tracked by MAC into branches.
///
/// `sweep`: a sweep file's path, or its content as a dict (a `"model"` path is then relative
/// to the working directory). `out`: the output folder (`plan.json`, `steps/`, `sweep.csv`,
/// `sweep.json`, `sweep.svg`, as `mstmm sweep --out`); without it the sweep runs in a
/// temporary folder that is removed afterwards. `threads`, `resume`, `shard=(i, n)`: as
/// `mstmm sweep`.
///
/// Returns the `sweep.json` document (steps with their modes, branches, events), or `None`
/// for a shard (join the shards with `merge_sweep`). Raises `SweepError` (naming the file,
/// parameter, pointer or step).
#[pyfunction]
#[pyo3(signature = (sweep, out=None, *, threads=None, resume=false, shard=None))]
fn run_sweep<'py>(
    py: Python<'py>,
    sweep: &Bound<'py, PyAny>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    resume: bool,
    shard: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyAny>> {
    if threads == Some(0) {
        return Err(PyValueError::new_err("threads: must be at least 1"));
    }
    let sweep = read_sweep(py, sweep)?;
    let (dir, temporary) = match out {
        Some(d) => (d, false),
        None => (temp_dir(), true),
    };
    let options = RunOptions {
        threads,
        resume,
        shard,
        progress: false,
    };
    let result = py.allow_threads(|| {
        let plan = sweep.plan()?;
        let report = rsweep::run(&plan, &dir, &options);
        if temporary {
            let _ = std::fs::remove_dir_all(&dir);
        }
        report
    });
    match result.map_err(sweep_error)?.result {
        Some((r, _files)) => loads(py, &rsweep::json(&r)),
        None => Ok(py.None().into_bound(py)),
    }
}

/// Joins the shard folders of one sweep into `out`, then tracks the modes and writes the
/// outputs (as `mstmm sweep merge`). Returns the `sweep.json` document.
#[pyfunction]
fn merge_sweep<'py>(py: Python<'py>, out: PathBuf, shards: Vec<PathBuf>) -> PyResult<Bound<'py, PyAny>> {
    let report = py.allow_threads(|| rsweep::merge(&out, &shards)).map_err(sweep_error)?;
    match report.result {
        Some((r, _)) => loads(py, &rsweep::json(&r)),
        None => Ok(py.None().into_bound(py)),
    }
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
