//! Analytical derivatives of inverse dynamics: ∂τ/∂q, ∂τ/∂v and ∂τ/∂a = M of
//! `τ = RNEA(q, v, a)` (with or without external forces), and the gravity and static-torque
//! derivatives ∂g/∂q, ∂(g − Σ Jᵀ fext)/∂q. The recursive algorithm of Carpentier & Mansard,
//! "Analytical derivatives of rigid body dynamics algorithms" (RSS 2018), as Pinocchio writes
//! it (`rnea-derivatives.hxx`): one forward and one backward pass, O(n · depth), no finite
//! differences and no automatic differentiation. Allocates nothing.
//!
//! # Conventions
//!
//! Row `r` of each matrix is output `τ_r`, column `c` the input coordinate `c`. Derivatives
//! with respect to q are taken in the tangent space (Pinocchio's convention): column `c` of
//! `∂τ/∂q` is `d/dε τ(q ⊕ ε e_c, v, a)` with `⊕` [`crate::integrate`] (for a free flyer or a
//! planar joint, ε e_c is a body-frame twist of the joint; for a one-coordinate joint it is
//! `q_c + ε`). External forces are held constant in their URDF joint frames, so they turn with
//! the bodies and enter ∂τ/∂q; they do not depend on v or a.
//!
//! # The algorithm (everything in world coordinates, about the world origin)
//!
//! Working in the world frame makes a change of q_c move every quantity of the subtree of
//! joint c rigidly with the twist `J_c` (column c of the spatial Jacobian), so each derivative
//! is a spatial cross product with `J_c` plus the terms that differentiating the recursion's
//! *inputs* gives:
//!
//! - forward pass, root to leaves: `⁰Mᵢ`, `vᵢ = v_λ + Jᵢ q̇ᵢ`, `aᵢ = a_λ + Jᵢ q̈ᵢ + vᵢ × Jᵢ q̇ᵢ`
//!   (with the base at −g), `Yᵢ = ⁰Xᵢ* Iᵢ`, `hᵢ = Yᵢ vᵢ`, `fᵢ = Yᵢ aᵢ + vᵢ ×* hᵢ − fextᵢ`; per
//!   column c of joint i: `J_c`, `dJ_c = vᵢ × J_c` (= J̇_c), `dVdq_c = v_λ × J_c`,
//!   `dAdq_c = a_λ × J_c + v_λ × dVdq_c`, `dAdv_c = dJ_c + dVdq_c`, and
//!   `Ẏᵢ = vᵢ ×* Yᵢ − Yᵢ vᵢ× + (· ×* hᵢ)` (the derivative of `Y v` and of `v ×* Y v`);
//! - backward pass, leaves to root, with `Yᵢ`, `Ẏᵢ`, `fᵢ` summed over the subtree:
//!   `τ_c = J_cᵀ fᵢ`, `dFda_c = Yᵢ J_c`, `dFdq_c = Ẏᵢ dVdq_c + Yᵢ dAdq_c`,
//!   `dFdv_c = Ẏᵢ J_c + Yᵢ dAdv_c`; row c over the subtree's columns k is `J_cᵀ dF·_k`, the
//!   subtree's rows r against column c are `dFda_rᵀ dA·_c + (Ẏ_rᵀ J_r)ᵀ dV·_c`; then
//!   `dFdq_c += J_c ×* fᵢ` (the subtree's force turning with joint c, read by the ancestors).
//!
//! `∂τ/∂a` is the CRBA's M (the same `J_cᵀ Yᵢ J_k`), armature on the diagonal; the rotors'
//! torque `armature · a` depends on neither q nor v.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::data::{Data, check_inputs};
use crate::external_force::{check_forces, joint_force_in_body};
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, skew};

/// The derivatives of [`crate::rnea()`] at (`q`, `v`, `a`) (lengths nq, nv, nv): writes
/// `data.dtau_dq` (∂τ/∂q, N·m per rad or per m, in the tangent space, see the module doc),
/// `data.dtau_dv` (∂τ/∂v, N·m·s per rad), `data.mass_matrix` (∂τ/∂a = M + diag(armature), full
/// and symmetric, as [`crate::crba()`] writes it), `data.tau` (τ itself) and the per-joint
/// world-frame quantities of the recursion (`data.derivative_*`, `data.placements`). All
/// matrices nv × nv, row r = output τ_r, column c = input coordinate c, both triangles filled.
/// Panics if `data` or an input does not fit `model` (see [`Data::fits`]).
pub fn rnea_derivatives(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
    check_inputs(
        "rnea_derivatives",
        model,
        data,
        Some(q),
        &[("v", v), ("a", a)],
    );
    derivatives(model, data, q, Some((v, a)), None, ALL);
}

/// [`rnea_derivatives`] with external forces, as [`crate::rnea_with_forces`] takes them: one
/// [`Force`] per joint of [`Model::joints`] (`[f; n]`, N and N·m about the joint frame's origin),
/// in the URDF joint frame and held constant there, so that a change of q turns it with its
/// body (its effect enters `data.dtau_dq`; ∂τ/∂v and M do not see it). `data.tau` is
/// [`crate::rnea_with_forces`]'s τ. Panics if `fext` has not one entry per joint.
pub fn rnea_derivatives_with_forces(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[Force],
) {
    check_inputs(
        "rnea_derivatives_with_forces",
        model,
        data,
        Some(q),
        &[("v", v), ("a", a)],
    );
    check_forces("rnea_derivatives_with_forces", model, fext);
    derivatives(model, data, q, Some((v, a)), Some(fext), ALL);
}

/// ∂g/∂q, the derivative of the gravity torques [`crate::gravity_torque`] in the tangent space
/// (Pinocchio's `computeGeneralizedGravityDerivatives`), N·m per rad: writes it into
/// `data.dtau_dq` (nv × nv, row r = g_r) and g into `data.gravity_torque`. The same recursion
/// as [`rnea_derivatives`] at v = a = 0 (`data.dtau_dv` is then zero, `data.mass_matrix` M).
pub fn gravity_derivatives(model: &Model, data: &mut Data, q: &[f64]) {
    check_inputs("gravity_derivatives", model, data, Some(q), &[]);
    derivatives(model, data, q, None, None, ALL);
    data.gravity_torque.copy_from_slice(&data.tau);
}

/// ∂(g − Σ_j J_jᵀ fext_j)/∂q, the derivative of the static torque (the torque that holds the
/// robot at rest against gravity and the external forces `fext`, as
/// [`crate::nonlinear_effects_with_forces`] at v = 0), Pinocchio's
/// `computeStaticTorqueDerivatives`: writes it into `data.dtau_dq` and the static torque into
/// `data.tau`. `fext` as in [`rnea_derivatives_with_forces`]; panics if it has not one entry
/// per joint.
pub fn static_torque_derivatives(model: &Model, data: &mut Data, q: &[f64], fext: &[Force]) {
    check_inputs("static_torque_derivatives", model, data, Some(q), &[]);
    check_forces("static_torque_derivatives", model, fext);
    derivatives(model, data, q, None, Some(fext), ALL);
}

/// What a caller of [`derivatives`] asks beyond ∂τ/∂q and ∂τ/∂v.
#[derive(Clone, Copy)]
pub(crate) struct Options {
    /// Fill `data.mass_matrix` (∂τ/∂a); ABA's derivatives do not need it.
    pub(crate) mass_matrix: bool,
    /// [`crate::minverse()`] just ran at the same q: `data.joint_poses`, the subtree table
    /// and the bodies' world inertias (`data.derivative_inertias`) are current; skip them.
    pub(crate) after_minverse: bool,
}

/// What the public functions ask: everything, from q.
const ALL: Options = Options {
    mass_matrix: true,
    after_minverse: false,
};

/// Both passes for either model shape; `state` is `(v, a)` or `None` for v = a = 0. The callers
/// checked the inputs.
pub(crate) fn derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    state: Option<(&[f64], &[f64])>,
    fext: Option<&[Force]>,
    options: Options,
) {
    if model.has_multi_dof_joints() {
        passes::<true>(model, data, q, state, fext, options);
    } else {
        passes::<false>(model, data, q, state, fext, options);
    }
}

/// The two passes for one model shape (see [`Model::idx_v_as`]).
#[inline(always)]
fn passes<const MULTI: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    state: Option<(&[f64], &[f64])>,
    fext: Option<&[Force]>,
    options: Options,
) {
    let nb = model.nbodies();
    let nv = model.nv_as::<MULTI>();
    if !options.after_minverse {
        update_joint_poses(model, data, q);
        // the tree's shape from this model, not from the one `data` was built for
        crate::data::refresh_subtree_ends(model, &mut data.minv_subtree_end);
    }
    let (parents, kinds) = (&model.parents[..nb], &model.kinds[..nb]);
    let Data {
        joint_poses,
        placements,
        tau,
        mass_matrix,
        dtau_dq,
        dtau_dv,
        derivative_velocities: ov,
        derivative_accelerations: oa,
        derivative_inertias: oy,
        derivative_inertia_rates: doy,
        derivative_forces: of,
        derivative_j: jac,
        derivative_dj: dj,
        derivative_dvdq: dvdq,
        derivative_dadq: dadq,
        derivative_dadv: dadv,
        derivative_dfdq: dfdq,
        derivative_dfdv: dfdv,
        derivative_dfda: dfda,
        derivative_dytj: dytj,
        minv_subtree_end: subtree_end,
        ..
    } = data;
    let (ov, oa, oy, doy, of) = (
        &mut ov[..nb],
        &mut oa[..nb],
        &mut oy[..nb],
        &mut doy[..nb],
        &mut of[..nb],
    );
    let tau = &mut tau[..nv];
    let subtree_end = &subtree_end[..nb];
    // the unchecked writes below rely on it (the matrices are public fields)
    for (name, m) in [
        ("dtau_dq", &*dtau_dq),
        ("dtau_dv", &*dtau_dv),
        ("mass_matrix", &*mass_matrix),
    ] {
        assert!(
            m.nrows() == nv && m.ncols() == nv,
            "rnea_derivatives: data.{name} is {}×{}, expected {nv}×{nv} (create Data with Data::new(&model))",
            m.nrows(),
            m.ncols()
        );
    }
    let (jac, dj, dvdq, dadq, dadv) = (
        &mut jac[..nv],
        &mut dj[..nv],
        &mut dvdq[..nv],
        &mut dadq[..nv],
        &mut dadv[..nv],
    );
    let (dfdq, dfdv, dfda, dytj) = (
        &mut dfdq[..nv],
        &mut dfdv[..nv],
        &mut dfda[..nv],
        &mut dytj[..nv],
    );

    // The base accelerates upwards at −g: gravity then acts on every body for free.
    ov[0] = Motion::ZERO;
    oa[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());

    // forward pass: world placements, velocities, accelerations, inertias, forces, and the
    // joint-space columns J, J̇, ∂v/∂q, ∂a/∂q, ∂a/∂v of every coordinate
    for i in 1..nb {
        let parent = parents[i];
        let kind = kinds[i].as_shape::<MULTI>();
        let start = model.idx_v_as::<MULTI>(i);
        let dofs = start..start + kind.nv_as::<MULTI>();
        placements[i] = placements[parent].compose(&joint_poses[i]);
        let world = &placements[i];
        let (v_parent, a_parent) = (ov[parent], oa[parent]);
        let mut vi = v_parent;
        let mut ai = a_parent;
        for c in dofs.clone() {
            jac[c] = kind.world_subspace_column(world, c - start);
        }
        if let Some((v, a)) = state {
            for c in dofs.clone() {
                vi += jac[c].scale(v[c]);
            }
            for c in dofs.clone() {
                // S is constant in the body frame: d/dt (J_c) = vᵢ × J_c
                ai += jac[c].scale(a[c]) + vi.cross_motion(&jac[c]).scale(v[c]);
            }
        }
        let yi = if options.after_minverse {
            oy[i]
        } else {
            model.inertias[i].transformed_by(world)
        };
        let mut fi = yi.mul_motion(&ai) + vi.cross_force(&yi.mul_motion(&vi));
        if let Some(fext) = fext {
            // the external force, held in the joint frame, in world coordinates
            fi = fi - world.act_force(&joint_force_in_body(model, i, &fext[i - 1]));
        }
        for c in dofs {
            let j = jac[c];
            dj[c] = vi.cross_motion(&j);
            // a change of q_c turns the subtree's joint axes and velocities about J_c: the
            // residual terms of v and a after the rigid rotation of the subtree
            dvdq[c] = v_parent.cross_motion(&j);
            dadq[c] = a_parent.cross_motion(&j) + v_parent.cross_motion(&dvdq[c]);
            dadv[c] = dj[c] + dvdq[c];
        }
        doy[i] = InertiaRate::new(&yi, &vi);
        ov[i] = vi;
        oa[i] = ai;
        oy[i] = yi;
        of[i] = fi;
    }

    // Pairs of coordinates on different branches of a tree couple through nothing.
    dtau_dq.fill(0.0);
    dtau_dv.fill(0.0);
    if options.mass_matrix {
        mass_matrix.fill(0.0);
    }

    // backward pass: subtree inertias, their rates and forces; each joint's rows over its
    // subtree's columns and its subtree's rows over its columns
    for i in (1..nb).rev() {
        let parent = parents[i];
        let kind = kinds[i].as_shape::<MULTI>();
        let start = model.idx_v_as::<MULTI>(i);
        let own_end = start + kind.nv_as::<MULTI>();
        let end = subtree_end[i];
        debug_assert!(end <= nv);
        let (yi, doyi, fi) = (&oy[i], &doy[i], of[i]);
        for c in start..own_end {
            let j = jac[c];
            tau[c] = j.dot(&fi);
            dfda[c] = yi.mul_motion(&j);
            dfdq[c] = doyi.mul_motion(&dvdq[c]) + yi.mul_motion(&dadq[c]);
            dfdv[c] = doyi.mul_motion(&j) + yi.mul_motion(&dadv[c]);
            dytj[c] = doyi.transpose_mul_motion(&j);
        }
        for c in start..own_end {
            let j = jac[c];
            // row c over the subtree's columns k (k ≥ c: the joint's own and the descendants')
            for k in start..end {
                // SAFETY: c < own_end ≤ end ≤ nv and k < end (the model's index tables), and the
                // three matrices are nv × nv (asserted above).
                if options.mass_matrix {
                    let m_ck = j.dot(&dfda[k]);
                    unsafe {
                        *mass_matrix.get_mut_unchecked(c, k) = m_ck;
                        *mass_matrix.get_mut_unchecked(k, c) = m_ck;
                    }
                }
                unsafe {
                    *dtau_dq.get_mut_unchecked(c, k) = j.dot(&dfdq[k]);
                    *dtau_dv.get_mut_unchecked(c, k) = j.dot(&dfdv[k]);
                }
            }
            // the descendants' rows r against column c (Ẏᵀ J has no linear part)
            let (dadq_c, dvdq_c, dadv_c) = (dadq[c], dvdq[c], dadv[c]);
            for r in own_end..end {
                let dq = dadq_c.dot(&dfda[r]) + dvdq_c.angular.dot(&dytj[r].angular);
                let dv = dadv_c.dot(&dfda[r]) + j.angular.dot(&dytj[r].angular);
                // SAFETY: as above, r < end ≤ nv
                unsafe {
                    *dtau_dq.get_mut_unchecked(r, c) = dq;
                    *dtau_dv.get_mut_unchecked(r, c) = dv;
                }
            }
        }
        // the subtree's force turns with joint c: what the ancestors' rows read
        for c in start..own_end {
            dfdq[c] += jac[c].cross_force(&fi);
        }
        if parent != 0 {
            let (yi, doyi) = (oy[i], doy[i]);
            oy[parent] += yi;
            doy[parent] += doyi;
            of[parent] += fi;
        }
    }
    // ∂a/∂q without the gravity offset (the body accelerations' derivative, which frame
    // acceleration derivatives read): the base's −g turned with each column
    for c in 0..nv {
        let j = jac[c];
        dadq[c].linear += model.gravity.cross(&j.angular);
    }
    // the rotors' torque armature · q̈ and inertia on M's diagonal
    if let Some((_, a)) = state
        && model.has_armature()
    {
        for ((t, armature), a) in tau.iter_mut().zip(&model.armature[..nv]).zip(a) {
            *t += armature * a;
        }
    }
    if options.mass_matrix {
        for (k, armature) in model.armature[..nv].iter().enumerate() {
            mass_matrix[(k, k)] += armature;
        }
    }
}

/// `Ẏ` of a body (or a subtree) in world coordinates: the 6×6 matrix (`[linear; angular]`) of
/// `m ↦ v ×* (Y m) − Y (v × m) + m ×* (Y v)`, the derivative of the force `Y a + v ×* Y v`
/// along a change of the motion of the frames that carry it (Pinocchio's `doYcrb`:
/// `Inertia::variation` plus the cross matrix of the momentum). Written out from
/// `Y = [m 1, −h×; h×, I]`, `v× = [ω× v×; 0 ω×]` and the momentum `(p, L) = Y v`, its blocks
/// are `[0, −2 p×; 0, A]` with `A = ω× I − I ω× − v× h× − h× v× − L×` (the linear-linear and
/// angular-linear blocks cancel by the Jacobi identity), so it is kept as `2p` and `A`: the
/// world-frame `Ẏ` acts on a motion's angular part alone. Sums over a subtree field by field.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InertiaRate {
    /// `2 p`, twice the linear momentum `m v − h × ω` (kg·m/s).
    pub twice_momentum: Vector3<f64>,
    /// The angular-angular block `A` (kg·m²/s).
    pub angular: Matrix3<f64>,
}

impl InertiaRate {
    /// No motion: zero.
    pub const ZERO: InertiaRate = InertiaRate {
        twice_momentum: Vector3::new(0.0, 0.0, 0.0),
        angular: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// `Ẏ` of inertia `y` moving with velocity `v`, both in the same (world) frame.
    #[inline]
    pub fn new(y: &Inertia, v: &Motion) -> InertiaRate {
        let momentum = y.mul_motion(v);
        let (w, lin, h) = (&v.angular, &v.linear, &y.first_moment);
        let wi = skew(w) * y.rotational;
        // −v× h× − h× v× = −(h vᵀ + v hᵀ) + 2 (v·h) 1, and ω× I − I ω× = ω× I + (ω× I)ᵀ
        let mut angular = wi + wi.transpose()
            - (h * lin.transpose() + lin * h.transpose())
            - skew(&momentum.angular);
        let d = 2.0 * lin.dot(h);
        angular.m11 += d;
        angular.m22 += d;
        angular.m33 += d;
        InertiaRate {
            twice_momentum: momentum.linear * 2.0,
            angular,
        }
    }

    /// `Ẏ m`, a force.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force::new(
            m.angular.cross(&self.twice_momentum),
            self.angular * m.angular,
        )
    }

    /// `Ẏᵀ m` (what pairs with a motion n in `mᵀ Ẏ n`), as a force.
    #[inline]
    pub fn transpose_mul_motion(&self, m: &Motion) -> Force {
        Force::new(
            Vector3::zeros(),
            self.twice_momentum.cross(&m.linear) + self.angular.tr_mul(&m.angular),
        )
    }

    /// The 6×6 matrix (`[linear; angular]`).
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-skew(&self.twice_momentum)));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.angular);
        m
    }
}

impl std::ops::AddAssign for InertiaRate {
    #[inline]
    fn add_assign(&mut self, o: InertiaRate) {
        self.twice_momentum += o.twice_momentum;
        self.angular += o.angular;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The written-out `Ẏ` equals `v×* Y − Y v× + (· ×* Y v)` built from 6×6 matrices.
    #[test]
    fn inertia_rate_matches_the_matrix_products() {
        let y = Inertia::from_com(
            2.5,
            Vector3::new(0.1, 0.2, -0.3),
            Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.4, 0.03, 0.02, 0.03, 0.5),
        )
        .transformed_by(&crate::Pose::from_xyz_rpy(
            [0.3, -0.2, 0.5],
            [0.4, -1.1, 2.0],
        ));
        let v = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.1, 0.7));
        let ym = y.to_matrix();
        let (w, l) = (skew(&v.angular), skew(&v.linear));
        let mut cross = Matrix6::zeros();
        cross.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        cross.fixed_view_mut::<3, 3>(0, 3).copy_from(&l);
        cross.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        let h = y.mul_motion(&v);
        let mut momentum_cross = Matrix6::zeros();
        momentum_cross
            .fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&-skew(&h.linear));
        momentum_cross
            .fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&-skew(&h.linear));
        momentum_cross
            .fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&-skew(&h.angular));
        let want = -cross.transpose() * ym - ym * cross + momentum_cross;
        let rate = InertiaRate::new(&y, &v);
        assert!((rate.to_matrix() - want).abs().max() < 1e-12);
        let m = Motion::new(Vector3::new(0.3, -0.2, 0.9), Vector3::new(1.5, -0.4, 0.2));
        let direct = rate.mul_motion(&m).to_vector6() - want * m.to_vector6();
        let transposed = rate.transpose_mul_motion(&m).to_vector6() - want.tr_mul(&m.to_vector6());
        assert!(direct.abs().max() < 1e-12 && transposed.abs().max() < 1e-12);
    }
}
