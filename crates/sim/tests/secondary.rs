//! Secondary objectives in closed loop (docs/methods.md, "Secondary objectives"): each
//! objective lowers its cost (manipulability: raises w) against the same run without it, the
//! task is tracked as well within a stated bound, an objective with gain 0 and no damping is
//! the run without the key bit for bit, the dense and recursive paths give the same torque with
//! objectives, and bad `secondary` keys are refused naming the key.

use std::path::PathBuf;

use rbd_core::{Data, forward_kinematics, frame_placement};
use rbd_jacobian::Task;
use rbd_resolve::Strategy;
use rbd_sim::secondary::{
    JointLimitObjective, PostureObjective, RestPosture, SecondaryObjectives, SecondarySpec,
};
use rbd_sim::workload::random_states;
use rbd_sim::{Prepared, QuinticLine, ResolvePath, ResolvedAcceleration, Scenario, Summary, run};
use serde_json::{Value, json};

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// The shipped scenario `name` with its `secondary` key replaced by `secondary` (removed when
/// `Value::Null`).
fn prepared(name: &str, secondary: Value) -> Prepared {
    let text = std::fs::read_to_string(folder().join(format!("{name}.json"))).unwrap();
    let mut file: Value = serde_json::from_str(&text).unwrap();
    let map = file.as_object_mut().unwrap();
    if secondary.is_null() {
        map.remove("secondary");
    } else {
        map.insert("secondary".into(), secondary);
    }
    let scenario = Scenario::from_json(&file.to_string(), &folder(), name).unwrap();
    Prepared::new(scenario, name).unwrap()
}

fn summary(p: &Prepared, method: &str) -> Summary {
    let strategy: Strategy = method.parse().unwrap();
    run(p, strategy, None, None).unwrap().summary
}

/// Mean cost of the one objective of a run.
fn mean_cost(s: &Summary) -> f64 {
    let m = s.secondary_costs.expect("a run with `secondary`").mean;
    m.joint_limits.or(m.posture).or(m.manipulability).unwrap()
}

/// Tracking with the objective: the largest position error grows by at most half (the
/// objective changes q(t) and with it the zero-order-hold error of the 2 ms control period,
/// never the task: J(I − J⁺J)φ = 0) and stays below 0.5 mm on these motions.
fn assert_tracking_kept(with: &Summary, without: &Summary) {
    assert!(
        with.max_position_error.unwrap() <= 1.5 * without.max_position_error.unwrap() + 1e-6
            && with.max_position_error.unwrap() < 5e-4,
        "{}: max position error {:e} with the objective, {:e} without",
        with.method,
        with.max_position_error.unwrap(),
        without.max_position_error.unwrap()
    );
    if let (Some(a), Some(b)) = (with.max_orientation_error, without.max_orientation_error) {
        assert!(
            a <= 1.5 * b + 1e-6,
            "{}: orientation error {a:e} vs {b:e}",
            with.method
        );
    }
}

#[test]
fn joint_limit_barrier_keeps_the_circle_inside_the_limits() {
    // the same run without it: gain 0 and no damping (the cost is measured, φ = 0)
    let off = prepared("iiwa-limits", json!({"joint_limits": 0, "damping": 0}));
    let on = prepared("iiwa-limits", json!({"joint_limits": 400}));
    for method in ["minimum-norm", "damped-torque", "unweighted-null-space"] {
        let (without, with) = (summary(&off, method), summary(&on, method));
        let (before, after) = (
            without.limit_violations_by_kind.position,
            with.limit_violations_by_kind.position,
        );
        assert!(
            before > 500,
            "{method}: the scenario must leave the limits without it: {before}"
        );
        assert!(
            after * 5 < before,
            "{method}: {before} → {after} steps outside position limits"
        );
        assert!(
            mean_cost(&with) < 0.1 * mean_cost(&without),
            "{method}: barrier cost {} → {}",
            mean_cost(&without),
            mean_cost(&with)
        );
        assert_tracking_kept(&with, &without);
    }
    // minimum-norm and the blended switch stay strictly inside
    assert_eq!(summary(&on, "minimum-norm").limit_violations, 0);
    assert_eq!(summary(&on, "blended-switching").limit_violations, 0);
}

#[test]
fn posture_objective_lowers_its_cost() {
    let off = prepared("iiwa-posture", json!({"posture": 0, "damping": 0}));
    // the shipped scenario's own objective
    let on = prepared(
        "iiwa-posture",
        json!({"posture": {"gain": 16, "rest": "q0"}}),
    );
    for method in [
        "minimum-norm",
        "damped-torque",
        "unweighted-null-space",
        "blended-switching",
    ] {
        let (without, with) = (summary(&off, method), summary(&on, method));
        assert!(
            mean_cost(&with) < 0.9 * mean_cost(&without),
            "{method}: posture cost {} → {}",
            mean_cost(&without),
            mean_cost(&with)
        );
        assert_tracking_kept(&with, &without);
    }
}

#[test]
fn manipulability_ascent_raises_w() {
    let off = prepared(
        "iiwa-manipulability",
        json!({"manipulability": 0, "damping": 0}),
    );
    let on = prepared("iiwa-manipulability", json!({"manipulability": 200}));
    for method in ["minimum-norm", "stability-switching", "blended-switching"] {
        let (without, with) = (summary(&off, method), summary(&on, method));
        let (a, b) = (mean_cost(&without), mean_cost(&with));
        assert!(b > 1.02 * a, "{method}: mean w {a} → {b}");
        let (la, lb) = (
            without
                .secondary_costs
                .unwrap()
                .last
                .manipulability
                .unwrap(),
            with.secondary_costs.unwrap().last.manipulability.unwrap(),
        );
        assert!(lb > la, "{method}: final w {la} → {lb}");
        assert_tracking_kept(&with, &without);
    }
}

#[test]
fn gain_zero_without_damping_is_the_run_without_the_key() {
    let none = prepared("iiwa-limits", Value::Null);
    assert!(none.scenario.secondary.is_none());
    let zero = prepared(
        "iiwa-limits",
        json!({"joint_limits": 0, "posture": 0, "manipulability": 0, "damping": 0}),
    );
    for method in ["minimum-norm", "stability-switching", "damped-torque"] {
        let plain = summary(&none, method);
        assert!(plain.secondary_costs.is_none());
        let json = serde_json::to_value(&plain).unwrap();
        assert!(
            json.get("secondary_costs").is_none(),
            "no key without `secondary`"
        );
        let mut measured = summary(&zero, method);
        let costs = measured.secondary_costs.take().unwrap();
        assert!(costs.mean.joint_limits.unwrap() > 0.0 && costs.mean.manipulability.unwrap() > 0.0);
        assert_eq!(measured, plain, "{method}");
    }
}

#[test]
fn dense_and_recursive_paths_agree_with_objectives() {
    let model = rbd_core::Model::from_urdf_file(folder().join("../robots/iiwa.urdf")).unwrap();
    let frame = model.frame_index("lbr_iiwa_link_7").unwrap();
    let states = random_states(&model, 6, 7);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &states[0][0]);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    let spec = SecondarySpec {
        joint_limits: Some(JointLimitObjective {
            gain: 400.0,
            margin: 0.1,
        }),
        posture: Some(PostureObjective {
            gain: 16.0,
            rest: RestPosture::MidRange,
        }),
        manipulability: Some(50.0),
        damping: 8.0,
    };
    for strategy in [
        Strategy::MinimumNorm,
        Strategy::StabilitySwitching,
        Strategy::BlendedSwitching { horizon: 0.02 },
        Strategy::DampedTorque { beta: 0.5 },
        Strategy::HollerbachSuh,
    ] {
        let mut torques = Vec::new();
        for path in [ResolvePath::Dense, ResolvePath::Recursive] {
            let task = Task::position_3d(&model, "lbr_iiwa_link_7").unwrap();
            let mut c = ResolvedAcceleration::new(
                &model,
                task,
                strategy,
                vec![256.0; 3],
                vec![32.0; 3],
                start,
            );
            c.path = path;
            let mut plain = Vec::new();
            let mut with = Vec::new();
            for (k, [q, v, _]) in states.iter().enumerate() {
                c.set_secondary(None);
                plain.push(
                    c.torque(&model, &mut data, &trajectory, 0.1 * k as f64, q, v)
                        .unwrap()
                        .to_vec(),
                );
                c.set_secondary(Some(
                    SecondaryObjectives::new(&model, c.task(), &spec, &states[0][0]).unwrap(),
                ));
                with.push(
                    c.torque(&model, &mut data, &trajectory, 0.1 * k as f64, q, v)
                        .unwrap()
                        .to_vec(),
                );
            }
            // the objectives change τ (else this test would test nothing)
            let change = plain
                .iter()
                .zip(&with)
                .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
                .fold(0.0, f64::max);
            assert!(
                change > 1e-3,
                "{strategy} {path:?}: objectives changed τ by {change:e} only"
            );
            torques.push(with);
        }
        // worst measured: 3e-11 for Hollerbach–Suh (the recursive path's least-squares form of
        // [M(I − J⁺J)]⁺ against the dense pseudoinverse, conditioned as M(I − J⁺J)), 2e-15 for
        // the others
        let limit = if strategy == Strategy::HollerbachSuh {
            1e-10
        } else {
            1e-13
        };
        for (a, b) in torques[0].iter().zip(&torques[1]) {
            let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let err = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(
                err < limit * scale,
                "{strategy}: dense and recursive τ differ by {err:e}"
            );
        }
    }
}

#[test]
fn bad_secondary_keys_are_refused_naming_the_key() {
    let cases = [
        (json!(5), "`secondary`: expected an object"),
        (json!({}), "`secondary`: no objective"),
        (json!({"joint_limit": 3}), "unknown key `joint_limit`"),
        (json!({"joint_limits": -1}), "`secondary.joint_limits`"),
        (
            json!({"joint_limits": {"gain": 1, "margin": 0.7}}),
            "`secondary.joint_limits.margin`",
        ),
        (json!({"joint_limits": {"margin": 0.1}}), "missing `gain`"),
        (
            json!({"posture": {"gain": 1, "q_deg": [1, 2]}}),
            "`secondary.posture.q`: expected one position per joint (7), found 2",
        ),
        (
            json!({"posture": {"gain": 1, "rest": "middle"}}),
            "`secondary.posture.rest`",
        ),
        (
            json!({"posture": {"gain": 1, "rest": "q0", "q": [0, 0, 0, 0, 0, 0, 0]}}),
            "not several",
        ),
        (
            json!({"posture": {"gain": 1, "stiffness": 2}}),
            "`secondary.posture`: unknown key `stiffness`",
        ),
        (
            json!({"manipulability": "high"}),
            "`secondary.manipulability`",
        ),
        (
            json!({"manipulability": 1, "damping": -1.0}),
            "`secondary.damping`",
        ),
    ];
    let text = std::fs::read_to_string(folder().join("iiwa-limits.json")).unwrap();
    for (secondary, expected) in cases {
        let mut file: Value = serde_json::from_str(&text).unwrap();
        file["secondary"] = secondary.clone();
        let err = Scenario::from_json(&file.to_string(), &folder(), "x")
            .map_err(|e| e.to_string())
            .and_then(|s| Prepared::new(s, "x").map(|_| ()).map_err(|e| e.to_string()))
            .map(|_| ())
            .expect_err(&format!("{secondary} must be refused"));
        assert!(err.contains(expected), "{secondary}: {err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
    }
}

#[test]
fn objectives_built_in_code_are_checked_too() {
    let model = rbd_core::Model::from_urdf_file(folder().join("../robots/iiwa.urdf")).unwrap();
    let task = Task::position_3d(&model, "lbr_iiwa_link_7").unwrap();
    let q0 = [0.0; 7];
    let base = SecondarySpec {
        joint_limits: Some(JointLimitObjective {
            gain: 1.0,
            margin: 0.1,
        }),
        ..SecondarySpec::default()
    };
    let bad = [
        (
            SecondarySpec {
                damping: f64::NAN,
                ..base.clone()
            },
            "`secondary.damping`",
        ),
        (
            SecondarySpec {
                joint_limits: Some(JointLimitObjective {
                    gain: 1.0,
                    margin: 0.0,
                }),
                ..base.clone()
            },
            "`secondary.joint_limits.margin`",
        ),
        (
            SecondarySpec {
                manipulability: Some(-1.0),
                ..base.clone()
            },
            "`secondary.manipulability`",
        ),
        (
            SecondarySpec {
                posture: Some(PostureObjective {
                    gain: 1.0,
                    rest: RestPosture::Given(vec![f64::INFINITY; 7]),
                }),
                ..base.clone()
            },
            "`secondary.posture.q`",
        ),
    ];
    for (spec, expected) in bad {
        let err = SecondaryObjectives::new(&model, &task, &spec, &q0)
            .err()
            .expect("refused");
        assert!(err.to_string().contains(expected), "{err}");
    }
    assert!(SecondaryObjectives::new(&model, &task, &base, &q0).is_ok());
}
