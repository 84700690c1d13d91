//! M(q)⁻¹ by the O(n²) recursion (`rbd_core::minverse`): against Pinocchio 4.1's
//! `computeMinverse` (tests/fixtures/minv.json: fixed base with armature, UR5, Solo-12 with
//! armature and TALOS on floating bases), against CRBA on random chains and trees on fixed and
//! floating bases and with every joint kind (planar and floating joints anywhere), with armature
//! (M M⁻¹ = I to the round-off the product allows), symmetric, and refusing a singular M as ABA
//! does.

mod common;

use common::random_robot::{floating_model_and_state, mixed_model_and_state, model_and_state};
use common::*;
use proptest::prelude::*;
use rbd_core::{Data, DynamicsError, Model, crba, minverse};
use serde::Deserialize;

#[derive(Deserialize)]
struct MinvFixture {
    sources: Vec<MinvSource>,
}

#[derive(Deserialize)]
struct MinvSource {
    fixture: String,
    samples: Vec<MinvSample>,
}

#[derive(Deserialize)]
struct MinvSample {
    q: Vec<f64>,
    #[serde(rename = "Minv")]
    minv: Vec<Vec<f64>>,
}

#[test]
fn minverse_matches_pinocchio() {
    let path = fixture_path("minv.json");
    let text = std::fs::read_to_string(&path).expect("tests/fixtures/minv.json");
    let fixture: MinvFixture = serde_json::from_str(&text).expect("minv.json parses");
    assert_eq!(fixture.sources.len(), 4);
    for source in &fixture.sources {
        let reference = load_reference(&source.fixture);
        let model = reference_model(&reference);
        let mut data = Data::new(&model);
        assert!(!source.samples.is_empty());
        for (k, s) in source.samples.iter().enumerate() {
            let minv = minverse(&model, &mut data, &s.q).expect("M is regular");
            // relative to the largest entry: Pinocchio's own M⁻¹ M = I holds to ~1e-13
            assert_close(
                &format!("{} sample {k}: M⁻¹", source.fixture),
                &mat_rows(minv.as_ref()),
                &nested(&s.minv),
                1e-9,
            );
        }
    }
}

/// M M⁻¹ = I within the round-off of the product: n ε ‖M‖ ‖M⁻¹‖ (max norms) times a margin of
/// 1000 for the recursion's own error, and M⁻¹ exactly symmetric (the lower triangle is a copy).
fn check_inverse(model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    // a first call elsewhere: nothing of it may survive into the next
    let elsewhere: Vec<f64> = q.iter().map(|x| 0.5 - x).collect();
    let _ = minverse(model, &mut data, &elsewhere);
    let m = crba(model, &mut data, q).clone();
    let minv = minverse(model, &mut data, q).expect("M is regular").clone();
    let n = model.nv();
    let norm = |x: faer::MatRef<'_, f64>| mat_rows(x).iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let bound = 1e3 * n as f64 * f64::EPSILON * norm(m.as_ref()) * norm(minv.as_ref());
    let product = &m * &minv;
    for r in 0..n {
        for c in 0..n {
            let expected = if r == c { 1.0 } else { 0.0 };
            let error = (product[(r, c)] - expected).abs();
            assert!(
                error <= bound.max(1e-12),
                "{}: (M M⁻¹)[{r}, {c}] off by {error:e} (bound {bound:e})",
                model.name()
            );
        }
    }
    for r in 0..n {
        for c in 0..n {
            assert_eq!(minv[(r, c)], minv[(c, r)], "M⁻¹ symmetric at ({r}, {c})");
        }
    }
}

fn with_armature(mut model: Model) -> Model {
    let armature: Vec<f64> = (0..model.nv()).map(|k| 0.01 * (k % 3) as f64).collect();
    model.set_armature(&armature).unwrap();
    model
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn minverse_inverts_crba_on_random_trees((model, q, _v, _a) in model_and_state(1..10, true)) {
        check_inverse(&model, &q);
        check_inverse(&with_armature(model), &q);
    }

    #[test]
    fn minverse_inverts_crba_on_random_chains((model, q, _v, _a) in model_and_state(1..8, false)) {
        check_inverse(&model, &q);
    }

    #[test]
    fn minverse_inverts_crba_on_random_trees_of_every_joint_kind((model, q, _v, _a) in mixed_model_and_state(1..9, true)) {
        check_inverse(&model, &q);
        check_inverse(&with_armature(model), &q);
    }

    #[test]
    fn minverse_inverts_crba_on_random_floating_trees((model, q, _v, _a) in floating_model_and_state(1..8, true)) {
        check_inverse(&model, &q);
        check_inverse(&with_armature(model), &q);
    }
}

#[test]
fn minverse_inverts_crba_on_the_shipped_robots() {
    for file in ["planar3", "panda_arm", "iiwa", "ur5"] {
        let model = Model::from_urdf_file(robot_path(&format!("{file}.urdf"))).unwrap();
        let q: Vec<f64> = (0..model.nv())
            .map(|k| 0.4 * (k as f64 * 1.3).sin())
            .collect();
        check_inverse(&model, &q);
    }
}

#[test]
fn a_singular_mass_matrix_is_refused_naming_the_joint() {
    // link2 has mass but no rotational inertia, its centre of mass on j2's axis
    let text = r#"<robot name="r">
  <link name="base"/>
  <link name="link1"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0 0 0.3"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="link1"/><child link="link2"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;
    let model = Model::from_urdf_str(text).unwrap();
    let mut data = Data::new(&model);
    let e = minverse(&model, &mut data, &[0.3, -0.2]).unwrap_err();
    assert!(
        matches!(&e, DynamicsError::NoInertia { joint, .. } if joint == "j2"),
        "{e}"
    );
}
