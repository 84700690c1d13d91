//! `rbd-sim eval --with LIST`: the centre of mass, centroidal momentum and regressor keys,
//! against Pinocchio 4.1 (tests/fixtures/*_centroidal.json) on a fixed and a floating base, in
//! text, JSON and batches; the output without `--with` unchanged by it; unknown names refused.

mod common;

use common::{rbd_sim, root, stdout_json, stdout_text};
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let text = std::fs::read_to_string(root().join("tests/fixtures").join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// A JSON vector as the flag's comma-separated text (shortest round-trip form).
fn join(v: &Value) -> String {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:e}", x.as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Every number of a JSON vector or matrix, row by row.
fn flat(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .flat_map(|x| match x {
            Value::Array(row) => row.iter().map(|y| y.as_f64().unwrap()).collect(),
            _ => vec![x.as_f64().unwrap()],
        })
        .collect()
}

#[track_caller]
fn close(got: &Value, want: &Value, what: &str) {
    let (g, w) = (flat(got), flat(want));
    assert_eq!(g.len(), w.len(), "{what}: length");
    let scale = w.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = g
        .iter()
        .zip(&w)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(err <= 1e-12 * scale, "{what}: error {err:e}");
}

/// The eval arguments of one fixture sample (its URDF, base and joint order).
fn sample_args(fixture: &Value, sample: &Value) -> Vec<String> {
    let mut args: Vec<String> = [
        "eval",
        "--urdf",
        &format!("tests/fixtures/urdf/{}", fixture["urdf"].as_str().unwrap()),
        "--joint-order",
        "pinocchio",
        "--q",
        &join(&sample["q"]),
        "--v",
        &join(&sample["v"]),
        "--a",
        &join(&sample["a"]),
    ]
    .map(str::to_owned)
    .to_vec();
    if fixture["floating_base"].as_bool().unwrap() {
        args.push("--floating-base".into());
    }
    args
}

#[test]
fn with_com_centroidal_regressor_matches_pinocchio() {
    for (name, with_regressor) in [
        ("panda_arm_centroidal.json", true),
        ("iiwa_centroidal.json", true),
        // Solo-12's leg axes are not z: its regressor columns are in rbd's body frames, not
        // Pinocchio's (tests/centroidal.rs maps them)
        ("solo12_floating_centroidal.json", false),
    ] {
        let fixture = fixture(name);
        let sample = &fixture["samples"][1];
        let mut args = sample_args(&fixture, sample);
        let with = if with_regressor {
            "com,centroidal,regressor"
        } else {
            "centroidal,com"
        };
        args.extend(["--with".into(), with.into(), "--json".into()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let result = stdout_json(&rbd_sim(&args));
        close(&result["com"], &sample["com"], "com");
        close(&result["com_velocity"], &sample["vcom"], "com_velocity");
        close(
            &result["com_acceleration"],
            &sample["acom"],
            "com_acceleration",
        );
        close(&result["com_jacobian"], &sample["Jcom"], "com_jacobian");
        close(&result["centroidal_momentum"], &sample["hg"], "hg");
        close(&result["centroidal_momentum_matrix"], &sample["Ag"], "Ag");
        close(
            &result["centroidal_momentum_matrix_dot"],
            &sample["dAg"],
            "dAg",
        );
        if with_regressor {
            close(&result["regressor"], &sample["Y"], "regressor");
        } else {
            assert!(
                result.get("regressor").is_none(),
                "{name}: regressor not asked for"
            );
        }
    }
}

/// `--with minv` against Pinocchio's `computeMinverse` (tests/fixtures/minv.json) on the UR5
/// (fixed base) and TALOS (floating base, 38 DOF), and refused naming the joint where M is
/// singular.
#[test]
fn with_minv_matches_pinocchio() {
    let minv = fixture("minv.json");
    for (source, urdf, floating) in [
        ("ur5.json", "ur5.urdf", false),
        ("talos_floating.json", "talos_reduced.urdf", true),
    ] {
        let entry = minv["sources"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["fixture"] == source)
            .unwrap();
        let sample = &entry["samples"][0];
        let urdf = format!("tests/fixtures/urdf/{urdf}");
        let q = join(&sample["q"]);
        let mut args = vec![
            "eval",
            "--urdf",
            &urdf,
            "--joint-order",
            "pinocchio",
            "--q",
            &q,
            "--with",
            "minv",
            "--json",
        ];
        if floating {
            args.push("--floating-base");
        }
        let result = stdout_json(&rbd_sim(&args));
        close(&result["minv"], &sample["Minv"], source);
    }
    // link2 has no inertia: M is singular at every q (the loader warns, eval's M⁻¹ refuses)
    let out = rbd_sim(&[
        "eval",
        "--urdf",
        "tests/urdf-malformed/massless-leaf.urdf",
        "--q",
        "0.3,-0.2",
        "--with",
        "minv",
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(errors[0].contains("--with minv: joint 'j2'"), "{stderr}");
}

/// `--with` adds keys and changes nothing else: JSON and text, one state and a batch.
#[test]
fn with_adds_keys_and_keeps_the_rest() {
    let base = [
        "eval",
        "--urdf",
        "robots/panda_arm.urdf",
        "--q",
        "0.1,-0.3,0.2,-1.5,0.1,1.2,0.4",
        "--v",
        "0.3,-0.2,0.1,0.5,-0.4,0.2,0.1",
        "--a",
        "1,0,-1,0.5,0,0.2,-0.3",
    ];
    let plain = stdout_json(&rbd_sim(&[&base[..], &["--json"]].concat()));
    let with = stdout_json(&rbd_sim(
        &[
            &base[..],
            &["--json", "--with", "regressor,com,centroidal,com"],
        ]
        .concat(),
    ));
    let (plain, with) = (plain.as_object().unwrap(), with.as_object().unwrap());
    for (key, value) in plain {
        assert_eq!(&with[key], value, "{key} changed by --with");
    }
    let added: Vec<&str> = with
        .keys()
        .filter(|k| !plain.contains_key(*k))
        .map(String::as_str)
        .collect();
    let mut expected = vec![
        "com",
        "com_velocity",
        "com_acceleration",
        "com_jacobian",
        "centroidal_momentum",
        "centroidal_momentum_matrix",
        "centroidal_momentum_matrix_dot",
        "regressor",
    ];
    let mut sorted = added.clone();
    sorted.sort();
    expected.sort();
    assert_eq!(sorted, expected);
    // shapes: 3 × 7, 6 × 7, 7 × 70
    assert_eq!(flat(&with["com_jacobian"]).len(), 21);
    assert_eq!(flat(&with["centroidal_momentum_matrix_dot"]).len(), 42);
    assert_eq!(flat(&with["regressor"]).len(), 490);

    // text: the plain output, then the added lines
    let plain_text = stdout_text(&rbd_sim(&base));
    let with_text = stdout_text(&rbd_sim(&[&base[..], &["--with", "com"]].concat()));
    let mut plain_lines = plain_text.lines();
    let mut extra = Vec::new();
    for line in with_text.lines() {
        if plain_lines.clone().next() == Some(line) {
            plain_lines.next();
        } else {
            extra.push(line);
        }
    }
    assert_eq!(plain_lines.next(), None, "the plain text is kept, in order");
    assert!(extra[0].trim_start().starts_with("com "), "{extra:?}");
    assert!(
        extra.iter().any(|l| l.trim() == "com_jacobian:"),
        "{extra:?}"
    );
    assert_eq!(extra.len(), 3 + 1 + 3, "{extra:?}");
}

#[test]
fn with_in_a_batch() {
    let fixture = fixture("iiwa_centroidal.json");
    let samples = fixture["samples"].as_array().unwrap();
    let states: Vec<Value> = samples[..3]
        .iter()
        .map(|s| serde_json::json!({"q": s["q"], "v": s["v"], "a": s["a"]}))
        .collect();
    let dir = std::env::temp_dir().join(format!("rbd-sim-eval-with-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("states.json");
    std::fs::write(&path, serde_json::to_string(&states).unwrap()).unwrap();
    let result = stdout_json(&rbd_sim(&[
        "eval",
        "--urdf",
        "tests/fixtures/urdf/iiwa.urdf",
        "--states",
        path.to_str().unwrap(),
        "--with",
        "centroidal",
        "--json",
    ]));
    for (k, s) in samples[..3].iter().enumerate() {
        close(&result[k]["centroidal_momentum"], &s["hg"], "hg");
        close(&result[k]["centroidal_momentum_matrix"], &s["Ag"], "Ag");
        assert!(result[k].get("com").is_none());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_names_are_refused_in_one_line() {
    for (list, message) in [
        (
            "com,torque",
            "error: --with: unknown quantity `torque`; expected a comma-separated list of minv, com, centroidal, regressor\n",
        ),
        (
            "",
            "error: --with: unknown quantity ``; expected a comma-separated list of minv, com, centroidal, regressor\n",
        ),
    ] {
        let out = rbd_sim(&[
            "eval",
            "--urdf",
            "robots/planar3.urdf",
            "--q",
            "0,0,0",
            "--with",
            list,
        ]);
        assert!(!out.status.success(), "{list}");
        assert_eq!(String::from_utf8_lossy(&out.stderr), message, "{list}");
        assert!(out.stdout.is_empty());
    }
}
