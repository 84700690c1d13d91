//! Forward kinematics: body placements, and optionally velocities and accelerations.
//! RBDA §4.1 / Table 5.1 first pass. Writes `data.joint_poses`, `data.placements`
//! (and `data.velocities`, `data.accelerations`); allocates nothing.

use crate::data::Data;
use crate::model::{JointKind, Model};
use crate::spatial::{Motion, Pose};

/// Joint frame motion of body `i` at position `q` (rad or m), composed with its placement:
/// `parent_M_body`.
#[inline]
pub(crate) fn joint_pose(model: &Model, body: usize, q: f64) -> Pose {
    let tree = &model.joint_placements[body];
    let axis = &model.axes[body];
    match model.kinds[body] {
        JointKind::Revolute | JointKind::Continuous => {
            // Rodrigues: R = cos I + sin [a]× + (1 − cos) a aᵀ
            let (s, c) = q.sin_cos();
            let t = 1.0 - c;
            let (x, y, z) = (axis.x, axis.y, axis.z);
            let r = nalgebra::Matrix3::new(
                c + t * x * x,
                t * x * y - s * z,
                t * x * z + s * y,
                t * x * y + s * z,
                c + t * y * y,
                t * y * z - s * x,
                t * x * z - s * y,
                t * y * z + s * x,
                c + t * z * z,
            );
            Pose::new(tree.rotation * r, tree.translation)
        }
        JointKind::Prismatic => {
            Pose::new(tree.rotation, tree.translation + tree.rotation * (axis * q))
        }
    }
}

/// Motion subspace of body `i`'s joint in the body frame: the spatial velocity of unit joint
/// speed (`[0; axis]` for a revolute joint, `[axis; 0]` for a prismatic one).
#[inline]
pub fn motion_subspace(model: &Model, body: usize) -> Motion {
    let axis = model.axes[body];
    if model.kinds[body].is_rotational() {
        Motion::new(nalgebra::Vector3::zeros(), axis)
    } else {
        Motion::new(axis, nalgebra::Vector3::zeros())
    }
}

/// Placements of every body for joint positions `q` (length `nv`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    debug_assert_eq!(q.len(), model.nv());
    // forward pass: compose each joint's motion onto its parent's placement
    for i in model.bodies() {
        let pose = joint_pose(model, i, q[i - 1]);
        data.placements[i] = data.placements[model.parents[i]].compose(&pose);
        data.joint_poses[i] = pose;
    }
}

/// Placements and body velocities (body frames) for `q`, `v`.
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    debug_assert_eq!(q.len(), model.nv());
    debug_assert_eq!(v.len(), model.nv());
    // forward pass: v_i = ⁱX_λ v_λ + S_i q̇_i
    for i in model.bodies() {
        let parent = model.parents[i];
        let pose = joint_pose(model, i, q[i - 1]);
        data.placements[i] = data.placements[parent].compose(&pose);
        data.velocities[i] = pose.inv_act_motion(&data.velocities[parent])
            + motion_subspace(model, i).scale(v[i - 1]);
        data.joint_poses[i] = pose;
    }
}

/// Placements, body velocities and body accelerations (body frames, gravity not included) for
/// `q`, `v`, `a`.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) {
    debug_assert_eq!(a.len(), model.nv());
    forward_kinematics_velocity(model, data, q, v);
    data.accelerations[0] = Motion::ZERO;
    // forward pass: a_i = ⁱX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i
    for i in model.bodies() {
        let parent = model.parents[i];
        let s = motion_subspace(model, i);
        data.accelerations[i] = data.joint_poses[i].inv_act_motion(&data.accelerations[parent])
            + s.scale(a[i - 1])
            + data.velocities[i].cross_motion(&s.scale(v[i - 1]));
    }
}

/// World placement `world_M_frame` of frame `frame` (an index into [`Model::frames`]), from the
/// body placements of the last forward-kinematics call.
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Pose {
    let f = &model.frames[frame];
    data.placements[f.body].compose(&f.placement)
}
