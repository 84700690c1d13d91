//! `rbd-sim sweep`: the same spec gives the same rows on 1 and N threads, a rerun resumes,
//! the union of K shards is the whole sweep, the summary matches the rows, paths beyond reach
//! are told apart, and bad specs are refused with a one-line error naming the key.

mod common;

use std::path::{Path, PathBuf};

use common::{out_dir, rbd_sim, root};
use rbd_sim::sweep::summary::{floats, read_rows, strings};
use rbd_sim::sweep::table::Table;
use rbd_sim::sweep::{Shard, Spec, finish, sweep};
use serde_json::{Value, json};

/// Writes `spec` (with the paper's scenario unless it names another) to a fresh folder.
fn spec_file(name: &str, spec: Value) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(out_dir(name));
    let mut spec = spec;
    if spec.get("scenario").is_none() {
        spec["scenario"] = json!(root().join("scenarios/paper.json").display().to_string());
    }
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, spec.to_string()).unwrap();
    (path, dir.join("out"))
}

/// Around the paper's start posture, paths of 0.2 to 2.5 m: some reachable, some not.
fn paper_spec() -> Value {
    json!({
        "samples": 12, "seed": 3, "chunk_runs": 9,
        "methods": ["minimum-norm", "hollerbach-suh", "stability-switching"],
        "q0": {"around_deg": [180, -90, 0], "spread_deg": 25},
        "path": {"length": [0.2, 2.5]}
    })
}

/// Every column but `wall_time` (the one value that depends on the machine).
fn without_wall_time(mut t: Table) -> Table {
    t.columns.retain(|(name, _)| name != "wall_time");
    t
}

fn rows(spec: &Spec, out: &Path) -> Table {
    without_wall_time(read_rows(spec, out).unwrap().0)
}

#[test]
fn one_and_two_threads_write_the_same_rows() {
    let (path, out) = spec_file("threads", paper_spec());
    let spec = Spec::from_file(&path).unwrap();
    let one = out.with_file_name("one");
    let two = out.with_file_name("two");
    sweep(&spec, &one, Shard::ALL, Some(1), false).unwrap();
    sweep(&spec, &two, Shard::ALL, Some(2), false).unwrap();
    let a = rows(&spec, &one);
    assert_eq!(a.rows(), 12 * 3);
    assert_eq!(a, rows(&spec, &two));
    // the sweep has both kinds of sample, so the comparison covers runs and skipped paths
    let status = strings(&a, "status");
    assert!(status.contains(&"completed"), "{status:?}");
    assert!(status.contains(&"unreachable"), "{status:?}");
    // run ids are unique and the same spec read again gives the same ids
    let ids = strings(&a, "run_id");
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), ids.len());
    let again = Spec::from_file(&path).unwrap();
    assert_eq!(again.run_id(0, "minimum-norm", 0), ids[0]);
}

#[test]
fn a_rerun_skips_finished_chunks_and_redoes_a_missing_one() {
    let (path, out) = spec_file("resume", paper_spec());
    let spec = Spec::from_file(&path).unwrap();
    let first = sweep(&spec, &out, Shard::ALL, Some(2), false).unwrap();
    assert_eq!((first.skipped, first.ran), (0, spec.chunks()));
    let whole = rows(&spec, &out);
    let lost = rbd_sim::sweep::run::chunk_path(&out, 1);
    std::fs::remove_file(&lost).unwrap();
    // a temporary file left by an interrupted write is not a chunk
    std::fs::write(out.join("rows/.chunk-000001.parquet.1.tmp"), "partial").unwrap();
    let out_text = out.display().to_string();
    let args = [
        "sweep",
        "--spec",
        path.to_str().unwrap(),
        "--out",
        &out_text,
        "--threads",
        "1",
    ];
    let run = rbd_sim(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    let expected = format!("skipped {} of {} chunks", spec.chunks() - 1, spec.chunks());
    assert!(stderr.contains(&expected), "{stderr}");
    assert_eq!(rows(&spec, &out), whole);
}

#[test]
fn the_union_of_the_shards_is_the_whole_sweep() {
    let (path, out) = spec_file("shards", paper_spec());
    let spec = Spec::from_file(&path).unwrap();
    assert!(spec.chunks() >= 3);
    let whole = out.with_file_name("whole");
    sweep(&spec, &whole, Shard::ALL, Some(1), false).unwrap();
    let out_text = out.display().to_string();
    let mut seen = 0;
    for i in 0..3 {
        let shard = format!("{i}/3");
        let args = [
            "sweep",
            "--spec",
            path.to_str().unwrap(),
            "--out",
            &out_text,
            "--shard",
            &shard,
            "--json",
        ];
        let run = rbd_sim(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let summary: Value = serde_json::from_slice(&run.stdout).unwrap();
        // each shard's summary counts what the folder holds so far
        let runs = summary["runs"].as_u64().unwrap();
        assert!(runs > seen, "shard {i} added no rows");
        seen = runs;
    }
    assert_eq!(rows(&spec, &out), rows(&spec, &whole));
    assert_eq!(finish(&spec, &out).unwrap(), finish(&spec, &whole).unwrap());
}

#[test]
fn the_summary_counts_the_rows() {
    let (path, out) = spec_file("summary", paper_spec());
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, None, false).unwrap();
    let summary = finish(&spec, &out).unwrap();
    let table = read_rows(&spec, &out).unwrap().0;
    let (methods, status) = (strings(&table, "method"), strings(&table, "status"));
    let peaks = floats(&table, "peak_torque");
    assert_eq!(summary.runs, 36);
    for (label, m) in &summary.by_method {
        let mine: Vec<usize> = (0..table.rows()).filter(|&i| methods[i] == label).collect();
        assert_eq!(m.runs as usize, mine.len());
        let n = |s: &str| mine.iter().filter(|&&i| status[i] == s).count() as u64;
        assert_eq!(m.completed, n("completed"));
        assert_eq!(m.diverged, n("diverged"));
        assert_eq!(m.unreachable, n("unreachable"));
        assert_eq!(
            m.completed + m.diverged + m.limit_reached + m.unreachable + m.failed,
            m.runs
        );
        // the median lies between the smallest and largest simulated peak
        let simulated: Vec<f64> = mine
            .iter()
            .filter(|&&i| status[i] != "unreachable")
            .filter_map(|&i| peaks[i])
            .collect();
        let median = m.peak_torque_median.unwrap();
        let lo = simulated.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = simulated.iter().copied().fold(0.0, f64::max);
        assert!(
            lo <= median
                && median <= m.peak_torque_p95.unwrap()
                && m.peak_torque_p95.unwrap() <= hi
        );
    }
    // every unreachable sample is unreachable for every method, and has no torque
    for i in (0..table.rows()).filter(|&i| status[i] == "unreachable") {
        assert!(peaks[i].is_none());
    }
    assert_eq!(
        summary.unreachable_samples * 3,
        summary
            .by_method
            .iter()
            .map(|(_, m)| m.unreachable)
            .sum::<u64>()
    );
    for figure in [
        "status.svg",
        "peak_torque_cdf.svg",
        "summary.json",
        "manifest.json",
    ] {
        assert!(out.join(figure).exists(), "{figure}");
    }
    // the legends sit in a column right of the 900 px plot area, never over a bar or a curve
    for (figure, label) in [
        ("status.svg", "completed"),
        ("peak_torque_cdf.svg", "minimum-norm"),
    ] {
        let svg = std::fs::read_to_string(out.join(figure)).unwrap();
        let at = svg
            .find(&format!(">\n{label}\n</text>"))
            .unwrap_or_else(|| panic!("{figure}: no legend label {label}"));
        let tag = &svg[svg[..at].rfind("<text ").unwrap()..at];
        let x: f64 = tag
            .split("x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(x > 900.0, "{figure}: legend label {label} at x = {x}");
    }
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["spec"]["seed"], 3);
    assert_eq!(manifest["rbd_version"], env!("CARGO_PKG_VERSION"));
}

#[test]
fn reach_decides_on_the_path_length() {
    // the paper's arm has three 1 m links: from any start, a 7 m path leaves the 3 m reach,
    // and a 1 cm one never does
    let far = json!({"samples": 5, "seed": 1, "methods": ["minimum-norm"],
        "q0": {"around_deg": [180, -90, 0], "spread_deg": 30}, "path": {"length": [7, 8]}});
    let near = json!({"samples": 5, "seed": 1, "methods": ["minimum-norm"],
        "q0": {"around_deg": [180, -90, 0], "spread_deg": 30}, "path": {"length": [0.01, 0.01]}});
    for (name, spec, expected) in [("far", far, "unreachable"), ("near", near, "completed")] {
        let (path, out) = spec_file(name, spec);
        let spec = Spec::from_file(&path).unwrap();
        sweep(&spec, &out, Shard::ALL, Some(1), false).unwrap();
        let table = read_rows(&spec, &out).unwrap().0;
        assert!(
            strings(&table, "status").iter().all(|s| *s == expected),
            "{name}"
        );
        let lengths = floats(&table, "path_length");
        assert!(lengths.iter().all(|l| l.is_some()));
    }
}

#[test]
fn grid_points_cross_every_sample() {
    let mut spec = paper_spec();
    spec["grid"] = json!({"gains.kp": [64, 256], "joint_limits": ["report", "stop"]});
    spec["samples"] = json!(3);
    let (path, out) = spec_file("grid", spec);
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, None, false).unwrap();
    let table = read_rows(&spec, &out).unwrap().0;
    assert_eq!(table.rows(), 3 * 4 * 3);
    let kp = floats(&table, "grid.gains.kp");
    let policy = strings(&table, "grid.joint_limits");
    let q0 = floats(&table, "q0.joint1");
    for kp_value in [64.0, 256.0] {
        for p in ["report", "stop"] {
            let at: Vec<usize> = (0..table.rows())
                .filter(|&i| kp[i] == Some(kp_value) && policy[i] == p)
                .collect();
            assert_eq!(at.len(), 9, "{kp_value} {p}");
        }
    }
    // a sample's start posture is the same at every grid point
    let samples = floats(&table, "sample");
    for i in 0..table.rows() {
        for k in 0..table.rows() {
            if samples[i] == samples[k] {
                assert_eq!(q0[i], q0[k]);
            }
        }
    }
    // two numeric grid keys would draw a map; one numeric and one text key draws none
    assert!(!out.join("map_status.svg").exists());
}

#[test]
fn a_folder_of_another_spec_is_refused() {
    let (path, out) = spec_file("other", paper_spec());
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, Some(1), false).unwrap();
    let mut changed = paper_spec();
    changed["seed"] = json!(4);
    std::fs::write(&path, {
        changed["scenario"] = json!(root().join("scenarios/paper.json").display().to_string());
        changed.to_string()
    })
    .unwrap();
    let other = Spec::from_file(&path).unwrap();
    let e = sweep(&other, &out, Shard::ALL, Some(1), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("another spec"), "{e}");
}

#[test]
fn bad_specs_are_refused_with_one_line_naming_the_key() {
    let cases = [
        (json!({"samples": 2, "seed": 1, "sampels": 3}), "sampels"),
        (json!({"samples": 0, "seed": 1}), "samples"),
        (
            json!({"samples": 2, "seed": 1, "q0": {"around_deg": [1, 2], "spread_deg": 1}}),
            "q0.around_deg",
        ),
        (
            json!({"samples": 2, "seed": 1, "q0": {"around_deg": [1, 2, 3], "spread_deg": -1}}),
            "q0.spread_deg",
        ),
        (
            json!({"samples": 2, "seed": 1, "q0": {"within_limits": true, "spread": 1}}),
            "q0.spread",
        ),
        (
            json!({"samples": 2, "seed": 1, "path": {"length": [2, 1]}}),
            "path.length",
        ),
        (
            json!({"samples": 2, "seed": 1, "grid": {"gains.kq": [1, 2]}}),
            "kq",
        ),
        (
            json!({"samples": 2, "seed": 1, "grid": {"step": [-1]}}),
            "step",
        ),
        (
            json!({"samples": 2, "seed": 1, "grid": {"urdf": ["a.urdf"]}}),
            "grid.urdf",
        ),
        (
            json!({"samples": 2, "seed": 1, "methods": ["fastest"]}),
            "fastest",
        ),
        (
            json!({"samples": 2, "seed": 1, "scenario": "missing.json"}),
            "scenario",
        ),
    ];
    for (k, (spec, key)) in cases.into_iter().enumerate() {
        let (path, out) = spec_file(&format!("bad{k}"), spec);
        let out_text = out.display().to_string();
        let run = rbd_sim(&[
            "sweep",
            "--spec",
            path.to_str().unwrap(),
            "--out",
            &out_text,
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "case {k} accepted");
        assert_eq!(stderr.trim().lines().count(), 1, "case {k}: {stderr}");
        assert!(stderr.contains(key), "case {k}: {stderr}");
        assert!(!out.exists(), "case {k} wrote output");
    }
    let bad_shard = rbd_sim(&["sweep", "--spec", "x.json", "--out", "o", "--shard", "3/3"]);
    assert!(String::from_utf8_lossy(&bad_shard.stderr).contains("--shard"));
}

#[test]
fn run_and_compare_warn_on_a_path_beyond_reach() {
    let dir = PathBuf::from(out_dir("warn"));
    let paper = std::fs::read_to_string(root().join("scenarios/paper.json")).unwrap();
    let mut far: Value = serde_json::from_str(&paper).unwrap();
    far["urdf"] = json!(root().join("robots/planar3.urdf").display().to_string());
    far["trajectory"] = json!({"type": "quintic-line", "end": [3.5, 0.0], "duration": 2.8});
    let far_path = dir.join("far.json");
    std::fs::write(&far_path, far.to_string()).unwrap();
    let out = dir.join("out").display().to_string();
    for (scenario, warned) in [
        (far_path.display().to_string(), true),
        ("scenarios/paper.json".to_owned(), false),
    ] {
        for command in ["run", "compare"] {
            let run = rbd_sim(
                &[
                    command,
                    "--scenario",
                    &scenario,
                    "--methods",
                    "minimum-norm",
                    "--out",
                    &out,
                    "--no-csv",
                ]
                .iter()
                .map(|a| {
                    if *a == "--methods" && command == "run" {
                        "--method"
                    } else {
                        a
                    }
                })
                .collect::<Vec<_>>(),
            );
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(run.status.success(), "{stderr}");
            assert_eq!(
                stderr.contains("beyond the arm's reach"),
                warned,
                "{command} {scenario}: {stderr}"
            );
        }
    }
}

#[test]
fn the_study_specs_parse_and_name_their_arms() {
    let folder = root().join("sweeps");
    let mut count = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let spec = Spec::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(spec.samples >= 1000, "{}", path.display());
            // the study's specs run every default method; the torque-QP ones (`*-qp.json`,
            // `panda-torque-limited.json`) the five methods they list
            let text = std::fs::read_to_string(&path).unwrap();
            let json: serde_json::Value = serde_json::from_str(&text).unwrap();
            let expected = json["methods"].as_array().map_or(8, Vec::len);
            assert_eq!(spec.methods.len(), expected, "{}", path.display());
            // the first unit's scenario parses (relative paths resolve from the spec's folder)
            spec.unit(0).scenario.unwrap();
            count += 1;
        }
    }
    assert!(count >= 5);
}

/// A sweep row comes from `run_summary`, which skips the in-memory record and the tip position:
/// its summary must be the full run's, bit for bit, on every method, on a planar task whose
/// torque methods diverge, on pose and position tasks under gravity, and under the joint-limit
/// policies and the controller-in-RK4-stages option that change the loop.
#[test]
fn a_summary_only_run_gives_the_full_runs_summary() {
    use rbd_sim::{JointLimitPolicy, Prepared, Scenario, run, simulate::run_summary};
    let file = |name: &str| root().join(name);
    let mut cases = Vec::new();
    for name in [
        "scenarios/paper.json",
        "scenarios/iiwa-pose.json",
        "sweeps/scenarios/panda-position.json",
    ] {
        cases.push((name.to_owned(), Scenario::from_file(file(name)).unwrap()));
    }
    for policy in [JointLimitPolicy::Stop, JointLimitPolicy::Saturate] {
        let mut sc = Scenario::from_file(file("scenarios/iiwa-position.json")).unwrap();
        sc.joint_limits = policy;
        cases.push((format!("iiwa-position, {policy:?}"), sc));
    }
    let mut sc = Scenario::from_file(file("scenarios/paper.json")).unwrap();
    sc.controller_in_rk4_stages = true;
    cases.push(("paper, controller in RK4 stages".to_owned(), sc));

    let mut statuses = std::collections::BTreeSet::new();
    for (name, sc) in cases {
        let prepared = Prepared::new(sc, &name).unwrap();
        for &method in &prepared.scenario.methods {
            let full = run(&prepared, method, None, None).unwrap();
            assert!(!full.record.is_empty(), "{name}, {method}: no record");
            let lean = run_summary(&prepared, method).unwrap();
            assert_eq!(lean, full.summary, "{name}, {method}");
            statuses.insert(full.summary.status.as_str());
        }
    }
    // the cases reach every way a run ends
    assert!(statuses.contains("completed") && statuses.contains("diverged"));
    assert!(statuses.contains("limit-reached"), "{statuses:?}");
}

/// The torque QPs run in a sweep as the other methods: every reachable sample completes, on
/// the iiwa with its URDF limits, within every limit.
#[test]
fn the_torque_qps_sweep_as_the_other_methods() {
    let (path, out) = spec_file(
        "torque-qp",
        json!({
            "scenario": root().join("scenarios/iiwa-position.json").display().to_string(),
            "samples": 3, "seed": 7,
            "methods": ["stability-qp", "tsid-qp"],
            "q0": {"around_deg": [0, 30, 0, -60, 0, 60, 0], "spread_deg": 20},
            "path": {"length": [0.1, 0.2]}
        }),
    );
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, Some(1), false).unwrap();
    let table = read_rows(&spec, &out).unwrap().0;
    assert_eq!(table.rows(), 6);
    let (methods, status) = (strings(&table, "method"), strings(&table, "status"));
    assert!(methods.iter().any(|m| m.starts_with("tsid-qp")));
    assert!(methods.contains(&"stability-qp"));
    assert!(status.contains(&"completed"), "{status:?}");
    assert!(
        status
            .iter()
            .all(|s| *s == "completed" || *s == "unreachable"),
        "{status:?}"
    );
}

/// A torque-QP method's rows carry its run summary's QP counts (`torque_qp.*`), the other
/// methods' rows nulls; `summary.json` totals them for the QP method only. The Panda's
/// torque-limited paths at 0.25 s make the QP relax its task on some steps, so the counts
/// are not all zero.
#[test]
fn the_rows_carry_the_torque_qp_outcome_counts() {
    use rbd_sim::{Prepared, simulate::run_summary};
    let (path, out) = spec_file(
        "qp-counts",
        json!({
            "scenario": root().join("sweeps/scenarios/panda-position.json").display().to_string(),
            "samples": 2, "seed": 2026,
            "methods": ["minimum-norm", "stability-qp"],
            "q0": {"around_deg": [0, -45, 0, -135, 0, 90, 45], "spread_deg": 20},
            "path": {"length": [0.3, 0.5]},
            "grid": {"joint_limits": ["saturate"], "trajectory.duration": [0.25]}
        }),
    );
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, Some(1), false).unwrap();
    let summary = finish(&spec, &out).unwrap();
    let table = read_rows(&spec, &out).unwrap().0;
    let (methods, status) = (strings(&table, "method"), strings(&table, "status"));
    let column = |name: &str| floats(&table, &format!("torque_qp.{name}"));
    let names = [
        "steps",
        "task_relaxed",
        "limits_dropped",
        "not_viable",
        "unsolved",
        "max_task_residual",
    ];
    let columns: Vec<Vec<Option<f64>>> = names.iter().map(|n| column(n)).collect();
    assert!(
        names
            .iter()
            .all(|n| table.column(&format!("torque_qp.{n}")).is_some())
    );
    let mut simulated_qp_rows = 0;
    for i in 0..table.rows() {
        let values: Vec<Option<f64>> = columns.iter().map(|c| c[i]).collect();
        if methods[i] != "stability-qp" || !rbd_sim::sweep::summary::simulated(status[i]) {
            assert!(values.iter().all(Option::is_none), "row {i}: {values:?}");
            continue;
        }
        simulated_qp_rows += 1;
        // the row's counts are the run summary's: rerun the unit's scenario alone
        let sample = floats(&table, "sample")[i].unwrap() as u64;
        let grid_point = floats(&table, "grid_point")[i].unwrap() as u64;
        let unit = spec.unit(grid_point * spec.samples + sample);
        let prepared = Prepared::new(unit.scenario.unwrap(), "qp-counts").unwrap();
        let strategy = prepared.scenario.methods[1];
        let qp = run_summary(&prepared, strategy).unwrap().torque_qp.unwrap();
        let expected = [
            qp.steps as f64,
            qp.task_relaxed as f64,
            qp.limits_dropped as f64,
            qp.not_viable as f64,
            qp.unsolved as f64,
            qp.max_task_residual,
        ];
        assert_eq!(values, expected.map(Some).to_vec(), "row {i}");
    }
    assert!(simulated_qp_rows > 0, "{status:?}");

    // summary.json: the QP method's totals are the columns' sums, the other method has none
    let by = |label: &str| {
        &summary
            .by_method
            .iter()
            .find(|(m, _)| m == label)
            .unwrap()
            .1
    };
    assert_eq!(by("minimum-norm").torque_qp, None);
    let totals = by("stability-qp").torque_qp.unwrap();
    let sum = |k: usize| columns[k].iter().flatten().sum::<f64>() as u64;
    assert_eq!(totals.runs, simulated_qp_rows);
    assert_eq!(
        [
            totals.steps,
            totals.task_relaxed,
            totals.limits_dropped,
            totals.not_viable,
            totals.unsolved
        ],
        [sum(0), sum(1), sum(2), sum(3), sum(4)]
    );
    let largest = columns[5].iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    assert_eq!(totals.max_task_residual, largest);
    assert!(totals.task_relaxed > 0, "{totals:?}");
    assert!(totals.runs_with_outcomes > 0 && totals.runs_with_outcomes <= totals.runs);
    let text: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(text["by_method"]["minimum-norm"].get("torque_qp").is_none());
    assert_eq!(
        text["by_method"]["stability-qp"]["torque_qp"]["task_relaxed"],
        json!(totals.task_relaxed)
    );
}

/// The velocity bound's margin (`rbd_control::viability::VELOCITY_MARGIN`): on the Panda's
/// torque-limited paths at 0.25 and 0.35 s, stability-qp holds joints at their velocity
/// limit and the task is relaxed, yet no step ends above a velocity limit and every QP step
/// starts viable. Without the margin samples 0, 3 and 5 of this spec had 23 to 136 such
/// steps each (the plant's acceleration drifts within the step; docs/study-stability.md).
#[test]
fn the_torque_qp_holds_a_joint_below_its_velocity_limit_on_the_plant() {
    let (path, out) = spec_file(
        "qp-velocity-margin",
        json!({
            "scenario": root().join("sweeps/scenarios/panda-position.json").display().to_string(),
            "samples": 6, "seed": 2026,
            "methods": ["stability-qp"],
            "q0": {"around_deg": [0, -45, 0, -135, 0, 90, 45], "spread_deg": 20},
            "path": {"length": [0.1, 0.5]},
            "grid": {"joint_limits": ["saturate"], "trajectory.duration": [0.25, 0.35]}
        }),
    );
    let spec = Spec::from_file(&path).unwrap();
    sweep(&spec, &out, Shard::ALL, Some(1), false).unwrap();
    let table = read_rows(&spec, &out).unwrap().0;
    let status = strings(&table, "status");
    let velocity = floats(&table, "velocity_limit_steps");
    let not_viable = floats(&table, "torque_qp.not_viable");
    let relaxed = floats(&table, "torque_qp.task_relaxed");
    let mut simulated = 0;
    for i in 0..table.rows() {
        if !rbd_sim::sweep::summary::simulated(status[i]) {
            continue;
        }
        simulated += 1;
        assert_eq!(velocity[i], Some(0.0), "row {i}");
        assert_eq!(not_viable[i], Some(0.0), "row {i}");
    }
    assert!(simulated >= 10, "{status:?}");
    assert!(relaxed.iter().flatten().sum::<f64>() > 0.0, "{relaxed:?}");
}
