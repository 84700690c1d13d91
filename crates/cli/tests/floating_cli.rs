//! `rbd-sim eval|info --floating-base`: the free-flyer layout on the command line, against
//! Pinocchio 4.1 on the quadruped (tests/fixtures/solo12_floating.json).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rbd_sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rbd-sim"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("rbd-sim runs")
}

fn list(x: &[f64]) -> String {
    x.iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not a number: {v}"),
    }
}

fn close(what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    let scale = theirs.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (a, b) in ours.iter().zip(theirs) {
        assert!((a - b).abs() <= 1e-9 * scale, "{what}: {a} vs {b}");
    }
}

#[test]
fn eval_with_a_floating_base_matches_pinocchio() {
    let text = std::fs::read_to_string(root().join("tests/fixtures/solo12_floating.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let frame = reference["ee_frame"].as_str().unwrap();
    // the fixture's gravity and joint order are the defaults: the file order is Pinocchio's here
    for s in reference["samples"].as_array().unwrap()[..3].iter() {
        let get = |key: &str| numbers(&s[key]);
        let out = rbd_sim(&[
            "eval",
            "--urdf",
            "tests/fixtures/urdf/solo12.urdf",
            "--floating-base",
            "--q",
            &list(&get("q")),
            "--v",
            &list(&get("v")),
            "--a",
            &list(&get("a")),
            "--tau",
            &list(&get("tau_test")),
            "--frame",
            frame,
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let e: Value = serde_json::from_slice(&out.stdout).unwrap();
        close("tau", &numbers(&e["tau"]), &get("tau"));
        close("M", &numbers(&e["mass_matrix"]), &get("M"));
        close("nle", &numbers(&e["nonlinear_effects"]), &get("nle"));
        close("ddq", &numbers(&e["ddq"]), &get("ddq_aba"));
        close("J", &numbers(&e["jacobian"]), &get("J_lwa"));
        close("J̇q̇", &numbers(&e["jdot_qdot"]), &get("dJv_lwa"));
        close(
            "translation",
            &numbers(&e["translation"]),
            &get("ee_translation"),
        );
    }
}

#[test]
fn info_shows_the_root_joint_and_both_sizes() {
    let out = rbd_sim(&[
        "info",
        "--urdf",
        "robots/talos_reduced.urdf",
        "--floating-base",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let info: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (info["nq"].as_u64(), info["dof"].as_u64()),
        (Some(39), Some(38))
    );
    assert_eq!(info["joints"][0]["name"], "root_joint");
    assert_eq!(info["joints"][0]["type"], "floating");
    let fixed = rbd_sim(&["info", "--urdf", "robots/talos_reduced.urdf", "--json"]);
    let fixed: Value = serde_json::from_slice(&fixed.stdout).unwrap();
    assert_eq!(
        (fixed["nq"].as_u64(), fixed["dof"].as_u64()),
        (Some(32), Some(32))
    );
}

#[test]
fn a_fixed_base_length_q_is_refused_in_one_line() {
    let out = rbd_sim(&[
        "eval",
        "--urdf",
        "robots/solo12.urdf",
        "--floating-base",
        "--q",
        "0,0,0",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("--q: expected 19 values") && err.contains("quaternion"),
        "{err}"
    );
    let zero_quat = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
    let out = rbd_sim(&[
        "eval",
        "--urdf",
        "robots/solo12.urdf",
        "--floating-base",
        "--q",
        zero_quat,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("root_joint") && err.contains("zero"),
        "{err}"
    );
}

/// A scenario whose URDF has a `floating` root joint is refused in one line naming the URDF:
/// scenarios drive fixed-base robots.
#[test]
fn a_scenario_on_a_floating_base_is_refused_in_one_line() {
    let dir = std::env::temp_dir().join(format!("rbd-sim-floating-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("robots/solo12.urdf")).unwrap();
    let floating = text.replacen(
        "<link name=\"base_link\">",
        "<link name=\"world\"/><joint name=\"base_free\" type=\"floating\"><parent link=\"world\"/>\
         <child link=\"base_link\"/></joint><link name=\"base_link\">",
        1,
    );
    std::fs::write(dir.join("solo_floating.urdf"), floating).unwrap();
    let scenario = r#"{"name": "solo", "urdf": "solo_floating.urdf", "tip_frame": "FL_FOOT",
        "task": "position", "trajectory": {"type": "quintic-line", "end": [0.2, 0.1, 0.0], "duration": 0.1},
        "gains": {"kp": 100, "kv": 20}, "methods": ["minimum-norm"]}"#;
    let path = dir.join("solo.json");
    std::fs::write(&path, scenario).unwrap();
    let out = rbd_sim(&[
        "run",
        "--scenario",
        path.to_str().unwrap(),
        "--method",
        "minimum-norm",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("solo_floating.urdf") && err.contains("floating"),
        "{err}"
    );
}

/// `rbd-sim info|eval` on URDF planar joints and floating joints below links: the kinds listed,
/// q sized by nq, and eval against Pinocchio 4.1 (tests/fixtures/arm_floating_body.json and
/// planar_base_arm.json: three frames each).
#[test]
fn eval_with_joint_blocks_matches_pinocchio() {
    for name in ["planar_base_arm", "arm_floating_body"] {
        let text =
            std::fs::read_to_string(root().join(format!("tests/fixtures/{name}.json"))).unwrap();
        let reference: Value = serde_json::from_str(&text).unwrap();
        let urdf = format!(
            "tests/fixtures/urdf/{}",
            reference["urdf"].as_str().unwrap()
        );
        let info = rbd_sim(&["info", "--urdf", &urdf]);
        assert!(info.status.success());
        let listing = String::from_utf8_lossy(&info.stdout);
        assert!(listing.contains("planar"), "{listing}");
        for s in reference["samples"].as_array().unwrap()[..2].iter() {
            let get = |key: &str| numbers(&s[key]);
            for frame in reference["frames"].as_array().unwrap() {
                let frame = frame.as_str().unwrap();
                let out = rbd_sim(&[
                    "eval",
                    "--urdf",
                    &urdf,
                    "--q",
                    &list(&get("q")),
                    "--v",
                    &list(&get("v")),
                    "--a",
                    &list(&get("a")),
                    "--tau",
                    &list(&get("tau_test")),
                    "--frame",
                    frame,
                    "--json",
                ]);
                assert!(
                    out.status.success(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
                let e: Value = serde_json::from_slice(&out.stdout).unwrap();
                let want = &s["frames"][frame];
                close("tau", &numbers(&e["tau"]), &get("tau"));
                close("M", &numbers(&e["mass_matrix"]), &get("M"));
                close("nle", &numbers(&e["nonlinear_effects"]), &get("nle"));
                close("g", &numbers(&e["gravity_torque"]), &get("g"));
                close("ddq", &numbers(&e["ddq"]), &get("ddq_aba"));
                close("J", &numbers(&e["jacobian"]), &numbers(&want["J_lwa"]));
                close("J̇q̇", &numbers(&e["jdot_qdot"]), &numbers(&want["dJv_lwa"]));
                close(
                    "p",
                    &numbers(&e["translation"]),
                    &numbers(&want["translation"]),
                );
            }
        }
        // q has nq entries: one per coordinate, the error says which
        let short = rbd_sim(&["eval", "--urdf", &urdf, "--q", "0,0,0"]);
        assert!(!short.status.success());
        let err = String::from_utf8_lossy(&short.stderr);
        assert!(err.contains("x, y, cos θ, sin θ of planar"), "{err}");
    }
}

/// A scenario on a robot with a planar joint runs (`rbd-sim run`, its CSV named per
/// coordinate); one with a `floating` joint below a link is refused in one line naming the URDF
/// and the joint, before anything indexes q by joint.
#[test]
fn a_planar_scenario_runs_and_a_floating_joint_below_a_link_is_refused_in_one_line() {
    let dir = std::env::temp_dir().join(format!("rbd-sim-planar-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run = |urdf: &str, tip: &str, name: &str| {
        let urdf = root().join("tests/fixtures/urdf").join(urdf);
        let scenario = format!(
            r#"{{"name": "{name}", "urdf": "{}", "tip_frame": "{tip}", "task": "position",
            "trajectory": {{"type": "bang-bang-line", "end": [0.9, 0.2, 0.7], "duration": 0.1}},
            "gains": {{"kp": 100, "kv": 20}}, "methods": ["minimum-norm"]}}"#,
            urdf.display()
        );
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, scenario).unwrap();
        rbd_sim(&[
            "run",
            "--scenario",
            path.to_str().unwrap(),
            "--method",
            "minimum-norm",
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
    };
    let planar = run("planar_base_arm.urdf", "tool", "planar");
    assert!(
        planar.status.success(),
        "{}",
        String::from_utf8_lossy(&planar.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("out/planar/minimum-norm.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with(
            "t,q_base_planar_x,q_base_planar_y,q_base_planar_cos,q_base_planar_sin,q_arm_yaw,"
        ) && header.contains(",v_base_planar_theta,")
            && header.contains(",tau_base_planar_theta,"),
        "{header}"
    );
    let floating = run("arm_floating_body.urdf", "hand", "floating");
    assert!(!floating.status.success());
    let err = String::from_utf8_lossy(&floating.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("arm_floating_body.urdf") && err.contains("'object_free' is floating"),
        "{err}"
    );
}
