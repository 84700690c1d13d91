//! Results that used to be wrong with exit 0: a task without redundancy (every strategy must be
//! the minimum-norm one), an arm whose mass matrix is singular (refused, naming the link and the
//! joint), and partial orientation rows (refused where no error converges as designed; the
//! planar rz row converges exactly at the designed rate).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use rbd_sim::{Prepared, Scenario};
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

/// A scenario file in a fresh temporary folder, its `urdf` resolved against the repository.
fn scenario_file(name: &str, json: &str) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("rbd-sim-trust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let urdf_root = root().canonicalize().unwrap();
    let text = json.replace("@ROOT@", &urdf_root.display().to_string());
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, text).unwrap();
    (path, dir.join("out").display().to_string())
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every method of `compare --json` on the scenario: the same torques as minimum-norm, no
/// homogeneous term ever applied, no flips.
fn assert_every_method_is_minimum_norm(name: &str, json: &str) {
    let (path, out) = scenario_file(name, json);
    let output = rbd_sim(&[
        "compare",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        &out,
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let summaries: Value = serde_json::from_slice(&output.stdout).unwrap();
    let summaries = summaries.as_array().unwrap();
    assert_eq!(summaries.len(), 8);
    let reference = &summaries[0];
    assert!(
        reference["method"]
            .as_str()
            .unwrap()
            .starts_with("minimum-norm")
    );
    for s in summaries {
        let method = s["method"].as_str().unwrap();
        for key in [
            "status",
            "steps",
            "peak_torque",
            "peak_torque_time",
            "peak_torque_joint",
            "rms_torque",
            "peak_stability_index",
        ] {
            assert_eq!(s[key], reference[key], "{name}: {method}: {key}");
        }
        assert_eq!(s["branch_flips"], 0, "{name}: {method}");
        assert_eq!(s["positive_index_fraction"], 0.0, "{name}: {method}");
        assert_eq!(s["peak_stability_index"], 0.0, "{name}: {method}");
    }
    // the CSVs hold the same torques step by step, and no step applied a homogeneous term
    let folder = Path::new(&out).join(name);
    let csv = |method: &str| {
        let text = std::fs::read_to_string(folder.join(format!("{method}.csv"))).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let tau: Vec<usize> = (0..header.len())
            .filter(|&k| header[k].starts_with("tau_"))
            .collect();
        let applied = header
            .iter()
            .position(|h| *h == "homogeneous_applied")
            .unwrap();
        lines
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                assert_eq!(f[applied], "0", "{method}: {l}");
                tau.iter()
                    .map(|&k| f[k].parse::<f64>().unwrap())
                    .collect::<Vec<f64>>()
            })
            .collect::<Vec<_>>()
    };
    // each run's files are named by its file stem (the method with its parameters)
    let stem = |s: &Value| s["file_stem"].as_str().unwrap().to_owned();
    let reference = csv(&stem(&summaries[0]));
    for s in summaries {
        assert_eq!(csv(&stem(s)), reference, "{name}: {}", stem(s));
    }
}

#[test]
fn a_square_planar_task_gives_every_method_the_minimum_norm_result() {
    assert_every_method_is_minimum_norm(
        "planar-square",
        r#"{"name": "planar-square", "urdf": "@ROOT@/robots/planar3.urdf", "tip_frame": "tip",
            "task": ["x", "y", "rz"], "q0_deg": [180, -90, 0],
            "trajectory": {"type": "bang-bang-line", "acceleration": [2, -1], "duration": 2.8},
            "gains": {"kp": 256, "kv": 32}}"#,
    );
}

#[test]
fn a_full_pose_task_on_a_six_joint_arm_gives_every_method_the_minimum_norm_result() {
    assert_every_method_is_minimum_norm(
        "ur5-pose",
        r#"{"name": "ur5-pose", "urdf": "@ROOT@/robots/ur5.urdf", "tip_frame": "tool0",
            "task": "pose", "q0": [0, -1.2, 1.4, -1.8, -1.57, 0.3],
            "trajectory": {"type": "quintic-line", "end": [0.685, 0.159, 0.378], "duration": 1.0},
            "gains": {"kp": 256, "kv": 32}}"#,
    );
}

const MASSLESS_LEAF: &str = "tests/urdf-malformed/massless-leaf.urdf";

#[test]
fn an_arm_with_a_massless_leaf_is_refused_before_the_run_with_the_joint_named() {
    let (path, out) = scenario_file(
        "massless",
        r#"{"name": "massless", "urdf": "@ROOT@/tests/urdf-malformed/massless-leaf.urdf",
            "tip_frame": "link2", "task": ["x"], "q0": [0.3, -0.2],
            "trajectory": {"type": "quintic-line", "end": [1.5], "duration": 1.0},
            "gains": {"kp": 256, "kv": 32}}"#,
    );
    let output = rbd_sim(&[
        "compare",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        &out,
    ]);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.starts_with("error: ")
            && message.contains(
                "massless-leaf.urdf: cannot simulate: joint 'j2': the bodies it moves (link 'link2'"
            ),
        "{message}"
    );
    assert!(
        !Path::new(&out).join("massless").exists(),
        "no files written"
    );

    // eval: a warning naming the link; ABA fails naming the joint instead of printing null
    let output = rbd_sim(&[
        "eval",
        "--urdf",
        MASSLESS_LEAF,
        "--q",
        "0.3,-0.2",
        "--tau",
        "1,0",
    ]);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert!(
        message.contains("warning: ") && message.contains("link 'link2' (moved by joint 'j2')"),
        "{message}"
    );
    assert!(
        message.lines().last().unwrap().starts_with(
            "error: tests/urdf-malformed/massless-leaf.urdf: --tau: joint 'j2': the bodies it moves"
        ),
        "{message}"
    );
    assert!(output.stdout.is_empty(), "nothing printed on stdout");
    // without --tau everything eval reports is defined
    let output = rbd_sim(&["eval", "--urdf", MASSLESS_LEAF, "--q", "0.3,-0.2", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    // info warns too
    let output = rbd_sim(&["info", "--urdf", MASSLESS_LEAF]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("link 'link2' (moved by joint 'j2')"),
        "{text}"
    );
}

#[test]
fn partial_orientation_rows_on_a_spatial_arm_are_refused() {
    let (path, out) = scenario_file(
        "partial",
        r#"{"name": "partial", "urdf": "@ROOT@/robots/iiwa.urdf", "tip_frame": "lbr_iiwa_link_7",
            "task": ["x", "y", "z", "rz"], "q0_deg": [0, 30, 0, -60, 0, 60, 0],
            "trajectory": {"type": "quintic-line", "end": [0.35, 0.3, 0.75], "duration": 2.0},
            "gains": {"kp": 50, "kv": 20}}"#,
    );
    let output = rbd_sim(&[
        "compare",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        &out,
    ]);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains(
            "partial.json: `task`: frame 'lbr_iiwa_link_7': orientation rows [AngularZ] control the orientation only partly"
        ),
        "{message}"
    );
    // two rows are refused too; all three (the full pose) run
    for (task, ok) in [
        (r#"["x", "y", "z", "rx", "ry"]"#, false),
        (r#""pose""#, true),
    ] {
        let json = std::fs::read_to_string(&path)
            .unwrap()
            .replace(r#"["x", "y", "z", "rz"]"#, task);
        let scenario = Scenario::from_json(&json, Path::new("."), "partial").unwrap();
        assert_eq!(
            Prepared::new(scenario, "partial.json").is_ok(),
            ok,
            "{task}"
        );
    }
}

/// The planar arm's rz row: its error is exactly the integral of ω_z, so with the plant and the
/// controller in every RK4 stage (a continuous closed loop) and a square task (J⁻¹ exact), every
/// row obeys ë + K_v ė + K_p e = 0. Started at rest on target but moving (v₀ ≠ 0) towards a
/// fixed target, e(t) = ė₀ t e^{−ωt} with ω = 16 (K_p = ω² = 256, K_v = 2ω = 32).
#[test]
fn the_planar_rz_row_converges_at_the_designed_rate() {
    let json = r#"{"name": "planar-rz", "urdf": "ROBOTS/planar3.urdf", "tip_frame": "tip",
        "task": ["x", "y", "rz"], "q0_deg": [180, -90, 30], "v0": [0.5, -0.3, 0.8],
        "trajectory": {"type": "bang-bang-line", "acceleration": [0, 0], "duration": 1.0},
        "gains": {"kp": 256, "kv": 32}, "controller_in_rk4_stages": true,
        "methods": ["stability-switching"]}"#
        .replace("ROBOTS", &root().join("robots").display().to_string());
    let scenario = Scenario::from_json(&json, Path::new("."), "planar-rz").unwrap();
    let prepared = Prepared::new(scenario, "planar-rz.json").unwrap();
    let result = rbd_sim::run(
        &prepared,
        rbd_resolve::Strategy::StabilitySwitching,
        None,
        None,
    )
    .unwrap();
    let record = &result.record;
    assert_eq!(record.len(), 501);
    // ė₀ = −ẋ(0) = −J v₀, the rows of the first step's error rate
    let e_dot0 = {
        let model = &prepared.model;
        let mut data = rbd_core::Data::new(model);
        rbd_core::forward_kinematics(model, &mut data, &prepared.q0);
        let frame = model.frame_index("tip").unwrap();
        let mut j = faer::Mat::zeros(6, 3);
        rbd_jacobian::frame_jacobian(
            model,
            &data,
            frame,
            rbd_jacobian::ReferenceFrame::LocalWorldAligned,
            j.as_mut(),
        )
        .unwrap();
        [0usize, 1, 5].map(|row| -(0..3).map(|c| j[(row, c)] * prepared.v0[c]).sum::<f64>())
    };
    let omega = 16.0;
    let mut worst: f64 = 0.0;
    for k in 0..record.len() {
        let t = record.time[k];
        for (row, e0) in e_dot0.iter().enumerate() {
            let expected = e0 * t * (-omega * t).exp();
            let found = record.error[k * 3 + row];
            worst = worst.max((found - expected).abs());
        }
    }
    let scale = e_dot0.iter().fold(0.0f64, |m, x| m.max(x.abs())) / (omega * std::f64::consts::E);
    assert!(
        worst < 1e-6 * scale,
        "largest deviation {worst:e} of an error peak {scale:e}"
    );
}
