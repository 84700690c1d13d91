//! The Coriolis matrix C(q, q̇) with C q̇ = N − g and Ṁ − 2C skew-symmetric.
//!
//! In world coordinates, with Jᵢ the spatial Jacobian of body i (columns Sⱼ of its ancestors)
//! and J̇ᵢ its columns' derivatives vⱼ × Sⱼ:
//! `C = Σᵢ Jᵢᵀ (Iᵢ J̇ᵢ + Bᵢ Jᵢ)`, `Bᵢ = ½ (vᵢ×* Iᵢ − Iᵢ vᵢ× + (Iᵢ vᵢ)×̄*)` where
//! `(f ×̄*) m = m ×* f`. Then `B v = v ×* I v` (so C q̇ is the velocity-product torque) and
//! `B + Bᵀ = İ` (so C + Cᵀ = Ṁ). Echeandia & Wensing (2021). O(n d²), d the tree depth.
//! Writes `data.coriolis`; allocates nothing.

use faer::Mat;

use crate::data::{Data, check_inputs};
use crate::kinematics::{forward_kinematics_velocity, world_motion_subspace};
use crate::model::Model;

/// Coriolis and centrifugal matrix C(q, q̇), nv × nv, such that `C q̇ + g = N` and
/// `Ṁ − 2C` is skew-symmetric.
pub fn coriolis_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> &'d Mat<f64> {
    check_inputs("coriolis_matrix", model, data, Some(q), &[("v", v)]);
    forward_kinematics_velocity(model, data, q, v);
    // forward pass: joint axes (one per DOF) and body velocities in world coordinates
    for i in model.bodies() {
        let pose = &data.placements[i];
        for k in 0..model.kinds[i].nv() {
            data.world_subspaces[model.idx_v(i) + k] = world_motion_subspace(model, data, i, k);
        }
        data.world_velocities[i] = pose.act_motion(&data.velocities[i]);
    }
    data.coriolis.fill(0.0);
    // every body adds Jᵢᵀ (Iᵢ J̇ᵢ + Bᵢ Jᵢ) over the DOFs of the joints that support it
    for i in model.bodies() {
        let inertia = model.inertias[i].transformed_by(&data.placements[i]);
        let vi = data.world_velocities[i];
        let momentum = inertia.mul_motion(&vi);
        let mut b = i;
        while b != 0 {
            for db in model.idx_v(b)..model.idx_v(b) + model.kinds[b].nv() {
                let sb = data.world_subspaces[db];
                let sb_dot = data.world_velocities[b].cross_motion(&sb);
                let bs = vi.cross_force(&inertia.mul_motion(&sb))
                    - inertia.mul_motion(&vi.cross_motion(&sb))
                    + sb.cross_force(&momentum);
                data.scratch_forces[db] = inertia.mul_motion(&sb_dot) + bs.scale(0.5);
            }
            b = model.parents[b];
        }
        let mut a = i;
        while a != 0 {
            for da in model.idx_v(a)..model.idx_v(a) + model.kinds[a].nv() {
                let sa = data.world_subspaces[da];
                let mut b = i;
                while b != 0 {
                    for db in model.idx_v(b)..model.idx_v(b) + model.kinds[b].nv() {
                        data.coriolis[(da, db)] += sa.dot(&data.scratch_forces[db]);
                    }
                    b = model.parents[b];
                }
            }
            a = model.parents[a];
        }
    }
    &data.coriolis
}
