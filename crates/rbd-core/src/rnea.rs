//! Recursive Newton–Euler inverse dynamics: τ = M(q) q̈ + C(q, q̇) q̇ + g(q).
//! RBDA Table 5.1, body-frame form. Writes `data.tau` (or `data.nle`, `data.gravity_torque`);
//! allocates nothing.

use crate::data::Data;
use crate::kinematics::{joint_motion, joint_pose, project, velocity_product};
use crate::model::Model;
use crate::spatial::Motion;

/// Joint torques (N·m or N) that give accelerations `a` at state (`q`, `v`); all of length `nv`.
pub fn rnea<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64], a: &[f64]) -> &'d [f64] {
    newton_euler(model, data, q, Some(v), Some(a));
    &data.tau
}

/// Nonlinear effects `C(q, q̇) q̇ + g(q)` (the paper's N): RNEA at q̈ = 0. Writes `data.nle`.
pub fn nonlinear_effects<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64]) -> &'d [f64] {
    newton_euler(model, data, q, Some(v), None);
    data.nle.copy_from_slice(&data.tau);
    &data.nle
}

/// Gravity torques `g(q)`: RNEA at q̇ = q̈ = 0. Writes `data.gravity_torque`.
pub fn gravity_torque<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d [f64] {
    newton_euler(model, data, q, None, None);
    data.gravity_torque.copy_from_slice(&data.tau);
    &data.gravity_torque
}

/// RNEA into `data.tau`; `None` stands for a zero velocity or acceleration vector.
fn newton_euler(model: &Model, data: &mut Data, q: &[f64], v: Option<&[f64]>, a: Option<&[f64]>) {
    debug_assert_eq!(q.len(), model.nv());
    // The base accelerates upwards at −g: gravity then acts on every body for free.
    data.velocities[0] = Motion::ZERO;
    data.accelerations_gravity[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());

    // forward pass: body velocities, accelerations and the net force each body needs
    for i in model.bodies() {
        let parent = model.parents[i];
        let pose = joint_pose(model, i, q[i - 1]);
        let mut vi = pose.inv_act_motion(&data.velocities[parent]);
        let mut ai = pose.inv_act_motion(&data.accelerations_gravity[parent]);
        if let Some(v) = v {
            vi += joint_motion(model, i, v[i - 1]);
            ai += velocity_product(model, i, &vi, v[i - 1]);
        }
        if let Some(a) = a {
            ai += joint_motion(model, i, a[i - 1]);
        }
        let inertia = &model.inertias[i];
        data.forces[i] = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        data.velocities[i] = vi;
        data.accelerations_gravity[i] = ai;
        data.joint_poses[i] = pose;
    }

    // backward pass: project forces onto joint axes, pass the rest to the parent
    for i in model.bodies().rev() {
        let parent = model.parents[i];
        data.tau[i - 1] = project(model, i, &data.forces[i]);
        if parent != 0 {
            let f = data.joint_poses[i].act_force(&data.forces[i]);
            data.forces[parent] += f;
        }
    }
}
