//! `rbd.Report`: the HTML page of `rbd-sim compare --report` from `rbd.simulate` /
//! `rbd.compare` results, written to a file or shown inline in Jupyter.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_sim::Prepared;
use rbd_sim::report::{PackagePaths, ReportOptions, comparison_report};

use crate::errors::ScenarioError;
use crate::simulate::{Replay, SimResult};

/// A self-contained HTML report (docs/report.md) of runs of one scenario: the summary table,
/// the figures and the 3-D replay of every run, three.js inlined (the page needs no network).
///
/// `runs`: one `SimResult`, a dict of them (as `rbd.compare` returns) or a list, all of the same
/// scenario, from `rbd.simulate` or `rbd.compare`. `package_paths`: `{NAME: DIR}` for meshes
/// named `package://NAME/…` (`ROS_PACKAGE_PATH` is searched after).
#[pyclass(module = "rbd", name = "Report", frozen)]
pub struct Report {
    html: String,
    warnings: Vec<String>,
}

#[pymethods]
impl Report {
    #[new]
    #[pyo3(signature = (runs, *, package_paths=None))]
    fn new(
        py: Python<'_>,
        runs: &Bound<'_, PyAny>,
        package_paths: Option<HashMap<String, PathBuf>>,
    ) -> PyResult<Self> {
        let items: Vec<Bound<'_, PyAny>> = if runs.is_instance_of::<SimResult>() {
            vec![runs.clone()]
        } else if let Ok(dict) = runs.cast::<PyDict>() {
            dict.values().iter().collect()
        } else {
            runs.try_iter()
                .map_err(|_| PyTypeError::new_err("runs: a SimResult, a dict or a list of them"))?
                .collect::<PyResult<_>>()?
        };
        let mut replays: Vec<Arc<Replay>> = Vec::with_capacity(items.len());
        for (k, item) in items.iter().enumerate() {
            let result = item.cast::<SimResult>().map_err(|_| {
                PyTypeError::new_err(format!("runs[{k}]: a SimResult, not {}", item.get_type()))
            })?;
            let replay = result.get().replay.clone().ok_or_else(|| {
                PyValueError::new_err(format!(
                    "runs[{k}]: finished by rbd.Simulation, which keeps no record to replay; \
                     use rbd.simulate or rbd.compare"
                ))
            })?;
            replays.push(replay);
        }
        let Some(first) = replays.first().cloned() else {
            return Err(PyValueError::new_err("runs: no run to report"));
        };
        // the scenario has no equality of its own; its full Debug text stands for it
        let same = format!("{:?}", first.scenario);
        if let Some(k) = replays
            .iter()
            .position(|r| format!("{:?}", r.scenario) != same)
        {
            return Err(PyValueError::new_err(format!(
                "runs[{k}]: a run of another scenario than runs[0] ({}); a report shows the \
                 runs of one scenario",
                first.scenario.name
            )));
        }
        let options = ReportOptions {
            packages: PackagePaths::new(package_paths.unwrap_or_default().into_iter().collect()),
            ..ReportOptions::default()
        };
        let page = py
            .detach(|| {
                let prepared = Prepared::new(first.scenario.clone(), &first.file)
                    .map_err(|e| e.to_string())?;
                let results: Vec<_> = replays.iter().map(|r| r.result.clone()).collect();
                comparison_report(&prepared, &results, &options).map_err(|e| e.to_string())
            })
            .map_err(ScenarioError::new_err)?;
        Ok(Report {
            html: page.html,
            warnings: page.warnings,
        })
    }

    /// The HTML document.
    #[getter]
    fn html(&self) -> &str {
        &self.html
    }

    /// Meshes the page could not draw (the file missing, or not STL/OBJ), naming link and file.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Writes the page to `path`.
    fn write(&self, path: PathBuf) -> PyResult<()> {
        std::fs::write(&path, &self.html)
            .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))
    }

    /// The page inline in Jupyter: an iframe whose `srcdoc` is the page, so that its script
    /// and style stay apart from the notebook's.
    fn _repr_html_(&self) -> String {
        let escaped = self.html.replace('&', "&amp;").replace('"', "&quot;");
        format!(
            "<iframe srcdoc=\"{escaped}\" style=\"width: 100%; height: 900px; border: 0\" \
             sandbox=\"allow-scripts\"></iframe>"
        )
    }

    fn __repr__(&self) -> String {
        format!("rbd.Report({:.2} MB)", self.html.len() as f64 / 1e6)
    }
}
