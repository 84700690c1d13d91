//! `rbd.JointController`: joint-space goals tracked by computed torque (`rbd_sim`'s
//! `joint_path` and `JointComputedTorque`) for use in any simulator's step loop.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::batch::{controller_forces, controller_state};
use crate::model::Model;

/// A 1-D numpy array.
type Vector<'py> = Bound<'py, PyArray1<f64>>;

/// Computed torque along a joint path from `q0` through `goals` (minimum-jerk segments, at rest
/// at each goal): `torque(t, q, v)` returns τ = M θ̈ + N for
/// θ̈ = q̈_d + K_v (q̇_d − q̇) + K_p (q_d − q).
#[pyclass(module = "rbd", name = "JointController")]
pub struct JointController {
    model: Py<Model>,
    data: rbd_core::Data,
    control: rbd_sim::JointComputedTorque,
    path: rbd_sim::Waypoints,
}

/// One gain for every joint, or one per joint.
fn gains(value: &Bound<'_, PyAny>, n: usize, key: &str) -> PyResult<Vec<f64>> {
    if let Ok(g) = value.extract::<f64>() {
        return Ok(vec![g; n]);
    }
    value.extract::<Vec<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "{key}: expected a number or one number per joint ({n})"
        ))
    })
}

#[pymethods]
impl JointController {
    /// A controller for `model` (fixed base) from `q0` (rad or m, joint order) through `goals`
    /// (a list of configurations), segment k lasting `durations[k]` s; `kp` (1/s²), `kv`
    /// (1/s): one number or one per joint. Raises ValueError naming the goal and joint when a
    /// goal has the wrong length, is outside the joint's limits, or the model has a floating
    /// base.
    #[new]
    #[pyo3(signature = (model, q0, goals, durations, kp, kv))]
    fn new(
        py: Python<'_>,
        model: Py<Model>,
        q0: Vec<f64>,
        goals: Vec<Vec<f64>>,
        durations: Vec<f64>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        model.bind(py).get().full_only("JointController")?;
        let engine = &model.bind(py).get().inner;
        let n = engine.nv();
        let error = |e: rbd_sim::JointGoalError| PyValueError::new_err(e.to_string());
        let path = rbd_sim::joint_path(engine, &q0, &goals, &durations, "goals").map_err(error)?;
        let control =
            rbd_sim::JointComputedTorque::new(engine, gains(kp, n, "kp")?, gains(kv, n, "kv")?)
                .map_err(error)?;
        Ok(Self {
            data: rbd_core::Data::new(engine),
            model,
            control,
            path,
        })
    }

    /// τ (nv,), N·m, at time t (s) and state (q, v). `fext` (optional, (nj, 6)): the
    /// external forces known to act at this state (joint frames, as `rbd.rnea`'s), which the
    /// torque compensates; a call without it knows of none.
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
            .torque(&model.inner, &mut self.data, &self.path, t, x[0], x[1]);
        Ok(PyArray1::from_slice(py, tau))
    }

    /// Desired joint position, velocity and acceleration at `t` (s).
    fn desired<'py>(&self, py: Python<'py>, t: f64) -> (Vector<'py>, Vector<'py>, Vector<'py>) {
        use rbd_sim::Trajectory;
        let n = self.path.dim();
        let (mut q, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.path.sample(t, &mut q, &mut v, &mut a);
        (
            PyArray1::from_vec(py, q),
            PyArray1::from_vec(py, v),
            PyArray1::from_vec(py, a),
        )
    }

    /// `q_d − q` of the last `torque` call (nv,), rad or m.
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> Vector<'py> {
        PyArray1::from_slice(py, self.control.error())
    }

    /// Duration of the path, s.
    #[getter]
    fn duration(&self) -> f64 {
        use rbd_sim::Trajectory;
        self.path.duration()
    }

    fn __repr__(&self) -> String {
        use rbd_sim::Trajectory;
        format!(
            "JointController({} joints, {} s)",
            self.path.dim(),
            self.path.duration()
        )
    }
}
