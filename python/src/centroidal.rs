//! The centre of mass, centroidal momentum and the joint-torque regressor, Pinocchio's names
//! in snake case (as [`crate::dynamics`]): one state (1-D inputs) or a batch (2-D inputs, one
//! state per row), each the `rbd_batch` function of the same name through [`batched`].

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::batch::{Arg, batched};
use crate::model::{Data, Model};

/// Registers the functions of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(center_of_mass, m)?)?;
    m.add_function(wrap_pyfunction!(center_of_mass_motion, m)?)?;
    m.add_function(wrap_pyfunction!(center_of_mass_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_momentum, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_momentum_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_momentum_matrix_dot, m)?)?;
    m.add_function(wrap_pyfunction!(joint_torque_regressor, m)?)?;
    m.add_function(wrap_pyfunction!(dynamic_parameters, m)?)?;
    Ok(())
}

fn sizes(model: &Bound<'_, Model>) -> (usize, usize) {
    let m = model.get();
    (m.nq(), m.nv())
}

/// Centre of mass of the moving bodies at q, world frame, m: (3,) or (B, 3).
/// Pinocchio: `pin.centerOfMass(model, data, q)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn center_of_mass<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, _) = sizes(model);
    model.get().full_only("center_of_mass")?;
    let [c] = batched(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[3], out)],
        |m, d, [q], [o]| rbd_batch::center_of_mass(m, d, q, o),
    )?;
    Ok(c)
}

/// `(com, com_velocity, com_acceleration)` at (q, v, a), world frame: m, m/s, m/s² (gravity
/// not included), each (3,) or (B, 3). Pinocchio: `pin.centerOfMass(model, data, q, v, a)`,
/// then `data.com[0]`, `data.vcom[0]`, `data.acom[0]`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, *, threads=None))]
fn center_of_mass_motion<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (nq, nv) = sizes(model);
    model.get().full_only("center_of_mass_motion")?;
    let args = [
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("a", a, nv),
    ];
    let returns = [(&[3][..], None), (&[3][..], None), (&[3][..], None)];
    let [c, vc, ac] = batched(
        model,
        data,
        threads,
        args,
        returns,
        |m, d, [q, v, a], [c, vc, ac]| rbd_batch::center_of_mass_motion(m, d, q, v, a, c, vc, ac),
    )?;
    Ok((c, vc, ac))
}

/// CoM Jacobian J_c at q, 3 × nv, world axes (ċ = J_c v): (3, nv) or (B, 3, nv).
/// Pinocchio: `pin.jacobianCenterOfMass(model, data, q)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn center_of_mass_jacobian<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    model.get().full_only("center_of_mass_jacobian")?;
    let [j] = batched(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[3, nv], out)],
        |m, d, [q], [o]| rbd_batch::center_of_mass_jacobian(m, d, q, o),
    )?;
    Ok(j)
}

/// Centroidal momentum h_g = `[linear (kg·m/s); angular about the CoM (kg·m²/s)]`, world
/// axes: (6,) or (B, 6). Pinocchio: `pin.computeCentroidalMomentum(model, data, q, v).vector`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, threads=None, out=None))]
fn centroidal_momentum<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    model.get().full_only("centroidal_momentum")?;
    let [h] = batched(
        model,
        data,
        threads,
        [Arg::new("q", q, nq), Arg::new("v", v, nv)],
        [(&[6], out)],
        |m, d, [q, v], [o]| rbd_batch::centroidal_momentum(m, d, q, v, o),
    )?;
    Ok(h)
}

/// Centroidal momentum matrix A_g at q (h_g = A_g v), 6 × nv, linear rows first, moment about
/// the CoM, world axes: (6, nv) or (B, 6, nv). Pinocchio: `pin.ccrba(model, data, q, v)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn centroidal_momentum_matrix<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    model.get().full_only("centroidal_momentum_matrix")?;
    let [ag] = batched(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[6, nv], out)],
        |m, d, [q], [o]| rbd_batch::centroidal_momentum_matrix(m, d, q, o),
    )?;
    Ok(ag)
}

/// Time derivative Ȧ_g of the centroidal momentum matrix at (q, v), with
/// ḣ_g = A_g a + Ȧ_g v: (6, nv) or (B, 6, nv). Pinocchio: `pin.dccrba(model, data, q, v)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, threads=None, out=None))]
fn centroidal_momentum_matrix_dot<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    model.get().full_only("centroidal_momentum_matrix_dot")?;
    let [dag] = batched(
        model,
        data,
        threads,
        [Arg::new("q", q, nq), Arg::new("v", v, nv)],
        [(&[6, nv], out)],
        |m, d, [q, v], [o]| rbd_batch::centroidal_momentum_matrix_dot(m, d, q, v, o),
    )?;
    Ok(dag)
}

/// Joint-torque regressor Y(q, v, a), nv × 10·(moving bodies): `Y @ dynamic_parameters(model)`
/// is `rnea(q, v, a) − armature · a`. Ten columns per body in `model.joint_names` order
/// (`[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, inertia about the body origin) in
/// rbd's body frames: the URDF joint frame turned so that the joint axis is z (Pinocchio's
/// joint frame where the URDF axis is z). (nv, 10 n) or (B, nv, 10 n).
/// Pinocchio: `pin.computeJointTorqueRegressor(model, data, q, v, a)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, *, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn joint_torque_regressor<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    model.get().full_only("joint_torque_regressor")?;
    let columns = rbd_core::regressor::PARAMETERS_PER_BODY * (model.get().inner.nbodies() - 1);
    let args = [
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("a", a, nv),
    ];
    let [y] = batched(
        model,
        data,
        threads,
        args,
        [(&[nv, columns], out)],
        |m, d, [q, v, a], [o]| rbd_batch::joint_torque_regressor(m, d, q, v, a, o),
    )?;
    Ok(y)
}

/// The model's inertial parameters π, 10 per moving body in the order and frames of
/// `joint_torque_regressor` (kg, kg·m, kg·m²): (10 n,). Pinocchio: the concatenation of
/// `model.inertias[i].toDynamicParameters()` for i ≥ 1.
#[pyfunction]
fn dynamic_parameters<'py>(model: &Bound<'py, Model>) -> Bound<'py, PyArray1<f64>> {
    let inner = &model.get().inner;
    let mut out = vec![0.0; rbd_core::regressor::PARAMETERS_PER_BODY * (inner.nbodies() - 1)];
    rbd_core::dynamic_parameters(inner, &mut out);
    PyArray1::from_vec(model.py(), out)
}
