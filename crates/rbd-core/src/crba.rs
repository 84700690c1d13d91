//! Composite rigid-body algorithm: the joint-space inertia matrix M(q).
//! RBDA Table 6.2 in world coordinates (as Pinocchio does it): with every composite inertia
//! Iᶜⱼ and joint axis Sⱼ expressed in the world frame, `M_ij = Sᵢ · (Iᶜⱼ Sⱼ)` for each ancestor
//! i of j is a dot product, with no transform in the inner loop. Writes `data.mass_matrix`
//! (full and symmetric), `data.composite_inertias` (world frame), `data.placements`,
//! `data.world_subspaces`; allocates nothing.

use faer::Mat;

use crate::data::Data;
use crate::kinematics::joint_pose;
use crate::model::Model;
use crate::spatial::Motion;

/// Joint-space inertia matrix M(q), nv × nv, kg·m² (kg for prismatic pairs, kg·m mixed).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    debug_assert_eq!(q.len(), model.nv());
    // forward pass: placements, each body's inertia and joint axis in world coordinates
    for i in model.bodies() {
        let pose = joint_pose(model, i, q[i - 1]);
        let world = data.placements[model.parents[i]].compose(&pose);
        let axis = world.rotation.column(2).into_owned();
        data.world_subspaces[i] = if model.kinds[i].is_rotational() {
            Motion::new(world.translation.cross(&axis), axis)
        } else {
            Motion::new(axis, nalgebra::Vector3::zeros())
        };
        data.composite_inertias[i] = model.inertias[i].transformed_by(&world);
        data.placements[i] = world;
        data.joint_poses[i] = pose;
    }
    // Pairs of bodies on different branches of a tree couple through nothing.
    data.mass_matrix.fill(0.0);

    // backward pass: accumulate composite inertias; column j is Sᵢ · (Iᶜⱼ Sⱼ) up the chain
    let n = model.nv();
    for j in model.bodies().rev() {
        let force = data.composite_inertias[j].mul_motion(&data.world_subspaces[j]);
        let mut i = j;
        while i != 0 {
            let m_ij = data.world_subspaces[i].dot(&force);
            debug_assert!(i <= n && j <= n);
            // SAFETY: 1 ≤ i ≤ j ≤ nv (bodies are numbered 1..=nv, ancestors first), and the
            // matrix is nv × nv.
            unsafe {
                *data.mass_matrix.get_mut_unchecked(i - 1, j - 1) = m_ij;
                *data.mass_matrix.get_mut_unchecked(j - 1, i - 1) = m_ij;
            }
            i = model.parents[i];
        }
        let parent = model.parents[j];
        if parent != 0 {
            let child = data.composite_inertias[j];
            data.composite_inertias[parent] += child;
        }
    }
    &data.mass_matrix
}
