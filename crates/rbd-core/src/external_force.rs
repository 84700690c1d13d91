//! External forces for [`crate::rnea_with_forces`], [`crate::nonlinear_effects_with_forces`]
//! and [`crate::aba_with_forces`]: what they are and how to build them.
//!
//! The algorithms take one spatial force per joint of [`Model::joints`] (`fext[j]` acts on
//! the body joint `j` moves, body `j + 1`; no entry for the fixed base), as a [`Force`]
//! `[f; n]`: the force (N) and the moment about the joint frame's origin (N·m), both in the
//! axes of the **URDF joint frame** (Pinocchio's convention for `fext`; [`Model::joint_frame`]).
//! A force is held constant in that frame: it turns with the body. rbd's body frame is the
//! joint frame turned so that the joint axis is local z; the algorithms turn each force into
//! it, which costs nothing where the URDF axis is already z.
//!
//! Forces are seldom known in joint frames. [`world_wrench_on_joint`] takes a force and a
//! moment in world axes applied at a point of a named frame (its origin, a point in the frame's
//! coordinates, or a point in world coordinates: [`ApplicationPoint`]) and returns the
//! equivalent force on the frame's body in its joint frame, from the body placements of the
//! last forward kinematics; [`add_world_wrench`] accumulates several into one `fext`. Their
//! generalised force is `J_pᵀ F + J_ωᵀ τ` (the point's linear Jacobian and the body's angular
//! one, world axes), the power the wrench delivers.

use nalgebra::Vector3;

use crate::data::Data;
use crate::model::Model;
use crate::spatial::Force;

/// Where a world-axes force acts on a frame ([`world_wrench_on_joint`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ApplicationPoint {
    /// At the frame's origin.
    FrameOrigin,
    /// At a point given in the frame's coordinates (m), so it moves with the frame.
    InFrame(Vector3<f64>),
    /// At a point given in world coordinates (m), at the current configuration.
    InWorld(Vector3<f64>),
}

/// The external force on the body of frame `frame` (an index into [`Model::frames`]) that a
/// force `force` (N) and a moment `torque` (N·m), both in world axes, applied at `point` exert:
/// `Some((joint, f))`, with `f` `[f; n]` in the URDF joint frame of joint `joint` (an index
/// into [`Model::joints`], the entry of `fext` it belongs to), `n` about that frame's origin.
/// `None` for a frame welded to the fixed base (the world takes the force). Reads the body
/// placements of the last forward kinematics (`data.placements`, e.g.
/// [`crate::forward_kinematics`]). Panics if `frame` is out of range (names are resolved
/// with [`Model::frame_index`], which callers check).
pub fn world_wrench_on_joint(
    model: &Model,
    data: &Data,
    frame: usize,
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    point: ApplicationPoint,
) -> Option<(usize, Force)> {
    let f = &model.frames[frame];
    let body = f.body;
    if body == 0 {
        return None;
    }
    let world_m_body = &data.placements[body];
    let at = match point {
        ApplicationPoint::FrameOrigin => world_m_body.act_point(&f.placement.translation),
        ApplicationPoint::InFrame(p) => world_m_body.act_point(&f.placement.act_point(&p)),
        ApplicationPoint::InWorld(p) => p,
    };
    // the moment about the joint frame's origin, which is the body's origin; then joint axes
    let moment = torque + (at - world_m_body.translation).cross(force);
    let world_r_joint = world_m_body.rotation * model.joint_frame(body).rotation;
    let rt = world_r_joint.transpose();
    Some((body - 1, Force::new(rt * force, rt * moment)))
}

/// Adds the external force of [`world_wrench_on_joint`] to `fext` (one entry per joint of
/// [`Model::joints`]); a frame welded to the fixed base adds nothing. Panics if `fext` has not
/// one entry per joint or `frame` is out of range.
pub fn add_world_wrench(
    model: &Model,
    data: &Data,
    fext: &mut [Force],
    frame: usize,
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    point: ApplicationPoint,
) {
    check_forces("add_world_wrench", model, fext);
    if let Some((joint, f)) = world_wrench_on_joint(model, data, frame, force, torque, point) {
        fext[joint] += f;
    }
}

/// Joint `body − 1`'s external force `f` (URDF joint frame) in body `body`'s frame (the
/// algorithms' frame): the same origin, turned by `body_R_joint` when the frames differ.
#[inline(always)]
pub(crate) fn joint_force_in_body(model: &Model, body: usize, f: &Force) -> Force {
    match &model.joint_frame_rotations[body] {
        None => *f,
        Some(r) => Force::new(r * f.linear, r * f.angular),
    }
}

/// The contract of every algorithm taking external forces: one per joint. A violation is a
/// programming error (user input is checked where it is read), so it panics with a message
/// naming the algorithm, as [`crate::data`]'s input checks do.
#[track_caller]
#[inline]
pub(crate) fn check_forces(algorithm: &str, model: &Model, fext: &[Force]) {
    if fext.len() != model.joints.len() {
        forces_mismatch(algorithm, model, fext.len());
    }
}

#[cold]
#[inline(never)]
#[track_caller]
fn forces_mismatch(algorithm: &str, model: &Model, found: usize) -> ! {
    panic!(
        "{algorithm}: `fext` has {found} forces, expected {}: model '{}' has one per joint (in Model::joint_names order, no entry for the fixed base)",
        model.joints.len(),
        model.name()
    )
}
