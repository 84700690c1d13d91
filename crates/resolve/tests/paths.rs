//! The two resolvers are one skeleton (`Resolution`): on `DenseInertia` the operator resolver
//! runs the dense resolver's operations, so for every strategy whose inverses both paths share
//! (all but Hollerbach–Suh, damped null-space and damped torque) θ̈, τ and the diagnostics agree
//! bit for bit, on full-rank and rank-deficient J and through the switching memory; the forms
//! each path computes its own way agree to round-off.

mod common;

use common::*;
use proptest::prelude::*;
use rbd_resolve::{
    DenseInertia, NormFallback, OperatorInputs, OperatorResolver, Resolver, Strategy,
};

fn strategies() -> Vec<Strategy> {
    let mut all = Strategy::all_default().to_vec();
    all.extend([
        Strategy::NormSwitching {
            alpha: 1e-9,
            fallback: NormFallback::WeightedParticular,
        },
        Strategy::NormSwitching {
            alpha: 1e-9,
            fallback: NormFallback::Pseudoinverse,
        },
        Strategy::HysteresisSwitching {
            band: 0.1,
            dwell: 2,
        },
        Strategy::BlendedSwitching { horizon: 0.01 },
        Strategy::DampedTorque { beta: 0.0 },
        Strategy::DampedTorque { beta: 1.0 },
    ]);
    all
}

/// Whether the two paths compute `strategy` with different forms of its second inverse.
fn own_forms(strategy: Strategy) -> bool {
    matches!(
        strategy,
        Strategy::HollerbachSuh | Strategy::DampedNullSpace { .. } | Strategy::DampedTorque { .. }
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn dense_resolver_is_the_operator_resolver_on_dense_inertia(
        c in case(),
        deficient in any::<bool>(),
    ) {
        let mut c = c;
        let deficient = deficient && c.m >= 2;
        if deficient {
            for k in 0..c.n {
                let x = c.jacobian[(0, k)];
                c.jacobian[(1, k)] = x;
            }
        }
        let full_rank = !deficient && row_condition_inverse(c.jacobian.as_ref()) > 1e-3;
        let mut dense = Resolver::new(c.m, c.n);
        let mut op = OperatorResolver::new(c.m, c.n);
        let mut inertia = DenseInertia::new(c.n);
        inertia.factor(c.inertia.as_ref()).unwrap();
        let inputs = OperatorInputs {
            nonlinear: &c.nonlinear,
            jacobian: c.jacobian.as_ref(),
            bias: &c.bias,
            task_acceleration: &c.task,
            velocity: &c.velocity,
        };
        // twice over, so the hysteresis memory is compared too
        for s in strategies().into_iter().chain(strategies()) {
            let (qd, dd) = dense.resolve(s, &c.inputs()).unwrap();
            let (qd, dd) = (qd.to_vec(), dd);
            let (qo, d_op) = op.resolve(s, &inputs, &mut inertia).unwrap();
            let qo = qo.to_vec();
            let tau_d = dense.torque(c.inertia.as_ref(), &c.nonlinear).unwrap().to_vec();
            let tau_o = op.torque(&mut inertia, &c.nonlinear).unwrap().to_vec();
            prop_assert_eq!(dd.rank, d_op.rank, "{}", s);
            prop_assert_eq!(dd.homogeneous_applied, d_op.homogeneous_applied, "{}", s);
            prop_assert_eq!(dense.homogeneous_weight(), op.homogeneous_weight(), "{}", s);
            if own_forms(s) {
                // different forms: to round-off, where J is well conditioned
                if full_rank {
                    prop_assert!(rel_err(&qo, &qd) < 1e-8, "{}: θ̈ off by {:e}", s, rel_err(&qo, &qd));
                    prop_assert!(rel_err(&tau_o, &tau_d) < 1e-8, "{}: τ off by {:e}", s, rel_err(&tau_o, &tau_d));
                }
            } else {
                prop_assert_eq!(&qd, &qo, "{}", s);
                prop_assert_eq!(&tau_d, &tau_o, "{}", s);
                prop_assert_eq!(dd, d_op, "{}", s);
            }
            prop_assert_eq!(dd.stability_index.to_bits(), d_op.stability_index.to_bits(), "{}", s);
            prop_assert_eq!(dense.homogeneous_velocity(), op.homogeneous_velocity());
            prop_assert_eq!(dense.homogeneous_acceleration(), op.homogeneous_acceleration());
            prop_assert_eq!(dense.minimum_norm_acceleration(), op.minimum_norm_acceleration());
        }
    }
}
