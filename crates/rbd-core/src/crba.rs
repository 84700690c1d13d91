//! Composite rigid-body algorithm: the joint-space inertia matrix M(q), rotor inertias
//! ([`Model::armature`]) included.
//! RBDA Table 6.2, body-frame form. The body frames put every joint axis on local z, and every
//! S is a selection of rows of I₆, so `Iᶜⱼ Sⱼ` is a column of the composite inertia and
//! `Sᵢᵀ F` components of a force ([`crate::joint`]); a joint block of nv coordinates owns nv
//! columns and nv rows: the work is the composite-inertia transforms and carrying F up the chain. Writes
//! `data.mass_matrix` (full and symmetric), `data.composite_inertias` (body frames) and
//! `data.joint_poses`; allocates nothing.

use faer::Mat;

use crate::data::{Data, check_inputs};
use crate::joint::JointKind;
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::Force;

/// Joint-space inertia matrix M(q), nv × nv, kg·m² (kg for prismatic pairs, kg·m mixed).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d Mat<f64> {
    // the unchecked writes below rely on it (a Data built for another model would break it)
    check_inputs("crba", model, data, Some(q), &[]);
    composite_rigid_body_any_shape(model, data, Some(q));
    &data.mass_matrix
}

/// [`crba`] at the joint poses already in `data.joint_poses` (a [`crate::StateKinematics`] of
/// this state holds them); the caller checked `data` against `model`.
pub(crate) fn crba_at_poses<'d>(model: &Model, data: &'d mut Data) -> &'d Mat<f64> {
    composite_rigid_body_any_shape(model, data, None);
    &data.mass_matrix
}

dispatched! {
    /// [`crba`] for the model's shape, compiled for the instruction set in use
    /// ([`crate::instruction_set`]); `q = None`: the joint poses are already in `data`.
    fn composite_rigid_body_any_shape(model: &Model, data: &mut Data, q: Option<&[f64]>) =
        composite_rigid_body_of_shape;
}

#[inline(always)]
fn composite_rigid_body_of_shape(model: &Model, data: &mut Data, q: Option<&[f64]>) {
    if model.is_free_flyer_over_unit_joints() {
        if let Some(q) = q {
            update_joint_poses(model, data, q);
        }
        composite_rigid_body_on_free_flyer(model, data);
    } else if model.has_multi_dof_joints() {
        composite_rigid_body::<true>(model, data, q);
    } else {
        composite_rigid_body::<false>(model, data, q);
    }
}

/// [`crba`] for one model shape (see [`Model::idx_v_as`]); the inputs are checked. `q = None`:
/// the joint poses are already in `data`.
#[inline(always)]
fn composite_rigid_body<const MULTI: bool>(model: &Model, data: &mut Data, q: Option<&[f64]>) {
    let nb = model.nbodies();
    let nv = model.nv_as::<MULTI>();
    // forward pass: joint placements; each composite inertia starts as the body's own
    if let Some(q) = q {
        update_joint_poses(model, data, q);
    }
    // Every per-body array sliced to exactly nb entries: indexing by j < nb needs no check.
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let poses = &data.joint_poses[..nb];
    let composite = &mut data.composite_inertias[..nb];
    composite.copy_from_slice(&model.inertias[..nb]);
    let mass = &mut data.mass_matrix;
    // Pairs of bodies on different branches of a tree couple through nothing.
    mass.fill(0.0);

    // backward pass: accumulate composite inertias; F = Iᶜⱼ Sⱼ walks up to fill j's columns
    for j in (1..nb).rev() {
        let kind_j = kinds[j].as_shape::<MULTI>();
        for k in 0..kind_j.nv_as::<MULTI>() {
            let column = model.idx_v_as::<MULTI>(j) + k;
            let mut force = kind_j.inertia_column(&composite[j], k);
            // M[rows of ancestor i, column] = Sᵢᵀ F
            let write = |mass: &mut Mat<f64>, row: usize, m_ij: f64| {
                debug_assert!(row < nv && column < nv);
                // SAFETY: a joint's velocity coordinates and the column lie below nv
                // (Model::idx_v), and the matrix is nv × nv (check_inputs).
                unsafe { write_symmetric(mass, row, column, m_ij) }
            };
            // a joint block's rows are the force's components at its rows of I₆
            let write_block =
                |mass: &mut Mat<f64>, kind: JointKind, first: usize, f: &crate::spatial::Force| {
                    let f = f.to_vector6();
                    for r in 0..kind.nv() {
                        write(mass, first + r, f[kind.subspace_row(r)]);
                    }
                };
            let (mut i, mut kind_i) = (j, kind_j);
            loop {
                if MULTI && !kind_i.is_unit() {
                    write_block(mass, kind_i, model.idx_v_as::<MULTI>(i), &force);
                } else {
                    for r in 0..kind_i.nv_as::<MULTI>() {
                        let m_ij = kind_i.project_row(&force, r);
                        write(mass, model.idx_v_as::<MULTI>(i) + r, m_ij);
                    }
                }
                let parent = parents[i];
                if parent == 0 {
                    break;
                }
                kind_i = kinds[parent].as_shape::<MULTI>();
                // the last ancestor reads its rows of the moved force: project it directly
                if MULTI && parents[parent] == 0 && !kind_i.is_unit() {
                    let moved = poses[i].act_force(&force);
                    write_block(mass, kind_i, model.idx_v_as::<MULTI>(parent), &moved);
                    break;
                }
                if parents[parent] == 0 {
                    for r in 0..kind_i.nv_as::<MULTI>() {
                        let m_ij = kind_i.project_moved_row(&poses[i], &force, r);
                        write(mass, model.idx_v_as::<MULTI>(parent) + r, m_ij);
                    }
                    break;
                }
                force = poses[i].act_force(&force);
                i = parent;
            }
        }
        let parent = parents[j];
        if parent != 0 {
            let child = composite[j].transformed_by(&poses[j]);
            composite[parent] += child;
        }
    }
    // the rotors' inertia seen through their gearboxes (Model::armature) sits on the diagonal
    for (k, armature) in model.armature[..nv].iter().enumerate() {
        mass[(k, k)] += armature;
    }
}

/// [`composite_rigid_body`] for a free flyer carrying one-coordinate joints
/// ([`Model::is_free_flyer_over_unit_joints`]), at the joint poses in `data`; the inputs are
/// checked. The one-coordinate walk for bodies 2.. (column `j + 4` of body j, no table read,
/// no dispatch on block kinds), ending at the free flyer, whose six rows are the moved force's
/// components. The same operations in the same order as the general path: equal bit for bit.
#[inline(always)]
fn composite_rigid_body_on_free_flyer(model: &Model, data: &mut Data) {
    let nb = model.nbodies();
    // body 1's six coordinates, then one per body
    let nv = nb + 4;
    debug_assert_eq!(nv, model.nv());
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let poses = &data.joint_poses[..nb];
    let composite = &mut data.composite_inertias[..nb];
    composite.copy_from_slice(&model.inertias[..nb]);
    let mass = &mut data.mass_matrix;
    mass.fill(0.0);
    let write = |mass: &mut Mat<f64>, row: usize, column: usize, m: f64| {
        debug_assert!(row < nv && column < nv);
        // SAFETY: rows and columns are below nb + 4 = nv (body 1 owns 0..6, body i ≥ 2 owns
        // i + 4), and the matrix is nv × nv (check_inputs).
        unsafe { write_symmetric(mass, row, column, m) }
    };
    // the free flyer's rows: S = I₆, every component of the force in body 1's frame
    let write_free_flyer_rows = |mass: &mut Mat<f64>, column: usize, f: &Force| {
        let f = f.to_vector6();
        for row in 0..6 {
            write(mass, row, column, f[row]);
        }
    };

    // backward pass over the one-coordinate bodies: F = Iᶜⱼ Sⱼ walks up to the free flyer
    for j in (2..nb).rev() {
        let column = j + 4;
        let mut force = kinds[j]
            .as_shape::<false>()
            .inertia_column(&composite[j], 0);
        let mut i = j;
        loop {
            write(
                mass,
                i + 4,
                column,
                kinds[i].as_shape::<false>().project_row(&force, 0),
            );
            force = poses[i].act_force(&force);
            i = parents[i];
            if i == 1 {
                write_free_flyer_rows(mass, column, &force);
                break;
            }
        }
        let child = composite[j].transformed_by(&poses[j]);
        composite[parents[j]] += child;
    }
    // the free flyer's own 6 × 6 block: its composite inertia
    for k in 0..6 {
        let force = JointKind::FreeFlyer.inertia_column(&composite[1], k);
        write_free_flyer_rows(mass, k, &force);
    }
    for (k, armature) in model.armature[..nv].iter().enumerate() {
        mass[(k, k)] += armature;
    }
}

/// `M[row, column] = M[column, row] = m` without bounds checks.
///
/// # Safety
/// `row` and `column` must be below both dimensions of `mass`.
#[inline(always)]
unsafe fn write_symmetric(mass: &mut Mat<f64>, row: usize, column: usize, m: f64) {
    // SAFETY: in bounds (the caller's contract).
    unsafe {
        *mass.get_mut_unchecked(row, column) = m;
        *mass.get_mut_unchecked(column, row) = m;
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::urdf::LoadOptions;

    /// Solo-12 and TALOS on a free flyer, at a few configurations with unit quaternions.
    pub(crate) fn floating_models() -> Vec<(Model, Vec<Vec<f64>>)> {
        ["solo12.urdf", "talos_reduced.urdf"]
            .iter()
            .map(|file| {
                let path = format!("{}/../../robots/{file}", env!("CARGO_MANIFEST_DIR"));
                let options = LoadOptions::default().with_floating_base(true);
                let model = Model::from_urdf_file_with(&path, options).expect(file);
                let states = (0..5)
                    .map(|k| {
                        let mut q: Vec<f64> = (0..model.nq())
                            .map(|i| ((k * 7 + i * 13) % 17) as f64 / 5.0 - 1.6)
                            .collect();
                        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
                        q[3..7].iter_mut().for_each(|x| *x /= norm);
                        q
                    })
                    .collect();
                (model, states)
            })
            .collect()
    }

    #[test]
    fn the_free_flyer_path_equals_the_joint_block_path_bit_for_bit() {
        for (model, states) in floating_models() {
            assert!(model.is_free_flyer_over_unit_joints(), "{}", model.name());
            let (mut fast, mut general) = (Data::new(&model), Data::new(&model));
            for q in &states {
                crba(&model, &mut fast, q);
                // the same joint poses (their own fast path: crate::joint_poses' tests)
                general.joint_poses.clone_from(&fast.joint_poses);
                composite_rigid_body::<true>(&model, &mut general, None);
                assert_eq!(fast.composite_inertias, general.composite_inertias);
                let (n, m) = (model.nv(), &fast.mass_matrix);
                for (r, c) in (0..n).flat_map(|r| (0..n).map(move |c| (r, c))) {
                    let (a, b) = (m[(r, c)], general.mass_matrix[(r, c)]);
                    assert_eq!(a.to_bits(), b.to_bits(), "{} M[{r}, {c}]", model.name());
                }
            }
        }
    }
}
