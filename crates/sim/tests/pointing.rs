//! The pointing task in closed loop (docs/methods.md, "Task kinds, with their Jacobians"):
//! on `scenarios/iiwa-pointing.json` the pointing error follows the designed critically damped
//! response and the tool axis ends on the desired direction (checked by forward kinematics,
//! not by the controller's own error); from 150° away the axis turns to d, not to −d.

use std::path::Path;

use nalgebra::Vector3;
use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_resolve::Strategy;
use rbd_sim::scenario::KeyError;
use rbd_sim::{Prepared, RunResult, Scenario, run};
use serde_json::{Value, json};

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario_json() -> Value {
    let text = std::fs::read_to_string(root().join("scenarios/iiwa-pointing.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn run_with(value: &Value, method: &str) -> (Prepared, RunResult) {
    let folder = root().join("scenarios");
    let scenario = Scenario::from_json(&value.to_string(), &folder, "test").unwrap();
    let prepared = Prepared::new(scenario, "test.json").unwrap();
    let result = run(&prepared, method.parse::<Strategy>().unwrap(), None, None).unwrap();
    (prepared, result)
}

/// Angle (rad) between the tip frame's z axis at `q` and the world direction `d`.
fn axis_angle(model: &Model, q: &[f64], d: Vector3<f64>) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let frame = rbd_jacobian::frame_id(model, "lbr_iiwa_link_7").unwrap();
    let u = frame_placement(model, &data, frame)
        .rotation
        .column(2)
        .into_owned();
    u.cross(&d).norm().atan2(u.dot(&d))
}

#[test]
fn pointing_error_follows_the_critically_damped_response_and_vanishes() {
    let value = scenario_json();
    let down = Vector3::new(0.0, 0.0, -1.0);
    for method in ["minimum-norm", "stability-switching"] {
        let (prepared, result) = run_with(&value, method);
        let record = &result.record;
        let m = record.task_rows;
        assert_eq!(m, 5);
        let model = &prepared.model;
        let theta0 = axis_angle(model, record.q_at(0), down);
        assert!((theta0 - 30f64.to_radians()).abs() < 1e-9, "{theta0}");
        let e0 = 2.0 * (theta0 / 2.0).tan();
        let e = |k: usize| record.error[k * m + 3].hypot(record.error[k * m + 4]);
        assert!((e(0) - e0).abs() < 1e-12, "{} vs {e0}", e(0));
        // K_p = 100, K_v = 20 from rest: e(t) = e₀ (1 + 10 t) e^{−10 t} (ZOH torque: ≲ 1 %)
        let mut worst: f64 = 0.0;
        for k in 0..record.len() {
            let t = record.time[k];
            let designed = e0 * (1.0 + 10.0 * t) * (-10.0 * t).exp();
            worst = worst.max((e(k) - designed).abs());
        }
        assert!(
            worst < 0.01 * e0,
            "{method}: off the designed response by {worst}"
        );
        let last = record.len() - 1;
        let theta_end = axis_angle(model, record.q_at(last), down);
        assert!(theta_end < 1e-4, "{method}: {theta_end} rad off at the end");
        assert!(
            result.summary.max_position_error.unwrap() < 1e-3,
            "{method}"
        );
    }
}

#[test]
fn an_axis_far_from_the_direction_turns_to_it_not_away() {
    // d = +z: the flange axis starts 150° away; a projection error (b·u or u × d) would
    // drive it to −d, the chart's error drives it to d
    let mut value = scenario_json();
    value["pointing"]["direction"] = json!([0, 0, 1]);
    value["gains"] = json!({ "kp": [100, 100, 100, 25, 25], "kv": [20, 20, 20, 10, 10] });
    value["duration"] = json!(4.0);
    let (prepared, result) = run_with(&value, "minimum-norm");
    let record = &result.record;
    let up = Vector3::new(0.0, 0.0, 1.0);
    let theta0 = axis_angle(&prepared.model, record.q_at(0), up);
    assert!((theta0 - 150f64.to_radians()).abs() < 1e-9, "{theta0}");
    let theta_end = axis_angle(&prepared.model, record.q_at(record.len() - 1), up);
    assert!(theta_end < 1e-2, "{theta_end} rad off at the end");
}

#[test]
fn pointing_key_errors_name_the_key() {
    let folder = root().join("scenarios");
    let error = |edit: &dyn Fn(&mut Value)| {
        let mut value = scenario_json();
        edit(&mut value);
        Scenario::from_json(&value.to_string(), &folder, "test").unwrap_err()
    };
    let e = error(&|v| v["pointing"]["axis"] = json!([0, 0, 0]));
    assert!(
        matches!(&e, KeyError::Expected { key, .. } if key == "pointing.axis"),
        "{e}"
    );
    let e = error(&|v| v["task"] = json!(["x", "y", "z", "rz"]));
    assert!(
        matches!(e, KeyError::PointingOrientation { row: "rz" }),
        "{e}"
    );
    let error = |edit: &dyn Fn(&mut Value)| error(edit).to_string();
    let e = error(&|v| v["task"] = json!(["x", "y", "z", "rz"]));
    assert!(e.contains("`pointing`") && e.contains("rz"), "{e}");
    let e = error(&|v| v["pointing"] = json!({ "axis": [0, 0, 1] }));
    assert!(e.contains("direction"), "{e}");
    let e = error(&|v| v["gains"]["kp"] = json!([1, 2, 3]));
    assert!(e.contains("(5)"), "{e}");
}
