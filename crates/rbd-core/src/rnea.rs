//! Recursive Newton–Euler inverse dynamics: τ = M(q) q̈ + C(q, q̇) q̇ + g(q).
//! RBDA Table 5.1, body-frame form. Writes `data.tau` (or `data.nle`, `data.gravity_torque`);
//! allocates nothing.

use crate::data::{Data, check_inputs};
use crate::external_force::{check_forces, joint_force_in_body};
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::{Force, Motion};

/// Joint torques (N·m or N) that give accelerations `a` at state (`q`, `v`); all of length `nv`.
/// They include the rotors' `armature · a` ([`Model::armature`]).
pub fn rnea<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64], a: &[f64]) -> &'d [f64] {
    check_inputs("rnea", model, data, Some(q), &[("v", v), ("a", a)]);
    newton_euler(model, data, Some(q), Some(v), Some(a), None);
    &data.tau
}

/// [`rnea()`] with external forces: the joint torques (N·m or N) that give accelerations `a`
/// at state (`q`, `v`) while `fext[j]` acts on the body joint `j` moves (one per joint of
/// [`Model::joints`], no entry for the fixed base): `τ = M a + N − Σ_j J_jᵀ fext[j]`, with
/// `J_j` the Jacobian of joint `j`'s frame in its own axes. Each force is `[f; n]` (N, N·m,
/// the moment about the joint frame's origin), expressed in the URDF joint frame (Pinocchio's
/// `fext` convention, see [`Model::joint_frame`]); [`crate::external_force`] builds them from
/// world-frame forces. Writes `data.tau`. Panics if `fext` has not one entry per joint.
pub fn rnea_with_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[Force],
) -> &'d [f64] {
    check_inputs(
        "rnea_with_forces",
        model,
        data,
        Some(q),
        &[("v", v), ("a", a)],
    );
    check_forces("rnea_with_forces", model, fext);
    newton_euler(model, data, Some(q), Some(v), Some(a), Some(fext));
    &data.tau
}

/// Nonlinear effects `C(q, q̇) q̇ + g(q)` (the paper's N): RNEA at q̈ = 0. Writes `data.nle`.
pub fn nonlinear_effects<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64]) -> &'d [f64] {
    check_inputs("nonlinear_effects", model, data, Some(q), &[("v", v)]);
    newton_euler(model, data, Some(q), Some(v), None, None);
    data.nle.copy_from_slice(&data.tau);
    &data.nle
}

/// [`nonlinear_effects`] with external forces (as in [`rnea_with_forces`]):
/// `C(q, q̇) q̇ + g(q) − Σ_j J_jᵀ fext[j]`, the torque that holds the robot at q̈ = 0 against
/// gravity, the velocity terms and the external forces. Writes `data.nle`. Panics if `fext`
/// has not one entry per joint.
pub fn nonlinear_effects_with_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    fext: &[Force],
) -> &'d [f64] {
    check_inputs(
        "nonlinear_effects_with_forces",
        model,
        data,
        Some(q),
        &[("v", v)],
    );
    check_forces("nonlinear_effects_with_forces", model, fext);
    newton_euler(model, data, Some(q), Some(v), None, Some(fext));
    data.nle.copy_from_slice(&data.tau);
    &data.nle
}

/// Gravity torques `g(q)`: RNEA at q̇ = q̈ = 0. Writes `data.gravity_torque`.
pub fn gravity_torque<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d [f64] {
    check_inputs("gravity_torque", model, data, Some(q), &[]);
    newton_euler(model, data, Some(q), None, None, None);
    data.gravity_torque.copy_from_slice(&data.tau);
    &data.gravity_torque
}

dispatched! {
    /// RNEA into `data.tau`; `None` stands for a zero velocity or acceleration vector, or for
    /// no external force, and `q = None` for joint poses already in `data.joint_poses` (a
    /// [`crate::StateKinematics`] of this state holds them). The callers checked the inputs
    /// ([`check_inputs`], [`check_forces`]). Compiled for the instruction set in use
    /// ([`crate::instruction_set`]).
    pub(crate) fn newton_euler(
        model: &Model,
        data: &mut Data,
        q: Option<&[f64]>,
        v: Option<&[f64]>,
        a: Option<&[f64]>,
        fext: Option<&[Force]>,
    ) = newton_euler_of_shape;
}

/// [`newton_euler`] for the model's shape.
#[inline(always)]
fn newton_euler_of_shape(
    model: &Model,
    data: &mut Data,
    q: Option<&[f64]>,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    fext: Option<&[Force]>,
) {
    // compiled once per model shape and with or without forces, so that the loops without
    // forces stay what they were before forces existed (a run-time test per body cost the
    // Panda arm's RNEA 3 % of its instructions)
    match (model.has_multi_dof_joints(), fext.is_some()) {
        (true, true) => newton_euler_as::<true, true>(model, data, q, v, a, fext),
        (true, false) => newton_euler_as::<true, false>(model, data, q, v, a, None),
        (false, true) => newton_euler_as::<false, true>(model, data, q, v, a, fext),
        (false, false) => newton_euler_as::<false, false>(model, data, q, v, a, None),
    }
}

/// [`newton_euler`] for one model shape (see [`Model::idx_v_as`]), with external forces
/// (`FORCES`, `fext` is `Some`) or without.
#[inline(always)]
fn newton_euler_as<const MULTI: bool, const FORCES: bool>(
    model: &Model,
    data: &mut Data,
    q: Option<&[f64]>,
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    fext: Option<&[Force]>,
) {
    let nb = model.nbodies();
    // Every per-body array sliced to exactly nb entries: indexing by i < nb needs no check.
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let inertias = &model.inertias[..nb];
    if let Some(q) = q {
        update_joint_poses(model, data, q);
    }
    let nv = model.nv_as::<MULTI>();
    let v = v.map(|v| &v[..nv]);
    let a = a.map(|a| &a[..nv]);
    let fext = fext.map(|f| &f[..nb - 1]);
    let velocities = &mut data.velocities[..nb];
    let accelerations = &mut data.accelerations_gravity[..nb];
    let forces = &mut data.forces[..nb];
    let joint_poses = &data.joint_poses[..nb];
    let tau = &mut data.tau[..nv];

    // The base accelerates upwards at −g: gravity then acts on every body for free.
    velocities[0] = Motion::ZERO;
    accelerations[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());

    // forward pass: body velocities, accelerations and the net force each body needs. The
    // velocity and acceleration of body i − 1 stay in registers for body i, the parent of
    // every body of a chain: read back from memory, each step of the chain waited for the
    // previous step's stores.
    let mut previous = (velocities[0], accelerations[0]);
    for i in 1..nb {
        let parent = parents[i];
        let kind = kinds[i].as_shape::<MULTI>();
        // this joint's velocity coordinates
        let start = model.idx_v_as::<MULTI>(i);
        let dofs = start..start + kind.nv_as::<MULTI>();
        let pose = &joint_poses[i];
        // body 1 hangs from the resting base: v₁ = S q̇ and v₁ × S q̇ = 0, and of the base's
        // acceleration (−g, 0) only the rotated −g remains (parent(1) = 0 always)
        let (mut vi, mut ai) = if i == 1 {
            let minus_g = accelerations[0].linear;
            (
                Motion::ZERO,
                Motion::new(
                    pose.rotation.transpose() * minus_g,
                    nalgebra::Vector3::zeros(),
                ),
            )
        } else {
            let (v_parent, a_parent) = if parent == i - 1 {
                previous
            } else {
                (velocities[parent], accelerations[parent])
            };
            (
                pose.inv_act_motion(&v_parent),
                pose.inv_act_motion(&a_parent),
            )
        };
        if let Some(v) = v {
            let vj = &v[dofs.clone()];
            if i == 1 {
                vi = kind.motion(vj);
            } else {
                kind.add_motion(&mut vi, vj);
                ai += kind.velocity_product(&vi, vj);
            }
        }
        if let Some(a) = a {
            kind.add_motion(&mut ai, &a[dofs]);
        }
        let inertia = &inertias[i];
        let mut fi = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        // an external force on the body supplies part of what the joint would (f_i −= f_ext,i)
        if FORCES && let Some(fext) = fext {
            fi = fi - joint_force_in_body(model, i, &fext[i - 1]);
        }
        forces[i] = fi;
        velocities[i] = vi;
        accelerations[i] = ai;
        previous = (vi, ai);
    }

    // backward pass: project forces onto joint axes, pass the rest to the parent. The force
    // body i + 1 passes to its parent i (a chain's every step) is carried in registers and
    // added when i's turn comes, the last of i's children as before: the same sums in the
    // same order, without the chain waiting on each store to forces[parent].
    let mut carried: Option<Force> = None;
    for i in (1..nb).rev() {
        let parent = parents[i];
        let kind = kinds[i].as_shape::<MULTI>();
        let mut fi = forces[i];
        if let Some(from_child) = carried.take() {
            fi += from_child;
            forces[i] = fi;
        }
        for r in 0..kind.nv_as::<MULTI>() {
            tau[model.idx_v_as::<MULTI>(i) + r] = kind.project_row(&fi, r);
        }
        if parent != 0 {
            let moved = joint_poses[i].act_force(&fi);
            if parent == i - 1 {
                carried = Some(moved);
            } else {
                forces[parent] += moved;
            }
        }
    }
    // the rotors' torque armature · q̈ (Model::armature: M's diagonal term), when there are rotors
    if let Some(a) = a
        && model.has_armature()
    {
        for ((t, armature), a) in tau.iter_mut().zip(&model.armature[..nv]).zip(a) {
            *t += armature * a;
        }
    }
}
