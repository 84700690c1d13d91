//! Articulated-body algorithm: forward dynamics q̈ = M⁻¹(τ − C q̇ − g) in O(n).
//! RBDA Table 7.1, body-frame form: one-DOF joints with scalar pivots, joints of several
//! coordinates (planar, free flyer, anywhere in the tree) with an nv×nv pivot block
//! ([`crate::joint_block`]). Writes `data.ddq`; allocates nothing.

use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::external_force::{check_forces, joint_force_in_body};
use crate::joint_block;
use crate::joint_poses::update_joint_poses;
use crate::model::{Model, no_inertia};
use crate::spatial::{Force, Motion};

/// Joint accelerations (rad/s² or m/s²) produced by joint torques `tau` (N·m or N) at state
/// (`q`, `v`); all of length `nv`.
///
/// Fails with [`DynamicsError::NoInertia`], naming the joint, when the bodies a joint moves
/// have no inertia along its motion (M singular). Panics if `data` or an input does not fit
/// `model` (see [`Data::fits`]).
pub fn aba<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'d [f64], DynamicsError> {
    check_inputs("aba", model, data, Some(q), &[("v", v), ("tau", tau)]);
    forward_dynamics(model, data, q, v, tau, None)
}

/// [`aba()`] with external forces: the joint accelerations produced by joint torques `tau`
/// while `fext[j]` acts on the body joint `j` moves (one per joint of [`Model::joints`], no
/// entry for the fixed base), `q̈ = M⁻¹(τ − N + Σ_j J_jᵀ fext[j])`; the inverse of
/// [`crate::rnea::rnea_with_forces`] with the same forces. Each force is `[f; n]` (N, N·m) in
/// the URDF joint frame, as there. Errors as [`aba()`]; panics if `fext` has not one entry per
/// joint.
pub fn aba_with_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> Result<&'d [f64], DynamicsError> {
    check_inputs(
        "aba_with_forces",
        model,
        data,
        Some(q),
        &[("v", v), ("tau", tau)],
    );
    check_forces("aba_with_forces", model, fext);
    forward_dynamics(model, data, q, v, tau, Some(fext))
}

/// ABA for either model shape, with or without external forces; the inputs are checked.
fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) -> Result<&'d [f64], DynamicsError> {
    if model.has_multi_dof_joints() {
        articulated_body::<true>(model, data, q, v, tau, fext)?;
    } else {
        articulated_body::<false>(model, data, q, v, tau, fext)?;
    }
    Ok(&data.ddq)
}

/// [`aba()`] for one model shape (see [`Model::idx_v_as`]); the inputs are checked.
#[inline(always)]
fn articulated_body<const MULTI: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) -> Result<(), DynamicsError> {
    data.velocities[0] = Motion::ZERO;
    update_joint_poses(model, data, q);
    let nv = model.nv_as::<MULTI>();
    let (v, tau) = (&v[..nv], &tau[..nv]);

    // forward pass: velocities, velocity-product accelerations, rigid inertias and bias forces
    for i in model.bodies() {
        let parent = model.parents[i];
        let kind = model.kinds[i].as_shape::<MULTI>();
        let start = model.idx_v_as::<MULTI>(i);
        let vj = &v[start..start + kind.nv_as::<MULTI>()];
        let pose = &data.joint_poses[i];
        let vi = pose.inv_act_motion(&data.velocities[parent]) + kind.motion(vj);
        let inertia = &model.inertias[i];
        data.aba_bias_accelerations[i] = kind.velocity_product(&vi, vj);
        data.articulated_inertias[i] = inertia.to_matrix();
        let mut bias = vi.cross_force(&inertia.mul_motion(&vi));
        // an external force on the body offsets its bias force (pᴬ_i = v × I v − f_ext,i)
        if let Some(fext) = fext {
            bias = bias - joint_force_in_body(model, i, &fext[i - 1]);
        }
        data.bias_forces[i] = bias.to_vector6();
        data.velocities[i] = vi;
    }

    // backward pass: articulated inertias and bias forces, each handed to the parent
    for i in model.bodies().rev() {
        let kind = model.kinds[i].as_shape::<MULTI>();
        if MULTI && !kind.is_unit() {
            block_backward(model, data, i, tau)?;
            continue;
        }
        // S = e_k selects one row/column (JointKind::subspace_rows): U = Iᴬ S is column k and
        // D = Sᵀ Iᴬ S its k-th entry.
        let k = kind.subspace_row(0);
        let u_vec = data.articulated_inertias[i].column(k).into_owned();
        // the rotor (Model::armature) is joint-space inertia: τ = Sᵀ f + armature q̈, so it adds
        // to the pivot D and not to U = Iᴬ S (the parent sees it only through 1/D)
        let d = u_vec[k] + model.armature[model.idx_v_as::<MULTI>(i)];
        if d <= data.aba_singular_pivot {
            return Err(no_inertia(model, i, d));
        }
        let u = tau[model.idx_v_as::<MULTI>(i)] - data.bias_forces[i][k];
        data.aba_u[i] = u_vec;
        data.aba_d[i] = d;
        data.aba_torque[i] = u;
        let parent = model.parents[i];
        if parent != 0 {
            let c = data.aba_bias_accelerations[i].to_vector6();
            let ia = data.articulated_inertias[i] - u_vec * (u_vec.transpose() / d);
            let pa = data.bias_forces[i] + ia * c + u_vec * (u / d);
            let pose = &data.joint_poses[i];
            data.articulated_inertias[parent] += pose.act_inertia_matrix(&ia);
            data.bias_forces[parent] += pose.act_force(&Force::from_vector6(&pa)).to_vector6();
        }
    }

    // forward pass: accelerations, the base accelerating at −g
    data.accelerations_gravity[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    let ddq_out = &mut data.ddq[..nv];
    for i in model.bodies() {
        let parent = model.parents[i];
        let a_in = data.joint_poses[i].inv_act_motion(&data.accelerations_gravity[parent])
            + data.aba_bias_accelerations[i];
        let kind = model.kinds[i].as_shape::<MULTI>();
        if MULTI && !kind.is_unit() {
            // a joint block: q̈ = D⁻¹ (u − Uᵀ a), then a += S q̈
            let a = a_in.to_vector6();
            let ddq = data.aba_block_inverse[i]
                * (data.aba_block_torque[i] - data.aba_block_u[i].tr_mul(&a));
            ddq_out[model.idx_v(i)..][..kind.nv()].copy_from_slice(&ddq.as_slice()[..kind.nv()]);
            let a = a + joint_block::expand(kind, &ddq);
            data.accelerations_gravity[i] = Motion::from_vector6(&a);
            continue;
        }
        let ddq = (data.aba_torque[i] - data.aba_u[i].dot(&a_in.to_vector6())) / data.aba_d[i];
        data.accelerations_gravity[i] = a_in + kind.motion(&[ddq]);
        ddq_out[model.idx_v_as::<MULTI>(i)] = ddq;
    }
    Ok(())
}

/// The backward step of a joint block (body `i`, a joint of nv > 1 coordinates): `U = Iᴬ S`,
/// `D = Sᵀ Iᴬ S + diag(armature)` (nv×nv, inverted by Cholesky), `u = τ − Sᵀ pᴬ`, kept per body
/// in `data.aba_block_*`; the parent receives `Iᴬ − U D⁻¹ Uᵀ` and `pᴬ + Iᵃ c + U D⁻¹ u`.
fn block_backward(
    model: &Model,
    data: &mut Data,
    i: usize,
    tau: &[f64],
) -> Result<(), DynamicsError> {
    let kind = model.kinds[i];
    let dofs = model.idx_v(i)..model.idx_v(i) + kind.nv();
    let inertia = data.articulated_inertias[i];
    let d_inv = joint_block::inverse(
        kind,
        &inertia,
        &model.armature[dofs.clone()],
        data.aba_singular_pivot,
    )
    .map_err(|pivot| no_inertia(model, i, pivot))?;
    let u_block = joint_block::columns(kind, &inertia);
    let mut u = -joint_block::select(kind, &data.bias_forces[i]);
    for (k, t) in tau[dofs].iter().enumerate() {
        u[k] += t;
    }
    data.aba_block_u[i] = u_block;
    data.aba_block_inverse[i] = d_inv;
    data.aba_block_torque[i] = u;
    let parent = model.parents[i];
    if parent != 0 {
        let c = data.aba_bias_accelerations[i].to_vector6();
        let u_d_inv = u_block * d_inv;
        let ia = inertia - u_d_inv * u_block.transpose();
        let pa = data.bias_forces[i] + ia * c + u_d_inv * u;
        let pose = &data.joint_poses[i];
        data.articulated_inertias[parent] += pose.act_inertia_matrix(&ia);
        data.bias_forces[parent] += pose.act_force(&Force::from_vector6(&pa)).to_vector6();
    }
    Ok(())
}
