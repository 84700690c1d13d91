//! Recursive Newton–Euler on N states at once (RBDA Table 5.1, body-frame form): the lane form
//! of `rbd_core::rnea`'s `newton_euler` for models whose joints all have one coordinate,
//! operation for operation (see [`super::algebra`]). Reads `lanes.q`, `lanes.v`, `lanes.a`;
//! writes `lanes.tau`; allocates nothing.

use rbd_core::{JointKind, Model};

use super::LaneData;
use super::algebra::{L, LMotion, V3};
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

/// `m += S q̇` of a one-coordinate joint (`JointKind::add_motion`): the one entry S can make
/// non-zero, no `+0` on the others (which is not `x` when `x` is `-0`).
#[inline(always)]
pub(crate) fn add_joint_motion<const N: usize>(kind: JointKind, m: &mut LMotion<N>, qd: L<N>) {
    match kind {
        JointKind::Prismatic => m.linear.z += qd,
        _ => m.angular.z += qd,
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
    // Every per-body buffer cut to nb entries and every joint-space one to nv = nb − 1 (one
    // coordinate per joint: joint i's is i − 1, `Model::idx_v_as`), so that indexing by a
    // body i < nb needs no bounds check.
    let (nb, nv) = (model.nbodies(), model.nv());
    // the joint poses first, in a loop of their own: inside the forward pass the compiler
    // split the lane sin/cos into scalar operations (60 instructions per state more)
    joint_poses::update(model, lanes);
    let LaneData {
        v,
        a,
        tau,
        poses,
        velocities,
        accelerations,
        forces,
        inertias,
        armature,
        minus_gravity,
        ..
    } = lanes;
    let (v, a, tau, armature) = (&v[..nv], &a[..nv], &mut tau[..nv], &armature[..nv]);
    let (poses, inertias) = (&poses[..nb], &inertias[..nb]);
    let (velocities, accelerations) = (&mut velocities[..nb], &mut accelerations[..nb]);
    let forces = &mut forces[..nb];
    // The base accelerates upwards at −g: gravity then acts on every body for free.
    velocities[0] = LMotion::zero();
    accelerations[0] = LMotion::new(*minus_gravity, V3::zero());

    // forward pass: body velocities, accelerations and the net force each body needs
    for i in 1..nb {
        let parent = model.parent(i);
        let kind = model.joint_kind(i);
        let dof = model.idx_v_as::<false>(i);
        let pose = &poses[i];
        // body 1 hangs from the resting base (the scalar path's shortcut)
        let (mut vi, mut ai) = if i == 1 {
            let minus_g = accelerations[0].linear;
            (
                LMotion::zero(),
                LMotion::new(pose.rotation.tr_mul_vec(&minus_g), V3::zero()),
            )
        } else {
            (
                pose.inv_act_motion(&velocities[parent]),
                pose.inv_act_motion(&accelerations[parent]),
            )
        };
        if VEL {
            let vj = v[dof];
            if i == 1 {
                vi = joint_motion(kind, vj);
            } else {
                add_joint_motion(kind, &mut vi, vj);
                ai += velocity_product(kind, &vi, vj);
            }
        }
        if ACC {
            add_joint_motion(kind, &mut ai, a[dof]);
        }
        let inertia = &inertias[i];
        forces[i] = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        velocities[i] = vi;
        accelerations[i] = ai;
    }

    // backward pass: project forces onto joint axes, pass the rest to the parent
    for i in (1..nb).rev() {
        let parent = model.parent(i);
        let f = forces[i];
        tau[model.idx_v_as::<false>(i)] = match model.joint_kind(i) {
            JointKind::Prismatic => f.linear.z,
            _ => f.angular.z,
        };
        if parent != 0 {
            let moved = poses[i].act_force(&f);
            forces[parent] += moved;
        }
    }
    // the rotors' torque armature · q̈, when there are rotors
    if ACC && model.has_armature() {
        for k in 0..nv {
            tau[k] += armature[k] * a[k];
        }
    }
}
