//! External forces in RNEA and ABA ([`rbd_core::external_force`]): against Pinocchio 4.1
//! (`tests/fixtures/*_fext.json`, made by `gen_fext_fixtures.py`: `rnea(q, v, a, fext)`,
//! `aba(q, v, τ, fext)` and a world force at a point of a frame, on the fixed-base Panda arm
//! and the floating Solo-12 with armature), and against identities on random chains and trees,
//! fixed and floating: RNEA with forces = RNEA − Σ J_jᵀ f_j (J_j the Jacobian of joint j's
//! frame, local axes), ABA ∘ RNEA = id with the same forces, N with forces = RNEA with forces at
//! q̈ = 0, and the world-point helper against `J_worldᵀ [F; τ + p × F]` by hand.

mod common;

use common::assert_close;
use common::random_robot::{floating_model_and_state, mixed_model_and_state, model_and_state};
use faer::Mat;
use nalgebra::Vector3;
use proptest::prelude::*;
use rbd_core::{
    ApplicationPoint, Data, Force, JointOrder, LoadOptions, Model, aba_with_forces,
    add_world_wrench, forward_kinematics, frame_placement, nonlinear_effects_with_forces, rnea,
    rnea_with_forces, world_wrench_on_joint,
};
use rbd_jacobian::{ReferenceFrame, frame_jacobian};
use rbd_test_support::Rng;
use serde::Deserialize;

/// Pinocchio's own checks on these files reach ~1e-13; the agreement asked of rbd, relative
/// to the size of each quantity.
const REL: f64 = 1e-12;

#[derive(Deserialize)]
struct Fixture {
    urdf: String,
    floating_base: bool,
    armature: Vec<f64>,
    joint_names: Vec<String>,
    gravity: [f64; 3],
    samples: Vec<FixtureSample>,
}

#[derive(Deserialize)]
struct FixtureSample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau_test: Vec<f64>,
    fext: Vec<[f64; 6]>,
    tau_fext: Vec<f64>,
    nle_fext: Vec<f64>,
    ddq_fext: Vec<f64>,
    world_force: WorldForce,
    tau_world_force: Vec<f64>,
}

#[derive(Deserialize)]
struct WorldForce {
    frame: String,
    force: [f64; 3],
    torque: [f64; 3],
    point: [f64; 3],
}

fn force(row: &[f64; 6]) -> Force {
    Force::new(
        Vector3::new(row[0], row[1], row[2]),
        Vector3::new(row[3], row[4], row[5]),
    )
}

#[test]
fn external_forces_match_pinocchio() {
    for name in ["panda_arm_fext.json", "solo12_floating_armature_fext.json"] {
        let path = common::fixture_path(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let fixture: Fixture = serde_json::from_str(&text).unwrap();
        let options = LoadOptions::default()
            .with_joint_order(JointOrder::Pinocchio)
            .with_floating_base(fixture.floating_base);
        let urdf = common::fixture_path(&format!("urdf/{}", fixture.urdf));
        let mut model = Model::from_urdf_file_with(urdf, options).unwrap();
        model.set_gravity(fixture.gravity.into());
        model.set_armature(&fixture.armature).unwrap();
        let names: Vec<&str> = model.joint_names().collect();
        assert_eq!(names, fixture.joint_names, "{name}: joint order");
        let mut data = Data::new(&model);
        for (k, s) in fixture.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let fext: Vec<Force> = s.fext.iter().map(force).collect();
            let tau = rnea_with_forces(&model, &mut data, &s.q, &s.v, &s.a, &fext).to_vec();
            assert_close(&at("rnea with fext"), &tau, &s.tau_fext, REL);
            let nle = nonlinear_effects_with_forces(&model, &mut data, &s.q, &s.v, &fext).to_vec();
            assert_close(&at("nle with fext"), &nle, &s.nle_fext, REL);
            let ddq = aba_with_forces(&model, &mut data, &s.q, &s.v, &s.tau_test, &fext)
                .unwrap()
                .to_vec();
            assert_close(&at("aba with fext"), &ddq, &s.ddq_fext, REL);

            // the world force at a point given in the frame's coordinates
            let w = &s.world_force;
            let frame = model.frame_index(&w.frame).unwrap();
            forward_kinematics(&model, &mut data, &s.q);
            let mut fw = vec![Force::ZERO; model.joints().len()];
            let point = ApplicationPoint::InFrame(w.point.into());
            let (force, torque) = (w.force.into(), w.torque.into());
            add_world_wrench(&model, &data, &mut fw, frame, &force, &torque, point);
            let tau = rnea_with_forces(&model, &mut data, &s.q, &s.v, &s.a, &fw).to_vec();
            assert_close(&at("world force"), &tau, &s.tau_world_force, REL);
        }
    }
}

/// One random force per joint, entries in [−20, 20] (N, N·m).
fn random_forces(model: &Model, seed: u64) -> Vec<Force> {
    let mut rng = Rng::new(seed);
    (0..model.joints().len())
        .map(|_| Force::new(rng.vec3(-20.0, 20.0).into(), rng.vec3(-20.0, 20.0).into()))
        .collect()
}

/// `Jᵀ f` for the 6 × nv Jacobian `j` and the force `f` (`[linear; angular]`).
fn jacobian_transpose_times(j: &Mat<f64>, f: &Force) -> Vec<f64> {
    let f = f.to_vector6();
    (0..j.ncols())
        .map(|c| (0..6).map(|r| j[(r, c)] * f[r]).sum())
        .collect()
}

/// RNEA with forces against RNEA − Σ J_jᵀ f_j, ABA ∘ RNEA = id with the same forces, and N
/// with forces = RNEA with forces at q̈ = 0.
fn check_force_identities(model: &Model, q: &[f64], v: &[f64], a: &[f64], seed: u64) {
    let n = model.nv();
    let fext = random_forces(model, seed);
    let mut data = Data::new(model);
    let mut expected = rnea(model, &mut data, q, v, a).to_vec();
    forward_kinematics(model, &mut data, q);
    let mut j = Mat::zeros(6, n);
    for (joint, f) in model.joints().iter().zip(&fext) {
        // joint j's frame is its child link's frame (the URDF joint frame)
        let frame = model.frame_index(&joint.child_link).unwrap();
        frame_jacobian(model, &data, frame, ReferenceFrame::Local, j.as_mut()).unwrap();
        for (e, jt_f) in expected.iter_mut().zip(jacobian_transpose_times(&j, f)) {
            *e -= jt_f;
        }
    }
    let tau = rnea_with_forces(model, &mut data, q, v, a, &fext).to_vec();
    assert_close("rnea with fext = rnea − Σ Jᵀ f", &tau, &expected, 1e-10);
    let ddq = aba_with_forces(model, &mut data, q, v, &tau, &fext)
        .unwrap()
        .to_vec();
    assert_close("aba ∘ rnea with fext", &ddq, a, 1e-8);
    let nle = nonlinear_effects_with_forces(model, &mut data, q, v, &fext).to_vec();
    let at_rest = rnea_with_forces(model, &mut data, q, v, &vec![0.0; n], &fext).to_vec();
    assert_close("nle with fext", &nle, &at_rest, 1e-12);
}

/// The world-point helper: a force and a moment in world axes at a point of a frame give the
/// generalised force `J_worldᵀ [F; τ + p × F]` (p the point in world coordinates, J_world at
/// the world origin), whether the point is given in the frame's or in world coordinates; two
/// of them accumulate.
fn check_world_point_helper(model: &Model, q: &[f64], v: &[f64], a: &[f64], seed: u64) {
    let n = model.nv();
    let mut rng = Rng::new(seed);
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let mut fext = vec![Force::ZERO; model.joints().len()];
    let mut expected = rnea(model, &mut data, q, v, a).to_vec();
    forward_kinematics(model, &mut data, q);
    let mut j = Mat::zeros(6, n);
    for k in 0..2 {
        let frame = rng.below(model.frames().len());
        let force: Vector3<f64> = rng.vec3(-10.0, 10.0).into();
        let torque: Vector3<f64> = rng.vec3(-3.0, 3.0).into();
        let local: Vector3<f64> = rng.vec3(-0.5, 0.5).into();
        let p = frame_placement(model, &data, frame).act_point(&local);
        let point = if k == 0 {
            ApplicationPoint::InFrame(local)
        } else {
            ApplicationPoint::InWorld(p)
        };
        frame_jacobian(model, &data, frame, ReferenceFrame::World, j.as_mut()).unwrap();
        let wrench = Force::new(force, torque + p.cross(&force));
        for (e, jt_f) in expected
            .iter_mut()
            .zip(jacobian_transpose_times(&j, &wrench))
        {
            *e -= jt_f;
        }
        let single = world_wrench_on_joint(model, &data, frame, &force, &torque, point);
        assert_eq!(single.is_none(), model.frames()[frame].body == 0);
        add_world_wrench(model, &data, &mut fext, frame, &force, &torque, point);
    }
    let tau = rnea_with_forces(model, &mut data, q, v, a, &fext).to_vec();
    assert_close("world wrench = rnea − J_worldᵀ W", &tau, &expected, 1e-10);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn force_identities_hold_on_random_trees((model, q, v, a) in model_and_state(1..10, true), seed in any::<u64>()) {
        check_force_identities(&model, &q, &v, &a, seed);
        check_world_point_helper(&model, &q, &v, &a, seed);
    }

    #[test]
    fn force_identities_hold_on_random_chains((model, q, v, a) in model_and_state(1..7, false), seed in any::<u64>()) {
        check_force_identities(&model, &q, &v, &a, seed);
        check_world_point_helper(&model, &q, &v, &a, seed);
    }

    #[test]
    fn force_identities_hold_on_random_trees_of_every_joint_kind((model, q, v, a) in mixed_model_and_state(1..8, true), seed in any::<u64>()) {
        check_force_identities(&model, &q, &v, &a, seed);
        check_world_point_helper(&model, &q, &v, &a, seed);
    }

    #[test]
    fn force_identities_hold_on_random_floating_trees((model, q, v, a) in floating_model_and_state(1..8, true), seed in any::<u64>()) {
        check_force_identities(&model, &q, &v, &a, seed);
        check_world_point_helper(&model, &q, &v, &a, seed);
    }
}

#[test]
fn zero_forces_change_nothing() {
    let model = common::random_robot::seeded_robot(7, 6, true);
    let model = Model::from_urdf_str(&common::random_robot::urdf(&model)).unwrap();
    let mut data = Data::new(&model);
    let n = model.nv();
    let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.0).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
    let zero = vec![Force::ZERO; model.joints().len()];
    let without = rnea(&model, &mut data, &q, &v, &q).to_vec();
    let with = rnea_with_forces(&model, &mut data, &q, &v, &q, &zero).to_vec();
    assert_eq!(with, without);
}

#[test]
#[should_panic(expected = "rnea_with_forces: `fext` has 2 forces, expected 7")]
fn a_force_list_of_the_wrong_length_is_refused_by_name() {
    let model = common::random_robot::urdf(&common::random_robot::seeded_robot(3, 7, false));
    let model = Model::from_urdf_str(&model).unwrap();
    let mut data = Data::new(&model);
    let x = vec![0.0; model.nv()];
    rnea_with_forces(&model, &mut data, &x, &x, &x, &[Force::ZERO; 2]);
}
