//! Products with the joint-space inertia M(q) and its inverse in O(n) per vector, without
//! forming M: the articulated-body factorisation of one configuration, then recursive solves.
//!
//! M⁻¹x is what ABA returns for torques x at zero velocity and zero gravity (RBDA Table 7.1
//! with `v = 0`, `c = 0`, `pᴬ = 0`); its articulated inertias `Iᴬ`, `U = Iᴬ S` and
//! `D = Sᵀ Iᴬ S` depend on q alone. [`ArticulatedSolver::factor`] runs the backward pass that
//! builds them once (the cost of one ABA's inertia pass); each
//! [`solve_in_place`](ArticulatedSolver::solve_in_place) then runs only the two vector passes:
//!
//! ```text
//! backward, i = n..1:  uᵢ = xᵢ − Sᵢᵀpᵢ;   p_λ(i) += ᵢX_λᵀ (pᵢ + Uᵢ uᵢ / Dᵢ)     (p starts at 0)
//! forward,  i = 1..n:  aᵢ = ᵢX_λ a_λ(i);   ẍᵢ = (uᵢ − Uᵢᵀaᵢ) / Dᵢ;   aᵢ += Sᵢ ẍᵢ  (a₀ = 0)
//! ```
//!
//! Mx is RNEA at zero velocity and zero gravity with accelerations x
//! ([`apply`](ArticulatedSolver::apply)): `aᵢ = ᵢX_λ a_λ(i) + Sᵢxᵢ`, `fᵢ = Iᵢaᵢ` forward,
//! `(Mx)ᵢ = Sᵢᵀfᵢ`, `f_λ(i) += ᵢX_λᵀfᵢ` backward.
//!
//! The rotor inertia ([`Model::armature`]) is joint-space inertia: it adds to each pivot D
//! (and to `(Mx)ᵢ` as `armatureᵢ xᵢ`), as in [`crate::aba()`]. A joint of several coordinates
//! (planar, free flyer, anywhere in the tree) has an nv×nv pivot block
//! `D = Sᵀ Iᴬ S + diag(armature)`, inverted once by Cholesky ([`crate::joint_block`]).
//!
//! Costs, n bodies: factor ≈ one ABA (two 6×6 products per body), a solve or a product ≈ one
//! RNEA without velocities (a few 6-vector transforms per body). Allocates nothing after
//! [`ArticulatedSolver::new`].

use nalgebra::{Matrix6, Vector6};

use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::joint_block;
use crate::joint_poses::update_joint_poses;
use crate::model::Model;
use crate::model::no_inertia;
use crate::spatial::{Force, Motion, Pose};

/// The articulated-body factorisation of M(q) at one configuration, and the buffers of its
/// O(n) solves and products. Build once per model with [`new`](Self::new), then
/// [`factor`](Self::factor) at each q.
#[derive(Clone, Debug)]
pub struct ArticulatedSolver {
    /// `parent_M_body` at the factored q (a copy, so that solves need no [`Data`]).
    pub(crate) poses: Vec<Pose>,
    /// Articulated inertias Iᴬ, 6×6 `[linear; angular]`, body frames (kg, kg·m, kg·m²).
    articulated: Vec<Matrix6<f64>>,
    /// `U = Iᴬ S` per body, as a force (body frame).
    u: Vec<Force>,
    /// `D = Sᵀ Iᴬ S` per body (kg·m² or kg).
    d: Vec<f64>,
    /// Per-body force scratch (`pᴬ` of a solve, `f` of a product).
    forces: Vec<Force>,
    /// Per-body motion scratch (accelerations).
    motions: Vec<Motion>,
    /// Per-DOF scratch `u = x − Sᵀpᴬ`.
    torque: Vec<f64>,
    /// Per joint block (nv > 1), `U = Iᴬ S` in its first nv columns.
    block_u: Vec<Matrix6<f64>>,
    /// Per joint block, `D⁻¹` in its leading nv×nv block.
    block_inverse: Vec<Matrix6<f64>>,
    /// Whether [`factor`](Self::factor) succeeded since the last change of q.
    factored: bool,
}

impl ArticulatedSolver {
    /// Buffers for `model` (nothing factored yet).
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        Self {
            poses: vec![Pose::IDENTITY; nb],
            articulated: vec![Matrix6::zeros(); nb],
            u: vec![Force::ZERO; nb],
            d: vec![0.0; nb],
            forces: vec![Force::ZERO; nb],
            motions: vec![Motion::ZERO; nb],
            torque: vec![0.0; model.nv()],
            block_u: vec![Matrix6::zeros(); nb],
            block_inverse: vec![Matrix6::zeros(); nb],
            factored: false,
        }
    }

    /// Degrees of freedom n of the model this solver was built for.
    pub fn dof(&self) -> usize {
        self.torque.len()
    }

    /// Whether the last [`factor`](Self::factor) succeeded (solves and products need it).
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Factors M(q) at joint positions `q` (length nq): joint placements, then the backward
    /// pass of articulated inertias. Writes `data.joint_poses` (and the sin/cos of q).
    ///
    /// Fails with [`DynamicsError::NoInertia`], naming the joint, when the bodies a joint moves
    /// have no inertia along its motion (M singular), as [`crate::aba()`] does. Panics if
    /// `data`, `q` or this solver does not fit `model`.
    pub fn factor(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        check_inputs("ArticulatedSolver::factor", model, data, Some(q), &[]);
        update_joint_poses(model, data, q);
        self.factor_at_poses(model, data)
    }

    /// [`factor`](Self::factor) at the joint poses already in `data.joint_poses` (a
    /// [`crate::StateKinematics`] of this state holds them); `data` was checked against `model`.
    pub(crate) fn factor_at_poses(
        &mut self,
        model: &Model,
        data: &Data,
    ) -> Result<(), DynamicsError> {
        self.check_fits(model);
        self.factored = false;
        let nb = model.nbodies();
        self.poses[..nb].copy_from_slice(&data.joint_poses[..nb]);
        for i in model.bodies() {
            self.articulated[i] = model.inertias[i].to_matrix();
        }
        for i in model.bodies().rev() {
            let kind = model.kinds[i];
            let parent = model.parents[i];
            if !kind.is_unit() {
                // a joint block: U = Iᴬ S, D = Sᵀ Iᴬ S + diag(armature), the parent sees
                // Iᴬ − U D⁻¹ Uᵀ
                let inertia = self.articulated[i];
                let dofs = model.idx_v(i)..model.idx_v(i) + kind.nv();
                let armature = &model.armature()[dofs];
                self.block_inverse[i] =
                    joint_block::inverse(kind, &inertia, armature, data.aba_singular_pivot)
                        .map_err(|pivot| no_inertia(model, i, pivot))?;
                self.block_u[i] = joint_block::columns(kind, &inertia);
                if parent != 0 {
                    let u = self.block_u[i];
                    let ia = inertia - u * self.block_inverse[i] * u.transpose();
                    self.articulated[parent] += self.poses[i].act_inertia_matrix(&ia);
                }
                continue;
            }
            // one-DOF joints: S = e_k, U = column k of Iᴬ, D its k-th entry plus the rotor's
            let k = kind.subspace_row(0);
            let u = self.articulated[i].column(k).into_owned();
            let d = u[k] + model.armature()[model.idx_v(i)];
            if d <= data.aba_singular_pivot {
                return Err(no_inertia(model, i, d));
            }
            self.u[i] = Force::from_vector6(&u);
            self.d[i] = d;
            if parent != 0 {
                // the inertia the parent feels through the joint: Iᴬ − U Uᵀ / D
                let ia = self.articulated[i] - u * (u.transpose() / d);
                self.articulated[parent] += self.poses[i].act_inertia_matrix(&ia);
            }
        }
        self.factored = true;
        Ok(())
    }

    /// `x ← M⁻¹ x` (x length nv: torques in N·m or N, out accelerations in rad/s² or m/s²) at
    /// the factored configuration; O(n). Panics if nothing was factored or `x` has the wrong
    /// length.
    pub fn solve_in_place(&mut self, model: &Model, x: &mut [f64]) {
        self.check_ready(model, x.len());
        let nb = model.nbodies();
        self.forces[..nb].fill(Force::ZERO);
        // backward: the bias force each subtree hands to its parent under torques x
        for i in model.bodies().rev() {
            let kind = model.kinds[i];
            let dof = model.idx_v(i);
            if !kind.is_unit() {
                // u = x − Sᵀ pᴬ (nv entries); the parent receives pᴬ + U D⁻¹ u
                let nv = kind.nv();
                let mut u = -joint_block::select(kind, &self.forces[i].to_vector6());
                for (uk, xk) in u.iter_mut().zip(&x[dof..dof + nv]) {
                    *uk += xk;
                }
                self.torque[dof..dof + nv].copy_from_slice(&u.as_slice()[..nv]);
                let parent = model.parents[i];
                if parent != 0 {
                    let pa =
                        self.forces[i].to_vector6() + self.block_u[i] * (self.block_inverse[i] * u);
                    let moved = self.poses[i].act_force(&Force::from_vector6(&pa));
                    self.forces[parent] += moved;
                }
                continue;
            }
            let u = x[dof] - kind.project_row(&self.forces[i], 0);
            self.torque[dof] = u;
            let parent = model.parents[i];
            if parent != 0 {
                let pa = self.forces[i] + self.u[i].scale(u / self.d[i]);
                let moved = self.poses[i].act_force(&pa);
                self.forces[parent] += moved;
            }
        }
        // forward: accelerations from the base (at rest, no gravity) outwards
        self.motions[0] = Motion::ZERO;
        for i in model.bodies() {
            let kind = model.kinds[i];
            let dof = model.idx_v(i);
            let a = self.poses[i].inv_act_motion(&self.motions[model.parents[i]]);
            if !kind.is_unit() {
                // ẍ = D⁻¹ (u − Uᵀ a), a += S ẍ
                let nv = kind.nv();
                let a6 = a.to_vector6();
                let mut u = Vector6::zeros();
                u.as_mut_slice()[..nv].copy_from_slice(&self.torque[dof..dof + nv]);
                let xdd = self.block_inverse[i] * (u - self.block_u[i].tr_mul(&a6));
                self.motions[i] = Motion::from_vector6(&(a6 + joint_block::expand(kind, &xdd)));
                x[dof..dof + nv].copy_from_slice(&xdd.as_slice()[..nv]);
                continue;
            }
            let xdd = (self.torque[dof] - a.dot(&self.u[i])) / self.d[i];
            self.motions[i] = a + kind.motion(&[xdd]);
            x[dof] = xdd;
        }
    }

    /// `out = M x` (x accelerations, out torques; both length nv) at the factored
    /// configuration; O(n). Panics if nothing was factored or a length is wrong.
    pub fn apply(&mut self, model: &Model, x: &[f64], out: &mut [f64]) {
        self.check_ready(model, x.len());
        self.check_ready(model, out.len());
        // forward: accelerations of every body under joint accelerations x, and I a
        self.motions[0] = Motion::ZERO;
        for i in model.bodies() {
            let kind = model.kinds[i];
            let dof = model.idx_v(i);
            let a = self.poses[i].inv_act_motion(&self.motions[model.parents[i]])
                + kind.motion(&x[dof..dof + kind.nv()]);
            self.forces[i] = model.inertias[i].mul_motion(&a);
            self.motions[i] = a;
        }
        // backward: project onto each joint, hand the rest to the parent
        for i in model.bodies().rev() {
            let (kind, dof) = (model.kinds[i], model.idx_v(i));
            kind.project(&self.forces[i], &mut out[dof..dof + kind.nv()]);
            // the rotor's torque, armature · ẍ, is joint-space only: not handed to the parent
            for (o, (xk, armature)) in out[dof..dof + kind.nv()]
                .iter_mut()
                .zip(x[dof..dof + kind.nv()].iter().zip(&model.armature()[dof..]))
            {
                *o += armature * xk;
            }
            let parent = model.parents[i];
            if parent != 0 {
                let moved = self.poses[i].act_force(&self.forces[i]);
                self.forces[parent] += moved;
            }
        }
    }

    fn check_fits(&self, model: &Model) {
        if self.poses.len() != model.nbodies() || self.torque.len() != model.nv() {
            panic!(
                "ArticulatedSolver: built for {} bodies and {} DOF; model '{}' has {} bodies and {} DOF (create it with ArticulatedSolver::new(&model))",
                self.poses.len(),
                self.torque.len(),
                model.name(),
                model.nbodies(),
                model.nv()
            );
        }
    }

    #[track_caller]
    fn check_ready(&self, model: &Model, len: usize) {
        self.check_fits(model);
        assert!(
            self.factored,
            "ArticulatedSolver: factor(model, data, q) must succeed before a solve or product"
        );
        assert_eq!(
            len,
            model.nv(),
            "ArticulatedSolver: vector of {len} entries, model '{}' has {} DOF",
            model.name(),
            model.nv()
        );
    }
}
