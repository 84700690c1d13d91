//! Orientation paths in closed loop (docs/methods.md, "Orientation paths"): on
//! `scenarios/iiwa-pose-slerp.json` the feed-forward of the shipped path is the derivative of
//! R_d, the arm follows the path about as closely as it holds a fixed orientation
//! (`iiwa-pose`), the goals are reached (checked by forward kinematics, not by the
//! controller's own error), and without the feed-forward the error grows a hundredfold; a planar
//! arm's rz row follows a turn about z; bad `orientation` keys are refused by name.

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_jacobian::orientation_error;
use rbd_resolve::Strategy;
use rbd_sim::trajectory::OrientationSample;
use rbd_sim::{Prepared, Scenario, Status, Summary, Trajectory, run};
use serde_json::{Value, json};

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario_json(name: &str) -> Value {
    let text = std::fs::read_to_string(root().join(format!("scenarios/{name}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let folder = root().join("scenarios");
    let scenario =
        Scenario::from_json(&value.to_string(), &folder, "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "test.json").map_err(|e| e.to_string())
}

fn run_summary(prepared: &Prepared, method: &str) -> (Summary, rbd_sim::Record) {
    let result = run(prepared, method.parse::<Strategy>().unwrap(), None, None).unwrap();
    (result.summary, result.record)
}

/// `world_R_frame` of `frame` at `q`.
fn rotation_at(model: &Model, frame: &str, q: &[f64]) -> Matrix3<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let f = rbd_jacobian::frame_id(model, frame).unwrap();
    frame_placement(model, &data, f).rotation
}

fn rpy(deg: [f64; 3]) -> Matrix3<f64> {
    let [r, p, y] = deg.map(f64::to_radians);
    *Rotation3::from_euler_angles(r, p, y).matrix()
}

/// The orientation rows' feed-forward without its rate terms: R_d moves, ω_d = α_d = 0.
struct WithoutFeedForward(Box<dyn Trajectory>);

impl Trajectory for WithoutFeedForward {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn duration(&self) -> f64 {
        self.0.duration()
    }
    fn sample(&self, t: f64, p: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        self.0.sample(t, p, v, a);
    }
    fn sample_orientation(&self, t: f64, out: &mut OrientationSample) -> bool {
        self.0.sample_orientation(t, out);
        out.angular_velocity = Vector3::zeros();
        out.angular_acceleration = Vector3::zeros();
        true
    }
}

#[test]
fn shipped_orientation_path_is_differentiated_exactly() {
    let p = prepare(&scenario_json("iiwa-pose-slerp")).unwrap();
    let trajectory = p.trajectory.as_ref();
    assert_eq!(trajectory.duration(), 2.0);
    let sample = |t: f64| {
        let mut out = OrientationSample::default();
        assert!(trajectory.sample_orientation(t, &mut out));
        out
    };
    let h = 1e-6;
    // 400 instants and the join at 1 s; the jerk steps there, so α's difference is O(h)
    for t in (0..400)
        .map(|k| 2.0 * (k as f64 + 0.5) / 400.0)
        .chain([1.0])
    {
        let (plus, minus, at) = (sample(t + h), sample(t - h), sample(t));
        let omega = orientation_error(&plus.rotation, &minus.rotation) / (2.0 * h);
        let alpha = (plus.angular_velocity - minus.angular_velocity) / (2.0 * h);
        assert!(
            (omega - at.angular_velocity).norm() < 1e-8,
            "ω at {t}: {omega} vs {}",
            at.angular_velocity
        );
        assert!(
            (alpha - at.angular_acceleration).norm() < 1e-5 + 1e-3 * f64::from(t == 1.0),
            "α at {t}: {alpha} vs {}",
            at.angular_acceleration
        );
    }
    // it starts at the tip's orientation at q₀ and meets both goals at rest
    let start = p.start_pose.rotation;
    assert!(orientation_error(&start, &sample(0.0).rotation).norm() < 1e-15);
    for (t, goal) in [
        (1.0, rpy([0.0, 180.0, 0.0])),
        (2.0, rpy([20.0, 160.0, 45.0])),
    ] {
        let s = sample(t);
        assert!(
            orientation_error(&goal, &s.rotation).norm() < 1e-12,
            "goal at {t}"
        );
        assert!(s.angular_velocity.norm() < 1e-12);
    }
}

#[test]
fn a_pose_task_tracks_its_orientation_path() {
    let slerp = prepare(&scenario_json("iiwa-pose-slerp")).unwrap();
    let held = prepare(&scenario_json("iiwa-pose")).unwrap();
    let frame = "lbr_iiwa_link_7";
    for method in ["minimum-norm", "stability-switching"] {
        let (s, record) = run_summary(&slerp, method);
        let (h, _) = run_summary(&held, method);
        assert_eq!(s.status, Status::Completed, "{method}");
        let (max, last) = (
            s.max_orientation_error.unwrap(),
            s.final_orientation_error.unwrap(),
        );
        // the path turns by 30° then 49° in 1 s each; the error stays at the level of holding
        // a fixed orientation while the position moves (iiwa-pose: 7.9e-5 rad)
        let held_max = h.max_orientation_error.unwrap();
        assert!(
            max < 3e-4 && max < 3.0 * held_max,
            "{method}: {max} vs held {held_max}"
        );
        assert!(last < 3e-4, "{method}: final {last}");
        assert!(
            s.max_position_error.unwrap() < 1e-4,
            "{method}: {}",
            s.max_position_error.unwrap()
        );
        // forward kinematics at 1 s and at the end: the goals themselves
        let model = &slerp.model;
        let at = |t: f64| {
            let k = record
                .time
                .iter()
                .position(|&x| (x - t).abs() < 1e-9)
                .unwrap();
            rotation_at(model, frame, record.q_at(k))
        };
        let miss1 = orientation_error(&rpy([0.0, 180.0, 0.0]), &at(1.0)).norm();
        let miss2 = orientation_error(&rpy([20.0, 160.0, 45.0]), &at(2.0)).norm();
        assert!(miss1 < 3e-4 && miss2 < 3e-4, "{method}: {miss1}, {miss2}");
    }
    // at rest after the path the error decays (K_p = 256, K_v = 32: critically damped at
    // 16 rad/s): 0.5 s later it is below 1/50 of its value at the end of the path
    let (at_end, _) = run_summary(&slerp, "minimum-norm");
    let at_end = at_end.final_orientation_error.unwrap();
    let mut value = scenario_json("iiwa-pose-slerp");
    value["duration"] = json!(2.5);
    let settled = prepare(&value).unwrap();
    let (s, record) = run_summary(&settled, "minimum-norm");
    let end = rotation_at(&settled.model, frame, record.q_at(record.len() - 1));
    let miss = orientation_error(&rpy([20.0, 160.0, 45.0]), &end).norm();
    assert!(
        s.final_orientation_error.unwrap() < at_end / 50.0 && miss < at_end / 50.0,
        "{s:?}, {miss} vs {at_end}"
    );
    // without ω_d and α_d the rows lag the moving R_d: a hundred times the error at least
    // (0.19 rad against 1.4e-4)
    let mut lagging = prepare(&scenario_json("iiwa-pose-slerp")).unwrap();
    let inner = std::mem::replace(
        &mut lagging.trajectory,
        Box::new(rbd_sim::QuinticLine::new(vec![], vec![], 1.0)),
    );
    lagging.trajectory = Box::new(WithoutFeedForward(inner));
    let (lag, _) = run_summary(&lagging, "minimum-norm");
    let (with, _) = run_summary(&slerp, "minimum-norm");
    let (lag_max, with_max) = (
        lag.max_orientation_error.unwrap(),
        with.max_orientation_error.unwrap(),
    );
    assert!(lag_max > 100.0 * with_max, "{lag_max} vs {with_max}");
}

#[test]
fn a_planar_rz_row_follows_a_turn_about_z() {
    // the paper's arm: x and the tip's angle (redundancy 1), x along a minimum-jerk line and
    // the angle turned by 40° over 2 s
    let mut value = scenario_json("paper");
    value["task"] = json!(["x", "rz"]);
    value["trajectory"] = json!({"type": "quintic-line", "end": [-0.6], "duration": 2.0});
    value["methods"] = json!(["minimum-norm", "stability-switching"]);
    let base = prepare(&value).unwrap();
    let start = base.start_pose.rotation;
    let goal = Rotation3::from_euler_angles(0.0, 0.0, 40f64.to_radians()).matrix() * start;
    let q = UnitQuaternion::from_matrix(&goal);
    value["orientation"] = json!({"goal_quaternion": [q.i, q.j, q.k, q.w], "duration": 2.0});
    let prepared = prepare(&value).unwrap();
    let model = &prepared.model;
    for method in ["minimum-norm", "stability-switching"] {
        let (s, record) = run_summary(&prepared, method);
        assert_eq!(s.status, Status::Completed, "{method}");
        assert!(s.max_orientation_error.unwrap() < 1e-3, "{method}: {s:?}");
        let end = rotation_at(model, "tip", record.q_at(record.len() - 1));
        let turned = orientation_error(&end, &start);
        assert!(
            (turned.z - 40f64.to_radians()).abs() < 1e-4 && turned.xy().norm() < 1e-9,
            "{method}: turned by {turned}"
        );
    }
    // a tilt is out of a planar arm's reach: refused before the run, naming the key
    let tilt = UnitQuaternion::from_matrix(&(rpy([10.0, 0.0, 0.0]) * start));
    value["orientation"] =
        json!({"goal_quaternion": [tilt.i, tilt.j, tilt.k, tilt.w], "duration": 2.0});
    let e = prepare(&value).err().unwrap();
    assert!(
        e.contains("`orientation.goal_quaternion`") && e.contains("world z axis"),
        "{e}"
    );
}

#[test]
fn bad_orientation_keys_are_named() {
    let base = scenario_json("iiwa-pose-slerp");
    let with = |orientation: Value| {
        let mut v = base.clone();
        v["orientation"] = orientation;
        prepare(&v).err().unwrap_or_else(|| panic!("accepted {v}"))
    };
    for (orientation, needle) in [
        (
            json!({"goal_rpy_deg": [0, 180, 0]}),
            "`orientation.duration`",
        ),
        (
            json!({"goal_rpy_deg": [0, 180, 0], "goal_quaternion": [0, 0, 0, 1], "duration": 1}),
            "exactly one of `goal_rpy_deg`",
        ),
        (
            json!({"goal_rpy_deg": [0, 180, 0], "duration": -1}),
            "`orientation.duration`",
        ),
        (
            json!({"goal_quaternion": [0, 0, 0, 0], "duration": 1}),
            "`orientation.goal_quaternion`",
        ),
        (
            json!({"goal_rpy_deg": [0, 180, 0], "durations": [1], "duration": 1}),
            "`orientation.durations`",
        ),
        (
            json!({"waypoints": [{"rpy_deg": [0, 180, 0]}], "durations": [1, 2]}),
            "1 waypoints, 2 durations",
        ),
        (
            json!({"waypoints": [{"rpy_deg": [0, 180, 0]}, {"rpy": [0, 0, 0]}], "durations": [1, 1]}),
            "rpy",
        ),
        (
            json!({"waypoints": [{"rpy_deg": [0, 180, 0]}, {}], "durations": [1, 1]}),
            "`orientation.waypoints[1]`",
        ),
        (
            json!({"waypoints": [{"rpy_deg": [0, 180, 0]}], "durations": [0]}),
            "`orientation.durations[0]`",
        ),
        (
            json!({"goal_rpy_deg": [0, 180, 0], "duration": 1, "waypoints": []}),
            "not both",
        ),
        (json!({"duration": 1}), "`orientation`: expected a goal"),
        (json!({"goal_rpy_deg": [0, 180, 0], "speed": 1}), "speed"),
        // half a turn from the second goal back: no unique shortest rotation
        (
            json!({"waypoints": [{"rpy_deg": [0, 180, 0]}, {"rpy_deg": [0, 180, 180]}], "durations": [1, 1]}),
            "`orientation.waypoints[1]` turns by 180.0°",
        ),
    ] {
        let e = with(orientation.clone());
        assert!(e.contains(needle), "{orientation}: `{needle}` not in {e}");
    }
    // a task without orientation rows has nothing to follow the path
    let mut position = base.clone();
    position["task"] = json!("position");
    let e = prepare(&position).err().unwrap();
    assert!(
        e.contains("`orientation`: the task has no orientation row"),
        "{e}"
    );
    // the scenario lasts as long as the longer motion
    let mut longer = base.clone();
    longer["orientation"] = json!({"goal_rpy_deg": [0, 180, 0], "duration": 3.0});
    assert_eq!(prepare(&longer).unwrap().scenario.duration, 3.0);
}
