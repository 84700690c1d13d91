//! Cross-validation against Pinocchio 4.1 (tests/fixtures/*.json at the workspace root): J in
//! World, LocalWorldAligned and Local, J̇ (LWA) and J̇q̇ of each file's `ee_frame`, for every
//! sample, to ‖err‖∞ ≤ 1e-9 · max(1, ‖ref‖∞).

use faer::Mat;
use rbd_core::{Data, forward_kinematics_velocity, frame_placement};
use rbd_jacobian::{
    ReferenceFrame, Task, frame_bias_acceleration, frame_id, frame_jacobian,
    frame_jacobian_time_derivative,
};
use rbd_test_support::compare::{
    column, mat_from_rows, mat_max_abs as max_abs, mat_max_abs_diff as max_abs_diff,
};
use rbd_test_support::fixtures::{load_reference, reference_model};

const TOLERANCE: f64 = 1e-9;

/// Largest relative error seen per quantity, reported with `--nocapture`.
#[derive(Default)]
struct Worst {
    names: Vec<&'static str>,
    errors: Vec<f64>,
}

impl Worst {
    fn check(&mut self, robot: &str, sample: usize, what: &'static str, err: f64, scale: f64) {
        let rel = err / scale.max(1.0);
        assert!(
            rel <= TOLERANCE,
            "{robot} sample {sample} {what}: ‖err‖∞ = {err:e} (scale {scale:e}) exceeds {TOLERANCE:e}"
        );
        match self.names.iter().position(|n| *n == what) {
            Some(k) => self.errors[k] = self.errors[k].max(rel),
            None => {
                self.names.push(what);
                self.errors.push(rel);
            }
        }
    }
}

fn check_robot(file: &str) {
    let fixture = load_reference(&format!("{file}.json"));
    let model = reference_model(&fixture);
    assert_eq!(
        model.joint_names().collect::<Vec<_>>(),
        fixture.joint_names,
        "{file}: joint order"
    );
    let frame_name = fixture.ee_frame.as_str();
    let frame = frame_id(&model, frame_name).unwrap();
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut jacobian = Mat::<f64>::zeros(6, n);
    let mut djacobian = Mat::<f64>::zeros(6, n);
    let mut task = Task::position_3d(&model, frame_name).unwrap();
    let mut worst = Worst::default();
    assert_eq!(fixture.samples.len(), 20, "{file}: sample count");
    for (k, s) in fixture.samples.iter().enumerate() {
        let (q, v) = (&s.q, &s.v);
        forward_kinematics_velocity(&model, &mut data, q, v);

        // the frame itself: placement of the end effector
        let pose = frame_placement(&model, &data, frame);
        let r_ref = mat_from_rows(&s.ee_rotation);
        let r = Mat::from_fn(3, 3, |i, j| pose.rotation[(i, j)]);
        worst.check(
            file,
            k,
            "ee_rotation",
            max_abs_diff(r.as_ref(), r_ref.as_ref()),
            1.0,
        );
        let p_ref = &s.ee_translation;
        let p = task.position(&model, &data).unwrap();
        let err = (0..3).map(|i| (p[i] - p_ref[i]).abs()).fold(0.0, f64::max);
        worst.check(
            file,
            k,
            "task position",
            err,
            p_ref.iter().fold(0.0, |m, x| m.max(x.abs())),
        );

        for (reference, key, rows) in [
            (ReferenceFrame::LocalWorldAligned, "J_lwa", &s.j_lwa),
            (ReferenceFrame::World, "J_world", &s.j_world),
            (ReferenceFrame::Local, "J_local", &s.j_local),
        ] {
            frame_jacobian(&model, &data, frame, reference, jacobian.as_mut()).unwrap();
            let expected = mat_from_rows(rows);
            worst.check(
                file,
                k,
                key,
                max_abs_diff(jacobian.as_ref(), expected.as_ref()),
                max_abs(expected.as_ref()),
            );
        }

        frame_jacobian_time_derivative(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            djacobian.as_mut(),
        )
        .unwrap();
        let expected = mat_from_rows(&s.dj_lwa);
        worst.check(
            file,
            k,
            "dJ_lwa",
            max_abs_diff(djacobian.as_ref(), expected.as_ref()),
            max_abs(expected.as_ref()),
        );

        let expected = column(&s.djv_lwa);
        let bias = column(
            &frame_bias_acceleration(&model, &data, frame)
                .unwrap()
                .to_array(),
        );
        worst.check(
            file,
            k,
            "dJv_lwa (bias acceleration)",
            max_abs_diff(bias.as_ref(), expected.as_ref()),
            max_abs(expected.as_ref()),
        );
        let product = &djacobian * column(v);
        worst.check(
            file,
            k,
            "dJ_lwa · v",
            max_abs_diff(product.as_ref(), expected.as_ref()),
            max_abs(expected.as_ref()),
        );
    }
    for (name, err) in worst.names.iter().zip(&worst.errors) {
        println!("{file:>16} {name:<28} max relative error {err:.2e}");
    }
}

#[test]
fn planar3_matches_pinocchio() {
    check_robot("planar3");
}

#[test]
fn planar3_gravity_matches_pinocchio() {
    check_robot("planar3_gravity");
}

#[test]
fn panda_arm_matches_pinocchio() {
    check_robot("panda_arm");
}

#[test]
fn panda_tree_matches_pinocchio() {
    check_robot("panda");
}

#[test]
fn ur5_matches_pinocchio() {
    check_robot("ur5");
}

#[test]
fn solo12_floating_base_matches_pinocchio() {
    check_robot("solo12_floating");
    check_robot("solo12_floating_armature");
}

#[test]
fn talos_floating_base_matches_pinocchio() {
    check_robot("talos_floating");
}

#[test]
fn panda_arm_with_armature_matches_pinocchio() {
    check_robot("panda_arm_armature");
}
