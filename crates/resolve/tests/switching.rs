//! The chatter-free variants of Eq. 20 against independent references on nalgebra: the
//! blended weight and θ̈, the predicted index, and the hysteresis memory.

mod common;

use common::*;
use proptest::prelude::*;
use rbd_resolve::{Resolver, Strategy};

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 1_000_000, ..ProptestConfig::default() })]

    /// `blended-switching`: θ̈ = θ̈_m + w θ̈_h with w = clamp(−s / (h‖θ̈_h‖²), 0, 1); the applied
    /// term's index w·s is ≤ 0 and, when the term is applied, so is the index predicted h
    /// ahead, s + w h ‖θ̈_h‖².
    #[test]
    fn blended_weight_and_acceleration(c in case(), horizon in 1e-4f64..1.0) {
        prop_assume!(row_condition_inverse(c.jacobian.as_ref()) > 1e-3 && c.m < c.n);
        let j = na(c.jacobian.as_ref());
        let jp = j.transpose() * (&j * j.transpose()).try_inverse().unwrap();
        let proj = nalgebra::DMatrix::identity(c.n, c.n) - &jp * &j;
        let minv_n = na(c.inertia.as_ref()).cholesky().unwrap().solve(&nv(&c.nonlinear));
        let qdd_m = &jp * nv(&c.r());
        let qdd_h = -(&proj * &minv_n);
        let s = (&proj * nv(&c.velocity)).dot(&qdd_h);
        let rise = horizon * qdd_h.norm_squared();
        let w = if s < 0.0 { (-s / rise).min(1.0) } else { 0.0 };
        let mut res = Resolver::new(c.m, c.n);
        let (q, d) = res.resolve(Strategy::BlendedSwitching { horizon }, &c.inputs()).unwrap();
        let expected = &qdd_m + w * &qdd_h;
        prop_assert!(rel_err(q, expected.as_slice()) < 1e-8, "θ̈ off by {:e}", rel_err(q, expected.as_slice()));
        let w_found = res.homogeneous_weight();
        prop_assert!((w_found - w).abs() < 1e-6 * (1.0 + w), "w {w_found} vs {w}");
        prop_assert!(w_found * d.stability_index <= 0.0);
        let predicted = d.stability_index + w_found * rise;
        // with w > 0 (s < 0) the step stops where the predicted index reaches 0, never past it
        prop_assert!(w_found == 0.0 || predicted <= 1e-8 * (d.stability_index.abs() + w_found * rise), "s {} w {} rise {} predicted {}", d.stability_index, w_found, rise, predicted);
        prop_assert_eq!(d.homogeneous_applied, w_found > 0.0);
    }

    /// `hysteresis-switching` with no band and no dwell makes Eq. 20's choice at every call,
    /// whatever the calls before it.
    #[test]
    fn hysteresis_without_band_is_eq_20(cases in prop::collection::vec(case(), 1..6)) {
        let (m, n) = (cases[0].m, cases[0].n);
        let mut res = Resolver::new(m, n);
        for c in cases.iter().filter(|c| c.m == m && c.n == n) {
            let (eq20, d20) = {
                let mut fresh = Resolver::new(m, n);
                let (q, d) = fresh.resolve(Strategy::StabilitySwitching, &c.inputs()).unwrap();
                (q.to_vec(), d)
            };
            let (q, d) = res
                .resolve(Strategy::HysteresisSwitching { band: 0.0, dwell: 0 }, &c.inputs())
                .unwrap();
            prop_assert_eq!(q, &eq20[..]);
            prop_assert_eq!(d, d20);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, max_global_rejects: 1_000_000, ..ProptestConfig::default() })]

    /// A dwell of d keeps the term off for the d calls after the one that switched it off;
    /// switching off is never delayed; `reset_switching` forgets the branch. Checked against a
    /// reference state machine on a sequence of instants whose index sign is chosen (q̇ ↦ −q̇
    /// flips the sign of θ̇_h and so of the index).
    #[test]
    fn dwell_against_a_reference_machine(
        c in case(),
        dwell in 0u64..5,
        signs in prop::collection::vec(any::<bool>(), 1..40),
    ) {
        let mut res = Resolver::new(c.m, c.n);
        let s0 = res.resolve(Strategy::StabilitySwitching, &c.inputs()).unwrap().1.stability_index;
        prop_assume!(s0 != 0.0);
        let mut flipped = c.clone();
        for v in &mut flipped.velocity {
            *v = -*v;
        }
        let strategy = Strategy::HysteresisSwitching { band: 0.0, dwell };
        let (mut on, mut since): (Option<bool>, u64) = (None, 0);
        for (k, &negative) in signs.iter().enumerate() {
            let instant = if (s0 < 0.0) == negative { &c } else { &flipped };
            let d = res.resolve(strategy, &instant.inputs()).unwrap().1;
            prop_assert_eq!(d.stability_index < 0.0, negative);
            let s = d.stability_index;
            let next = match on {
                None => s <= 0.0,
                Some(true) => s <= 0.0,
                Some(false) => s <= 0.0 && since >= dwell,
            };
            since = if on == Some(next) { since + 1 } else { 0 };
            on = Some(next);
            prop_assert_eq!(d.homogeneous_applied, next, "call {}", k);
        }
        res.reset_switching();
        let d = res.resolve(strategy, &c.inputs()).unwrap().1;
        prop_assert_eq!(d.homogeneous_applied, s0 <= 0.0);
    }
}
