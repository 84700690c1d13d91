//! Secondary objectives: the joint-limit and posture costs' gradients against central
//! differences of the costs, and `add_null_space_acceleration` on both resolvers — the task is
//! untouched (`J(θ̈' − θ̈) = 0` to round-off), the added part is `(I − J⁺J)φ` against an
//! independent projector on nalgebra, and the two resolvers agree for every strategy.

mod common;

use common::*;
use proptest::prelude::*;
use rbd_resolve::objectives::{DEFAULT_LIMIT_MARGIN, joint_limit_barrier, mid_range, posture};
use rbd_resolve::{DenseInertia, OperatorInputs, OperatorResolver, Resolver, Strategy};

const H: f64 = 1e-6;

fn every_strategy() -> Vec<Strategy> {
    let mut all = Strategy::all_default().to_vec();
    all.extend(
        Strategy::SWITCHING_VARIANT_NAMES
            .iter()
            .map(|n| Strategy::from_name(n).unwrap()),
    );
    all
}

/// Central difference of `cost` along each coordinate of q.
fn central_difference(q: &[f64], cost: impl Fn(&[f64]) -> f64) -> Vec<f64> {
    (0..q.len())
        .map(|i| {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[i] += H;
            qm[i] -= H;
            (cost(&qp) - cost(&qm)) / (2.0 * H)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// ∇H of the barrier against central differences of H, with q anywhere (inside, in the
    /// active margin, beyond a limit) and some joints unlimited. The cost is C¹ with a kink in
    /// its second derivative at the thresholds, where a central difference errs by ≤ h/2.
    #[test]
    fn joint_limit_gradient_is_the_cost_derivative(
        q in prop::collection::vec(-4.0f64..4.0, 7),
        half in prop::collection::vec(0.2f64..3.0, 7),
        centre in prop::collection::vec(-0.5f64..0.5, 7),
        unlimited in prop::collection::vec(prop::bool::weighted(0.15), 7),
        margin in 0.01f64..0.5,
    ) {
        let lower: Vec<f64> = (0..7).map(|i| if unlimited[i] { f64::NEG_INFINITY } else { centre[i] - half[i] }).collect();
        let upper: Vec<f64> = (0..7).map(|i| centre[i] + half[i]).collect();
        let mut g = vec![0.0; 7];
        let cost = |x: &[f64]| joint_limit_barrier(x, &lower, &upper, margin, &mut [0.0; 7]);
        let h = joint_limit_barrier(&q, &lower, &upper, margin, &mut g);
        // H = ½ Σ dᵢ², dᵢ the distance beyond the threshold μRᵢ inside each limit
        let beyond: f64 = (0..7)
            .filter(|&i| !unlimited[i])
            .map(|i| {
                let m = margin * (upper[i] - lower[i]);
                let d = (q[i] - (upper[i] - m)).max(0.0) + (q[i] - (lower[i] + m)).min(0.0);
                0.5 * d * d
            })
            .sum();
        prop_assert!((h - beyond).abs() <= 1e-12 * (1.0 + beyond), "H = {h}, ½ Σ d² = {beyond}");
        let fd = central_difference(&q, cost);
        for i in 0..7 {
            prop_assert!((g[i] - fd[i]).abs() < 1e-6, "joint {i}: {} vs {}", g[i], fd[i]);
            if unlimited[i] { prop_assert_eq!(g[i], 0.0); }
            // zero in the middle of the range, pushing inwards (descent) outside it
            let range = upper[i] - lower[i];
            if !unlimited[i] && (q[i] - lower[i]).min(upper[i] - q[i]) > margin * range {
                prop_assert_eq!(g[i], 0.0);
            }
            if !unlimited[i] && q[i] > upper[i] { prop_assert!(g[i] > 0.0); }
            if !unlimited[i] && q[i] < lower[i] { prop_assert!(g[i] < 0.0); }
        }
    }

    /// ∇H of the posture cost against central differences of H.
    #[test]
    fn posture_gradient_is_the_cost_derivative(
        q in prop::collection::vec(-3.0f64..3.0, 1..12),
        seed in prop::collection::vec(-3.0f64..3.0, 12),
    ) {
        let n = q.len();
        let rest = &seed[..n];
        let mut g = vec![0.0; n];
        posture(&q, rest, &mut g);
        let fd = central_difference(&q, |x| posture(x, rest, &mut vec![0.0; n]));
        for i in 0..n {
            prop_assert!((g[i] - fd[i]).abs() < 1e-6, "joint {i}: {} vs {}", g[i], fd[i]);
        }
    }

    /// After `add_null_space_acceleration`: J θ̈' = J θ̈ to round-off, and θ̈' − θ̈ =
    /// (I − J⁺J)φ with the projector formed on nalgebra from (J Jᵀ)⁻¹; the operator resolver
    /// (through `DenseInertia`) gives the same θ̈'.
    #[test]
    fn secondary_acceleration_stays_in_the_null_space(
        c in case(),
        phi_seed in prop::collection::vec(-50.0f64..50.0, 12),
        k in 0usize..10,
    ) {
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3 && c.m < c.n);
        let strategy = every_strategy()[k];
        let phi: Vec<f64> = phi_seed[..c.n].to_vec();
        let j = na(c.jacobian.as_ref());
        let jp = j.transpose() * (&j * j.transpose()).try_inverse().unwrap();
        let proj = nalgebra::DMatrix::identity(c.n, c.n) - &jp * &j;

        let mut res = Resolver::new(c.m, c.n);
        let before = res.resolve(strategy, &c.inputs()).unwrap().0.to_vec();
        let mut projected = phi.clone();
        let after = res.add_null_space_acceleration(&mut projected).unwrap().to_vec();
        prop_assert_eq!(res.acceleration(), &after[..]);
        let expected_projected = &proj * nv(&phi);
        prop_assert!(rel_err(&projected, expected_projected.as_slice()) < 1e-9);
        let delta: Vec<f64> = after.iter().zip(&before).map(|(a, b)| a - b).collect();
        let expected_delta = &expected_projected;
        prop_assert!(
            delta.iter().zip(expected_delta.iter()).all(|(d, e)| (d - e).abs() <= 1e-9 * (1.0 + norm(&phi))),
            "θ̈' − θ̈ is not (I − J⁺J)φ"
        );
        // the task does not see φ: J(θ̈' − θ̈) = 0 to round-off of ‖J‖‖φ‖
        let task_change = &j * nv(&delta);
        let jn = j.norm();
        prop_assert!(task_change.amax() <= 1e-12 * c.n as f64 * jn * (1.0 + norm(&phi)), "J Δθ̈ = {:e}", task_change.amax());

        let mut dense = DenseInertia::new(c.n);
        dense.factor(c.inertia.as_ref()).unwrap();
        let mut op = OperatorResolver::new(c.m, c.n);
        let inputs = OperatorInputs {
            nonlinear: &c.nonlinear,
            jacobian: c.jacobian.as_ref(),
            bias: &c.bias,
            task_acceleration: &c.task,
            velocity: &c.velocity,
        };
        op.resolve(strategy, &inputs, &mut dense).unwrap();
        let mut projected_op = phi.clone();
        let after_op = op.add_null_space_acceleration(&mut projected_op).unwrap();
        // 1e-10 as the other operator-against-dense checks (worst of 4000 cases: 4e-15)
        prop_assert!(rel_err(after_op, &after) < 1e-10, "operator path off by {:e}", rel_err(after_op, &after));
    }
}

#[test]
fn barrier_is_zero_inside_and_mid_range_centres() {
    let (lower, upper) = ([-1.0, -2.0, f64::NEG_INFINITY], [1.0, 0.0, f64::INFINITY]);
    let mut g = [0.0; 3];
    assert_eq!(
        joint_limit_barrier(
            &[0.0, -1.0, 9.0],
            &lower,
            &upper,
            DEFAULT_LIMIT_MARGIN,
            &mut g
        ),
        0.0
    );
    assert_eq!(g, [0.0; 3]);
    // 0.05 rad past the upper threshold 0.8 of joint 0: H = ½ 0.25², ∇H = 0.25
    let h = joint_limit_barrier(
        &[1.05, -1.0, 0.0],
        &lower,
        &upper,
        DEFAULT_LIMIT_MARGIN,
        &mut g,
    );
    assert!(
        (g[0] - 0.25).abs() < 1e-15 && (h - 0.03125).abs() < 1e-15,
        "{g:?} {h}"
    );
    let mut rest = [0.0; 3];
    mid_range(&lower, &upper, &[0.1, 0.2, 0.3], &mut rest);
    assert_eq!(rest, [0.0, -1.0, 0.3]);
}

#[test]
fn a_wrong_length_is_an_error() {
    let c = Case {
        n: 3,
        m: 2,
        inertia: faer::Mat::from_fn(3, 3, |i, j| if i == j { 2.0 } else { 0.1 }),
        nonlinear: vec![1.0, -2.0, 0.5],
        jacobian: faer::Mat::from_fn(2, 3, |i, j| [[1.0, 0.5, 0.2], [0.0, 1.0, 0.7]][i][j]),
        bias: vec![0.1, 0.0],
        task: vec![1.0, 2.0],
        velocity: vec![0.3, -0.2, 0.1],
    };
    let mut res = Resolver::new(c.m, c.n);
    res.resolve(Strategy::MinimumNorm, &c.inputs()).unwrap();
    let err = res
        .add_null_space_acceleration(&mut vec![0.0; c.n + 1])
        .unwrap_err();
    assert!(err.to_string().contains("secondary acceleration"), "{err}");
    let mut nan = vec![0.0; c.n];
    nan[0] = f64::NAN;
    assert!(res.add_null_space_acceleration(&mut nan).is_err());
}
