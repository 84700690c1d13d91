//! Composite rigid-body algorithm: the joint-space inertia matrix M(q).
//! RBDA Table 6.2, body-frame form. The body frames put every joint axis on local z, so
//! `Iᶜⱼ Sⱼ` is a column of the composite inertia and `Sᵢᵀ F` one component of a force
//! ([`crate::joint`]): the work is the composite-inertia transforms and carrying F up the chain. Writes
//! `data.mass_matrix` (full and symmetric), `data.composite_inertias` (body frames) and
//! `data.joint_poses`; allocates nothing.

use faer::Mat;

use crate::data::{Data, check_inputs};
use crate::joint::{MAX_JOINT_NV, update_joint_poses};
use crate::model::Model;

/// Joint-space inertia matrix M(q), nv × nv, kg·m² (kg for prismatic pairs, kg·m mixed).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    // the unchecked writes below rely on it (a Data built for another model would break it)
    check_inputs("crba", model, data, Some(q), &[]);
    let nb = model.nbodies();
    let nv = model.nv();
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
    // one joint's share of a column of M
    let mut block = [0.0; MAX_JOINT_NV];

    // backward pass: accumulate composite inertias; F = Iᶜⱼ Sⱼ walks up to fill j's columns
    for j in (1..nb).rev() {
        let kind_j = kinds[j];
        for k in 0..kind_j.nv() {
            let column = model.idx_v(j) + k;
            let mut force = kind_j.inertia_column(&composite[j], k);
            let mut i = j;
            kind_j.project(&force, &mut block[..kind_j.nv()]);
            loop {
                let first = model.idx_v(i);
                for (r, m_ij) in block[..kinds[i].nv()].iter().enumerate() {
                    debug_assert!(first + r < nv && column < nv);
                    // SAFETY: a joint's velocity coordinates idx_v(i) + r and the column lie
                    // below nv (Model::idx_v), and the matrix is nv × nv (check_inputs).
                    unsafe {
                        *mass.get_mut_unchecked(first + r, column) = *m_ij;
                        *mass.get_mut_unchecked(column, first + r) = *m_ij;
                    }
                }
                let parent = parents[i];
                if parent == 0 {
                    break;
                }
                let kind = kinds[parent];
                // the last ancestor reads its components of the moved force: project directly
                if parents[parent] == 0 {
                    kind.project_moved(&poses[i], &force, &mut block[..kind.nv()]);
                } else {
                    force = poses[i].act_force(&force);
                    kind.project(&force, &mut block[..kind.nv()]);
                }
                i = parent;
            }
        }
        let parent = parents[j];
        if parent != 0 {
            let child = composite[j].transformed_by(&poses[j]);
            composite[parent] += child;
        }
    }
    &data.mass_matrix
}
