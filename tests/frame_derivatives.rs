//! The derivatives of a frame's velocity, spatial acceleration and classical acceleration with
//! respect to q (tangent space), v and a, in the three reference frames
//! (`rbd_jacobian::FrameDerivatives`).
//!
//! Against Pinocchio 4.1 (tests/fixtures/gen_frame_derivative_fixtures.py:
//! `getFrameVelocityDerivatives`, `getFrameAccelerationDerivatives` on panda_arm, a planar
//! mobile base and Solo-12 on a free flyer). World and Local agree entry for entry.
//! Pinocchio's LocalWorldAligned derivatives are its World ones moved to the frame origin
//! *held fixed*: they leave out the motion of the origin, `∂p/∂q_k` (the linear rows of the
//! LWA Jacobian), so central differences of Pinocchio's own LWA velocity disagree with them
//! (its generator shows it); rbd's are the derivatives of the LWA quantities, and equal
//! Pinocchio's plus `ω × ∂p/∂q` (velocity) and `α × ∂p/∂q` (acceleration) in the linear rows,
//! which is what is checked. On random trees of every joint kind: central differences of the
//! frame's velocity, acceleration and classical acceleration from rbd's forward kinematics,
//! and the identity `(∂v/∂q) v + (∂v/∂v) a = d/dt v`, which is the spatial acceleration in
//! World and Local and the classical acceleration in LocalWorldAligned.

mod common;

use common::random_robot::mixed_model_and_state;
use common::{assert_close, json_rows as rows, json_vector as vector, mat_rows};
use faer::Mat;
use proptest::prelude::*;
use rbd_core::spatial::Motion;
use rbd_core::{
    Data, JointOrder, LoadOptions, Model, forward_kinematics_acceleration, frame_placement,
    integrate,
};
use rbd_jacobian::{FrameDerivatives, ReferenceFrame, frame_id, frame_jacobian};
use serde_json::Value;

/// Agreement with Pinocchio, relative to the largest entry ([`assert_close`]): the same
/// recursions in another order, ~1e-14 apart.
const REL: f64 = 1e-12;

const REFERENCES: [(&str, ReferenceFrame); 3] = [
    ("world", ReferenceFrame::World),
    ("local", ReferenceFrame::Local),
    ("local_world_aligned", ReferenceFrame::LocalWorldAligned),
];

/// The frame's velocity and spatial acceleration in `reference`, from rbd's forward
/// kinematics (the quantities `FrameDerivatives` differentiates).
fn frame_motion(
    model: &Model,
    data: &mut Data,
    frame: usize,
    reference: ReferenceFrame,
    (q, v, a): State<'_>,
) -> (Motion, Motion) {
    forward_kinematics_acceleration(model, data, q, v, a);
    let body = model.frames()[frame].body;
    let pose = data.placements[body];
    let (vw, aw) = (
        pose.act_motion(&data.velocities[body]),
        pose.act_motion(&data.accelerations[body]),
    );
    let world_m_frame = frame_placement(model, data, frame);
    let express = |m: &Motion| match reference {
        ReferenceFrame::World => *m,
        ReferenceFrame::LocalWorldAligned => Motion::new(
            m.linear + m.angular.cross(&world_m_frame.translation),
            m.angular,
        ),
        ReferenceFrame::Local => world_m_frame.inv_act_motion(m),
    };
    (express(&vw), express(&aw))
}

/// A state (q, v, a).
type State<'a> = (&'a [f64], &'a [f64], &'a [f64]);

/// `(a_lin + ω × v_lin, a_ang)`.
fn classical(v: &Motion, a: &Motion) -> Motion {
    Motion::new(a.linear + v.angular.cross(&v.linear), a.angular)
}

#[test]
fn derivatives_match_pinocchio() {
    let text = std::fs::read_to_string(common::fixture_path("frame_derivatives.json")).unwrap();
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let models = fixture["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    for m in models {
        let name = m["name"].as_str().unwrap();
        let path = common::fixture_path(&format!("urdf/{}", m["urdf"].as_str().unwrap()));
        let options = LoadOptions::default()
            .with_joint_order(JointOrder::Pinocchio)
            .with_floating_base(m["free_flyer"].as_bool().unwrap());
        let model = Model::from_urdf_file_with(&path, options).unwrap();
        let n = model.nv();
        assert_eq!(n as u64, m["nv"].as_u64().unwrap(), "{name}");
        let mut data = Data::new(&model);
        let mut derivatives = FrameDerivatives::new(&model);
        let mut lwa_jacobian = Mat::zeros(6, n);
        for (k, s) in m["samples"].as_array().unwrap().iter().enumerate() {
            let (q, v, a) = (vector(&s["q"]), vector(&s["v"]), vector(&s["a"]));
            derivatives.compute(&model, &mut data, &q, &v, &a);
            for frame_name in m["frames"].as_array().unwrap() {
                let frame_name = frame_name.as_str().unwrap();
                let frame = frame_id(&model, frame_name).unwrap();
                let (v_lwa, a_lwa) = frame_motion(
                    &model,
                    &mut data,
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                    (&q, &v, &a),
                );
                frame_jacobian(
                    &model,
                    &data,
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                    lwa_jacobian.as_mut(),
                )
                .unwrap();
                for (key, reference) in REFERENCES {
                    let want = &s["frames"][frame_name][key];
                    let at = |what: &str| format!("{name} sample {k} {frame_name} {key}: {what}");
                    derivatives.frame(&model, frame, reference).unwrap();
                    let mut dv_dq = mat_rows(derivatives.velocity_dq());
                    let mut da_dq = mat_rows(derivatives.acceleration_dq());
                    if reference == ReferenceFrame::LocalWorldAligned {
                        // Pinocchio's: the origin held fixed (module documentation)
                        for c in 0..n {
                            let dp = nalgebra::Vector3::new(
                                lwa_jacobian[(0, c)],
                                lwa_jacobian[(1, c)],
                                lwa_jacobian[(2, c)],
                            );
                            let (wv, wa) = (v_lwa.angular.cross(&dp), a_lwa.angular.cross(&dp));
                            for r in 0..3 {
                                dv_dq[r * n + c] -= wv[r];
                                da_dq[r * n + c] -= wa[r];
                            }
                        }
                    }
                    assert_close(&at("dv_dq"), &dv_dq, &rows(&want["dv_dq"]), REL);
                    let pairs = [
                        ("dv_dv", derivatives.velocity_dv()),
                        ("da_dv", derivatives.acceleration_dv()),
                        ("da_da", derivatives.acceleration_da()),
                    ];
                    assert_close(&at("da_dq"), &da_dq, &rows(&want["da_dq"]), REL);
                    for (key, got) in pairs {
                        assert_close(&at(key), &mat_rows(got), &rows(&want[key]), REL);
                    }
                }
            }
        }
    }
}

/// Central differences: h = 1e-6 on q (along q ⊕ h e_k), v and a. The truncation error is
/// O(h²) times third derivatives of order 1–10 here (≤ 1e-11) and the round-off O(ε/h) times
/// the values (≤ 1e-9 for accelerations of order 10): 1e-7 relative leaves margin, and a
/// missing term (the frame's own turn, a parent velocity's cross term) is off by O(1).
const H: f64 = 1e-6;
const FD_TOL: f64 = 1e-7;

fn check_by_finite_differences(model: &Model, q: &[f64], v: &[f64], a: &[f64]) {
    let (nq, n) = (model.nq(), model.nv());
    let mut data = Data::new(model);
    let mut derivatives = FrameDerivatives::new(model);
    derivatives.compute(model, &mut data, q, v, a);
    let frame = model.frames().len() - 1;
    let mut jacobian = Mat::zeros(6, n);
    for (name, reference) in REFERENCES {
        derivatives.frame(model, frame, reference).unwrap();
        let base = frame_motion(model, &mut data, frame, reference, (q, v, a));
        let mut fd_v = [Mat::<f64>::zeros(6, n), Mat::zeros(6, n), Mat::zeros(6, n)];
        let mut fd_a = [Mat::<f64>::zeros(6, n), Mat::zeros(6, n), Mat::zeros(6, n)];
        let mut fd_c = [Mat::<f64>::zeros(6, n), Mat::zeros(6, n)];
        let (mut qp, mut qm) = (vec![0.0; nq], vec![0.0; nq]);
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = H;
            integrate(model, q, &e, 1.0, &mut qp);
            integrate(model, q, &e, -1.0, &mut qm);
            let shift = |x: &[f64], sign: f64| -> Vec<f64> {
                x.iter().zip(&e).map(|(x, e)| x + sign * e).collect()
            };
            let (vp, vm, ap, am) = (shift(v, 1.0), shift(v, -1.0), shift(a, 1.0), shift(a, -1.0));
            let inputs: [(State<'_>, State<'_>); 3] = [
                ((&qp, v, a), (&qm, v, a)),
                ((q, &vp, a), (q, &vm, a)),
                ((q, v, &ap), (q, v, &am)),
            ];
            for (wrt, (plus, minus)) in inputs.into_iter().enumerate() {
                let (v1, a1) = frame_motion(model, &mut data, frame, reference, plus);
                let (v0, a0) = frame_motion(model, &mut data, frame, reference, minus);
                let dv = (v1 - v0).to_vector6() / (2.0 * H);
                let da = (a1 - a0).to_vector6() / (2.0 * H);
                let dc = (classical(&v1, &a1) - classical(&v0, &a0)).to_vector6() / (2.0 * H);
                for r in 0..6 {
                    fd_v[wrt][(r, k)] = dv[r];
                    fd_a[wrt][(r, k)] = da[r];
                    if wrt < 2 {
                        fd_c[wrt][(r, k)] = dc[r];
                    }
                }
            }
        }
        let at = |what: &str| format!("{name}: {what}");
        let checks = [
            ("dv_dq", derivatives.velocity_dq(), fd_v[0].as_ref()),
            ("dv_dv", derivatives.velocity_dv(), fd_v[1].as_ref()),
            ("da_dq", derivatives.acceleration_dq(), fd_a[0].as_ref()),
            ("da_dv", derivatives.acceleration_dv(), fd_a[1].as_ref()),
            ("da_da", derivatives.acceleration_da(), fd_a[2].as_ref()),
            (
                "dac_dq",
                derivatives.classical_acceleration_dq(),
                fd_c[0].as_ref(),
            ),
            (
                "dac_dv",
                derivatives.classical_acceleration_dv(),
                fd_c[1].as_ref(),
            ),
        ];
        for (what, got, want) in checks {
            assert_close(&at(what), &mat_rows(got), &mat_rows(want), FD_TOL);
        }
        // ∂v/∂v is the frame's Jacobian, exactly
        frame_jacobian(model, &data, frame, reference, jacobian.as_mut()).unwrap();
        assert_close(
            &at("dv_dv = J"),
            &mat_rows(derivatives.velocity_dv()),
            &mat_rows(jacobian.as_ref()),
            1e-15,
        );
        // d/dt v = (∂v/∂q) v + (∂v/∂v) a, to round-off
        let (frame_v, frame_a) = base;
        let want = match reference {
            ReferenceFrame::LocalWorldAligned => classical(&frame_v, &frame_a),
            _ => frame_a,
        };
        let (dq, dv) = (derivatives.velocity_dq(), derivatives.velocity_dv());
        let rate: Vec<f64> = (0..6)
            .map(|r| (0..n).map(|c| dq[(r, c)] * v[c] + dv[(r, c)] * a[c]).sum())
            .collect();
        assert_close(&at("d/dt v"), &rate, want.to_vector6().as_slice(), 1e-12);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn derivatives_match_finite_differences_on_random_mixed_trees(
        (model, q, v, a) in mixed_model_and_state(1..7, true),
    ) {
        check_by_finite_differences(&model, &q, &v, &a);
    }
}

#[test]
fn a_query_before_compute_or_with_a_bad_frame_is_an_error() {
    let model = Model::from_urdf_file(common::robot_path("panda_arm.urdf")).unwrap();
    let mut derivatives = FrameDerivatives::new(&model);
    assert!(derivatives.frame(&model, 0, ReferenceFrame::World).is_err());
    let mut data = Data::new(&model);
    let (q, v) = (vec![0.1; model.nq()], vec![0.2; model.nv()]);
    derivatives.compute(&model, &mut data, &q, &v, &v);
    let count = model.frames().len();
    let err = derivatives
        .frame(&model, count, ReferenceFrame::Local)
        .unwrap_err();
    assert!(err.to_string().contains(&count.to_string()), "{err}");
}
