//! The controller's two resolution paths: on a 25-joint chain the recursive and the dense path
//! give the same torque for every strategy, `Auto` takes the recursive one from the crossover
//! on (damped torque's is higher), a recursive control step allocates nothing, and
//! `rbd-sim bench --scaling` prints its tables with zero allocations, or one error line.

mod common;

use common::{fails_with, rbd_sim, stdout_json, stdout_text};
use rbd_core::{Data, forward_kinematics, frame_placement};
use rbd_jacobian::Task;
use rbd_resolve::{OperatorResolver, Strategy};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::workload::random_states;
use rbd_sim::workload::scaling_chain;
use rbd_sim::{QuinticLine, RECURSIVE_CROSSOVER, ResolvePath, ResolvedAcceleration};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Per state: θ̈, τ, the round-off scale of τ = Mθ̈ + N (`‖M‖∞‖θ̈‖∞ + ‖N‖∞`), and whether
/// the step ran recursively.
type Steps = Vec<(Vec<f64>, Vec<f64>, f64, bool)>;

/// The steps of `strategy` on `path` on the `n`-joint scaling chain, at eight random states.
fn steps(n: usize, strategy: Strategy, path: ResolvePath) -> Steps {
    let model = scaling_chain(n).unwrap();
    let frame = model.frames().len() - 1;
    let tip = model.frames()[frame].name.clone();
    let states = random_states(&model, 8, 42);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &states[0][0]);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    let task = Task::full_pose(&model, &tip).unwrap();
    let mut controller =
        ResolvedAcceleration::new(&model, task, strategy, vec![256.0; 6], vec![32.0; 6], start);
    controller.path = path;
    let max_abs = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = Vec::new();
    for (k, [q, v, _]) in states.iter().enumerate() {
        let tau = controller
            .torque(&model, &mut data, &trajectory, 0.1 * k as f64, q, v)
            .unwrap()
            .to_vec();
        let qdd = controller.acceleration().to_vec();
        let nle = data.nle.clone();
        let mass = rbd_core::crba(&model, &mut data, q);
        let m_norm = (0..n)
            .map(|i| (0..n).map(|j| mass[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let scale = m_norm * max_abs(&qdd) + max_abs(&nle);
        out.push((qdd, tau, scale, controller.used_recursive_path()));
    }
    out
}

#[test]
fn recursive_and_dense_paths_give_the_same_torque() {
    let n = 25;
    assert!(n >= RECURSIVE_CROSSOVER);
    for strategy in Strategy::all_default() {
        let dense = steps(n, strategy, ResolvePath::Dense);
        let recursive = steps(n, strategy, ResolvePath::Recursive);
        let auto = steps(n, strategy, ResolvePath::Auto);
        let supported = OperatorResolver::supports(strategy);
        for ((d, r), a) in dense.iter().zip(&recursive).zip(&auto) {
            let auto_recursive = ResolvePath::Auto.is_recursive(strategy, n);
            assert!(
                !d.3 && r.3 == supported && a.3 == auto_recursive,
                "{strategy}"
            );
            // θ̈ to 1e-10 of its size; τ = Mθ̈ + N to 1e-10 of the terms it sums
            let qdd_scale = d.0.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (x, y) in d.0.iter().zip(&r.0) {
                assert!(
                    (x - y).abs() <= 1e-10 * qdd_scale,
                    "{strategy}: θ̈ {x} vs {y}"
                );
            }
            for (x, y) in d.1.iter().zip(&r.1) {
                assert!((x - y).abs() <= 1e-10 * d.2, "{strategy}: τ {x} vs {y}");
            }
            let same = if auto_recursive { &r.1 } else { &d.1 };
            assert_eq!(same, &a.1, "{strategy}: Auto is one of the two paths");
        }
    }
    // below the crossover Auto is the dense path
    let small = steps(7, Strategy::StabilitySwitching, ResolvePath::Auto);
    assert!(small.iter().all(|s| !s.3));
}

#[test]
fn a_recursive_control_step_allocates_nothing() {
    let model = scaling_chain(30).unwrap();
    let frame = model.frames().len() - 1;
    let tip = model.frames()[frame].name.clone();
    let states = random_states(&model, 4, 7);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &states[0][0]);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    for strategy in Strategy::all_default() {
        let task = Task::full_pose(&model, &tip).unwrap();
        let mut controller =
            ResolvedAcceleration::new(&model, task, strategy, vec![256.0; 6], vec![32.0; 6], start);
        controller.path = ResolvePath::Recursive;
        for (k, [q, v, _]) in states.iter().enumerate() {
            let (count, tau0) = allocations_in(|| {
                controller
                    .torque(&model, &mut data, &trajectory, 0.1 * k as f64, q, v)
                    .unwrap()[0]
            });
            assert!(tau0.is_finite());
            assert_eq!(count, 0, "{strategy} allocated {count} times");
            assert_eq!(
                controller.used_recursive_path(),
                OperatorResolver::supports(strategy)
            );
        }
    }
}

#[test]
fn bench_scaling_prints_the_tables() {
    let text = stdout_text(&rbd_sim(&["bench", "--scaling", "--sizes", "3,8"]));
    assert!(
        text.contains("| DOF | rnea | aba | jacobian | crba |"),
        "{text}"
    );
    assert!(
        text.contains("| stability-switching | recursive |"),
        "{text}"
    );
    assert!(
        text.contains("| damped-torque:beta=0.5 | recursive |"),
        "{text}"
    );
    assert!(
        text.contains("allocations inside the timed batches: 0;"),
        "{text}"
    );
    let json = stdout_json(&rbd_sim(&["bench", "--scaling", "--sizes", "4", "--json"]));
    let chain = &json.as_array().unwrap()[0];
    assert_eq!(chain["dof"], 4);
    assert_eq!(chain["steps"].as_array().unwrap().len(), 8);
    assert!(chain["rnea"]["ns"].as_f64().unwrap() > 0.0);
    fails_with(
        &["bench", "--scaling", "--sizes", "0"],
        "error: --sizes: a chain needs at least one joint, found 0",
    );
    fails_with(
        &["bench", "--scaling", "--urdf", "robots/planar3.urdf"],
        "error: the argument '--scaling' cannot be used with '--urdf <FILE>' (see rbd-sim --help)",
    );
}
