//! Batch dynamics and kinematics in the reduced coordinates of a model's mimic joints
//! ([`rbd_core::MimicReduction`]): each function the one of the same name in
//! [`crate::dynamics`] or [`crate::kinematics`], on every row, with q (B, nq_r) and v, a, τ
//! (B, nr) in the independent joints' coordinates (`reduction.nq()`, `reduction.nv()`).
//!
//! Each worker keeps its own copy of the reduction (its buffers), made by the first call that
//! needs it; after that a call allocates nothing, and a batch equals the loop over its rows bit
//! for bit at any thread count.

use faer::MatMut;
use rbd_core::{MimicReduction, Model};
use rbd_jacobian::{JacobianError, ReferenceFrame};

use crate::BatchData;
use crate::driver::{rows, rows_mut, run};
use crate::error::BatchError;

/// The worker's reduction, a copy of `reduction` made the first time.
fn reduction_of<'w>(
    mimic: &'w mut Option<MimicReduction>,
    reduction: &MimicReduction,
) -> &'w mut MimicReduction {
    if mimic
        .as_ref()
        .is_none_or(|r| r.independent_coordinates() != reduction.independent_coordinates())
    {
        *mimic = Some(reduction.clone());
    }
    mimic.as_mut().expect("set above")
}

/// `frame` if the model has it.
fn checked(model: &Model, frame: usize) -> Result<usize, BatchError> {
    let count = model.frames().len();
    if frame < count {
        Ok(frame)
    } else {
        Err(BatchError::Frame(JacobianError::FrameIndex {
            index: frame,
            count,
        }))
    }
}

/// Reduced inverse dynamics Gᵀ τ_full(q_full, G v, G a): q (B, nq_r), v and a (B, nr) in;
/// τ (B, nr) out.
pub fn rnea(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (reduction.nq(), reduction.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("a", a, nv)],
        [rows_mut("tau", tau, nv)],
        |w, [q, v, a], [tau]| {
            let r = reduction_of(&mut w.mimic, reduction);
            tau.copy_from_slice(r.rnea(model, &mut w.data, q, v, a));
            Ok(())
        },
    )
}

/// Reduced nonlinear effects Gᵀ N_full(q_full, G v): q (B, nq_r), v (B, nr) in; (B, nr) out.
pub fn nonlinear_effects(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (reduction.nq(), reduction.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, nv)],
        |w, [q, v], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            out.copy_from_slice(r.nonlinear_effects(model, &mut w.data, q, v));
            Ok(())
        },
    )
}

/// Reduced gravity torques Gᵀ g_full(q_full): q (B, nq_r) in; (B, nr) out.
pub fn gravity_torque(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let nv = reduction.nv();
    run(
        model,
        data,
        [rows("q", q, reduction.nq())],
        [rows_mut("out", out, nv)],
        |w, [q], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            out.copy_from_slice(r.gravity_torque(model, &mut w.data, q));
            Ok(())
        },
    )
}

/// Reduced joint-space inertia Gᵀ M_full G: q (B, nq_r) in; (B, nr, nr) out, row-major.
pub fn crba(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let nv = reduction.nv();
    run(
        model,
        data,
        [rows("q", q, reduction.nq())],
        [rows_mut("out", out, nv * nv)],
        |w, [q], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let mass = r.crba(model, &mut w.data, q);
            for (i, row) in out.chunks_exact_mut(nv).enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    *x = mass[(i, j)];
                }
            }
            Ok(())
        },
    )
}

/// Reduced forward dynamics q̈ = M⁻¹ (τ − N) by Cholesky of the reduced M
/// ([`MimicReduction::forward_dynamics`]): q (B, nq_r), v and τ (B, nr) in; (B, nr) out.
pub fn forward_dynamics(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    ddq: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (reduction.nq(), reduction.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("tau", tau, nv)],
        [rows_mut("ddq", ddq, nv)],
        |w, [q, v, tau], [ddq]| {
            let r = reduction_of(&mut w.mimic, reduction);
            ddq.copy_from_slice(r.forward_dynamics(model, &mut w.data, q, v, tau)?);
            Ok(())
        },
    )
}

/// Kinetic energies ½ vᵀ M v of the full model at (q_full, G v): (B,) out, J.
pub fn kinetic_energy(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (reduction.nq(), reduction.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 1)],
        |w, [q, v], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let (qf, vf) = r.load_state(q, Some(v));
            out[0] = rbd_core::kinetic_energy(model, &mut w.data, qf, vf);
            Ok(())
        },
    )
}

/// Potential energies of the full model at q_full: (B,) out, J.
pub fn potential_energy(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        model,
        data,
        [rows("q", q, reduction.nq())],
        [rows_mut("out", out, 1)],
        |w, [q], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let (qf, _) = r.load_state(q, None);
            out[0] = rbd_core::potential_energy(model, &mut w.data, qf);
            Ok(())
        },
    )
}

/// World placement of `frame` at q_full: translation (B, 3), rotation (B, 3, 3) out.
pub fn frame_placement(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    frame: usize,
    translation: &mut [f64],
    rotation: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    run(
        model,
        data,
        [rows("q", q, reduction.nq())],
        [
            rows_mut("translation", translation, 3),
            rows_mut("rotation", rotation, 9),
        ],
        |w, [q], [translation, rotation]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let (qf, _) = r.load_state(q, None);
            rbd_core::forward_kinematics(model, &mut w.data, qf);
            let pose = rbd_core::frame_placement(model, &w.data, frame);
            translation.copy_from_slice(pose.translation.as_slice());
            for (i, row) in rotation.chunks_exact_mut(3).enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    *x = pose.rotation[(i, c)];
                }
            }
            Ok(())
        },
    )
}

/// Reduced Jacobian J_full G of `frame` in `reference`: q (B, nq_r) in; (B, 6, nr) out.
pub fn frame_jacobian(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    let nv = reduction.nv();
    run(
        model,
        data,
        [rows("q", q, reduction.nq())],
        [rows_mut("out", out, 6 * nv)],
        |w, [q], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let (qf, _) = r.load_state(q, None);
            rbd_core::forward_kinematics(model, &mut w.data, qf);
            rbd_jacobian::frame_jacobian(model, &w.data, frame, reference, w.scratch.as_mut())?;
            r.reduce_columns(
                w.scratch.as_ref(),
                MatMut::from_row_major_slice_mut(out, 6, nv),
            );
            Ok(())
        },
    )
}

/// J̇q̇ of `frame` in `reference`, the full model's at (q_full, G v) (exact: G is constant):
/// q (B, nq_r), v (B, nr) in; (B, 6) out.
#[allow(clippy::too_many_arguments)]
pub fn frame_jdot_qdot(
    model: &Model,
    reduction: &MimicReduction,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    let (nq, nv) = (reduction.nq(), reduction.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 6)],
        |w, [q, v], [out]| {
            let r = reduction_of(&mut w.mimic, reduction);
            let (qf, vf) = r.load_state(q, Some(v));
            rbd_core::forward_kinematics_velocity(model, &mut w.data, qf, vf);
            if reference == ReferenceFrame::LocalWorldAligned {
                let a = rbd_jacobian::frame_bias_acceleration(model, &w.data, frame)?;
                out.copy_from_slice(&a.to_array());
                return Ok(());
            }
            rbd_jacobian::frame_jacobian_time_derivative(
                model,
                &w.data,
                frame,
                reference,
                w.scratch.as_mut(),
            )?;
            let (_, vf) = r.full_state();
            for (i, o) in out.iter_mut().enumerate() {
                *o = (0..model.nv()).map(|c| w.scratch[(i, c)] * vf[c]).sum();
            }
            Ok(())
        },
    )
}
