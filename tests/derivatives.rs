//! The analytical derivatives of RNEA and ABA (`rnea_derivatives`, `aba_derivatives`, with and
//! without external forces, the gravity and static-torque derivatives).
//!
//! On random trees of every joint kind (revolute, continuous, prismatic, fixed, planar and
//! floating joints anywhere, on fixed and floating bases, with armature and external forces):
//! against central finite differences of rbd's own RNEA and ABA, on the configuration
//! manifold (`q ⊕ h e_c` by `integrate`), and the identities ∂τ/∂a = M, ∂q̈/∂τ = M⁻¹,
//! ∂q̈/∂x = −M⁻¹ ∂τ/∂x at q̈ = ABA(q, v, τ); a `Data` reused across models and states gives
//! what a fresh one gives. Pinocchio 4.1's values are in `derivatives_reference.rs`.
//!
//! Finite-difference step and tolerance: the central difference
//! `(f(x + h) − f(x − h)) / 2h` errs by the truncation `h² |f'''| / 6` plus the round-off
//! `ε |f| / h`. With h = 1e-5 and the random states' scale (|τ| up to ~1e3, third derivatives
//! up to ~1e3 in the same units) both are below ~1e-7; the tolerance, 1e-6 of the matrix's
//! largest entry (plus 1e-6 absolute), is ten times that, while a wrong term of the recursion
//! (a missing cross product, a wrong frame) is O(1) of the entry it touches.

mod common;

use common::random_robot::{floating_model_and_state, mixed_model_and_state, model_and_state};
use faer::Mat;
use proptest::prelude::*;
use rbd_core::{
    Data, Force, Model, aba_derivatives, aba_derivatives_with_forces, aba_with_forces, crba,
    gravity_derivatives, gravity_torque, integrate, minverse, nonlinear_effects_with_forces,
    rnea_derivatives, rnea_derivatives_with_forces, rnea_with_forces, static_torque_derivatives,
};

const STEP: f64 = 1e-5;
const REL: f64 = 1e-6;

/// Deterministic forces from a seed, one per joint, a few N and N·m.
fn forces(model: &Model, seed: u64) -> Vec<Force> {
    let mut rng = rbd_test_support::Rng::new(seed);
    (0..model.joints().len())
        .map(|_| {
            let [a, b, c] = rng.vec3(-5.0, 5.0);
            let [d, e, f] = rng.vec3(-2.0, 2.0);
            Force::new(
                nalgebra::Vector3::new(a, b, c),
                nalgebra::Vector3::new(d, e, f),
            )
        })
        .collect()
}

fn armature(model: &mut Model, seed: u64) {
    let mut rng = rbd_test_support::Rng::new(seed ^ 0x5eed);
    let armature: Vec<f64> = (0..model.nv()).map(|_| rng.uniform(0.0, 0.3)).collect();
    model.set_armature(&armature).unwrap();
}

/// `f(q ⊕ h e_c)` on the manifold.
fn moved(model: &Model, q: &[f64], c: usize, h: f64) -> Vec<f64> {
    let mut dq = vec![0.0; model.nv()];
    dq[c] = h;
    let mut out = vec![0.0; model.nq()];
    integrate(model, q, &dq, 1.0, &mut out);
    out
}

/// Column-wise central differences of `f` (R^nv outputs) along each tangent direction of q
/// (`manifold`) or of a vector input.
fn central(
    model: &Model,
    x: &[f64],
    manifold: bool,
    mut f: impl FnMut(&[f64]) -> Vec<f64>,
) -> Mat<f64> {
    let n = model.nv();
    let mut out = Mat::zeros(n, n);
    for c in 0..n {
        let (plus, minus) = if manifold {
            (moved(model, x, c, STEP), moved(model, x, c, -STEP))
        } else {
            let (mut p, mut m) = (x.to_vec(), x.to_vec());
            p[c] += STEP;
            m[c] -= STEP;
            (p, m)
        };
        let (fp, fm) = (f(&plus), f(&minus));
        for r in 0..n {
            out[(r, c)] = (fp[r] - fm[r]) / (2.0 * STEP);
        }
    }
    out
}

fn assert_mat_close(what: &str, got: &Mat<f64>, want: &Mat<f64>, rel: f64) {
    assert_eq!(
        (got.nrows(), got.ncols()),
        (want.nrows(), want.ncols()),
        "{what}"
    );
    let mut scale: f64 = 1.0;
    let mut worst: f64 = 0.0;
    for r in 0..got.nrows() {
        for c in 0..got.ncols() {
            scale = scale.max(want[(r, c)].abs());
            worst = worst.max((got[(r, c)] - want[(r, c)]).abs());
        }
    }
    assert!(
        worst <= rel * scale,
        "{what}: largest difference {worst:.3e} > {rel:.0e} × {scale:.3e}\ngot  {got:?}\nwant {want:?}"
    );
}

/// Every derivative against finite differences of rbd's own dynamics, and the identities.
fn check(model: &Model, q: &[f64], v: &[f64], a: &[f64], fext: Option<&[Force]>) {
    let none = vec![Force::ZERO; model.joints().len()];
    let f = fext.unwrap_or(&none);
    let mut data = Data::new(model);
    let mut scratch = Data::new(model);
    let mut rnea = |q: &[f64], v: &[f64], a: &[f64]| {
        rnea_with_forces(model, &mut scratch, q, v, a, f).to_vec()
    };
    match fext {
        Some(f) => rnea_derivatives_with_forces(model, &mut data, q, v, a, f),
        None => rnea_derivatives(model, &mut data, q, v, a),
    }
    assert_mat_close(
        "∂τ/∂q",
        &data.dtau_dq,
        &central(model, q, true, |q| rnea(q, v, a)),
        REL,
    );
    assert_mat_close(
        "∂τ/∂v",
        &data.dtau_dv,
        &central(model, v, false, |v| rnea(q, v, a)),
        REL,
    );
    let tau = rnea(q, v, a);
    assert!(common::max_abs_diff(data.tau.iter().copied(), tau.iter().copied()) < 1e-9);
    // ∂τ/∂a = M (armature included), exactly the CRBA's up to round-off
    let mass = data.mass_matrix.clone();
    let mut other = Data::new(model);
    assert_mat_close("∂τ/∂a = M", &mass, crba(model, &mut other, q), 1e-13);

    // the static torque and gravity derivatives: RNEA at v = a = 0
    let zero = vec![0.0; model.nv()];
    static_torque_derivatives(model, &mut data, q, f);
    assert_mat_close(
        "∂(g − Jᵀf)/∂q",
        &data.dtau_dq,
        &central(model, q, true, |q| {
            nonlinear_effects_with_forces(model, &mut other, q, &zero, f).to_vec()
        }),
        REL,
    );
    gravity_derivatives(model, &mut data, q);
    assert_mat_close(
        "∂g/∂q",
        &data.dtau_dq,
        &central(model, q, true, |q| {
            gravity_torque(model, &mut other, q).to_vec()
        }),
        REL,
    );

    // ABA's derivatives at τ = RNEA(q, v, a), so q̈ = a
    match fext {
        Some(f) => aba_derivatives_with_forces(model, &mut data, q, v, &tau, f).unwrap(),
        None => aba_derivatives(model, &mut data, q, v, &tau).unwrap(),
    }
    assert!(common::max_abs_diff(data.ddq.iter().copied(), a.iter().copied()) < 1e-8);
    let mut fd = |q: &[f64], v: &[f64], t: &[f64]| {
        aba_with_forces(model, &mut other, q, v, t, f)
            .unwrap()
            .to_vec()
    };
    let ddq_dq = central(model, q, true, |q| fd(q, v, &tau));
    let ddq_dv = central(model, v, false, |v| fd(q, v, &tau));
    let ddq_dtau = central(model, &tau, false, |t| fd(q, v, t));
    assert_mat_close("∂q̈/∂q", &data.ddq_dq, &ddq_dq, REL);
    assert_mat_close("∂q̈/∂v", &data.ddq_dv, &ddq_dv, REL);
    assert_mat_close("∂q̈/∂τ", &data.minv, &ddq_dtau, REL);
    // the identities, to round-off: ∂q̈/∂τ = M⁻¹, M ∂q̈/∂x = −∂τ/∂x at a = q̈
    let minv = minverse(model, &mut other, q).unwrap().clone();
    assert_mat_close("∂q̈/∂τ = M⁻¹", &data.minv, &minv, 1e-12);
    let m = crba(model, &mut other, q).clone();
    let mut dtau = Data::new(model);
    match fext {
        Some(f) => rnea_derivatives_with_forces(model, &mut dtau, q, v, a, f),
        None => rnea_derivatives(model, &mut dtau, q, v, a),
    }
    let neg_dq = -(&dtau.dtau_dq);
    let neg_dv = -(&dtau.dtau_dv);
    assert_mat_close("M ∂q̈/∂q = −∂τ/∂q", &(&m * &data.ddq_dq), &neg_dq, 1e-9);
    assert_mat_close("M ∂q̈/∂v = −∂τ/∂v", &(&m * &data.ddq_dv), &neg_dv, 1e-9);
}

fn with_armature(mut model: Model, seed: u64) -> Model {
    armature(&mut model, seed);
    model
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn derivatives_match_finite_differences_on_random_trees((model, q, v, a) in model_and_state(1..9, true), seed in any::<u64>()) {
        check(&model, &q, &v, &a, None);
        let model = with_armature(model, seed);
        check(&model, &q, &v, &a, Some(&forces(&model, seed)));
    }

    #[test]
    fn derivatives_match_finite_differences_on_trees_of_every_joint_kind((model, q, v, a) in mixed_model_and_state(1..7, true), seed in any::<u64>()) {
        check(&model, &q, &v, &a, None);
        let model = with_armature(model, seed);
        check(&model, &q, &v, &a, Some(&forces(&model, seed)));
    }

    #[test]
    fn derivatives_match_finite_differences_on_floating_trees((model, q, v, a) in floating_model_and_state(1..7, true), seed in any::<u64>()) {
        check(&model, &q, &v, &a, None);
        let model = with_armature(model, seed);
        check(&model, &q, &v, &a, Some(&forces(&model, seed)));
    }
}

/// One `Data` used for a model, then another of the same size, then the first again at a new
/// state gives exactly what fresh `Data` give: nothing of an earlier call is read.
#[test]
fn reused_data_reads_nothing_stale() {
    let text =
        |seed| common::random_robot::urdf(&common::random_robot::seeded_robot(seed, 6, true));
    let first = Model::from_urdf_str(&text(3)).unwrap();
    let second = Model::from_urdf_str(&text(4)).unwrap();
    assert_eq!(first.nv(), second.nv());
    let n = first.nv();
    let state = |s: f64| -> Vec<f64> { (0..n).map(|k| (s * (k as f64 + 1.0)).sin()).collect() };
    let (q, v, a) = (state(0.7), state(1.3), state(2.1));
    let mut reused = Data::new(&second);
    aba_derivatives(&second, &mut reused, &state(0.2), &state(0.4), &state(0.9)).unwrap();
    rnea_derivatives_with_forces(
        &second,
        &mut reused,
        &state(0.5),
        &v,
        &a,
        &forces(&second, 9),
    );
    for model in [&first, &second] {
        let mut fresh = Data::new(model);
        rnea_derivatives(model, &mut reused, &q, &v, &a);
        rnea_derivatives(model, &mut fresh, &q, &v, &a);
        assert_eq!(reused.dtau_dq, fresh.dtau_dq);
        assert_eq!(reused.dtau_dv, fresh.dtau_dv);
        assert_eq!(reused.mass_matrix, fresh.mass_matrix);
        assert_eq!(reused.tau, fresh.tau);
        let mut fresh = Data::new(model);
        aba_derivatives(model, &mut reused, &q, &v, &a).unwrap();
        aba_derivatives(model, &mut fresh, &q, &v, &a).unwrap();
        assert_eq!(reused.ddq_dq, fresh.ddq_dq);
        assert_eq!(reused.ddq_dv, fresh.ddq_dv);
        assert_eq!(reused.minv, fresh.minv);
        assert_eq!(reused.ddq, fresh.ddq);
    }
}
