//! The physics identities, asserted: one checker for fixed and floating bases (nq ≠ nv), with
//! Ṁ and ∂V/∂q taken by central differences along the configuration manifold (q ⊕ h v, which
//! is q + h v on a fixed base). Shared by `tests/identities.rs` and `tests/floating_base.rs`.

use rbd_core::{
    ArticulatedSolver, Data, Model, ShiftedSolver, aba, cholesky, coriolis_matrix, crba,
    forward_dynamics_cholesky, gravity_torque, integrate, kinetic_energy, nonlinear_effects,
    potential_energy, rnea,
};
use rbd_test_support::compare::{assert_close, mat_rows};

/// `q ⊕ h v` (nq).
pub fn step(model: &Model, q: &[f64], v: &[f64], h: f64) -> Vec<f64> {
    let mut out = vec![0.0; model.nq()];
    integrate(model, q, v, h, &mut out);
    out
}

/// The k-th unit vector of length n.
pub fn unit(n: usize, k: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[k] = 1.0;
    e
}

/// Asserts, at the state (q, v, a): M symmetric positive definite, RNEA = M a + N,
/// ABA ∘ RNEA = id, ABA = CRBA + Cholesky, the articulated solver's M a and M⁻¹ and the
/// complex-shifted (M² + μ²I)⁻¹, C v + g = N, Ṁ − 2C skew-symmetric, kinetic energy = ½ vᵀ M v
/// and g = ∂V/∂q.
/// One set of tolerances for fixed and floating bases.
pub fn check_identities(model: &Model, q: &[f64], v: &[f64], a: &[f64]) {
    let n = model.nv();
    let mut data = Data::new(model);

    // M symmetric (exactly: the CRBA writes both triangles from one value) and positive definite
    let m = crba(model, &mut data, q).clone();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[(i, j)], m[(j, i)], "M symmetric at ({i}, {j})");
        }
    }
    let mut l = faer::Mat::zeros(n, n);
    cholesky::factor(m.as_ref(), &mut l).expect("M positive definite");

    // RNEA = M a + N; ABA ∘ RNEA = id; ABA = CRBA + Cholesky
    let nle = nonlinear_effects(model, &mut data, q, v).to_vec();
    let tau = rnea(model, &mut data, q, v, a).to_vec();
    let ma_n: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * a[j]).sum::<f64>() + nle[i])
        .collect();
    assert_close("rnea = M a + N", &tau, &ma_n, 1e-11);
    let ddq = aba(model, &mut data, q, v, &tau).expect("M SPD").to_vec();
    assert_close("aba(rnea(a)) = a", &ddq, a, 1e-9);
    let chol = forward_dynamics_cholesky(model, &mut data, q, v, &tau).expect("M SPD");
    assert_close("aba = crba + cholesky", &ddq, chol, 1e-9);

    // the O(n) products with M and M⁻¹ (the resolution's operator)
    let mut solver = ArticulatedSolver::new(model);
    solver.factor(model, &mut data, q).expect("M SPD");
    let mut ma = vec![0.0; n];
    solver.apply(model, a, &mut ma);
    let want: Vec<f64> = ma_n.iter().zip(&nle).map(|(x, y)| x - y).collect();
    assert_close("articulated solver: M a", &ma, &want, 1e-11);
    solver.solve_in_place(model, &mut ma);
    assert_close("articulated solver: M⁻¹(M a) = a", &ma, a, 1e-9);

    // (M² + μ²I)⁻¹x by the complex-shifted recursion (damped torque's weight)
    let mu = 0.7;
    let mut shifted = ShiftedSolver::new(model);
    shifted.factor(model, &solver, mu);
    let mut squared = faer::Mat::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            squared[(i, j)] = (0..n).map(|k| m[(i, k)] * m[(k, j)]).sum::<f64>();
        }
        squared[(i, i)] += mu * mu;
    }
    let mut ls = faer::Mat::zeros(n, n);
    cholesky::factor(squared.as_ref(), &mut ls).expect("M² + μ²I positive definite");
    let mut want = a.to_vec();
    cholesky::solve_in_place(&ls, &mut want);
    let mut got = a.to_vec();
    shifted.solve_squared_in_place(model, &mut got);
    assert_close("shifted solver: (M² + μ²I)⁻¹ a", &got, &want, 1e-9);

    // C v + g = N
    let g = gravity_torque(model, &mut data, q).to_vec();
    let c = coriolis_matrix(model, &mut data, q, v).clone();
    let cv_g: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| c[(i, j)] * v[j]).sum::<f64>() + g[i])
        .collect();
    assert_close("C v + g = N", &cv_g, &nle, 1e-11);

    // Ṁ − 2C skew-symmetric, Ṁ by a central difference along q ⊕ t v
    let h = 1e-6;
    let m_plus = crba(model, &mut data, &step(model, q, v, h)).clone();
    let m_minus = crba(model, &mut data, &step(model, q, v, -h)).clone();
    let mdot = |i: usize, j: usize| (m_plus[(i, j)] - m_minus[(i, j)]) / (2.0 * h);
    let mut skew_sum = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            skew_sum.push(mdot(i, j) - 2.0 * c[(i, j)] + mdot(j, i) - 2.0 * c[(j, i)]);
        }
    }
    let c_norm = mat_rows(c.as_ref())
        .iter()
        .fold(1.0f64, |a, x| a.max(x.abs()));
    assert_close("Ṁ − 2C skew", &skew_sum, &vec![0.0; n * n], 1e-6 * c_norm);

    // kinetic energy = ½ vᵀ M v
    let vmv: f64 = (0..n)
        .map(|i| (0..n).map(|j| v[i] * m[(i, j)] * v[j]).sum::<f64>())
        .sum();
    let ke = kinetic_energy(model, &mut data, q, v);
    assert_close("kinetic energy", &[ke], &[0.5 * vmv], 1e-11);

    // g = ∂V/∂q: the derivative of V along q ⊕ h e_k
    let grad: Vec<f64> = (0..n)
        .map(|k| {
            let e = unit(n, k);
            (potential_energy(model, &mut data, &step(model, q, &e, h))
                - potential_energy(model, &mut data, &step(model, q, &e, -h)))
                / (2.0 * h)
        })
        .collect();
    assert_close("g = dV/dq", &g, &grad, 1e-6);
}
