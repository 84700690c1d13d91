//! The input contract of every public algorithm (a `Data` built for the model, one entry per
//! DOF in every joint-space input: violations panic with a message naming the algorithm and the
//! input, in release builds too) and forward dynamics on models whose mass matrix is singular
//! (an error naming the joint, never a NaN).

use std::panic::{AssertUnwindSafe, catch_unwind};

use rbd_core::{
    Data, DynamicsError, Model, Warning, aba, coriolis_matrix, crba, forward_dynamics_cholesky,
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
    frame_placement, gravity_torque, kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
use rbd_jacobian::{JacobianError, ReferenceFrame, frame_bias_acceleration, frame_jacobian};

const PLANAR3: &str = include_str!("../robots/planar3.urdf");
const MASSLESS_LEAF: &str = include_str!("urdf-malformed/massless-leaf.urdf");

/// The panic message of `f`, which must panic.
fn panic_message(f: impl FnOnce()) -> String {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = catch_unwind(AssertUnwindSafe(f));
    std::panic::set_hook(previous);
    let payload = result.expect_err("the call must panic");
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

#[test]
fn every_algorithm_refuses_a_vector_of_the_wrong_length() {
    let model = Model::from_urdf_str(PLANAR3).unwrap();
    let ok = [0.1, 0.2, 0.3];
    let long = [0.1, 0.2, 0.3, 0.4];
    let short = [0.1, 0.2];
    type Call<'a> = Box<dyn Fn(&mut Data) + 'a>;
    let m = &model;
    let cases: Vec<(&str, &str, Call)> = vec![
        (
            "rnea",
            "a",
            Box::new(|d| {
                let _ = rnea(m, d, &ok, &ok, &long);
            }),
        ),
        (
            "rnea",
            "v",
            Box::new(|d| {
                let _ = rnea(m, d, &ok, &long, &ok);
            }),
        ),
        (
            "nonlinear_effects",
            "q",
            Box::new(|d| {
                let _ = nonlinear_effects(m, d, &short, &ok);
            }),
        ),
        (
            "gravity_torque",
            "q",
            Box::new(|d| {
                let _ = gravity_torque(m, d, &long);
            }),
        ),
        (
            "crba",
            "q",
            Box::new(|d| {
                let _ = crba(m, d, &short);
            }),
        ),
        (
            "aba",
            "tau",
            Box::new(|d| {
                let _ = aba(m, d, &ok, &ok, &long);
            }),
        ),
        (
            "forward_dynamics_cholesky",
            "v",
            Box::new(|d| {
                let _ = forward_dynamics_cholesky(m, d, &ok, &short, &ok);
            }),
        ),
        (
            "coriolis_matrix",
            "v",
            Box::new(|d| {
                let _ = coriolis_matrix(m, d, &ok, &long);
            }),
        ),
        (
            "kinetic_energy",
            "q",
            Box::new(|d| {
                let _ = kinetic_energy(m, d, &long, &ok);
            }),
        ),
        (
            "potential_energy",
            "q",
            Box::new(|d| {
                let _ = potential_energy(m, d, &short);
            }),
        ),
        (
            "forward_kinematics",
            "q",
            Box::new(|d| forward_kinematics(m, d, &long)),
        ),
        (
            "forward_kinematics_velocity",
            "v",
            Box::new(|d| forward_kinematics_velocity(m, d, &ok, &short)),
        ),
        (
            "forward_kinematics_acceleration",
            "a",
            Box::new(|d| forward_kinematics_acceleration(m, d, &ok, &ok, &long)),
        ),
    ];
    for (algorithm, input, call) in cases {
        let mut data = Data::new(&model);
        let message = panic_message(|| call(&mut data));
        assert!(
            message.starts_with(&format!("{algorithm}: `{input}` has "))
                && message.contains("model 'planar3' has 3 DOF"),
            "{algorithm}: {message}"
        );
    }
}

#[test]
fn every_algorithm_refuses_a_data_built_for_another_model() {
    let model = Model::from_urdf_str(PLANAR3).unwrap();
    let other = Model::from_urdf_str(MASSLESS_LEAF).unwrap();
    let q = [0.0; 3];
    let message = panic_message(|| {
        let _ = rnea(&model, &mut Data::new(&other), &q, &q, &q);
    });
    assert!(
        message.starts_with("rnea: this Data was built for a model with 3 bodies and 2 DOF"),
        "{message}"
    );
    let message = panic_message(|| {
        let _ = crba(&model, &mut Data::new(&other), &q);
    });
    assert!(message.starts_with("crba: this Data"), "{message}");
    let message = panic_message(|| {
        let _ = frame_placement(&model, &Data::new(&other), 0);
    });
    assert!(
        message.starts_with("frame_placement: this Data"),
        "{message}"
    );
    let message = panic_message(|| {
        let _ = frame_placement(&model, &Data::new(&model), 99);
    });
    assert!(
        message.starts_with("frame_placement: frame index 99 out of range"),
        "{message}"
    );
    assert!(Data::new(&model).fits(&model));
    assert!(!Data::new(&other).fits(&model));

    // the Jacobian crate returns the mismatch as an error
    let data = Data::new(&other);
    let mut j = faer::Mat::zeros(6, 3);
    let e = frame_jacobian(&model, &data, 0, ReferenceFrame::World, j.as_mut()).unwrap_err();
    assert!(matches!(e, JacobianError::DataMismatch { ref model } if model == "planar3"));
    let e = frame_bias_acceleration(&model, &data, 0).unwrap_err();
    assert!(matches!(e, JacobianError::DataMismatch { .. }));
}

#[test]
fn a_massless_leaf_is_named_by_the_warning_and_refused_by_forward_dynamics() {
    let model = Model::from_urdf_str(MASSLESS_LEAF).unwrap();
    assert_eq!(model.joints_without_inertia(), vec![1]);
    let warning = model
        .warnings()
        .iter()
        .find(|w| matches!(w, Warning::MasslessBody { .. }))
        .expect("a warning");
    assert_eq!(
        warning.to_string(),
        "link 'link2' (moved by joint 'j2') and the links below it have no mass or inertia: the \
         mass matrix is singular, so forward dynamics (ABA) and simulation are undefined; give \
         it an <inertial>"
    );
    let expected = |e: &DynamicsError| matches!(e, DynamicsError::NoInertia { joint, link, .. } if joint == "j2" && link == "link2");
    let e = model.check_forward_dynamics().unwrap_err();
    assert!(expected(&e), "{e}");
    let mut data = Data::new(&model);
    let (q, v, tau) = ([0.3, -0.2], [0.1, 0.4], [1.0, 0.0]);
    let e = aba(&model, &mut data, &q, &v, &tau).unwrap_err();
    assert!(expected(&e), "{e}");
    assert!(
        e.to_string()
            .starts_with("joint 'j2': the bodies it moves (link 'link2'")
    );
    let e = forward_dynamics_cholesky(&model, &mut data, &q, &v, &tau).unwrap_err();
    assert!(expected(&e), "{e}");
    // inverse dynamics stays defined
    assert!(
        rnea(&model, &mut data, &q, &v, &[0.0, 0.0])
            .iter()
            .all(|x| x.is_finite())
    );

    // every shipped robot has inertia everywhere
    for file in ["planar3", "panda_arm", "panda", "iiwa", "ur5"] {
        let model = Model::from_urdf_file(format!("robots/{file}.urdf")).unwrap();
        assert!(model.check_forward_dynamics().is_ok(), "{file}");
    }
}

#[test]
fn a_point_mass_on_the_axis_is_caught_by_aba_at_run_time() {
    // link2 has mass but no rotational inertia, its centre of mass on j2's axis: M has a zero
    // row at every configuration although the model's structure does not say so
    let text = MASSLESS_LEAF.replace(
        r#"<link name="link2"/>"#,
        r#"<link name="link2"><inertial><origin xyz="0 0 0.3"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#,
    );
    let model = Model::from_urdf_str(&text).unwrap();
    assert!(model.joints_without_inertia().is_empty());
    let mut data = Data::new(&model);
    let e = aba(&model, &mut data, &[0.3, -0.2], &[0.1, 0.4], &[1.0, 0.5]).unwrap_err();
    assert!(
        matches!(&e, DynamicsError::NoInertia { joint, .. } if joint == "j2"),
        "{e}"
    );
}

#[test]
fn length_errors_say_nq_for_q_and_nv_for_the_rest() {
    let model = Model::from_urdf_str(PLANAR3).unwrap();
    let e = model.check_configuration("q", &[0.0; 2]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "q: expected 3 values (nq: one per position coordinate), found 2"
    );
    let e = model.check_vector("v", &[0.0; 4]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "v: expected 3 values (nv: one per degree of freedom), found 4"
    );
}

#[test]
fn no_moving_body_has_zero_mass_not_minus_zero() {
    let model = Model::from_urdf_str("<robot name='bare'><link name='base'/></robot>").unwrap();
    let mass = model.total_mass();
    assert!(mass == 0.0 && mass.is_sign_positive(), "{mass:?}");
}
