//! `rbd.Controller`: the resolved-acceleration controller of `rbd-sim` (paper Eq. 18 with
//! Eq. 3) for use in any simulator's step loop.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_jacobian::FullRowRankMinors;
use rbd_resolve::Strategy;
use rbd_sim::{ResolvedAcceleration, Scenario, SecondaryObjectives};
use serde_json::json;

use crate::batch::{controller_forces, controller_state};
use crate::errors::{ControlError, ScenarioError};
use crate::model::Model;
use crate::scenario::{self, SharedTrajectory};

/// A 1-D numpy array.
type Vector<'py> = Bound<'py, PyArray1<f64>>;

/// Resolved-acceleration control of one task of a frame with one redundancy-resolution
/// strategy: `torque(t, q, v)` returns τ = M θ̈ + N for the trajectory's desired motion.
#[pyclass(module = "rbd", name = "Controller")]
pub struct Controller {
    model: Py<Model>,
    data: rbd_core::Data,
    control: ResolvedAcceleration,
    trajectory: SharedTrajectory,
    minors: FullRowRankMinors,
    scenario: Scenario,
    q0: Vec<f64>,
    v0: Vec<f64>,
}

impl Controller {
    /// The controller `scenario` describes, on `model` (the scenario's robot), with `strategy`.
    fn build(
        model: Py<Model>,
        py: Python<'_>,
        scenario: Scenario,
        strategy: Strategy,
    ) -> PyResult<Self> {
        model.bind(py).get().full_only("Controller")?;
        if scenario.mimic {
            return Err(PyValueError::new_err(
                "`mimic`: Controller.from_scenario drives every joint of the model; run a scenario \
                 with \"mimic\": true through rbd.simulate or rbd.Simulation",
            ));
        }
        let engine = &model.bind(py).get().inner;
        let n = engine.nv();
        let q0 = scenario.q0.clone().unwrap_or_else(|| engine.neutral());
        let v0 = scenario.v0.clone().unwrap_or_else(|| vec![0.0; n]);
        engine
            .check_configuration("q0", &q0)
            .map_err(|e| PyValueError::new_err(format!("`q0`: {e}")))?;
        engine
            .check_vector("v0", &v0)
            .map_err(|e| PyValueError::new_err(format!("`v0`: {e}")))?;
        let setup = |e: rbd_jacobian::JacobianError| {
            PyValueError::new_err(format!("`tip_frame`/`task`: {e}"))
        };
        let task = scenario.build_task(engine).map_err(setup)?;
        task.check_pose_error().map_err(setup)?;
        // the trajectory starts where the tip is at q₀; orientation rows hold its start
        // orientation or follow the scenario's orientation path from it
        let mut data = rbd_core::Data::new(engine);
        rbd_core::forward_kinematics(engine, &mut data, &q0);
        let start_pose = rbd_core::frame_placement(engine, &data, task.frame());
        let trajectory = scenario::trajectory(&scenario, &start_pose)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let m = task.dim();
        let kp = (0..m).map(|k| scenario.kp.row(k)).collect();
        let kv = (0..m).map(|k| scenario.kv.row(k)).collect();
        let mut control = ResolvedAcceleration::new(engine, task, strategy, kp, kv, start_pose);
        // a torque QP: the limits and the control period, as `rbd-sim` runs it (without the
        // scenario's secondary objectives: the QP keeps the limits by constraints)
        if strategy.is_torque_qp() {
            let max_deceleration = scenario
                .max_deceleration
                .as_ref()
                .map(|d| d.values(n, "max_deceleration"))
                .transpose()
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let limits = rbd_sim::qp_limits::torque_qp_limits(
                engine,
                &q0,
                &v0,
                max_deceleration.as_deref(),
                strategy,
            )
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
            control = control.with_torque_qp(limits, scenario.control_period(), &q0);
        }
        // the scenario's secondary objectives, as `rbd-sim` runs them
        if let Some(spec) = scenario
            .secondary
            .as_ref()
            .filter(|_| !strategy.is_torque_qp())
        {
            let objectives = SecondaryObjectives::new(engine, control.task(), spec, &q0)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            control.set_secondary(Some(objectives));
        }
        Ok(Controller {
            minors: scenario::minors(m, n),
            model,
            data,
            control,
            trajectory,
            scenario,
            q0,
            v0,
        })
    }
}

/// A strategy from its name (`"stability-switching"`, `"norm-switching:alpha=20"`) or a dict
/// (`{"name": "damped-torque", "beta": 0.5}`).
fn strategy_of(value: &Bound<'_, PyAny>) -> PyResult<Strategy> {
    rbd_sim::scenario::parse_method(&scenario::to_json(value)?)
        .map_err(|e| PyValueError::new_err(format!("strategy: {e}")))
}

#[pymethods]
impl Controller {
    /// A controller for `task` of `frame` on `model` with `strategy`.
    ///
    /// `task`: `"planar"` (x, y), `"position"`, `"pose"` or a list of rows from
    /// `x y z rx ry rz` (world axes at the frame origin). `kp` (1/s²), `kv` (1/s): one number
    /// or one per task row. `trajectory`: a dict as in scenario files, e.g.
    /// `{"type": "bang-bang-line", "acceleration": [2, -1], "duration": 2.8}` or
    /// `{"type": "quintic-line", "end": [...], "duration": T}`, over the task's position rows,
    /// starting where the frame is at `q0` (default zeros); orientation rows hold the start
    /// orientation, or follow `orientation`, a dict as the scenario key of that name (e.g.
    /// `{"goal_rpy_deg": [0, 180, 0], "duration": 1.0}`: SLERP from the start orientation with
    /// its ω and α fed forward).
    #[new]
    #[pyo3(signature = (model, frame, task, strategy, kp, kv, trajectory, q0=None, orientation=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        model: Py<Model>,
        frame: &str,
        task: &Bound<'_, PyAny>,
        strategy: &Bound<'_, PyAny>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        trajectory: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        orientation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut spec = json!({
            "urdf": model.bind(py).get().name(),
            "tip_frame": frame,
            "task": scenario::to_json(task)?,
            "trajectory": scenario::to_json(trajectory)?,
            "gains": {"kp": scenario::to_json(kp)?, "kv": scenario::to_json(kv)?},
            "methods": [scenario::to_json(strategy)?],
        });
        if let Some(q0) = q0 {
            spec["q0"] = scenario::to_json(q0)?;
        }
        if let Some(orientation) = orientation {
            spec["orientation"] = scenario::to_json(orientation)?;
        }
        let scenario =
            Scenario::from_json(&spec.to_string(), std::path::Path::new("."), "controller")
                .map_err(|e| PyValueError::new_err(format!("Controller: {e}")))?;
        let strategy = scenario.methods[0];
        Controller::build(model, py, scenario, strategy)
    }

    /// The controller of a scenario file (its robot, task, gains, trajectory and start
    /// state) with `method` (default: the scenario's first method).
    #[staticmethod]
    #[pyo3(signature = (path, method=None))]
    fn from_scenario(
        py: Python<'_>,
        path: &Bound<'_, PyAny>,
        method: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (scenario, file) = scenario::load(path, None)?;
        let strategy = match method {
            Some(m) => strategy_of(m)?,
            None => scenario.methods[0],
        };
        let model = Model::load(&scenario.urdf, rbd_core::JointOrder::File)?;
        let model = match scenario.gravity {
            Some(g) => model.with_gravity_of(g)?,
            None => model,
        };
        let model = match &scenario.armature {
            Some(armature) => {
                let values = armature
                    .values(model.nv(), "armature")
                    .map_err(|e| ScenarioError::new_err(format!("{file}: {e}")))?;
                model
                    .with_armature_of(&values)
                    .map_err(|e| ScenarioError::new_err(format!("{file}: `armature`: {e}")))?
            }
            None => model,
        };
        model
            .inner
            .check_forward_dynamics()
            .map_err(|e| ScenarioError::new_err(format!("{file}: cannot simulate: {e}")))?;
        Controller::build(Py::new(py, model)?, py, scenario, strategy)
    }

    /// Joint torques τ (nv,), N·m or N, at time `t` (s) and state q (nq,), v (nv,).
    /// `fext` (optional, (nj, 6)): the external forces known to act at this state, one row
    /// `[fx, fy, fz, nx, ny, nz]` per joint in its joint frame (as `rbd.rnea`'s), which the
    /// torque compensates (`N − Σ Jᵀ f`); a call without it knows of none.
    /// Raises `rbd.ControlError` when the task or the strategy fails at that state.
    #[pyo3(signature = (t, q, v, *, fext=None))]
    fn torque<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        fext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model = self.model.bind(py).get();
        let inputs = controller_state(&model.inner, t, q, v)?;
        let x = inputs.slices();
        let forces = controller_forces(&model.inner, fext)?;
        self.control.set_external_forces(forces.as_deref());
        let tau = self
            .control
            .torque(
                &model.inner,
                &mut self.data,
                self.trajectory.as_ref(),
                t,
                x[0],
                x[1],
            )
            .map_err(|e| ControlError::new_err(e.to_string()))?;
        Ok(PyArray1::from_slice(py, tau))
    }

    /// What the last `torque` call found, or None before the first: `stability_index`
    /// (θ̇_h·θ̈_h, rad²/s³), `homogeneous_applied` (bool), `acceleration_norm` (‖θ̈‖, rad/s²),
    /// `rank` (of J), `inner_rank` (of the strategy's second inverse, or None), `minors` (the
    /// full-row-rank minors δᵢ of the task Jacobian, named by `minor_names`),
    /// `manipulability` (√det(J Jᵀ)), `error` (task error x_d − x, m or rad) and
    /// `acceleration` (θ̈, nv).
    fn diagnostics<'py>(&mut self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(d) = self.control.diagnostics() else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        out.set_item("stability_index", d.stability_index)?;
        out.set_item("homogeneous_applied", d.homogeneous_applied)?;
        out.set_item("acceleration_norm", d.acceleration_norm)?;
        out.set_item("rank", d.rank)?;
        out.set_item("inner_rank", d.inner_rank)?;
        let minors = self
            .minors
            .compute(self.control.jacobian())
            .map(<[f64]>::to_vec)
            .map_err(|e| ControlError::new_err(e.to_string()))?;
        out.set_item("minors", PyArray1::from_vec(py, minors))?;
        out.set_item("manipulability", self.minors.manipulability())?;
        out.set_item("error", PyArray1::from_slice(py, self.control.error()))?;
        out.set_item(
            "acceleration",
            PyArray1::from_slice(py, self.control.acceleration()),
        )?;
        Ok(Some(out))
    }

    /// The robot model.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<Model> {
        self.model.clone_ref(py)
    }

    /// The strategy's name with its parameters (as `rbd-sim` labels it).
    #[getter]
    fn method(&self) -> String {
        self.control.strategy.to_string()
    }

    /// Names of the minors in `diagnostics()["minors"]`: `1-2`, `2-3`, … (joint columns).
    #[getter]
    fn minor_names(&self) -> Vec<String> {
        scenario::minor_names(&self.minors)
    }

    /// Start joint positions (nq,) of the scenario (zeros unless given).
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.q0)
    }

    /// Start joint velocities (nv,) of the scenario (rest unless given).
    #[getter]
    fn v0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.v0)
    }

    /// The scenario's control and integration step, s.
    #[getter]
    fn step(&self) -> f64 {
        self.scenario.step
    }

    /// The scenario's simulated time, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.duration
    }

    /// Desired task position, velocity and acceleration of the position rows at `t` (s).
    fn desired<'py>(&self, py: Python<'py>, t: f64) -> (Vector<'py>, Vector<'py>, Vector<'py>) {
        let dim = self.trajectory.dim();
        let (mut x, mut xd, mut xdd) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
        self.trajectory.sample(t, &mut x, &mut xd, &mut xdd);
        (
            PyArray1::from_vec(py, x),
            PyArray1::from_vec(py, xd),
            PyArray1::from_vec(py, xdd),
        )
    }

    fn __repr__(&self) -> String {
        let rows: Vec<&str> = self
            .control
            .task()
            .rows()
            .iter()
            .map(|r| scenario::row_name(*r))
            .collect();
        format!(
            "rbd.Controller(frame='{}', task={:?}, method='{}')",
            self.control.task().frame_name(),
            rows,
            self.control.strategy
        )
    }
}
