//! `rbd.Simulation`: a closed-loop run of a scenario stepped from Python, one control period
//! at a time, with the state readable between steps and the run stoppable; `finish()` gives
//! the same `SimResult` as `rbd.simulate`.

use std::rc::Rc;

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_sim::{Columns, Layout, Prepared, Simulation as Run};

use crate::errors::{ControlError, ScenarioError};
use crate::scenario;
use crate::simulate::{Finished, result_of, strategy_of};

/// A run of a scenario, stepped by `step()`.
///
/// `Simulation(scenario, method=None, **overrides)`: the scenario as `rbd.simulate` takes it
/// (a path or a dict, top-level keys overridden by keyword), `method` default the scenario's
/// first; a joint-space scenario runs joint computed torque and takes no method. The state
/// (`t`, `q`, `v`, `tau`) is the simulated arm's, in SI units and joint order.
#[pyclass(module = "rbd", name = "Simulation", unsendable)]
pub struct Simulation {
    run: Option<Run<'static>>,
    columns: Columns,
    warnings: Vec<String>,
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (scenario, method=None, **overrides))]
    fn new(
        scenario: &Bound<'_, PyAny>,
        method: Option<&str>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (scenario, file) = scenario::load_any(scenario, overrides)?;
        let joint_space = scenario.is_joint_space();
        let strategy = match (method, joint_space) {
            (Some(_), true) => {
                return Err(ScenarioError::new_err(
                    "a joint-space scenario runs joint computed torque: give no method",
                ));
            }
            (Some(m), false) => Some(strategy_of(m)?),
            (None, false) => Some(scenario.methods[0]),
            (None, true) => None,
        };
        let prepared =
            Prepared::new(scenario, &file).map_err(|e| ScenarioError::new_err(e.to_string()))?;
        // one column per coordinate of the run's state (a planar joint's, the reduced state's)
        let layout = if joint_space {
            Layout::joint_space_on(&prepared.coordinates)
        } else {
            Layout::task_on(
                &prepared.coordinates,
                &prepared.scenario.row_names(),
                &prepared.minor_names(),
            )
        };
        let warnings = prepared.warnings.clone();
        let prepared = Rc::new(prepared);
        let run = match strategy {
            Some(strategy) => Run::new(prepared, strategy),
            None => Run::joint_space(prepared),
        }
        .map_err(|e| ScenarioError::new_err(e.to_string()))?;
        Ok(Self {
            run: Some(run),
            columns: Columns::new(layout),
            warnings,
        })
    }

    /// Advances `n` control periods (default 1), or fewer if the run ends; returns whether it
    /// goes on.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, n: usize) -> PyResult<bool> {
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the simulation was already finished"))?;
        for _ in 0..n {
            if !run
                .step(Some(&mut self.columns))
                .map_err(|e| ControlError::new_err(e.to_string()))?
            {
                return Ok(false);
            }
        }
        Ok(!run.is_finished())
    }

    /// Ends the run now, with status `stopped` and `reason`.
    #[pyo3(signature = (reason="stopped from Python"))]
    fn stop(&mut self, reason: &str) -> PyResult<()> {
        self.running()?.stop(reason);
        Ok(())
    }

    /// The summary and the recorded columns (a `SimResult`); the simulation is spent after it.
    fn finish(&mut self, py: Python<'_>) -> PyResult<crate::simulate::SimResult> {
        let run = self
            .run
            .take()
            .ok_or_else(|| PyValueError::new_err("the simulation was already finished"))?;
        let columns = std::mem::replace(&mut self.columns, Columns::new(Layout::joint_space(&[])));
        let finished = Finished {
            summary: run.finish().summary,
            columns,
            replay: None,
        };
        result_of(py, finished, &std::mem::take(&mut self.warnings))
    }

    /// Time of the current state, s.
    #[getter]
    fn t(&self) -> PyResult<f64> {
        Ok(self.spent_or()?.time())
    }

    /// Joint positions now (rad or m), a new array.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, self.spent_or()?.q()))
    }

    /// Joint velocities now, a new array.
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, self.spent_or()?.v()))
    }

    /// The torque applied over the last control period (N·m or N), a new array.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, self.spent_or()?.tau()))
    }

    /// The control step evaluated next (0-based).
    #[getter]
    fn step_index(&self) -> PyResult<usize> {
        Ok(self.spent_or()?.step_index())
    }

    /// Control steps of the whole run (the last one is recorded, not integrated).
    #[getter]
    fn steps(&self) -> PyResult<usize> {
        Ok(self.spent_or()?.steps())
    }

    /// Whether the run has ended (its last step, a stop, or `stop()`).
    #[getter]
    fn finished(&self) -> bool {
        self.run.as_ref().is_none_or(Run::is_finished)
    }

    fn __repr__(&self) -> String {
        match &self.run {
            Some(run) => format!(
                "rbd.Simulation(t={}, step {} of {}{})",
                run.time(),
                run.step_index(),
                run.steps(),
                if run.is_finished() { ", finished" } else { "" }
            ),
            None => "rbd.Simulation(spent)".to_owned(),
        }
    }
}

impl Simulation {
    fn running(&mut self) -> PyResult<&mut Run<'static>> {
        self.run
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the simulation was already finished"))
    }

    fn spent_or(&self) -> PyResult<&Run<'static>> {
        self.run
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("the simulation was already finished"))
    }
}
