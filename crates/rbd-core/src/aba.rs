//! Articulated-body algorithm: forward dynamics q̈ = M⁻¹(τ − C q̇ − g) in O(n).
//! RBDA Table 7.1, body-frame form. Writes `data.ddq`; allocates nothing.

use crate::data::Data;
use crate::kinematics::{joint_motion, update_joint_poses, velocity_product};
use crate::model::Model;
use crate::spatial::Motion;

/// Joint accelerations (rad/s² or m/s²) produced by joint torques `tau` at state (`q`, `v`).
pub fn aba<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64], tau: &[f64]) -> &'d [f64] {
    debug_assert_eq!(q.len(), model.nv());
    debug_assert_eq!(v.len(), model.nv());
    debug_assert_eq!(tau.len(), model.nv());
    data.velocities[0] = Motion::ZERO;
    update_joint_poses(model, data, q);

    // forward pass: velocities, velocity-product accelerations, rigid inertias and bias forces
    for i in model.bodies() {
        let parent = model.parents[i];
        let pose = &data.joint_poses[i];
        let vi = pose.inv_act_motion(&data.velocities[parent]) + joint_motion(model, i, v[i - 1]);
        let inertia = &model.inertias[i];
        data.aba_bias_accelerations[i] = velocity_product(model, i, &vi, v[i - 1]);
        data.articulated_inertias[i] = inertia.to_matrix();
        data.bias_forces[i] = vi.cross_force(&inertia.mul_motion(&vi)).to_vector6();
        data.velocities[i] = vi;
    }

    // backward pass: articulated inertias and bias forces, each handed to the parent
    for i in model.bodies().rev() {
        // S selects one row/column: z of angular (revolute) or of linear (prismatic) motion
        let k = if model.kinds[i].is_rotational() { 5 } else { 2 };
        let u_vec = data.articulated_inertias[i].column(k).into_owned();
        let d = u_vec[k];
        let u = tau[i - 1] - data.bias_forces[i][k];
        data.aba_u[i] = u_vec;
        data.aba_d[i] = d;
        data.aba_torque[i] = u;
        let parent = model.parents[i];
        if parent != 0 {
            let c = data.aba_bias_accelerations[i].to_vector6();
            let ia = data.articulated_inertias[i] - u_vec * (u_vec.transpose() / d);
            let pa = data.bias_forces[i] + ia * c + u_vec * (u / d);
            let x = data.joint_poses[i].force_matrix();
            data.articulated_inertias[parent] += x * ia * x.transpose();
            data.bias_forces[parent] += x * pa;
        }
    }

    // forward pass: accelerations, the base accelerating at −g
    data.accelerations_gravity[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for i in model.bodies() {
        let parent = model.parents[i];
        let a_in = data.joint_poses[i].inv_act_motion(&data.accelerations_gravity[parent])
            + data.aba_bias_accelerations[i];
        let ddq = (data.aba_torque[i] - data.aba_u[i].dot(&a_in.to_vector6())) / data.aba_d[i];
        data.accelerations_gravity[i] = a_in + joint_motion(model, i, ddq);
        data.ddq[i - 1] = ddq;
    }
    &data.ddq
}
