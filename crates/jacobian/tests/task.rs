//! Task row selection, task bias acceleration, velocity, position and pose error, and the
//! errors every entry point reports, on the Panda arm (7 DOF) fixture URDF.

use faer::Mat;
use nalgebra::{Rotation3, Vector3};
use rbd_core::spatial::Pose;
use rbd_core::{Data, Model, forward_kinematics_velocity, frame_placement};
use rbd_jacobian::{
    JacobianError, ReferenceFrame, Task, TaskRow, frame_bias_acceleration, frame_id,
    frame_jacobian, frame_jacobian_time_derivative, orientation_error,
};

const PANDA: &str = include_str!("../../../tests/fixtures/urdf/panda_arm.urdf");
const Q: [f64; 7] = [0.3, -0.5, 0.8, -2.0, 0.4, 1.9, -0.7];
const V: [f64; 7] = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5];

fn setup() -> (Model, Data) {
    let model = Model::from_urdf_str(PANDA).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics_velocity(&model, &mut data, &Q, &V);
    (model, data)
}

#[test]
fn task_rows_select_the_local_world_aligned_quantities() {
    let (model, data) = setup();
    let frame = frame_id(&model, "panda_hand_tcp").unwrap();
    let mut full = Mat::<f64>::zeros(6, 7);
    frame_jacobian(
        &model,
        &data,
        frame,
        ReferenceFrame::LocalWorldAligned,
        full.as_mut(),
    )
    .unwrap();
    let bias = frame_bias_acceleration(&model, &data, frame)
        .unwrap()
        .to_array();
    let rows = [
        TaskRow::AngularZ,
        TaskRow::LinearX,
        TaskRow::AngularX,
        TaskRow::LinearZ,
    ];
    for (task_rows, m) in [
        (&rows[..], 4),
        (&[TaskRow::LinearX, TaskRow::LinearY][..], 2),
        (&TaskRow::ALL[..3], 3),
        (&TaskRow::ALL[..], 6),
    ] {
        let mut task = Task::new(&model, "panda_hand_tcp", task_rows).unwrap();
        assert_eq!((task.dim(), task.nv(), task.frame()), (m, 7, frame));
        let j = task.jacobian(&model, &data).unwrap();
        assert_eq!((j.nrows(), j.ncols()), (m, 7));
        for (k, row) in task_rows.iter().enumerate() {
            for c in 0..7 {
                assert_eq!(j[(k, c)], full[(row.index(), c)]);
            }
        }
        let jv: Vec<f64> = (0..m)
            .map(|k| (0..7).map(|c| j[(k, c)] * V[c]).sum())
            .collect();
        let b = task.bias_acceleration(&model, &data).unwrap().to_vec();
        let x_dot = task.velocity(&model, &data).unwrap().to_vec();
        for (k, row) in task_rows.iter().enumerate() {
            assert_eq!(b[k], bias[row.index()]);
            assert!(
                (x_dot[k] - jv[k]).abs() < 1e-13,
                "ẋ = {x_dot:?}, J q̇ = {jv:?}"
            );
        }
    }
    let mut planar = Task::planar_position(&model, "panda_hand_tcp").unwrap();
    assert_eq!(planar.rows(), &[TaskRow::LinearX, TaskRow::LinearY]);
    assert_eq!(planar.frame_name(), "panda_hand_tcp");
    let p = frame_placement(&model, &data, frame).translation;
    assert_eq!(planar.position(&model, &data).unwrap(), &[p.x, p.y]);
}

#[test]
fn pose_error_is_translation_and_rotation_vector() {
    let (model, data) = setup();
    let frame = frame_id(&model, "panda_hand_tcp").unwrap();
    let current = frame_placement(&model, &data, frame);
    let dp = Vector3::new(0.01, -0.02, 0.03);
    let dr = Vector3::new(-0.2, 0.1, 0.05);
    let target = Pose::new(
        Rotation3::new(dr).matrix() * current.rotation,
        current.translation + dp,
    );
    let mut task = Task::full_pose(&model, "panda_hand_tcp").unwrap();
    let e = task.pose_error(&model, &data, &target).unwrap().to_vec();
    for r in 0..3 {
        assert!((e[r] - dp[r]).abs() < 1e-15, "{e:?}");
        assert!((e[r + 3] - dr[r]).abs() < 1e-14, "{e:?}");
    }
    let e2 = orientation_error(&target.rotation, &current.rotation);
    assert!((e2 - dr).norm() < 1e-14);
    // a position task gives the same linear rows; an orientation row refuses position()
    let mut xz = Task::new(
        &model,
        "panda_hand_tcp",
        &[TaskRow::LinearZ, TaskRow::LinearX],
    )
    .unwrap();
    let e = xz.pose_error(&model, &data, &target).unwrap();
    assert!((e[0] - dp.z).abs() < 1e-15 && (e[1] - dp.x).abs() < 1e-15);
    assert!(matches!(
        task.position(&model, &data),
        Err(JacobianError::OrientationHasNoPosition {
            row: TaskRow::AngularX,
            ..
        })
    ));
}

/// Moving with q̇ for a short time changes the task velocity by ≈ (J q̈ + J̇ q̇) dt with q̈ = 0.
#[test]
fn task_bias_acceleration_predicts_the_change_of_task_velocity() {
    let (model, mut data) = setup();
    let mut task = Task::full_pose(&model, "panda_hand_tcp").unwrap();
    let h = 1e-6;
    let bias = task.bias_acceleration(&model, &data).unwrap().to_vec();
    let step = |sign: f64, data: &mut Data, task: &mut Task| {
        let q: Vec<f64> = Q.iter().zip(&V).map(|(q, v)| q + sign * h * v).collect();
        forward_kinematics_velocity(&model, data, &q, &V);
        task.velocity(&model, data).unwrap().to_vec()
    };
    let plus = step(1.0, &mut data, &mut task);
    let minus = step(-1.0, &mut data, &mut task);
    for k in 0..6 {
        let fd = (plus[k] - minus[k]) / (2.0 * h);
        assert!(
            (fd - bias[k]).abs() < 1e-7 * (1.0 + bias[k].abs()),
            "row {k}: {fd} vs {}",
            bias[k]
        );
    }
}

#[test]
fn errors_name_what_does_not_fit() {
    let (model, data) = setup();
    assert_eq!(
        frame_id(&model, "no_such_link"),
        Err(JacobianError::UnknownFrame("no_such_link".into()))
    );
    assert!(matches!(
        Task::new(&model, "panda_hand_tcp", &[]),
        Err(JacobianError::EmptyTask { .. })
    ));
    assert!(matches!(
        Task::new(
            &model,
            "panda_hand_tcp",
            &[TaskRow::LinearX, TaskRow::LinearX]
        ),
        Err(JacobianError::DuplicateTaskRow {
            row: TaskRow::LinearX,
            ..
        })
    ));
    assert!(matches!(
        Task::planar_position(&model, "nowhere"),
        Err(JacobianError::UnknownFrame(_))
    ));
    let count = model.frames().len();
    let mut j = Mat::<f64>::zeros(6, 7);
    assert_eq!(
        frame_jacobian(&model, &data, count, ReferenceFrame::World, j.as_mut()),
        Err(JacobianError::FrameIndex {
            index: count,
            count
        })
    );
    assert!(frame_bias_acceleration(&model, &data, count + 3).is_err());
    let mut wrong = Mat::<f64>::zeros(6, 6);
    let e = frame_jacobian(&model, &data, 0, ReferenceFrame::World, wrong.as_mut()).unwrap_err();
    assert!(matches!(
        e,
        JacobianError::Shape {
            expected_rows: 6,
            expected_cols: 7,
            found_rows: 6,
            found_cols: 6,
            ..
        }
    ));
    assert!(e.to_string().contains("6×7"), "{e}");
    assert!(
        frame_jacobian_time_derivative(&model, &data, 0, ReferenceFrame::Local, wrong.as_mut())
            .is_err()
    );
    // a task built for another model is refused, not indexed out of bounds
    let planar = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
    let mut task = Task::planar_position(&planar, "tip").unwrap();
    assert!(task.jacobian(&model, &data).is_err());
}

/// The base link and a frame on a branch get zero columns where no joint supports them.
#[test]
fn unsupported_columns_are_zero() {
    let model =
        Model::from_urdf_str(include_str!("../../../tests/fixtures/urdf/panda.urdf")).unwrap();
    let mut data = Data::new(&model);
    let q = [0.3, -0.5, 0.8, -2.0, 0.4, 1.9, -0.7, 0.02, 0.03];
    forward_kinematics_velocity(&model, &mut data, &q, &[1.0; 9]);
    let mut j = Mat::<f64>::from_fn(6, 9, |_, _| f64::NAN); // stale contents must be overwritten
    let mut dj = Mat::<f64>::zeros(6, 9);
    let finger = frame_id(&model, "panda_leftfinger").unwrap();
    let hand = frame_id(&model, "panda_hand_tcp").unwrap();
    let finger_dof = model.frames()[finger].body - 1;
    for reference in [
        ReferenceFrame::World,
        ReferenceFrame::LocalWorldAligned,
        ReferenceFrame::Local,
    ] {
        frame_jacobian(&model, &data, hand, reference, j.as_mut()).unwrap();
        frame_jacobian_time_derivative(&model, &data, hand, reference, dj.as_mut()).unwrap();
        for c in 7..9 {
            for r in 0..6 {
                assert_eq!((j[(r, c)], dj[(r, c)]), (0.0, 0.0));
            }
        }
        frame_jacobian(&model, &data, finger, reference, j.as_mut()).unwrap();
        let other = 15 - finger_dof; // the other finger: DOF 7 ↔ 8
        assert!((0..6).all(|r| j[(r, other)] == 0.0));
        assert!((0..6).any(|r| j[(r, finger_dof)] != 0.0));
        frame_jacobian(&model, &data, 0, reference, j.as_mut()).unwrap();
        assert!((0..9).all(|c| (0..6).all(|r| j[(r, c)] == 0.0)));
    }
}

/// Partial orientation rows have a pose error only about an axis every revolute joint moving
/// the frame shares (see the task module docs); their Jacobian rows stay available.
#[test]
fn partial_orientation_rows_have_a_pose_error_only_on_a_planar_arm() {
    use TaskRow::*;
    let (model, data) = setup();
    let target = frame_placement(&model, &data, frame_id(&model, "panda_hand_tcp").unwrap());
    for rows in [
        &[LinearX, LinearY, LinearZ, AngularZ][..],
        &[AngularX, LinearZ, AngularY],
    ] {
        let mut task = Task::new(&model, "panda_hand_tcp", rows).unwrap();
        let angular: Vec<TaskRow> = rows.iter().copied().filter(|r| r.is_angular()).collect();
        let refused = |e: JacobianError| matches!(e, JacobianError::PartialOrientation { ref frame, ref rows } if frame == "panda_hand_tcp" && *rows == angular);
        assert!(refused(task.check_pose_error().unwrap_err()));
        assert!(refused(
            task.pose_error(&model, &data, &target).unwrap_err()
        ));
        assert!(task.jacobian(&model, &data).is_ok());
    }
    for rows in [&TaskRow::ALL[..], &[LinearX, LinearZ]] {
        let mut task = Task::new(&model, "panda_hand_tcp", rows).unwrap();
        assert!(task.pose_error(&model, &data, &target).is_ok());
    }
    // the planar arm turns about z only: rz has an error, rx does not
    let planar = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
    let mut planar_data = Data::new(&planar);
    forward_kinematics_velocity(&planar, &mut planar_data, &[0.1, 0.2, 0.3], &[0.0; 3]);
    let mut rz = Task::new(&planar, "tip", &[LinearX, LinearY, AngularZ]).unwrap();
    let pose = frame_placement(&planar, &planar_data, rz.frame());
    let e = rz.pose_error(&planar, &planar_data, &pose).unwrap();
    assert_eq!(e, [0.0, 0.0, 0.0]);
    let rx = Task::new(&planar, "tip", &[LinearX, AngularX]).unwrap();
    assert!(rx.check_pose_error().is_err());
    // a planar joint (URDF `planar`) turns about its z as a revolute joint does; a floating
    // joint about any axis, so a single angular row has no error on it
    let body = |kind: &str| {
        format!(
            "<robot name=\"r\"><link name=\"world\"/><link name=\"tip\"><inertial><mass value=\"1\"/>\
             <inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\
             <joint name=\"j\" type=\"{kind}\"><parent link=\"world\"/><child link=\"tip\"/>\
             <axis xyz=\"0 0 1\"/></joint></robot>"
        )
    };
    let on_planar = Model::from_urdf_str(&body("planar")).unwrap();
    let rz = Task::new(&on_planar, "tip", &[LinearX, LinearY, AngularZ]).unwrap();
    assert!(rz.check_pose_error().is_ok());
    let rx = Task::new(&on_planar, "tip", &[LinearX, AngularX]).unwrap();
    assert!(rx.check_pose_error().is_err());
    let on_free = Model::from_urdf_str(&body("floating")).unwrap();
    let rz = Task::new(&on_free, "tip", &[LinearX, LinearY, AngularZ]).unwrap();
    assert!(rz.check_pose_error().is_err());
}
