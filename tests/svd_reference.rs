//! The small SVD (`rbd_resolve::jacobi`, inside `Pinv` for matrices up to 12 × 12) against
//! singular values computed in 60-digit decimal arithmetic (`tests/fixtures/svd_reference.json`,
//! `gen_svd_reference.py`): the 6 × 7 task Jacobians of the Panda arm and the iiwa, from
//! Pinocchio 4.1, at random states and on the way to the iiwa's stretched-elbow singularity
//! (σ₇/σ₁ down to 2e-14), both as J (wide, through `Pinv`) and as Jᵀ (tall, `jacobi::svd`).
//!
//! Bounds: every σ within 16 ε σ₁ (a backward-stable SVD of a 6 × 7 matrix errs by a small
//! multiple of ε‖J‖), and every σ ≥ 0.01 σ₁ within 64 ε of itself. Measured (printed with
//! `--nocapture`): 5.3 ε σ₁ and 6.0 ε; the row-cyclic kernel before the round-robin one gave
//! 3.8 ε σ₁ and 6.2 ε through `Pinv`, numpy's LAPACK SVD 2.3 ε σ₁ and 26 ε.

use faer::Mat;
use rbd::resolve::{Pinv, jacobi};
use rbd_test_support::fixtures::{fixture_path, json_rows, json_vector};

const EPS: f64 = f64::EPSILON;

/// Checks one case against the bounds; returns its largest errors (in ε σ₁, and in ε relative
/// over σ ≥ 0.01 σ₁).
fn check(robot: &str, case: usize, sigma: &[f64], reference: &[f64]) -> (f64, f64) {
    let top = reference[0];
    let mut worst = (0.0f64, 0.0f64);
    for (j, (s, r)) in sigma.iter().zip(reference).enumerate() {
        let err = (s - r).abs();
        worst.0 = worst.0.max(err / (EPS * top));
        if *r >= 0.01 * top {
            worst.1 = worst.1.max(err / (EPS * r));
        }
        assert!(
            err <= 16.0 * EPS * top,
            "{robot} case {case}: σ{} = {s:e}, reference {r:e}: {:.1} ε σ₁",
            j + 1,
            err / (EPS * top)
        );
        if *r >= 0.01 * top {
            assert!(
                err <= 64.0 * EPS * r,
                "{robot} case {case}: σ{} = {s:e}, reference {r:e}: {:.1} ε relative",
                j + 1,
                err / (EPS * r)
            );
        }
    }
    worst
}

#[test]
fn task_jacobians_match_the_60_digit_singular_values() {
    let path = fixture_path("svd_reference.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let fixture: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut cases = 0;
    let mut worst = (0.0f64, 0.0f64);
    let mut keep = |w: (f64, f64)| worst = (worst.0.max(w.0), worst.1.max(w.1));
    for robot in fixture["robots"].as_array().expect("robots") {
        let name = robot["robot"].as_str().expect("robot name");
        for (c, case) in robot["cases"].as_array().expect("cases").iter().enumerate() {
            let rows = json_rows(&case["jacobian"]);
            let reference = json_vector(&case["sigma"]);
            let (m, n) = (reference.len(), rows.len() / reference.len());
            let jac = Mat::from_fn(m, n, |i, j| rows[i * n + j]);

            // wide, as the controller factors it
            let mut pinv = Pinv::new(m, n);
            pinv.factor(jac.as_ref()).expect("finite Jacobian");
            keep(check(name, c, pinv.singular_values(), &reference));

            // tall: the transpose goes the other way through the kernel
            let tall = jac.transpose().to_owned();
            let mut sigma = vec![0.0; m];
            let (mut u, mut v) = (Mat::zeros(n, m), Mat::zeros(m, m));
            assert!(jacobi::svd(
                tall.as_ref(),
                &mut sigma,
                u.as_mut(),
                v.as_mut()
            ));
            keep(check(name, c, &sigma, &reference));
            cases += 1;
        }
    }
    assert_eq!(cases, 53, "the fixture's 24 + 29 cases");
    eprintln!(
        "largest errors: {:.1} ε σ₁, {:.1} ε relative (σ ≥ 0.01 σ₁)",
        worst.0, worst.1
    );
}
