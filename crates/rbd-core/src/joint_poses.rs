//! Every joint's pose at q, the first step of every recursion: the `jcalc` of all joints at
//! once, over the joint model of [`crate::joint`]. Writes `data.joint_poses`; allocates
//! nothing.

use crate::data::Data;
use crate::model::{JointKind, Model};
use crate::sincos::sin_cos_into;

/// Every body's placement in its parent's frame at joint positions `q` (length nq, rad or m),
/// into `data.joint_poses`: the sin and cos of all coordinates in one vectorised pass
/// ([`crate::sincos`]), then each joint's [`JointKind::pose`]. The first step of every
/// recursion (the `jcalc` of all joints at once); allocates nothing.
#[inline(always)]
pub(crate) fn update_joint_poses(model: &Model, data: &mut Data, q: &[f64]) {
    if model.is_free_flyer_over_unit_joints() {
        free_flyer_joint_poses(model, data, q);
    } else if model.has_multi_dof_joints() {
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

/// [`update_joint_poses`] for a free flyer carrying one-coordinate joints
/// ([`Model::is_free_flyer_over_unit_joints`]): the free flyer's pose, then the one-coordinate
/// loop over bodies 2.. with `idx_q(i) = i + 5` (no table read, no per-joint dispatch on block
/// kinds). The sin and cos of the free flyer's seven coordinates are not computed.
#[inline(always)]
fn free_flyer_joint_poses(model: &Model, data: &mut Data, q: &[f64]) {
    const FREE_FLYER_NQ: usize = 7;
    let nb = model.nbodies();
    let nq = nb + 5;
    debug_assert_eq!(nq, model.nq());
    let q = &q[..nq];
    let (sin, cos) = (&mut data.joint_sin[..nq], &mut data.joint_cos[..nq]);
    sin_cos_into(
        &q[FREE_FLYER_NQ..],
        &mut sin[FREE_FLYER_NQ..],
        &mut cos[FREE_FLYER_NQ..],
    );
    let (kinds, trees) = (&model.kinds[..nb], &model.joint_placements[..nb]);
    let poses = &mut data.joint_poses[..nb];
    let root = ..FREE_FLYER_NQ;
    poses[1] = JointKind::FreeFlyer.pose(&trees[1], &q[root], &sin[root], &cos[root]);
    for i in 2..nb {
        let kind = kinds[i].as_shape::<false>();
        let k = i + 5;
        poses[i] = kind.pose(&trees[i], &q[k..=k], &sin[k..=k], &cos[k..=k]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_free_flyer_path_equals_the_joint_block_path_bit_for_bit() {
        for (model, states) in crate::crba::tests::floating_models() {
            assert!(model.is_free_flyer_over_unit_joints(), "{}", model.name());
            let (mut fast, mut general) = (Data::new(&model), Data::new(&model));
            for q in &states {
                update_joint_poses(&model, &mut fast, q);
                joint_poses::<true>(&model, &mut general, q);
                assert_eq!(fast.joint_poses, general.joint_poses, "{}", model.name());
            }
        }
    }
}
