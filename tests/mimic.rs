//! Mimic joints as constraints ([`rbd_core::MimicReduction`]): the reduced τ, M, N, g, J and
//! J̇q̇ against Pinocchio 4.1's `mimic=True` model on the Panda gripper (where it is right), and
//! against finite differences and the Lagrangian everywhere: a mimic joint below other joints,
//! a chain of mimics, negative multipliers and offsets (tests/fixtures/urdf/mimic_below.urdf
//! and a chain built here). Where Pinocchio is wrong (mimic_below.json) the test says how.

mod common;

use common::{assert_close, fixture_path, load_reference, mat_rows, nested};
use faer::Mat;
use rbd_core::{
    Data, JointOrder, LoadOptions, MimicDerivatives, MimicError, MimicReduction, Model, crba,
    forward_kinematics, forward_kinematics_velocity, frame_placement, kinetic_energy,
    potential_energy,
};
use rbd_jacobian::{ReferenceFrame, frame_bias_acceleration, frame_id, frame_jacobian};
use serde_json::Value;

const REL: f64 = 1e-9;

/// ∂q_full/∂q of mimic_below.urdf (joints j1…j5, q = (j1, j2, j4)): j3 = −0.7 j2 + 0.2,
/// j5 = 1.5 j4.
const G: [[f64; 3]; 5] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -0.7, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, 1.5],
];

fn load(file: &str) -> Model {
    let options = LoadOptions::default().with_joint_order(JointOrder::Pinocchio);
    Model::from_urdf_file_with(fixture_path(&format!("urdf/{file}")), options).unwrap()
}

/// A chain of mimics with negative multipliers: j3 mimics j2, j4 mimics j3 (so j2 at the end),
/// j6 (prismatic) mimics j5 with a negative multiplier, below a revolute joint.
fn chain() -> Model {
    let link = |name: &str, x: f64| {
        format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{x} 0.02 -0.01\"/><mass value=\"0.8\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.015\"/></inertial></link>"
        )
    };
    let joint = |name: &str, kind: &str, parent: &str, child: &str, axis: &str, mimic: &str| {
        format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"0.3 0.05 0.1\" rpy=\"0.1 -0.2 0.3\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"10\"/>{mimic}</joint>"
        )
    };
    let text = format!(
        "<robot name=\"chain\"><link name=\"base\"/>{}{}{}{}{}{}<link name=\"tip\"/>{}{}{}{}{}{}\
         <joint name=\"tip_joint\" type=\"fixed\"><parent link=\"l6\"/><child link=\"tip\"/><origin xyz=\"0.1 0 0\"/></joint></robot>",
        link("l1", 0.1),
        link("l2", 0.2),
        link("l3", 0.15),
        link("l4", 0.1),
        link("l5", 0.05),
        link("l6", 0.08),
        joint("j1", "revolute", "base", "l1", "0 0 1", ""),
        joint("j2", "revolute", "l1", "l2", "0 1 0", ""),
        joint(
            "j3",
            "revolute",
            "l2",
            "l3",
            "0 1 0",
            "<mimic joint=\"j2\" multiplier=\"-0.6\" offset=\"0.3\"/>"
        ),
        joint(
            "j4",
            "continuous",
            "l3",
            "l4",
            "1 0 0",
            "<mimic joint=\"j3\" multiplier=\"1.7\" offset=\"-0.2\"/>"
        ),
        joint("j5", "prismatic", "l4", "l5", "1 0 0", ""),
        joint(
            "j6",
            "prismatic",
            "l5",
            "l6",
            "0 0 1",
            "<mimic joint=\"j5\" multiplier=\"-2.0\" offset=\"0.05\"/>"
        ),
    );
    Model::from_urdf_str(&text).unwrap()
}

/// The reduced quantities of `model` at (q, v, a) checked against finite differences and the
/// Lagrangian of the full model at the expanded state.
fn check_reduced(model: &Model, frame: &str, q: &[f64], v: &[f64], a: &[f64]) {
    let mut r = MimicReduction::new(model).unwrap();
    let n = r.nv();
    let mut data = Data::new(model);
    let m = r.crba(model, &mut data, q).clone();
    let mut l = Mat::zeros(n, n);
    rbd_core::cholesky::factor(m.as_ref(), &mut l).expect("reduced M positive definite");
    let tau = r.rnea(model, &mut data, q, v, a).to_vec();
    let nle = r.nonlinear_effects(model, &mut data, q, v).to_vec();
    let g = r.gravity_torque(model, &mut data, q).to_vec();
    let ma_n: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] * a[j]).sum::<f64>() + nle[i])
        .collect();
    assert_close("τ = M a + N", &tau, &ma_n, 1e-10);
    let ddq = r
        .forward_dynamics(model, &mut data, q, v, &tau)
        .unwrap()
        .to_vec();
    assert_close("forward dynamics ∘ rnea = id", &ddq, a, 1e-8);

    // the full model at the expanded state
    let full = |r: &mut MimicReduction, q: &[f64], v: &[f64]| {
        let (qf, vf) = r.load_state(q, Some(v));
        (qf.to_vec(), vf.to_vec())
    };
    let kinetic = |r: &mut MimicReduction, data: &mut Data, q: &[f64], v: &[f64]| {
        let (qf, vf) = full(r, q, v);
        kinetic_energy(model, data, &qf, &vf)
    };
    let potential = |r: &mut MimicReduction, data: &mut Data, q: &[f64]| {
        let (qf, _) = full(r, q, &vec![0.0; n]);
        potential_energy(model, data, &qf)
    };
    let vmv: f64 = (0..n)
        .map(|i| (0..n).map(|j| v[i] * m[(i, j)] * v[j]).sum::<f64>())
        .sum();
    assert_close(
        "T = ½ vᵀ M v",
        &[kinetic(&mut r, &mut data, q, v)],
        &[0.5 * vmv],
        1e-10,
    );

    // Lagrange: N = Ṁ v − ∂T/∂q + ∂V/∂q, each by central differences in the reduced q
    let h = 1e-6;
    let along =
        |s: f64, dir: &[f64]| -> Vec<f64> { q.iter().zip(dir).map(|(q, d)| q + s * d).collect() };
    let m_plus = r.crba(model, &mut data, &along(h, v)).clone();
    let m_minus = r.crba(model, &mut data, &along(-h, v)).clone();
    let mut grad_t = vec![0.0; n];
    let mut grad_v = vec![0.0; n];
    for k in 0..n {
        let mut e = vec![0.0; n];
        e[k] = 1.0;
        grad_t[k] = (kinetic(&mut r, &mut data, &along(h, &e), v)
            - kinetic(&mut r, &mut data, &along(-h, &e), v))
            / (2.0 * h);
        grad_v[k] = (potential(&mut r, &mut data, &along(h, &e))
            - potential(&mut r, &mut data, &along(-h, &e)))
            / (2.0 * h);
    }
    assert_close("g = ∂V/∂q", &g, &grad_v, 1e-6);
    let lagrange: Vec<f64> = (0..n)
        .map(|i| {
            let mdot_v: f64 = (0..n)
                .map(|j| (m_plus[(i, j)] - m_minus[(i, j)]) / (2.0 * h) * v[j])
                .sum();
            mdot_v - grad_t[i] + grad_v[i]
        })
        .collect();
    assert_close("N from the Lagrangian", &nle, &lagrange, 1e-6);

    // J = J_full G is the derivative of the frame origin along q + t v; J̇q̇ its second
    let f = frame_id(model, frame).unwrap();
    let position = |r: &mut MimicReduction, data: &mut Data, q: &[f64]| {
        let (qf, _) = full(r, q, &vec![0.0; n]);
        forward_kinematics(model, data, &qf);
        frame_placement(model, data, f).translation
    };
    let (qf, vf) = full(&mut r, q, v);
    forward_kinematics_velocity(model, &mut data, &qf, &vf);
    let mut j_full = Mat::<f64>::zeros(6, model.nv());
    frame_jacobian(
        model,
        &data,
        f,
        ReferenceFrame::LocalWorldAligned,
        j_full.as_mut(),
    )
    .unwrap();
    let mut j = Mat::<f64>::zeros(6, n);
    r.reduce_columns(j_full.as_ref(), j.as_mut());
    let bias = frame_bias_acceleration(model, &data, f).unwrap();
    let jv: Vec<f64> = (0..3)
        .map(|row| (0..n).map(|c| j[(row, c)] * v[c]).sum())
        .collect();
    let p0 = position(&mut r, &mut data, q);
    let (pp, pm) = (
        position(&mut r, &mut data, &along(h, v)),
        position(&mut r, &mut data, &along(-h, v)),
    );
    assert_close("J v = ṗ", &jv, ((pp - pm) / (2.0 * h)).as_slice(), 1e-7);
    let hh = 1e-4;
    let (pp, pm) = (
        position(&mut r, &mut data, &along(hh, v)),
        position(&mut r, &mut data, &along(-hh, v)),
    );
    let accel = (pp - p0 * 2.0 + pm) / (hh * hh);
    assert_close(
        "J̇q̇ = p̈ at q̈ = 0",
        bias.linear.as_slice(),
        accel.as_slice(),
        1e-5,
    );
}

#[test]
fn reduced_dynamics_obey_the_lagrangian_with_mimics_below_other_joints_and_in_chains() {
    let below = load("mimic_below.urdf");
    let chain = chain();
    for (model, frame) in [(&below, "tip"), (&chain, "tip")] {
        let r = MimicReduction::new(model).unwrap();
        let n = r.nv();
        assert!(n < model.nv(), "{}: mimic joints are not DOF", model.name());
        for k in 0..5 {
            let s = k as f64;
            let q: Vec<f64> = (0..n)
                .map(|i| 0.4 * ((i as f64 + 1.0) * (s + 0.7)).sin())
                .collect();
            let v: Vec<f64> = (0..n).map(|i| 1.2 * ((i as f64) * 1.3 + s).cos()).collect();
            let a: Vec<f64> = (0..n).map(|i| 0.8 - 0.3 * i as f64 + 0.1 * s).collect();
            check_reduced(model, frame, &q, &v, &a);
        }
    }
    assert_eq!(MimicReduction::new(&chain).unwrap().nv(), 3);
}

#[test]
fn the_panda_gripper_matches_pinocchio_mimic() {
    let reference = load_reference("panda_mimic.json");
    let model = load("panda.urdf");
    let mut r = MimicReduction::new(&model).unwrap();
    assert_eq!(r.nv(), 8);
    let names: Vec<&str> = r
        .independent_coordinates()
        .iter()
        .map(|&k| model.joints()[model.dof_body(k) - 1].name.as_str())
        .collect();
    // Pinocchio lists the mimicking joint last among its joints; it is not a coordinate
    assert_eq!(names, reference.joint_names[..8]);
    assert_eq!(reference.joint_names[8], "panda_finger_joint2");
    let mut data = Data::new(&model);
    let f = frame_id(&model, &reference.ee_frame).unwrap();
    for (k, s) in reference.samples.iter().enumerate() {
        let at = |what: &str| format!("panda_mimic sample {k}: {what}");
        assert_close(
            &at("rnea"),
            r.rnea(&model, &mut data, &s.q, &s.v, &s.a),
            &s.tau,
            REL,
        );
        assert_close(
            &at("nle"),
            r.nonlinear_effects(&model, &mut data, &s.q, &s.v),
            &s.nle,
            REL,
        );
        assert_close(
            &at("g"),
            r.gravity_torque(&model, &mut data, &s.q),
            &s.g,
            REL,
        );
        let m = mat_rows(r.crba(&model, &mut data, &s.q).as_ref());
        assert_close(&at("crba"), &m, &nested(&s.m), REL);
        let ddq = r
            .forward_dynamics(&model, &mut data, &s.q, &s.v, &s.tau_test)
            .unwrap();
        // the fixture's ddq is numpy's solve(M, τ − nle) (Pinocchio's aba refuses mimic
        // joints); ours, by Cholesky of the same M, agrees to 1e-15 relative
        assert_close(&at("forward dynamics"), ddq, &s.ddq_aba, REL);
        let (qf, vf) = r.load_state(&s.q, Some(&s.v));
        let (qf, vf) = (qf.to_vec(), vf.to_vec());
        forward_kinematics_velocity(&model, &mut data, &qf, &vf);
        let mut j_full = Mat::<f64>::zeros(6, model.nv());
        frame_jacobian(
            &model,
            &data,
            f,
            ReferenceFrame::LocalWorldAligned,
            j_full.as_mut(),
        )
        .unwrap();
        let mut j = Mat::<f64>::zeros(6, 8);
        r.reduce_columns(j_full.as_ref(), j.as_mut());
        assert_close(&at("J"), &mat_rows(j.as_ref()), &nested(&s.j_lwa), REL);
        let bias = frame_bias_acceleration(&model, &data, f).unwrap();
        assert_close(&at("J̇q̇"), &bias.to_array(), &s.djv_lwa, REL);
    }
}

/// With a mimic joint below other joints (mimic_below.urdf), Pinocchio 4.1's mimic model is not
/// self-consistent: its rnea differs from crba·a + nonLinearEffects, and
/// getFrameJacobianTimeVariation·v from the derivative of J v (its classical acceleration is
/// right), and its crba from Gᵀ M G of the unreduced model, which ours equals. Ours follows the
/// finite differences (checked above); here the disagreement is measured so that the
/// documented difference stays true.
#[test]
fn where_pinocchio_mimic_is_wrong_we_follow_the_finite_differences() {
    let text = std::fs::read_to_string(fixture_path("mimic_below.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let model = load("mimic_below.urdf");
    let mut r = MimicReduction::new(&model).unwrap();
    let mut data = Data::new(&model);
    let f = frame_id(&model, "tip").unwrap();
    let numbers = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (mut worst_djv, mut worst_m) = (0.0f64, 0.0f64);
    for s in reference["samples"].as_array().unwrap() {
        let (q, v) = (numbers(&s["q"]), numbers(&s["v"]));
        let (qf, vf) = r.load_state(&q, Some(&v));
        let (qf, vf) = (qf.to_vec(), vf.to_vec());
        forward_kinematics_velocity(&model, &mut data, &qf, &vf);
        let ours = frame_bias_acceleration(&model, &data, f)
            .unwrap()
            .to_array();
        assert_close(
            "J̇q̇ = Pinocchio's classical acceleration",
            &ours,
            &numbers(&s["classical_acceleration"]),
            1e-9,
        );
        assert_close(
            "J̇q̇ = finite difference",
            &ours,
            &numbers(&s["dJv_lwa_fd"]),
            1e-6,
        );
        let theirs = numbers(&s["dJv_lwa"]);
        worst_djv = worst_djv.max(
            ours.iter()
                .zip(&theirs)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max),
        );
        let m = mat_rows(r.crba(&model, &mut data, &q).as_ref());
        let theirs: Vec<f64> = s["M"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(&numbers)
            .collect();
        // ours is Gᵀ M_full G of the unreduced model, G = ∂q_full/∂q from the URDF's tags
        let m_full = crba(&model, &mut data, &qf).clone();
        let gtmg: Vec<f64> = (0..9)
            .map(|k| {
                let (i, j) = (k / 3, k % 3);
                (0..5)
                    .map(|a| {
                        (0..5)
                            .map(|b| G[a][i] * m_full[(a, b)] * G[b][j])
                            .sum::<f64>()
                    })
                    .sum()
            })
            .collect();
        assert_close("reduced M = Gᵀ M_full G", &m, &gtmg, 1e-12);
        worst_m = worst_m.max(
            m.iter()
                .zip(&theirs)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max),
        );
    }
    println!(
        "mimic_below: |J̇q̇ − Pinocchio dJ·v| up to {worst_djv:.3e}, |M − Pinocchio M| up to {worst_m:.3e}"
    );
    assert!(
        worst_djv > 1e-2,
        "Pinocchio's dJ·v agrees now ({worst_djv:e}): update docs/urdf-support.md"
    );
    // ours equals Gᵀ M_full G (above), so the difference (3.5 in the 20 samples) is Pinocchio's
    assert!(
        worst_m > 1.0,
        "Pinocchio's M agrees now ({worst_m:e}): update docs/conventions.md"
    );
}

#[test]
fn cycles_and_type_mismatches_are_refused_with_the_joints_named() {
    let base = |extra: &str| {
        format!(
            "<robot name=\"r\"><link name=\"base\"/><link name=\"a\"><inertial><mass value=\"1\"/>\
             <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\
             <link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\
             {extra}</robot>"
        )
    };
    let cycle = base(
        "<joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/><mimic joint=\"jb\"/></joint>\
         <joint name=\"jb\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><mimic joint=\"ja\"/></joint>",
    );
    let model = Model::from_urdf_str(&cycle).unwrap();
    let err = MimicReduction::new(&model).unwrap_err();
    assert_eq!(
        err,
        MimicError::Cycle(vec!["ja".into(), "jb".into(), "ja".into()])
    );
    assert!(err.to_string().contains("ja → jb → ja"), "{err}");
    let mismatch = base(
        "<joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint>\
         <joint name=\"jb\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>\
         <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"ja\"/></joint>",
    );
    let model = Model::from_urdf_str(&mismatch).unwrap();
    let err = MimicReduction::new(&model).unwrap_err().to_string();
    assert!(
        err.contains("'jb' (prismatic)") && err.contains("'ja'") && err.contains("continuous"),
        "{err}"
    );
    // without tags the reduction is the identity
    let plain = Model::from_urdf_file(common::robot_path("panda_arm.urdf")).unwrap();
    assert_eq!(MimicReduction::new(&plain).unwrap().nv(), plain.nv());
}

/// Central differences of the reduced algorithms, h = 1e-6 (every coordinate of these models is
/// one-DOF, so q moves in ℝ^nr): truncation O(h²) and round-off O(ε/h) ≈ 1e-10 relative to q̈ of
/// order 1–100 leave 1e-6 relative to the largest entry as margin, where the wrong formula
/// `Gᵀ (∂q̈_full/∂q) G` is off by O(1) (checked below too).
#[test]
fn reduced_derivatives_match_finite_differences_of_the_reduced_dynamics() {
    let below = load("mimic_below.urdf");
    let chain = chain();
    // with armature: M_r then holds Gᵀ diag(armature) G too
    let mut geared = load("mimic_below.urdf");
    geared
        .set_armature(
            &(0..geared.nv())
                .map(|i| 0.05 + 0.02 * i as f64)
                .collect::<Vec<_>>(),
        )
        .unwrap();
    let h = 1e-6;
    for model in [&below, &chain, &geared] {
        let mut r = MimicReduction::new(model).unwrap();
        let mut d = MimicDerivatives::new(model, &r);
        let mut data = Data::new(model);
        let n = r.nv();
        let q: Vec<f64> = (0..n)
            .map(|i| 0.4 * ((i as f64 + 1.0) * 0.9).sin())
            .collect();
        let v: Vec<f64> = (0..n).map(|i| 1.2 * (i as f64 * 1.3).cos()).collect();
        let a: Vec<f64> = (0..n).map(|i| 0.8 - 0.3 * i as f64).collect();
        let tau: Vec<f64> = (0..n).map(|i| 2.0 - 1.5 * i as f64).collect();
        let shifted = |x: &[f64], k: usize, s: f64| -> Vec<f64> {
            let mut y = x.to_vec();
            y[k] += s * h;
            y
        };
        let fd_columns = |f: &mut dyn FnMut(&[f64]) -> Vec<f64>, x: &[f64]| -> Vec<Vec<f64>> {
            (0..n)
                .map(|k| {
                    let (p, m) = (f(&shifted(x, k, 1.0)), f(&shifted(x, k, -1.0)));
                    p.iter().zip(&m).map(|(p, m)| (p - m) / (2.0 * h)).collect()
                })
                .collect()
        };
        // columns → row-major entries
        let rows_of = |cols: &[Vec<f64>]| -> Vec<f64> {
            (0..n)
                .flat_map(|r| cols.iter().map(move |c| c[r]))
                .collect()
        };
        let name = model.name().to_owned();
        // inverse dynamics
        d.rnea_derivatives(model, &mut r, &mut data, &q, &v, &a);
        let (dq, dv, m) = (
            mat_rows(d.dtau_dq()),
            mat_rows(d.dtau_dv()),
            mat_rows(d.mass_matrix()),
        );
        let mut r2 = MimicReduction::new(model).unwrap();
        let mut data2 = Data::new(model);
        let fd_q = fd_columns(&mut |x| r2.rnea(model, &mut data2, x, &v, &a).to_vec(), &q);
        let fd_v = fd_columns(&mut |x| r2.rnea(model, &mut data2, &q, x, &a).to_vec(), &v);
        assert_close(&format!("{name}: ∂τ_r/∂q"), &dq, &rows_of(&fd_q), 1e-6);
        assert_close(&format!("{name}: ∂τ_r/∂v"), &dv, &rows_of(&fd_v), 1e-6);
        let m_r = mat_rows(r2.crba(model, &mut data2, &q).as_ref());
        assert_close(&format!("{name}: M_r"), &m, &m_r, 1e-12);
        // forward dynamics
        d.aba_derivatives(model, &mut r, &mut data, &q, &v, &tau)
            .unwrap();
        let ddq = r2
            .forward_dynamics(model, &mut data2, &q, &v, &tau)
            .unwrap()
            .to_vec();
        assert_close(&format!("{name}: q̈"), d.ddq(), &ddq, 1e-12);
        let mut fd = |x: &[f64], wrt: usize| -> Vec<f64> {
            let (qq, vv, tt) = match wrt {
                0 => (x, &v[..], &tau[..]),
                1 => (&q[..], x, &tau[..]),
                _ => (&q[..], &v[..], x),
            };
            r2.forward_dynamics(model, &mut data2, qq, vv, tt)
                .unwrap()
                .to_vec()
        };
        let fd_q = fd_columns(&mut |x| fd(x, 0), &q);
        let fd_v = fd_columns(&mut |x| fd(x, 1), &v);
        let fd_t = fd_columns(&mut |x| fd(x, 2), &tau);
        assert_close(
            &format!("{name}: ∂q̈/∂q"),
            &mat_rows(d.ddq_dq()),
            &rows_of(&fd_q),
            1e-6,
        );
        assert_close(
            &format!("{name}: ∂q̈/∂v"),
            &mat_rows(d.ddq_dv()),
            &rows_of(&fd_v),
            1e-6,
        );
        assert_close(
            &format!("{name}: ∂q̈/∂τ"),
            &mat_rows(d.minv()),
            &rows_of(&fd_t),
            1e-6,
        );
        // the tempting Gᵀ (∂q̈_full/∂q) G is another matrix
        let (q_full, v_full) = {
            let (qf, vf) = r2.load_state(&q, Some(&v));
            (qf.to_vec(), vf.to_vec())
        };
        // a full torque with Gᵀ τ_full = τ: τ on the independent coordinates
        let mut tau_full = vec![0.0; model.nv()];
        for (k, &dof) in r2.independent_coordinates().iter().enumerate() {
            tau_full[dof] = tau[k];
        }
        rbd_core::aba_derivatives(model, &mut data2, &q_full, &v_full, &tau_full).unwrap();
        let mut wrong = Mat::zeros(n, n);
        r2.reduce_matrix(data2.ddq_dq.as_ref(), wrong.as_mut());
        let gap = common::max_abs_diff(mat_rows(wrong.as_ref()), rows_of(&fd_q));
        assert!(
            gap > 1e-2,
            "{name}: Gᵀ(∂q̈_full/∂q)G came within {gap:e} of ∂q̈_r/∂q"
        );
    }
}
