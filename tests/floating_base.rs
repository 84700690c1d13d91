//! Floating bases (a free-flyer root joint, nq = nv + 1) on random chains and trees and on the
//! shipped Solo-12 and TALOS: the physics identities with Ṁ and ∂V/∂q taken by finite
//! differences on the configuration manifold (q ⊕ h v), the Jacobian by finite differences on
//! it, `integrate`/`difference` inverse to each other, the loader's `floating` root joint and
//! its refusals. Pinocchio's values are checked in tests/reference.rs and
//! crates/jacobian/tests/fixtures.rs.

mod common;

use common::assert_close;
use common::physics::{check_identities, step};
use common::random_robot::floating_model_and_state;
use proptest::prelude::*;
use rbd_core::{
    Data, JointKind, LoadOptions, Model, difference, forward_kinematics, frame_placement, rnea,
};

fn floating(file: &str) -> Model {
    let options = LoadOptions::default().with_floating_base(true);
    Model::from_urdf_file_with(common::robot_path(file), options).expect("robot loads")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn identities_hold_on_random_floating_trees((model, q, v, a) in floating_model_and_state(1..10, true)) {
        check_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_floating_chains((model, q, v, a) in floating_model_and_state(1..6, false)) {
        check_identities(&model, &q, &v, &a);
    }

    /// `difference` inverts `integrate`, and `integrate` keeps the quaternion on the sphere.
    #[test]
    fn integrate_and_difference_are_inverse((model, q, v, _a) in floating_model_and_state(1..5, true), dt in -3.0..3.0f64) {
        let q1 = step(&model, &q, &v, dt);
        let norm = q1[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assert!((norm - 1.0).abs() < 1e-14);
        let mut dv = vec![0.0; model.nv()];
        difference(&model, &q, &q1, &mut dv);
        // the logarithm returns the rotation of angle ≤ π: compare where the turn is below π
        let turn = dt.abs() * (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]).sqrt();
        if turn < 3.1 {
            let expected: Vec<f64> = v.iter().map(|x| x * dt).collect();
            assert_close("difference(q, q ⊕ v dt) = v dt", &dv, &expected, 1e-9);
        }
        let back = step(&model, &q, &dv, 1.0);
        let mut zero = vec![0.0; model.nv()];
        difference(&model, &q1, &back, &mut zero);
        assert_close("q ⊕ (q1 ⊖ q) = q1", &zero, &vec![0.0; model.nv()], 1e-9);
    }
}

#[test]
fn identities_hold_on_the_quadruped_and_the_humanoid() {
    for file in ["solo12.urdf", "talos_reduced.urdf"] {
        let mut model = floating(file);
        let n = model.nv();
        let mut q = model.neutral();
        q[..3].copy_from_slice(&[0.3, -0.2, 0.9]);
        let quat = [0.2, -0.4, 0.1, 0.9];
        let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[3 + k] = quat[k] / norm;
        }
        for (k, x) in q[7..].iter_mut().enumerate() {
            *x = 0.3 * ((k as f64) * 0.7).sin();
        }
        let v: Vec<f64> = (0..n).map(|i| 0.9 - 0.11 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.07 * i as f64).collect();
        check_identities(&model, &q, &v, &a);
        let armature: Vec<f64> = (0..n).map(|k| if k < 6 { 0.0 } else { 0.02 }).collect();
        model.set_armature(&armature).unwrap();
        check_identities(&model, &q, &v, &a);
    }
}

/// The LocalWorldAligned Jacobian's linear rows are the velocity of the frame origin along
/// q ⊕ t v (a finite difference on the manifold), for every foot of the quadruped.
#[test]
fn jacobian_is_the_derivative_along_the_manifold() {
    use faer::Mat;
    use rbd_jacobian::{ReferenceFrame, frame_id, frame_jacobian};
    let model = floating("solo12.urdf");
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    q[3..7].copy_from_slice(&[0.5, 0.5, -0.5, 0.5]);
    for (k, x) in q[7..].iter_mut().enumerate() {
        *x = 0.4 * ((k as f64) * 1.3).cos();
    }
    let v: Vec<f64> = (0..n).map(|i| 1.1 - 0.13 * i as f64).collect();
    for foot in ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"] {
        let frame = frame_id(&model, foot).unwrap();
        forward_kinematics(&model, &mut data, &q);
        let mut j = Mat::<f64>::zeros(6, n);
        frame_jacobian(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            j.as_mut(),
        )
        .unwrap();
        let jv: Vec<f64> = (0..3)
            .map(|r| (0..n).map(|c| j[(r, c)] * v[c]).sum())
            .collect();
        let h = 1e-6;
        let mut position = |s: f64| {
            forward_kinematics(&model, &mut data, &step(&model, &q, &v, s));
            frame_placement(&model, &data, frame).translation
        };
        let fd = (position(h) - position(-h)) / (2.0 * h);
        assert_close(foot, &jv, fd.as_slice(), 1e-7);
    }
}

#[test]
fn a_floating_root_joint_in_the_urdf_is_a_floating_base() {
    let text = std::fs::read_to_string(common::robot_path("solo12.urdf")).unwrap();
    let with_world = text.replacen(
        "<link name=\"base_link\">",
        "<link name=\"world\"/><joint name=\"base_free\" type=\"floating\"><parent link=\"world\"/>\
         <child link=\"base_link\"/></joint><link name=\"base_link\">",
        1,
    );
    let from_urdf = Model::from_urdf_str(&with_world).unwrap();
    let from_option = floating("solo12.urdf");
    assert!(from_urdf.has_floating_base());
    assert_eq!(from_urdf.joint_kind(1), JointKind::FreeFlyer);
    assert_eq!(from_urdf.joints()[0].name, "base_free");
    assert_eq!((from_urdf.nq(), from_urdf.nv()), (19, 18));
    let mut q = from_option.neutral();
    q[..7].copy_from_slice(&[0.1, 0.2, 0.3, 0.0, 0.6, 0.0, 0.8]);
    let v: Vec<f64> = (0..18).map(|i| 0.1 * i as f64 - 0.5).collect();
    let a: Vec<f64> = (0..18).map(|i| 0.3 - 0.05 * i as f64).collect();
    let tau_option = rnea(&from_option, &mut Data::new(&from_option), &q, &v, &a).to_vec();
    let tau_urdf = rnea(&from_urdf, &mut Data::new(&from_urdf), &q, &v, &a).to_vec();
    assert_close("same dynamics", &tau_urdf, &tau_option, 1e-12);

    // a floating joint plus the option is a free flyer below the root free flyer (as in
    // Pinocchio); a second moving joint on the world makes it one joint block among others
    let options = LoadOptions::default().with_floating_base(true);
    let both = Model::from_urdf_str_with(&with_world, options).unwrap();
    assert!(both.has_floating_base());
    assert_eq!(both.joints()[0].name, "root_joint");
    assert_eq!(both.joints()[1].name, "base_free");
    assert_eq!((both.nq(), both.nv()), (26, 24));
    let two = with_world.replacen(
        "<link name=\"world\"/>",
        "<link name=\"world\"/><link name=\"pole\"><inertial><mass value=\"1\"/>\
         <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\
         <joint name=\"pole_joint\" type=\"continuous\"><parent link=\"world\"/><child link=\"pole\"/></joint>",
        1,
    );
    let two = Model::from_urdf_str(&two).unwrap();
    assert!(!two.has_floating_base() && two.has_free_flyer());
    assert_eq!((two.nq(), two.nv()), (20, 19));
}

#[test]
fn configurations_are_checked_with_their_own_length_and_quaternion() {
    let model = floating("solo12.urdf");
    let mut q = model.neutral();
    assert_eq!(q[..7], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    model.check_configuration("q", &q).unwrap();
    let err = model
        .check_configuration("q", &q[..18])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("expected 19") && err.contains("quaternion"),
        "{err}"
    );
    q[3..7].fill(0.0);
    let err = model.check_configuration("q", &q).unwrap_err().to_string();
    assert!(err.contains("root_joint") && err.contains("zero"), "{err}");
    let mut v = vec![0.0; 18];
    v[4] = f64::NAN;
    let err = model.check_vector("v", &v).unwrap_err().to_string();
    assert!(err.contains("root_joint[4]"), "{err}");
}
