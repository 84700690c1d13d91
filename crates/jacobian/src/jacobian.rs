//! The 6×n Jacobian of a named frame, `v_frame = J(q) q̇`, in three reference frames.
//! RBDA §4.4 (the Jacobian as the motion subspaces of the supporting joints, in world
//! coordinates). O(depth of the frame) after one [`rbd_core::forward_kinematics`]; writes into
//! caller-owned storage and allocates nothing.
//!
//! Column `j` is the spatial velocity of the frame produced by a unit speed of joint `j`:
//! with `ˢS_i = ⁰X_i S_i` the motion axis of a supporting joint in world coordinates (at the
//! world origin), the [`ReferenceFrame::World`] column is `ˢS_i` itself, the
//! [`ReferenceFrame::LocalWorldAligned`] column moves its linear part to the frame origin `p`
//! (`lin + ang × p`) and the [`ReferenceFrame::Local`] column is `ᶠX_0 ˢS_i`. Joints that do not
//! lie between the frame and the base get a zero column.

use faer::MatMut;
use rbd_core::spatial::{Motion, Pose};
use rbd_core::{Data, Frame, Model, frame_placement};

use crate::error::JacobianError;

/// The coordinates a 6D velocity, acceleration or Jacobian is expressed in. Rows are always
/// `[linear (m/s); angular (rad/s)]`. Same definitions as Pinocchio's `ReferenceFrame`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReferenceFrame {
    /// Spatial twist in world axes, linear part = velocity of the (imaginary) body point at the
    /// world origin: `lin_world = lin_lwa + p × ang`, with `p` the frame origin in world.
    World,
    /// Velocity of the frame origin and angular velocity, both in world axes: what a task in
    /// Cartesian coordinates wants.
    LocalWorldAligned,
    /// Body twist of the frame in the frame's own axes.
    Local,
}

/// Index into `model.frames()` of the frame (URDF link) called `name`.
pub fn frame_id(model: &Model, name: &str) -> Result<usize, JacobianError> {
    model
        .frame_index(name)
        .ok_or_else(|| JacobianError::UnknownFrame(name.to_owned()))
}

/// The frame at index `frame`, or an error naming the index.
/// The frame at `frame`, after checking that `data` was built for `model` ([`Data::fits`]):
/// the input contract of every function of this crate that reads a `Data`.
pub(crate) fn checked_frame<'m>(
    model: &'m Model,
    data: &Data,
    frame: usize,
) -> Result<&'m Frame, JacobianError> {
    if !data.fits(model) {
        return Err(JacobianError::DataMismatch {
            model: model.name().to_owned(),
        });
    }
    model.frames().get(frame).ok_or(JacobianError::FrameIndex {
        index: frame,
        count: model.frames().len(),
    })
}

/// Checks that a matrix is `rows × cols`; `what` names it in the error.
pub(crate) fn check_shape(
    what: &'static str,
    found_rows: usize,
    found_cols: usize,
    rows: usize,
    cols: usize,
) -> Result<(), JacobianError> {
    if found_rows != rows || found_cols != cols {
        return Err(JacobianError::Shape {
            what,
            expected_rows: rows,
            expected_cols: cols,
            found_rows,
            found_cols,
        });
    }
    Ok(())
}

/// Writes the `[linear; angular]` motion `m` into column `col` of a 6-row matrix.
#[inline]
pub(crate) fn write_column(out: &mut MatMut<'_, f64>, col: usize, m: &Motion) {
    assert!(out.nrows() == 6 && col < out.ncols());
    for r in 0..3 {
        // SAFETY: the output has 6 rows and more than `col` columns (asserted above).
        unsafe {
            *out.as_mut().get_mut_unchecked(r, col) = m.linear[r];
            *out.as_mut().get_mut_unchecked(r + 3, col) = m.angular[r];
        }
    }
}

/// Re-expresses a world-coordinate spatial motion (at the world origin) in `reference` for a
/// frame placed at `world_m_frame`.
#[inline]
pub(crate) fn express(world: &Motion, reference: ReferenceFrame, world_m_frame: &Pose) -> Motion {
    match reference {
        ReferenceFrame::World => *world,
        ReferenceFrame::LocalWorldAligned => Motion::new(
            world.linear + world.angular.cross(&world_m_frame.translation),
            world.angular,
        ),
        ReferenceFrame::Local => world_m_frame.inv_act_motion(world),
    }
}

/// Writes the 6×n Jacobian of frame `frame` (index into `model.frames()`) in `reference` into
/// `jacobian` (6 × `model.nv()`, rows `[linear (m/s); angular (rad/s)]` per unit joint speed).
///
/// Reads `data.placements` from the last [`rbd_core::forward_kinematics`] (or its velocity /
/// acceleration variants). Columns of joints that do not support the frame are zero.
/// O(depth of the frame) plus zeroing the 6×n output; allocates nothing.
pub fn frame_jacobian(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
    mut jacobian: MatMut<'_, f64>,
) -> Result<(), JacobianError> {
    let f = checked_frame(model, data, frame)?;
    check_shape(
        "jacobian",
        jacobian.nrows(),
        jacobian.ncols(),
        6,
        model.nv(),
    )?;
    // the columns of joints that do not support the frame are zero; at the end of a serial
    // arm there are none
    if model.support_nv(f.body) < model.nv() {
        jacobian.fill(0.0);
    }
    let world_m_frame = frame_placement(model, data, frame);
    if model.has_multi_dof_joints() {
        supporting_columns::<true>(
            model,
            data,
            f.body,
            reference,
            &world_m_frame,
            &mut jacobian,
        );
    } else {
        supporting_columns::<false>(
            model,
            data,
            f.body,
            reference,
            &world_m_frame,
            &mut jacobian,
        );
    }
    Ok(())
}

/// The columns of the joints that support `body` (each ⁰X_i S_i in `reference`), walking from
/// it to the base, for one model shape (see [`Model::idx_v_as`]).
#[inline(always)]
fn supporting_columns<const MULTI: bool>(
    model: &Model,
    data: &Data,
    body: usize,
    reference: ReferenceFrame,
    world_m_frame: &Pose,
    jacobian: &mut MatMut<'_, f64>,
) {
    let mut i = body;
    while i > 0 {
        let kind = model.joint_kind(i).as_shape::<MULTI>();
        let dof = model.idx_v_as::<MULTI>(i);
        let world_m_body = &data.placements[i];
        for k in 0..kind.nv_as::<MULTI>() {
            let column = match reference {
                // the motion axis at the frame origin: (z × (p_frame − p_body), z) for a
                // revolute joint, read from the body's placement without the detour through
                // the axis at the world origin (p × z + z × p_frame), which cancels
                ReferenceFrame::LocalWorldAligned if kind.is_unit() => {
                    kind.frame_subspace_column(world_m_body, &world_m_frame.translation)
                }
                _ => express(
                    &kind.world_subspace_column(world_m_body, k),
                    reference,
                    world_m_frame,
                ),
            };
            write_column(jacobian, dof + k, &column);
        }
        i = model.parent(i);
    }
}
