//! The centre of mass, centroidal momentum and the joint-torque regressor: against Pinocchio
//! 4.1 (tests/fixtures/*_centroidal.json: panda_arm with armature, iiwa, Solo-12 on a floating
//! base with armature) and against identities and finite differences on random chains and
//! trees, fixed and floating: J_c v = ċ, A_g v = h_g, ḣ_g = A_g a + Ȧ_g v and Ȧ_g by central
//! differences along a trajectory, c̈ by differences of ċ, M c̈ = the net external force,
//! Y π = τ − armature · a.

mod common;

use common::random_robot::{floating_model_and_state, model_and_state};
use common::{assert_close, fixture_path, mat_rows, nested};
use faer::Mat;
use proptest::prelude::*;
use rbd_core::{
    Data, Inertia, LoadOptions, Model, center_of_mass, center_of_mass_jacobian,
    center_of_mass_motion, center_of_mass_velocity, centroidal_momentum,
    centroidal_momentum_matrix, centroidal_momentum_matrix_dot, dynamic_parameters, integrate,
    joint_torque_regressor, regressor::PARAMETERS_PER_BODY, rnea,
};
use serde::Deserialize;

/// Pinocchio's own identities on these files reach ~1e-14 absolute; 1e-12 relative to the
/// size of each quantity is the agreement asked for.
const REL: f64 = 1e-12;

#[derive(Deserialize)]
struct Fixture {
    urdf: String,
    floating_base: bool,
    armature: Vec<f64>,
    joint_names: Vec<String>,
    gravity: [f64; 3],
    total_mass: f64,
    parameters: Vec<f64>,
    regressor_samples: usize,
    samples: Vec<FixtureSample>,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct FixtureSample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    com: Vec<f64>,
    vcom: Vec<f64>,
    acom: Vec<f64>,
    Jcom: Vec<Vec<f64>>,
    hg: Vec<f64>,
    dhg: Vec<f64>,
    Ag: Vec<Vec<f64>>,
    dAg: Vec<Vec<f64>>,
    #[serde(default)]
    Y: Option<Vec<Vec<f64>>>,
}

const FIXTURES: [&str; 3] = [
    "panda_arm_centroidal.json",
    "iiwa_centroidal.json",
    "solo12_floating_centroidal.json",
];

fn load(name: &str) -> (Fixture, Model) {
    let path = fixture_path(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let fixture: Fixture = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
    let options = LoadOptions::default()
        .with_joint_order(rbd_core::JointOrder::Pinocchio)
        .with_floating_base(fixture.floating_base);
    let urdf = fixture_path(&format!("urdf/{}", fixture.urdf));
    let mut model = Model::from_urdf_file_with(&urdf, options).expect("fixture URDF loads");
    model.set_gravity(fixture.gravity.into());
    model
        .set_armature(&fixture.armature)
        .expect("armature fits");
    let names: Vec<&str> = model.joint_names().collect();
    assert_eq!(names, fixture.joint_names, "{name}: joint order");
    (fixture, model)
}

/// `m v` for a matrix.
fn times(m: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)] * v[c]).sum())
        .collect()
}

/// The linear map from Pinocchio's ten parameters of body `body` (in the URDF joint frame, which
/// is the child link's frame) to rbd's (in rbd's body frame, the joint axis turned onto z): each
/// unit parameter's inertia moved by `body_M_link`. Column k is the image of unit parameter k.
fn pinocchio_to_rbd(model: &Model, body: usize) -> [[f64; 10]; 10] {
    let link = &model.joints()[body - 1].child_link;
    let frame = model.frame(link).expect("every link is a frame");
    assert_eq!(frame.body, body, "{link}: the child link of body {body}");
    let mut map = [[0.0; 10]; 10];
    for k in 0..10 {
        let mut unit = [0.0; 10];
        unit[k] = 1.0;
        let moved = Inertia::from_dynamic_parameters(&unit)
            .transformed_by(&frame.placement)
            .to_dynamic_parameters();
        for (r, x) in moved.iter().enumerate() {
            map[r][k] = *x;
        }
    }
    map
}

#[test]
fn centre_of_mass_and_centroidal_momentum_match_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let mut data = Data::new(&model);
        assert!((model.total_mass() - fixture.total_mass).abs() < 1e-12 * fixture.total_mass);
        for (k, s) in fixture.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let (c, vc, ac) = center_of_mass_motion(&model, &mut data, &s.q, &s.v, &s.a);
            assert_close(&at("com"), c.as_slice(), &s.com, REL);
            assert_close(&at("vcom"), vc.as_slice(), &s.vcom, REL);
            assert_close(&at("acom"), ac.as_slice(), &s.acom, REL);
            let c = center_of_mass(&model, &mut data, &s.q);
            assert_close(&at("com (position only)"), c.as_slice(), &s.com, REL);
            let (_, vc) = center_of_mass_velocity(&model, &mut data, &s.q, &s.v);
            assert_close(&at("vcom (velocity only)"), vc.as_slice(), &s.vcom, REL);
            let jcom = center_of_mass_jacobian(&model, &mut data, &s.q);
            assert_close(&at("Jcom"), &mat_rows(jcom.as_ref()), &nested(&s.Jcom), REL);
            assert_close(&at("com of Jcom"), data.com.as_slice(), &s.com, REL);
            let hg = centroidal_momentum(&model, &mut data, &s.q, &s.v);
            assert_close(&at("hg"), hg.as_slice(), &s.hg, REL);
            let ag = centroidal_momentum_matrix(&model, &mut data, &s.q);
            assert_close(&at("Ag"), &mat_rows(ag.as_ref()), &nested(&s.Ag), REL);
            let dag = centroidal_momentum_matrix_dot(&model, &mut data, &s.q, &s.v);
            assert_close(&at("dAg"), &mat_rows(dag.as_ref()), &nested(&s.dAg), REL);
            let ag = mat_rows(data.centroidal_matrix.as_ref());
            assert_close(&at("Ag of dccrba"), &ag, &nested(&s.Ag), REL);
            let ag = data.centroidal_matrix.clone();
            let dhg: Vec<f64> = times(&ag, &s.a)
                .iter()
                .zip(times(&data.centroidal_matrix_dot, &s.v))
                .map(|(x, y)| x + y)
                .collect();
            assert_close(&at("dhg = Ag a + dAg v"), &dhg, &s.dhg, REL);
            assert_close(
                &at("hg of dccrba"),
                data.centroidal_momentum.as_slice(),
                &s.hg,
                REL,
            );
            assert_close(
                &at("vcom of dccrba"),
                data.com_velocity.as_slice(),
                &s.vcom,
                REL,
            );
        }
    }
}

#[test]
fn regressor_matches_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let mut data = Data::new(&model);
        let nb = model.nbodies();
        let columns = PARAMETERS_PER_BODY * (nb - 1);
        assert_eq!(fixture.parameters.len(), columns, "{name}: parameters");
        // rbd's parameters are Pinocchio's turned into rbd's body frames
        let maps: Vec<_> = model
            .bodies()
            .map(|i| pinocchio_to_rbd(&model, i))
            .collect();
        let mut parameters = vec![0.0; columns];
        dynamic_parameters(&model, &mut parameters);
        let mut expected = vec![0.0; columns];
        for (i, map) in maps.iter().enumerate() {
            let pin = &fixture.parameters[10 * i..10 * i + 10];
            for r in 0..10 {
                expected[10 * i + r] = (0..10).map(|k| map[r][k] * pin[k]).sum();
            }
        }
        assert_close(&format!("{name}: parameters"), &parameters, &expected, REL);
        let mut with_regressor = 0;
        for (k, s) in fixture.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let y = joint_torque_regressor(&model, &mut data, &s.q, &s.v, &s.a).clone();
            // Y π = τ − armature · a
            let tau: Vec<f64> = s
                .tau
                .iter()
                .zip(model.armature())
                .zip(&s.a)
                .map(|((t, arm), a)| t - arm * a)
                .collect();
            assert_close(&at("Y π"), &times(&y, &parameters), &tau, REL);
            let Some(y_pin) = &s.Y else { continue };
            with_regressor += 1;
            // Pinocchio's Y is rbd's times the parameter map, body by body
            let mut y_rbd_in_pin = Mat::<f64>::zeros(model.nv(), columns);
            for (i, map) in maps.iter().enumerate() {
                for row in 0..model.nv() {
                    for c in 0..10 {
                        y_rbd_in_pin[(row, 10 * i + c)] =
                            (0..10).map(|r| y[(row, 10 * i + r)] * map[r][c]).sum();
                    }
                }
            }
            assert_close(
                &at("Y (Pinocchio's frames)"),
                &mat_rows(y_rbd_in_pin.as_ref()),
                &nested(y_pin),
                REL,
            );
            // where the URDF joint axis is z already, Y equals Pinocchio's column for column
            for i in model.bodies() {
                if model.joints()[i - 1].axis != nalgebra::Vector3::z() {
                    continue;
                }
                let cols = 10 * (i - 1)..10 * i;
                let got: Vec<f64> = (0..model.nv())
                    .flat_map(|r| cols.clone().map(move |c| (r, c)))
                    .map(|(r, c)| y[(r, c)])
                    .collect();
                let want: Vec<f64> = (0..model.nv())
                    .flat_map(|r| y_pin[r][cols.clone()].to_vec())
                    .collect();
                assert_close(&at(&format!("Y body {i} (axis z)")), &got, &want, REL);
            }
        }
        assert_eq!(with_regressor, fixture.regressor_samples, "{name}");
    }
}

/// `q ⊕ dv` (nq).
fn plus(model: &Model, q: &[f64], dv: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; model.nq()];
    integrate(model, q, dv, 1.0, &mut out);
    out
}

/// The state at time `t` of the motion at constant acceleration `a` from (`q`, `v`):
/// `q ⊕ (t v + t²/2 a)` and `v + t a` (to second order on the manifold, the order a central
/// difference needs).
fn along(model: &Model, q: &[f64], v: &[f64], a: &[f64], t: f64) -> (Vec<f64>, Vec<f64>) {
    let dv: Vec<f64> = v
        .iter()
        .zip(a)
        .map(|(v, a)| t * v + 0.5 * t * t * a)
        .collect();
    let vt = v.iter().zip(a).map(|(v, a)| v + t * a).collect();
    (plus(model, q, &dv), vt)
}

/// Asserts every identity of the module documentation at (q, v, a).
fn check_centroidal_identities(model: &Model, q: &[f64], v: &[f64], a: &[f64]) {
    let mut data = Data::new(model);
    let n = model.nv();
    let mass = model.total_mass();

    // J_c v = ċ, from the CoM Jacobian and from the body momenta
    let jcom = center_of_mass_jacobian(model, &mut data, q).clone();
    let c0 = data.com;
    let (c, vc, ac) = center_of_mass_motion(model, &mut data, q, v, a);
    assert_close("com two ways", c.as_slice(), c0.as_slice(), 1e-13);
    assert_close("J_c v = ċ", &times(&jcom, v), vc.as_slice(), 1e-12);

    // A_g v = h_g (the momentum summed body by body); its linear part is M ċ
    let hg = centroidal_momentum(model, &mut data, q, v);
    let ag = centroidal_momentum_matrix(model, &mut data, q).clone();
    assert_close("A_g v = h_g", &times(&ag, v), hg.as_slice(), 1e-12);
    let mvc: Vec<f64> = vc.iter().map(|x| x * mass).collect();
    assert_close("h_g linear = M ċ", &hg.as_slice()[..3], &mvc, 1e-12);
    assert_close(
        "A_g's linear rows = M J_c",
        &mat_rows(ag.as_ref().subrows(0, 3)),
        &mat_rows(jcom.as_ref())
            .iter()
            .map(|x| x * mass)
            .collect::<Vec<_>>(),
        1e-12,
    );

    // ḣ_g = A_g a + Ȧ_g v, by central differences of h_g along the trajectory
    let dag = centroidal_momentum_matrix_dot(model, &mut data, q, v).clone();
    assert_close(
        "A_g of dccrba",
        &mat_rows(data.centroidal_matrix.as_ref()),
        &mat_rows(ag.as_ref()),
        1e-13,
    );
    let dhg: Vec<f64> = times(&ag, a)
        .iter()
        .zip(times(&dag, v))
        .map(|(x, y)| x + y)
        .collect();
    let h = 1e-5;
    let (qp, vp) = along(model, q, v, a, h);
    let (qm, vm) = along(model, q, v, a, -h);
    let hp = centroidal_momentum(model, &mut data, &qp, &vp);
    let hm = centroidal_momentum(model, &mut data, &qm, &vm);
    let fd: Vec<f64> = (0..6).map(|r| (hp[r] - hm[r]) / (2.0 * h)).collect();
    assert_close("ḣ_g = A_g a + Ȧ_g v (differences)", &dhg, &fd, 1e-6);
    // and Ȧ_g itself: central differences of A_g along q ⊕ t v
    let zero = vec![0.0; n];
    let (qp, _) = along(model, q, v, &zero, h);
    let (qm, _) = along(model, q, v, &zero, -h);
    let ap = centroidal_momentum_matrix(model, &mut data, &qp).clone();
    let am = centroidal_momentum_matrix(model, &mut data, &qm).clone();
    let fd: Vec<f64> = mat_rows(ap.as_ref())
        .iter()
        .zip(mat_rows(am.as_ref()))
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect();
    assert_close("Ȧ_g (differences)", &mat_rows(dag.as_ref()), &fd, 1e-6);

    // c̈ by central differences of ċ; M c̈ = ḣ_g's linear part
    let (qp, vp) = along(model, q, v, a, h);
    let (qm, vm) = along(model, q, v, a, -h);
    let (_, vcp) = center_of_mass_velocity(model, &mut data, &qp, &vp);
    let (_, vcm) = center_of_mass_velocity(model, &mut data, &qm, &vm);
    let fd: Vec<f64> = (0..3).map(|r| (vcp[r] - vcm[r]) / (2.0 * h)).collect();
    assert_close("c̈ (differences)", ac.as_slice(), &fd, 1e-6);
    let mac: Vec<f64> = ac.iter().map(|x| x * mass).collect();
    assert_close("M c̈ = ḣ_g linear", &mac, &dhg[..3], 1e-12);

    // on a floating base the base wrench is the only external force besides gravity:
    // R τ_base,lin = M (c̈ − g)
    if model.has_floating_base() {
        let tau = rnea(model, &mut data, q, v, a).to_vec();
        // (RNEA leaves the world placements alone: the base's orientation at q)
        let rotation = data.joint_poses[1].rotation;
        let force = rotation * nalgebra::Vector3::new(tau[0], tau[1], tau[2]);
        let want = (ac - model.gravity()) * mass;
        assert_close(
            "R τ_base = M (c̈ − g)",
            force.as_slice(),
            want.as_slice(),
            1e-12,
        );
    }

    // Y π = τ − armature · a, with rotors on every coordinate
    let mut model = model.clone();
    let armature: Vec<f64> = (0..n).map(|k| 0.01 + 0.003 * k as f64).collect();
    model.set_armature(&armature).unwrap();
    let mut data = Data::new(&model);
    let mut parameters = vec![0.0; PARAMETERS_PER_BODY * (model.nbodies() - 1)];
    dynamic_parameters(&model, &mut parameters);
    let y = joint_torque_regressor(&model, &mut data, q, v, a).clone();
    let tau: Vec<f64> = rnea(&model, &mut data, q, v, a)
        .iter()
        .zip(&armature)
        .zip(a)
        .map(|((t, arm), a)| t - arm * a)
        .collect();
    assert_close(
        "Y π = τ − armature · a",
        &times(&y, &parameters),
        &tau,
        1e-12,
    );
    // a body's columns act on its ancestors' rows only
    for i in model.bodies() {
        for dof in 0..n {
            if !model.is_ancestor(model.dof_body(dof), i) {
                for c in 10 * (i - 1)..10 * i {
                    assert_eq!(y[(dof, c)], 0.0, "Y[{dof}, {c}]: body {i} is not below");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn identities_hold_on_random_trees((model, q, v, a) in model_and_state(1..10, true)) {
        check_centroidal_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_chains((model, q, v, a) in model_and_state(1..8, false)) {
        check_centroidal_identities(&model, &q, &v, &a);
    }

    #[test]
    fn identities_hold_on_random_floating_trees((model, q, v, a) in floating_model_and_state(1..10, true)) {
        check_centroidal_identities(&model, &q, &v, &a);
    }
}

/// A model whose moving bodies have no mass has no centre of mass: the results are zero, not
/// NaN.
#[test]
fn massless_model_gives_zeros() {
    let urdf = r#"<robot name="massless"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let model = Model::from_urdf_str(urdf).unwrap();
    let mut data = Data::new(&model);
    let (c, vc, ac) = center_of_mass_motion(&model, &mut data, &[0.3], &[1.0], &[2.0]);
    assert_eq!((c.norm(), vc.norm(), ac.norm()), (0.0, 0.0, 0.0));
    let j = center_of_mass_jacobian(&model, &mut data, &[0.3]);
    assert_eq!(mat_rows(j.as_ref()), vec![0.0; 3]);
    let dag = centroidal_momentum_matrix_dot(&model, &mut data, &[0.3], &[1.0]);
    assert!(mat_rows(dag.as_ref()).iter().all(|x| *x == 0.0));
}
