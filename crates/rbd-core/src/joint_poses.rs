//! Every joint's pose at q, the first step of every recursion: the `jcalc` of all joints at
//! once, over the joint model of [`crate::joint`]. Writes `data.joint_poses`; allocates
//! nothing.

use crate::data::Data;
use crate::model::Model;
use crate::sincos::sin_cos_into;

/// Every body's placement in its parent's frame at joint positions `q` (length nq, rad or m),
/// into `data.joint_poses`: the sin and cos of all coordinates in one vectorised pass
/// ([`crate::sincos`]), then each joint's [`JointKind::pose`]. The first step of every
/// recursion (the `jcalc` of all joints at once); allocates nothing.
pub(crate) fn update_joint_poses(model: &Model, data: &mut Data, q: &[f64]) {
    if model.has_multi_dof_joints() {
        joint_poses::<true>(model, data, q);
    } else {
        joint_poses::<false>(model, data, q);
    }
}

/// [`update_joint_poses`] for one model shape (see [`Model::idx_v_as`]).
#[inline(always)]
fn joint_poses<const MULTI: bool>(model: &Model, data: &mut Data, q: &[f64]) {
    let nb = model.nbodies();
    // on a fixed base nq = nv, written from the body count (the loop's indices need no check)
    let nq = if MULTI {
        model.nq()
    } else {
        model.nv_as::<false>()
    };
    let q = &q[..nq];
    let (sin, cos) = (&mut data.joint_sin[..nq], &mut data.joint_cos[..nq]);
    sin_cos_into(q, sin, cos);
    let (kinds, trees) = (&model.kinds[..nb], &model.joint_placements[..nb]);
    let poses = &mut data.joint_poses[..nb];
    for i in 1..nb {
        let kind = kinds[i].as_shape::<MULTI>();
        let start = model.idx_q_as::<MULTI>(i);
        let range = start..start + kind.nq_as::<MULTI>();
        poses[i] = kind.pose(
            &trees[i],
            &q[range.clone()],
            &sin[range.clone()],
            &cos[range],
        );
    }
}
