//! Allocation contract: after `new`, `Resolver::resolve` (every strategy, full-rank and
//! rank-deficient J, with and without damping), `Resolver::torque`, `Pinv::compute` and
//! `WeightedPinv::compute*` allocate nothing. A counting global allocator counts this thread's
//! allocations (thread-local, so the test harness's own threads do not interfere).

use faer::Mat;
use rbd_resolve::{
    Inputs, NormFallback, Pinv, PinvSettings, Resolver, Strategy, Weight, WeightedPinv,
};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in as allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn nothing_allocates_after_new() {
    // the counter sees this thread's allocations
    let (count, v) = allocations(|| vec![1u8; 10]);
    assert_eq!((count, v.len()), (1, 10));
    for (m, n) in [(6usize, 7usize), (2, 3), (3, 8), (1, 4)] {
        let inertia = Mat::from_fn(n, n, |i, j| {
            if i == j {
                2.0 + i as f64
            } else {
                0.2 / (1.0 + (i + j) as f64)
            }
        });
        let full = Mat::from_fn(m, n, |i, k| {
            ((i * 7 + k * 3) % 5) as f64 * 0.3 - 0.5 + if i == k { 1.0 } else { 0.0 }
        });
        let mut deficient = full.clone();
        if m >= 2 {
            for k in 0..n {
                deficient[(1, k)] = deficient[(0, k)];
            }
        }
        let nl: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.0).collect();
        let vel: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64).sin()).collect();
        let bias = vec![0.05; m];
        let task: Vec<f64> = (0..m).map(|i| 1.0 - i as f64).collect();
        let mut strategies = Strategy::all_default().to_vec();
        strategies.push(Strategy::NormSwitching {
            alpha: 1e-6,
            fallback: NormFallback::WeightedParticular,
        });
        strategies.push(Strategy::NormSwitching {
            alpha: 1e-6,
            fallback: NormFallback::Pseudoinverse,
        });
        strategies.push(Strategy::HysteresisSwitching {
            band: 0.1,
            dwell: 3,
        });
        strategies.push(Strategy::BlendedSwitching { horizon: 0.02 });
        let mut plain = Resolver::new(m, n);
        let mut damped = Resolver::with_settings(
            m,
            n,
            PinvSettings {
                damping: 0.1,
                ..Default::default()
            },
        )
        .unwrap();
        let mut pinv = Pinv::new(m, n);
        let mut weighted = WeightedPinv::new(m, n);
        let mut x = vec![0.0; n];
        for (round, jac) in [&full, &deficient, &full].into_iter().enumerate() {
            let inputs = Inputs {
                inertia: inertia.as_ref(),
                nonlinear: &nl,
                jacobian: jac.as_ref(),
                bias: &bias,
                task_acceleration: &task,
                velocity: &vel,
            };
            for &s in &strategies {
                for res in [&mut plain, &mut damped] {
                    let (count, out) = allocations(|| {
                        let (q, d) = res.resolve(s, &inputs).unwrap();
                        let first = q[0];
                        let tau0 = res.torque(inertia.as_ref(), &nl).unwrap()[0];
                        (first, tau0, d.rank)
                    });
                    assert!(out.0.is_finite() && out.1.is_finite());
                    assert_eq!(
                        count, 0,
                        "{s} on {m}×{n} (round {round}) allocated {count} times"
                    );
                }
            }
            let (count, _) = allocations(|| {
                pinv.compute(jac.as_ref()).unwrap();
                pinv.apply(&task, &mut x);
                pinv.project_null_in_place(&mut x);
                for w in [Weight::InertiaSquared, Weight::DampedTorque { beta: 0.4 }] {
                    weighted.compute(w, inertia.as_ref(), jac.as_ref()).unwrap();
                    weighted.apply(&task, &mut x);
                    weighted
                        .compute_full_rank(w, inertia.as_ref(), jac.as_ref())
                        .unwrap();
                    weighted.apply(&task, &mut x);
                    weighted.form_matrix();
                }
            });
            assert_eq!(
                count, 0,
                "pseudoinverses on {m}×{n} allocated {count} times"
            );
        }
    }
}
