//! Physics identities on random chains and trees (not only the shipped URDFs):
//! M symmetric positive definite, RNEA = M a + N, ABA ∘ RNEA = id, ABA = CRBA + Cholesky,
//! Ṁ − 2C skew-symmetric, C q̇ + g = N, kinetic energy = ½ q̇ᵀ M q̇, g = ∂V/∂q, and FK
//! accelerations = d/dt of FK velocities; and the AVX2 copies of the recursions equal the
//! baseline bit for bit.

mod common;

use common::assert_close;
use common::random_robot::model_and_state;
use proptest::prelude::*;
use rbd_core::{
    Data, Force, InstructionSet, LoadOptions, Model, aba, crba, forward_kinematics,
    forward_kinematics_acceleration, forward_kinematics_velocity, gravity_torque,
    nonlinear_effects, rnea, rnea_with_forces, set_instruction_set,
};

fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> faer::Mat<f64> {
    crba(model, data, q).clone()
}

/// The identities of [`common::physics::check_identities`], and FK accelerations as the time
/// derivative of the body velocities.
fn check_identities(model: &Model, q: &[f64], v: &[f64], a: &[f64]) {
    common::physics::check_identities(model, q, v, a);
    let n = model.nv();
    let mut data = Data::new(model);
    let h = 1e-6;

    // FK accelerations are the time derivative of the body velocities (body frames) along
    // q(t) = q + t v + ½ t² a, by a central difference
    forward_kinematics_acceleration(model, &mut data, q, v, a);
    let accelerations = data.accelerations.clone();
    let mut velocities_at = |t: f64| {
        let qt: Vec<f64> = (0..n)
            .map(|i| q[i] + t * v[i] + 0.5 * t * t * a[i])
            .collect();
        let vt: Vec<f64> = (0..n).map(|i| v[i] + t * a[i]).collect();
        forward_kinematics_velocity(model, &mut data, &qt, &vt);
        data.velocities.clone()
    };
    let (plus, minus) = (velocities_at(h), velocities_at(-h));
    for i in model.bodies() {
        let fd = (plus[i] - minus[i]).scale(0.5 / h);
        assert_close(
            "FK acceleration",
            &accelerations[i].to_array(),
            &fd.to_array(),
            1e-6,
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn identities_hold_on_random_chains((model, q, v, a) in model_and_state(1..9, false)) {
        check_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_trees((model, q, v, a) in model_and_state(2..12, true)) {
        check_identities(&model, &q, &v, &a);
    }
}

#[test]
fn identities_hold_on_shipped_robots() {
    for file in [
        "planar3.urdf",
        "panda_arm.urdf",
        "panda.urdf",
        "iiwa.urdf",
        "ur5.urdf",
    ] {
        let model = Model::from_urdf_file(common::robot_path(file)).expect("robot loads");
        let n = model.nv();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.9 - 0.31 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.23 * i as f64).collect();
        check_identities(&model, &q, &v, &a);
    }
}

#[test]
fn fixed_joints_lump_inertia_exactly() {
    // A rod split into two halves welded by a fixed joint has the dynamics of the whole rod.
    let whole = r#"<robot name="w"><link name="base"/>
      <joint name="j" type="continuous"><parent link="base"/><child link="rod"/><axis xyz="0 0 1"/></joint>
      <link name="rod"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.17666666666666667" iyz="0" izz="0.17666666666666667"/></inertial></link>
    </robot>"#;
    // Each half: 1 kg, 0.5 m long, I_com = m l²/12 + 0.005 about every axis; the whole rod then
    // has 2 m l²/12 + 2 m (l/4)² + 0.01 = 2/12 + 0.01 about y and z.
    let halves = r#"<robot name="h"><link name="base"/>
      <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
      <link name="a"><inertial><origin xyz="0.25 0 0"/><mass value="1"/>
        <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.025833333333333333" iyz="0" izz="0.025833333333333333"/></inertial></link>
      <joint name="weld" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/></joint>
      <link name="b"><inertial><origin xyz="0 -0.25 0" rpy="0 0 -1.5707963267948966"/><mass value="1"/>
        <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.025833333333333333" iyz="0" izz="0.025833333333333333"/></inertial></link>
    </robot>"#;
    let whole = Model::from_urdf_str(whole).unwrap();
    let halves = Model::from_urdf_str(halves).unwrap();
    assert_eq!(halves.nv(), 1);
    let (iw, ih) = (whole.inertia(1), halves.inertia(1));
    assert!((iw.mass - ih.mass).abs() < 1e-14);
    assert!((iw.first_moment - ih.first_moment).norm() < 1e-14);
    assert!(
        (iw.rotational - ih.rotational).norm() < 1e-12,
        "{iw:?} vs {ih:?}"
    );
    // the welded link survives as a frame 0.5 m along the rod, rotated by 90° about z
    let b = halves.frame("b").unwrap();
    assert_eq!(b.body, 1);
    assert!((b.placement.translation - nalgebra::Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
}

/// A rotor inertia per DOF, different on each (kg·m² or kg).
fn armature_for(model: &Model) -> Vec<f64> {
    (0..model.nv()).map(|k| 0.05 + 0.13 * k as f64).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// With rotor inertias every identity still holds, and M gains exactly diag(armature).
    #[test]
    fn identities_hold_with_armature((model, q, v, a) in model_and_state(1..10, true)) {
        let mut with = model.clone();
        let armature = armature_for(&model);
        with.set_armature(&armature).unwrap();
        check_identities(&with, &q, &v, &a);
        let bare = mass_matrix(&model, &mut Data::new(&model), &q);
        let m = mass_matrix(&with, &mut Data::new(&with), &q);
        for i in 0..model.nv() {
            for j in 0..model.nv() {
                let added = if i == j { armature[i] } else { 0.0 };
                prop_assert!((m[(i, j)] - bare[(i, j)] - added).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn identities_hold_with_armature_on_shipped_robots() {
    for file in ["panda.urdf", "ur5.urdf", "iiwa.urdf"] {
        let mut model = Model::from_urdf_file(common::robot_path(file)).expect("robot loads");
        model.set_armature(&armature_for(&model)).unwrap();
        let n = model.nv();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.9 - 0.31 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.23 * i as f64).collect();
        check_identities(&model, &q, &v, &a);
    }
}

/// A joint that moves nothing has no inertia (M singular) until it drives a rotor.
#[test]
fn armature_gives_a_massless_joint_inertia() {
    let text = r#"<robot name="r"><link name="base"/>
      <joint name="j" type="continuous"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/></joint>
      <link name="l"/></robot>"#;
    let mut model = Model::from_urdf_str(text).unwrap();
    assert_eq!(model.joints_without_inertia(), [0]);
    assert!(aba(&model, &mut Data::new(&model), &[0.0], &[0.0], &[1.0]).is_err());
    model.set_joint_armature("j", 0.5).unwrap();
    assert!(model.joints_without_inertia().is_empty());
    model.check_forward_dynamics().unwrap();
    let ddq = aba(&model, &mut Data::new(&model), &[0.3], &[2.0], &[1.0]).unwrap()[0];
    assert_eq!(ddq, 2.0, "τ / armature");
    // RNEA sees the rotor set through set_joint_armature too (Model::has_armature is a stored
    // flag, which every write of the armature must keep): the massless link leaves τ = 0.5 q̈
    let tau = rnea(&model, &mut Data::new(&model), &[0.3], &[2.0], &[3.0])[0];
    assert_eq!(tau, 1.5, "armature · q̈");
}

#[test]
fn bad_armature_is_refused_naming_the_joint() {
    let mut model = Model::from_urdf_file(common::robot_path("ur5.urdf")).unwrap();
    let n = model.nv();
    let names: Vec<String> = model.joint_names().map(str::to_owned).collect();
    let err = model
        .set_armature(&vec![0.1; n - 1])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("armature") && err.contains(&(n - 1).to_string()),
        "{err}"
    );
    let mut negative = vec![0.1; n];
    negative[2] = -0.5;
    let err = model.set_armature(&negative).unwrap_err().to_string();
    assert!(err.contains(&names[2]) && err.contains("negative"), "{err}");
    let mut nan = vec![0.1; n];
    nan[4] = f64::NAN;
    let err = model.set_armature(&nan).unwrap_err().to_string();
    assert!(
        err.contains(&names[4]) && err.contains("not finite"),
        "{err}"
    );
    assert!(model.armature().iter().all(|a| *a == 0.0), "unchanged");
    let err = model
        .set_joint_armature("nope", 0.1)
        .unwrap_err()
        .to_string();
    assert!(err.contains("'nope'"), "{err}");
    let err = model
        .set_joint_armature(&names[1], -1.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains(&names[1]), "{err}");
}

/// Everything a call computes, as bits: placements, velocities, τ, N, g, τ with forces, M.
fn results_as_bits(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Vec<u64> {
    let mut data = Data::new(model);
    let mut bits = Vec::new();
    let mut push = |xs: &[f64]| bits.extend(xs.iter().map(|x| x.to_bits()));
    forward_kinematics(model, &mut data, q);
    for pose in &data.placements {
        push(pose.rotation.as_slice());
        push(pose.translation.as_slice());
    }
    forward_kinematics_velocity(model, &mut data, q, v);
    for (pose, velocity) in data.placements.iter().zip(&data.velocities) {
        push(pose.rotation.as_slice());
        push(&velocity.to_array());
    }
    push(rnea(model, &mut data, q, v, a));
    push(nonlinear_effects(model, &mut data, q, v));
    push(gravity_torque(model, &mut data, q));
    let forces: Vec<Force> = (0..model.joints().len())
        .map(|j| Force::new([1.0, -0.5, 0.25 * j as f64].into(), [0.1, 0.2, -0.3].into()))
        .collect();
    push(rnea_with_forces(model, &mut data, q, v, a, &forces));
    let m = crba(model, &mut data, q);
    for c in 0..m.ncols() {
        push(&(0..m.nrows()).map(|r| m[(r, c)]).collect::<Vec<_>>());
    }
    bits
}

/// The AVX2 copies of the recursions (`rbd_core::instruction_set`) give the baseline's results
/// bit for bit, on fixed and floating bases and on random trees. Where the CPU has no AVX2
/// both runs are the baseline (the test then says so and checks nothing new).
#[test]
fn the_avx2_copies_equal_the_baseline_bit_for_bit() {
    let available = set_instruction_set(InstructionSet::Avx2);
    eprintln!("instruction sets compared: baseline and {available:?}");
    let floating = LoadOptions::default().with_floating_base(true);
    let mut models: Vec<Model> = ["panda_arm.urdf", "iiwa.urdf", "ur5.urdf"]
        .iter()
        .map(|f| Model::from_urdf_file(common::robot_path(f)).expect("robot loads"))
        .collect();
    for file in ["solo12.urdf", "talos_reduced.urdf", "panda_arm.urdf"] {
        let path = common::robot_path(file);
        models.push(Model::from_urdf_file_with(path, floating).expect("robot loads"));
    }
    for seed in 0..6 {
        let links = common::random_robot::seeded_robot(seed, 9, seed % 2 == 0);
        let text = common::random_robot::urdf(&links);
        models.push(Model::from_urdf_str(&text).expect("random robot loads"));
    }
    for model in &models {
        let mut q = model.neutral();
        for (i, x) in q.iter_mut().enumerate() {
            *x += 0.3 + 0.17 * i as f64;
        }
        if model.nq() > model.nv() {
            let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            q[3..7].iter_mut().for_each(|x| *x /= norm);
        }
        let n = model.nv();
        let v: Vec<f64> = (0..n).map(|i| 0.9 - 0.31 * i as f64).collect();
        let a: Vec<f64> = (0..n).map(|i| -0.4 + 0.23 * i as f64).collect();
        set_instruction_set(InstructionSet::Baseline);
        let baseline = results_as_bits(model, &q, &v, &a);
        set_instruction_set(InstructionSet::Avx2);
        let fast = results_as_bits(model, &q, &v, &a);
        assert_eq!(baseline.len(), fast.len());
        let differing = baseline.iter().zip(&fast).filter(|(x, y)| x != y).count();
        assert_eq!(differing, 0, "{}: {differing} values differ", model.name());
    }
}
