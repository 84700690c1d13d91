//! One semi-implicit Euler step on the manifold and its Jacobians (`rbd_core::EulerStep`):
//! the step equals its definition (ABA, then v, then `integrate`), and A = ∂x_next/∂x,
//! B = ∂x_next/∂u agree with central differences of the step on the tangent spaces, on the
//! iiwa with external forces and on random trees of every joint kind (free flyers and planar
//! joints anywhere).

mod common;

use common::assert_close;
use common::random_robot::mixed_model_and_state;
use faer::Mat;
use proptest::prelude::*;
use rbd_core::{Data, EulerStep, Force, Model, aba, difference, integrate};

/// A state and torque (q, v, τ).
type State<'a> = (&'a [f64], &'a [f64], &'a [f64]);

/// The step without derivatives, from its definition.
fn step(
    model: &Model,
    data: &mut Data,
    (q, v, tau): State<'_>,
    fext: Option<&[Force]>,
    dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    let ddq = match fext {
        Some(f) => {
            rbd_core::aba_with_forces(model, data, q, v, tau, f).unwrap();
            data.ddq.clone()
        }
        None => aba(model, data, q, v, tau).unwrap().to_vec(),
    };
    let v_next: Vec<f64> = v.iter().zip(&ddq).map(|(v, a)| v + dt * a).collect();
    let mut q_next = vec![0.0; model.nq()];
    integrate(model, q, &v_next, dt, &mut q_next);
    (q_next, v_next)
}

/// Central differences with h = 1e-6: truncation O(h²) ≈ 1e-12 times third derivatives of
/// the dynamics of order 1–100 on these random trees, round-off O(ε/h) ≈ 1e-10 times q̈ of
/// order 10–100: 1e-6 relative to the largest entry leaves margin for both, and a missing
/// term (D_q, the identity in ∂v_next/∂v, a dt) is off by far more.
const H: f64 = 1e-6;
const FD_TOL: f64 = 1e-6;

fn check(model: &Model, q: &[f64], v: &[f64], tau: &[f64], fext: Option<&[Force]>, dt: f64) {
    let (nq, n) = (model.nq(), model.nv());
    let mut data = Data::new(model);
    let mut euler = EulerStep::new(model, dt);
    euler.linearize(model, &mut data, q, v, tau, fext).unwrap();
    // the step is its definition on the q̈ that the ABA derivatives leave in `data`
    let ddq = data.ddq.clone();
    let v_def: Vec<f64> = v.iter().zip(&ddq).map(|(v, a)| v + dt * a).collect();
    let mut q_def = vec![0.0; nq];
    integrate(model, q, &v_def, dt, &mut q_def);
    assert_close("v_next", euler.v_next(), &v_def, 1e-15);
    assert_close("q_next", euler.q_next(), &q_def, 1e-15);
    // and that q̈, M⁻¹(τ − N), is ABA's recursion's to round-off: two backward-stable solves
    // of M q̈ = τ − N differ by about κ(M) ε ‖q̈‖ (κ in the max norm, from M and the M⁻¹ at
    // hand), not bit for bit; random trees reach κ ~ 1e4, so a fixed 1e-12 would be flaky
    let minv = data.minv.clone();
    let mass = rbd_core::crba(model, &mut data, q).clone();
    let row_norm = |m: &Mat<f64>| {
        (0..n)
            .map(|r| (0..n).map(|c| m[(r, c)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let kappa = row_norm(&mass) * row_norm(&minv);
    let aba_ddq = match fext {
        Some(f) => rbd_core::aba_with_forces(model, &mut data, q, v, tau, f).unwrap(),
        None => aba(model, &mut data, q, v, tau).unwrap(),
    }
    .to_vec();
    assert_close("q̈", &ddq, &aba_ddq, 64.0 * kappa * f64::EPSILON);
    // columns: δq_c, δv_c, δu_c; rows: (q_next ⊖ q_next(0), v_next − v_next(0)) / 2h
    let mut a_fd = Mat::<f64>::zeros(2 * n, 2 * n);
    let mut b_fd = Mat::<f64>::zeros(2 * n, n);
    let mut dq = vec![0.0; n];
    let (mut qp, mut qm) = (vec![0.0; nq], vec![0.0; nq]);
    for c in 0..n {
        let mut e = vec![0.0; n];
        e[c] = H;
        let plus =
            |x: &[f64], s: f64| -> Vec<f64> { x.iter().zip(&e).map(|(x, e)| x + s * e).collect() };
        integrate(model, q, &e, 1.0, &mut qp);
        integrate(model, q, &e, -1.0, &mut qm);
        let (vp, vm, up, um) = (plus(v, 1.0), plus(v, -1.0), plus(tau, 1.0), plus(tau, -1.0));
        let cases: [(State<'_>, State<'_>); 3] = [
            ((&qp, v, tau), (&qm, v, tau)),
            ((q, &vp, tau), (q, &vm, tau)),
            ((q, v, &up), (q, v, &um)),
        ];
        for (which, (plus_state, minus_state)) in cases.into_iter().enumerate() {
            let (qn1, vn1) = step(model, &mut data, plus_state, fext, dt);
            let (qn0, vn0) = step(model, &mut data, minus_state, fext, dt);
            difference(model, &qn0, &qn1, &mut dq);
            for r in 0..n {
                let (dq_r, dv_r) = (dq[r] / (2.0 * H), (vn1[r] - vn0[r]) / (2.0 * H));
                match which {
                    0 => (a_fd[(r, c)], a_fd[(n + r, c)]) = (dq_r, dv_r),
                    1 => (a_fd[(r, n + c)], a_fd[(n + r, n + c)]) = (dq_r, dv_r),
                    _ => (b_fd[(r, c)], b_fd[(n + r, c)]) = (dq_r, dv_r),
                }
            }
        }
    }
    let rows = |m: faer::MatRef<'_, f64>| -> Vec<f64> {
        (0..m.nrows())
            .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
            .collect()
    };
    assert_close(
        "A = ∂x_next/∂x",
        &rows(euler.state_jacobian()),
        &rows(a_fd.as_ref()),
        FD_TOL,
    );
    assert_close(
        "B = ∂x_next/∂u",
        &rows(euler.control_jacobian()),
        &rows(b_fd.as_ref()),
        FD_TOL,
    );
}

#[test]
fn the_iiwa_step_matches_finite_differences_with_and_without_external_forces() {
    let model = Model::from_urdf_file(common::robot_path("iiwa.urdf")).unwrap();
    let q = [0.3, 0.6, -0.4, -1.2, 0.5, 0.9, -0.2];
    let v = [0.5, -0.3, 0.8, 0.1, -0.6, 0.4, 1.0];
    let tau = [1.0, -20.0, 3.0, 8.0, -0.5, 0.2, 0.1];
    check(&model, &q, &v, &tau, None, 0.01);
    let fext: Vec<Force> = (0..model.joints().len())
        .map(|j| Force::new([2.0, -1.0, 0.5 * j as f64].into(), [0.3, 0.1, -0.2].into()))
        .collect();
    check(&model, &q, &v, &tau, Some(&fext), 0.01);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn the_step_matches_finite_differences_on_random_mixed_trees(
        (model, q, v, tau) in mixed_model_and_state(1..6, true),
        dt in 0.001..0.05f64,
    ) {
        check(&model, &q, &v, &tau, None, dt);
    }
}
