//! `rbd.simulate` and `rbd.compare`: the closed-loop runs of `rbd-sim run` and `rbd-sim
//! compare` (same engine, same summary keys, the CSV's columns as numpy arrays), with the GIL
//! released while they run.

use std::io::Write;
use std::sync::{Arc, Mutex};

use numpy::PyArray1;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use rbd_resolve::Strategy;
use rbd_sim::{CsvSink, Prepared, Scenario};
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

/// A `Write` into a buffer the caller keeps a handle on.
#[derive(Clone, Default)]
struct Buffer(Arc<Mutex<Vec<u8>>>);

impl Write for Buffer {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        let mut buffer = self
            .0
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?;
        buffer.extend_from_slice(bytes);
        Ok(bytes.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A run's summary as JSON text and its CSV text.
struct Finished {
    summary: String,
    csv: String,
}

/// Prepares and runs one method (no Python involved: runs with the GIL released).
fn run_one(
    scenario: Scenario,
    file: &str,
    strategy: Strategy,
) -> Result<(Finished, Vec<String>), String> {
    let prepared = Prepared::new(scenario, file).map_err(|e| e.to_string())?;
    let joint_names: Vec<String> = prepared.model.joint_names().map(str::to_owned).collect();
    let rows: Vec<String> = prepared
        .scenario
        .task
        .iter()
        .map(|r| scenario::row_name(*r).to_owned())
        .collect();
    let buffer = Buffer::default();
    let writer: Box<dyn Write> = Box::new(buffer.clone());
    let mut sink = CsvSink::new(writer, &joint_names, &rows, &prepared.minor_names())
        .map_err(|e| e.to_string())?;
    let result = rbd_sim::run(&prepared, strategy, Some(&mut sink), false)
        .map_err(|e| format!("controller failed: {e}"))?;
    drop(sink);
    let csv = buffer
        .0
        .lock()
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .map_err(|_| "the recorder failed".to_owned())?;
    let summary = serde_json::to_string(&result.summary).map_err(|e| e.to_string())?;
    Ok((Finished { summary, csv }, prepared.warnings))
}

/// The CSV text as a dict of numpy arrays by column.
fn columns<'py>(py: Python<'py>, csv_text: &str) -> PyResult<Bound<'py, PyDict>> {
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for record in reader.records() {
        let record = record.map_err(|e| PyValueError::new_err(e.to_string()))?;
        for (column, field) in values.iter_mut().zip(record.iter()) {
            column.push(field.parse::<f64>().map_err(|e| {
                PyValueError::new_err(format!("recorder column value '{field}': {e}"))
            })?);
        }
    }
    let out = PyDict::new(py);
    for (name, column) in header.into_iter().zip(values) {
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

fn result_of(py: Python<'_>, finished: Finished, warnings: &[String]) -> PyResult<SimResult> {
    for w in warnings {
        PyErr::warn(
            py,
            &py.get_type::<PyUserWarning>(),
            &std::ffi::CString::new(w.as_str())?,
            1,
        )?;
    }
    let summary = scenario::from_json(py, &finished.summary)?;
    let method = summary
        .get_item("method")
        .and_then(|m| m.extract::<String>())
        .unwrap_or_default();
    Ok(SimResult {
        summary: summary.unbind(),
        columns: columns(py, &finished.csv)?.unbind(),
        method,
    })
}

fn strategy_of(name: &str) -> PyResult<Strategy> {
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
