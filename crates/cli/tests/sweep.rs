//! A sweep over what users type: random eval vectors and random scenario files. Whatever the
//! input, the answer is an error, or a result in which every number is finite, every list has
//! its expected length, and every run is labelled with the method and parameters it ran.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use common::{rbd_sim, root};
use proptest::prelude::*;
use rbd_cli::commands::{EvalArgs, evaluate_states, write_comparison};
use rbd_resolve::Strategy as Method;
use rbd_sim::file_stem;
use rbd_sim::{Prepared, Scenario, Status};
use serde_json::Value;

/// A number as a user might type it: ordinary, large, tiny, or beyond f64.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-4.0..4.0f64).prop_map(|x| x.to_string()),
        2 => (-1e4..1e4f64).prop_map(|x| format!("{x:e}")),
        2 => prop::sample::select(vec!["1e150", "-1e150", "1e200", "1e308", "-1e308", "1e-300", "0", "-0"])
            .prop_map(str::to_owned),
        1 => prop::sample::select(vec!["nan", "inf", "-inf", "x", "", "1e400", "0x1"]).prop_map(str::to_owned),
    ]
}

/// A comma-separated vector of `n` values, or now and then of a wrong length.
fn vector(n: usize) -> impl Strategy<Value = String> {
    prop_oneof![8 => Just(n), 1 => Just(n - 1), 1 => Just(n + 1)]
        .prop_flat_map(|len| prop::collection::vec(token(), len))
        .prop_map(|v| v.join(","))
}

/// Whether a vector text would be accepted as input: `n` finite numbers.
fn valid(text: &str, n: usize) -> bool {
    let values: Vec<Option<f64>> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok())
        .collect();
    values.len() == n && values.iter().all(|x| x.is_some_and(f64::is_finite))
}

/// Every number in `value` is finite and nothing is `null` (serde_json writes a non-finite
/// float as `null`).
fn all_finite(value: &Value) -> bool {
    match value {
        Value::Null => false,
        Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        Value::Array(items) => items.iter().all(all_finite),
        Value::Object(map) => map.values().all(all_finite),
        Value::Bool(_) | Value::String(_) => true,
    }
}

fn eval_case() -> impl Strategy<Value = (&'static str, usize, [Option<String>; 4])> {
    prop::sample::select(vec![("planar3.urdf", 3usize), ("iiwa.urdf", 7)]).prop_flat_map(
        |(robot, n)| {
            (
                Just(robot),
                Just(n),
                [
                    vector(n).prop_map(Some).boxed(),
                    prop::option::of(vector(n)).boxed(),
                    prop::option::of(vector(n)).boxed(),
                    prop::option::of(vector(n)).boxed(),
                ],
            )
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// `eval` in the library: an answer only for valid inputs, and then every number finite and
    /// every quantity its size; otherwise an error naming the flag or the quantity.
    #[test]
    fn eval_answers_only_with_finite_results((robot, n, [q, v, a, tau]) in eval_case()) {
        let args = EvalArgs {
            urdf: root().join("robots").join(robot),
            q: q.clone(),
            v: v.clone(),
            a: a.clone(),
            tau: tau.clone(),
            ..EvalArgs::default()
        };
        let inputs_valid = [&q, &v, &a, &tau].iter().all(|x| x.as_deref().is_none_or(|t| valid(t, n)));
        match evaluate_states(&args) {
            Ok((model, results)) => {
                prop_assert!(inputs_valid, "accepted {q:?} {v:?} {a:?} {tau:?}");
                prop_assert_eq!(results.len(), 1);
                let e = &results[0];
                let names: Vec<&str> = model.joint_names().collect();
                prop_assert_eq!(&e.joint_names, &names);
                prop_assert_eq!(e.tau.len(), n);
                prop_assert_eq!(e.mass_matrix.len(), n);
                prop_assert_eq!(e.jacobian.len(), 6);
                prop_assert!(e.jacobian.iter().chain(&e.mass_matrix).all(|r| r.len() == n));
                prop_assert_eq!(e.ddq.as_ref().map(Vec::len), tau.as_ref().map(|_| n));
                prop_assert!(all_finite(&serde_json::to_value(e).unwrap()), "{e:?}");
            }
            Err(message) => {
                prop_assert!(!message.is_empty());
                if inputs_valid {
                    prop_assert!(message.contains("not a finite number"), "{message}");
                } else {
                    prop_assert!(message.starts_with("--"), "{message}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// `eval --json` through the binary: exit 0 only with a JSON object whose numbers are all
    /// finite (no `null`).
    #[test]
    fn eval_json_never_exits_zero_with_a_null((robot, _n, [q, v, a, tau]) in eval_case()) {
        let urdf = format!("robots/{robot}");
        let mut args = vec!["eval", "--urdf", &urdf, "--json"];
        for (flag, value) in [("--q", &q), ("--v", &v), ("--a", &a), ("--tau", &tau)] {
            if let Some(value) = value {
                args.extend([flag, value.as_str()]);
            }
        }
        let out = rbd_sim(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        if out.status.success() {
            let json: Value = serde_json::from_slice(&out.stdout).unwrap();
            prop_assert!(all_finite(&json), "{json}");
        } else {
            prop_assert!(out.stdout.is_empty());
            prop_assert_eq!(stderr.trim_end().lines().count(), 1, "{}", stderr);
        }
    }
}

/// A method as a scenario file lists it, sometimes with parameters out of range.
fn method() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(Method::NAMES.to_vec()).prop_map(str::to_owned),
        (0.5..100.0f64).prop_map(|a| format!("norm-switching:alpha={a:.3}")),
        (-0.05..1.05f64).prop_map(|b| format!("damped-torque:beta={b:.3}")),
        (-0.05..1.05f64).prop_map(|g| format!("damped-null-space:gamma={g:.3}")),
        Just("norm-switching:alpha=5,fallback=pseudoinverse".to_owned()),
    ]
}

/// One of `usual` nine times in ten, else one of `unusual`.
fn mostly(usual: &[&'static str], unusual: &[&'static str]) -> BoxedStrategy<&'static str> {
    prop_oneof![
        9 => prop::sample::select(usual.to_vec()),
        1 => prop::sample::select(unusual.to_vec()),
    ]
    .boxed()
}

/// A scenario file for planar3 or the iiwa with random fields.
fn scenario_text() -> impl Strategy<Value = String> {
    let robot = prop::sample::select(vec![
        ("planar3.urdf", "tip", 3usize),
        ("iiwa.urdf", "lbr_iiwa_link_7", 7),
    ]);
    let task = prop::sample::select(vec![
        ("\"planar\"", 2usize),
        ("\"position\"", 3),
        ("\"pose\"", 3),
        ("[\"x\", \"y\", \"rz\"]", 2),
        ("[\"x\", \"y\", \"z\", \"rz\"]", 3),
        ("[\"x\", \"y\", \"rz\", \"rx\"]", 2),
    ]);
    (robot, task).prop_flat_map(|((urdf, tip, n), (task, dim))| {
        (
            prop::collection::vec(-2.5..2.5f64, n),
            prop::collection::vec(-3.0..3.0f64, dim),
            prop::bool::ANY,
            mostly(&["0.001", "0.002", "0.005"], &["0.003", "0.0021", "0", "-0.001"]),
            prop::sample::select(vec!["0.01", "0.03", "0.06", "0.1"]),
            (0.0..400.0f64, -1.0..50.0f64),
            prop::collection::vec(method(), 1..4),
            prop::sample::select(vec!["ignore", "report", "stop", "saturate"]),
            prop::sample::select(vec!["1e9", "100", "1e4"]),
            mostly(&["sweep", "sweep-2.b_c"], &["../x", "", "a b"]),
            prop::sample::select(vec!["1", "2", "7"]),
        )
            .prop_map(move |(q0, motion, quintic, step, duration, (kp, kv), methods, limits, divergence, name, every)| {
                let list = |x: &[f64]| x.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>().join(", ");
                let trajectory = if quintic {
                    format!(r#"{{"type": "quintic-line", "end": [{}], "duration": {duration}}}"#, list(&motion))
                } else {
                    format!(r#"{{"type": "bang-bang-line", "acceleration": [{}], "duration": {duration}}}"#, list(&motion))
                };
                let methods: Vec<String> = methods.iter().map(|m| format!("{m:?}")).collect();
                format!(
                    r#"{{"name": "{name}", "urdf": "{urdf}", "tip_frame": "{tip}", "task": {task},
                        "q0": [{q0}], "trajectory": {trajectory}, "gains": {{"kp": {kp:.2}, "kv": {kv:.2}}},
                        "step": {step}, "methods": [{methods}], "joint_limits": "{limits}",
                        "divergence_torque": {divergence}, "record_every": {every}}}"#,
                    q0 = list(&q0),
                    methods = methods.join(", ")
                )
            })
    })
}

static CASE: AtomicUsize = AtomicUsize::new(0);

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// A scenario is refused, or every method runs and writes its own files, and each summary
    /// carries its method's label and finite numbers, and says why a run stopped early.
    #[test]
    fn every_run_is_labelled_finite_and_complete(text in scenario_text()) {
        let robots = root().join("robots");
        // a refusal is an answer; what is checked below is what is accepted
        let Ok(scenario) = Scenario::from_json(&text, &robots, "sweep") else {
            return Ok(());
        };
        let Ok(prepared) = Prepared::new(scenario, "sweep.json") else {
            return Ok(());
        };
        let folder = std::env::temp_dir().join(format!(
            "rbd-sim-sweep-{}-{}",
            std::process::id(),
            CASE.fetch_add(1, Ordering::Relaxed)
        ));
        let summaries = write_comparison(&prepared, &folder, true);
        prop_assert!(summaries.is_ok(), "{text}: {summaries:?}");
        let summaries = summaries.unwrap();
        let methods = &prepared.scenario.methods;
        prop_assert_eq!(summaries.len(), methods.len());
        let has_orientation = prepared.scenario.task.iter().any(|r| r.is_angular());
        for (s, &method) in summaries.iter().zip(methods) {
            // labelled with what it ran, and its own files
            prop_assert_eq!(s.method.parse::<Method>().ok(), Some(method));
            prop_assert_eq!(&s.file_stem, &file_stem(method));
            for ext in ["csv", "svg"] {
                let file = folder.join(format!("{}.{ext}", s.file_stem));
                prop_assert!(file.is_file(), "{} missing", file.display());
            }
            // numbers finite, fractions fractions, errors in their own units
            for x in [s.peak_torque, s.rms_torque, s.torque_squared_integral, s.peak_stability_index.unwrap(),
                      s.final_position_error.unwrap(), s.max_position_error.unwrap(), s.simulated_time] {
                prop_assert!(x.is_finite(), "{s:?}");
            }
            prop_assert!((0.0..=1.0).contains(&s.positive_index_fraction.unwrap()));
            prop_assert_eq!(s.max_orientation_error.is_some(), has_orientation);
            prop_assert!(s.max_orientation_error.is_none_or(f64::is_finite));
            prop_assert!(s.steps <= prepared.steps + 1);
            prop_assert!(s.steps >= 1 || s.status != Status::Completed);
            prop_assert_eq!(s.steps == 0, s.notes.iter().any(|n| n.contains("before its first step")));
            match s.status {
                Status::Completed => {
                    prop_assert_eq!(s.steps, prepared.steps + 1);
                    prop_assert!(s.stop_reason.is_none() && s.diverged_at.is_none());
                    prop_assert!((s.simulated_time - prepared.scenario.duration).abs() < 1e-9);
                }
                // a sweep never stops a run by hand
                Status::Stopped => prop_assert!(false, "a sweep run stopped by hand: {s:?}"),
                Status::Diverged | Status::LimitReached => {
                    prop_assert!(s.stop_reason.as_deref().is_some_and(|r| !r.is_empty()), "{s:?}");
                    prop_assert!(s.diverged_at.is_some());
                }
            }
            if s.joint_limits == rbd_sim::JointLimitPolicy::Saturate {
                let limit = prepared.model.joints().iter().map(|j| j.limits.effort).fold(0.0, f64::max);
                prop_assert!(s.peak_torque <= limit, "{s:?}");
            }
            // the CSV: every K-th step (and the last scheduled one), every value finite
            let csv = std::fs::read_to_string(folder.join(format!("{}.csv", s.file_stem))).unwrap();
            let every = prepared.scenario.record_every as usize;
            let written = (0..s.steps).filter(|k| k % every == 0 || *k == prepared.steps).count();
            prop_assert_eq!(csv.lines().count(), 1 + written);
            let columns = csv.lines().next().unwrap().split(',').count();
            for row in csv.lines().skip(1) {
                let values: Vec<&str> = row.split(',').collect();
                prop_assert_eq!(values.len(), columns);
                prop_assert!(values.iter().all(|x| x.parse::<f64>().is_ok_and(f64::is_finite)), "{row}");
            }
        }
        let _ = std::fs::remove_dir_all(&folder);
    }
}

/// Keys of a summary that are `null` where they do not apply; every other value is finite.
const OPTIONAL_KEYS: [&str; 6] = [
    "diverged_at",
    "stop_reason",
    "first_limit_violation",
    "final_orientation_error",
    "max_orientation_error",
    "aspect_switches",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    /// `compare --json` through the binary: exit 0 only with one labelled summary per method,
    /// finite wherever a value applies.
    #[test]
    fn compare_json_never_exits_zero_with_a_wrong_summary(text in scenario_text()) {
        let dir = std::env::temp_dir().join(format!(
            "rbd-sim-sweep-cli-{}-{}",
            std::process::id(),
            CASE.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let robots = root().join("robots");
        let text = text
            .replace("\"planar3.urdf\"", &format!("{:?}", robots.join("planar3.urdf")))
            .replace("\"iiwa.urdf\"", &format!("{:?}", robots.join("iiwa.urdf")));
        let file = dir.join("scenario.json");
        std::fs::write(&file, &text).unwrap();
        let out = rbd_sim(&["compare", "--scenario", file.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--json"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        if out.status.success() {
            let summaries: Value = serde_json::from_slice(&out.stdout).unwrap();
            let scenario: Value = serde_json::from_str(&text).unwrap();
            let listed = scenario["methods"].as_array().unwrap();
            let summaries = summaries.as_array().unwrap();
            prop_assert_eq!(summaries.len(), listed.len());
            for (s, listed) in summaries.iter().zip(listed) {
                let ran: Method = s["method"].as_str().unwrap().parse().unwrap();
                let asked: Method = listed.as_str().unwrap().parse().unwrap();
                prop_assert_eq!(ran, asked);
                for (key, value) in s.as_object().unwrap() {
                    let applies = !(OPTIONAL_KEYS.contains(&key.as_str()) && value.is_null());
                    prop_assert!(!applies || all_finite(value), "{key} = {value} in {s}");
                }
            }
        } else {
            prop_assert!(out.stdout.is_empty());
            prop_assert_eq!(stderr.trim_end().lines().count(), 1, "{}", stderr);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
