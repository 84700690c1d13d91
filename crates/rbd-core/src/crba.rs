//! Composite rigid-body algorithm: the joint-space inertia matrix M(q).
//! RBDA Table 6.2. Writes `data.mass_matrix` (full and symmetric) and
//! `data.composite_inertias`; allocates nothing.

use faer::Mat;

use crate::data::Data;
use crate::kinematics::{joint_pose, motion_subspace};
use crate::model::Model;

/// Joint-space inertia matrix M(q), nv × nv, kg·m² (mixed units for prismatic joints).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    debug_assert_eq!(q.len(), model.nv());
    // forward pass: joint placements; each composite inertia starts as the body's own
    for i in model.bodies() {
        data.joint_poses[i] = joint_pose(model, i, q[i - 1]);
        data.composite_inertias[i] = model.inertias[i];
    }
    // Pairs of bodies on different branches of a tree couple through nothing.
    data.mass_matrix.fill(0.0);

    // backward pass: accumulate composite inertias; F = I_c S walks up to fill row i
    for i in model.bodies().rev() {
        let mut force = data.composite_inertias[i].mul_motion(&motion_subspace(model, i));
        data.mass_matrix[(i - 1, i - 1)] = motion_subspace(model, i).dot(&force);
        let mut j = i;
        while model.parents[j] != 0 {
            force = data.joint_poses[j].act_force(&force);
            j = model.parents[j];
            let m_ij = motion_subspace(model, j).dot(&force);
            data.mass_matrix[(i - 1, j - 1)] = m_ij;
            data.mass_matrix[(j - 1, i - 1)] = m_ij;
        }
        let parent = model.parents[i];
        if parent != 0 {
            let child = data.composite_inertias[i].transformed_by(&data.joint_poses[i]);
            data.composite_inertias[parent] += child;
        }
    }
    &data.mass_matrix
}
