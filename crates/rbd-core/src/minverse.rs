//! The inverse of the joint-space inertia matrix, M(q)⁻¹, directly by an ABA-like recursion in
//! O(n²) (Carpentier's `computeMinverse` in Pinocchio; Featherstone's ABA applied to every
//! unit torque at once), rotor inertias ([`Model::armature`]) included. Not by inverting CRBA:
//! no O(n³) factorisation, and each entry comes from the tree's structure.
//!
//! Why it works: column k of M⁻¹ is ABA's q̈ for τ = e_k at rest without gravity. With v = 0
//! the bias accelerations vanish, so ABA's backward pass hands the parent only the forces
//! `F = Σ (F_child + U_child D_child⁻¹ u_child)`, and its forward pass adds the parent's
//! acceleration. Doing all nv right-hand sides at once keeps, per body i, a 6 × nv matrix of
//! forces (columns: the unit torques of its subtree) and then, reusing it, of accelerations.
//! Everything is in world coordinates (Pinocchio's choice): the articulated inertias and the
//! force columns are then summed into the parent without a change of frame.
//!
//! - forward pass: placements `⁰Mᵢ`, each body's inertia in world coordinates `Yᵢ`, the joint's
//!   motion subspace in world coordinates `Sᵢ` (6 × nvᵢ), and `Fᵢ = 0`;
//! - backward pass (leaves first): `Uᵢ = Yᵢ Sᵢ`, `Dᵢ = Sᵢᵀ Uᵢ + armature`,
//!   `M⁻¹[i, i] = Dᵢ⁻¹`, `M⁻¹[i, subtree] = −Dᵢ⁻¹ Sᵢᵀ Fᵢ[subtree]`, then
//!   `F_λ[i ∪ subtree] += Fᵢ + Uᵢ M⁻¹[i, i ∪ subtree]` and `Y_λ += Yᵢ − Uᵢ Dᵢ⁻¹ Uᵢᵀ`;
//! - forward pass (root first), for the columns from i's own on (the upper triangle):
//!   `M⁻¹[i, ·] −= Dᵢ⁻¹ Uᵢᵀ A_λ`, `Aᵢ = A_λ + Sᵢ M⁻¹[i, ·]` (the bodies' accelerations, kept in
//!   `Fᵢ`'s storage); then the lower triangle is copied from the upper.
//!
//! Writes `data.minv` (full and symmetric, as [`crate::crba()`]'s M), `data.placements` and
//! the bodies' inertias in world coordinates `data.derivative_inertias` (which
//! [`crate::aba_derivatives()`] reuses); allocates nothing.

use faer::Mat;
use nalgebra::{Matrix6, Vector6};

use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::joint_block;
use crate::joint_poses::update_joint_poses;
use crate::model::{Model, no_inertia};

/// M(q)⁻¹, nv × nv, full and symmetric, the inverse of [`crate::crba()`]'s M (armature
/// included): 1/(kg·m²) for revolute pairs, 1/kg for prismatic ones, mixed between. Also
/// updates `data.placements` (the forward kinematics at q) and `data.derivative_inertias` (each
/// body's inertia in world coordinates).
///
/// # Errors
///
/// [`DynamicsError::NoInertia`] when a joint's pivot `Sᵀ Iᴬ S` (+ armature) is round-off (the
/// bodies it moves have no inertia along its motion: M is singular), as [`crate::aba()`].
///
/// Panics if `data` or `q` does not fit `model` (see [`Data::fits`]).
pub fn minverse<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> Result<&'d Mat<f64>, DynamicsError> {
    check_inputs("minverse", model, data, Some(q), &[]);
    if model.has_multi_dof_joints() {
        inverse_inertia::<true>(model, data, q)?;
    } else {
        inverse_inertia::<false>(model, data, q)?;
    }
    Ok(&data.minv)
}

/// [`minverse`] for one model shape (see [`Model::idx_v_as`]); the inputs are checked.
#[inline(always)]
fn inverse_inertia<const MULTI: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<(), DynamicsError> {
    let nb = model.nbodies();
    let nv = model.nv_as::<MULTI>();
    update_joint_poses(model, data, q);
    // the tree's shape from this model, not from the one `data` was built for
    crate::data::refresh_subtree_ends(model, &mut data.minv_subtree_end);

    // forward pass: world placements, inertias and motion subspaces; the subtrees' force
    // columns start at zero
    for i in 1..nb {
        let parent = model.parents[i];
        let kind = model.kinds[i].as_shape::<MULTI>();
        let placement = data.placements[parent].compose(&data.joint_poses[i]);
        let world_inertia = model.inertias[i].transformed_by(&placement);
        // kept for the RNEA derivatives that ABA's derivatives run next at this q
        data.derivative_inertias[i] = world_inertia;
        data.minv_inertias[i] = world_inertia.to_matrix();
        let start = model.idx_v_as::<MULTI>(i);
        for k in 0..kind.nv_as::<MULTI>() {
            let s = kind.world_subspace_column(&placement, k).to_vector6();
            data.minv_subspaces[start + k] = s;
        }
        data.placements[i] = placement;
        let end = data.minv_subtree_end[i];
        data.minv_forces[i * nv + start..i * nv + end].fill(Vector6::zeros());
    }

    // backward pass: pivots, the subtree's rows of M⁻¹, forces and inertias to the parent
    for i in (1..nb).rev() {
        let parent = model.parents[i];
        let kind = model.kinds[i].as_shape::<MULTI>();
        let (start, dofs) = (model.idx_v_as::<MULTI>(i), kind.nv_as::<MULTI>());
        let end = data.minv_subtree_end[i];
        let y = data.minv_inertias[i];
        // U = Y S and D = Sᵀ U + armature (nvᵢ × nvᵢ, kept in the top-left of a 6 × 6)
        let mut d = Matrix6::identity();
        for a in 0..dofs {
            let u = y * data.minv_subspaces[start + a];
            data.minv_u[start + a] = u;
            for b in 0..dofs {
                d[(b, a)] = data.minv_subspaces[start + b].dot(&u);
            }
            d[(a, a)] += model.armature[start + a];
        }
        let d_inv = invert_pivot(model, data, i, d, dofs)?;
        data.minv_pivots[i] = d_inv;
        let forces = &data.minv_forces[i * nv..(i + 1) * nv];
        let minv = &mut data.minv;
        for a in 0..dofs {
            let row = start + a;
            for b in 0..dofs {
                minv[(row, start + b)] = d_inv[(a, b)];
            }
            // M⁻¹[i, c] = −Σ_b D⁻¹[a, b] S_bᵀ F[c] over the subtree's columns
            for (c, force) in forces.iter().enumerate().take(end).skip(start + dofs) {
                let mut x = 0.0;
                for b in 0..dofs {
                    x -= d_inv[(a, b)] * data.minv_subspaces[start + b].dot(force);
                }
                minv[(row, c)] = x;
            }
            // no unit torque outside the subtree reaches it in this pass (the forward pass
            // then subtracts the parent's acceleration from every column from here on)
            for c in end..nv {
                minv[(row, c)] = 0.0;
            }
        }
        if parent == 0 {
            continue;
        }
        // F_λ[c] += F_i[c] + Σ_a U_a M⁻¹[i + a, c], c over i's joint and its subtree
        for c in start..end {
            let mut f = data.minv_forces[i * nv + c];
            for a in 0..dofs {
                f += data.minv_u[start + a] * minv[(start + a, c)];
            }
            data.minv_forces[parent * nv + c] += f;
        }
        // Y_λ += Y − U D⁻¹ Uᵀ
        let mut reduced = y;
        for a in 0..dofs {
            for b in 0..dofs {
                let ua = data.minv_u[start + a];
                reduced -= ua * (data.minv_u[start + b].transpose() * d_inv[(a, b)]);
            }
        }
        data.minv_inertias[parent] += reduced;
    }

    // forward pass: the parent's accelerations corrected into the upper triangle's rows
    for i in 1..nb {
        let parent = model.parents[i];
        let kind = model.kinds[i].as_shape::<MULTI>();
        let (start, dofs) = (model.idx_v_as::<MULTI>(i), kind.nv_as::<MULTI>());
        let d_inv = data.minv_pivots[i];
        let minv = &mut data.minv;
        if parent != 0 {
            for c in start..nv {
                let accel = data.minv_forces[parent * nv + c];
                // (Uᵀ A_λ)[b], then M⁻¹[i + a, c] −= Σ_b D⁻¹[a, b] (Uᵀ A_λ)[b]
                let mut ua = [0.0; 6];
                for (b, x) in ua.iter_mut().enumerate().take(dofs) {
                    *x = data.minv_u[start + b].dot(&accel);
                }
                for a in 0..dofs {
                    let mut x = 0.0;
                    for (b, y) in ua.iter().enumerate().take(dofs) {
                        x += d_inv[(a, b)] * y;
                    }
                    minv[(start + a, c)] -= x;
                }
            }
        }
        // a leaf's accelerations are nobody's input
        if data.minv_subtree_end[i] == start + dofs {
            continue;
        }
        for c in start..nv {
            let mut accel = if parent != 0 {
                data.minv_forces[parent * nv + c]
            } else {
                Vector6::zeros()
            };
            for a in 0..dofs {
                accel += data.minv_subspaces[start + a] * minv[(start + a, c)];
            }
            data.minv_forces[i * nv + c] = accel;
        }
    }

    // the lower triangle from the upper (a joint block's own lower part included)
    let minv = &mut data.minv;
    for i in 1..nb {
        let start = model.idx_v_as::<MULTI>(i);
        let kind = model.kinds[i].as_shape::<MULTI>();
        for r in start..start + kind.nv_as::<MULTI>() {
            for c in 0..r {
                minv[(r, c)] = minv[(c, r)];
            }
        }
    }
    Ok(())
}

/// `D⁻¹` of body `i`'s joint (its `dofs` × `dofs` top-left block; the rest of `d` is the
/// identity): a division for one coordinate, [`joint_block::invert`] for a block; the error
/// ABA gives when the pivot is round-off.
#[inline(always)]
fn invert_pivot(
    model: &Model,
    data: &Data,
    i: usize,
    d: Matrix6<f64>,
    dofs: usize,
) -> Result<Matrix6<f64>, DynamicsError> {
    if dofs == 1 {
        let pivot = d[(0, 0)];
        if pivot <= data.aba_singular_pivot {
            return Err(no_inertia(model, i, pivot));
        }
        let mut inverse = Matrix6::zeros();
        inverse[(0, 0)] = 1.0 / pivot;
        return Ok(inverse);
    }
    joint_block::invert(d, dofs, data.aba_singular_pivot)
        .map_err(|pivot| no_inertia(model, i, pivot))
}
