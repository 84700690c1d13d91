//! Forward kinematics, a frame's placement and its Jacobian on N states at once: the lane form
//! of `rbd_core::forward_kinematics` and `frame_placement` and of
//! `rbd_jacobian::frame_jacobian` for models whose joints all have one coordinate, operation for
//! operation (see [`super::algebra`]). Reads `lanes.q`; writes `lanes.placements` and
//! `lanes.jacobian` (6 × nv, row-major); allocates nothing.

use rbd_core::{JointKind, Model};
use rbd_jacobian::ReferenceFrame;

use super::LaneData;
use super::algebra::{L, LMotion, LPose, V3};
use super::joint_poses;

/// Every body's placement in the world, `⁰M_i = ⁰M_λ ᵏM_i`, into `lanes.placements` (the base
/// stays the identity).
#[inline(always)]
pub(crate) fn forward_kinematics<const N: usize>(model: &Model, lanes: &mut LaneData<N>) {
    joint_poses::update(model, lanes);
    // forward pass: compose each joint's motion onto its parent's placement
    for i in model.bodies() {
        lanes.placements[i] = lanes.placements[model.parent(i)].compose(&lanes.poses[i]);
    }
}

/// The world placement of `frame` after [`forward_kinematics`] (`rbd_core::frame_placement`).
#[inline(always)]
pub(crate) fn frame_placement<const N: usize>(
    model: &Model,
    lanes: &LaneData<N>,
    frame: usize,
) -> LPose<N> {
    let f = &model.frames()[frame];
    lanes.placements[f.body].compose(&lanes.frames[frame])
}

/// The Jacobian of `frame` in `reference` after [`forward_kinematics`], into `lanes.jacobian`
/// (`rbd_jacobian::frame_jacobian`): column `i − 1` of each supporting joint is its world
/// motion axis `ˢS_i` re-expressed in `reference`, the other columns zero.
#[inline(always)]
pub(crate) fn frame_jacobian<const N: usize>(
    model: &Model,
    lanes: &mut LaneData<N>,
    frame: usize,
    reference: ReferenceFrame,
) {
    let nv = model.nv();
    let world_m_frame = frame_placement(model, lanes, frame);
    let jacobian = &mut lanes.jacobian[..6 * nv];
    let body = model.frames()[frame].body;
    if model.support_nv(body) < nv {
        jacobian.fill(L::zero());
    }
    // walk from the frame's body to the base: each supporting joint contributes ⁰X_i S_i
    let mut i = body;
    while i > 0 {
        let kind = model.joint_kind(i);
        let column = match reference {
            ReferenceFrame::LocalWorldAligned => {
                frame_subspace_column(kind, &lanes.placements[i], &world_m_frame.translation)
            }
            _ => express(
                &world_subspace_column(kind, &lanes.placements[i]),
                reference,
                &world_m_frame,
            ),
        };
        let dof = model.idx_v(i);
        let (linear, angular) = (&column.linear, &column.angular);
        for (r, x) in [
            linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
        ]
        .into_iter()
        .enumerate()
        {
            jacobian[r * nv + dof] = x;
        }
        i = model.parent(i);
    }
}

/// `JointKind::world_subspace_column` of a one-coordinate joint: `(p × z, z)` for a revolute
/// joint, `(z, 0)` for a prismatic one, with `z` the body's third axis and `p` its origin.
#[inline(always)]
fn world_subspace_column<const N: usize>(kind: JointKind, world_m_body: &LPose<N>) -> LMotion<N> {
    let z = world_m_body.rotation.column(2);
    match kind {
        JointKind::Prismatic => LMotion::new(z, V3::zero()),
        _ => LMotion::new(world_m_body.translation.cross(&z), z),
    }
}

/// `JointKind::frame_subspace_column`: `(z × (point − p), z)` for a revolute joint, `(z, 0)`
/// for a prismatic one.
#[inline(always)]
fn frame_subspace_column<const N: usize>(
    kind: JointKind,
    world_m_body: &LPose<N>,
    point: &V3<N>,
) -> LMotion<N> {
    let z = world_m_body.rotation.column(2);
    match kind {
        JointKind::Prismatic => LMotion::new(z, V3::zero()),
        _ => LMotion::new(z.cross(&(*point - world_m_body.translation)), z),
    }
}

/// `rbd_jacobian`'s `express`: a world motion (at the world origin) in `reference` for a frame
/// at `world_m_frame`.
#[inline(always)]
fn express<const N: usize>(
    world: &LMotion<N>,
    reference: ReferenceFrame,
    world_m_frame: &LPose<N>,
) -> LMotion<N> {
    match reference {
        ReferenceFrame::World => *world,
        ReferenceFrame::LocalWorldAligned => LMotion::new(
            world.linear + world.angular.cross(&world_m_frame.translation),
            world.angular,
        ),
        ReferenceFrame::Local => world_m_frame.inv_act_motion(world),
    }
}
