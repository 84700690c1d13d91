//! The dynamics and kinematics functions, Pinocchio's names in snake case. Each takes one state
//! (1-D inputs) or a batch (2-D inputs, one state per row) and returns numpy arrays; see
//! [`crate::batch`] for the rules on inputs, `threads=` and `out=`.

use faer::{MatMut, MatRef};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use rbd_jacobian::ReferenceFrame;

use crate::batch::{Arg, Inputs, Kernel, Output, evaluate};
use crate::errors::DynamicsError;
use crate::model::{Data, Model};

/// Registers the functions of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(gravity_torque, m)?)?;
    m.add_function(wrap_pyfunction!(crba, m)?)?;
    m.add_function(wrap_pyfunction!(aba, m)?)?;
    m.add_function(wrap_pyfunction!(coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jdot_qdot, m)?)?;
    Ok(())
}

/// How a failed state is raised.
#[derive(Clone, Copy)]
enum Raise {
    Value,
    Dynamics,
}

impl Raise {
    fn err(self, message: String) -> PyErr {
        match self {
            Raise::Value => PyValueError::new_err(message),
            Raise::Dynamics => DynamicsError::new_err(message),
        }
    }
}

/// What a call returns per state: an array of `dims` (empty: a float).
struct Call<'a, 'py> {
    model: &'a Bound<'py, Model>,
    data: &'a Bound<'py, Data>,
    args: &'a [Arg<'a, 'py>],
    dims: &'a [usize],
    out: Option<&'a Bound<'py, PyAny>>,
    threads: Option<usize>,
    raise: Raise,
}

impl<'py> Call<'_, 'py> {
    /// Checks, evaluates `kernel` and returns the result (or `out`).
    fn run(self, kernel: &Kernel<'_>) -> PyResult<Bound<'py, PyAny>> {
        let py = self.model.py();
        let model = self.model.get();
        let mut data = self.data.try_borrow_mut().map_err(|_| {
            PyValueError::new_err("data: in use by another call (give each thread its own Data)")
        })?;
        data.check(model)?;
        let inputs = Inputs::read(self.args)?;
        let widths: Vec<usize> = self.args.iter().map(|a| a.width).collect();
        let per_state: usize = self.dims.iter().product();
        let raise = self.raise;
        let fail = |r: PyResult<Result<(), crate::batch::Failure>>| -> PyResult<()> {
            r?.map_err(|f| raise.err(f.text()))
        };
        if inputs.batch.is_none() && self.dims.is_empty() && self.out.is_none() {
            let mut value = [0.0];
            fail(evaluate(
                py, model, &mut data, &inputs, &widths, &mut value, 1, None, kernel,
            ))?;
            return Ok(PyFloat::new(py, value[0]).into_any());
        }
        let mut dims = Vec::with_capacity(self.dims.len() + 1);
        dims.extend(inputs.batch);
        dims.extend_from_slice(self.dims);
        let mut output = Output::new(py, self.out, &dims, Some(&inputs))?;
        fail(evaluate(
            py,
            model,
            &mut data,
            &inputs,
            &widths,
            output.values()?,
            per_state,
            self.threads,
            kernel,
        ))?;
        Ok(output.into_array().into_any())
    }
}

/// Writes an nrows × ncols matrix into `out` row-major.
fn copy_row_major(m: MatRef<'_, f64>, out: &mut [f64]) {
    let cols = m.ncols();
    for (r, row) in out.chunks_exact_mut(cols).enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = m[(r, c)];
        }
    }
}

/// `"world"`, `"local"` or `"local_world_aligned"`.
fn reference_frame(name: &str) -> PyResult<ReferenceFrame> {
    match name {
        "world" => Ok(ReferenceFrame::World),
        "local" => Ok(ReferenceFrame::Local),
        "local_world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
        other => Err(PyValueError::new_err(format!(
            "reference: expected 'local_world_aligned', 'world' or 'local', found '{other}'"
        ))),
    }
}

fn sizes(model: &Bound<'_, Model>) -> (usize, usize) {
    let m = model.get();
    (m.nq(), m.nv())
}

/// Inverse dynamics (recursive Newton–Euler): joint torques τ = M(q) a + C(q, v) v + g(q),
/// N·m or N.
///
/// q (nq,), v and a (nv,) in rad, rad/s, rad/s² (m, m/s, m/s² for prismatic joints), joint
/// order `model.joint_names`; returns (nv,). Batches: (B, nq), (B, nv), (B, nv) → (B, nv).
/// Pinocchio: `pin.rnea(model, data, q, v, a)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, *, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn rnea<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("a", a, nv),
    ];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        o.copy_from_slice(rbd_core::rnea(m, &mut w.data, x[0], x[1], x[2]));
        Ok(())
    })
}

/// Nonlinear effects N = C(q, v) v + g(q) (RNEA at a = 0), N·m or N; (nv,) or (B, nv).
/// Pinocchio: `pin.nonLinearEffects(model, data, q, v)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, threads=None, out=None))]
fn nonlinear_effects<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq), Arg::new("v", v, nv)];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        o.copy_from_slice(rbd_core::nonlinear_effects(m, &mut w.data, x[0], x[1]));
        Ok(())
    })
}

/// Gravity torques g(q) (RNEA at v = a = 0) in the model's gravity, N·m or N; (nv,) or
/// (B, nv). Pinocchio: `pin.computeGeneralizedGravity(model, data, q)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn gravity_torque<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq)];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        o.copy_from_slice(rbd_core::gravity_torque(m, &mut w.data, x[0]));
        Ok(())
    })
}

/// Joint-space inertia matrix M(q) (composite rigid-body algorithm), kg·m² (kg for prismatic
/// rows): (nv, nv) or (B, nv, nv), full and symmetric (Pinocchio's `pin.crba` fills only the
/// upper triangle).
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn crba<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq)];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv, nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        // M is exactly symmetric (CRBA writes each entry and its mirror), so its columns are
        // its rows: copy them whole
        let mass = rbd_core::crba(m, &mut w.data, x[0]);
        for (c, row) in o.chunks_exact_mut(m.nv()).enumerate() {
            row.copy_from_slice(mass.col_as_slice(c));
        }
        Ok(())
    })
}

/// Forward dynamics (articulated-body algorithm): joint accelerations a = M⁻¹(τ − N), rad/s²
/// or m/s²; (nv,) or (B, nv). Raises `rbd.DynamicsError` naming the joint when the bodies it
/// moves have no inertia along its motion. Pinocchio: `pin.aba(model, data, q, v, tau)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, *, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn aba<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("tau", tau, nv),
    ];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv],
        out,
        threads,
        raise: Raise::Dynamics,
    }
    .run(&|m, w, x, o| {
        let ddq = rbd_core::aba(m, &mut w.data, x[0], x[1], x[2]).map_err(|e| e.to_string())?;
        o.copy_from_slice(ddq);
        Ok(())
    })
}

/// Coriolis and centrifugal matrix C(q, v) with C v + g = N and Ṁ − 2C skew-symmetric,
/// (nv, nv) or (B, nv, nv). Pinocchio: `pin.computeCoriolisMatrix(model, data, q, v)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, threads=None, out=None))]
fn coriolis_matrix<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq), Arg::new("v", v, nv)];
    Call {
        model,
        data,
        args: &args,
        dims: &[nv, nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        copy_row_major(
            rbd_core::coriolis_matrix(m, &mut w.data, x[0], x[1]).as_ref(),
            o,
        );
        Ok(())
    })
}

/// Kinetic energy ½ vᵀ M(q) v, J: a float, or (B,) for a batch.
/// Pinocchio: `pin.computeKineticEnergy(model, data, q, v)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, threads=None, out=None))]
fn kinetic_energy<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq), Arg::new("v", v, nv)];
    Call {
        model,
        data,
        args: &args,
        dims: &[],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        o[0] = rbd_core::kinetic_energy(m, &mut w.data, x[0], x[1]);
        Ok(())
    })
}

/// Potential energy −Σ mᵢ g·cᵢ in the model's gravity, J, world origin as reference: a
/// float, or (B,). Pinocchio: `pin.computePotentialEnergy(model, data, q)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn potential_energy<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, _) = sizes(model);
    let args = [Arg::new("q", q, nq)];
    Call {
        model,
        data,
        args: &args,
        dims: &[],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        o[0] = rbd_core::potential_energy(m, &mut w.data, x[0]);
        Ok(())
    })
}

/// World placement of a frame (name or index into `model.frame_names`) at q:
/// `(translation, rotation)`, the frame origin in world coordinates (3,), m, and the rotation
/// matrix from frame to world axes (3, 3); for a batch (B, 3) and (B, 3, 3).
/// Pinocchio: `pin.updateFramePlacement` then `data.oMf[frame]` (`.translation`, `.rotation`).
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, *, threads=None))]
fn frame_placement<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let py = model.py();
    let (nq, _) = sizes(model);
    let frame = model.get().frame_index(frame)?;
    let args = [Arg::new("q", q, nq)];
    let both = Call {
        model,
        data,
        args: &args,
        dims: &[12],
        out: None,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        rbd_core::forward_kinematics(m, &mut w.data, x[0]);
        let pose = rbd_core::frame_placement(m, &w.data, frame);
        o[..3].copy_from_slice(pose.translation.as_slice());
        for r in 0..3 {
            for c in 0..3 {
                o[3 + 3 * r + c] = pose.rotation[(r, c)];
            }
        }
        Ok(())
    })?;
    // split the 12 values per state into the translation and the row-major rotation
    let both = both.cast_into::<PyArrayDyn<f64>>()?;
    let values = both.readonly();
    let values = values.as_slice()?;
    let states = values.len() / 12;
    let batch = both.ndim() == 2;
    let (t_dims, r_dims) = if batch {
        (vec![states, 3], vec![states, 3, 3])
    } else {
        (vec![3], vec![3, 3])
    };
    let (mut translation, mut rotation) = (
        Output::new(py, None, &t_dims, None)?,
        Output::new(py, None, &r_dims, None)?,
    );
    let (t_out, r_out) = (translation.values()?, rotation.values()?);
    for (s, v) in values.chunks_exact(12).enumerate() {
        t_out[3 * s..3 * s + 3].copy_from_slice(&v[..3]);
        r_out[9 * s..9 * s + 9].copy_from_slice(&v[3..]);
    }
    Ok((
        translation.into_array().into_any(),
        rotation.into_array().into_any(),
    ))
}

/// Jacobian of a frame (name or index) at q, 6 × nv with rows `[linear (m/s); angular (rad/s)]`
/// per unit joint speed, in `reference`: `"local_world_aligned"` (frame origin, world axes;
/// default), `"world"` (spatial, at the world origin) or `"local"` (frame axes). (6, nv) or
/// (B, 6, nv). Pinocchio: `pin.computeFrameJacobian(model, data, q, frame, reference)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, reference="local_world_aligned", *, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn frame_jacobian<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    reference: &str,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let frame = model.get().frame_index(frame)?;
    let reference = reference_frame(reference)?;
    let args = [Arg::new("q", q, nq)];
    Call {
        model,
        data,
        args: &args,
        dims: &[6, nv],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        rbd_core::forward_kinematics(m, &mut w.data, x[0]);
        let j = MatMut::from_row_major_slice_mut(o, 6, m.nv());
        rbd_jacobian::frame_jacobian(m, &w.data, frame, reference, j).map_err(|e| e.to_string())
    })
}

/// J̇(q, v) v of a frame in `reference` (as `frame_jacobian`), `[linear (m/s²); angular
/// (rad/s²)]`: the frame's acceleration at zero joint acceleration. In
/// `"local_world_aligned"` (default) it is the classical acceleration of the frame origin and
/// the angular acceleration, world axes. (6,) or (B, 6). Gravity is not included.
/// Pinocchio: `pin.getFrameJacobianTimeVariation(...) @ v` (and, in local-world-aligned,
/// `pin.getFrameClassicalAcceleration` after `forwardKinematics(q, v, 0)`).
#[pyfunction]
#[pyo3(signature = (model, data, q, v, frame, reference="local_world_aligned", *, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn frame_jdot_qdot<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    reference: &str,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let frame = model.get().frame_index(frame)?;
    let reference = reference_frame(reference)?;
    let args = [Arg::new("q", q, nq), Arg::new("v", v, nv)];
    Call {
        model,
        data,
        args: &args,
        dims: &[6],
        out,
        threads,
        raise: Raise::Value,
    }
    .run(&|m, w, x, o| {
        rbd_core::forward_kinematics_velocity(m, &mut w.data, x[0], x[1]);
        if reference == ReferenceFrame::LocalWorldAligned {
            let a = rbd_jacobian::frame_bias_acceleration(m, &w.data, frame)
                .map_err(|e| e.to_string())?;
            o.copy_from_slice(&a.to_array());
            return Ok(());
        }
        // J̇ in the asked frame, times v
        rbd_jacobian::frame_jacobian_time_derivative(
            m,
            &w.data,
            frame,
            reference,
            w.scratch.as_mut(),
        )
        .map_err(|e| e.to_string())?;
        for (r, o) in o.iter_mut().enumerate() {
            *o = (0..m.nv()).map(|c| w.scratch[(r, c)] * x[1][c]).sum();
        }
        Ok(())
    })
}
