//! `rbd.simulate` and `rbd.compare`: the closed-loop runs of `rbd-sim run` and `rbd-sim
//! compare` (same engine, same summary keys, the CSV's columns as numpy arrays), with the GIL
//! released while they run.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use rbd_resolve::Strategy;
use rbd_sim::{Columns, Layout, Prepared, Scenario, Summary};
use serde_json::Value;

use crate::batch::thread_count;
use crate::errors::{ControlError, ScenarioError};
use crate::scenario;

/// One finished run: `summary` (dict, the keys of `rbd-sim run --json`) and `columns` (dict of
/// numpy arrays named as the CSV's columns: `t`, `q_<joint>`, `v_<joint>`, `tau_<joint>`,
/// `tip_x`…, `e_<row>`, `position_error` (and `orientation_error` with orientation rows),
/// `stability_index`, `homogeneous_applied` (bool), `acceleration_norm`, `rank` (int),
/// `minor_<columns>`, `manipulability`; SI units).
#[pyclass(module = "rbd", name = "SimResult", frozen)]
pub struct SimResult {
    summary: Py<PyAny>,
    columns: Py<PyDict>,
    method: String,
    /// What `rbd.Report` replays (`None` for a run finished by `rbd.Simulation`).
    pub(crate) replay: Option<Arc<Replay>>,
}

/// A run as `rbd.Report` needs it: its scenario (prepared again for the page) and its record.
pub(crate) struct Replay {
    pub(crate) scenario: Scenario,
    pub(crate) file: String,
    pub(crate) result: rbd_sim::RunResult,
}

#[pymethods]
impl SimResult {
    /// The run's summary (same keys as `rbd-sim run --json`).
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }

    /// Every recorded step, one numpy array per CSV column.
    #[getter]
    fn columns(&self, py: Python<'_>) -> Py<PyDict> {
        self.columns.clone_ref(py)
    }

    fn __repr__(&self) -> String {
        format!("rbd.SimResult(method='{}')", self.method)
    }
}

/// A run's summary and its recorded columns.
pub(crate) struct Finished {
    pub(crate) summary: Summary,
    pub(crate) columns: Columns,
    pub(crate) replay: Option<Replay>,
}

/// Prepares and runs one method (no Python involved: runs with the GIL released).
fn run_one(
    scenario: Scenario,
    file: &str,
    strategy: Strategy,
) -> Result<(Finished, Vec<String>), String> {
    let prepared = Prepared::new(scenario.clone(), file).map_err(|e| e.to_string())?;
    let rows: Vec<String> = prepared
        .scenario
        .task
        .iter()
        .map(|r| scenario::row_name(*r).to_owned())
        .collect();
    let mut columns = Columns::new(Layout::task_on(
        &prepared.coordinates,
        &rows,
        &prepared.minor_names(),
    ));
    let result = rbd_sim::run(&prepared, strategy, Some(&mut columns), None)
        .map_err(|e| format!("controller failed: {e}"))?;
    let finished = Finished {
        summary: result.summary.clone(),
        columns,
        replay: Some(Replay {
            scenario,
            file: file.to_owned(),
            result,
        }),
    };
    Ok((finished, prepared.warnings))
}

/// The recorded columns as a dict of numpy arrays by name (the flag as bool, the rank as int).
fn columns<'py>(py: Python<'py>, columns: Columns) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let (names, values) = columns.into_parts();
    for (name, column) in names.into_iter().zip(values) {
        let array = PyArray1::from_vec(py, column);
        let array = match name.as_str() {
            "homogeneous_applied" => array.call_method1("astype", ("bool",))?,
            "rank" => array.call_method1("astype", ("int64",))?,
            _ => array.into_any(),
        };
        out.set_item(name, array)?;
    }
    Ok(out)
}

pub(crate) fn result_of(
    py: Python<'_>,
    finished: Finished,
    warnings: &[String],
) -> PyResult<SimResult> {
    for w in warnings {
        PyErr::warn(
            py,
            &py.get_type::<PyUserWarning>(),
            &std::ffi::CString::new(w.as_str())?,
            1,
        )?;
    }
    let summary = serde_json::to_value(&finished.summary)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let summary = scenario::from_value(py, &summary)?;
    let method = summary
        .get_item("method")
        .and_then(|m| m.extract::<String>())
        .unwrap_or_default();
    Ok(SimResult {
        summary: summary.unbind(),
        columns: columns(py, finished.columns)?.unbind(),
        method,
        replay: finished.replay.map(Arc::new),
    })
}

pub(crate) fn strategy_of(name: &str) -> PyResult<Strategy> {
    rbd_sim::scenario::parse_method(&Value::String(name.trim().to_owned()))
        .map_err(|e| PyValueError::new_err(format!("method '{name}': {e}")))
}

/// Runs one method of a scenario, as `rbd-sim run --scenario FILE --method METHOD` does.
///
/// `scenario`: a path to a scenario file or a dict in the same format (a relative `urdf` is
/// then resolved against the working directory). `method`: a name with optional parameters
/// (`"norm-switching:alpha=20"`); default the scenario's first. `overrides` replace top-level
/// scenario keys (`step=0.001`, `duration=1.0`, `q0_deg=[…]`, `gains={…}`, …). A run that
/// diverges is a result (`summary["status"] == "diverged"`), not an error.
#[pyfunction]
#[pyo3(signature = (scenario, method=None, **overrides))]
pub(crate) fn simulate(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    method: Option<&str>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<SimResult> {
    let (scenario, file) = scenario::load(scenario, overrides)?;
    let strategy = match method {
        Some(m) => strategy_of(m)?,
        None => scenario.methods[0],
    };
    let (finished, warnings) = py
        .detach(|| run_one(scenario, &file, strategy))
        .map_err(ScenarioError::new_err)?;
    result_of(py, finished, &warnings)
}

/// Runs every method of a scenario (or `methods`), as `rbd-sim compare` does; returns a dict
/// from method label to `SimResult`, in order. Methods run in parallel on `threads` threads
/// (default: one per core), with the GIL released.
#[pyfunction]
#[pyo3(signature = (scenario, methods=None, *, threads=None, **overrides))]
pub(crate) fn compare<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    methods: Option<Vec<String>>,
    threads: Option<usize>,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (scenario, file) = scenario::load(scenario, overrides)?;
    let strategies: Vec<Strategy> = match methods {
        Some(names) => names
            .iter()
            .map(|n| strategy_of(n))
            .collect::<PyResult<_>>()?,
        None => scenario.methods.clone(),
    };
    let threads = thread_count(threads, strategies.len().max(1))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ControlError::new_err(e.to_string()))?;
    let runs: Vec<Result<(Finished, Vec<String>), String>> = py.detach(|| {
        pool.install(|| {
            strategies
                .par_iter()
                .map(|s| run_one(scenario.clone(), &file, *s))
                .collect()
        })
    });
    let out = PyDict::new(py);
    for (k, run) in runs.into_iter().enumerate() {
        let (finished, warnings) = run.map_err(ScenarioError::new_err)?;
        // the scenario's warnings once, not once per method
        let warnings = if k == 0 { warnings } else { Vec::new() };
        let result = result_of(py, finished, &warnings)?;
        out.set_item(result.method.clone(), Py::new(py, result)?)?;
    }
    Ok(out)
}
