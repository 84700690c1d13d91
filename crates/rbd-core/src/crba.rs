//! Composite rigid-body algorithm: the joint-space inertia matrix M(q).
//! RBDA Table 6.2, body-frame form. The body frames put every joint axis on local z, so
//! `Iᶜⱼ Sⱼ` is a column of the composite inertia and `Sᵢ · F` one component of a force: the
//! work is the composite-inertia transforms and carrying F up the chain. Writes
//! `data.mass_matrix` (full and symmetric), `data.composite_inertias` (body frames) and
//! `data.joint_poses`; allocates nothing.

use faer::Mat;

use crate::data::{Data, check_inputs};
use crate::kinematics::{project_moved_of, project_of, update_joint_poses};
use crate::model::Model;
use crate::spatial::Force;

/// Joint-space inertia matrix M(q), nv × nv, kg·m² (kg for prismatic pairs, kg·m mixed).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    // the unchecked writes below rely on it (a Data built for another model would break it)
    check_inputs("crba", model, data, &[("q", q)]);
    let nb = model.nbodies();
    let n = nb - 1;
    // forward pass: joint placements; each composite inertia starts as the body's own
    update_joint_poses(model, data, q);
    // Every per-body array sliced to exactly nb entries: indexing by j < nb needs no check.
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let poses = &data.joint_poses[..nb];
    let composite = &mut data.composite_inertias[..nb];
    composite.copy_from_slice(&model.inertias[..nb]);
    let mass = &mut data.mass_matrix;
    // Pairs of bodies on different branches of a tree couple through nothing.
    mass.fill(0.0);

    // backward pass: accumulate composite inertias; F = Iᶜⱼ Sⱼ walks up to fill column j
    for j in (1..nb).rev() {
        let ic = &composite[j];
        // Iᶜ S for S = [0; e_z] (revolute) or [e_z; 0] (prismatic): a column of the 6×6 inertia
        // (f = [m v − h × ω; I ω + h × v]; h × e_z = (h_y, −h_x, 0))
        let h = ic.first_moment;
        let mut force = if kinds[j].is_rotational() {
            Force::new(
                nalgebra::Vector3::new(-h.y, h.x, 0.0),
                ic.rotational.column(2).into_owned(),
            )
        } else {
            Force::new(
                nalgebra::Vector3::new(0.0, 0.0, ic.mass),
                nalgebra::Vector3::new(h.y, -h.x, 0.0),
            )
        };
        let mut i = j;
        let mut m_ij = project_of(kinds[j], &force);
        loop {
            debug_assert!(i <= n && j <= n);
            // SAFETY: 1 ≤ i ≤ j ≤ nv (bodies are numbered 1..=nv, ancestors first), and the
            // matrix is nv × nv.
            unsafe {
                *mass.get_mut_unchecked(i - 1, j - 1) = m_ij;
                *mass.get_mut_unchecked(j - 1, i - 1) = m_ij;
            }
            let parent = parents[i];
            if parent == 0 {
                break;
            }
            // the last ancestor reads one component of the moved force: project it directly
            if parents[parent] == 0 {
                m_ij = project_moved_of(kinds[parent], &poses[i], &force);
            } else {
                force = poses[i].act_force(&force);
                m_ij = project_of(kinds[parent], &force);
            }
            i = parent;
        }
        let parent = parents[j];
        if parent != 0 {
            let child = composite[j].transformed_by(&poses[j]);
            composite[parent] += child;
        }
    }
    &data.mass_matrix
}
