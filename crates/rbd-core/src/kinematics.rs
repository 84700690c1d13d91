//! Forward kinematics: body placements, and optionally velocities and accelerations.
//! RBDA §4.1 / Table 5.1 first pass. Writes `data.joint_poses`, `data.placements`
//! (and `data.velocities`, `data.accelerations`); allocates nothing.

use crate::data::{Data, check_inputs};
use crate::model::{JointKind, Model};
use crate::sincos::sin_cos_into;
use nalgebra::Vector3;

use crate::spatial::{Force, Motion, Pose};

/// Every body's placement in its parent's frame at joint positions `q` (rad or m), into
/// `data.joint_poses`: the sin and cos of all angles in one vectorised pass
/// ([`crate::sincos`]), then each pose from its joint's kind and zero-position placement.
/// The first step of every recursion; allocates nothing.
pub(crate) fn update_joint_poses(model: &Model, data: &mut Data, q: &[f64]) {
    let nb = model.nbodies();
    let q = &q[..nb - 1];
    let (sin, cos) = (&mut data.joint_sin[..nb - 1], &mut data.joint_cos[..nb - 1]);
    sin_cos_into(q, sin, cos);
    let (kinds, trees) = (&model.kinds[..nb], &model.joint_placements[..nb]);
    let poses = &mut data.joint_poses[..nb];
    for i in 1..nb {
        poses[i] = pose_of(kinds[i], &trees[i], q[i - 1], sin[i - 1], cos[i - 1]);
    }
}

/// Placement `parent_M_body` of a joint of kind `kind` with zero-position placement `tree` at
/// position `q` (rad or m), given `sin q` and `cos q`: `tree` composed with the joint's turn
/// about (or travel along) the body's z axis.
#[inline(always)]
pub(crate) fn pose_of(kind: JointKind, tree: &Pose, q: f64, s: f64, c: f64) -> Pose {
    let r = &tree.rotation;
    match kind {
        JointKind::Revolute | JointKind::Continuous => {
            // R Rz(q): the first two columns turn, the third (the axis) stays
            let r = &**r;
            let rotation = nalgebra::Matrix3::new(
                r.m11 * c + r.m12 * s,
                r.m12 * c - r.m11 * s,
                r.m13,
                r.m21 * c + r.m22 * s,
                r.m22 * c - r.m21 * s,
                r.m23,
                r.m31 * c + r.m32 * s,
                r.m32 * c - r.m31 * s,
                r.m33,
            );
            Pose::new(rotation, tree.translation)
        }
        JointKind::Prismatic => Pose::new(*r, tree.translation + r.column(2) * q),
    }
}

/// Motion subspace of body `i`'s joint in the body frame: the spatial velocity of unit joint
/// speed, `[0; e_z]` for a revolute joint and `[e_z; 0]` for a prismatic one (the body frame's
/// z axis is the joint axis).
#[inline]
pub fn motion_subspace(model: &Model, body: usize) -> Motion {
    if model.kinds[body].is_rotational() {
        Motion::new(Vector3::zeros(), Vector3::z())
    } else {
        Motion::new(Vector3::z(), Vector3::zeros())
    }
}

/// Joint velocity `S q̇` of body `i` for joint speed `qd`, body frame.
#[inline]
pub(crate) fn joint_motion(model: &Model, body: usize, qd: f64) -> Motion {
    motion_of(model.kinds[body], qd)
}

/// [`joint_motion`] from the joint's kind.
#[inline]
pub(crate) fn motion_of(kind: JointKind, qd: f64) -> Motion {
    if kind.is_rotational() {
        Motion::new(Vector3::zeros(), Vector3::new(0.0, 0.0, qd))
    } else {
        Motion::new(Vector3::new(0.0, 0.0, qd), Vector3::zeros())
    }
}

/// `Sᵀ f`: the joint torque (or force) that wrench `f` (body frame) exerts on a joint of kind
/// `kind`.
#[inline]
pub(crate) fn project_of(kind: JointKind, f: &Force) -> f64 {
    if kind.is_rotational() {
        f.angular.z
    } else {
        f.linear.z
    }
}

/// `Sᵀ (X f)` for a joint of kind `kind`, with `X` = `pose.act_force`: [`project_of`] of the
/// moved force without computing the five components it does not read (11 products instead of
/// 24 for a revolute joint, 3 for a prismatic one).
#[inline]
pub(crate) fn project_moved_of(kind: JointKind, pose: &Pose, f: &Force) -> f64 {
    let r = &*pose.rotation;
    let (l, a) = (&f.linear, &f.angular);
    if kind.is_rotational() {
        // (R a + p × R l)_z
        let rl_x = r.m11 * l.x + r.m12 * l.y + r.m13 * l.z;
        let rl_y = r.m21 * l.x + r.m22 * l.y + r.m23 * l.z;
        let p = &pose.translation;
        (r.m31 * a.x + r.m32 * a.y + r.m33 * a.z) + (p.x * rl_y - p.y * rl_x)
    } else {
        // (R l)_z
        r.m31 * l.x + r.m32 * l.y + r.m33 * l.z
    }
}

/// `v × S q̇`: the velocity-product acceleration of body `i` moving with velocity `v` (body
/// frame) while its joint turns at speed `qd`. Written out: S has a single unit entry.
#[inline]
pub(crate) fn velocity_product(model: &Model, body: usize, v: &Motion, qd: f64) -> Motion {
    velocity_product_of(model.kinds[body], v, qd)
}

/// [`velocity_product`] from the joint's kind.
#[inline]
pub(crate) fn velocity_product_of(kind: JointKind, v: &Motion, qd: f64) -> Motion {
    // a × (0, 0, w) = (a.y w, −a.x w, 0)
    let cross_z = |a: &Vector3<f64>| Vector3::new(a.y * qd, -a.x * qd, 0.0);
    if kind.is_rotational() {
        Motion::new(cross_z(&v.linear), cross_z(&v.angular))
    } else {
        Motion::new(cross_z(&v.angular), Vector3::zeros())
    }
}

/// Motion subspace of body `i`'s joint in world coordinates, from the placements of the last
/// forward kinematics: `(p × z, z)` for a revolute joint and `(z, 0)` for a prismatic one, with
/// `z` the joint axis (the body frame's z axis) and `p` the body origin, both in world
/// coordinates. This is column `i − 1` of the spatial (World) Jacobian of any frame it supports.
#[inline]
pub fn world_motion_subspace(model: &Model, data: &Data, body: usize) -> Motion {
    let pose = &data.placements[body];
    let z = pose.rotation.column(2).into_owned();
    if model.kinds[body].is_rotational() {
        Motion::new(pose.translation.cross(&z), z)
    } else {
        Motion::new(z, Vector3::zeros())
    }
}

/// Placements of every body for joint positions `q` (length `nv`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    check_inputs("forward_kinematics", model, data, &[("q", q)]);
    update_joint_poses(model, data, q);
    // forward pass: compose each joint's motion onto its parent's placement
    for i in model.bodies() {
        data.placements[i] = data.placements[model.parents[i]].compose(&data.joint_poses[i]);
    }
}

/// Placements and body velocities (body frames) for `q`, `v`.
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    check_inputs(
        "forward_kinematics_velocity",
        model,
        data,
        &[("q", q), ("v", v)],
    );
    update_joint_poses(model, data, q);
    // forward pass: v_i = ⁱX_λ v_λ + S_i q̇_i
    for i in model.bodies() {
        let parent = model.parents[i];
        let pose = &data.joint_poses[i];
        data.placements[i] = data.placements[parent].compose(pose);
        data.velocities[i] = pose.inv_act_motion(&data.velocities[parent])
            + motion_subspace(model, i).scale(v[i - 1]);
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
    check_inputs(
        "forward_kinematics_acceleration",
        model,
        data,
        &[("q", q), ("v", v), ("a", a)],
    );
    forward_kinematics_velocity(model, data, q, v);
    data.accelerations[0] = Motion::ZERO;
    // forward pass: a_i = ⁱX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i
    for i in model.bodies() {
        let parent = model.parents[i];
        data.accelerations[i] = data.joint_poses[i].inv_act_motion(&data.accelerations[parent])
            + joint_motion(model, i, a[i - 1])
            + velocity_product(model, i, &data.velocities[i], v[i - 1]);
    }
}

/// World placement `world_M_frame` of frame `frame` (an index into [`Model::frames`]), from the
/// body placements of the last forward-kinematics call. Panics if `frame` is out of range or
/// `data` was built for another model (see [`Data::fits`]).
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Pose {
    check_inputs("frame_placement", model, data, &[]);
    assert!(
        frame < model.frames.len(),
        "frame_placement: frame index {frame} out of range; model '{}' has {} frames",
        model.name,
        model.frames.len()
    );
    let f = &model.frames[frame];
    data.placements[f.body].compose(&f.placement)
}
