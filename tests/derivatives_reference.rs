//! The analytical derivatives of RNEA and ABA against Pinocchio 4.1
//! (`tests/fixtures/*_derivatives.json`, made by `gen_derivative_fixtures.py`):
//! `computeRNEADerivatives` with and without external forces, `computeABADerivatives` with
//! them, `computeGeneralizedGravityDerivatives` and `computeStaticTorqueDerivatives`, on the
//! Panda arm with armature, the UR5 (joint axes along y: rbd's body frames differ from the
//! joint frames), Solo-12 on a free flyer with armature, a planar base under an arm and an arm
//! holding a free body with a planar puck (joint blocks below links, armature).
//!
//! Tolerance: 1e-12 relative to each matrix's largest entry (absolute below 1), as the other
//! Pinocchio fixtures. Pinocchio and rbd run the same recursion with a different order of
//! operations and in different body frames, so they agree to round-off, not bit for bit: every
//! matrix here agrees to 1e-13 (checked by tightening the tolerance), a decade of margin.

mod common;

use common::assert_close;
use faer::Mat;
use nalgebra::Vector3;
use rbd_core::{
    Data, Force, JointOrder, LoadOptions, Model, aba_derivatives_with_forces, gravity_derivatives,
    rnea_derivatives, rnea_derivatives_with_forces, static_torque_derivatives,
};
use serde::Deserialize;

const REL: f64 = 1e-12;

const FIXTURES: [&str; 5] = [
    "panda_arm_derivatives",
    "ur5_derivatives",
    "solo12_floating_derivatives",
    "planar_base_arm_derivatives",
    "arm_floating_body_derivatives",
];

#[derive(Deserialize)]
struct Fixture {
    urdf: String,
    floating_base: bool,
    armature: Vec<f64>,
    joint_names: Vec<String>,
    gravity: [f64; 3],
    samples: Vec<Sample>,
}

#[derive(Deserialize)]
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    fext: Vec<[f64; 6]>,
    dtau_dq: Vec<Vec<f64>>,
    dtau_dv: Vec<Vec<f64>>,
    #[serde(rename = "M")]
    m: Vec<Vec<f64>>,
    dtau_dq_free: Vec<Vec<f64>>,
    dtau_dv_free: Vec<Vec<f64>>,
    ddq: Vec<f64>,
    ddq_dq: Vec<Vec<f64>>,
    ddq_dv: Vec<Vec<f64>>,
    #[serde(rename = "Minv")]
    minv: Vec<Vec<f64>>,
    dg_dq: Vec<Vec<f64>>,
    dstatic_dq: Vec<Vec<f64>>,
}

fn force(row: &[f64; 6]) -> Force {
    Force::new(
        Vector3::new(row[0], row[1], row[2]),
        Vector3::new(row[3], row[4], row[5]),
    )
}

#[track_caller]
fn assert_matrix(what: &str, got: &Mat<f64>, want: &[Vec<f64>]) {
    assert_eq!(got.nrows(), want.len(), "{what}: rows");
    let got: Vec<f64> = (0..got.nrows())
        .flat_map(|r| (0..got.ncols()).map(move |c| got[(r, c)]))
        .collect();
    assert_close(what, &got, &common::nested(want), REL);
}

fn load(name: &str) -> (Fixture, Model) {
    let text = std::fs::read_to_string(common::fixture_path(&format!("{name}.json"))).unwrap();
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
    (fixture, model)
}

#[test]
fn derivatives_match_pinocchio() {
    for name in FIXTURES {
        let (fixture, model) = load(name);
        let mut data = Data::new(&model);
        for (k, s) in fixture.samples.iter().enumerate() {
            let at = |what: &str| format!("{name} sample {k}: {what}");
            let fext: Vec<Force> = s.fext.iter().map(force).collect();
            rnea_derivatives_with_forces(&model, &mut data, &s.q, &s.v, &s.a, &fext);
            assert_matrix(&at("∂τ/∂q with fext"), &data.dtau_dq, &s.dtau_dq);
            assert_matrix(&at("∂τ/∂v with fext"), &data.dtau_dv, &s.dtau_dv);
            assert_matrix(&at("∂τ/∂a = M"), &data.mass_matrix, &s.m);
            rnea_derivatives(&model, &mut data, &s.q, &s.v, &s.a);
            assert_matrix(&at("∂τ/∂q"), &data.dtau_dq, &s.dtau_dq_free);
            assert_matrix(&at("∂τ/∂v"), &data.dtau_dv, &s.dtau_dv_free);
            aba_derivatives_with_forces(&model, &mut data, &s.q, &s.v, &s.tau, &fext).unwrap();
            assert_close(&at("q̈"), &data.ddq, &s.ddq, REL);
            assert_matrix(&at("∂q̈/∂q with fext"), &data.ddq_dq, &s.ddq_dq);
            assert_matrix(&at("∂q̈/∂v with fext"), &data.ddq_dv, &s.ddq_dv);
            assert_matrix(&at("∂q̈/∂τ = M⁻¹"), &data.minv, &s.minv);
            gravity_derivatives(&model, &mut data, &s.q);
            assert_matrix(&at("∂g/∂q"), &data.dtau_dq, &s.dg_dq);
            static_torque_derivatives(&model, &mut data, &s.q, &fext);
            assert_matrix(&at("∂(g − Jᵀf)/∂q"), &data.dtau_dq, &s.dstatic_dq);
        }
    }
}
