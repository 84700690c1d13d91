//! The dynamics and kinematics functions, Pinocchio's names in snake case. Each takes one state
//! (1-D inputs) or a batch (2-D inputs, one state per row) and returns numpy arrays; see
//! [`crate::batch`] for the rules on inputs, `threads=` and `out=`. Each is the `rbd_batch`
//! function of the same name through [`batched`]; the joint-space ones (RNEA, N, g, M, ABA,
//! M⁻¹) take [`one_state`]'s fast path first, the `rbd-core` function itself, when the call
//! is one plain state (same bits).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rbd_batch::ReferenceFrame;

use crate::batch::{Arg, batched, full_or_reduced};
use crate::model::{Data, Model};
use crate::one_state::{Values, one_state};

/// Registers the functions of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(gravity_torque, m)?)?;
    m.add_function(wrap_pyfunction!(crba, m)?)?;
    m.add_function(wrap_pyfunction!(aba, m)?)?;
    m.add_function(wrap_pyfunction!(minverse, m)?)?;
    m.add_function(wrap_pyfunction!(coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jdot_qdot, m)?)?;
    Ok(())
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

/// The error of a function (or argument) that has no reduced form on a `mimic=True` model.
fn no_reduced_form(function: &str) -> PyErr {
    PyValueError::new_err(format!(
        "{function}: not available on a model loaded with mimic=True (no reduced form yet); load it without mimic"
    ))
}

fn sizes(model: &Bound<'_, Model>) -> (usize, usize) {
    let m = model.get();
    (m.nq(), m.nv())
}

/// Inverse dynamics (recursive Newton–Euler): joint torques τ = M(q) a + C(q, v) v + g(q)
/// − Σ_j J_jᵀ fext_j, N·m or N.
///
/// q (nq,), v and a (nv,) in rad, rad/s, rad/s² (m, m/s, m/s² for prismatic joints), joint
/// order `model.joint_names`; returns (nv,). Batches: (B, nq), (B, nv), (B, nv) → (B, nv).
/// `fext` (optional): external forces, (nj, 6) or (B, nj, 6), one row `[fx, fy, fz, nx, ny,
/// nz]` (N, N·m) per joint of `model.joint_names` (no universe row) on the body it moves, in
/// its joint frame with the moment about the joint origin (Pinocchio's convention).
/// Pinocchio: `pin.rnea(model, data, q, v, a)`, `pin.rnea(model, data, q, v, a, fext)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, *, fext=None, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn rnea<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let (q, v, a) = (
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("a", a, nv),
    );
    if fext.is_none()
        && let Some(tau) = one_state(
            model,
            data,
            threads,
            [&q, &v, &a],
            &[nv],
            out,
            |m, d, [q, v, a]| Ok(Values::Vector(rbd_core::rnea(m, d, q, v, a))),
        )
    {
        return tau;
    }
    let [tau] = match fext {
        None => full_or_reduced(
            model,
            data,
            threads,
            [q, v, a],
            [(&[nv], out)],
            |m, d, [q, v, a], [o]| rbd_batch::rnea(m, d, q, v, a, o),
            |m, r, d, [q, v, a], [o]| rbd_batch::mimic::rnea(m, r, d, q, v, a, o),
        )?,
        Some(fext) => batched(
            model,
            data,
            threads,
            [q, v, a, forces(model, fext, "rnea(fext=)")?],
            [(&[nv], out)],
            |m, d, [q, v, a, f], [o]| rbd_batch::rnea_with_forces(m, d, q, v, a, f, o),
        )?,
    };
    Ok(tau)
}

/// The `fext=` argument of `function`: (nj, 6) for one state, (B, nj, 6) for a batch; an
/// error on a `mimic=True` model (no reduced form).
fn forces<'a, 'py>(
    model: &Bound<'py, Model>,
    fext: &'a Bound<'py, PyAny>,
    function: &str,
) -> PyResult<Arg<'a, 'py>> {
    if model.get().mimic.is_some() {
        return Err(no_reduced_form(function));
    }
    Ok(Arg::matrix(
        "fext",
        fext,
        model.get().inner.joints().len(),
        6,
    ))
}

/// Nonlinear effects N = C(q, v) v + g(q) (RNEA at a = 0), N·m or N; (nv,) or (B, nv); with
/// `fext` (as in `rnea`) N − Σ_j J_jᵀ fext_j. Pinocchio: `pin.nonLinearEffects(model, data, q,
/// v)`; with forces `pin.rnea(model, data, q, v, 0, fext)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, *, fext=None, threads=None, out=None))]
fn nonlinear_effects<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let (q, v) = (Arg::new("q", q, nq), Arg::new("v", v, nv));
    if fext.is_none()
        && let Some(n) = one_state(
            model,
            data,
            threads,
            [&q, &v],
            &[nv],
            out,
            |m, d, [q, v]| Ok(Values::Vector(rbd_core::nonlinear_effects(m, d, q, v))),
        )
    {
        return n;
    }
    let [n] = match fext {
        None => full_or_reduced(
            model,
            data,
            threads,
            [q, v],
            [(&[nv], out)],
            |m, d, [q, v], [o]| rbd_batch::nonlinear_effects(m, d, q, v, o),
            |m, r, d, [q, v], [o]| rbd_batch::mimic::nonlinear_effects(m, r, d, q, v, o),
        )?,
        Some(fext) => batched(
            model,
            data,
            threads,
            [q, v, forces(model, fext, "nonlinear_effects(fext=)")?],
            [(&[nv], out)],
            |m, d, [q, v, f], [o]| rbd_batch::nonlinear_effects_with_forces(m, d, q, v, f, o),
        )?,
    };
    Ok(n)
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
    let q = Arg::new("q", q, nq);
    if let Some(g) = one_state(model, data, threads, [&q], &[nv], out, |m, d, [q]| {
        Ok(Values::Vector(rbd_core::gravity_torque(m, d, q)))
    }) {
        return g;
    }
    let [g] = full_or_reduced(
        model,
        data,
        threads,
        [q],
        [(&[nv], out)],
        |m, d, [q], [o]| rbd_batch::gravity_torque(m, d, q, o),
        |m, r, d, [q], [o]| rbd_batch::mimic::gravity_torque(m, r, d, q, o),
    )?;
    Ok(g)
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
    let q = Arg::new("q", q, nq);
    if let Some(mass) = one_state(model, data, threads, [&q], &[nv, nv], out, |m, d, [q]| {
        Ok(Values::Symmetric(rbd_core::crba(m, d, q)))
    }) {
        return mass;
    }
    let [mass] = full_or_reduced(
        model,
        data,
        threads,
        [q],
        [(&[nv, nv], out)],
        |m, d, [q], [o]| rbd_batch::crba(m, d, q, o),
        |m, r, d, [q], [o]| rbd_batch::mimic::crba(m, r, d, q, o),
    )?;
    Ok(mass)
}

/// Forward dynamics (articulated-body algorithm): joint accelerations a = M⁻¹(τ − N + Σ_j
/// J_jᵀ fext_j), rad/s² or m/s²; (nv,) or (B, nv); `fext` (optional) as in `rnea`. Raises
/// `rbd.DynamicsError` naming the joint when the bodies it moves have no inertia along its
/// motion. Pinocchio: `pin.aba(model, data, q, v, tau)`, `pin.aba(model, data, q, v, tau,
/// fext)`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, *, fext=None, threads=None, out=None))]
#[allow(clippy::too_many_arguments)]
fn aba<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let (q, v, tau) = (
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("tau", tau, nv),
    );
    if fext.is_none()
        && let Some(ddq) = one_state(
            model,
            data,
            threads,
            [&q, &v, &tau],
            &[nv],
            out,
            |m, d, [q, v, tau]| Ok(Values::Vector(rbd_core::aba(m, d, q, v, tau)?)),
        )
    {
        return ddq;
    }
    let [ddq] = match fext {
        None => full_or_reduced(
            model,
            data,
            threads,
            [q, v, tau],
            [(&[nv], out)],
            |m, d, [q, v, tau], [o]| rbd_batch::aba(m, d, q, v, tau, o),
            |m, r, d, [q, v, tau], [o]| rbd_batch::mimic::forward_dynamics(m, r, d, q, v, tau, o),
        )?,
        Some(fext) => batched(
            model,
            data,
            threads,
            [q, v, tau, forces(model, fext, "aba(fext=)")?],
            [(&[nv], out)],
            |m, d, [q, v, tau, f], [o]| rbd_batch::aba_with_forces(m, d, q, v, tau, f, o),
        )?,
    };
    Ok(ddq)
}

/// Inverse joint-space inertia matrix M(q)⁻¹ by the O(n²) recursion (not by inverting
/// `crba`): (nv, nv) or (B, nv, nv), full and symmetric, armature included. Raises
/// `rbd.DynamicsError` naming the joint when M is singular. Pinocchio:
/// `pin.computeMinverse(model, data, q)` (upper triangle only).
#[pyfunction]
#[pyo3(signature = (model, data, q, *, threads=None, out=None))]
fn minverse<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (nq, nv) = sizes(model);
    let args = [Arg::new("q", q, nq)];
    // (a mimic=True model is not the plain case: the general path refuses it)
    if let Some(minv) = one_state(
        model,
        data,
        threads,
        [&args[0]],
        &[nv, nv],
        out,
        |m, d, [q]| Ok(Values::Symmetric(rbd_core::minverse(m, d, q)?)),
    ) {
        return minv;
    }
    model.get().full_only("minverse")?;
    let [minv] = batched(
        model,
        data,
        threads,
        args,
        [(&[nv, nv], out)],
        |m, d, [q], [o]| rbd_batch::minverse(m, d, q, o),
    )?;
    Ok(minv)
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
    model.get().full_only("coriolis_matrix")?;
    let [c] = batched(
        model,
        data,
        threads,
        args,
        [(&[nv, nv], out)],
        |m, d, [q, v], [o]| rbd_batch::coriolis_matrix(m, d, q, v, o),
    )?;
    Ok(c)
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
    let [e] = full_or_reduced(
        model,
        data,
        threads,
        [Arg::new("q", q, nq), Arg::new("v", v, nv)],
        [(&[], out)],
        |m, d, [q, v], [o]| rbd_batch::kinetic_energy(m, d, q, v, o),
        |m, r, d, [q, v], [o]| rbd_batch::mimic::kinetic_energy(m, r, d, q, v, o),
    )?;
    Ok(e)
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
    let [e] = full_or_reduced(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[], out)],
        |m, d, [q], [o]| rbd_batch::potential_energy(m, d, q, o),
        |m, r, d, [q], [o]| rbd_batch::mimic::potential_energy(m, r, d, q, o),
    )?;
    Ok(e)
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
    let (nq, _) = sizes(model);
    let frame = model.get().frame_index(frame)?;
    let [translation, rotation] = full_or_reduced(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[3][..], None), (&[3, 3][..], None)],
        |m, d, [q], [t, r]| rbd_batch::frame_placement(m, d, q, frame, t, r),
        |m, red, d, [q], [t, r]| rbd_batch::mimic::frame_placement(m, red, d, q, frame, t, r),
    )?;
    Ok((translation, rotation))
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
    let [j] = full_or_reduced(
        model,
        data,
        threads,
        [Arg::new("q", q, nq)],
        [(&[6, nv], out)],
        |m, d, [q], [o]| rbd_batch::frame_jacobian(m, d, q, frame, reference, o),
        |m, r, d, [q], [o]| rbd_batch::mimic::frame_jacobian(m, r, d, q, frame, reference, o),
    )?;
    Ok(j)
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
    let [a] = full_or_reduced(
        model,
        data,
        threads,
        [Arg::new("q", q, nq), Arg::new("v", v, nv)],
        [(&[6], out)],
        |m, d, [q, v], [o]| rbd_batch::frame_jdot_qdot(m, d, q, v, frame, reference, o),
        |m, r, d, [q, v], [o]| {
            rbd_batch::mimic::frame_jdot_qdot(m, r, d, q, v, frame, reference, o)
        },
    )?;
    Ok(a)
}
