//! `rbd-sim info|eval|bench --mimic`: reduced coordinates against Pinocchio 4.1's `mimic=True`
//! model of the Panda gripper (tests/fixtures/panda_mimic.json, as tests/mimic.rs compares it),
//! byte-identical output to the flag's absence on a model without tags, and the one-line errors of a
//! mimic cycle and a type mismatch naming the joints.

mod common;

use common::{fails_with, out_dir, rbd_sim, root, stdout_json, stdout_text};
use serde_json::{Value, json};

const PANDA: &str = "tests/fixtures/urdf/panda.urdf";
const REL: f64 = 1e-9;

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not a number: {v}"),
    }
}

/// As tests/common's assert_close: |a − b| ≤ rel · max(1, |b|) elementwise.
fn close(what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (a - b).abs() <= REL * b.abs().max(1.0),
            "{what}[{i}]: {a} vs {b}"
        );
    }
}

fn reference() -> Value {
    let text = std::fs::read_to_string(root().join("tests/fixtures/panda_mimic.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn write(dir: &str, name: &str, text: &str) -> String {
    let path = std::path::Path::new(dir).join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn eval_mimic_matches_pinocchio_on_the_panda_gripper() {
    let reference = reference();
    let samples = reference["samples"].as_array().unwrap();
    let states: Vec<Value> = samples
        .iter()
        .map(|s| json!({"q": s["q"], "v": s["v"], "a": s["a"], "tau": s["tau_test"]}))
        .collect();
    let dir = out_dir("eval_mimic");
    let file = write(&dir, "states.json", &Value::Array(states).to_string());
    let out = stdout_json(&rbd_sim(&[
        "eval",
        "--urdf",
        PANDA,
        "--joint-order",
        "pinocchio",
        "--mimic",
        "--frame",
        "panda_hand_tcp",
        "--states",
        &file,
        "--json",
    ]));
    let out = out.as_array().unwrap();
    assert_eq!(out.len(), samples.len());
    let names: Vec<Value> = reference["joint_names"].as_array().unwrap()[..8].to_vec();
    for (k, (e, s)) in out.iter().zip(samples).enumerate() {
        let at = |what: &str| format!("sample {k}: {what}");
        assert_eq!(e["joint_names"].as_array().unwrap(), &names);
        close(&at("tau"), &numbers(&e["tau"]), &numbers(&s["tau"]));
        close(
            &at("nle"),
            &numbers(&e["nonlinear_effects"]),
            &numbers(&s["nle"]),
        );
        close(&at("g"), &numbers(&e["gravity_torque"]), &numbers(&s["g"]));
        close(&at("M"), &numbers(&e["mass_matrix"]), &numbers(&s["M"]));
        close(&at("ddq"), &numbers(&e["ddq"]), &numbers(&s["ddq_aba"]));
        close(
            &at("rotation"),
            &numbers(&e["rotation"]),
            &numbers(&s["ee_rotation"]),
        );
        close(
            &at("translation"),
            &numbers(&e["translation"]),
            &numbers(&s["ee_translation"]),
        );
        close(&at("J"), &numbers(&e["jacobian"]), &numbers(&s["J_lwa"]));
        close(
            &at("J̇q̇"),
            &numbers(&e["jdot_qdot"]),
            &numbers(&s["dJv_lwa"]),
        );
    }
}

#[test]
fn eval_mimic_text_names_the_reduced_joints_and_refuses_what_it_cannot_reduce() {
    let q = "0,0,0,-1.5,0,1.5,0,0.02";
    let text = stdout_text(&rbd_sim(&["eval", "--urdf", PANDA, "--mimic", "--q", q]));
    let first = text.lines().next().unwrap();
    assert!(first.starts_with("panda (8 DOF)"), "{first}");
    assert!(first.ends_with("panda_finger_joint1"), "{first}");
    fails_with(
        &[
            "eval",
            "--urdf",
            PANDA,
            "--mimic",
            "--q",
            "0,0,0,-1.5,0,1.5,0,0.02,0.02",
        ],
        "error: --q: expected 8 values (--mimic: the independent joints panda_joint1, \
         panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7, \
         panda_finger_joint1), found 9",
    );
    fails_with(
        &[
            "eval", "--urdf", PANDA, "--mimic", "--q", q, "--with", "com",
        ],
        &format!(
            "error: {PANDA}: --with is not available with --mimic (the reduced com, centroidal, \
             regressor and minv are not implemented)"
        ),
    );
    let dir = out_dir("eval_mimic_fext");
    let file = write(
        &dir,
        "fext.json",
        r#"[{"q": [0,0,0,-1.5,0,1.5,0,0.02], "fext": {"panda_joint7": [1,0,0,0,0,0]}}]"#,
    );
    fails_with(
        &["eval", "--urdf", PANDA, "--mimic", "--states", &file],
        "error: state 0: `fext`: external forces are not available with --mimic",
    );
}

#[test]
fn without_mimic_tags_mimic_changes_nothing() {
    let arm = "tests/fixtures/urdf/panda_arm.urdf";
    let q = "0.1,-0.4,0.3,-1.7,0.2,1.4,0.5";
    let v = "0.3,0.1,-0.2,0.4,0.5,-0.6,0.7";
    let base = [
        "eval", "--urdf", arm, "--q", q, "--v", v, "--tau", v, "--json",
    ];
    let plain = rbd_sim(&base);
    let with: Vec<&str> = base.iter().copied().chain(["--mimic"]).collect();
    let mimic = rbd_sim(&with);
    assert!(plain.status.success() && mimic.status.success());
    assert_eq!(
        plain.stdout, mimic.stdout,
        "eval --mimic on a model without tags"
    );
    let info = stdout_text(&rbd_sim(&["info", "--urdf", arm, "--mimic"]));
    assert!(
        info.contains("mimic: no joint has a <mimic> tag (the model is unchanged)"),
        "{info}"
    );
}

#[test]
fn info_mimic_lists_the_reduced_joints_and_the_followers() {
    let out = stdout_json(&rbd_sim(&["info", "--urdf", PANDA, "--mimic", "--json"]));
    assert_eq!(out["dof"], 8);
    assert_eq!(out["nq"], 8);
    let reduction = &out["mimic"];
    assert_eq!(reduction["independent_joints"].as_array().unwrap().len(), 8);
    assert_eq!(
        reduction["followers"],
        json!([{"joint": "panda_finger_joint2", "source": "panda_finger_joint1",
                "multiplier": 1.0, "offset": 0.0}])
    );
    // the warning that each mimicking joint stays a DOF is not shown under --mimic
    let warnings = out["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .all(|w| !w.as_str().unwrap().contains("<mimic>")),
        "{warnings:?}"
    );
    let plain = stdout_json(&rbd_sim(&["info", "--urdf", PANDA, "--json"]));
    assert_eq!(plain["dof"], 9);
    assert!(plain.get("mimic").is_none());
    let text = stdout_text(&rbd_sim(&["info", "--urdf", PANDA, "--mimic"]));
    assert!(
        text.contains(
            "  panda_finger_joint2 follows panda_finger_joint1: q = 1 · q_panda_finger_joint1 + 0"
        ),
        "{text}"
    );
}

/// Two links on a chain of `continuous` joints ja, jb; `jb_extra` goes into jb's element.
fn two_joints(dir: &str, name: &str, ja: &str, jb_kind: &str, jb: &str) -> String {
    let link = |n: &str| {
        format!(
            "<link name=\"{n}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" \
             ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        )
    };
    let text = format!(
        "<robot name=\"r\"><link name=\"base\"/>{}{}\
         <joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/>{ja}</joint>\
         <joint name=\"jb\" type=\"{jb_kind}\"><parent link=\"a\"/><child link=\"b\"/>\
         <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>{jb}</joint></robot>",
        link("a"),
        link("b")
    );
    write(dir, name, &text)
}

#[test]
fn mimic_cycles_and_type_mismatches_are_one_line_naming_the_joints() {
    let dir = out_dir("mimic_errors");
    let cycle = two_joints(
        &dir,
        "cycle.urdf",
        "<mimic joint=\"jb\"/>",
        "continuous",
        "<mimic joint=\"ja\"/>",
    );
    let mismatch = two_joints(
        &dir,
        "mismatch.urdf",
        "",
        "prismatic",
        "<mimic joint=\"ja\"/>",
    );
    let cycle_error = format!("error: {cycle}: --mimic: mimic joints form a cycle: ja → jb → ja");
    let mismatch_error = format!(
        "error: {mismatch}: --mimic: joint 'jb' (prismatic) mimics joint 'ja' of another type \
         (continuous); a mimic joint must have its source's type"
    );
    for (urdf, expected) in [(&cycle, &cycle_error), (&mismatch, &mismatch_error)] {
        for args in [
            vec!["info", "--urdf", urdf, "--mimic"],
            vec!["eval", "--urdf", urdf, "--mimic", "--q", "0"],
            vec!["bench", "--urdf", urdf, "--mimic"],
        ] {
            let out = rbd_sim(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{args:?}");
            // the loader's warnings may come first; the error is the last line, alone
            assert_eq!(stderr.lines().last(), Some(expected.as_str()), "{args:?}");
            assert!(!stderr.contains("panicked"));
        }
    }
}

#[test]
fn bench_mimic_times_the_reduced_algorithms_without_allocating() {
    let out = stdout_json(&rbd_sim(&["bench", "--urdf", PANDA, "--mimic", "--json"]));
    assert_eq!(out["dof"], 8);
    let results = out["results"].as_object().unwrap();
    for key in ["rnea", "crba", "aba", "nle", "jacobian", "jdot_qdot"] {
        assert!(results[key].as_f64().unwrap() > 0.0, "{key}");
        assert_eq!(out["allocations"][key], 0, "{key} allocates");
    }
}
