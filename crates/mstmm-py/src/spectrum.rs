//! The `Spectrum` class: the natural modes as numpy arrays, the completeness checks, the modal
//! quantities on demand and the mode shapes.

use crate::{bool_array, f64_array, i64_array, loads, solve_error, to_py, MAX_SHAPE_POINTS, MODAL_POINTS};
use mstmm::output::{CheckRecord, SpectrumRecord};
use mstmm::solver::modal::{self, ModalAnalysis, Reference};
use mstmm::solver::{self, Mode, ModeShape, Solver, Stability};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::Mutex;

/// The reason of an `InvalidOption`, else the error's text.
pub(crate) fn invalid_reason(e: solver::SolveError) -> String {
    match e {
        solver::SolveError::InvalidOption { reason, .. } => reason,
        e => e.to_string(),
    }
}

/// What a spectrum keeps for the quantities computed on demand.
pub(crate) struct State {
    pub(crate) solver: Solver,
    pub(crate) modal: Option<ModalAnalysis>,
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
/// `omega_sq_re`, `omega_sq_im`, `omega_error`, `damping_ratio`, `decay_rate`, `rigid_body`,
/// `multiplicity`, `copy`, `part`,
/// `index`, `stability`, `stable`. The modal quantities (generalised mass and stiffness,
/// participation factors, effective masses and their cumulative fractions, for translation and
/// for rotation about the reference point) are computed from the mass-normalised shapes on
/// first access, as `mstmm solve --json` computes them (201 points per beam); they are NaN for
/// an unstable mode. `to_dict()` is the `mstmm solve --json` document.
#[pyclass(module = "mstmm", frozen)]
pub struct Spectrum {
    pub(crate) spectrum: solver::Spectrum,
    pub(crate) reference: Reference,
    pub(crate) origin: Option<PathBuf>,
    pub(crate) state: Mutex<State>,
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
                    let damped = state.solver.parts.get(m.part - 1).is_some_and(|p| p.is_damped());
                    if m.stability == Stability::Stable && !damped {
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
pub(crate) fn shape_dict<'py>(py: Python<'py>, mode: &Mode, shape: &ModeShape) -> PyResult<Bound<'py, PyDict>> {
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

    /// Damping ratio `ζ = Im ω/|ω|` of each mode (0 without dampers or loss factors; for a
    /// damped model `omega` is `|ω|`).
    #[getter]
    fn damping_ratio<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.damping_ratio))
    }

    /// Decay rate `Im ω` of each mode, 1/s (0 without damping).
    #[getter]
    fn decay_rate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        f64_array(py, self.modes().iter().map(|m| m.decay_rate))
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
