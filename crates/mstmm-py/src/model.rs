//! The `Model` class: a validated model read from a file or a dict, given back as a dict,
//! solved into a `Spectrum`.

use crate::exceptions::ModelError;
use crate::spectrum::{invalid_reason, Spectrum, State};
use crate::{prefixed, solve_error, to_py};
use mstmm::solver::modal::{self, Reference};
use mstmm::solver::{SearchOptions, Solver, Target};
use mstmm::topology::{seed_booster_options, AnalysisOptions, Model as RsModel, ValidModel};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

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
