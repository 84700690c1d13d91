//! Forward kinematics: body placements, and optionally velocities and accelerations.
//! RBDA §4.1 / Table 5.1 first pass. Writes `data.joint_poses`, `data.placements`
//! (and `data.velocities`, `data.accelerations`); allocates nothing. What each joint
//! contributes comes from the joint model ([`crate::joint`]).

use crate::data::{Data, check_inputs};
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::{Motion, Pose};

/// Column `k` of the motion subspace of body `body`'s joint in world coordinates, from the
/// placements of the last forward kinematics (see [`crate::JointKind::world_subspace_column`]):
/// column `idx_v(body) + k` of the spatial (World) Jacobian of any frame the joint supports.
#[inline]
pub fn world_motion_subspace(model: &Model, data: &Data, body: usize, k: usize) -> Motion {
    model
        .joint_kind(body)
        .world_subspace_column(&data.placements[body], k)
}

/// Placements of every body for joint positions `q` (length `nq`).
/// Panics if `data` or `q` does not fit `model` (see [`Data::fits`]).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    check_inputs("forward_kinematics", model, data, Some(q), &[]);
    placements(model, data, q);
}

dispatched! {
    /// The joint poses and the body placements at `q` (checked), compiled for the instruction
    /// set in use ([`crate::instruction_set`]).
    fn placements(model: &Model, data: &mut Data, q: &[f64]) = placements_of_shape;
}

#[inline(always)]
fn placements_of_shape(model: &Model, data: &mut Data, q: &[f64]) {
    update_joint_poses(model, data, q);
    // forward pass: compose each joint's motion onto its parent's placement
    for i in model.bodies() {
        data.placements[i] = data.placements[model.parents[i]].compose(&data.joint_poses[i]);
    }
}

/// Placements and body velocities (body frames) for `q` (length `nq`), `v` (length `nv`).
/// Panics if `data` or an input does not fit `model` (see [`Data::fits`]).
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    check_inputs(
        "forward_kinematics_velocity",
        model,
        data,
        Some(q),
        &[("v", v)],
    );
    placements_and_velocities(model, data, q, v);
}

dispatched! {
    /// The joint poses, body placements and velocities at (q, v) (checked), compiled for the
    /// instruction set in use ([`crate::instruction_set`]).
    fn placements_and_velocities(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) =
        placements_and_velocities_of_shape;
}

#[inline(always)]
fn placements_and_velocities_of_shape(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    update_joint_poses(model, data, q);
    if model.has_multi_dof_joints() {
        body_velocities::<true>(model, data, v);
    } else {
        body_velocities::<false>(model, data, v);
    }
}

/// The velocity pass of [`forward_kinematics_velocity`] for one model shape (see
/// [`Model::idx_v_as`]), after the joint poses.
#[inline(always)]
fn body_velocities<const MULTI: bool>(model: &Model, data: &mut Data, v: &[f64]) {
    let v = &v[..model.nv_as::<MULTI>()];
    // every per-body array cut to nb entries: indexing by a body i < nb needs no bounds check
    let nb = model.nbodies();
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let joint_poses = &data.joint_poses[..nb];
    let placements = &mut data.placements[..nb];
    let velocities = &mut data.velocities[..nb];
    // forward pass: v_i = ⁱX_λ v_λ + S_i q̇_i
    for i in 1..nb {
        let parent = parents[i];
        let kind = kinds[i].as_shape::<MULTI>();
        let vj = &v[model.idx_v_as::<MULTI>(i)..][..kind.nv_as::<MULTI>()];
        let pose = &joint_poses[i];
        placements[i] = placements[parent].compose(pose);
        let mut vi = pose.inv_act_motion(&velocities[parent]);
        kind.add_motion(&mut vi, vj);
        velocities[i] = vi;
    }
}

/// Placements, body velocities and body accelerations (body frames, gravity not included) for
/// `q` (length `nq`), `v`, `a` (length `nv`). Panics if `data` or an input does not fit
/// `model` (see [`Data::fits`]).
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
        Some(q),
        &[("v", v), ("a", a)],
    );
    forward_kinematics_velocity(model, data, q, v);
    let (v, a) = (&v[..model.nv()], &a[..model.nv()]);
    data.accelerations[0] = Motion::ZERO;
    // forward pass: a_i = ⁱX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i
    for i in model.bodies() {
        let parent = model.parents[i];
        let kind = model.kinds[i];
        let dofs = model.idx_v(i)..model.idx_v(i) + kind.nv();
        let mut ai = data.joint_poses[i].inv_act_motion(&data.accelerations[parent]);
        kind.add_motion(&mut ai, &a[dofs.clone()]);
        ai += kind.velocity_product(&data.velocities[i], &v[dofs]);
        data.accelerations[i] = ai;
    }
}

/// World placement `world_M_frame` of frame `frame` (an index into [`Model::frames`]), from the
/// body placements of the last forward-kinematics call. Panics if `frame` is out of range or
/// `data` was built for another model (see [`Data::fits`]).
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Pose {
    check_inputs("frame_placement", model, data, None, &[]);
    assert!(
        frame < model.frames.len(),
        "frame_placement: frame index {frame} out of range; model '{}' has {} frames",
        model.name,
        model.frames.len()
    );
    let f = &model.frames[frame];
    data.placements[f.body].compose(&f.placement)
}
