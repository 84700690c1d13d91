//! Batch frame kinematics: a frame's world placement, its Jacobian and J̇q̇ on every row.
//!
//! `frame` is an index into [`rbd_core::Model::frames`] (find one by name with
//! [`rbd_jacobian::frame_id`]); it is checked once, before any state. 6D rows are
//! `[linear; angular]`. Shapes are row-major: q is (B, nq), v (B, nv).

use rbd_core::Model;
use rbd_jacobian::{JacobianError, ReferenceFrame};

use crate::BatchData;
use crate::driver::{rows, rows_mut, run, run_lanes};
use crate::error::BatchError;
use crate::lanes::kernels::{FrameJacobian, FramePlacement};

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

/// World placement of `frame` at every q (B, nq): the frame origin in world coordinates,
/// `translation` (B, 3), m, and the rotation matrix from frame to world axes, `rotation`
/// (B, 3, 3), each row-major. Pinocchio's `data.oMf[frame]` after `updateFramePlacement`.
pub fn frame_placement(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    frame: usize,
    translation: &mut [f64],
    rotation: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    run_lanes(
        model,
        data,
        [rows("q", q, model.nq())],
        [
            rows_mut("translation", translation, 3),
            rows_mut("rotation", rotation, 9),
        ],
        &FramePlacement { model, frame },
    )
}

/// Jacobian of `frame` in `reference` at every q (B, nq): (B, 6, nv) out, each 6 × nv
/// row-major, rows `[linear (m/s); angular (rad/s)]` per unit joint speed. As
/// [`rbd_jacobian::frame_jacobian`] after [`rbd_core::forward_kinematics`].
pub fn frame_jacobian(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    run_lanes(
        model,
        data,
        [rows("q", q, model.nq())],
        [rows_mut("out", out, 6 * model.nv())],
        &FrameJacobian {
            model,
            frame,
            reference,
        },
    )
}

/// J̇(q, v) v of `frame` in `reference` at every state, q (B, nq) and v (B, nv): (B, 6) out,
/// `[linear (m/s²); angular (rad/s²)]`, the frame's acceleration at zero joint acceleration,
/// gravity not included. In [`ReferenceFrame::LocalWorldAligned`] it is the classical
/// acceleration of the frame origin and the angular acceleration, world axes
/// ([`rbd_jacobian::frame_bias_acceleration`]); in the other frames J̇ (from
/// [`rbd_jacobian::frame_jacobian_time_derivative`]) times v.
pub fn frame_jdot_qdot(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) -> Result<(), BatchError> {
    let frame = checked(model, frame)?;
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 6)],
        |w, [q, v], [out]| {
            rbd_core::forward_kinematics_velocity(model, &mut w.data, q, v);
            if reference == ReferenceFrame::LocalWorldAligned {
                let a = rbd_jacobian::frame_bias_acceleration(model, &w.data, frame)?;
                out.copy_from_slice(&a.to_array());
                return Ok(());
            }
            // J̇ in the asked frame, times v
            rbd_jacobian::frame_jacobian_time_derivative(
                model,
                &w.data,
                frame,
                reference,
                w.scratch.as_mut(),
            )?;
            for (r, o) in out.iter_mut().enumerate() {
                *o = (0..nv).map(|c| w.scratch[(r, c)] * v[c]).sum();
            }
            Ok(())
        },
    )
}
