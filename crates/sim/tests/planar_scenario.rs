//! Scenarios on a fixed-base robot with a planar joint (`scenarios/planar-base-arm.json`: a
//! planar base, q = (x, y, cos θ, sin θ), v = (vx, vy, ω), carrying a 4-DOF arm): every method
//! runs, the base's coordinates stay on the unit circle, the closed loop tracks and drives the
//! base, the plant's q̈ is the commanded θ̈ (computed torque on the exact model), the CSV is
//! named per coordinate, a step allocates nothing, what stays unsupported is refused naming
//! the key, and a robot of one-coordinate joints keeps its columns.

use std::path::Path;

use rbd_control::Controller;
use rbd_core::Data;
use rbd_resolve::Strategy;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::{CsvSink, Layout, Prepared, RunResult, Scenario, Simulation, Status};
use serde_json::{Value, json};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario_json(name: &str) -> Value {
    let text = std::fs::read_to_string(root().join("scenarios").join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let folder = root().join("scenarios");
    let scenario =
        Scenario::from_json(&value.to_string(), &folder, "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "test.json").map_err(|e| e.to_string())
}

fn planar() -> Value {
    scenario_json("planar-base-arm.json")
}

fn run(prepared: &Prepared, strategy: Strategy) -> RunResult {
    rbd_sim::run(prepared, strategy, None, None).unwrap()
}

/// Largest |cos² θ + sin² θ − 1| of the planar joint over a run's record.
fn circle_drift(r: &RunResult) -> f64 {
    (0..r.record.len())
        .map(|k| {
            let q = r.record.q_at(k);
            (q[2] * q[2] + q[3] * q[3] - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_method_runs_on_the_unit_circle_and_the_stable_ones_track() {
    let prepared = prepare(&planar()).unwrap();
    assert_eq!((prepared.model.nq(), prepared.coordinates.nv()), (8, 7));
    for &strategy in &prepared.scenario.methods {
        let r = run(&prepared, strategy);
        assert_eq!(r.record.positions, 8);
        assert_eq!(r.record.q_at(0).len(), 8);
        // RK4 on SE(2): the rotation is integrated by its exponential, not as a vector
        let drift = circle_drift(&r);
        assert!(drift < 1e-13, "{strategy}: cos² + sin² − 1 up to {drift:e}");
        // the methods that do not destabilise follow the line to a fraction of a millimetre
        let stable = matches!(
            strategy,
            Strategy::MinimumNorm
                | Strategy::StabilitySwitching
                | Strategy::StabilityQp
                | Strategy::TsidQp { .. }
        );
        if stable {
            assert_eq!(r.summary.status, Status::Completed, "{strategy}");
            let e = r.summary.max_position_error.unwrap();
            assert!(e < 1e-3, "{strategy}: max position error {e} m");
            assert_eq!(r.summary.limit_violations, 0, "{strategy}");
        }
    }
}

#[test]
fn the_base_drives_and_turns_along_the_line() {
    let prepared = prepare(&planar()).unwrap();
    let r = run(&prepared, Strategy::MinimumNorm);
    let last = r.record.q_at(r.record.len() - 1);
    let first = r.record.q_at(0);
    let travel = ((last[0] - first[0]).powi(2) + (last[1] - first[1]).powi(2)).sqrt();
    assert!(travel > 0.1, "the base moved {travel} m");
    let turn = last[3].atan2(last[2]);
    assert!(turn.abs() > 1e-3, "the base turned {turn} rad");
}

#[test]
fn the_plant_accelerates_as_commanded() {
    // computed torque on the exact model: the plant's ABA on the planar joint gives back the
    // θ̈ the dense (CRBA) and recursive paths commanded
    let prepared = prepare(&planar()).unwrap();
    let model = &prepared.model;
    let r = run(&prepared, Strategy::MinimumNorm);
    let k = r.record.len() / 2;
    let q = r.record.q_at(k).to_vec();
    let v = r.record.v[k * 7..(k + 1) * 7].to_vec();
    let task = prepared.scenario.build_task(model).unwrap();
    for path in [rbd_sim::ResolvePath::Dense, rbd_sim::ResolvePath::Recursive] {
        let m = task.dim();
        let mut controller = rbd_sim::ResolvedAcceleration::new(
            model,
            prepared.scenario.build_task(model).unwrap(),
            Strategy::MinimumNorm,
            vec![256.0; m],
            vec![32.0; m],
            prepared.start_pose,
        );
        controller.path = path;
        let mut data = Data::new(model);
        let t = k as f64 * prepared.scenario.control_period() * r.record.stride as f64;
        let tau = Controller::torque(
            &mut controller,
            model,
            &mut data,
            prepared.trajectory.as_ref(),
            t,
            &q,
            &v,
        )
        .unwrap()
        .to_vec();
        let mut plant = rbd_sim::Plant::new(model.clone(), prepared.friction.clone());
        let mut qdd = vec![0.0; 7];
        plant.acceleration(&q, &v, &tau, &mut qdd).unwrap();
        let commanded = Controller::acceleration(&controller);
        let scale = commanded.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in qdd.iter().zip(commanded) {
            assert!(
                (a - b).abs() < 1e-10 * scale,
                "{path:?}: {qdd:?} vs {commanded:?}"
            );
        }
    }
}

#[test]
fn the_csv_is_named_per_coordinate() {
    let prepared = prepare(&planar()).unwrap();
    let mut out = Vec::new();
    {
        let mut csv = CsvSink::on(
            &mut out,
            &prepared.coordinates,
            &prepared.scenario.row_names(),
            &prepared.minor_names(),
        )
        .unwrap();
        let mut sim = Simulation::new(&prepared, Strategy::MinimumNorm).unwrap();
        sim.step(Some(&mut csv)).unwrap();
        csv.flush().unwrap();
    }
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let state: Vec<&str> = header[1..1 + 8 + 7 + 7].to_vec();
    let expected = [
        "q_base_planar_x",
        "q_base_planar_y",
        "q_base_planar_cos",
        "q_base_planar_sin",
        "q_arm_yaw",
        "q_arm_pitch",
        "q_elbow",
        "q_extend",
        "v_base_planar_x",
        "v_base_planar_y",
        "v_base_planar_theta",
        "v_arm_yaw",
        "v_arm_pitch",
        "v_elbow",
        "v_extend",
        "tau_base_planar_x",
        "tau_base_planar_y",
        "tau_base_planar_theta",
        "tau_arm_yaw",
        "tau_arm_pitch",
        "tau_elbow",
        "tau_extend",
    ];
    assert_eq!(state, expected);
    assert_eq!(header[23..26], ["tip_x", "tip_y", "tip_z"]);
    // the first row: as many cells as columns, the start configuration in q
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(row.len(), header.len());
    assert_eq!(row[1..9], prepared.q0[..]);
}

#[test]
fn a_robot_of_one_coordinate_joints_keeps_its_columns() {
    let prepared = prepare(&scenario_json("iiwa-position.json")).unwrap();
    let names: Vec<String> = prepared.model.joint_names().map(str::to_owned).collect();
    let rows = prepared.scenario.row_names();
    let minors = prepared.minor_names();
    assert_eq!(
        Layout::task_on(&prepared.coordinates, &rows, &minors),
        Layout::task(&names, &rows, &minors)
    );
    assert_eq!(
        Layout::joint_space_on(&prepared.coordinates),
        Layout::joint_space(&names)
    );
    assert_eq!(prepared.coordinates.q_names(), &names[..]);
}

#[test]
fn the_default_start_is_the_neutral_configuration() {
    let mut value = planar();
    value.as_object_mut().unwrap().remove("q0");
    let prepared = prepare(&value).unwrap();
    assert_eq!(prepared.q0, prepared.model.neutral());
    assert_eq!(prepared.q0[2..4], [1.0, 0.0]);
}

#[test]
fn a_control_step_allocates_nothing() {
    for strategy in [
        Strategy::MinimumNorm,
        "stability-qp".parse().unwrap(),
        "tsid-qp".parse().unwrap(),
    ] {
        for in_stages in [false, true] {
            let mut value = planar();
            value["controller_in_rk4_stages"] = json!(in_stages);
            let prepared = prepare(&value).unwrap();
            let mut sim = Simulation::new(&prepared, strategy).unwrap();
            sim.keep_record(false);
            assert!(sim.step(None).unwrap());
            let (count, ()) = allocations_in(|| {
                for _ in 0..100 {
                    sim.step(None).unwrap();
                }
            });
            assert_eq!(count, 0, "{strategy} (in stages: {in_stages}): {count}");
        }
    }
}

#[test]
fn what_a_planar_joint_does_not_support_is_refused_by_key() {
    let with = |key: &str, value: Value| {
        let mut s = planar();
        s[key] = value;
        prepare(&s).err().unwrap()
    };
    let mut degrees = planar();
    degrees.as_object_mut().unwrap().remove("q0");
    degrees["q0_deg"] = json!([0, 0, 1, 0, 10, 20, 30, 0]);
    assert_eq!(
        prepare(&degrees).err().unwrap(),
        "test.json: `q0_deg`: joint 'base_planar' is planar (position coordinates x, y in m, \
         cos θ, sin θ); give the start in `q0` (rad, m and the planar joints' 4 coordinates)"
    );
    let e = with("secondary", json!({"joint_limits": {"gain": 1}}));
    assert!(
        e.starts_with("test.json: `secondary`: not supported on joint 'base_planar' (planar)"),
        "{e}"
    );
    let e = with(
        "plant",
        json!({"sensor_noise": {"q": 1e-4, "v": 1e-3, "seed": 1}}),
    );
    assert!(
        e.starts_with("test.json: `plant.sensor_noise`: not supported on joint 'base_planar'"),
        "{e}"
    );
    let joint = {
        let mut s = planar();
        let o = s.as_object_mut().unwrap();
        o.remove("task");
        o.remove("methods");
        s["trajectory"] =
            json!({"type": "joint", "goals": [[0, 0, 1, 0, 0, 0, 0, 0]], "durations": [1]});
        prepare(&s).err().unwrap()
    };
    assert!(
        joint.starts_with("test.json: `trajectory`: not supported on joint 'base_planar'"),
        "{joint}"
    );
    // q0 at the origin of the (cos θ, sin θ) plane has no angle: the configuration check
    // names the key and the joint; off the unit circle it is normalised
    let e = with("q0", json!([0, 0, 0, 0, 0.3, 0.6, -0.9, 0.05]));
    assert!(e.contains("`q0`") && e.contains("base_planar"), "{e}");
    let mut off = planar();
    off["q0"] = json!([0, 0, 2, 2, 0.3, 0.6, -0.9, 0.05]);
    let half = std::f64::consts::FRAC_1_SQRT_2;
    let q0 = prepare(&off).unwrap().q0;
    assert!(
        (q0[2] - half).abs() < 1e-15 && (q0[3] - half).abs() < 1e-15,
        "{q0:?}"
    );
    let e = with("q0", json!([0, 0.3, 0.6, -0.9, 0.05]));
    assert!(e.contains("`q0`"), "{e}");
}

/// Numbers of a JSON array.
fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn the_plant_is_pinocchios_forward_dynamics() {
    // tests/fixtures/scenario_joints.json (gen_scenario_joints.py): Pinocchio 4.1's aba on the
    // planar base arm at seeded states, against the plant the scenario builds
    let text = std::fs::read_to_string(root().join("tests/fixtures/scenario_joints.json")).unwrap();
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let prepared = prepare(&planar()).unwrap();
    let mut plant = rbd_sim::Plant::new(prepared.plant_model.clone(), prepared.friction.clone());
    let samples = fixture["planar"]["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 8);
    for (k, s) in samples.iter().enumerate() {
        let (q, v, tau, want) = (
            numbers(&s["q"]),
            numbers(&s["v"]),
            numbers(&s["tau"]),
            numbers(&s["ddq"]),
        );
        let mut qdd = vec![0.0; 7];
        plant.acceleration(&q, &v, &tau, &mut qdd).unwrap();
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in qdd.iter().zip(&want) {
            assert!(
                (a - b).abs() < 1e-12 * scale,
                "sample {k}: {qdd:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn sweeps_refuse_planar_and_mimic_scenarios_by_key() {
    // a sweep draws one start position per joint: both are refused naming `scenario`
    for (file, why) in [
        ("planar-base-arm.json", "a robot with a planar joint"),
        ("panda-gripper.json", "\"mimic\": true"),
    ] {
        let spec = json!({"name": "s", "scenario": file, "samples": 2, "seed": 1});
        let e = rbd_sim::sweep::spec::Spec::from_json(
            &spec.to_string(),
            &root().join("scenarios"),
            "s",
        )
        .err()
        .unwrap()
        .to_string();
        assert!(e.contains("`scenario`") && e.contains(why), "{e}");
    }
}
