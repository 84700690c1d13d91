//! End-to-end tests through the `rbd-sim` binary: the paper's comparison reproduced, every
//! subcommand on the planar arm and a 7-DOF arm, and every error path.
//!
//! The paper's claims and the tolerances (see docs/paper-reproduction.md for why these bands):
//! - pseudoinverse (minimum-norm): peak ≈ 1400 N·m at 2.6–2.8 s → [1000, 2000] N·m in [2.5, 2.8] s;
//! - Hollerbach–Suh: ≈ 85,000 N·m at 2.5 s, index of order 10⁴, aspects switching about six
//!   times in the last 0.4 s. Chaotic after ~2.2 s, so only orders of magnitude are asserted:
//!   peak > 2·10⁴ N·m after 2.2 s, peak index > 10³, at least four switches after 2.4 s;
//! - proposed method (stability-switching): ≈ 130 N·m, index of order 10⁻¹, one aspect switch
//!   near 1.7 s → peak in [100, 170] N·m, peak index < 1, exactly one switch in [1.6, 1.8] s.

mod common;

use std::path::Path;

use common::{by_method, num, out_dir, rbd_sim, root, stdout_json};
use serde_json::Value;

#[test]
fn paper_comparison_is_reproduced() {
    let out = out_dir("paper");
    let summaries = stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--out",
        &out,
        "--json",
    ]));
    assert_eq!(summaries.as_array().unwrap().len(), 8);

    let pinv = by_method(&summaries, "minimum-norm");
    assert_eq!(pinv["status"], "completed");
    let (peak, at) = (num(pinv, "peak_torque"), num(pinv, "peak_torque_time"));
    assert!(
        (1000.0..2000.0).contains(&peak) && (2.5..=2.8).contains(&at),
        "pinv {peak} N·m at {at} s"
    );

    let hs = by_method(&summaries, "hollerbach-suh");
    assert!(
        num(hs, "peak_torque") > 2e4 && num(hs, "peak_torque_time") > 2.2,
        "HS {hs}"
    );
    assert!(num(hs, "peak_stability_index") > 1e3, "HS index {hs}");
    let late = hs["aspect_switches"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| num(s, "time") > 2.4)
        .count();
    assert!(late >= 4, "HS aspect switches after 2.4 s: {late}");

    let proposed = by_method(&summaries, "stability-switching");
    assert_eq!(proposed["status"], "completed");
    let peak = num(proposed, "peak_torque");
    assert!((100.0..170.0).contains(&peak), "proposed peak {peak}");
    assert!(
        num(proposed, "peak_stability_index") < 1.0,
        "proposed index {proposed}"
    );
    let switches = proposed["aspect_switches"].as_array().unwrap();
    assert_eq!(switches.len(), 1, "{switches:?}");
    assert!((1.6..1.8).contains(&num(&switches[0], "time")));
    assert!(num(proposed, "final_position_error") < 1e-3);
    // Under a zero-order hold Eq. 20 chatters: the branch flips on many steps.
    assert!(
        proposed["branch_flips"].as_u64().unwrap() > 100,
        "{proposed}"
    );

    // the files a user opens
    let folder = Path::new(&out).join("paper");
    for file in [
        "summary.json",
        "summary.csv",
        "torques.svg",
        "stability-switching.csv",
        "stability-switching.svg",
    ] {
        assert!(folder.join(file).is_file(), "{file} written");
    }
    let csv = std::fs::read_to_string(folder.join("stability-switching.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 1401, "header + one row per step");
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .starts_with("t,q_joint1,q_joint2,q_joint3,")
    );
}

#[test]
fn default_command_runs_the_paper_on_a_urdf() {
    let out = out_dir("default");
    let result = rbd_sim(&["--urdf", "robots/planar3.urdf", "--out", &out]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let table = String::from_utf8(result.stdout).unwrap();
    for name in [
        "minimum-norm",
        "hollerbach-suh",
        "inertia-weighted",
        "norm-switching",
        "damped-torque",
        "damped-null-space",
        "unweighted-null-space",
        "stability-switching",
    ] {
        assert!(table.contains(name), "{name} in\n{table}");
    }
    assert!(Path::new(&out).join("paper/summary.json").is_file());
}

#[test]
fn run_json_has_the_contract_keys() {
    let out = out_dir("run");
    let s = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/paper.json",
        "--method",
        "norm-switching",
        "--alpha",
        "50",
        "--out",
        &out,
        "--json",
    ]));
    for key in [
        "method",
        "status",
        "peak_torque",
        "peak_torque_time",
        "peak_torque_joint",
        "rms_torque",
        "peak_stability_index",
        "positive_index_fraction",
        "aspect_switches",
        "final_position_error",
        "max_position_error",
        "final_orientation_error",
        "max_orientation_error",
        "diverged_at",
        "stop_reason",
        "file_stem",
        "limit_violations_by_kind",
        "steps",
        "simulated_time",
    ] {
        assert!(s.get(key).is_some(), "{key} missing in {s}");
    }
    assert!(s["method"].as_str().unwrap().contains("alpha=50"));
}

#[test]
fn hollerbach_suh_divergence_is_a_result_with_valid_files() {
    // A low divergence threshold stops HS early; the CSV is complete up to the last step.
    let dir = out_dir("diverge");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paper.json"))
        .unwrap()
        .replace(
            "\"step\": 0.002,",
            "\"step\": 0.002, \"divergence_torque\": 5000,",
        )
        .replace(
            "\"../robots/planar3.urdf\"",
            &format!("{:?}", root().join("robots/planar3.urdf")),
        );
    let scenario = Path::new(&dir).join("diverge.json");
    std::fs::write(&scenario, text).unwrap();
    let s = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        scenario.to_str().unwrap(),
        "--method",
        "hollerbach-suh",
        "--out",
        &dir,
        "--json",
    ]));
    assert_eq!(s["status"], "diverged");
    let at = num(&s, "diverged_at");
    assert!(at > 1.0 && at < 2.8, "diverged at {at}");
    let csv = std::fs::read_to_string(Path::new(&dir).join("paper/hollerbach-suh.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    let last_t: f64 = rows
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (last_t - (at - 0.002)).abs() < 1e-9 || (last_t - at).abs() < 1e-9,
        "last row {last_t}, stop {at}"
    );
    assert!(
        rows.iter()
            .skip(1)
            .all(|r| r.split(',').count() == rows[0].split(',').count())
    );
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(&dir).join("paper/hollerbach-suh.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["status"], "diverged");
}

#[test]
fn seven_dof_scenarios_compare_every_method() {
    for scenario in ["scenarios/iiwa-position.json", "scenarios/iiwa-pose.json"] {
        let out = out_dir("iiwa");
        let summaries = stdout_json(&rbd_sim(&[
            "compare",
            "--scenario",
            scenario,
            "--out",
            &out,
            "--json",
        ]));
        assert_eq!(summaries.as_array().unwrap().len(), 8, "{scenario}");
        let proposed = by_method(&summaries, "stability-switching");
        assert_eq!(proposed["status"], "completed", "{scenario}");
        assert!(
            num(proposed, "max_position_error") < 1e-3,
            "{scenario}: {proposed}"
        );
        // the pose task reports its orientation error apart, in rad; the position task has none
        if scenario.ends_with("pose.json") {
            assert!(
                num(proposed, "max_orientation_error") < 1e-3,
                "{scenario}: {proposed}"
            );
        } else {
            assert!(proposed["max_orientation_error"].is_null(), "{proposed}");
        }
    }
}

#[test]
fn eval_matches_the_pinocchio_reference() {
    let text = std::fs::read_to_string(root().join("tests/fixtures/panda_arm.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let sample = &reference["samples"][3];
    let join = |v: &Value| {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| format!("{:e}", x.as_f64().unwrap()))
            .collect::<Vec<_>>()
            .join(",")
    };
    let result = stdout_json(&rbd_sim(&[
        "eval",
        "--urdf",
        "tests/fixtures/urdf/panda_arm.urdf",
        "--frame",
        "panda_hand_tcp",
        "--q",
        &join(&sample["q"]),
        "--v",
        &join(&sample["v"]),
        "--a",
        &join(&sample["a"]),
        "--tau",
        &join(&sample["tau_test"]),
        "--json",
    ]));
    let close = |got: &Value, want: &Value, what: &str| {
        let flat = |v: &Value| -> Vec<f64> {
            match v {
                Value::Array(items) => items
                    .iter()
                    .flat_map(|x| match x {
                        Value::Array(_) => x
                            .as_array()
                            .unwrap()
                            .iter()
                            .map(|y| y.as_f64().unwrap())
                            .collect(),
                        _ => vec![x.as_f64().unwrap()],
                    })
                    .collect(),
                _ => panic!("{what}: not an array"),
            }
        };
        let (g, w) = (flat(got), flat(want));
        assert_eq!(g.len(), w.len(), "{what}");
        let scale = w.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let err = g
            .iter()
            .zip(&w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-9 * scale, "{what}: error {err:e}");
    };
    close(&result["tau"], &sample["tau"], "tau");
    close(&result["mass_matrix"], &sample["M"], "M");
    close(&result["nonlinear_effects"], &sample["nle"], "nle");
    close(&result["gravity_torque"], &sample["g"], "g");
    close(&result["ddq"], &sample["ddq_aba"], "ddq");
    close(&result["rotation"], &sample["ee_rotation"], "rotation");
    close(
        &result["translation"],
        &sample["ee_translation"],
        "translation",
    );
    close(&result["jacobian"], &sample["J_lwa"], "jacobian");
    close(&result["jdot_qdot"], &sample["dJv_lwa"], "jdot_qdot");
    assert_eq!(result["joint_names"], reference["joint_names"]);
}

#[test]
fn eval_takes_a_batch_of_states() {
    let dir = out_dir("states");
    std::fs::create_dir_all(&dir).unwrap();
    let states = Path::new(&dir).join("states.json");
    std::fs::write(
        &states,
        r#"[{"q": [0, 0, 0]}, {"q": [3.14159, -1.5708, 0], "v": [1, 0, 0], "tau": [1, 2, 3]}]"#,
    )
    .unwrap();
    let result = stdout_json(&rbd_sim(&[
        "eval",
        "--urdf",
        "robots/planar3.urdf",
        "--states",
        states.to_str().unwrap(),
        "--json",
    ]));
    let items = result.as_array().unwrap();
    assert_eq!(items.len(), 2);
    assert!(items[0].get("ddq").is_none() && items[1].get("ddq").is_some());
    // outstretched planar arm: M₃₃ = m/3 = 10/3 whatever the posture
    assert!((items[0]["mass_matrix"][2][2].as_f64().unwrap() - 10.0 / 3.0).abs() < 1e-12);
}

#[test]
fn info_describes_the_arms() {
    let iiwa = stdout_json(&rbd_sim(&["info", "--urdf", "robots/iiwa.urdf", "--json"]));
    assert_eq!(iiwa["dof"], 7);
    assert_eq!(iiwa["joints"].as_array().unwrap().len(), 7);
    let planar = stdout_json(&rbd_sim(&[
        "info",
        "--urdf",
        "robots/planar3.urdf",
        "--json",
    ]));
    assert_eq!(planar["joints"][0]["type"], "continuous");
    assert!(
        planar["joints"][0]["lower"].is_null(),
        "continuous joints have no position limit"
    );
    assert!((planar["total_mass"].as_f64().unwrap() - 30.0).abs() < 1e-12);
    let text = rbd_sim(&["info", "--urdf", "robots/panda.urdf"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("panda_finger_joint2"));
}

/// Every user error: non-zero exit, one line on stderr naming what is wrong, no panic.
#[test]
fn errors_are_one_line_and_never_panic() {
    let dir = out_dir("errors");
    std::fs::create_dir_all(&dir).unwrap();
    let bad_key = Path::new(&dir).join("bad-key.json");
    std::fs::write(&bad_key, r#"{"urdf": "x.urdf", "tip_frame": "tip", "task": "planar", "speed": 3,
        "trajectory": {"type": "quintic-line", "end": [1, 1], "duration": 1}, "gains": {"kp": 1, "kv": 1}}"#).unwrap();
    let bad_urdf = Path::new(&dir).join("bad.urdf");
    // one fault only (a missing child link): a file with several prints one line for each
    std::fs::write(&bad_urdf, "<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/><child link='b'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>").unwrap();
    let bad_key = bad_key.to_str().unwrap();
    let bad_urdf = bad_urdf.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["info", "--urdf", "no/such.urdf"], "no/such.urdf"),
        (&["info", "--urdf", bad_urdf], "'b'"),
        (&["--urdf", "no/such.urdf"], "no/such.urdf"),
        (&["run", "--scenario", "no/such.json"], "no/such.json"),
        (&["run", "--scenario", bad_key], "speed"),
        (
            &[
                "run",
                "--scenario",
                "scenarios/paper.json",
                "--method",
                "fastest",
            ],
            "fastest",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenarios/paper.json",
                "--method",
                "minimum-norm",
                "--alpha",
                "3",
            ],
            "--alpha",
        ),
        (
            &[
                "run",
                "--scenario",
                "scenarios/paper.json",
                "--method",
                "damped-torque",
                "--beta",
                "7",
            ],
            "beta",
        ),
        (
            &[
                "compare",
                "--scenario",
                "scenarios/paper.json",
                "--methods",
                "minimum-norm,nope",
            ],
            "nope",
        ),
        (
            &["eval", "--urdf", "robots/planar3.urdf", "--q", "0,0"],
            "expected 3",
        ),
        (
            &["eval", "--urdf", "robots/planar3.urdf", "--q", "0,x,0"],
            "`x`",
        ),
        (
            &[
                "eval",
                "--urdf",
                "robots/planar3.urdf",
                "--q",
                "0,0,0",
                "--v",
                "1,2,3,4",
            ],
            "--v",
        ),
        (
            &[
                "eval",
                "--urdf",
                "robots/planar3.urdf",
                "--q",
                "0,0,0",
                "--frame",
                "hand",
            ],
            "hand",
        ),
        (
            &[
                "eval",
                "--urdf",
                "robots/planar3.urdf",
                "--q",
                "0,0,0",
                "--gravity",
                "0,0",
            ],
            "--gravity",
        ),
        (&["eval", "--urdf", "robots/planar3.urdf"], "--q"),
        (&["info"], "--urdf"),
        (&["frobnicate"], "frobnicate"),
        (&[], "--urdf"),
    ];
    for (args, needle) in cases {
        let out = rbd_sim(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{args:?}: one line, got:\n{stderr}"
        );
        assert!(
            stderr.contains(needle),
            "{args:?}: `{needle}` not in: {stderr}"
        );
    }
}

/// Every file of the malformed-URDF corpus: `rbd-sim info` agrees with the library — a file the
/// library refuses exits non-zero with one line naming the file; a file it loads succeeds.
#[test]
fn info_on_the_malformed_corpus() {
    let folder = root().join("tests/urdf-malformed");
    let mut refused = 0;
    let files = std::fs::read_dir(&folder)
        .unwrap()
        .chain(std::fs::read_dir(folder.join("several-errors")).unwrap());
    for entry in files {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("urdf") {
            continue;
        }
        let rel = path
            .strip_prefix(root())
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let out = rbd_sim(&["info", "--urdf", &rel]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{rel}: {stderr}");
        match rbd_core::Model::from_urdf_file(&path) {
            Ok(_) => assert!(out.status.success(), "{rel} loads in the library: {stderr}"),
            Err(e) => {
                refused += 1;
                assert!(!out.status.success(), "{rel} should fail");
                // one line per error the loader lists, and one for those past its cap
                let lines = e.kinds().count() + usize::from(e.omitted > 0);
                assert_eq!(stderr.trim_end().lines().count(), lines, "{rel}: {stderr}");
                for line in stderr.lines() {
                    assert!(
                        line.starts_with(&format!("error: {rel}: ")),
                        "{rel}: {line}"
                    );
                }
            }
        }
    }
    assert!(refused >= 30, "only {refused} refused files");
}

/// A start outside the joint limits is run with a warning; `"joint_limits": "stop"` ends the
/// run at the first step outside them, `"report"` counts them.
#[test]
fn joint_limits_are_reported_or_stop_the_run() {
    let dir = out_dir("limits");
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/iiwa-position.json"))
        .unwrap()
        .replace(
            "\"../robots/iiwa.urdf\"",
            &format!("{:?}", root().join("robots/iiwa.urdf")),
        )
        .replace("[0, 30, 0, -60, 0, 60, 0]", "[0, 30, 0, -125, 0, 60, 0]");
    for (policy, status) in [("report", "completed"), ("stop", "limit-reached")] {
        let scenario = Path::new(&dir).join(format!("{policy}.json"));
        std::fs::write(
            &scenario,
            base.replace(
                "\"joint_limits\": \"report\"",
                &format!("\"joint_limits\": \"{policy}\""),
            ),
        )
        .unwrap();
        let out = rbd_sim(&[
            "run",
            "--scenario",
            scenario.to_str().unwrap(),
            "--method",
            "minimum-norm",
            "--out",
            &dir,
            "--json",
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(
            stderr.contains("warning") && stderr.contains("lbr_iiwa_joint_4"),
            "{stderr}"
        );
        let s = stdout_json(&out);
        assert_eq!(s["status"], status, "{policy}: {s}");
        assert!(s["limit_violations"].as_u64().unwrap() >= 1);
        assert_eq!(s["first_limit_violation"], 0.0);
    }
}

/// Re-evaluating the controller in every RK4 stage (a continuous-time controller) keeps the
/// proposed method's result and removes most of the zero-order-hold chatter of Eq. 20.
#[test]
fn controller_in_every_stage_keeps_the_result_and_chatters_less() {
    let dir = out_dir("stages");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paper.json"))
        .unwrap()
        .replace(
            "\"../robots/planar3.urdf\"",
            &format!("{:?}", root().join("robots/planar3.urdf")),
        );
    let mut flips = Vec::new();
    for stages in [false, true] {
        let scenario = Path::new(&dir).join(format!("stages-{stages}.json"));
        std::fs::write(
            &scenario,
            text.replace(
                "\"step\": 0.002,",
                &format!("\"step\": 0.002, \"controller_in_rk4_stages\": {stages},"),
            ),
        )
        .unwrap();
        let s = stdout_json(&rbd_sim(&[
            "run",
            "--scenario",
            scenario.to_str().unwrap(),
            "--method",
            "stability-switching",
            "--out",
            &dir,
            "--json",
        ]));
        assert_eq!(s["status"], "completed");
        let peak = num(&s, "peak_torque");
        assert!(
            (100.0..170.0).contains(&peak),
            "stages {stages}: peak {peak}"
        );
        assert!(num(&s, "final_position_error") < 1e-3);
        flips.push(s["branch_flips"].as_u64().unwrap());
    }
    assert!(
        flips[1] * 2 < flips[0],
        "flips with a held torque {} vs in every stage {}",
        flips[0],
        flips[1]
    );
}

/// `--joint-order pinocchio` orders sibling joints by name (Pinocchio's order), `file` (the
/// default) as the file lists them; eval's vectors follow the order chosen.
#[test]
fn joint_order_flag_orders_siblings() {
    let dir = out_dir("joint-order");
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = Path::new(&dir).join("fork.urdf");
    let link = |name: &str, mass: f64| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="0.2 0 0"/><mass value="{mass}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#
        )
    };
    let joint = |name: &str, child: &str| {
        format!(
            r#"<joint name="{name}" type="continuous"><parent link="base"/><child link="{child}"/><axis xyz="0 0 1"/></joint>"#
        )
    };
    let text = format!(
        r#"<robot name="fork"><link name="base"/>{}{}{}{}</robot>"#,
        link("heavy", 5.0),
        link("light", 1.0),
        joint("z_joint", "heavy"),
        joint("a_joint", "light"),
    );
    std::fs::write(&urdf, text).unwrap();
    let urdf = urdf.to_str().unwrap();
    for (flags, names) in [
        (&[][..], ["z_joint", "a_joint"]),
        (&["--joint-order", "file"][..], ["z_joint", "a_joint"]),
        (&["--joint-order", "pinocchio"][..], ["a_joint", "z_joint"]),
    ] {
        let mut args = vec!["info", "--urdf", urdf, "--json"];
        args.extend_from_slice(flags);
        let info = stdout_json(&rbd_sim(&args));
        let found: Vec<&str> = info["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["name"].as_str().unwrap())
            .collect();
        assert_eq!(found, names, "{flags:?}");
        // eval's M follows: the heavy link's joint has the larger diagonal entry
        let mut args = vec!["eval", "--urdf", urdf, "--q", "0,0", "--json"];
        args.extend_from_slice(flags);
        let eval = stdout_json(&rbd_sim(&args));
        let m = &eval["mass_matrix"];
        let (m00, m11) = (m[0][0].as_f64().unwrap(), m[1][1].as_f64().unwrap());
        let heavy_first = m00 > m11;
        assert_eq!(heavy_first, names[0] == "z_joint", "{flags:?}: {m}");
    }
    let out = rbd_sim(&["info", "--urdf", urdf, "--joint-order", "name"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("invalid value 'name' for '--joint-order <ORDER>'"),
        "{stderr}"
    );
}
