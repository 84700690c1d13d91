//! The Jacobians of `integrate` and `difference` on the tangent spaces (`integrate_jacobians`,
//! `difference_jacobians`; Pinocchio's `dIntegrate`, `dDifference`).
//!
//! Against Pinocchio 4.1 (tests/fixtures/gen_configuration_derivative_fixtures.py: a planar
//! mobile base carrying an arm, an arm holding a free body with a planar puck, Solo-12 on a
//! free-flyer root); on random trees mixing every joint kind, against central differences on
//! the manifold and the chain rule `∂((q ⊕ v) ⊖ q)/∂v = I`.

mod common;

use common::random_robot::mixed_model_and_state;
use common::{assert_close, json_rows as rows, json_vector as vector, mat_rows};
use faer::Mat;
use proptest::prelude::*;
use rbd_core::{
    JointOrder, LoadOptions, Model, difference, difference_jacobians, integrate,
    integrate_jacobians,
};
use serde_json::Value;

/// Agreement with Pinocchio, relative to the largest entry (see [`assert_close`]): both
/// evaluate the same closed forms, which lose no digits below the series' switch.
const REL: f64 = 1e-12;

#[test]
fn jacobians_match_pinocchio() {
    let text = std::fs::read_to_string(common::fixture_path("configuration_derivatives.json"))
        .expect("fixture");
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let dt = fixture["dt"].as_f64().unwrap();
    let models = fixture["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    for m in models {
        let name = m["name"].as_str().unwrap();
        let path = common::fixture_path(&format!("urdf/{}", m["urdf"].as_str().unwrap()));
        let options = LoadOptions::default()
            .with_joint_order(JointOrder::Pinocchio)
            .with_floating_base(m["free_flyer"].as_bool().unwrap());
        let model = Model::from_urdf_file_with(&path, options).unwrap();
        assert_eq!(model.nv() as u64, m["nv"].as_u64().unwrap(), "{name}");
        let n = model.nv();
        let (mut a, mut b) = (Mat::zeros(n, n), Mat::zeros(n, n));
        let samples = m["samples"].as_array().unwrap();
        assert!(!samples.is_empty());
        for (k, s) in samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let (q, v, q1) = (vector(&s["q"]), vector(&s["v"]), vector(&s["q1"]));
            integrate_jacobians(&model, &q, &v, dt, a.as_mut(), b.as_mut());
            assert_close(
                &at("∂integrate/∂q"),
                &mat_rows(a.as_ref()),
                &rows(&s["d_integrate_dq"]),
                REL,
            );
            assert_close(
                &at("∂integrate/∂v"),
                &mat_rows(b.as_ref()),
                &rows(&s["d_integrate_dv"]),
                REL,
            );
            difference_jacobians(&model, &q, &q1, a.as_mut(), b.as_mut());
            assert_close(
                &at("∂difference/∂q0"),
                &mat_rows(a.as_ref()),
                &rows(&s["d_difference_dq0"]),
                REL,
            );
            assert_close(
                &at("∂difference/∂q1"),
                &mat_rows(b.as_ref()),
                &rows(&s["d_difference_dq1"]),
                REL,
            );
        }
    }
}

/// Central differences on the manifold: column k of a Jacobian of `f` at x is
/// `(f(x ⊕ h e_k) ⊖ f(x ⊖ h e_k)) / 2h`. With h = 1e-5 the truncation error is O(h²) ≈ 1e-10
/// times the third derivatives (of order 1 for these states) and the round-off O(ε/h) ≈ 1e-11:
/// 1e-8 leaves margin for both, and a wrong block (a transposed rotation, a sign) is off by O(1).
const H: f64 = 1e-5;
const FD_TOL: f64 = 1e-8;

fn fd_column(model: &Model, plus: &[f64], minus: &[f64]) -> Vec<f64> {
    let mut d = vec![0.0; model.nv()];
    difference(model, minus, plus, &mut d);
    d.iter().map(|x| x / (2.0 * H)).collect()
}

fn column(m: &Mat<f64>, k: usize) -> Vec<f64> {
    (0..m.nrows()).map(|r| m[(r, k)]).collect()
}

fn unit(n: usize, k: usize, h: f64) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[k] = h;
    e
}

fn check_against_finite_differences(model: &Model, q: &[f64], v: &[f64], dt: f64) {
    let (nq, n) = (model.nq(), model.nv());
    let (mut d_q, mut d_v) = (Mat::zeros(n, n), Mat::zeros(n, n));
    integrate_jacobians(model, q, v, dt, d_q.as_mut(), d_v.as_mut());
    let (mut plus, mut minus) = (vec![0.0; nq], vec![0.0; nq]);
    let (mut f_plus, mut f_minus) = (vec![0.0; nq], vec![0.0; nq]);
    let q1 = {
        let mut q1 = vec![0.0; nq];
        integrate(model, q, v, dt, &mut q1);
        q1
    };
    let (mut d_0, mut d_1) = (Mat::zeros(n, n), Mat::zeros(n, n));
    difference_jacobians(model, q, &q1, d_0.as_mut(), d_1.as_mut());
    for k in 0..n {
        // ∂/∂q: q ⊕ ±h e_k, then ⊕ v dt
        integrate(model, q, &unit(n, k, H), 1.0, &mut plus);
        integrate(model, q, &unit(n, k, -H), 1.0, &mut minus);
        integrate(model, &plus, v, dt, &mut f_plus);
        integrate(model, &minus, v, dt, &mut f_minus);
        let want = fd_column(model, &f_plus, &f_minus);
        assert_close(
            &format!("∂integrate/∂q column {k}"),
            &column(&d_q, k),
            &want,
            FD_TOL,
        );
        // ∂/∂v: v ± h e_k in ℝ^nv
        let vp: Vec<f64> = v.iter().zip(unit(n, k, H)).map(|(a, b)| a + b).collect();
        let vm: Vec<f64> = v.iter().zip(unit(n, k, H)).map(|(a, b)| a - b).collect();
        integrate(model, q, &vp, dt, &mut f_plus);
        integrate(model, q, &vm, dt, &mut f_minus);
        let want = fd_column(model, &f_plus, &f_minus);
        assert_close(
            &format!("∂integrate/∂v column {k}"),
            &column(&d_v, k),
            &want,
            FD_TOL,
        );
        // ∂(q1 ⊖ q0)/∂q0 and ∂/∂q1: differences in ℝ^nv of the two perturbed results
        let (mut dp, mut dm) = (vec![0.0; n], vec![0.0; n]);
        difference(model, &plus, &q1, &mut dp);
        difference(model, &minus, &q1, &mut dm);
        let want: Vec<f64> = dp
            .iter()
            .zip(&dm)
            .map(|(a, b)| (a - b) / (2.0 * H))
            .collect();
        assert_close(
            &format!("∂difference/∂q0 column {k}"),
            &column(&d_0, k),
            &want,
            FD_TOL,
        );
        integrate(model, &q1, &unit(n, k, H), 1.0, &mut f_plus);
        integrate(model, &q1, &unit(n, k, -H), 1.0, &mut f_minus);
        difference(model, q, &f_plus, &mut dp);
        difference(model, q, &f_minus, &mut dm);
        let want: Vec<f64> = dp
            .iter()
            .zip(&dm)
            .map(|(a, b)| (a - b) / (2.0 * H))
            .collect();
        assert_close(
            &format!("∂difference/∂q1 column {k}"),
            &column(&d_1, k),
            &want,
            FD_TOL,
        );
    }
}

/// `(q ⊕ v dt) ⊖ q = v dt` for every v, so `∂difference/∂q1 · ∂integrate/∂v = dt I`, and
/// `∂difference/∂q0 = −I` where q0 = q1: exact to round-off.
fn check_chain_rule(model: &Model, q: &[f64], v: &[f64], dt: f64) {
    let (nq, n) = (model.nq(), model.nv());
    let (mut d_q, mut d_v) = (Mat::zeros(n, n), Mat::zeros(n, n));
    integrate_jacobians(model, q, v, dt, d_q.as_mut(), d_v.as_mut());
    let mut q1 = vec![0.0; nq];
    integrate(model, q, v, dt, &mut q1);
    let (mut d_0, mut d_1) = (Mat::zeros(n, n), Mat::zeros(n, n));
    difference_jacobians(model, q, &q1, d_0.as_mut(), d_1.as_mut());
    let product = &d_1 * &d_v;
    let identity = Mat::<f64>::identity(n, n);
    let want: Vec<f64> = mat_rows(identity.as_ref()).iter().map(|x| x * dt).collect();
    assert_close(
        "∂difference/∂q1 ∂integrate/∂v",
        &mat_rows(product.as_ref()),
        &want,
        1e-12,
    );
    difference_jacobians(model, q, q, d_0.as_mut(), d_1.as_mut());
    let minus: Vec<f64> = mat_rows(identity.as_ref()).iter().map(|x| -x).collect();
    assert_close(
        "∂difference/∂q0 at q0 = q1",
        &mat_rows(d_0.as_ref()),
        &minus,
        1e-15,
    );
    assert_close(
        "∂difference/∂q1 at q0 = q1",
        &mat_rows(d_1.as_ref()),
        &mat_rows(identity.as_ref()),
        1e-15,
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn jacobians_are_derivatives_on_random_mixed_trees(
        (model, q, v, _a) in mixed_model_and_state(1..7, true),
        dt in -1.0..1.0f64,
    ) {
        // rotation angles |v dt| below π (v of at most 2 per entry: |ω| ≤ 2√3)
        let v: Vec<f64> = v.iter().map(|x| x * 0.8).collect();
        check_against_finite_differences(&model, &q, &v, dt);
        check_chain_rule(&model, &q, &v, dt);
    }
}
