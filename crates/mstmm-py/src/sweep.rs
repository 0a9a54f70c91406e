//! `run_sweep` and `merge_sweep`: the sweeps of [`mstmm::sweep`], run with the GIL released.

use crate::exceptions::SweepError;
use crate::{loads, sweep_error};
use mstmm::sweep::{self as rsweep, RunOptions, Sweep};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A unique temporary folder for a sweep run without an output folder.
pub(crate) fn temp_dir() -> PathBuf {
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
pub(crate) fn read_sweep(py: Python<'_>, sweep: &Bound<'_, PyAny>) -> PyResult<Sweep> {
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
pub(crate) fn run_sweep<'py>(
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
pub(crate) fn merge_sweep<'py>(py: Python<'py>, out: PathBuf, shards: Vec<PathBuf>) -> PyResult<Bound<'py, PyAny>> {
    let report = py.allow_threads(|| rsweep::merge(&out, &shards)).map_err(sweep_error)?;
    match report.result {
        Some((r, _)) => loads(py, &rsweep::json(&r)),
        None => Ok(py.None().into_bound(py)),
    }
}
