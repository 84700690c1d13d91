//! The configuration space: `integrate` (q ⊕ v dt) and `difference` (q₁ ⊖ q₀), joint by joint
//! through [`JointKind::integrate`] and [`JointKind::difference`]. On a fixed-base model they
//! are `q + v dt` and `q₁ − q₀`; a floating base moves on SE(3) (Pinocchio's `integrate` and
//! `difference`). Allocate nothing.

use crate::joint::JointKind;
use crate::model::Model;

/// Panics naming `what` and `name` unless a vector has its `expected` length for `model`.
pub(crate) fn check(what: &str, model: &Model, name: &str, found: usize, expected: usize) {
    assert!(
        found == expected,
        "{what}: `{name}` has {found} entries, expected {expected}; model '{}' has {} DOF and {} position coordinates",
        model.name(),
        model.nv(),
        model.nq()
    );
}

/// `out = q ⊕ v dt`: the configuration reached from `q` (length nq) moving at the constant
/// velocity `v` (length nv; rad/s, m/s, a floating base's body twist) for `dt` seconds.
/// Panics if a length does not fit `model`.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) {
    check("integrate", model, "q", q.len(), model.nq());
    check("integrate", model, "v", v.len(), model.nv());
    check("integrate", model, "out", out.len(), model.nq());
    for i in model.bodies() {
        let kind = model.joint_kind(i);
        let (iq, iv) = (model.idx_q(i), model.idx_v(i));
        let (nq, nv) = (kind.nq(), kind.nv());
        kind.integrate(&q[iq..][..nq], &v[iv..][..nv], dt, &mut out[iq..][..nq]);
    }
}

/// `out = q1 ⊖ q0` (length nv): the constant velocity that takes `q0` to `q1` in one second, the
/// inverse of [`integrate`] (`integrate(q0, difference(q0, q1), 1) = q1`). Panics if a length
/// does not fit `model`.
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    check("difference", model, "q0", q0.len(), model.nq());
    check("difference", model, "q1", q1.len(), model.nq());
    check("difference", model, "out", out.len(), model.nv());
    for i in model.bodies() {
        let kind = model.joint_kind(i);
        let (iq, iv) = (model.idx_q(i), model.idx_v(i));
        let (nq, nv) = (kind.nq(), kind.nv());
        kind.difference(&q0[iq..][..nq], &q1[iq..][..nq], &mut out[iv..][..nv]);
    }
}

/// `out = ξ̇` (length nv): the rate of the local coordinates ξ of `q = q₀ ⊕ ξ` (length nv) at
/// velocity `v`, to the order a fourth-order Runge–Kutta–Munthe-Kaas step needs
/// ([`JointKind::local_rate`]: `v` on a fixed base). Panics if a length does not fit `model`.
pub fn local_rate(model: &Model, xi: &[f64], v: &[f64], out: &mut [f64]) {
    check("local_rate", model, "xi", xi.len(), model.nv());
    check("local_rate", model, "v", v.len(), model.nv());
    check("local_rate", model, "out", out.len(), model.nv());
    for i in model.bodies() {
        let kind: JointKind = model.joint_kind(i);
        let (iv, nv) = (model.idx_v(i), kind.nv());
        kind.local_rate(&xi[iv..][..nv], &v[iv..][..nv], &mut out[iv..][..nv]);
    }
}
