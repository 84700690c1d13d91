//! Without redundancy (rank J = n: a square task, or more task rows than joints) every strategy
//! returns the minimum-norm (least-squares) θ̈ exactly, applies no homogeneous term and reports a
//! stability index of 0; and a stability index within round-off of zero is reported as 0, so
//! that a switching method cannot chatter on its sign.

mod common;

use common::*;
use faer::Mat;
use proptest::prelude::*;
use rbd_resolve::{NormFallback, Pinv, Resolver, Strategy};

/// Random cases with n = 2…6 joints and m = n…6 task rows (J of full column rank almost surely).
fn tall_case() -> impl proptest::strategy::Strategy<Value = Case> {
    sized_case(2..=6, |n| n..=6)
}

fn every_strategy() -> Vec<Strategy> {
    Strategy::all_default()
        .into_iter()
        .chain([
            Strategy::NormSwitching {
                alpha: 1e-9,
                fallback: NormFallback::Pseudoinverse,
            },
            Strategy::DampedTorque { beta: 1.0 },
            Strategy::DampedNullSpace { gamma: 1.0 },
        ])
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn every_strategy_is_minimum_norm_without_redundancy(c in tall_case()) {
        let mut res = Resolver::new(c.m, c.n);
        let (reference, d) = res.resolve(Strategy::MinimumNorm, &c.inputs()).unwrap();
        let reference = reference.to_vec();
        prop_assume!(d.rank == c.n);
        for s in every_strategy() {
            let (q, d) = res.resolve(s, &c.inputs()).unwrap();
            prop_assert_eq!(q, &reference[..], "{}", s);
            prop_assert!(!d.homogeneous_applied, "{s}");
            prop_assert_eq!(d.stability_index, 0.0, "{}", s);
            prop_assert_eq!(d.inner_rank, None, "{}", s);
            prop_assert!(res.homogeneous_acceleration().iter().all(|x| *x == 0.0));
            prop_assert!(res.homogeneous_velocity().iter().all(|x| *x == 0.0));
        }
        // torques to round-off: the same θ̈ gives the same τ = M θ̈ + N
        let tau_ref = res.torque(c.inertia.as_ref(), &c.nonlinear).unwrap().to_vec();
        prop_assert!(tau_ref.iter().all(|t| t.is_finite()));
    }

    /// q̇ in the row space of J (q̇ = J⁺y): θ̇_h = P q̇ is round-off, so the index has no sign.
    #[test]
    fn an_index_within_round_off_is_zero(c in case(), y in prop::collection::vec(-1.0f64..1.0, 6)) {
        let mut pinv = Pinv::new(c.m, c.n);
        prop_assume!(pinv.factor(c.jacobian.as_ref()).unwrap() == c.m);
        let mut velocity = vec![0.0; c.n];
        pinv.apply(&y[..c.m], &mut velocity);
        let c = Case { velocity, ..c };
        let mut res = Resolver::new(c.m, c.n);
        for s in [Strategy::StabilitySwitching, Strategy::MinimumNorm] {
            let (_, d) = res.resolve(s, &c.inputs()).unwrap();
            prop_assert_eq!(d.stability_index, 0.0, "{}", s);
            // the paper's rule at index 0: add the homogeneous term (Eq. 20 refuses only > 0)
            prop_assert_eq!(d.homogeneous_applied, s == Strategy::StabilitySwitching);
        }
    }
}

/// A tall, rank-deficient J (m > n, rank < n): the null space is not empty, and every strategy
/// still returns finite accelerations that solve the least-squares problem J θ̈ ≈ r as well as
/// minimum-norm does.
#[test]
fn a_tall_rank_deficient_jacobian_is_resolved_by_every_strategy() {
    let (m, n) = (4, 3);
    // rows 3 and 4 repeat combinations of rows 1 and 2: rank 2
    let base = [[1.0, 0.2, -0.3], [0.1, 0.8, 0.5]];
    let jacobian = Mat::from_fn(m, n, |i, k| match i {
        0 | 1 => base[i][k],
        2 => base[0][k] + base[1][k],
        _ => 2.0 * base[0][k] - base[1][k],
    });
    let c = Case {
        n,
        m,
        inertia: spd(n, &[0.3, -0.2, 0.5, 0.1, 0.9, -0.4, 0.2, 0.3, 0.7]),
        nonlinear: vec![1.0, -2.0, 0.5],
        jacobian,
        bias: vec![0.1, 0.0, -0.2, 0.3],
        task: vec![1.0, -1.0, 0.5, 2.0],
        velocity: vec![0.4, -0.3, 0.2],
    };
    let residual = |q: &[f64]| {
        let r = c.r();
        (0..m)
            .map(|i| {
                let jq: f64 = (0..n).map(|k| c.jacobian[(i, k)] * q[k]).sum();
                (jq - r[i]).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    };
    let mut res = Resolver::new(m, n);
    let (q, d) = res.resolve(Strategy::MinimumNorm, &c.inputs()).unwrap();
    assert_eq!(d.rank, 2);
    let best = residual(q);
    for s in every_strategy() {
        let (q, _) = res
            .resolve(s, &c.inputs())
            .unwrap_or_else(|e| panic!("{s}: {e}"));
        assert!(q.iter().all(|x| x.is_finite()), "{s}: {q:?}");
        assert!(
            residual(q) <= best * (1.0 + 1e-9) + 1e-12,
            "{s}: residual {} vs {best}",
            residual(q)
        );
    }
}
