//! Joint-space goals as a scenario trajectory (`"trajectory": {"type": "joint", …}`): the
//! shipped `scenarios/iiwa-joint-goals.json` reaches its goals under joint computed torque;
//! its summary reports the joint error in rad and `null` for what needs a task; its CSV has
//! the joint-space columns; its figure is drawn; the keys a joint-space trajectory contradicts
//! are refused by name, on load, on the command line and by a sweep; every shipped scenario
//! loads.

mod common;

use std::path::{Path, PathBuf};

use common::{fails_with, rbd_sim, stdout_json, stdout_text};
use rbd_sim::prepared::{JOINT_COMPUTED_TORQUE, JOINT_SPACE_NOTE};
use rbd_sim::simulate::run_joint_space;
use rbd_sim::{CsvSink, Prepared, Scenario, Status};
use serde_json::{Value, json};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

const FILE: &str = "iiwa-joint-goals.json";

fn shipped() -> Value {
    serde_json::from_str(&std::fs::read_to_string(scenarios().join(FILE)).unwrap()).unwrap()
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let scenario =
        Scenario::from_json(&value.to_string(), &scenarios(), "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, FILE).map_err(|e| e.to_string())
}

fn goals_rad(value: &Value) -> Vec<Vec<f64>> {
    value["trajectory"]["goals_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            g.as_array()
                .unwrap()
                .iter()
                .map(|d| d.as_f64().unwrap().to_radians())
                .collect()
        })
        .collect()
}

#[test]
fn the_shipped_joint_scenario_reaches_its_goals() {
    let value = shipped();
    let prepared = prepare(&value).unwrap();
    assert!(prepared.scenario.is_joint_space());
    assert!(prepared.scenario.methods.is_empty());
    let csv_path = std::env::temp_dir().join(format!("rbd-joint-{}.csv", std::process::id()));
    let file: Box<dyn std::io::Write> = Box::new(std::fs::File::create(&csv_path).unwrap());
    let names: Vec<String> = prepared.model.joint_names().map(str::to_owned).collect();
    let mut sink = CsvSink::joint_space(file, &names).unwrap();
    let result = run_joint_space(&prepared, Some(&mut sink), None).unwrap();
    let s = &result.summary;
    assert_eq!(s.status, Status::Completed);
    assert_eq!(s.method, JOINT_COMPUTED_TORQUE);
    assert_eq!(s.file_stem, JOINT_COMPUTED_TORQUE);
    assert_eq!(s.steps, 2501);

    // each goal is reached when its segment ends (t = 2 s, 4 s) and held to the end
    let goals = goals_rad(&value);
    let dt = prepared.scenario.control_period() * result.record.stride as f64;
    for (goal, t) in goals.iter().zip([2.0, 4.0]) {
        let k = (t / dt).round() as usize;
        assert!((result.record.time[k] - t).abs() < 1e-9);
        for (q, g) in result.record.q_at(k).iter().zip(goal) {
            assert!((q - g).abs() < 1e-3, "t = {t}: q {q} vs goal {g}");
        }
    }
    let last = result.record.len() - 1;
    for (q, g) in result.record.q_at(last).iter().zip(&goals[1]) {
        assert!((q - g).abs() < 1e-8, "end: q {q} vs goal {g}");
    }
    let final_error = s.final_joint_error.unwrap();
    let max_error = s.max_joint_error.unwrap();
    assert!(final_error < 1e-8, "{final_error}");
    // the 2 ms zero-order hold of the torque is the only error on the model itself
    assert!(max_error > 0.0 && max_error < 1e-3, "{max_error}");
    // the record's norm of the joint errors is the summary's
    assert_eq!(
        result
            .record
            .joint_error
            .iter()
            .copied()
            .fold(0.0, f64::max),
        max_error
    );

    // what needs a task is not reported
    assert_eq!(s.peak_stability_index, None);
    assert_eq!(s.positive_index_fraction, None);
    assert_eq!(s.branch_flips, None);
    assert_eq!(s.aspect_switches, None);
    assert_eq!(s.final_position_error, None);
    assert_eq!(s.max_position_error, None);
    assert_eq!(s.max_orientation_error, None);
    assert_eq!(s.notes, vec![JOINT_SPACE_NOTE.to_owned()]);
    let json = serde_json::to_value(s).unwrap();
    for key in [
        "peak_stability_index",
        "positive_index_fraction",
        "branch_flips",
        "aspect_switches",
        "final_position_error",
        "max_position_error",
    ] {
        assert!(json[key].is_null(), "{key}: {}", json[key]);
    }
    assert_eq!(json["final_joint_error"].as_f64(), Some(final_error));

    // the CSV: joint errors per joint and their norm, no task columns
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let _ = std::fs::remove_file(&csv_path);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec!["t".to_owned()];
    for prefix in ["q", "v", "tau"] {
        expected.extend(names.iter().map(|j| format!("{prefix}_{j}")));
    }
    expected.extend(["tip_x", "tip_y", "tip_z"].map(String::from));
    expected.extend(names.iter().map(|j| format!("e_{j}")));
    expected.extend(["joint_error", "acceleration_norm"].map(String::from));
    assert_eq!(header, expected);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2501);
    let column = header.iter().position(|h| *h == "joint_error").unwrap();
    let e0 = 1 + 3 * names.len() + 3;
    for row in &rows {
        assert_eq!(row.len(), header.len());
        let norm = row[e0..e0 + names.len()]
            .iter()
            .map(|e| e * e)
            .sum::<f64>()
            .sqrt();
        assert!((row[column] - norm).abs() <= 1e-12 * norm.max(1e-300) + 1e-300);
    }

    // the figure: drawn, with the joint error panel and the panels that need a task saying so
    let svg = std::env::temp_dir().join(format!("rbd-joint-{}.svg", std::process::id()));
    rbd_sim::plot::run_figure(&prepared, &result, &svg).unwrap();
    let drawn = std::fs::read_to_string(&svg).unwrap();
    let _ = std::fs::remove_file(&svg);
    assert!(drawn.contains("‖q_d − q‖ [rad]"));
    assert!(drawn.contains("stability index θ̇h·θ̈h: n/a"));
    assert!(drawn.contains("minors δᵢ and aspects: n/a"));
    assert!(!drawn.contains("NaN") && !drawn.contains("inf"));
}

#[test]
fn the_joint_controller_obeys_the_plant_settings() {
    // the same run with the torque re-evaluated in every RK4 stage: the zero-order-hold error
    // goes (a continuous-time controller on its own model tracks exactly, up to RK4)
    let mut value = shipped();
    value["controller_in_rk4_stages"] = json!(true);
    let held = run_joint_space(&prepare(&shipped()).unwrap(), None, None).unwrap();
    let staged = run_joint_space(&prepare(&value).unwrap(), None, None).unwrap();
    let (held, staged) = (
        held.summary.max_joint_error.unwrap(),
        staged.summary.max_joint_error.unwrap(),
    );
    assert!(staged < 1e-3 * held, "staged {staged} vs held {held}");
    // viscous friction on the plant, which the model leaves out
    let mut value = shipped();
    value["plant"] = json!({"friction": "urdf"});
    let r = run_joint_space(&prepare(&value).unwrap(), None, None).unwrap();
    assert_eq!(r.summary.status, Status::Completed);
    assert!(r.summary.max_joint_error.unwrap() > 10.0 * held);
}

#[test]
fn contradictory_keys_are_refused_by_name() {
    for (key, extra) in [
        ("task", json!("position")),
        (
            "pointing",
            json!({"axis": [0, 0, 1], "direction": [0, 0, -1]}),
        ),
        (
            "orientation",
            json!({"goal_rpy_deg": [0, 0, 0], "duration": 1}),
        ),
        ("secondary", json!({"posture": 1})),
        ("methods", json!(["minimum-norm"])),
    ] {
        let mut value = shipped();
        value[key] = extra;
        let e = prepare(&value).err().unwrap();
        assert!(
            e.starts_with(&format!("`{key}`: a joint-space trajectory")),
            "{key}: {e}"
        );
    }
    let mut value = shipped();
    value["trajectory"]["goals"] = json!([[0, 0, 0, 0, 0, 0, 0]]);
    let e = prepare(&value).err().unwrap();
    assert!(e.contains("exactly one of `goals`"), "{e}");
    let mut value = shipped();
    value["trajectory"]["durations"] = json!([2.0]);
    let e = prepare(&value).err().unwrap();
    assert!(e.contains("2 goals, 1 durations"), "{e}");
    let mut value = shipped();
    value["trajectory"]["goals_deg"][1] = json!([0, 0, 0]);
    let e = prepare(&value).err().unwrap();
    assert!(
        e.contains("`trajectory.goals[1]`: expected 7 values"),
        "{e}"
    );
    let mut value = shipped();
    value["trajectory"]["goals_deg"][0][1] = json!(150);
    let e = prepare(&value).err().unwrap();
    assert!(
        e.contains("`trajectory.goals[0]`") && e.contains("lbr_iiwa_joint_2"),
        "{e}"
    );
    let mut value = shipped();
    value["gains"]["kp"] = json!([1, 2, 3]);
    let e = prepare(&value).err().unwrap();
    assert!(e.contains("gains.kp: expected 7 values"), "{e}");
    let mut value = shipped();
    value["tip_frame"] = json!("flange");
    let e = prepare(&value).err().unwrap();
    assert!(e.contains("`tip_frame`") && e.contains("flange"), "{e}");
    // a task scenario still needs its task
    let mut value: Value = serde_json::from_str(
        &std::fs::read_to_string(scenarios().join("iiwa-position.json")).unwrap(),
    )
    .unwrap();
    value.as_object_mut().unwrap().remove("task");
    let e = prepare(&value).err().unwrap();
    assert!(e.starts_with("`task`: required"), "{e}");
}

#[test]
fn the_command_line_runs_it_and_refuses_methods() {
    let dir = common::out_dir("joint-cli");
    let file = "scenarios/iiwa-joint-goals.json";
    let out = rbd_sim(&["compare", "--scenario", file, "--out", &dir, "--json"]);
    let summaries = stdout_json(&out);
    let summaries = summaries.as_array().unwrap();
    assert_eq!(summaries.len(), 1);
    assert_eq!(summaries[0]["method"], JOINT_COMPUTED_TORQUE);
    assert!(summaries[0]["branch_flips"].is_null());
    for f in [
        "joint-computed-torque.csv",
        "joint-computed-torque.svg",
        "summary.csv",
    ] {
        assert!(
            Path::new(&dir).join("iiwa-joint-goals").join(f).is_file(),
            "{f}"
        );
    }
    let table = stdout_text(&rbd_sim(&[
        "run",
        "--scenario",
        file,
        "--out",
        &dir,
        "--no-csv",
    ]));
    let row = table
        .lines()
        .find(|l| l.starts_with(JOINT_COMPUTED_TORQUE))
        .unwrap();
    assert_eq!(row.matches("n/a").count(), 5, "{row}");
    assert!(table.contains("max q̃ rad") && !table.contains("task rows"));
    fails_with(
        &["run", "--scenario", file, "--method", "minimum-norm"],
        &format!(
            "error: --method: {file} has joint-space goals, tracked by joint computed torque; \
             there is no redundancy-resolution method to choose or tune"
        ),
    );
    fails_with(
        &["compare", "--scenario", file, "--methods", "minimum-norm"],
        &format!(
            "error: --methods: {file} has joint-space goals, tracked by joint computed torque; \
             there is no redundancy-resolution method to compare"
        ),
    );
}

#[test]
fn every_shipped_scenario_loads_and_prepares() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenarios()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let scenario = Scenario::from_file(&path).unwrap();
            let file = path.display().to_string();
            Prepared::new(scenario, &file).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 18, "{count}");
}

#[test]
fn a_sweep_refuses_a_joint_space_scenario() {
    let dir = PathBuf::from(common::out_dir("joint-sweep"));
    let path = dir.join("spec.json");
    let spec = json!({
        "scenario": scenarios().join(FILE).display().to_string(),
        "samples": 2, "seed": 1,
        "q0": {"around_deg": [0, 30, 0, -60, 0, 60, 0], "spread_deg": 5}
    });
    std::fs::write(&path, spec.to_string()).unwrap();
    let e = rbd_sim::sweep::Spec::from_file(&path)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("`trajectory.type` \"joint\": a sweep compares methods"),
        "{e}"
    );
}
