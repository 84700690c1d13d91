//! Allocation contract of the O(n) path: after `new`, `ArticulatedSolver::factor`,
//! `solve_in_place` and `apply`, and `OperatorResolver::resolve` and `torque` (every supported
//! strategy, full-rank and rank-deficient J, with and without damping, articulated and dense
//! operators) allocate nothing. A counting global allocator counts this thread's allocations.

mod common;

use common::random_robot::{random_state, seeded_robot, urdf};
use faer::Mat;
use rbd_core::{ArticulatedSolver, Data, Model, ShiftedSolver, crba, nonlinear_effects};
use rbd_resolve::{
    DenseInertia, InertiaOperator, NormFallback, OperatorInputs, OperatorResolver, PinvSettings,
    Strategy,
};
use rbd_sim::ArticulatedInertia;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in as allocations};
use rbd_test_support::Rng;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn nothing_allocates_after_new() {
    let (count, v) = allocations(|| vec![1u8; 10]);
    assert_eq!((count, v.len()), (1, 10));
    for (seed, joints, tree) in [(1u64, 9usize, false), (2, 25, true), (3, 4, false)] {
        let model = Model::from_urdf_str(&urdf(&seeded_robot(seed, joints, tree))).unwrap();
        let n = model.nv();
        let m = 6usize.min(n);
        let mut rng = Rng::new(seed);
        let (q, v) = random_state(&model, &mut rng);
        let mut data = Data::new(&model);
        let inertia = crba(&model, &mut data, &q).clone();
        let nl = nonlinear_effects(&model, &mut data, &q, &v).to_vec();
        let full = Mat::from_fn(m, n, |i, k| {
            rng.uniform(-1.0, 1.0) + if i == k { 1.0 } else { 0.0 }
        });
        let mut deficient = full.clone();
        for k in 0..n {
            deficient[(1, k)] = deficient[(0, k)];
        }
        let bias = vec![0.05; m];
        let task: Vec<f64> = (0..m).map(|i| 1.0 - i as f64).collect();
        let mut strategies: Vec<Strategy> = Strategy::all_default()
            .into_iter()
            .filter(|s| OperatorResolver::supports(*s))
            .collect();
        for fallback in [
            NormFallback::WeightedParticular,
            NormFallback::Pseudoinverse,
        ] {
            strategies.push(Strategy::NormSwitching {
                alpha: 1e-9,
                fallback,
            });
        }
        let mut solver = ArticulatedSolver::new(&model);
        let mut shifted = ShiftedSolver::new(&model);
        let mut dense = DenseInertia::new(n);
        let mut plain = OperatorResolver::new(m, n);
        let damping = PinvSettings {
            damping: 0.1,
            ..Default::default()
        };
        let mut damped = OperatorResolver::with_settings(m, n, damping).unwrap();
        let mut x = vec![0.5; n];
        let mut y = vec![0.0; n];
        let (count, _) = allocations(|| {
            solver.factor(&model, &mut data, &q).unwrap();
            solver.solve_in_place(&model, &mut x);
            solver.apply(&model, &x, &mut y);
            dense.factor(inertia.as_ref()).unwrap();
        });
        assert_eq!(
            count, 0,
            "articulated solver on {n} joints allocated {count} times"
        );
        for (round, jac) in [&full, &deficient].into_iter().enumerate() {
            let inputs = OperatorInputs {
                nonlinear: &nl,
                jacobian: jac.as_ref(),
                bias: &bias,
                task_acceleration: &task,
                velocity: &v,
            };
            for &s in &strategies {
                for res in [&mut plain, &mut damped] {
                    for articulated in [true, false] {
                        let (count, out) = allocations(|| {
                            let mut op =
                                ArticulatedInertia::with_weight(&model, &mut solver, &mut shifted);
                            let op: &mut dyn InertiaOperator =
                                if articulated { &mut op } else { &mut dense };
                            let (qdd, d) = res.resolve(s, &inputs, op).unwrap();
                            let first = qdd[0];
                            let tau0 = res.torque(op, &nl).unwrap()[0];
                            (first, tau0, d.rank)
                        });
                        assert!(out.0.is_finite() && out.1.is_finite());
                        assert_eq!(
                            count, 0,
                            "{s} on {m}×{n} (round {round}, articulated {articulated}) allocated {count} times"
                        );
                    }
                }
            }
        }
    }
}
