//! The Jacobians of the configuration maps on the tangent spaces, Pinocchio's `dIntegrate` and
//! `dDifference`: what a user chains with the dynamics' derivatives (taken with respect to a
//! perturbation `q ⊕ δq`, δq ∈ ℝ^nv) to differentiate through `integrate` and `difference`.
//! Both are block diagonal, one nv_j × nv_j block per joint
//! ([`JointKind::integrate_jacobians`], [`JointKind::difference_jacobians`]): identity blocks on
//! a fixed-base model of one-DOF joints. Allocate nothing.
//!
//! [`JointKind::integrate_jacobians`]: crate::JointKind::integrate_jacobians
//! [`JointKind::difference_jacobians`]: crate::JointKind::difference_jacobians

use faer::MatMut;
use nalgebra::Matrix6;

use crate::configuration::check as check_vector;
use crate::model::Model;

fn check_matrix(what: &str, model: &Model, name: &str, m: &MatMut<'_, f64>) {
    let n = model.nv();
    assert!(
        m.nrows() == n && m.ncols() == n,
        "{what}: `{name}` is {}×{}, expected {n}×{n} (nv × nv) for model '{}'",
        m.nrows(),
        m.ncols(),
        model.name()
    );
}

/// Writes the top-left nv × nv of a joint's 6×6 `block` at (`iv`, `iv`) of `out`.
fn write_diagonal_block(out: &mut MatMut<'_, f64>, iv: usize, nv: usize, block: &Matrix6<f64>) {
    for a in 0..nv {
        for b in 0..nv {
            out[(iv + a, iv + b)] = block[(a, b)];
        }
    }
}

/// The Jacobians of `q ⊕ v dt` ([`crate::integrate`]) with respect to q (`d_q`) and v (`d_v`),
/// nv × nv each, on the tangent spaces (Pinocchio's `dIntegrate(model, q, v dt, ARG0 / ARG1)`,
/// with the factor dt in `d_v`): to first order
/// `(q ⊕ δq) ⊕ v dt = (q ⊕ v dt) ⊕ d_q δq` and `q ⊕ (v + δv) dt = (q ⊕ v dt) ⊕ d_v δv`, the
/// perturbations in each joint's body frame as v is. Every entry is written (zero off the
/// joints' diagonal blocks). Panics if a length does not fit `model`.
pub fn integrate_jacobians(
    model: &Model,
    q: &[f64],
    v: &[f64],
    dt: f64,
    mut d_q: MatMut<'_, f64>,
    mut d_v: MatMut<'_, f64>,
) {
    check_vector("integrate_jacobians", model, "q", q.len(), model.nq());
    check_vector("integrate_jacobians", model, "v", v.len(), model.nv());
    check_matrix("integrate_jacobians", model, "d_q", &d_q);
    check_matrix("integrate_jacobians", model, "d_v", &d_v);
    d_q.fill(0.0);
    d_v.fill(0.0);
    for i in model.bodies() {
        let kind = model.joint_kind(i);
        let (iq, iv, nv) = (model.idx_q(i), model.idx_v(i), kind.nv());
        let (block_q, block_v) =
            kind.integrate_jacobians(&q[iq..][..kind.nq()], &v[iv..][..nv], dt);
        write_diagonal_block(&mut d_q, iv, nv, &block_q);
        write_diagonal_block(&mut d_v, iv, nv, &block_v);
    }
}

/// The Jacobians of `q1 ⊖ q0` ([`crate::difference`]) with respect to q0 (`d_q0`) and q1
/// (`d_q1`), nv × nv each, on the tangent spaces (Pinocchio's
/// `dDifference(model, q0, q1, ARG0 / ARG1)`): to first order
/// `q1 ⊖ (q0 ⊕ δ0) = (q1 ⊖ q0) + d_q0 δ0` and `(q1 ⊕ δ1) ⊖ q0 = (q1 ⊖ q0) + d_q1 δ1`. Every
/// entry is written (zero off the joints' diagonal blocks; `−I` and `I` on a model of one-DOF
/// joints). A free flyer's blocks are those of SE(3)'s log, defined while its rotation from q0
/// to q1 is below π. Panics if a length does not fit `model`.
pub fn difference_jacobians(
    model: &Model,
    q0: &[f64],
    q1: &[f64],
    mut d_q0: MatMut<'_, f64>,
    mut d_q1: MatMut<'_, f64>,
) {
    check_vector("difference_jacobians", model, "q0", q0.len(), model.nq());
    check_vector("difference_jacobians", model, "q1", q1.len(), model.nq());
    check_matrix("difference_jacobians", model, "d_q0", &d_q0);
    check_matrix("difference_jacobians", model, "d_q1", &d_q1);
    d_q0.fill(0.0);
    d_q1.fill(0.0);
    for i in model.bodies() {
        let kind = model.joint_kind(i);
        let (iq, iv, nq, nv) = (model.idx_q(i), model.idx_v(i), kind.nq(), kind.nv());
        let (block_0, block_1) = kind.difference_jacobians(&q0[iq..][..nq], &q1[iq..][..nq]);
        write_diagonal_block(&mut d_q0, iv, nv, &block_0);
        write_diagonal_block(&mut d_q1, iv, nv, &block_1);
    }
}
