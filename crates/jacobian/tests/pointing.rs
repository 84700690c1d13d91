//! The pointing rows of [`Task::with_pointing`] against finite differences of their
//! coordinates along random motions `q(t) = q + v t + ½ a t²`, on seeded random chains and
//! trees and on the Panda arm: `ẋ = J v` (Jacobian and velocity) and `ẍ = J a + J̇q̇` (bias).

use rbd_core::{Data, Model, forward_kinematics, forward_kinematics_velocity};
use rbd_jacobian::{JacobianError, Pointing, Task, TaskRow};
use rbd_test_support::Rng;
use rbd_test_support::random_robot::{random_state, seeded_robot, urdf};

const PANDA: &str = include_str!("../../../tests/fixtures/urdf/panda_arm.urdf");

/// The pointing coordinates (last two task positions) at q.
fn coordinates(model: &Model, task: &mut Task, q: &[f64]) -> [f64; 2] {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let x = task.position(model, &data).unwrap();
    let m = x.len();
    [x[m - 2], x[m - 1]]
}

fn unit_vector(rng: &mut Rng) -> [f64; 3] {
    loop {
        let v = rng.vec3(-1.0, 1.0);
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.2 {
            return v.map(|x| x / n);
        }
    }
}

/// Checks J, J̇q̇, velocity and error of the pointing rows of a task on `frame` at a random
/// state; the axis and direction are random, the start at least 0.3 rad from the opposite axis.
fn check(model: &Model, frame: &str, rows: &[TaskRow], seed: u64) {
    let mut rng = Rng::new(seed);
    let (q, v) = random_state(model, &mut rng);
    let a: Vec<f64> = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let pointing = loop {
        let p = Pointing::new(frame, unit_vector(&mut rng), unit_vector(&mut rng)).unwrap();
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &q);
        let r =
            rbd_core::frame_placement(model, &data, rbd_jacobian::frame_id(model, frame).unwrap())
                .rotation;
        if p.angle(&r) < std::f64::consts::PI - 0.3 {
            break p;
        }
    };
    let mut task = Task::with_pointing(model, frame, rows, pointing).unwrap();
    let m = rows.len() + 2;
    assert_eq!(task.dim(), m);
    let mut data = Data::new(model);
    forward_kinematics_velocity(model, &mut data, &q, &v);
    let j = task.jacobian(model, &data).unwrap().to_owned();
    let bias = task.bias_acceleration(model, &data).unwrap().to_vec();
    let velocity = task.velocity(model, &data).unwrap().to_vec();
    let error = task
        .pose_error(
            model,
            &data,
            &rbd_core::Pose::from_xyz_rpy([0.0; 3], [0.0; 3]),
        )
        .unwrap()
        .to_vec();
    let x0 = task.position(model, &data).unwrap().to_vec();

    // x along q(t) = q + v t + ½ a t², central differences at t = 0
    let h = 1e-4;
    let at = |t: f64, task: &mut Task| {
        let qt: Vec<f64> = (0..q.len())
            .map(|i| q[i] + v[i] * t + 0.5 * a[i] * t * t)
            .collect();
        coordinates(model, task, &qt)
    };
    let (xp, xm) = (at(h, &mut task), at(-h, &mut task));
    for i in 0..2 {
        let k = rows.len() + i;
        let jv: f64 = (0..q.len()).map(|c| j[(k, c)] * v[c]).sum();
        let ja: f64 = (0..q.len()).map(|c| j[(k, c)] * a[c]).sum();
        let fd_rate = (xp[i] - xm[i]) / (2.0 * h);
        let fd_acceleration = (xp[i] - 2.0 * x0[k] + xm[i]) / (h * h);
        let scale = 1.0 + jv.abs() + fd_acceleration.abs();
        assert!(
            (jv - fd_rate).abs() < 1e-6 * scale,
            "{frame} row {i}: J v = {jv}, FD {fd_rate}"
        );
        assert!(
            (velocity[k] - jv).abs() < 1e-12 * scale,
            "{frame} row {i}: velocity {} vs J v {jv}",
            velocity[k]
        );
        assert!(
            (ja + bias[k] - fd_acceleration).abs() < 1e-4 * scale,
            "{frame} row {i}: J a + J̇q̇ = {}, FD {fd_acceleration}",
            ja + bias[k]
        );
        assert_eq!(error[k], -x0[k]);
    }
}

#[test]
fn pointing_rows_match_finite_differences_on_random_robots() {
    for seed in 0..24u64 {
        let n = 3 + (seed as usize % 6);
        let tree = seed % 3 == 2;
        let text = urdf(&seeded_robot(seed, n, tree));
        let model = Model::from_urdf_str(&text).unwrap();
        let frame = model.frames().last().unwrap().name.clone();
        check(&model, &frame, &[], seed);
        check(&model, &frame, &TaskRow::ALL[..3], seed ^ 0x55);
    }
}

#[test]
fn pointing_rows_match_finite_differences_on_the_panda() {
    let model = Model::from_urdf_str(PANDA).unwrap();
    for seed in 0..8u64 {
        check(&model, "panda_hand_tcp", &TaskRow::ALL[..3], 100 + seed);
        check(
            &model,
            "panda_link5",
            &[TaskRow::LinearZ, TaskRow::LinearX],
            200 + seed,
        );
    }
}

#[test]
fn pointing_rows_are_orthonormal_images_of_the_angular_jacobian_at_alignment() {
    // at u = d, rows (d × b₁, d × b₂)ᵀ J_ω: the pointing Jacobian is J_ω seen in a basis
    let model = Model::from_urdf_str(PANDA).unwrap();
    let q = [0.3, -0.5, 0.8, -2.0, 0.4, 1.9, -0.7];
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let frame = rbd_jacobian::frame_id(&model, "panda_hand_tcp").unwrap();
    let r = rbd_core::frame_placement(&model, &data, frame).rotation;
    let d = r.column(2).into_owned();
    let p = Pointing::new("panda_hand_tcp", [0.0, 0.0, 1.0], d.into()).unwrap();
    let mut task = Task::with_pointing(&model, "panda_hand_tcp", &[], p).unwrap();
    let j = task.jacobian(&model, &data).unwrap().to_owned();
    let mut full = Task::new(&model, "panda_hand_tcp", &TaskRow::ALL[3..]).unwrap();
    let jw = full.jacobian(&model, &data).unwrap().to_owned();
    let [b1, b2] = p.basis();
    for (i, g) in [d.cross(&b1), d.cross(&b2)].iter().enumerate() {
        for c in 0..7 {
            let want: f64 = (0..3).map(|k| g[k] * jw[(k, c)]).sum();
            assert!((j[(i, c)] - want).abs() < 1e-12, "row {i} col {c}");
        }
    }
    let x = task.position(&model, &data).unwrap();
    assert!(x[0].abs() < 1e-12 && x[1].abs() < 1e-12, "{x:?}");
}

#[test]
fn pointing_refuses_orientation_rows_and_zero_vectors() {
    let model = Model::from_urdf_str(PANDA).unwrap();
    let p = Pointing::new("panda_hand_tcp", [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]).unwrap();
    let err = Task::with_pointing(
        &model,
        "panda_hand_tcp",
        &[TaskRow::LinearX, TaskRow::AngularZ],
        p,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        JacobianError::PointingWithOrientationRows {
            row: TaskRow::AngularZ,
            ..
        }
    ));
    assert!(err.to_string().contains("panda_hand_tcp"), "{err}");
    assert!(matches!(
        Task::with_pointing(&model, "no_such_link", &[], p),
        Err(JacobianError::UnknownFrame(_))
    ));
    let err = Pointing::new("panda_hand_tcp", [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]).unwrap_err();
    assert!(err.to_string().contains("pointing direction"), "{err}");
    assert!(matches!(
        Pointing::new("panda_hand_tcp", [f64::NAN, 0.0, 1.0], [1.0, 0.0, 0.0]),
        Err(JacobianError::NonFinite { .. })
    ));
}
