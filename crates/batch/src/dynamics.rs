//! Batch dynamics: RNEA, nonlinear effects, gravity, CRBA, ABA, the Coriolis matrix and the
//! energies, each the `rbd-core` function of the same name on every row; RNEA, N and ABA also
//! with external forces (`*_with_forces`).
//!
//! Shapes are row-major: q is (B, nq), v, a and τ are (B, nv), external forces (B, nj, 6)
//! (nj = `model.joints().len()`, one `[f; n]` row per joint in its URDF joint frame, as
//! [`rbd_core::rnea_with_forces`]); B is the number of states, given by the first argument. Joint order is [`rbd_core::Model::joint_names`]; units SI
//! (rad, rad/s, rad/s², N·m, or m, m/s, m/s², N for prismatic joints).

use rbd_core::nalgebra::Vector3;
use rbd_core::{Force, Model};

use crate::BatchData;
use crate::driver::{rows, rows_mut, run, run_lanes};
use crate::error::BatchError;
use crate::lanes::kernels::{ArticulatedBody, CompositeRigidBody, NewtonEuler};

/// Inverse dynamics τ = M(q) a + C(q, v) v + g(q) (RNEA) of every state: q (B, nq), v and a
/// (B, nv) in; τ (B, nv) out, N·m or N.
pub fn rnea(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run_lanes(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("a", a, nv)],
        [rows_mut("tau", tau, nv)],
        &NewtonEuler::<true, true> { model },
    )
}

/// Nonlinear effects N = C(q, v) v + g(q) (RNEA at a = 0): q (B, nq), v (B, nv) in;
/// N (B, nv) out, N·m or N.
pub fn nonlinear_effects(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run_lanes(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, nv)],
        &NewtonEuler::<true, false> { model },
    )
}

/// Gravity torques g(q) in the model's gravity (RNEA at v = a = 0): q (B, nq) in; g (B, nv)
/// out, N·m or N.
pub fn gravity_torque(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run_lanes(
        model,
        data,
        [rows("q", q, nq)],
        [rows_mut("out", out, nv)],
        &NewtonEuler::<false, false> { model },
    )
}

/// Joint-space inertia matrices M(q) (CRBA), full and symmetric: q (B, nq) in; M (B, nv, nv)
/// out, each row-major, kg·m² (kg for prismatic rows).
pub fn crba(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run_lanes(
        model,
        data,
        [rows("q", q, nq)],
        [rows_mut("out", out, nv * nv)],
        &CompositeRigidBody { model },
    )
}

/// Inverse joint-space inertia matrices M(q)⁻¹ ([`rbd_core::minverse()`], the O(n²)
/// recursion), full and symmetric: q (B, nq) in; M⁻¹ (B, nv, nv) out, each row-major.
///
/// [`BatchError::Dynamics`] names the first state (row) whose mass matrix is singular and
/// the joint whose bodies have no inertia along its motion.
pub fn minverse(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq)],
        [rows_mut("out", out, nv * nv)],
        |w, [q], [out]| {
            // exactly symmetric (the lower triangle is a copy): its columns are its rows
            let minv = rbd_core::minverse(model, &mut w.data, q)?;
            for (c, row) in out.chunks_exact_mut(nv).enumerate() {
                row.copy_from_slice(minv.col_as_slice(c));
            }
            Ok(())
        },
    )
}

/// Forward dynamics q̈ = M⁻¹(τ − N) (ABA) of every state: q (B, nq), v and τ (B, nv) in;
/// q̈ (B, nv) out, rad/s² or m/s².
///
/// [`BatchError::Dynamics`] names the first state (row) whose mass matrix is singular and
/// the joint whose bodies have no inertia along its motion.
pub fn aba(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    ddq: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    let singular = data.singular_pivot();
    run_lanes(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("tau", tau, nv)],
        [rows_mut("ddq", ddq, nv)],
        &ArticulatedBody { model, singular },
    )
}

/// Coriolis and centrifugal matrices C(q, v), with C v + g = N and Ṁ − 2C skew-symmetric:
/// q (B, nq), v (B, nv) in; C (B, nv, nv) out, each row-major.
pub fn coriolis_matrix(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, nv * nv)],
        |w, [q, v], [out]| {
            let c = rbd_core::coriolis_matrix(model, &mut w.data, q, v);
            for (r, row) in out.chunks_exact_mut(nv).enumerate() {
                for (k, x) in row.iter_mut().enumerate() {
                    *x = c[(r, k)];
                }
            }
            Ok(())
        },
    )
}

/// Kinetic energies ½ vᵀ M(q) v (bodies and rotors): q (B, nq), v (B, nv) in; (B,) out, J.
pub fn kinetic_energy(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 1)],
        |w, [q, v], [out]| {
            out[0] = rbd_core::kinetic_energy(model, &mut w.data, q, v);
            Ok(())
        },
    )
}

/// Potential energies −Σ mᵢ g·cᵢ in the model's gravity, world origin as reference: q (B, nq)
/// in; (B,) out, J.
pub fn potential_energy(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        model,
        data,
        [rows("q", q, model.nq())],
        [rows_mut("out", out, 1)],
        |w, [q], [out]| {
            out[0] = rbd_core::potential_energy(model, &mut w.data, q);
            Ok(())
        },
    )
}

/// Reads one state's external forces, `nj` rows `[fx, fy, fz, nx, ny, nz]`, into the worker's
/// `forces` (one per joint), without allocating.
pub(crate) fn read_forces<'w>(forces: &'w mut [Force], rows: &[f64]) -> &'w [Force] {
    for (f, r) in forces.iter_mut().zip(rows.chunks_exact(6)) {
        *f = Force::new(
            Vector3::new(r[0], r[1], r[2]),
            Vector3::new(r[3], r[4], r[5]),
        );
    }
    forces
}

/// Inverse dynamics with external forces ([`rbd_core::rnea_with_forces`]) of every state:
/// q (B, nq), v and a (B, nv), fext (B, nj, 6) in; τ (B, nv) out, N·m or N.
pub fn rnea_with_forces(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[f64],
    tau: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv, nj) = (model.nq(), model.nv(), model.joints().len());
    run(
        model,
        data,
        [
            rows("q", q, nq),
            rows("v", v, nv),
            rows("a", a, nv),
            rows("fext", fext, 6 * nj),
        ],
        [rows_mut("tau", tau, nv)],
        |w, [q, v, a, fext], [tau]| {
            let fext = read_forces(&mut w.forces, fext);
            tau.copy_from_slice(rbd_core::rnea_with_forces(
                model,
                &mut w.data,
                q,
                v,
                a,
                fext,
            ));
            Ok(())
        },
    )
}

/// Nonlinear effects with external forces ([`rbd_core::nonlinear_effects_with_forces`],
/// N − Σ Jᵀ f): q (B, nq), v (B, nv), fext (B, nj, 6) in; (B, nv) out, N·m or N.
pub fn nonlinear_effects_with_forces(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    fext: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv, nj) = (model.nq(), model.nv(), model.joints().len());
    run(
        model,
        data,
        [
            rows("q", q, nq),
            rows("v", v, nv),
            rows("fext", fext, 6 * nj),
        ],
        [rows_mut("out", out, nv)],
        |w, [q, v, fext], [out]| {
            let fext = read_forces(&mut w.forces, fext);
            out.copy_from_slice(rbd_core::nonlinear_effects_with_forces(
                model,
                &mut w.data,
                q,
                v,
                fext,
            ));
            Ok(())
        },
    )
}

/// Forward dynamics with external forces ([`rbd_core::aba_with_forces`]) of every state:
/// q (B, nq), v and τ (B, nv), fext (B, nj, 6) in; q̈ (B, nv) out, rad/s² or m/s². Errors as
/// [`aba`].
pub fn aba_with_forces(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: &[f64],
    ddq: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv, nj) = (model.nq(), model.nv(), model.joints().len());
    run(
        model,
        data,
        [
            rows("q", q, nq),
            rows("v", v, nv),
            rows("tau", tau, nv),
            rows("fext", fext, 6 * nj),
        ],
        [rows_mut("ddq", ddq, nv)],
        |w, [q, v, tau, fext], [ddq]| {
            let fext = read_forces(&mut w.forces, fext);
            ddq.copy_from_slice(rbd_core::aba_with_forces(
                model,
                &mut w.data,
                q,
                v,
                tau,
                fext,
            )?);
            Ok(())
        },
    )
}
