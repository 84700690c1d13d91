//! Time derivative J̇(q, q̇) of a frame Jacobian, in the three reference frames.
//! O(depth of the frame) after one [`rbd_core::forward_kinematics_velocity`]; writes into
//! caller-owned storage and allocates nothing.
//!
//! A supporting joint's world axis `ˢS_i = ⁰X_i S_i` moves with its body, so
//! `d/dt ˢS_i = ˢv_i ×ₘ ˢS_i` (ˢv_i: the body's spatial velocity in world coordinates, RBDA
//! Eq. 2.49). That is the [`ReferenceFrame::World`] column. The other two follow by
//! differentiating the change of coordinates as well:
//! - [`ReferenceFrame::LocalWorldAligned`]: `lin = ṡ_lin + ṡ_ang × p + s_ang × ṗ`, `ang = ṡ_ang`,
//!   with `p` the frame origin and `ṗ` its velocity (world axes);
//! - [`ReferenceFrame::Local`]: `ᶠX_0 ṡ − ᶠv ×ₘ (ᶠX_0 s)`, with `ᶠv` the frame's body twist.
//!
//! All three are the true derivatives `d/dt J(q(t))` along q̇ (as Pinocchio 4's
//! `getFrameJacobianTimeVariation` returns them).

use faer::MatMut;
use rbd_core::spatial::{Motion, Pose};
use rbd_core::{Data, Model, frame_placement, world_motion_subspace};

use crate::error::JacobianError;
use crate::jacobian::{ReferenceFrame, check_shape, checked_frame, write_column};

/// Writes J̇, the time derivative of [`crate::frame_jacobian`] of frame `frame` in `reference`
/// along the current joint velocities, into `djacobian` (6 × `model.nv()`, rows
/// `[linear (m/s²); angular (rad/s²)]` per unit joint speed, i.e. per (rad/s or m/s)).
///
/// Reads `data.placements` and `data.velocities` from the last
/// [`rbd_core::forward_kinematics_velocity`] (or [`rbd_core::forward_kinematics_acceleration`]).
/// Columns of joints that do not support the frame are zero. Allocates nothing.
pub fn frame_jacobian_time_derivative(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
    mut djacobian: MatMut<'_, f64>,
) -> Result<(), JacobianError> {
    let f = checked_frame(model, data, frame)?;
    check_shape(
        "jacobian time derivative",
        djacobian.nrows(),
        djacobian.ncols(),
        6,
        model.nv(),
    )?;
    djacobian.fill(0.0);
    let world_m_frame = frame_placement(model, data, frame);
    let frame_twist = FrameTwist::new(&world_m_frame, &f.placement, &data.velocities[f.body]);
    // walk from the frame's body to the base: each supporting joint contributes d/dt(⁰X_i S_i)
    let mut i = f.body;
    while i > 0 {
        let world_m_body = &data.placements[i];
        let v = world_m_body.act_motion(&data.velocities[i]);
        for k in 0..model.joint_kind(i).nv() {
            let s = world_motion_subspace(model, data, i, k);
            let s_dot = v.cross_motion(&s);
            let column = match reference {
                ReferenceFrame::World => s_dot,
                ReferenceFrame::LocalWorldAligned => Motion::new(
                    s_dot.linear
                        + s_dot.angular.cross(&world_m_frame.translation)
                        + s.angular.cross(&frame_twist.origin_velocity),
                    s_dot.angular,
                ),
                ReferenceFrame::Local => {
                    world_m_frame.inv_act_motion(&s_dot)
                        - frame_twist
                            .local
                            .cross_motion(&world_m_frame.inv_act_motion(&s))
                }
            };
            write_column(&mut djacobian, model.idx_v(i) + k, &column);
        }
        i = model.parent(i);
    }
    Ok(())
}

/// The velocity of a frame, in the forms the derivative formulas need.
pub(crate) struct FrameTwist {
    /// Spatial velocity in world coordinates (at the world origin), m/s and rad/s.
    pub(crate) world: Motion,
    /// Velocity of the frame origin, world axes, m/s.
    pub(crate) origin_velocity: nalgebra::Vector3<f64>,
    /// Body twist in the frame's own axes.
    pub(crate) local: Motion,
}

impl FrameTwist {
    /// From the frame placement `world_m_frame`, its placement `body_m_frame` on its body and
    /// the body's velocity in body coordinates.
    #[inline]
    pub(crate) fn new(world_m_frame: &Pose, body_m_frame: &Pose, body_velocity: &Motion) -> Self {
        let local = body_m_frame.inv_act_motion(body_velocity);
        let world = world_m_frame.act_motion(&local);
        let origin_velocity = world.linear + world.angular.cross(&world_m_frame.translation);
        FrameTwist {
            world,
            origin_velocity,
            local,
        }
    }
}
