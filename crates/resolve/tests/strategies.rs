//! Every strategy against its equation: task consistency, optimality, the switching rules, and
//! behaviour on rank-deficient Jacobians.

mod common;

use common::*;
use faer::Mat;
use proptest::prelude::*;
use rbd_resolve::{Diagnostics, NormFallback, PinvSettings, ResolveError, Resolver, Strategy};

fn run(c: &Case, s: Strategy) -> (Vec<f64>, Diagnostics) {
    let mut r = Resolver::new(c.m, c.n);
    let (q, d) = r.resolve(s, &c.inputs()).unwrap();
    (q.to_vec(), d)
}

/// Independent references on nalgebra for a full-row-rank J.
struct Reference {
    jp: nalgebra::DMatrix<f64>,
    proj: nalgebra::DMatrix<f64>,
    minv_n: nalgebra::DVector<f64>,
    r: nalgebra::DVector<f64>,
}

fn reference(c: &Case) -> Reference {
    let j = na(c.jacobian.as_ref());
    let jp = j.transpose() * (&j * j.transpose()).try_inverse().unwrap();
    let proj = nalgebra::DMatrix::identity(c.n, c.n) - &jp * &j;
    let minv_n = na(c.inertia.as_ref())
        .cholesky()
        .unwrap()
        .solve(&nv(&c.nonlinear));
    Reference {
        jp,
        proj,
        minv_n,
        r: nv(&c.r()),
    }
}

fn well_conditioned(c: &Case) -> bool {
    row_condition_inverse(c.jacobian.as_ref()) > 1e-3
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 1_000_000, ..ProptestConfig::default() })]

    /// J θ̈ = r for every strategy when J has full row rank, and the diagnostics are those of
    /// Eq. 16, 19, 21 for every strategy.
    #[test]
    fn task_consistency_and_common_diagnostics(c in case()) {
        prop_assume!(well_conditioned(&c));
        let rf = reference(&c);
        let j = na(c.jacobian.as_ref());
        let qdd_h = -(&rf.proj * &rf.minv_n);
        let qd_h = &rf.proj * nv(&c.velocity);
        let index = qd_h.dot(&qdd_h);
        let mut res = Resolver::new(c.m, c.n);
        for s in Strategy::all_default().into_iter().chain([
            Strategy::NormSwitching { alpha: 1e-9, fallback: NormFallback::WeightedParticular },
            Strategy::NormSwitching { alpha: 1e-9, fallback: NormFallback::Pseudoinverse },
            Strategy::NormSwitching { alpha: f64::INFINITY, fallback: NormFallback::Pseudoinverse },
            Strategy::DampedTorque { beta: 0.0 },
            Strategy::DampedTorque { beta: 1.0 },
            Strategy::DampedNullSpace { gamma: 1.0 },
        ]) {
            let (q, d) = res.resolve(s, &c.inputs()).unwrap();
            let jq = &j * nv(q);
            prop_assert!(rel_err(jq.as_slice(), rf.r.as_slice()) < 1e-10, "{s}: J θ̈ − r = {:e}", rel_err(jq.as_slice(), rf.r.as_slice()));
            prop_assert_eq!(d.rank, c.m);
            prop_assert!((d.acceleration_norm - norm(q)).abs() <= 1e-15 * norm(q));
            prop_assert!((d.stability_index - index).abs() < 1e-10 * (1.0 + index.abs()), "{s}: index {} vs {}", d.stability_index, index);
            // P x for x = −M⁻¹N and q̇: exact up to rounding of the terms, so the bound scales
            // with ‖x‖ as well as with ‖P x‖ (P x can be much smaller than x)
            let bound = |px: &nalgebra::DVector<f64>, x: f64| 1e-10 * px.norm() + 1e-12 * x;
            let err = |a: &[f64], b: &nalgebra::DVector<f64>| {
                a.iter().zip(b.iter()).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
            };
            let e_h = err(res.homogeneous_acceleration(), &qdd_h);
            prop_assert!(e_h <= bound(&qdd_h, rf.minv_n.norm()), "{s}: θ̈_h error {e_h:e}");
            let e_v = err(res.homogeneous_velocity(), &qd_h);
            prop_assert!(e_v <= bound(&qd_h, norm(&c.velocity)), "{s}: θ̇_h error {e_v:e}");
        }
    }

    /// Eq. 18 and 17 against J⁺ = Jᵀ(JJᵀ)⁻¹; minimum-norm has the least ‖θ̈‖ of all solutions.
    #[test]
    fn minimum_norm_and_unweighted(c in case(), w in prop::collection::vec(-1.0f64..1.0, 8)) {
        prop_assume!(well_conditioned(&c));
        let rf = reference(&c);
        let (q, d) = run(&c, Strategy::MinimumNorm);
        let expected = &rf.jp * &rf.r;
        prop_assert!(rel_err(&q, expected.as_slice()) < 1e-10);
        prop_assert!(!d.homogeneous_applied && d.inner_rank.is_none());
        // orthogonal to the null space, so every other solution θ̈ + Pz is longer: θ̈ lies in
        // J's row space, spanned by its right singular vectors (a basis good to ε·κ; the
        // reference I − Jᵀ(JJᵀ)⁻¹J is good to ε·κ² only, 1e-10 at κ ≈ 600)
        let vt = na(c.jacobian.as_ref()).svd(false, true).v_t.expect("V asked for");
        let qv = nv(&q);
        let pq = &qv - vt.transpose() * (&vt * &qv);
        prop_assert!(pq.norm() < 1e-12 * (1.0 + norm(&q)), "‖Pθ̈‖ = {:e}", pq.norm());
        let z = &rf.proj * nv(&w[..c.n]);
        let other = nv(&q) + &z;
        prop_assert!(other.norm() >= norm(&q) - 1e-12);
        prop_assert!((other.norm_squared() - norm(&q).powi(2) - z.norm_squared()).abs() < 1e-10 * (1.0 + other.norm_squared()));
        let (q, d) = run(&c, Strategy::UnweightedNullSpace);
        let expected = &rf.jp * &rf.r - &rf.proj * &rf.minv_n;
        prop_assert!(rel_err(&q, expected.as_slice()) < 1e-10);
        prop_assert!(d.homogeneous_applied && d.inner_rank.is_none());
    }

    /// Hollerbach–Suh (Eq. 7) and Kazerounian–Nedungadi (Eq. 9) both give the least-torque
    /// solution of Eq. 1: they agree with each other and with the KKT solution, the gradient of
    /// ‖τ‖² has no null-space component, and no null-space step lowers ‖τ‖.
    #[test]
    fn least_torque_optimality(c in case(), w in prop::collection::vec(-1.0f64..1.0, 8), step in -1.0f64..1.0) {
        prop_assume!(well_conditioned(&c));
        let rf = reference(&c);
        let kkt = min_torque_kkt(&c);
        let (hs, dh) = run(&c, Strategy::HollerbachSuh);
        let (kn, dk) = run(&c, Strategy::InertiaWeighted);
        prop_assert!(rel_err(&hs, &kn) < 1e-8, "HS vs KN {:e}", rel_err(&hs, &kn));
        prop_assert!(rel_err(&hs, kkt.as_slice()) < 1e-8);
        prop_assert!(rel_err(&kn, kkt.as_slice()) < 1e-8);
        prop_assert_eq!(dh.inner_rank, Some(c.n - c.m));
        prop_assert_eq!(dk.inner_rank, Some(c.m));
        prop_assert!(dh.homogeneous_applied && dk.homogeneous_applied);
        let mm = na(c.inertia.as_ref());
        for q in [&hs, &kn] {
            let tau = &mm * nv(q) + nv(&c.nonlinear);
            let grad = &rf.proj * (mm.transpose() * &tau);
            prop_assert!(grad.norm() < 1e-9 * (1.0 + mm.norm() * tau.norm()), "P Mᵀτ = {:e}", grad.norm());
            let z = &rf.proj * nv(&w[..c.n]) * step;
            let perturbed: Vec<f64> = (nv(q) + z).iter().copied().collect();
            prop_assert!(torque_norm(&c, &perturbed) >= torque_norm(&c, q) * (1.0 - 1e-12));
        }
        // and both beat the minimum-norm and the unweighted null-space torques
        for s in [Strategy::MinimumNorm, Strategy::UnweightedNullSpace] {
            let (q, _) = run(&c, s);
            prop_assert!(torque_norm(&c, &q) >= torque_norm(&c, &hs) * (1.0 - 1e-12));
        }
    }

    /// Eq. 12–14 against explicit inverses; Eq. 15 is the γ-blend of minimum-norm and HS.
    #[test]
    fn damped_methods(c in case(), beta in 0.0f64..=1.0, gamma in 0.0f64..=1.0) {
        prop_assume!(well_conditioned(&c));
        let rf = reference(&c);
        let mm = na(c.inertia.as_ref());
        let j = na(c.jacobian.as_ref());
        let w = nalgebra::DMatrix::identity(c.n, c.n) * (1.0 - beta) + mm.transpose() * &mm * beta;
        let jw = weighted_inverse(&w, &j);
        let expected = &jw * &rf.r - (nalgebra::DMatrix::identity(c.n, c.n) - &jw * &j) * &rf.minv_n * beta;
        let (q, d) = run(&c, Strategy::DampedTorque { beta });
        prop_assert!(rel_err(&q, expected.as_slice()) < 1e-9, "Eq. 12 {:e}", rel_err(&q, expected.as_slice()));
        prop_assert_eq!(d.homogeneous_applied, beta > 0.0);
        let (hs, _) = run(&c, Strategy::HollerbachSuh);
        let (mn, _) = run(&c, Strategy::MinimumNorm);
        let (q, d) = run(&c, Strategy::DampedNullSpace { gamma });
        let blend: Vec<f64> = mn.iter().zip(&hs).map(|(a, b)| (1.0 - gamma) * a + gamma * b).collect();
        prop_assert!(rel_err(&q, &blend) < 1e-10);
        prop_assert_eq!(d.inner_rank, Some(c.n - c.m));
        prop_assert_eq!(d.homogeneous_applied, gamma > 0.0);
        // γ = 0 applies no homogeneous term: minimum-norm exactly
        let (g0, d) = run(&c, Strategy::DampedNullSpace { gamma: 0.0 });
        prop_assert!(!d.homogeneous_applied && rel_err(&g0, &mn) == 0.0);
        // β = 1 is Kazerounian–Nedungadi, β = 0 is minimum-norm
        let (kn, _) = run(&c, Strategy::InertiaWeighted);
        let (b1, _) = run(&c, Strategy::DampedTorque { beta: 1.0 });
        prop_assert!(rel_err(&b1, &kn) < 1e-9);
        let (b0, _) = run(&c, Strategy::DampedTorque { beta: 0.0 });
        prop_assert!(rel_err(&b0, &mn) < 1e-10);
    }

    /// Eq. 11 on both sides of α, with both fallbacks; the switch tests the norm of the full
    /// Eq. 9 solution, and ‖θ̈‖ = α falls back (the condition is strict).
    #[test]
    fn norm_switching_branches(c in case()) {
        prop_assume!(well_conditioned(&c));
        let rf = reference(&c);
        let (kn, _) = run(&c, Strategy::InertiaWeighted);
        let (mn, _) = run(&c, Strategy::MinimumNorm);
        let nu = norm(&kn);
        // J_B⁺ r = M⁻¹ (J M⁻¹)⁺ r (least ‖Mθ̈‖ with Jθ̈ = r) by nalgebra's Cholesky and SVD:
        // the textbook B⁻¹Jᵀ(JB⁻¹Jᵀ)⁻¹ squares κ(M) and misses 1e-9 on some drawn cases
        let chol = na(c.inertia.as_ref()).cholesky().expect("M SPD");
        let a = chol.solve(&na(c.jacobian.as_ref()).transpose()).transpose();
        let jb_r = chol.solve(&(a.pseudo_inverse(0.0).expect("SVD converges") * &rf.r));
        // the null-space term of Eq. 9 must be visible for the branch test to mean anything
        prop_assume!(rel_err(&kn, jb_r.as_slice()) > 1e-6 && rel_err(&kn, &mn) > 1e-6);
        for fallback in [NormFallback::WeightedParticular, NormFallback::Pseudoinverse] {
            let (q, d) = run(&c, Strategy::NormSwitching { alpha: nu * (1.0 + 1e-9), fallback });
            prop_assert!(rel_err(&q, &kn) == 0.0 && d.homogeneous_applied);
            for alpha in [nu, nu * (1.0 - 1e-9)] {
                let (q, d) = run(&c, Strategy::NormSwitching { alpha, fallback });
                prop_assert!(!d.homogeneous_applied);
                match fallback {
                    NormFallback::WeightedParticular => prop_assert!(rel_err(&q, jb_r.as_slice()) < 1e-9),
                    NormFallback::Pseudoinverse => prop_assert!(rel_err(&q, &mn) == 0.0),
                }
            }
        }
    }

    /// Eq. 20 on states built to make θ̇_h·θ̈_h positive, negative or exactly zero: N = M h,
    /// q̇ = s·(−P h) + Jᵀw gives θ̇_h·θ̈_h = s‖Ph‖² (the Jᵀw part is removed by P).
    #[test]
    fn stability_switching_branches(c in case(), h in prop::collection::vec(-1.0f64..1.0, 8), w in prop::collection::vec(-1.0f64..1.0, 6), s in 0.1f64..2.0) {
        prop_assume!(well_conditioned(&c));
        let n = c.n;
        let h = nv(&h[..n]);
        let mut c = c;
        let mm = na(c.inertia.as_ref());
        c.nonlinear = (&mm * &h).iter().copied().collect();
        let rf = reference(&c);
        let ph = &rf.proj * &h;
        prop_assume!(ph.norm() > 1e-3);
        let row = na(c.jacobian.as_ref()).transpose() * nv(&w[..c.m]);
        let (mn, _) = run(&c, Strategy::MinimumNorm);
        let (un, _) = run(&c, Strategy::UnweightedNullSpace);
        for sign in [1.0, -1.0] {
            let qd = -(&ph) * (sign * s) + &row;
            c.velocity = qd.iter().copied().collect();
            let (q, d) = run(&c, Strategy::StabilitySwitching);
            let expected = sign * s * ph.norm_squared();
            prop_assert!((d.stability_index - expected).abs() < 1e-10 * (1.0 + expected.abs()));
            if sign > 0.0 {
                // Eq. 16 holds: unstable region, homogeneous term withheld
                prop_assert!(!d.homogeneous_applied);
                prop_assert!(rel_err(&q, &mn) == 0.0);
            } else {
                prop_assert!(d.homogeneous_applied);
                prop_assert!(rel_err(&q, &un) == 0.0);
            }
        }
        // exactly zero: at rest (the paper's start) and with N = 0; Eq. 20 applies θ̈_h (≤ 0)
        c.velocity = vec![0.0; n];
        let (q, d) = run(&c, Strategy::StabilitySwitching);
        prop_assert!(d.stability_index == 0.0 && d.homogeneous_applied);
        prop_assert!(rel_err(&q, &un) == 0.0);
        c.velocity = (-(&ph) * s).iter().copied().collect();
        c.nonlinear = vec![0.0; n];
        let (q, d) = run(&c, Strategy::StabilitySwitching);
        prop_assert!(d.stability_index == 0.0 && d.homogeneous_applied);
        prop_assert!(rel_err(&q, &mn) == 0.0);
    }

    /// Rank-deficient J (row 1 = row 0): no NaN anywhere, the rank is reported, θ̈ is the
    /// least-squares task solution, and with damping the particular solution stays bounded.
    #[test]
    fn rank_deficient_jacobian(c in case(), lambda in 0.01f64..0.5) {
        prop_assume!(c.m >= 2 && well_conditioned(&c));
        let mut c = c;
        for k in 0..c.n {
            c.jacobian[(1, k)] = c.jacobian[(0, k)];
        }
        let j = na(c.jacobian.as_ref());
        let mut res = Resolver::new(c.m, c.n);
        let settings = PinvSettings { damping: lambda, ..Default::default() };
        let mut damped = Resolver::with_settings(c.m, c.n, settings).unwrap();
        for s in Strategy::all_default() {
            let (q, d) = res.resolve(s, &c.inputs()).unwrap();
            prop_assert!(q.iter().all(|v| v.is_finite()), "{s}");
            prop_assert_eq!(d.rank, c.m - 1);
            if let Some(inner) = d.inner_rank {
                let expected = match s {
                    Strategy::HollerbachSuh | Strategy::DampedNullSpace { .. } => c.n - c.m + 1,
                    _ => c.m - 1,
                };
                prop_assert_eq!(inner, expected, "{}", s);
            }
            // least squares in the task: Jᵀ(Jθ̈ − r) = 0
            let resid = j.transpose() * (&j * nv(q) - nv(&c.r()));
            prop_assert!(resid.norm() < 1e-9 * (1.0 + j.norm() * (j.norm() * norm(q) + norm(&c.r()))), "{s}: {:e}", resid.norm());
            let (q, d) = damped.resolve(s, &c.inputs()).unwrap();
            prop_assert!(q.iter().all(|v| v.is_finite()) && d.acceleration_norm.is_finite());
        }
        let (q, _) = damped.resolve(Strategy::MinimumNorm, &c.inputs()).unwrap();
        prop_assert!(norm(q) <= norm(&c.r()) / (2.0 * lambda) * (1.0 + 1e-12));
    }
}

/// Near-singular J (two rows 1e-10 apart): minimum-norm explodes, its damped version does not.
#[test]
fn damped_minimum_norm_bounded_near_singularity() {
    let n = 4;
    let inertia = Mat::from_fn(n, n, |i, j| if i == j { 2.0 } else { 0.1 });
    let mut jac = Mat::from_fn(2, n, |i, k| (1 + i + 2 * k) as f64 * 0.25);
    for k in 0..n {
        jac[(1, k)] = jac[(0, k)] + if k == 3 { 1e-10 } else { 0.0 };
    }
    let (nl, bias, task, vel) = (vec![0.5; n], vec![0.0; 2], vec![1.0, 0.0], vec![0.1; n]);
    let inputs = rbd_resolve::Inputs {
        inertia: inertia.as_ref(),
        nonlinear: &nl,
        jacobian: jac.as_ref(),
        bias: &bias,
        task_acceleration: &task,
        velocity: &vel,
    };
    let mut plain = Resolver::new(2, n);
    let (_, d) = plain.resolve(Strategy::MinimumNorm, &inputs).unwrap();
    assert_eq!(d.rank, 2);
    assert!(d.acceleration_norm > 1e9, "{}", d.acceleration_norm);
    let lambda = 0.1;
    let settings = PinvSettings {
        damping: lambda,
        ..Default::default()
    };
    let mut damped = Resolver::with_settings(2, n, settings).unwrap();
    for s in Strategy::all_default() {
        let (q, _) = damped.resolve(s, &inputs).unwrap();
        assert!(q.iter().all(|v| v.is_finite()), "{s}");
    }
    let (_, d) = damped.resolve(Strategy::MinimumNorm, &inputs).unwrap();
    assert!(
        d.acceleration_norm <= 1.0 / (2.0 * lambda),
        "{}",
        d.acceleration_norm
    );
}

#[test]
fn torque_helper_and_errors() {
    let n = 3;
    let inertia = Mat::from_fn(n, n, |i, j| if i == j { 2.0 + i as f64 } else { 0.3 });
    let jac = Mat::from_fn(1, n, |_, k| 1.0 + k as f64);
    let (nl, bias, task, vel) = (
        vec![0.5, -1.0, 2.0],
        vec![0.1],
        vec![1.0],
        vec![0.1, 0.2, -0.3],
    );
    let inputs = rbd_resolve::Inputs {
        inertia: inertia.as_ref(),
        nonlinear: &nl,
        jacobian: jac.as_ref(),
        bias: &bias,
        task_acceleration: &task,
        velocity: &vel,
    };
    let mut r = Resolver::new(1, n);
    let qdd = r
        .resolve(Strategy::HollerbachSuh, &inputs)
        .unwrap()
        .0
        .to_vec();
    let tau = r.torque(inertia.as_ref(), &nl).unwrap().to_vec();
    for i in 0..n {
        let expected: f64 = nl[i] + (0..n).map(|k| inertia[(i, k)] * qdd[k]).sum::<f64>();
        assert!(
            (tau[i] - expected).abs() <= 1e-15 * expected.abs().max(1.0),
            "{} {}",
            tau[i],
            expected
        );
    }
    // invalid parameters are errors naming the parameter
    let e = r
        .resolve(Strategy::DampedTorque { beta: -0.5 }, &inputs)
        .unwrap_err();
    assert!(e.to_string().contains("beta"), "{e}");
    let e = r
        .resolve(
            Strategy::NormSwitching {
                alpha: -1.0,
                fallback: NormFallback::Pseudoinverse,
            },
            &inputs,
        )
        .unwrap_err();
    assert!(e.to_string().contains("alpha"), "{e}");
    let e = r
        .resolve(Strategy::DampedNullSpace { gamma: 2.0 }, &inputs)
        .unwrap_err();
    assert!(e.to_string().contains("gamma"), "{e}");
    // wrong sizes, NaN, indefinite M
    let short = vec![0.0; 2];
    let e = r
        .resolve(
            Strategy::MinimumNorm,
            &rbd_resolve::Inputs {
                velocity: &short,
                ..inputs
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            ResolveError::Shape {
                input: "velocity",
                ..
            }
        ),
        "{e}"
    );
    let nan = vec![0.0, f64::NAN, 0.0];
    let e = r
        .resolve(
            Strategy::MinimumNorm,
            &rbd_resolve::Inputs {
                nonlinear: &nan,
                ..inputs
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            ResolveError::NonFinite {
                input: "nonlinear",
                row: 1,
                ..
            }
        ),
        "{e}"
    );
    let bad = Mat::from_fn(n, n, |i, j| if i == j { -1.0 } else { 0.0 });
    let e = r
        .resolve(
            Strategy::MinimumNorm,
            &rbd_resolve::Inputs {
                inertia: bad.as_ref(),
                ..inputs
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            ResolveError::NotPositiveDefinite {
                matrix: "inertia",
                ..
            }
        ),
        "{e}"
    );
    let wide = Mat::<f64>::zeros(2, n);
    let e = r
        .resolve(
            Strategy::MinimumNorm,
            &rbd_resolve::Inputs {
                jacobian: wide.as_ref(),
                ..inputs
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            ResolveError::Shape {
                input: "jacobian",
                expected_rows: 1,
                found_rows: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(r.torque(inertia.as_ref(), &short).is_err());
}
