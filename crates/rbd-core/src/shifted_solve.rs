//! `(M² + μ²I)⁻¹x` in O(n) per vector, without forming M: the articulated-body factorisation of
//! the complex-shifted inertia `M + iμI`, then one complex solve.
//!
//! For real x and symmetric M, `(M + iμI)⁻¹ = (M − iμI)(M² + μ²I)⁻¹`, so
//! `Im((M + iμI)⁻¹x) = −μ(M² + μ²I)⁻¹x`. `M + iμI` is M with an armature iμ on every joint:
//! the articulated-body recursion of [`crate::ArticulatedSolver`] with `D = SᵀIᴬS + iμ`, whose
//! articulated inertias are then complex symmetric (transposes, never conjugates: the algebra is
//! that of the real recursion over ℂ). The imaginary parts are computed from imaginary parts
//! only, so they keep their relative accuracy as μ → 0.
//!
//! The rotor inertia ([`Model::armature`]) adds to each pivot, `D = SᵀIᴬS + armature + iμ`, as in
//! the real recursion; a joint of several coordinates (planar, free flyer) has the complex
//! nv×nv pivot block `D = Sᵀ Iᴬ S + diag(armature) + iμI`, inverted once (padded to 6×6 with
//! the identity, as in [`crate::joint_block`]).
//!
//! This is the weight of the damped squared-torque method: `(1 − β)I + βMᵀM = β(M² + μ²I)` with
//! `μ² = (1 − β)/β`. Costs about four real ABA inertia passes to factor, four RNEA-like passes per
//! solve. Allocates nothing after [`ShiftedSolver::new`].

use nalgebra::{Complex, Matrix6, Vector6};

use crate::articulated_solve::ArticulatedSolver;
use crate::model::Model;

type C = Complex<f64>;

/// The articulated-body factorisation of `M(q) + iμI` at the configuration of an
/// [`ArticulatedSolver`], and the buffers of its solves.
#[derive(Clone, Debug)]
pub struct ShiftedSolver {
    /// Force transform `λ(i)X*ᵢ` of each body (from the body to its parent), 6×6.
    transforms: Vec<Matrix6<f64>>,
    /// Complex articulated inertias.
    articulated: Vec<Matrix6<C>>,
    /// `U = Iᴬ S` per body.
    u: Vec<Vector6<C>>,
    /// `D = SᵀIᴬS + iμ` per body.
    d: Vec<C>,
    /// Per-body complex 6-vector scratch (bias forces, then accelerations).
    vectors: Vec<Vector6<C>>,
    /// Per-DOF scratch.
    torque: Vec<C>,
    /// Per joint block (nv > 1), `U = Iᴬ S` in its first nv columns.
    block_u: Vec<Matrix6<C>>,
    /// Per joint block, `D⁻¹` in its leading nv×nv block, zero elsewhere.
    block_inverse: Vec<Matrix6<C>>,
    /// μ of the last factorisation (N·m·s²/rad: the units of M), NaN before the first.
    mu: f64,
}

impl ShiftedSolver {
    /// Buffers for `model` (nothing factored yet).
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let zero = C::new(0.0, 0.0);
        Self {
            transforms: vec![Matrix6::zeros(); nb],
            articulated: vec![Matrix6::from_element(zero); nb],
            u: vec![Vector6::from_element(zero); nb],
            d: vec![zero; nb],
            vectors: vec![Vector6::from_element(zero); nb],
            torque: vec![zero; model.nv()],
            block_u: vec![Matrix6::from_element(zero); nb],
            block_inverse: vec![Matrix6::from_element(zero); nb],
            mu: f64::NAN,
        }
    }

    /// μ of the last [`factor`](Self::factor) (NaN before the first).
    pub fn shift(&self) -> f64 {
        self.mu
    }

    /// Factors `M + iμI` at the configuration `base` was factored at; `mu` > 0 (finite).
    /// Every pivot `D` has imaginary part μ, so none is zero. Panics if `base` was not factored
    /// or does not fit `model`, or if μ is not positive.
    pub fn factor(&mut self, model: &Model, base: &ArticulatedSolver, mu: f64) {
        assert!(
            mu > 0.0 && mu.is_finite(),
            "ShiftedSolver: the shift must be positive and finite, found {mu}"
        );
        assert!(
            base.is_factored() && base.dof() == model.nv() && self.torque.len() == model.nv(),
            "ShiftedSolver: factor the ArticulatedSolver of this model first"
        );
        self.mu = mu;
        let zero = C::new(0.0, 0.0);
        for i in model.bodies() {
            self.transforms[i] = base.poses[i].force_matrix();
            self.articulated[i] = model.inertias[i].to_matrix().map(C::from);
        }
        for i in model.bodies().rev() {
            let parent = model.parents[i];
            let kind = model.kinds[i];
            if !kind.is_unit() {
                // a joint block: U = Iᴬ S, D = Sᵀ Iᴬ S + diag(armature) + iμI (the identity in
                // the padding); D is invertible since its imaginary part μI is definite
                let ia = self.articulated[i];
                let (nv, dof) = (kind.nv(), model.idx_v(i));
                let mut u = Matrix6::from_element(zero);
                let mut d = Matrix6::identity();
                for a in 0..nv {
                    u.set_column(a, &ia.column(kind.subspace_row(a)));
                    for b in 0..nv {
                        d[(a, b)] = ia[(kind.subspace_row(a), kind.subspace_row(b))];
                    }
                    d[(a, a)] += C::new(model.armature()[dof + a], mu);
                }
                let mut d_inv = d
                    .try_inverse()
                    .expect("Sᵀ Iᴬ S + iμI with Iᴬ real symmetric and μ > 0 is invertible");
                for k in nv..6 {
                    d_inv.set_column(k, &Vector6::from_element(zero));
                    d_inv.set_row(k, &Vector6::from_element(zero).transpose());
                }
                self.block_u[i] = u;
                self.block_inverse[i] = d_inv;
                if parent != 0 {
                    let reduced = ia - u * d_inv * u.transpose();
                    let x = self.transforms[i].map(C::from);
                    self.articulated[parent] += x * reduced * x.transpose();
                }
                continue;
            }
            let k = model.kinds[i].subspace_row(0);
            let u = self.articulated[i].column(k).into_owned();
            let d = u[k] + C::new(model.armature()[model.idx_v(i)], mu);
            self.u[i] = u;
            self.d[i] = d;
            if parent != 0 {
                let ia = self.articulated[i] - u * (u.transpose() / d);
                let x = self.transforms[i].map(C::from);
                self.articulated[parent] += x * ia * x.transpose();
            }
        }
    }

    /// `x ← (M² + μ²I)⁻¹ x` (x real, length nv; M in kg·m², so x/μ² is its unit) at the factored
    /// configuration and shift; O(n).
    pub fn solve_squared_in_place(&mut self, model: &Model, x: &mut [f64]) {
        assert!(
            self.mu > 0.0 && x.len() == model.nv(),
            "ShiftedSolver: factor first, and pass one entry per DOF"
        );
        let zero = C::new(0.0, 0.0);
        // backward: bias forces under torques x
        self.vectors.fill(Vector6::from_element(zero));
        for i in model.bodies().rev() {
            let dof = model.idx_v(i);
            let parent = model.parents[i];
            let kind = model.kinds[i];
            if !kind.is_unit() {
                let mut u = Vector6::from_element(zero);
                for k in 0..kind.nv() {
                    u[k] = C::from(x[dof + k]) - self.vectors[i][kind.subspace_row(k)];
                    self.torque[dof + k] = u[k];
                }
                if parent != 0 {
                    let pa = self.vectors[i] + self.block_u[i] * (self.block_inverse[i] * u);
                    let moved = self.transforms[i].map(C::from) * pa;
                    self.vectors[parent] += moved;
                }
                continue;
            }
            let k = model.kinds[i].subspace_row(0);
            let u = C::from(x[dof]) - self.vectors[i][k];
            self.torque[dof] = u;
            if parent != 0 {
                let pa = self.vectors[i] + self.u[i] * (u / self.d[i]);
                let moved = self.transforms[i].map(C::from) * pa;
                self.vectors[parent] += moved;
            }
        }
        // forward: accelerations (the motion transform parent → body is the force transform's
        // transpose); the base at rest
        self.vectors[0] = Vector6::from_element(zero);
        for i in model.bodies() {
            let dof = model.idx_v(i);
            let parent = model.parents[i];
            let mut a = self.transforms[i].transpose().map(C::from) * self.vectors[parent];
            let kind = model.kinds[i];
            if !kind.is_unit() {
                let mut u = Vector6::from_element(zero);
                for k in 0..kind.nv() {
                    u[k] = self.torque[dof + k];
                }
                let xdd = self.block_inverse[i] * (u - self.block_u[i].transpose() * a);
                for k in 0..kind.nv() {
                    a[kind.subspace_row(k)] += xdd[k];
                    x[dof + k] = -xdd[k].im / self.mu;
                }
                self.vectors[i] = a;
                continue;
            }
            let k = model.kinds[i].subspace_row(0);
            let xdd = (self.torque[dof] - self.u[i].dot(&a)) / self.d[i];
            a[k] += xdd;
            self.vectors[i] = a;
            // Im((M + iμ)⁻¹x) = −μ (M² + μ²)⁻¹x
            x[dof] = -xdd.im / self.mu;
        }
    }
}
