//! The shipped trajectory scenarios: waypoints, an arc in space and a CSV path load, their
//! feed-forward is the derivative of their path (central differences), and the arm tracks them.

use std::path::Path;

use rbd_resolve::Strategy;
use rbd_sim::{Prepared, Scenario, Status, Trajectory, run};
use serde_json::{Value, json};

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn prepared(name: &str) -> Prepared {
    let path = root().join(format!("scenarios/{name}.json"));
    Prepared::new(Scenario::from_file(&path).unwrap(), name).unwrap()
}

fn sample(t: &dyn Trajectory, at: f64) -> [Vec<f64>; 3] {
    let n = t.dim();
    let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    t.sample(at, &mut p, &mut v, &mut a);
    [p, v, a]
}

/// ẋ_d = d x_d/dt and ẍ_d = d ẋ_d/dt by central differences at 400 times of the motion.
fn feed_forward_is_the_derivative(t: &dyn Trajectory) {
    let h = 1e-6;
    for k in 0..400 {
        let at = t.duration() * (k as f64 + 0.5) / 400.0;
        let [_, v, a] = sample(t, at);
        let [pp, vp, _] = sample(t, at + h);
        let [pm, vm, _] = sample(t, at - h);
        for i in 0..t.dim() {
            let (dv, da) = ((pp[i] - pm[i]) / (2.0 * h), (vp[i] - vm[i]) / (2.0 * h));
            assert!(
                (dv - v[i]).abs() < 1e-6 * (1.0 + v[i].abs()),
                "ẋ at {at}: {dv} vs {}",
                v[i]
            );
            assert!(
                (da - a[i]).abs() < 1e-4 * (1.0 + a[i].abs()),
                "ẍ at {at}: {da} vs {}",
                a[i]
            );
        }
    }
}

#[test]
fn shipped_trajectories_are_consistent_and_tracked() {
    for name in ["paper-waypoints", "paper-figure-eight", "iiwa-circle"] {
        let p = prepared(name);
        feed_forward_is_the_derivative(p.trajectory.as_ref());
        let s = run(&p, Strategy::MinimumNorm, None, None).unwrap().summary;
        assert_eq!(s.status, Status::Completed, "{name}");
        assert!(
            s.max_position_error.unwrap() < 1e-3,
            "{name}: {}",
            s.max_position_error.unwrap()
        );
    }
    // the waypoints are reached at rest, the circle closes, the CSV path starts at the tip
    let w = prepared("paper-waypoints");
    let [p, v, _] = sample(w.trajectory.as_ref(), 2.0);
    assert!(
        (p[0] - 0.6).abs() < 1e-12
            && (p[1] - 1.4).abs() < 1e-12
            && v.iter().all(|x| x.abs() < 1e-12)
    );
    let c = prepared("iiwa-circle");
    let [start, _, _] = sample(c.trajectory.as_ref(), 0.0);
    let [end, _, _] = sample(c.trajectory.as_ref(), 3.0);
    assert!(start.iter().zip(&end).all(|(a, b)| (a - b).abs() < 1e-12));
    assert!(prepared("paper-figure-eight").warnings.is_empty());
}

#[test]
fn bad_trajectories_name_the_key() {
    let text = std::fs::read_to_string(root().join("scenarios/paper.json")).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    let folder = root().join("scenarios");
    for (trajectory, why) in [
        (
            json!({"type": "waypoints", "points": [[0, 1]], "durations": []}),
            "one duration per point",
        ),
        (
            json!({"type": "waypoints", "points": [[0, 1, 2]], "durations": [1]}),
            "`trajectory.points[0]`",
        ),
        (
            json!({"type": "waypoints", "points": [[0, 1]], "durations": [0]}),
            "`trajectory.durations`",
        ),
        (
            json!({"type": "arc", "center": [0, 0], "angle": 1, "normal": [0, 0, 1], "duration": 1}),
            "give no normal",
        ),
        (
            json!({"type": "csv", "file": "data/none.csv"}),
            "`trajectory.file`: cannot read",
        ),
    ] {
        let mut s = base.clone();
        s["trajectory"] = trajectory;
        let e = Scenario::from_json(&s.to_string(), &folder, "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains(why), "{e}");
    }
}
