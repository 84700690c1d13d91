//! Articulated-body forward dynamics on N states at once (RBDA Table 7.1, body-frame form):
//! the lane form of `rbd_core::aba` for models whose joints all have one coordinate (scalar
//! pivots), operation for operation (see [`super::algebra`]). Reads `lanes.q`, `lanes.v`,
//! `lanes.tau`; writes `lanes.ddq`; allocates nothing.

use rbd_core::Model;

use super::LaneData;
use super::algebra::{L, LForce, LMotion, M6, V3};
use super::joint_poses;
use super::rnea::{joint_motion, velocity_product};

/// ABA into `lanes.ddq` for every lane. `Err(())` when a pivot `D` of some lane is at or below
/// `singular` (`Data::aba_singular_pivot`): the caller then evaluates that group state by
/// state, so that the scalar call names the state and the joint.
#[inline(always)]
pub(crate) fn aba<const N: usize>(
    model: &Model,
    lanes: &mut LaneData<N>,
    singular: f64,
) -> Result<(), ()> {
    lanes.velocities[0] = LMotion::zero();
    joint_poses::update(model, lanes);

    // forward pass: velocities, velocity-product accelerations, rigid inertias and bias forces
    for i in model.bodies() {
        let parent = model.parent(i);
        let kind = model.joint_kind(i);
        let vj = lanes.v[model.idx_v(i)];
        let vi = lanes.poses[i].inv_act_motion(&lanes.velocities[parent]) + joint_motion(kind, vj);
        lanes.bias_accelerations[i] = velocity_product(kind, &vi, vj);
        lanes.articulated[i] = M6::from_inertia(&lanes.inertias[i]);
        let bias = vi.cross_force(&lanes.inertias[i].mul_motion(&vi));
        lanes.bias_forces[i] = bias.to_v6();
        lanes.velocities[i] = vi;
    }

    // backward pass: articulated inertias and bias forces, each handed to the parent
    let singular = L::<N>::splat(singular);
    for i in model.bodies().rev() {
        let kind = model.joint_kind(i);
        let dof = model.idx_v(i);
        // S = e_k selects one row/column: U = Iᴬ S is column k and D = Sᵀ Iᴬ S its k-th entry
        let k = kind.subspace_row(0);
        let u_vec = lanes.articulated[i].column(k);
        // the rotor's inertia adds to the pivot D and not to U = Iᴬ S
        let d = u_vec.0[k] + lanes.armature[dof];
        // (a NaN pivot passes, as in the scalar call)
        if (0..N).any(|l| d.0[l] <= singular.0[l]) {
            return Err(());
        }
        let u = lanes.tau[dof] - lanes.bias_forces[i].0[k];
        lanes.aba_u[i] = u_vec;
        lanes.aba_d[i] = d;
        lanes.aba_torque[i] = u;
        let parent = model.parent(i);
        if parent != 0 {
            let c = lanes.bias_accelerations[i].to_v6();
            // Iᵃ = Iᴬ − U (Uᵀ / D), entry by entry as nalgebra's outer product, in place (Iᴬ
            // is not read again)
            let (left, right) = lanes.articulated.split_at_mut(i);
            let ia = &mut right[0];
            for r in 0..6 {
                for col in 0..6 {
                    ia.0[r][col] = ia.0[r][col] - u_vec.0[r] * (u_vec.0[col] / d);
                }
            }
            let pa = lanes.bias_forces[i] + ia.mul_vec(&c) + u_vec.scale(u / d);
            // Iᴬ_parent += X Iᵃ Xᵀ by blocks and pᴬ_parent += X pᵃ, as Pose::act_inertia_matrix
            // and Pose::act_force
            let pose = &lanes.poses[i];
            pose.add_act_inertia_matrix(ia, &mut left[parent]);
            let moved = pose.act_force(&LForce::from_v6(&pa)).to_v6();
            lanes.bias_forces[parent] += moved;
        }
    }

    // forward pass: accelerations, the base accelerating at −g
    lanes.accelerations[0] = LMotion::new(lanes.minus_gravity, V3::zero());
    for i in model.bodies() {
        let parent = model.parent(i);
        let a_in = lanes.poses[i].inv_act_motion(&lanes.accelerations[parent])
            + lanes.bias_accelerations[i];
        let ddq = (lanes.aba_torque[i] - lanes.aba_u[i].dot(&a_in.to_v6())) / lanes.aba_d[i];
        lanes.accelerations[i] = a_in + joint_motion(model.joint_kind(i), ddq);
        lanes.ddq[model.idx_v(i)] = ddq;
    }
    Ok(())
}
