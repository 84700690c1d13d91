//! Sibling joint order: file order by default, Pinocchio's (siblings by joint name) with
//! `LoadOptions::with_joint_order(JointOrder::Pinocchio)`. Checked against the Pinocchio 4.1
//! fixtures on a copy of the Panda whose two finger joints come in the file in the order
//! opposite to their names, and on a tree whose sibling names run against the file order.

mod common;

use common::*;
use rbd_core::urdf::{JointOrder, LoadOptions};
use rbd_core::{Data, Model, aba, crba, forward_kinematics, frame_placement, rnea};

const REL: f64 = 1e-9;

fn pinocchio_order() -> LoadOptions {
    LoadOptions::default().with_joint_order(JointOrder::Pinocchio)
}

/// The element `<joint name="name" …>…</joint>` of `text`, as a byte range.
fn joint_span(text: &str, name: &str) -> std::ops::Range<usize> {
    let start = text
        .find(&format!("<joint name=\"{name}\""))
        .unwrap_or_else(|| panic!("joint {name} in the file"));
    let end = start + text[start..].find("</joint>").expect("end tag") + "</joint>".len();
    start..end
}

/// The Panda fixture with `panda_finger_joint2` written before `panda_finger_joint1`.
fn panda_with_fingers_swapped() -> String {
    let text = std::fs::read_to_string(fixture_path("urdf/panda.urdf")).expect("fixture");
    let (one, two) = (
        joint_span(&text, "panda_finger_joint1"),
        joint_span(&text, "panda_finger_joint2"),
    );
    assert!(one.end <= two.start, "joint1 comes first in the fixture");
    format!(
        "{}{}{}{}{}",
        &text[..one.start],
        &text[two.clone()],
        &text[one.end..two.start],
        &text[one.clone()],
        &text[two.end..]
    )
}

#[test]
fn pinocchio_order_gives_the_fixture_order_of_every_fixture() {
    for name in REFERENCES {
        let reference = load_reference(name);
        let path = fixture_path(&format!("urdf/{}", reference.urdf));
        let model = Model::from_urdf_file_with(
            &path,
            pinocchio_order().with_floating_base(reference.floating_base),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let names: Vec<&str> = model.joint_names().collect();
        assert_eq!(names, reference.joint_names, "{name}");
    }
}

#[test]
fn file_order_stays_the_default() {
    let text = panda_with_fingers_swapped();
    let default = Model::from_urdf_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let explicit =
        Model::from_urdf_str_with(&text, LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = default.joint_names().collect();
    assert_eq!(names[7..], ["panda_finger_joint2", "panda_finger_joint1"]);
    assert!(default.joint_names().eq(explicit.joint_names()));
}

#[test]
fn a_file_with_siblings_reordered_matches_pinocchio_in_its_order() {
    let reference = load_reference("panda.json");
    let mut model = Model::from_urdf_str_with(&panda_with_fingers_swapped(), pinocchio_order())
        .unwrap_or_else(|e| panic!("{e}"));
    model.set_gravity(reference.gravity.into());
    let names: Vec<&str> = model.joint_names().collect();
    assert_eq!(names, reference.joint_names);
    let mut data = Data::new(&model);
    let ee = model.frame_index(&reference.ee_frame).expect("ee frame");
    for (k, s) in reference.samples.iter().enumerate() {
        let at = |what: &str| format!("sample {k}: {what}");
        assert_close(
            &at("rnea"),
            rnea(&model, &mut data, &s.q, &s.v, &s.a),
            &s.tau,
            REL,
        );
        let m = mat_rows(crba(&model, &mut data, &s.q).as_ref());
        assert_close(&at("crba"), &m, &nested(&s.m), REL);
        assert_close(
            &at("aba"),
            aba(&model, &mut data, &s.q, &s.v, &s.tau_test).expect("M is SPD"),
            &s.ddq_aba,
            REL,
        );
        forward_kinematics(&model, &mut data, &s.q);
        let pose = frame_placement(&model, &data, ee);
        assert_close(
            &at("ee translation"),
            pose.translation.as_slice(),
            &s.ee_translation,
            REL,
        );
    }
}

#[test]
fn siblings_go_by_name_depth_first_through_fixed_joints() {
    // base has the children c, a, aa_fixed, b in that file order; each moving one has a joint
    // below it, and the fixed one leads to the moving joint z.
    let mut text = String::from("<robot name='tree'><link name='base'/>");
    let mut joint = |name: &str, kind: &str, parent: &str, child: &str| {
        text.push_str(&format!(
            "<link name='{child}'><inertial><mass value='1'/>\
             <inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\
             <joint name='{name}' type='{kind}'><parent link='{parent}'/><child link='{child}'/>\
             <origin xyz='0.1 0 0'/></joint>"
        ));
    };
    for name in ["c", "a", "b"] {
        joint(name, "continuous", "base", &format!("l_{name}"));
        joint(
            &format!("{name}1"),
            "continuous",
            &format!("l_{name}"),
            &format!("l_{name}1"),
        );
    }
    joint("aa_fixed", "fixed", "base", "l_aa");
    joint("z", "continuous", "l_aa", "l_z");
    text.push_str("</robot>");
    let file = Model::from_urdf_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let pinocchio =
        Model::from_urdf_str_with(&text, pinocchio_order()).unwrap_or_else(|e| panic!("{e}"));
    let names = |m: &Model| m.joint_names().map(str::to_owned).collect::<Vec<_>>();
    assert_eq!(names(&file), ["c", "c1", "a", "a1", "b", "b1", "z"]);
    assert_eq!(names(&pinocchio), ["a", "a1", "z", "b", "b1", "c", "c1"]);
    // the same robot either way: the same total mass and the same M up to the permutation
    let q = [0.3, -0.2, 0.5, 1.1, -0.7, 0.4, 0.9];
    let index = |m: &Model, name: &str| m.joint_index(name).expect("joint");
    let q_pinocchio: Vec<f64> = names(&pinocchio)
        .iter()
        .map(|n| q[index(&file, n)])
        .collect();
    let m_file = crba(&file, &mut Data::new(&file), &q).to_owned();
    let m_pin = crba(&pinocchio, &mut Data::new(&pinocchio), &q_pinocchio).to_owned();
    for a in names(&file) {
        for b in names(&file) {
            let (i, j) = (index(&file, &a), index(&file, &b));
            let (k, l) = (index(&pinocchio, &a), index(&pinocchio, &b));
            assert!(
                (m_file[(i, j)] - m_pin[(k, l)]).abs() < 1e-12,
                "M[{a}, {b}]"
            );
        }
    }
}
