//! Joint-space goals (`rbd_sim::joint_control`): the joint path's feed-forward is the derivative
//! of q_d (central differences, joins included), computed torque is `M θ̈ + N` and allocates
//! nothing, the closed loop on the iiwa reaches its goals (the error obeying
//! `ë + K_v ė + K_p e = 0`, zero from rest on a path from q₀), and bad goals are refused
//! naming the joint or the vector.

use rbd_core::{Data, LoadOptions, Model, crba, nonlinear_effects};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::{Friction, JointComputedTorque, JointGoalError, Plant, Rk4, Trajectory, joint_path};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn iiwa() -> Model {
    Model::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/iiwa.urdf"
    ))
    .unwrap()
}

fn deg(values: [f64; 7]) -> Vec<f64> {
    values.iter().map(|d| d.to_radians()).collect()
}

fn q0() -> Vec<f64> {
    deg([0.0, 30.0, 0.0, -60.0, 0.0, 60.0, 0.0])
}

fn goals() -> Vec<Vec<f64>> {
    vec![
        deg([40.0, 50.0, -20.0, -90.0, 30.0, 30.0, 60.0]),
        deg([-30.0, 20.0, 10.0, -40.0, -20.0, 80.0, -45.0]),
    ]
}

fn sample(t: &dyn Trajectory, at: f64) -> [Vec<f64>; 3] {
    let n = t.dim();
    let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    t.sample(at, &mut p, &mut v, &mut a);
    [p, v, a]
}

#[test]
fn joint_path_feed_forward_is_its_derivative() {
    let model = iiwa();
    let path = joint_path(&model, &q0(), &goals(), &[1.2, 0.8], "goals").unwrap();
    assert_eq!((path.dim(), path.duration()), (7, 2.0));
    let h = 1e-6;
    // 400 instants and the join; the jerk steps at the join, so ẍ's difference is O(h) there
    for at in (0..400)
        .map(|k| 2.0 * (k as f64 + 0.5) / 400.0)
        .chain([1.2])
    {
        let [_, v, a] = sample(&path, at);
        let [pp, vp, _] = sample(&path, at + h);
        let [pm, vm, _] = sample(&path, at - h);
        for j in 0..7 {
            let (dv, da) = ((pp[j] - pm[j]) / (2.0 * h), (vp[j] - vm[j]) / (2.0 * h));
            assert!((dv - v[j]).abs() < 1e-7 * (1.0 + v[j].abs()), "q̇ at {at}");
            let tolerance = 1e-5 * (1.0 + a[j].abs()) + if at == 1.2 { 1e-3 } else { 0.0 };
            assert!((da - a[j]).abs() < tolerance, "q̈ at {at}: {da} vs {}", a[j]);
        }
    }
    // at rest on every goal
    for (at, goal) in [(1.2, &goals()[0]), (2.0, &goals()[1]), (3.0, &goals()[1])] {
        let [p, v, a] = sample(&path, at);
        for j in 0..7 {
            assert!((p[j] - goal[j]).abs() < 1e-12 && v[j].abs() < 1e-12 && a[j].abs() < 1e-9);
        }
    }
}

#[test]
fn computed_torque_is_m_theta_ddot_plus_n_and_allocates_nothing() {
    let model = iiwa();
    let path = joint_path(&model, &q0(), &goals(), &[1.2, 0.8], "goals").unwrap();
    let mut control = JointComputedTorque::new(&model, vec![100.0; 7], vec![20.0; 7]).unwrap();
    let mut data = Data::new(&model);
    let q = deg([5.0, 35.0, -3.0, -58.0, 4.0, 57.0, 2.0]);
    let v = vec![0.1, -0.2, 0.05, 0.3, -0.1, 0.2, 0.4];
    let tau = control
        .torque(&model, &mut data, &path, 0.7, &q, &v)
        .to_vec();
    // θ̈ = q̈_d + K_v (q̇_d − q̇) + K_p (q_d − q), by hand
    let [qd, vd, ad] = sample(&path, 0.7);
    let theta: Vec<f64> = (0..7)
        .map(|j| ad[j] + 20.0 * (vd[j] - v[j]) + 100.0 * (qd[j] - q[j]))
        .collect();
    assert_eq!(control.acceleration(), &theta[..]);
    let m = crba(&model, &mut data, &q).clone();
    let n = nonlinear_effects(&model, &mut data, &q, &v).to_vec();
    for i in 0..7 {
        let expected = (0..7).map(|j| m[(i, j)] * theta[j]).sum::<f64>() + n[i];
        assert!(
            (tau[i] - expected).abs() < 1e-10 * (1.0 + expected.abs()),
            "joint {i}"
        );
    }
    let (count, _) = allocations_in(|| {
        control.torque(&model, &mut data, &path, 0.8, &q, &v);
    });
    assert_eq!(count, 0);
}

#[test]
fn the_closed_loop_reaches_its_goals() {
    let model = iiwa();
    let path = joint_path(&model, &q0(), &goals(), &[1.2, 0.8], "goals").unwrap();
    let mut control = JointComputedTorque::new(&model, vec![256.0; 7], vec![32.0; 7]).unwrap();
    let mut plant = Plant::new(model.clone(), Friction::none(7));
    let mut data = Data::new(&model);
    let mut rk4 = Rk4::for_model(&model);
    let (mut q, mut v) = (q0(), vec![0.0; 7]);
    let dt = 0.002;
    let mut worst: f64 = 0.0;
    let mut at_goal_0: f64 = f64::NAN;
    for k in 0..=1250 {
        let t = k as f64 * dt;
        let tau = control.torque(&model, &mut data, &path, t, &q, &v).to_vec();
        let e = control.error().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        worst = worst.max(e);
        if k == 600 {
            at_goal_0 = (0..7)
                .map(|j| (q[j] - goals()[0][j]).abs())
                .fold(0.0, f64::max);
        }
        rk4.step(t, dt, &mut q, &mut v, |_, qs, vs, out| {
            plant.acceleration(qs, vs, &tau, out).unwrap();
        });
    }
    // the model is the plant: the only error is the torque held over each 2 ms step
    assert!(worst < 1e-3, "largest joint error {worst} rad");
    assert!(at_goal_0 < 1e-3, "first goal missed by {at_goal_0} rad");
    let miss = (0..7)
        .map(|j| (q[j] - goals()[1][j]).abs())
        .fold(0.0, f64::max);
    assert!(
        miss < 1e-5 && v.iter().all(|x| x.abs() < 1e-4),
        "end: {miss} rad, v {v:?}"
    );
}

#[test]
fn bad_joint_goals_are_refused_by_name() {
    let model = iiwa();
    let q0 = q0();
    let err = |goals: Vec<Vec<f64>>, durations: &[f64]| {
        joint_path(&model, &q0, &goals, durations, "goals")
            .err()
            .unwrap()
            .to_string()
    };
    let short = err(vec![vec![0.0; 6]], &[1.0]);
    assert!(
        short.contains("goals[0]: expected 7 values") && short.contains("found 6"),
        "{short}"
    );
    // joint 4 of the iiwa stops at ±120°
    let mut far = goals();
    far[1][3] = 130f64.to_radians();
    let outside = err(far, &[1.0, 1.0]);
    assert!(
        outside.contains("goals[1]")
            && outside.contains("'lbr_iiwa_joint_4'")
            && outside.contains("outside the limits"),
        "{outside}"
    );
    let mut nan = goals();
    nan[0][2] = f64::NAN;
    assert!(err(nan, &[1.0, 1.0]).contains("non-finite"));
    assert!(err(goals(), &[1.0]).contains("2 goals, 1 durations"));
    assert!(err(goals(), &[1.0, 0.0]).contains("durations[1]"));
    let gains = JointComputedTorque::new(&model, vec![1.0; 6], vec![1.0; 7]).unwrap_err();
    assert!(
        gains.to_string().contains("gains.kp: expected 7"),
        "{gains}"
    );
    // a floating base is refused: its q holds a quaternion
    let solo = Model::from_urdf_file_with(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/solo12.urdf"),
        LoadOptions::default().with_floating_base(true),
    )
    .unwrap();
    let floating =
        joint_path(&solo, &solo.neutral(), &[solo.neutral()], &[1.0], "goals").unwrap_err();
    assert!(
        matches!(floating, JointGoalError::FloatingBase { nq: 19, nv: 18 }),
        "{floating}"
    );
    assert!(JointComputedTorque::new(&solo, vec![1.0; 18], vec![1.0; 18]).is_err());
}
