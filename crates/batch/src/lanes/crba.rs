//! Composite rigid-body algorithm on N states at once (RBDA Table 6.2, body-frame form): the
//! lane form of `rbd_core::crba` for models whose joints all have one coordinate, operation for
//! operation (see [`super::algebra`]): the same composite-inertia transform
//! (`Inertia::transformed_by`), the same walk of `F = Iᶜⱼ Sⱼ` up to the root with the last
//! ancestor's row read from the moved force directly (`JointKind::project_moved_row`), the
//! same symmetric writes and the rotor inertias added to the diagonal last. Reads `lanes.q`;
//! writes `lanes.mass` (nv × nv, row-major, full); allocates nothing.

use rbd_core::{JointKind, Model};

use super::LaneData;
use super::algebra::{L, LForce, LInertia, LPose, V3};
use super::joint_poses;

/// `I S` of a one-coordinate joint (`JointKind::inertia_column`): for a revolute joint
/// `[−h_y, h_x, 0; third column of I]`, for a prismatic one `[0, 0, m; h_y, −h_x, 0]`.
#[inline(always)]
fn inertia_column<const N: usize>(kind: JointKind, inertia: &LInertia<N>) -> LForce<N> {
    let h = &inertia.first_moment;
    match kind {
        JointKind::Prismatic => LForce::new(
            V3::new(L::zero(), L::zero(), inertia.mass),
            V3::new(h.y, -h.x, L::zero()),
        ),
        _ => LForce::new(V3::new(-h.y, h.x, L::zero()), inertia.rotational.column(2)),
    }
}

/// `Sᵀ f` of a one-coordinate joint (`JointKind::project_row`).
#[inline(always)]
fn project<const N: usize>(kind: JointKind, f: &LForce<N>) -> L<N> {
    match kind {
        JointKind::Prismatic => f.linear.z,
        _ => f.angular.z,
    }
}

/// `Sᵀ (X f)` with `X = pose.act_force`, without the components it does not read
/// (`JointKind::project_moved_row`): `(R a + p × R l)_z` for a revolute joint, `(R l)_z` for a
/// prismatic one.
#[inline(always)]
fn project_moved<const N: usize>(kind: JointKind, pose: &LPose<N>, f: &LForce<N>) -> L<N> {
    let r = &pose.rotation.m;
    let (l, a) = (&f.linear, &f.angular);
    match kind {
        JointKind::Prismatic => r[2][0] * l.x + r[2][1] * l.y + r[2][2] * l.z,
        _ => {
            let rl_x = r[0][0] * l.x + r[0][1] * l.y + r[0][2] * l.z;
            let rl_y = r[1][0] * l.x + r[1][1] * l.y + r[1][2] * l.z;
            let p = &pose.translation;
            (r[2][0] * a.x + r[2][1] * a.y + r[2][2] * a.z) + (p.x * rl_y - p.y * rl_x)
        }
    }
}

/// M(q) into `lanes.mass` for every lane.
#[inline(always)]
pub(crate) fn crba<const N: usize>(model: &Model, lanes: &mut LaneData<N>) {
    let (nb, nv) = (model.nbodies(), model.nv());
    // forward pass: joint placements; each composite inertia starts as the body's own
    joint_poses::update(model, lanes);
    lanes.composite[..nb].copy_from_slice(&lanes.inertias[..nb]);
    let mass = &mut lanes.mass[..nv * nv];
    // pairs of bodies on different branches of a tree couple through nothing
    mass.fill(L::zero());
    let poses = &lanes.poses[..nb];

    // backward pass: accumulate composite inertias; F = Iᶜⱼ Sⱼ walks up to fill j's column
    for j in model.bodies().rev() {
        let kind_j = model.joint_kind(j);
        let column = model.idx_v(j);
        let mut force = inertia_column(kind_j, &lanes.composite[j]);
        // M[row of ancestor i, column] = Sᵢᵀ F, and its mirror
        let mut write = |row: usize, m_ij: L<N>| {
            mass[row * nv + column] = m_ij;
            mass[column * nv + row] = m_ij;
        };
        let (mut i, mut kind_i) = (j, kind_j);
        loop {
            write(model.idx_v(i), project(kind_i, &force));
            let parent = model.parent(i);
            if parent == 0 {
                break;
            }
            kind_i = model.joint_kind(parent);
            // the last ancestor reads its row of the moved force: project it directly
            if model.parent(parent) == 0 {
                write(
                    model.idx_v(parent),
                    project_moved(kind_i, &poses[i], &force),
                );
                break;
            }
            force = poses[i].act_force(&force);
            i = parent;
        }
        let parent = model.parent(j);
        if parent != 0 {
            let child = lanes.composite[j].transformed_by(&poses[j]);
            lanes.composite[parent].add_assign(&child);
        }
    }
    // the rotors' inertia seen through their gearboxes sits on the diagonal (added even when
    // zero, as the scalar call: −0 + 0 is +0)
    for k in 0..nv {
        mass[k * nv + k] += lanes.armature[k];
    }
}
