//! Joint blocks (joints of several coordinates): planar joints and floating joints anywhere in
//! the tree, mixed with one-coordinate joints, with and without armature.
//!
//! Against Pinocchio 4.1 (tests/fixtures/gen_joint_fixtures.py: a planar mobile base carrying
//! an arm, an arm holding a free body with a planar puck on a branch): τ, M, N, g, ABA, the
//! energies, `integrate`/`difference`, three frames' placements, J in three reference frames,
//! J̇ and J̇q̇. On random trees mixing every kind: the physics identities (RNEA = M a + N,
//! ABA ∘ RNEA = id, M SPD, the O(n) solvers, C, Ṁ − 2C, the energies), `integrate` and
//! `difference` inverse to each other, and the Jacobian and J̇ against finite differences on
//! the configuration manifold.

mod common;

use common::assert_close;
use common::physics::{check_identities, step};
use common::random_robot::mixed_model_and_state;
use faer::Mat;
use proptest::prelude::*;
use rbd_core::{
    Data, JointKind, Model, aba, crba, difference, forward_kinematics, forward_kinematics_velocity,
    frame_placement, gravity_torque, integrate, kinetic_energy, nonlinear_effects,
    potential_energy, rnea,
};
use rbd_jacobian::{
    ReferenceFrame, frame_bias_acceleration, frame_id, frame_jacobian,
    frame_jacobian_time_derivative,
};
use serde_json::Value;

/// Relative agreement with Pinocchio (see [`assert_close`]): the fixtures' own identities hold
/// to ~1e-13, and so does every quantity here.
const REL: f64 = 1e-12;

const FIXTURES: [&str; 3] = [
    "planar_base_arm",
    "arm_floating_body",
    "arm_floating_body_armature",
];

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Row-major entries of a nested list of rows.
fn rows(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("rows")
        .iter()
        .flat_map(vector)
        .collect()
}

fn mat_rows(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

fn load(name: &str) -> (Value, Model) {
    let text = std::fs::read_to_string(common::fixture_path(&format!("{name}.json"))).unwrap();
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let urdf = common::fixture_path(&format!("urdf/{}", fixture["urdf"].as_str().unwrap()));
    let mut model = Model::from_urdf_file(urdf).expect("fixture URDF loads");
    let g = vector(&fixture["gravity"]);
    model.set_gravity(nalgebra::Vector3::new(g[0], g[1], g[2]));
    model.set_armature(&vector(&fixture["armature"])).unwrap();
    (fixture, model)
}

#[test]
fn layout_matches_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let names: Vec<&str> = model.joint_names().collect();
        let want: Vec<&str> = fixture["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        assert_eq!(names, want, "{name}: joint order");
        assert_eq!(model.nq() as u64, fixture["nq"].as_u64().unwrap(), "{name}");
        assert_eq!(model.nv() as u64, fixture["nv"].as_u64().unwrap(), "{name}");
        assert!(
            model.has_multi_dof_joints() && !model.has_floating_base(),
            "{name}"
        );
        for (j, joint) in model.joints().iter().enumerate() {
            let pin = fixture["joint_types"][j].as_str().unwrap();
            let ours = match joint.kind {
                JointKind::Planar => "JointModelPlanar",
                JointKind::FreeFlyer => "JointModelFreeFlyer",
                _ => "one coordinate",
            };
            if ours != "one coordinate" {
                assert_eq!(ours, pin, "{name}: joint {}", joint.name);
            }
            assert_eq!(
                model.idx_q(j + 1) as u64,
                fixture["idx_q"][j].as_u64().unwrap()
            );
            assert_eq!(
                model.idx_v(j + 1) as u64,
                fixture["idx_v"][j].as_u64().unwrap()
            );
        }
        let mass = fixture["total_mass"].as_f64().unwrap();
        assert!((model.total_mass() - mass).abs() < 1e-12 * mass, "{name}");
    }
}

#[test]
fn dynamics_match_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let mut data = Data::new(&model);
        for (k, s) in fixture["samples"].as_array().unwrap().iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let (q, v, a) = (vector(&s["q"]), vector(&s["v"]), vector(&s["a"]));
            model.check_configuration("q", &q).unwrap();
            let tau = rnea(&model, &mut data, &q, &v, &a).to_vec();
            assert_close(&at("rnea"), &tau, &vector(&s["tau"]), REL);
            let nle = nonlinear_effects(&model, &mut data, &q, &v).to_vec();
            assert_close(&at("nle"), &nle, &vector(&s["nle"]), REL);
            let g = gravity_torque(&model, &mut data, &q).to_vec();
            assert_close(&at("g"), &g, &vector(&s["g"]), REL);
            let m = crba(&model, &mut data, &q).clone();
            assert_close(&at("crba"), &mat_rows(&m), &rows(&s["M"]), REL);
            let ddq = aba(&model, &mut data, &q, &v, &vector(&s["tau_test"]))
                .unwrap()
                .to_vec();
            assert_close(&at("aba"), &ddq, &vector(&s["ddq_aba"]), REL);
            let ke = kinetic_energy(&model, &mut data, &q, &v);
            let pe = potential_energy(&model, &mut data, &q);
            assert_close(
                &at("kinetic energy"),
                &[ke],
                &[s["kinetic_energy"].as_f64().unwrap()],
                REL,
            );
            assert_close(
                &at("potential energy"),
                &[pe],
                &[s["potential_energy"].as_f64().unwrap()],
                REL,
            );
        }
    }
}

#[test]
fn integrate_and_difference_match_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        for (k, s) in fixture["samples"].as_array().unwrap().iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let (q, v, q1) = (vector(&s["q"]), vector(&s["v"]), vector(&s["q1"]));
            let mut out = vec![0.0; model.nq()];
            integrate(&model, &q, &v, 1.0, &mut out);
            assert_close(&at("integrate"), &out, &vector(&s["q_int"]), REL);
            let mut diff = vec![0.0; model.nv()];
            difference(&model, &q, &q1, &mut diff);
            assert_close(&at("difference"), &diff, &vector(&s["diff"]), REL);
        }
    }
}

#[test]
fn frames_and_jacobians_match_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut j = Mat::<f64>::zeros(6, n);
        for (k, s) in fixture["samples"].as_array().unwrap().iter().enumerate() {
            let (q, v) = (vector(&s["q"]), vector(&s["v"]));
            for frame_name in fixture["frames"].as_array().unwrap() {
                let frame_name = frame_name.as_str().unwrap();
                let at = |what: &str| format!("{name} sample {k} frame {frame_name}: {what}");
                let want = &s["frames"][frame_name];
                let frame = frame_id(&model, frame_name).unwrap();
                forward_kinematics_velocity(&model, &mut data, &q, &v);
                let pose = frame_placement(&model, &data, frame);
                let rotation: Vec<f64> = (0..3)
                    .flat_map(|r| (0..3).map(move |c| pose.rotation[(r, c)]))
                    .collect();
                assert_close(&at("rotation"), &rotation, &rows(&want["rotation"]), REL);
                assert_close(
                    &at("translation"),
                    pose.translation.as_slice(),
                    &vector(&want["translation"]),
                    REL,
                );
                for (reference, key) in [
                    (ReferenceFrame::LocalWorldAligned, "J_lwa"),
                    (ReferenceFrame::World, "J_world"),
                    (ReferenceFrame::Local, "J_local"),
                ] {
                    frame_jacobian(&model, &data, frame, reference, j.as_mut()).unwrap();
                    assert_close(&at(key), &mat_rows(&j), &rows(&want[key]), REL);
                }
                frame_jacobian_time_derivative(
                    &model,
                    &data,
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                    j.as_mut(),
                )
                .unwrap();
                assert_close(&at("dJ_lwa"), &mat_rows(&j), &rows(&want["dJ_lwa"]), REL);
                let bias = frame_bias_acceleration(&model, &data, frame).unwrap();
                assert_close(
                    &at("dJv_lwa"),
                    bias.to_vector6().as_slice(),
                    &vector(&want["dJv_lwa"]),
                    REL,
                );
            }
        }
    }
}

/// A planar joint's `(cos θ, sin θ)` and a free flyer's quaternion are checked by name; one
/// off the unit circle (sphere) reads as its direction.
#[test]
fn configurations_are_checked_by_joint() {
    let (_, model) = load("arm_floating_body");
    let q = model.neutral();
    model.check_configuration("q", &q).unwrap();
    let planar = model.idx_q(model.joint_index("puck_planar").unwrap() + 1);
    let mut zero = q.clone();
    zero[planar + 2] = 0.0;
    let err = model
        .check_configuration("q", &zero)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("puck_planar") && err.contains("(cos θ, sin θ)"),
        "{err}"
    );
    let free = model.idx_q(model.joint_index("object_free").unwrap() + 1);
    let mut zero = q.clone();
    zero[free + 6] = 0.0;
    let err = model
        .check_configuration("q", &zero)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("object_free") && err.contains("quaternion"),
        "{err}"
    );
    // scaled rotation coordinates give the same dynamics
    let mut scaled = q.clone();
    scaled[planar + 2] = 2.5;
    scaled[free + 6] = 0.3;
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.3 - 0.1 * k as f64).collect();
    let mut data = Data::new(&model);
    let want = rnea(&model, &mut data, &q, &v, &v).to_vec();
    assert_close(
        "scaled rotation coordinates",
        rnea(&model, &mut data, &scaled, &v, &v),
        &want,
        1e-14,
    );
}

/// Mimic joints on a model with joint blocks: the planar base stays independent (its 4 position
/// and 3 velocity coordinates pass through the reduction), `arm_pitch` mimics `arm_yaw`; the
/// reduced τ is `Gᵀ τ_full` and equals the reduced `M a + N`, forward dynamics inverts it. A
/// mimic of the planar joint itself is refused.
#[test]
fn mimic_reduction_keeps_joint_blocks_independent() {
    let path = common::fixture_path("urdf/planar_base_arm.urdf");
    let text = std::fs::read_to_string(path).unwrap();
    let coupled = text.replacen(
        "<limit lower=\"-1.9\"",
        "<mimic joint=\"arm_yaw\" multiplier=\"-0.6\" offset=\"0.2\"/><limit lower=\"-1.9\"",
        1,
    );
    assert_ne!(coupled, text);
    let model = Model::from_urdf_str(&coupled).unwrap();
    let mut mimic = rbd_core::MimicReduction::new(&model).unwrap();
    assert_eq!((mimic.nq(), mimic.nv()), (model.nq() - 1, model.nv() - 1));
    let mut data = Data::new(&model);
    let theta: f64 = 0.9;
    let q = [0.3, -0.4, theta.cos(), theta.sin(), 0.5, -0.7, 0.05];
    let v = [0.4, -0.3, 0.8, -1.1, 0.6, 0.2];
    let a = [-0.5, 0.7, 0.3, 0.9, -0.4, 1.2];
    let tau = mimic.rnea(&model, &mut data, &q, &v, &a).to_vec();
    let nle = mimic.nonlinear_effects(&model, &mut data, &q, &v).to_vec();
    let m = mimic.crba(&model, &mut data, &q).clone();
    let ma_n: Vec<f64> = (0..6)
        .map(|i| (0..6).map(|j| m[(i, j)] * a[j]).sum::<f64>() + nle[i])
        .collect();
    assert_close("reduced rnea = M a + N", &tau, &ma_n, 1e-12);
    let ddq = mimic
        .forward_dynamics(&model, &mut data, &q, &v, &tau)
        .unwrap();
    assert_close("reduced forward dynamics", ddq, &a, 1e-10);
    let (q_full, _) = mimic.full_state();
    assert_eq!(q_full[..4], q[..4]);
    assert!((q_full[5] - (-0.6 * q[4] + 0.2)).abs() < 1e-15);
    let on_planar = text.replacen(
        "<limit lower=\"-2.8\"",
        "<mimic joint=\"base_planar\"/><limit lower=\"-2.8\"",
        1,
    );
    let model = Model::from_urdf_str(&on_planar).unwrap();
    assert!(rbd_core::MimicReduction::new(&model).is_err());
}

/// The position of frame `frame` and its LocalWorldAligned Jacobian's J v and J̇ v against
/// central differences along q ⊕ t v, on a random mixed tree.
fn check_jacobians_by_finite_differences(model: &Model, q: &[f64], v: &[f64]) {
    let n = model.nv();
    let mut data = Data::new(model);
    let mut j = Mat::<f64>::zeros(6, n);
    let h = 1e-6;
    let times = |j: &Mat<f64>, x: &[f64]| -> Vec<f64> {
        (0..6)
            .map(|r| (0..n).map(|c| j[(r, c)] * x[c]).sum())
            .collect()
    };
    for frame in 0..model.frames().len() {
        let mut jacobian_at = |s: f64, j: &mut Mat<f64>| {
            forward_kinematics(model, &mut data, &step(model, q, v, s));
            frame_jacobian(
                model,
                &data,
                frame,
                ReferenceFrame::LocalWorldAligned,
                j.as_mut(),
            )
            .unwrap();
            frame_placement(model, &data, frame)
        };
        let (plus, minus) = (jacobian_at(h, &mut j), jacobian_at(-h, &mut j));
        let j_minus = j.clone();
        jacobian_at(h, &mut j);
        let j_plus = j.clone();
        jacobian_at(0.0, &mut j);
        let jv = times(&j, v);
        let dp = (plus.translation - minus.translation) / (2.0 * h);
        assert_close(
            "J v (linear) vs finite differences",
            &jv[..3],
            dp.as_slice(),
            1e-7,
        );
        // ω: the rotation's rate, R(+h) R(−h)ᵀ ≈ I + 2h [ω]×
        let dr = plus.rotation * minus.rotation.transpose();
        let omega = [
            dr[(2, 1)] - dr[(1, 2)],
            dr[(0, 2)] - dr[(2, 0)],
            dr[(1, 0)] - dr[(0, 1)],
        ]
        .map(|x| x / (4.0 * h));
        assert_close(
            "J v (angular) vs finite differences",
            &jv[3..],
            &omega,
            1e-7,
        );
        forward_kinematics_velocity(model, &mut data, q, v);
        frame_jacobian_time_derivative(
            model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            j.as_mut(),
        )
        .unwrap();
        let fd: Vec<f64> = (0..6)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| (j_plus[(r, c)] - j_minus[(r, c)]) / (2.0 * h))
            .collect();
        assert_close("J̇ vs finite differences", &mat_rows(&j), &fd, 1e-6);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn identities_hold_on_random_mixed_trees((model, q, v, a) in mixed_model_and_state(1..9, true)) {
        prop_assert!(model.has_multi_dof_joints());
        check_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_mixed_chains((model, q, v, a) in mixed_model_and_state(1..6, false)) {
        check_identities(&model, &q, &v, &a);
    }

    #[test]
    fn integrate_and_difference_are_inverse((model, q, v, _a) in mixed_model_and_state(1..6, true), dt in -3.0..3.0f64) {
        // q ⊕ v dt ⊖ q = v dt (the rotation angles kept below π: dt v of at most 3 × 2)
        let scale = if dt.abs() * 2.0 > 3.0 { 3.0 / (dt.abs() * 2.0) } else { 1.0 };
        let v: Vec<f64> = v.iter().map(|x| x * scale / 3.0_f64.sqrt()).collect();
        let q1 = step(&model, &q, &v, dt);
        model.check_configuration("q1", &q1).unwrap();
        let mut back = vec![0.0; model.nv()];
        difference(&model, &q, &q1, &mut back);
        let want: Vec<f64> = v.iter().map(|x| x * dt).collect();
        assert_close("difference(q, q ⊕ v dt)", &back, &want, 1e-10);
        let mut again = vec![0.0; model.nq()];
        integrate(&model, &q, &back, 1.0, &mut again);
        assert_close("q ⊕ (q1 ⊖ q)", &again, &q1, 1e-10);
    }

    #[test]
    fn jacobians_are_derivatives_on_the_manifold((model, q, v, _a) in mixed_model_and_state(1..7, true)) {
        check_jacobians_by_finite_differences(&model, &q, &v);
    }
}
