//! The SVD pseudoinverse and the weighted inverses: Moore–Penrose conditions, the null-space
//! projector, the rank tolerance, damped least squares.

mod common;

use common::*;
use faer::{Mat, MatRef};
use proptest::prelude::*;
use proptest::strategy::{Strategy as _, ValueTree};
use proptest::test_runner::TestRunner;
use rbd_resolve::{Pinv, PinvSettings, Resolver, Strategy, Weight, WeightedPinv};

/// max |entry| of a − b over max(1, max |entry| of b).
fn mat_err(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    let mut e = 0.0f64;
    let mut s = 1.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            e = e.max((a[(i, j)] - b[(i, j)]).abs());
            s = s.max(b[(i, j)].abs());
        }
    }
    e / s
}

fn max_abs(a: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s = s.max(a[(i, j)].abs());
        }
    }
    s
}

/// Condition number λ_max/λ_min of a symmetric positive definite matrix.
fn condition(a: &nalgebra::DMatrix<f64>) -> f64 {
    let e = a.clone().symmetric_eigenvalues();
    let (lo, hi) = e
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    hi / lo
}

/// The four Moore–Penrose conditions, each relative to the size of its terms.
fn assert_moore_penrose(a: MatRef<'_, f64>, p: MatRef<'_, f64>, tol: f64) {
    let apa = a * p * a;
    let pap = p * a * p;
    let ap = a * p;
    let pa = p * a;
    assert!(
        mat_err(apa.as_ref(), a) < tol,
        "A A⁺ A ≠ A: {}",
        mat_err(apa.as_ref(), a)
    );
    assert!(
        mat_err(pap.as_ref(), p) < tol,
        "A⁺ A A⁺ ≠ A⁺: {}",
        mat_err(pap.as_ref(), p)
    );
    assert!(
        mat_err(ap.as_ref(), ap.transpose()) < tol,
        "A A⁺ not symmetric"
    );
    assert!(
        mat_err(pa.as_ref(), pa.transpose()) < tol,
        "A⁺ A not symmetric"
    );
}

/// J with row 1 = row 0 (m ≥ 2) and, for m ≥ 4, row 3 = 0.5·row 0 − 2·row 2, from a random
/// well-conditioned J: rank m − 1 or m − 2 by construction.
fn rank_deficient(j: &Mat<f64>) -> (Mat<f64>, usize) {
    let (m, n) = (j.nrows(), j.ncols());
    let mut d = j.clone();
    let mut rank = m;
    if m >= 2 {
        for k in 0..n {
            d[(1, k)] = d[(0, k)];
        }
        rank -= 1;
    }
    if m >= 4 {
        for k in 0..n {
            d[(3, k)] = 0.5 * d[(0, k)] - 2.0 * d[(2, k)];
        }
        rank -= 1;
    }
    (d, rank)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 1_000_000, ..ProptestConfig::default() })]

    #[test]
    fn moore_penrose_and_projector(c in case()) {
        let mut p = Pinv::new(c.m, c.n);
        let rank = p.compute(c.jacobian.as_ref()).unwrap();
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        prop_assert_eq!(rank, c.m);
        assert_moore_penrose(c.jacobian.as_ref(), p.matrix(), 1e-12);
        // J J⁺ = I for full row rank
        let jjp = c.jacobian.as_ref() * p.matrix();
        prop_assert!(mat_err(jjp.as_ref(), Mat::<f64>::identity(c.m, c.m).as_ref()) < 1e-12);
        // P = I − J⁺J: J P = 0, Pᵀ = P, P² = P, and it equals I − J⁺J from the explicit J⁺
        let mut proj = Mat::zeros(c.n, c.n);
        p.null_projector_into(proj.as_mut());
        let jp = c.jacobian.as_ref() * proj.as_ref();
        prop_assert!(max_abs(jp.as_ref()) < 1e-13, "J P = {}", max_abs(jp.as_ref()));
        prop_assert!(mat_err(proj.as_ref(), proj.transpose()) == 0.0);
        let pp = proj.as_ref() * proj.as_ref();
        prop_assert!(mat_err(pp.as_ref(), proj.as_ref()) < 1e-13);
        let explicit = Mat::<f64>::identity(c.n, c.n) - p.matrix() * c.jacobian.as_ref();
        prop_assert!(mat_err(explicit.as_ref(), proj.as_ref()) < 1e-12);
        // projection of a vector agrees with the matrix
        let mut x = c.velocity.clone();
        p.project_null_in_place(&mut x);
        let px: Vec<f64> = (0..c.n).map(|i| (0..c.n).map(|k| proj[(i, k)] * c.velocity[k]).sum()).collect();
        let scale = c.velocity.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        prop_assert!(x.iter().zip(&px).all(|(a, b)| (a - b).abs() <= 1e-14 * scale));
        // apply agrees with the matrix, and with Jᵀ(JJᵀ)⁻¹ from nalgebra
        let r = c.r();
        let mut y = vec![0.0; c.n];
        p.apply(&r, &mut y);
        let j = na(c.jacobian.as_ref());
        let reference = j.transpose() * (&j * j.transpose()).try_inverse().unwrap() * nv(&r);
        prop_assert!(rel_err(&y, reference.as_slice()) < 1e-10);
    }

    #[test]
    fn moore_penrose_rank_deficient(c in case()) {
        prop_assume!(c.m >= 2 && row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        let (j, expected) = rank_deficient(&c.jacobian);
        let mut p = Pinv::new(c.m, c.n);
        let rank = p.compute(j.as_ref()).unwrap();
        prop_assert_eq!(rank, expected);
        assert_moore_penrose(j.as_ref(), p.matrix(), 1e-10);
        let mut proj = Mat::zeros(c.n, c.n);
        p.null_projector_into(proj.as_mut());
        let jp = j.as_ref() * proj.as_ref();
        prop_assert!(max_abs(jp.as_ref()) < 1e-12);
        let pp = proj.as_ref() * proj.as_ref();
        prop_assert!(mat_err(pp.as_ref(), proj.as_ref()) < 1e-12);
    }

    #[test]
    fn moore_penrose_square_and_tall(c in case()) {
        // Jᵀ (tall) and M(I − J⁺J) (square, rank n − m)
        let mut pt = Pinv::new(c.n, c.m);
        pt.compute(c.jacobian.transpose()).unwrap();
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        assert_moore_penrose(c.jacobian.transpose(), pt.matrix(), 1e-12);
        let mut jp = Pinv::new(c.m, c.n);
        jp.factor(c.jacobian.as_ref()).unwrap();
        let mut proj = Mat::zeros(c.n, c.n);
        jp.null_projector_into(proj.as_mut());
        let mp = c.inertia.as_ref() * proj.as_ref();
        let mut q = Pinv::new(c.n, c.n);
        prop_assert_eq!(q.compute(mp.as_ref()).unwrap(), c.n - c.m);
        assert_moore_penrose(mp.as_ref(), q.matrix(), 1e-10);
        // Eq. 8: P [M P]⁺ = [M P]⁺
        let pq = proj.as_ref() * q.matrix();
        prop_assert!(mat_err(pq.as_ref(), q.matrix()) < 1e-10);
    }

    /// The default tolerance sees M(I − J⁺J) as rank n − m with two decades of margin on both
    /// sides: the largest round-off singular value is < 1e-14 σ₁ (so ≥ 1e-13 would do), and the
    /// smallest genuine one is far above 1e-12 σ₁.
    #[test]
    fn default_tolerance_sees_rank_n_minus_m(c in case()) {
        let mut jp = Pinv::new(c.m, c.n);
        jp.factor(c.jacobian.as_ref()).unwrap();
        prop_assume!(jp.rank() == c.m && row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        let mut proj = Mat::zeros(c.n, c.n);
        jp.null_projector_into(proj.as_mut());
        let mp = c.inertia.as_ref() * proj.as_ref();
        let mut q = Pinv::new(c.n, c.n);
        prop_assert_eq!(q.factor(mp.as_ref()).unwrap(), c.n - c.m);
        let s = q.singular_values();
        let k = c.n - c.m;
        prop_assert!(s[k] < 1e-13 * s[0], "round-off σ = {:e} σ₁", s[k] / s[0]);
        prop_assert!(s[k - 1] > 1e-6 * s[0]);
    }

    #[test]
    fn weighted_inverses(c in case(), beta in 0.0f64..=1.0) {
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        let j = na(c.jacobian.as_ref());
        let mm = na(c.inertia.as_ref());
        let id = nalgebra::DMatrix::<f64>::identity(c.n, c.n);
        for (weight, w) in [
            (Weight::InertiaSquared, mm.transpose() * &mm),
            (Weight::DampedTorque { beta }, &id * (1.0 - beta) + (mm.transpose() * &mm) * beta),
        ] {
            let reference = weighted_inverse(&w, &j);
            let mut fast = WeightedPinv::new(c.m, c.n);
            prop_assert_eq!(fast.compute_full_rank(weight, c.inertia.as_ref(), c.jacobian.as_ref()).unwrap(), c.m);
            let f = fast.form_matrix().to_owned();
            let mut svd = WeightedPinv::new(c.m, c.n);
            prop_assert_eq!(svd.compute(weight, c.inertia.as_ref(), c.jacobian.as_ref()).unwrap(), c.m);
            let s = svd.form_matrix().to_owned();
            // both sides lose digits in proportion to cond(W)·cond(JW⁻¹Jᵀ)
            let refm = Mat::from_fn(c.n, c.m, |i, k| reference[(i, k)]);
            let wi = w.clone().try_inverse().unwrap();
            let kappa = condition(&w) * condition(&(&j * wi * j.transpose()));
            let tol = 1e-14 * kappa;
            // (the rare case with κ > 1e8 says nothing at this tolerance: skip it)
            prop_assume!(kappa < 1e8);
            prop_assert!(mat_err(f.as_ref(), refm.as_ref()) < tol, "{weight:?} fast {} κ {kappa:e}", mat_err(f.as_ref(), refm.as_ref()));
            prop_assert!(mat_err(s.as_ref(), refm.as_ref()) < tol, "{weight:?} svd {} κ {kappa:e}", mat_err(s.as_ref(), refm.as_ref()));
            // J J_W⁺ = I, J_W⁺ J J_W⁺ = J_W⁺, W J_W⁺ J symmetric
            let wm = Mat::from_fn(c.n, c.n, |i, k| w[(i, k)]);
            for g in [f.as_ref(), s.as_ref()] {
                let jg = c.jacobian.as_ref() * g;
                prop_assert!(mat_err(jg.as_ref(), Mat::<f64>::identity(c.m, c.m).as_ref()) < 1e-10);
                let gjg = g * c.jacobian.as_ref() * g;
                prop_assert!(mat_err(gjg.as_ref(), g) < 1e-9);
                let wgj = wm.as_ref() * g * c.jacobian.as_ref();
                prop_assert!(mat_err(wgj.as_ref(), wgj.transpose()) < 1e-9);
            }
        }
    }

    #[test]
    fn damped_weight_ends(c in case()) {
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        let mut w = WeightedPinv::new(c.m, c.n);
        // β = 0: W = I, J_W⁺ = J⁺
        w.compute_full_rank(Weight::DampedTorque { beta: 0.0 }, c.inertia.as_ref(), c.jacobian.as_ref()).unwrap();
        let g0 = w.form_matrix().to_owned();
        let mut p = Pinv::new(c.m, c.n);
        p.compute(c.jacobian.as_ref()).unwrap();
        prop_assert!(mat_err(g0.as_ref(), p.matrix()) < 1e-11);
        // β = 1: W = MᵀM (formed and factored) agrees with J_B⁺ (M⁻¹ twice)
        w.compute_full_rank(Weight::DampedTorque { beta: 1.0 }, c.inertia.as_ref(), c.jacobian.as_ref()).unwrap();
        let g1 = w.form_matrix().to_owned();
        w.compute_full_rank(Weight::InertiaSquared, c.inertia.as_ref(), c.jacobian.as_ref()).unwrap();
        let gb = w.form_matrix().to_owned();
        prop_assert!(mat_err(g1.as_ref(), gb.as_ref()) < 1e-9);
    }

    /// Rank-deficient J: the weighted SVD path still satisfies J G J = J, G J G = G, and the
    /// damped pseudoinverse stays below ‖r‖/(2λ).
    #[test]
    fn rank_deficient_weighted_and_damped(c in case(), lambda in 0.01f64..0.5) {
        prop_assume!(c.m >= 2 && row_condition_inverse(c.jacobian.as_ref()) > 1e-3);
        let (j, expected) = rank_deficient(&c.jacobian);
        let mut w = WeightedPinv::new(c.m, c.n);
        for weight in [Weight::InertiaSquared, Weight::DampedTorque { beta: 0.7 }] {
            prop_assert_eq!(w.compute(weight, c.inertia.as_ref(), j.as_ref()).unwrap(), expected);
            let g = w.form_matrix().to_owned();
            prop_assert!(g.as_ref().is_all_finite());
            let jgj = j.as_ref() * g.as_ref() * j.as_ref();
            prop_assert!(mat_err(jgj.as_ref(), j.as_ref()) < 1e-9);
            let gjg = g.as_ref() * j.as_ref() * g.as_ref();
            prop_assert!(mat_err(gjg.as_ref(), g.as_ref()) < 1e-9);
        }
        let mut d = Pinv::with_settings(c.m, c.n, PinvSettings { damping: lambda, ..Default::default() }).unwrap();
        prop_assert_eq!(d.factor(j.as_ref()).unwrap(), expected);
        let r = c.r();
        let mut x = vec![0.0; c.n];
        d.apply(&r, &mut x);
        prop_assert!(norm(&x) <= norm(&r) / (2.0 * lambda) * (1.0 + 1e-12));
        // damped least squares = (JᵀJ + λ²I)⁻¹Jᵀ r (SPD for λ > 0 even when J is singular; the
        // equal Jᵀ(JJᵀ + λ²I)⁻¹ r form amplifies round-off by 1/λ² when r leaves range J)
        let jn = na(j.as_ref());
        let reference = (jn.transpose() * &jn + nalgebra::DMatrix::<f64>::identity(c.n, c.n) * (lambda * lambda))
            .cholesky()
            .unwrap()
            .solve(&(jn.transpose() * nv(&r)));
        // digits lost grow with κ = (σ₁² + λ²)/λ²: this SVD, a Cholesky of JᵀJ + λ²I and a QR of
        // [J; λI] disagree pairwise by up to 4e-13·κ over 2·10⁴ cases, so allow 2e-12·κ
        let s1 = d.singular_values()[0];
        let kappa = (s1 * s1 + lambda * lambda) / (lambda * lambda);
        let err = (nv(&x) - &reference).norm();
        prop_assert!(err <= 2e-12 * kappa * reference.norm(), "{:e} κ {kappa:e}", err / reference.norm());
    }
}

/// Near a singularity (two rows 1e-9 apart) the plain pseudoinverse is huge and the damped one
/// is bounded; on an exactly singular J the plain one drops the direction.
#[test]
fn damped_least_squares_near_singularity() {
    let mut j = Mat::from_fn(2, 4, |i, k| {
        ((i + 1) * (k + 2)) as f64 * 0.1 + if k == 0 { 0.3 } else { 0.0 }
    });
    for k in 0..4 {
        j[(1, k)] = j[(0, k)] + if k == 2 { 1e-9 } else { 0.0 };
    }
    let r = [1.0, -1.0];
    let mut x = [0.0; 4];
    let mut p = Pinv::new(2, 4);
    assert_eq!(p.factor(j.as_ref()).unwrap(), 2);
    p.apply(&r, &mut x);
    assert!(norm(&x) > 1e8, "plain J⁺ r = {}", norm(&x));
    let lambda = 0.05;
    let mut d = Pinv::with_settings(
        2,
        4,
        PinvSettings {
            damping: lambda,
            ..Default::default()
        },
    )
    .unwrap();
    d.factor(j.as_ref()).unwrap();
    d.apply(&r, &mut x);
    assert!(
        norm(&x) <= norm(&r) / (2.0 * lambda),
        "damped = {}",
        norm(&x)
    );
    // zero Jacobian: rank 0, J⁺ = 0, P = I
    let z = Mat::<f64>::zeros(2, 4);
    assert_eq!(p.compute(z.as_ref()).unwrap(), 0);
    assert_eq!(max_abs(p.matrix()), 0.0);
    let mut proj = Mat::zeros(4, 4);
    p.null_projector_into(proj.as_mut());
    assert_eq!(
        mat_err(proj.as_ref(), Mat::<f64>::identity(4, 4).as_ref()),
        0.0
    );
}

/// A zero set of columns (joints that do not move the task) and duplicated rows: rank found,
/// everything finite, the zero columns get zero acceleration from J⁺.
#[test]
fn zero_columns() {
    let mut j = Mat::<f64>::zeros(3, 6);
    for k in [1usize, 4] {
        j[(0, k)] = 1.0 + k as f64;
        j[(1, k)] = 2.0 - k as f64;
        j[(2, k)] = 0.5 * k as f64;
    }
    let mut p = Pinv::new(3, 6);
    assert_eq!(p.compute(j.as_ref()).unwrap(), 2);
    assert!(p.matrix().is_all_finite());
    for k in [0usize, 2, 3, 5] {
        for i in 0..3 {
            assert!(p.matrix()[(k, i)].abs() < 1e-15, "{}", p.matrix()[(k, i)]);
        }
    }
    assert_moore_penrose(j.as_ref(), p.matrix(), 1e-13);
}

/// numpy's 1e-15 and anything below eps invert round-off singular values of M(I − J⁺J) on a
/// large share of random instances, and Hollerbach–Suh then leaves the task (Jθ̈ ≠ r) and misses
/// the least-torque solution by orders of magnitude; the default tolerance never does.
#[test]
fn tiny_tolerance_breaks_hollerbach_suh() {
    let mut runner = TestRunner::deterministic();
    let (mut tried, mut inverted_16, mut inverted_15) = (0, 0, 0);
    while tried < 300 {
        let c = case().new_tree(&mut runner).unwrap().current();
        if row_condition_inverse(c.jacobian.as_ref()) < 1e-3 {
            continue;
        }
        tried += 1;
        // the default resolver: rank n − m, the least-torque solution
        let kkt = min_torque_kkt(&c);
        let mut good = Resolver::new(c.m, c.n);
        let (qdd, d) = good.resolve(Strategy::HollerbachSuh, &c.inputs()).unwrap();
        assert_eq!(d.inner_rank, Some(c.n - c.m));
        assert!(rel_err(qdd, kkt.as_slice()) < 1e-8);
        for (tol, count) in [(1e-15, &mut inverted_15), (1e-16, &mut inverted_16)] {
            let settings = PinvSettings {
                relative_tolerance: tol,
                damping: 0.0,
            };
            let mut bad = Resolver::with_settings(c.m, c.n, settings).unwrap();
            let (qdd, d) = bad.resolve(Strategy::HollerbachSuh, &c.inputs()).unwrap();
            if d.inner_rank.unwrap() > c.n - c.m {
                *count += 1;
                let err = rel_err(qdd, kkt.as_slice());
                assert!(err > 1e3, "tol {tol:e}: HS error only {err:e}");
                let jq = na(c.jacobian.as_ref()) * nv(qdd);
                assert!(
                    rel_err(jq.as_slice(), &c.r()) > 1e3,
                    "tol {tol:e}: HS still on the task"
                );
            }
        }
    }
    eprintln!("round-off inverted: 1e-16 in {inverted_16}/{tried}, 1e-15 in {inverted_15}/{tried}");
    // observed: about half (one-sided Jacobi SVD, used for these sizes) to two thirds (faer's
    // SVD) at 1e-16; one in 25 (Jacobi) to one in eight (faer) at 1e-15. The point is that it
    // happens on a fair share of ordinary states, not its exact frequency.
    assert!(
        inverted_16 > tried / 4,
        "1e-16 inverted round-off in {inverted_16}/{tried}"
    );
    assert!(
        inverted_15 > tried / 50,
        "1e-15 inverted round-off in {inverted_15}/{tried}"
    );
}

#[test]
fn bad_settings_and_shapes_are_errors() {
    for (t, d, name) in [
        (-1.0, 0.0, "relative_tolerance"),
        (f64::NAN, 0.0, "relative_tolerance"),
        (0.0, -0.1, "damping"),
        (0.0, f64::INFINITY, "damping"),
    ] {
        match Pinv::with_settings(
            2,
            3,
            PinvSettings {
                relative_tolerance: t,
                damping: d,
            },
        ) {
            Err(rbd_resolve::ParameterError::OutOfRange { name: n, .. }) => assert_eq!(n, name),
            _ => panic!("accepted {t} {d}"),
        }
    }
    let mut p = Pinv::new(2, 3);
    assert!(matches!(
        p.factor(Mat::<f64>::zeros(3, 2).as_ref()),
        Err(rbd_resolve::ResolveError::Shape { .. })
    ));
    let mut a = Mat::<f64>::zeros(2, 3);
    a[(1, 2)] = f64::NAN;
    assert!(matches!(
        p.factor(a.as_ref()),
        Err(rbd_resolve::ResolveError::NonFinite { row: 1, col: 2, .. })
    ));
    let mut w = WeightedPinv::new(2, 3);
    let r = w.compute(
        Weight::DampedTorque { beta: 2.0 },
        Mat::<f64>::identity(3, 3).as_ref(),
        Mat::<f64>::zeros(2, 3).as_ref(),
    );
    assert!(matches!(
        r,
        Err(rbd_resolve::ResolveError::Parameter(
            rbd_resolve::ParameterError::OutOfRange { name: "beta", .. }
        ))
    ));
    let r = w.compute(
        Weight::InertiaSquared,
        (Mat::<f64>::identity(3, 3) * -1.0).as_ref(),
        Mat::<f64>::zeros(2, 3).as_ref(),
    );
    assert!(matches!(
        r,
        Err(rbd_resolve::ResolveError::NotPositiveDefinite {
            matrix: "inertia",
            ..
        })
    ));
}
