//! Recursive Newton–Euler on N states at once (RBDA Table 5.1, body-frame form): the lane form
//! of `rbd_core::rnea`'s `newton_euler` for models whose joints all have one coordinate,
//! operation for operation (see [`super::algebra`]). Reads `lanes.q`, `lanes.v`, `lanes.a`;
//! writes `lanes.tau`; allocates nothing.

use rbd_core::{JointKind, Model};

use super::LaneData;
use super::algebra::{L, LInertia, LMotion, V3};
use super::joint_poses;

/// `S q̇` of a one-coordinate joint: `(0, 0, q̇)` in the angular (revolute) or linear
/// (prismatic) part, the other part `+0` (`JointKind::motion`).
#[inline(always)]
pub(crate) fn joint_motion<const N: usize>(kind: JointKind, qd: L<N>) -> LMotion<N> {
    let axis = V3::new(L::zero(), L::zero(), qd);
    match kind {
        JointKind::Prismatic => LMotion::new(axis, V3::zero()),
        _ => LMotion::new(V3::zero(), axis),
    }
}

/// `v × S q̇` of a one-coordinate joint (`JointKind::velocity_product`): with
/// `a × (0, 0, w) = (a_y w, −a_x w, 0)`.
#[inline(always)]
pub(crate) fn velocity_product<const N: usize>(
    kind: JointKind,
    v: &LMotion<N>,
    w: L<N>,
) -> LMotion<N> {
    let cross_z = |a: &V3<N>| V3::new(a.y * w, -a.x * w, L::zero());
    match kind {
        JointKind::Prismatic => LMotion::new(cross_z(&v.angular), V3::zero()),
        _ => LMotion::new(cross_z(&v.linear), cross_z(&v.angular)),
    }
}

/// RNEA into `lanes.tau` for every lane; `VEL` / `ACC` false stand for a zero velocity or
/// acceleration (nonlinear effects: `ACC` false; gravity: both false), as the scalar `None`s.
#[inline(always)]
pub(crate) fn rnea<const N: usize, const VEL: bool, const ACC: bool>(
    model: &Model,
    lanes: &mut LaneData<N>,
) {
    joint_poses::update(model, lanes);
    // The base accelerates upwards at −g: gravity then acts on every body for free.
    lanes.velocities[0] = LMotion::zero();
    lanes.accelerations[0] = LMotion::new(-V3::splat(&model.gravity()), V3::zero());

    // forward pass: body velocities, accelerations and the net force each body needs
    for i in model.bodies() {
        let parent = model.parent(i);
        let kind = model.joint_kind(i);
        let dof = model.idx_v(i);
        let pose = lanes.poses[i];
        let mut vi = pose.inv_act_motion(&lanes.velocities[parent]);
        let mut ai = pose.inv_act_motion(&lanes.accelerations[parent]);
        if VEL {
            let vj = lanes.v[dof];
            vi += joint_motion(kind, vj);
            ai += velocity_product(kind, &vi, vj);
        }
        if ACC {
            ai += joint_motion(kind, lanes.a[dof]);
        }
        let inertia = LInertia::splat(model.inertia(i));
        lanes.forces[i] = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        lanes.velocities[i] = vi;
        lanes.accelerations[i] = ai;
    }

    // backward pass: project forces onto joint axes, pass the rest to the parent
    for i in model.bodies().rev() {
        let parent = model.parent(i);
        let f = &lanes.forces[i];
        lanes.tau[model.idx_v(i)] = match model.joint_kind(i) {
            JointKind::Prismatic => f.linear.z,
            _ => f.angular.z,
        };
        if parent != 0 {
            let moved = lanes.poses[i].act_force(&lanes.forces[i]);
            lanes.forces[parent] += moved;
        }
    }
    // the rotors' torque armature · q̈, when there are rotors
    if ACC && model.has_armature() {
        for (k, armature) in model.armature().iter().enumerate() {
            lanes.tau[k] += L::splat(*armature) * lanes.a[k];
        }
    }
}
