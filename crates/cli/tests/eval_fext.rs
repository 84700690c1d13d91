//! `rbd-sim eval --states` with `"fext"`: external forces by joint name, against Pinocchio 4.1
//! (tests/fixtures/panda_arm_fext.json), a free flyer's `root_joint` force against the identity
//! τ_fext = τ − [f; 0], the one-line errors naming the key, and `bench`'s rows with forces.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Value, json};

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

/// Writes `states` to a file of its own under the target directory and returns its path.
fn states_file(name: &str, states: &Value) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("eval_fext");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, states.to_string()).unwrap();
    path.to_str().unwrap().to_owned()
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not a number: {v}"),
    }
}

fn close(what: &str, ours: &[f64], theirs: &[f64], rel: f64) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    let scale = theirs.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (a, b) in ours.iter().zip(theirs) {
        assert!((a - b).abs() <= rel * scale, "{what}: {a} vs {b}");
    }
}

fn eval_json(args: &[&str]) -> Value {
    let out = rbd_sim(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn eval_with_external_forces_matches_pinocchio() {
    let text = std::fs::read_to_string(root().join("tests/fixtures/panda_arm_fext.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let names: Vec<&str> = reference["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let samples = reference["samples"].as_array().unwrap();
    let states: Vec<Value> = samples
        .iter()
        .map(|s| {
            let fext: serde_json::Map<String, Value> = names
                .iter()
                .zip(s["fext"].as_array().unwrap())
                .map(|(n, f)| (n.to_string(), f.clone()))
                .collect();
            json!({"q": s["q"], "v": s["v"], "a": s["a"], "tau": s["tau_test"], "fext": fext})
        })
        .collect();
    let path = states_file("panda_arm", &Value::Array(states));
    let out = eval_json(&[
        "eval",
        "--urdf",
        "tests/fixtures/urdf/panda_arm.urdf",
        "--joint-order",
        "pinocchio",
        "--states",
        &path,
        "--json",
    ]);
    for (e, s) in out.as_array().unwrap().iter().zip(samples) {
        close("tau", &numbers(&e["tau"]), &numbers(&s["tau_fext"]), 1e-12);
        let nle = numbers(&e["nonlinear_effects"]);
        close("nle", &nle, &numbers(&s["nle_fext"]), 1e-12);
        close("ddq", &numbers(&e["ddq"]), &numbers(&s["ddq_fext"]), 1e-12);
        // τ = M a + N holds with the forces in N
        let m = numbers(&e["mass_matrix"]);
        let a = numbers(&s["a"]);
        let n = a.len();
        let ma_n: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * a[j]).sum::<f64>() + nle[i])
            .collect();
        close("M a + N", &numbers(&e["tau"]), &ma_n, 1e-12);
    }
}

#[test]
fn a_free_flyer_takes_its_force_by_the_name_root_joint() {
    // S = I₆ in the base frame, so a force on the base takes itself off the base's six torques
    let q = json!([
        0.1, -0.2, 0.3, 0.2, -0.1, 0.3, 0.9, 0.1, 0.2, -0.3, 0.4, 0.1, -0.2, 0.3, 0.2, -0.1, 0.3,
        0.5, -0.4
    ]);
    let v: Vec<f64> = (0..18).map(|i| 0.3 - 0.05 * i as f64).collect();
    let f = [3.0, -4.0, 5.0, 0.5, -0.25, 1.0];
    let states = json!([{"q": q, "v": v}, {"q": q, "v": v, "fext": {"root_joint": f}}]);
    let path = states_file("solo12", &states);
    let out = eval_json(&[
        "eval",
        "--urdf",
        "robots/solo12.urdf",
        "--floating-base",
        "--states",
        &path,
        "--json",
    ]);
    let (without, with) = (numbers(&out[0]["tau"]), numbers(&out[1]["tau"]));
    let expected: Vec<f64> = without
        .iter()
        .enumerate()
        .map(|(i, t)| if i < 6 { t - f[i] } else { *t })
        .collect();
    close("tau with a base force", &with, &expected, 1e-13);
}

#[test]
fn bad_forces_are_refused_in_one_line_naming_the_key() {
    let planar = |name: &str, fext: Value| {
        let path = states_file(
            name,
            &json!([{"q": [0, 0, 0]}, {"q": [0, 1, 0], "fext": fext}]),
        );
        let out = rbd_sim(&["eval", "--urdf", "robots/planar3.urdf", "--states", &path]);
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).trim_end().to_owned()
    };
    assert_eq!(
        planar("unknown", json!({"hand": [1, 2, 3, 4, 5, 6]})),
        "error: state 1: `fext`: no joint named 'hand' (joints: joint1, joint2, joint3)"
    );
    assert_eq!(
        planar("short", json!({"joint2": [1, 2, 3]})),
        "error: state 1: `fext`: 'joint2': expected 6 numbers [fx, fy, fz, nx, ny, nz], found 3"
    );
    // JSON has no infinity: an overflowing number is refused where it is read, by position
    let path = states_file("infinite", &json!(null));
    std::fs::write(
        &path,
        r#"[{"q": [0, 0, 0], "fext": {"joint1": [1e999, 0, 0, 0, 0, 0]}}]"#,
    )
    .unwrap();
    let out = rbd_sim(&["eval", "--urdf", "robots/planar3.urdf", "--states", &path]);
    assert!(!out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim_end(),
        format!(
            "error: {path}: expected a JSON array of {{\"q\", \"v\", \"a\", \"tau\", \"fext\"}} objects: number out of range at line 1 column 43"
        )
    );
}

#[test]
fn bench_times_rnea_and_aba_with_forces_without_allocating() {
    let report = eval_json(&["bench", "--urdf", "robots/planar3.urdf", "--json"]);
    for key in ["rnea_fext", "aba_fext"] {
        assert!(report["results"][key].as_f64().unwrap() > 0.0, "{key}");
        assert_eq!(report["allocations"][key], 0, "{key}");
    }
}
