//! The dynamics identities every model that loads must pass, whatever file it came from:
//! shared by the mutation fuzz (`tests/urdf_fuzz.rs`) and the cargo-fuzz URDF target
//! (`fuzz/fuzz_targets/urdf.rs`), so both hold models to one standard. Depends on `rbd_core`
//! alone.

use rbd_core::faer::Mat;
use rbd_core::nalgebra::{DMatrix, SymmetricEigen};
use rbd_core::{Data, Model, aba, cholesky, crba, nonlinear_effects, rnea};

/// `return Err(message)` unless `condition` holds (a comparison with a NaN does not hold).
macro_rules! ensure {
    ($condition:expr, $($message:tt)+) => {
        let holds: bool = $condition;
        if !holds {
            return Err(format!($($message)+));
        }
    };
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// An upper bound on the size of the terms RNEA and CRBA add up, N·m: every body's inertia
/// moved out to the farthest any body can be from the base (the sum of all joint offsets plus
/// its own centre of mass), times the accelerations at play (a, v², gravity over that reach).
fn intermediate_size(model: &Model, v_max: f64, a_max: f64) -> f64 {
    let reach: f64 = model
        .bodies()
        .map(|i| model.joint_placement(i).translation.norm())
        .sum();
    model
        .bodies()
        .map(|i| {
            let inertia = model.inertia(i);
            let com = if inertia.mass > 0.0 {
                inertia.first_moment.norm() / inertia.mass
            } else {
                0.0
            };
            let r = reach + com;
            let moment = inertia.rotational.trace() + inertia.mass * r * r;
            moment * (a_max + v_max * v_max) + inertia.mass * model.gravity().norm() * r
        })
        .sum()
}

/// How far [`check_dynamics`] got.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Checked {
    /// No DOF.
    Nothing,
    /// M symmetric; M not positive definite.
    Symmetry,
    /// And RNEA = M a + N; M too ill-conditioned for the ABA bound.
    Rnea,
    /// And ABA inverts RNEA.
    All,
}

/// The dynamics identities on a model that loaded, at the state built from `state`.
pub fn check_dynamics(model: &Model, state: &[(f64, f64, f64)]) -> Result<Checked, String> {
    let n = model.nv();
    if n == 0 {
        return Ok(Checked::Nothing);
    }
    let q: Vec<f64> = (0..n).map(|i| state[i % state.len()].0).collect();
    let v: Vec<f64> = (0..n).map(|i| state[i % state.len()].1).collect();
    let a: Vec<f64> = (0..n).map(|i| state[i % state.len()].2).collect();
    let mut data = Data::new(model);

    let m = crba(model, &mut data, &q).clone();
    let m_max = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |acc, (i, j)| acc.max(m[(i, j)].abs()));
    ensure!(m_max.is_finite(), "M not finite");
    for i in 0..n {
        for j in 0..i {
            ensure!(
                (m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * m_max,
                "M not symmetric at ({i}, {j}): {} vs {}",
                m[(i, j)],
                m[(j, i)]
            );
        }
    }
    let mut l = Mat::zeros(n, n);
    if cholesky::factor(m.as_ref(), &mut l).is_err() {
        // A massless or mass-on-the-axis body: M is singular, only symmetry is asserted.
        return Ok(Checked::Symmetry);
    }

    // RNEA against CRBA: τ = M a + N. Both sum the same products, so the tolerance is relative
    // to the size of those products, whatever the conditioning of M: the results (`scale`) and
    // the intermediate terms (`budget`), which for a body of mass m at distance d from a joint
    // are of size m d² even where they cancel (an offset along a joint axis).
    let nle = nonlinear_effects(model, &mut data, &q, &v).to_vec();
    let tau = rnea(model, &mut data, &q, &v, &a).to_vec();
    ensure!(
        tau.iter().chain(&nle).all(|x| x.is_finite()),
        "τ or N not finite"
    );
    let ma: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * a[j]).sum())
        .collect();
    let scale = m_max * max_abs(&a) * n as f64 + max_abs(&nle) + max_abs(&tau);
    let budget = intermediate_size(model, max_abs(&v), max_abs(&a));
    let tolerance = 1e-9 * scale + 1e-12 * n as f64 * budget;
    for i in 0..n {
        let error = (tau[i] - ma[i] - nle[i]).abs();
        ensure!(
            error <= tolerance,
            "rnea ≠ M a + N at joint {i}: {} vs {} (tolerance {tolerance:e})",
            tau[i],
            ma[i] + nle[i]
        );
    }

    // ABA inverts RNEA: a = M⁻¹ (τ − N). Rounding of size ε·scale in τ − N comes back
    // amplified by ‖M⁻¹‖ = 1/λ_min. λ_min itself is only known to about ε·λ_max, so when
    // λ_max/λ_min exceeds 1e10 the bound says nothing and the check is skipped.
    let eigen = SymmetricEigen::new(DMatrix::from_fn(n, n, |i, j| m[(i, j)])).eigenvalues;
    let (lambda_min, lambda_max) = eigen.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e))
    });
    if lambda_min <= 0.0 || lambda_max / lambda_min > 1e10 {
        return Ok(Checked::Rnea);
    }
    let ddq = aba(model, &mut data, &q, &v, &tau)
        .map_err(|e| format!("aba refused a model whose M is positive definite: {e}"))?
        .to_vec();
    let tolerance = 1e-11 * n as f64 * (scale + budget) / lambda_min;
    for i in 0..n {
        ensure!(
            (ddq[i] - a[i]).abs() <= tolerance,
            "aba(rnea(a)) ≠ a at joint {i}: {} vs {} (tolerance {tolerance:e}, κ {:e})",
            ddq[i],
            a[i],
            lambda_max / lambda_min
        );
    }
    Ok(Checked::All)
}
