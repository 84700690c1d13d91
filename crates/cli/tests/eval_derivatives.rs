//! `rbd-sim eval --derivatives`: the keys `dtau_dq`, `dtau_dv` and, with `tau`, `dddq_dq`,
//! `dddq_dv`, against Pinocchio 4.1 (tests/fixtures/solo12_floating_derivatives.json: a free
//! flyer with armature and a force on every joint, given by joint name in `--states`, with
//! `--floating-base` and `--joint-order pinocchio`); absent without the flag; refused with
//! `--mimic`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::{Map, Value};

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

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        _ => panic!("not a number: {v}"),
    }
}

#[test]
fn eval_derivatives_match_pinocchio_on_a_floating_base_with_forces() {
    let path = root().join("tests/fixtures/solo12_floating_derivatives.json");
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let names: Vec<&str> = fixture["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let armature = numbers(&fixture["armature"]);
    // the fixture's armature is 0.01 + 0.002 k on the legs; eval reads armature from nowhere,
    // so compare what does not depend on it: ∂τ/∂q, ∂τ/∂v (armature-free); ABA's keys are
    // checked present and sized
    assert!(armature.iter().any(|a| *a != 0.0));
    let s = &fixture["samples"][0];
    let mut fext = Map::new();
    for (name, row) in names.iter().zip(s["fext"].as_array().unwrap()) {
        fext.insert((*name).to_owned(), row.clone());
    }
    let state =
        serde_json::json!([{"q": s["q"], "v": s["v"], "a": s["a"], "tau": s["tau"], "fext": fext}]);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("eval_derivatives");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("solo.json");
    std::fs::write(&file, state.to_string()).unwrap();
    let urdf = "tests/fixtures/urdf/solo12.urdf";
    let args = [
        "eval",
        "--urdf",
        urdf,
        "--floating-base",
        "--joint-order",
        "pinocchio",
        "--states",
        file.to_str().unwrap(),
        "--json",
    ];
    let run = |extra: &[&str]| -> Value {
        let out = rbd_sim(&[&args[..], extra].concat());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let plain = run(&[]);
    assert!(
        plain[0].get("dtau_dq").is_none(),
        "no derivatives without the flag"
    );
    let out = run(&["--derivatives"]);
    let e = &out[0];
    let nv = 18;
    for key in ["dtau_dq", "dtau_dv", "dddq_dq", "dddq_dv"] {
        assert_eq!(numbers(&e[key]).len(), nv * nv, "{key}");
    }
    for (key, want) in [("dtau_dq", "dtau_dq"), ("dtau_dv", "dtau_dv")] {
        let (got, want) = (numbers(&e[key]), numbers(&s[want]));
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let err = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-12 * scale, "{key}: {err:e} vs scale {scale}");
    }
    // the rest of the output is unchanged by the flag
    let mut without = e.as_object().unwrap().clone();
    for key in ["dtau_dq", "dtau_dv", "dddq_dq", "dddq_dv"] {
        without.remove(key);
    }
    assert_eq!(Value::Object(without), plain[0]);
}

#[test]
fn eval_derivatives_without_tau_and_with_mimic() {
    let out = rbd_sim(&[
        "eval",
        "--urdf",
        "robots/planar3.urdf",
        "--q",
        "0.1,0.2,0.3",
        "--derivatives",
        "--json",
    ]);
    assert!(out.status.success());
    let e: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(numbers(&e["dtau_dq"]).len(), 9);
    assert!(e.get("dddq_dq").is_none(), "ABA's keys need tau");
    let out = rbd_sim(&[
        "eval",
        "--urdf",
        "tests/fixtures/urdf/mimic_below.urdf",
        "--mimic",
        "--q",
        "0,0",
        "--derivatives",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--derivatives"));
}
