//! Every result `rbd-sim` reports is right or is an error that says what is wrong: one test
//! per way a run, table or eval used to exit 0 with a wrong, empty or misleading answer, and
//! each error path with its exact message.

mod common;

use std::path::Path;

use common::{fails_with, num, out_dir, rbd_sim, root, scenario, stdout_json, stdout_text};
use serde_json::Value;

/// A serial chain of `n` revolute joints (axes z, y, x in turn, 0.1 m apart, 1 kg links).
fn chain_urdf(dir: &str, n: usize) -> String {
    let mut text = String::from("<robot name='chain'><link name='l0'/>");
    for i in 1..=n {
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        text += &format!(
            "<link name='l{i}'><inertial><mass value='1'/><origin xyz='0 0 0.05'/>\
             <inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>\
             <joint name='j{i}' type='revolute'><parent link='l{p}'/><child link='l{i}'/>\
             <origin xyz='0 0 0.1'/><axis xyz='{axis}'/>\
             <limit lower='-3' upper='3' effort='100' velocity='10'/></joint>",
            p = i - 1
        );
    }
    text += "</robot>";
    let path = Path::new(dir).join(format!("chain{n}.urdf"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Case 2: a task with more rows than the arm has joints is refused before the run, in one
/// line saying both numbers.
#[test]
fn an_over_determined_task_is_refused_before_the_run() {
    let dir = out_dir("over");
    let four = scenario(
        &dir,
        "four",
        "paper.json",
        &[(
            "\"task\": \"planar\"",
            "\"task\": [\"x\", \"y\", \"rz\", \"rx\"]",
        )],
    );
    fails_with(
        &["run", "--scenario", &four, "--out", &dir],
        &format!(
            "error: {four}: `task`: the task has 4 rows and the arm 3 DOF; a task can have at \
             most as many rows as the arm has joints"
        ),
    );
    let pose = scenario(
        &dir,
        "pose",
        "paper.json",
        &[
            ("\"task\": \"planar\"", "\"task\": \"pose\""),
            ("\"acceleration\": [2, -1]", "\"acceleration\": [2, -1, 0]"),
        ],
    );
    fails_with(
        &["compare", "--scenario", &pose, "--out", &dir],
        &format!(
            "error: {pose}: `task`: the task has 6 rows and the arm 3 DOF; a task can have at \
             most as many rows as the arm has joints"
        ),
    );
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| e
            .unwrap()
            .path()
            .extension()
            .is_some_and(|x| x == "json"))
    );
}

/// Case 2: minors are diagnostics. A pose task on a 36-joint chain has C(36, 6) ≈ 1.9·10⁶
/// minors, more than `FullRowRankMinors` holds: the run goes on without them and says so.
#[test]
fn a_run_goes_on_without_minors_where_they_cannot_be_computed() {
    let dir = out_dir("minors");
    let urdf = chain_urdf(&dir, 36);
    let file = Path::new(&dir).join("chain.json");
    std::fs::write(
        &file,
        format!(
            r#"{{"name": "chain", "urdf": {urdf:?}, "tip_frame": "l36", "task": "pose",
                "q0": [{q0}], "gravity": [0, 0, 0],
                "trajectory": {{"type": "bang-bang-line", "acceleration": [0.1, 0, 0], "duration": 0.01}},
                "gains": {{"kp": 256, "kv": 32}}, "methods": ["minimum-norm"]}}"#,
            q0 = vec!["0.3"; 36].join(", ")
        ),
    )
    .unwrap();
    let file = file.to_str().unwrap();
    let s = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        file,
        "--out",
        &dir,
        "--json",
    ]));
    assert_eq!(s["status"], "completed", "{s}");
    assert!(s["aspect_switches"].is_null(), "{s}");
    let notes = s["notes"].as_array().unwrap();
    assert_eq!(notes.len(), 1, "{s}");
    let note = notes[0].as_str().unwrap();
    assert!(
        note.starts_with("minors and aspects not tracked: a 6-row task on 36 joints has C(36, 6) = 1947792 minors"),
        "{note}"
    );
    let csv = std::fs::read_to_string(Path::new(&dir).join("chain/minimum-norm.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        !header.contains("minor_") && !header.contains("manipulability"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 1 + 6);
    // the table says it too
    let table = stdout_text(&rbd_sim(&["run", "--scenario", file, "--out", &dir]));
    assert!(table.contains(&format!("note: {note}")), "{table}");
}

/// Case 4: a non-finite result of `eval` is an error naming the quantity, in text, `--json`
/// and `--states`; never a `null`.
#[test]
fn eval_refuses_to_print_non_finite_results() {
    let expected = "error: tau at joint 'joint1' is NaN, not a finite number: the inputs \
                    overflow f64 arithmetic, or the model cannot be evaluated there";
    let args = [
        "eval",
        "--urdf",
        "robots/planar3.urdf",
        "--q",
        "0,0,0",
        "--v",
        "1e200,0,0",
    ];
    fails_with(&args, expected);
    let mut json = args.to_vec();
    json.push("--json");
    fails_with(&json, expected);
    let dir = out_dir("eval-nan");
    let states = Path::new(&dir).join("states.json");
    std::fs::write(
        &states,
        r#"[{"q": [0, 0, 0]}, {"q": [0, 0, 0], "v": [1e200, 0, 0]}]"#,
    )
    .unwrap();
    let states = states.to_str().unwrap();
    fails_with(
        &[
            "eval",
            "--urdf",
            "robots/planar3.urdf",
            "--states",
            states,
            "--json",
        ],
        "error: state 1: tau at joint 'joint1' is NaN, not a finite number: the inputs overflow \
         f64 arithmetic, or the model cannot be evaluated there",
    );
    fails_with(
        &[
            "eval",
            "--urdf",
            "robots/planar3.urdf",
            "--q",
            "0,0,0",
            "--tau",
            "1e308,1e308,1e308",
        ],
        "error: ddq at joint 'joint1' is NaN, not a finite number: the inputs overflow f64 \
         arithmetic, or the model cannot be evaluated there",
    );
    // a large but representable state is still evaluated
    let fine = stdout_json(&rbd_sim(&[
        "eval",
        "--urdf",
        "robots/planar3.urdf",
        "--q",
        "0,0,0",
        "--v",
        "1e100,0,0",
        "--json",
    ]));
    let tau = fine["tau"].as_array().unwrap();
    assert!(
        tau.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
        "{fine}"
    );
}

/// Case 4 (`info`): limits the URDF does not give read `none`, never `inf` or `NaN`, and JSON
/// has `null` only there.
#[test]
fn info_prints_absent_limits_as_none() {
    let text = stdout_text(&rbd_sim(&["info", "--urdf", "robots/planar3.urdf"]));
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    let row = text.lines().find(|l| l.contains("joint1")).unwrap();
    assert_eq!(
        row.split_whitespace().collect::<Vec<_>>(),
        ["0", "joint1", "continuous", "none", "none", "none", "none"]
    );
    let json = stdout_json(&rbd_sim(&["info", "--urdf", "robots/iiwa.urdf", "--json"]));
    for joint in json["joints"].as_array().unwrap() {
        for key in ["lower", "upper", "velocity", "effort"] {
            assert!(joint[key].as_f64().is_some_and(f64::is_finite), "{joint}");
        }
    }
}

/// Case 5: each method and parameter set gets its own files and its own label in the table,
/// the legend and the summary.
#[test]
fn two_parameter_sets_of_one_method_keep_their_own_files_and_labels() {
    let dir = out_dir("stems");
    let summaries = stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--methods",
        "damped-torque:beta=0.1",
        "--methods",
        "damped-torque:beta=0.9",
        "--out",
        &dir,
        "--json",
    ]));
    let methods: Vec<&str> = summaries
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["method"].as_str().unwrap())
        .collect();
    assert_eq!(
        methods,
        ["damped-torque:beta=0.1", "damped-torque:beta=0.9"]
    );
    let folder = Path::new(&dir).join("paper");
    let first = std::fs::read_to_string(folder.join("damped-torque_beta=0.1.csv")).unwrap();
    let second = std::fs::read_to_string(folder.join("damped-torque_beta=0.9.csv")).unwrap();
    assert_ne!(first, second);
    assert!(
        folder.join("damped-torque_beta=0.1.svg").is_file()
            && folder.join("damped-torque_beta=0.9.svg").is_file()
    );
    assert!(!folder.join("damped-torque.csv").exists());
    assert_eq!(summaries[0]["file_stem"], "damped-torque_beta=0.1");
    let legend = std::fs::read_to_string(folder.join("torques.svg")).unwrap();
    assert!(legend.contains("damped-torque:beta=0.1") && legend.contains("damped-torque:beta=0.9"));
    let table = stdout_text(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--methods",
        "damped-torque:beta=0.1",
        "--methods",
        "damped-torque:beta=0.9",
        "--out",
        &dir,
    ]));
    assert!(
        table
            .lines()
            .any(|l| l.starts_with("damped-torque:beta=0.1 ")),
        "{table}"
    );
    assert!(
        table
            .lines()
            .any(|l| l.starts_with("damped-torque:beta=0.9 ")),
        "{table}"
    );
    // the same method and parameters twice would write the same files: refused
    fails_with(
        &[
            "compare",
            "--scenario",
            "scenarios/paper.json",
            "--methods",
            "minimum-norm",
            "--methods",
            "minimum-norm",
            "--out",
            &dir,
        ],
        "error: `--methods`: minimum-norm is given twice (entries 0 and 1); each method and parameter set runs once",
    );
}

/// Case 5: `run --alpha 50` names its files by the α it used and says it in the summary; the
/// default run's files stay as they were.
#[test]
fn run_names_its_files_by_the_parameters_it_used() {
    let dir = out_dir("alpha");
    let default = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/paper.json",
        "--method",
        "norm-switching",
        "--out",
        &dir,
        "--json",
    ]));
    let folder = Path::new(&dir).join("paper");
    let default_csv =
        std::fs::read_to_string(folder.join("norm-switching_alpha=20_fallback=weighted.csv"))
            .unwrap();
    let fifty = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/paper.json",
        "--method",
        "norm-switching",
        "--alpha",
        "50",
        "--out",
        &dir,
        "--json",
    ]));
    assert_eq!(
        default["method"],
        "norm-switching:alpha=20,fallback=weighted"
    );
    assert_eq!(fifty["method"], "norm-switching:alpha=50,fallback=weighted");
    assert_eq!(
        fifty["file_stem"],
        "norm-switching_alpha=50_fallback=weighted"
    );
    for ext in ["csv", "svg", "json"] {
        assert!(
            folder
                .join(format!("norm-switching_alpha=50_fallback=weighted.{ext}"))
                .is_file(),
            "{ext}"
        );
    }
    let saved: Value = serde_json::from_str(
        &std::fs::read_to_string(folder.join("norm-switching_alpha=50_fallback=weighted.json"))
            .unwrap(),
    )
    .unwrap();
    assert_eq!(saved["method"], "norm-switching:alpha=50,fallback=weighted");
    assert_eq!(
        std::fs::read_to_string(folder.join("norm-switching_alpha=20_fallback=weighted.csv"))
            .unwrap(),
        default_csv,
        "the α = 20 run's file is untouched"
    );
}

/// Case 6: `--methods` is repeatable and each value is one whole method, commas included;
/// errors name the flag given.
#[test]
fn methods_are_whole_values_of_a_repeatable_flag() {
    let dir = out_dir("methods");
    let summaries = stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--methods",
        "norm-switching:alpha=5,fallback=pseudoinverse",
        "--methods",
        "minimum-norm",
        "--out",
        &dir,
        "--json",
    ]));
    let methods: Vec<&str> = summaries
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["method"].as_str().unwrap())
        .collect();
    assert_eq!(
        methods,
        [
            "norm-switching:alpha=5,fallback=pseudoinverse",
            "minimum-norm"
        ]
    );
    let names = "expected one of minimum-norm, hollerbach-suh, inertia-weighted, norm-switching, \
                 damped-torque, damped-null-space, unweighted-null-space, stability-switching, \
                 hysteresis-switching, blended-switching, stability-qp, tsid-qp";
    fails_with(
        &[
            "compare",
            "--scenario",
            "scenarios/paper.json",
            "--methods",
            "nope",
        ],
        &format!(
            "error: invalid value 'nope' for '--methods <METHOD>': unknown strategy `nope`; {names} (see rbd-sim --help)"
        ),
    );
    fails_with(
        &[
            "--urdf",
            "robots/planar3.urdf",
            "--methods",
            "damped-torque:beta=2",
        ],
        "error: invalid value 'damped-torque:beta=2' for '--methods <METHOD>': parameter `beta` must be in [0, 1], found 2 (see rbd-sim --help)",
    );
    fails_with(
        &[
            "run",
            "--scenario",
            "scenarios/paper.json",
            "--method",
            "nope",
        ],
        &format!(
            "error: invalid value 'nope' for '--method <METHOD>': unknown strategy `nope`; {names} (see rbd-sim --help)"
        ),
    );
}

/// Case 7: a scenario name is one path component of safe characters, or the scenario is
/// refused; nothing is written outside `--out`.
#[test]
fn a_scenario_name_cannot_leave_the_output_folder() {
    let dir = out_dir("names");
    let outside = Path::new(&dir).join("x");
    let rule = "is not a safe folder name: use 1 to 64 letters, digits, `-`, `_` or `.`, starting with a letter or a digit";
    for name in [
        "../../x", "/tmp/abs", "", "a/b", ".hidden", "..", "a b", "é",
    ] {
        let file = scenario(
            &dir,
            "named",
            "paper.json",
            &[("\"name\": \"paper\"", &format!("\"name\": {name:?}"))],
        );
        let out = Path::new(&dir).join("out/deeper");
        fails_with(
            &["run", "--scenario", &file, "--out", out.to_str().unwrap()],
            &format!("error: {file}: `name`: {name:?} {rule}"),
        );
    }
    assert!(!outside.exists() && !Path::new(&dir).join("out").exists());
    // without a `name`, the file name must be safe too
    let text = std::fs::read_to_string(scenario(&dir, "plain", "paper.json", &[])).unwrap();
    let unsafe_stem = Path::new(&dir).join("my paper.json");
    std::fs::write(&unsafe_stem, text.replace("\"name\": \"paper\",", "")).unwrap();
    let unsafe_stem = unsafe_stem.to_str().unwrap();
    fails_with(
        &["run", "--scenario", unsafe_stem, "--out", &dir],
        &format!(
            "error: {unsafe_stem}: no `name`, and the file name \"my paper\" {rule}; give the scenario a `name`"
        ),
    );
}

/// Case 8: a run over the step bound is refused with how to go past it; `--max-steps` moves
/// the bound; `--record-every` thins the CSV and `--no-csv` skips it, the summary still
/// covering every step.
#[test]
fn work_is_bounded_and_output_can_be_thinned() {
    let dir = out_dir("bound");
    let tiny = scenario(
        &dir,
        "tiny",
        "paper.json",
        &[("\"step\": 0.002", "\"step\": 1e-8")],
    );
    fails_with(
        &["compare", "--scenario", &tiny, "--out", &dir],
        &format!(
            "error: {tiny}: `duration` 2.8 s at `step` 0.00000001 s is 2.8000e8 steps, more than \
             the limit of 10000000 steps; raise it with `max_steps` in the scenario or \
             --max-steps N (the run needs memory and time in proportion), or take a longer `step`"
        ),
    );
    let short = scenario(
        &dir,
        "short",
        "paper.json",
        &[("\"step\": 0.002", "\"step\": 0.0001, \"duration\": 0.2")],
    );
    fails_with(
        &[
            "run",
            "--scenario",
            &short,
            "--max-steps",
            "1000",
            "--out",
            &dir,
        ],
        &format!(
            "error: {short}: `duration` 0.2 s at `step` 0.0001 s is 2.0000e3 steps, more than \
             the limit of 1000 steps; raise it with `max_steps` in the scenario or \
             --max-steps N (the run needs memory and time in proportion), or take a longer `step`"
        ),
    );
    let s = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        &short,
        "--max-steps",
        "2000",
        "--method",
        "minimum-norm",
        "--record-every",
        "10",
        "--out",
        &dir,
        "--json",
    ]));
    assert_eq!(s["steps"], 2001);
    assert_eq!(num(&s, "simulated_time"), 0.2);
    let csv = std::fs::read_to_string(Path::new(&dir).join("paper/minimum-norm.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 201,
        "header + steps 0, 10, …, 2000"
    );
    let out = Path::new(&dir).join("nocsv");
    let s = stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--methods",
        "minimum-norm",
        "--no-csv",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(s[0]["steps"], 1401);
    let files: Vec<String> = std::fs::read_dir(out.join("paper"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        files
            .iter()
            .all(|f| !f.ends_with(".csv") || f == "summary.csv"),
        "{files:?}"
    );
    fails_with(
        &[
            "run",
            "--scenario",
            "scenarios/paper.json",
            "--record-every",
            "0",
        ],
        "error: invalid value '0' for '--record-every <K>': 0 is not in 1..18446744073709551615 (see rbd-sim --help)",
    );
}

/// Case 8: a long run keeps a decimated record in memory, while the summary covers every step.
#[test]
fn a_long_run_keeps_a_bounded_record() {
    let mut sc = rbd_sim::Scenario::from_file(root().join("scenarios/paper.json")).unwrap();
    sc.step = 0.00005; // 56,000 steps
    let prepared = rbd_sim::Prepared::new(sc, "paper.json").unwrap();
    let result = rbd_sim::run(&prepared, rbd_resolve::Strategy::MinimumNorm, None, None).unwrap();
    assert_eq!(result.summary.steps, 56_001);
    assert_eq!(result.record.stride, 3);
    assert_eq!(result.record.len(), 18_667);
    assert!(result.record.len() <= rbd_sim::prepared::MAX_RECORDED_SAMPLES);
    // the finer step reproduces the paper's pseudoinverse peak (≈1400 N·m near the end)
    assert!(
        (1000.0..2000.0).contains(&result.summary.peak_torque),
        "{:?}",
        result.summary
    );
}

/// Case 10: position error (m) and orientation error (rad) are reported apart, in the summary,
/// the CSV and the table.
#[test]
fn position_and_orientation_errors_are_reported_apart() {
    let dir = out_dir("units");
    let s = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/iiwa-pose.json",
        "--method",
        "minimum-norm",
        "--out",
        &dir,
        "--json",
    ]));
    assert!(s.get("max_error").is_none() && s.get("final_error").is_none());
    let (pos, ori) = (
        num(&s, "max_position_error"),
        num(&s, "max_orientation_error"),
    );
    assert!(pos > 0.0 && ori > 0.0 && pos < 1e-3 && ori < 1e-3, "{s}");
    let csv = std::fs::read_to_string(Path::new(&dir).join("iiwa-pose/minimum-norm.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"position_error") && header.contains(&"orientation_error"));
    assert!(!header.contains(&"error_norm"));
    // the CSV's columns are the norms of the e_ rows they name
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in csv.lines().skip(1).step_by(100) {
        let v: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        let norm = |names: [&str; 3]| names.iter().map(|n| v[col(n)].powi(2)).sum::<f64>().sqrt();
        assert!((norm(["e_x", "e_y", "e_z"]) - v[col("position_error")]).abs() <= 1e-15);
        assert!((norm(["e_rx", "e_ry", "e_rz"]) - v[col("orientation_error")]).abs() <= 1e-15);
    }
    let table = stdout_text(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/iiwa-pose.json",
        "--method",
        "minimum-norm",
        "--out",
        &dir,
    ]));
    let header = table.lines().nth(1).unwrap();
    assert!(
        header.contains("max pos m") && header.contains("max ori rad"),
        "{header}"
    );
    let planar = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        "scenarios/paper.json",
        "--method",
        "minimum-norm",
        "--out",
        &dir,
        "--json",
    ]));
    assert!(
        planar["max_orientation_error"].is_null(),
        "no orientation rows: {planar}"
    );
}

/// The iiwa with every effort limit cut to `effort` N·m, in `dir`.
fn weak_iiwa(dir: &str, effort: &str) -> String {
    let text = std::fs::read_to_string(root().join("robots/iiwa.urdf")).unwrap();
    assert!(text.contains("effort=\"300\""));
    let path = Path::new(dir).join("weak-iiwa.urdf");
    std::fs::write(
        &path,
        text.replace("effort=\"300\"", &format!("effort=\"{effort}\"")),
    )
    .unwrap();
    path.display().to_string()
}

/// Case 11: effort limits are checked (`report`, `stop`), `saturate` applies the clamped
/// torque, and the table shows violations by kind.
#[test]
fn effort_limits_are_checked_and_can_saturate() {
    let dir = out_dir("effort");
    let urdf = weak_iiwa(&dir, "30");
    let run = |policy: &str| {
        let file = scenario(
            &dir,
            policy,
            "iiwa-position.json",
            &[
                (
                    &format!("\"{}/iiwa.urdf\"", root().join("robots").display()),
                    &format!("{urdf:?}"),
                ),
                (
                    "\"joint_limits\": \"report\"",
                    &format!("\"joint_limits\": \"{policy}\""),
                ),
            ],
        );
        let json = stdout_json(&rbd_sim(&[
            "run",
            "--scenario",
            &file,
            "--method",
            "minimum-norm",
            "--out",
            &dir,
            "--json",
        ]));
        let table = stdout_text(&rbd_sim(&[
            "run",
            "--scenario",
            &file,
            "--method",
            "minimum-norm",
            "--out",
            &dir,
        ]));
        (json, table)
    };
    let (report, table) = run("report");
    assert_eq!(report["status"], "completed");
    assert!(num(&report, "peak_torque") > 30.0, "{report}");
    let effort = report["limit_violations_by_kind"]["effort"]
        .as_u64()
        .unwrap();
    assert!(effort > 0, "{report}");
    let row = table
        .lines()
        .find(|l| l.starts_with("minimum-norm"))
        .unwrap();
    assert!(row.ends_with(&format!(" 0/0/{effort}")), "{row}");

    let (stop, _) = run("stop");
    assert_eq!(stop["status"], "limit-reached", "{stop}");
    let reason = stop["stop_reason"].as_str().unwrap();
    assert!(
        reason.starts_with("joint 'lbr_iiwa_joint_") && reason.contains("left its effort limit"),
        "{reason}"
    );

    let (saturated, table) = run("saturate");
    assert_eq!(saturated["joint_limits"], "saturate");
    assert!(num(&saturated, "peak_torque") <= 30.0, "{saturated}");
    assert!(
        saturated["limit_violations_by_kind"]["effort"]
            .as_u64()
            .unwrap()
            > 0
    );
    assert!(
        table
            .lines()
            .next()
            .unwrap()
            .ends_with("joint limits: saturate"),
        "{table}"
    );
    let csv =
        std::fs::read_to_string(Path::new(&dir).join("iiwa-position/minimum-norm.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let taus: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].starts_with("tau_"))
        .collect();
    let max_tau = csv
        .lines()
        .skip(1)
        .flat_map(|r| {
            let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
            taus.iter().map(move |&i| v[i].abs()).collect::<Vec<_>>()
        })
        .fold(0.0, f64::max);
    assert_eq!(max_tau, 30.0, "the plant applies the clamped torque");
}

/// Case 11: position and velocity violations show in the table, not only in summary.json.
#[test]
fn the_table_shows_limit_violations() {
    let dir = out_dir("violations");
    let file = scenario(
        &dir,
        "out-of-limits",
        "iiwa-position.json",
        &[("[0, 30, 0, -60, 0, 60, 0]", "[0, 30, 0, -125, 0, 60, 0]")],
    );
    let json = stdout_json(&rbd_sim(&[
        "run",
        "--scenario",
        &file,
        "--method",
        "minimum-norm",
        "--out",
        &dir,
        "--json",
    ]));
    let k = &json["limit_violations_by_kind"];
    let expected = format!("{}/{}/{}", k["position"], k["velocity"], k["effort"]);
    assert!(k["position"].as_u64().unwrap() > 0);
    let table = stdout_text(&rbd_sim(&[
        "run",
        "--scenario",
        &file,
        "--method",
        "minimum-norm",
        "--out",
        &dir,
    ]));
    let row = table
        .lines()
        .find(|l| l.starts_with("minimum-norm"))
        .unwrap();
    assert!(row.ends_with(&format!(" {expected}")), "{row}");
}

/// Case 12: the smaller ones, each with its message or its output.
#[test]
fn scenario_mistakes_get_one_clear_message() {
    let dir = out_dir("small");
    let q0 = scenario(
        &dir,
        "q0",
        "iiwa-position.json",
        &[("\"q0_deg\": [0, 30, 0, -60, 0, 60, 0]", "\"q0\": [0, 0, 0]")],
    );
    fails_with(
        &["run", "--scenario", &q0, "--out", &dir],
        &format!("error: {q0}: `q0`: expected 7 values (nq: one per position coordinate), found 3"),
    );
    let array = Path::new(&dir).join("array.json");
    std::fs::write(&array, "[]").unwrap();
    let array = array.to_str().unwrap();
    fails_with(
        &["run", "--scenario", array],
        &format!(
            "error: {array}: invalid scenario: expected a JSON object {{\"urdf\": …, \"task\": …}}, found an array"
        ),
    );
    let uneven = scenario(
        &dir,
        "uneven",
        "paper.json",
        &[("\"step\": 0.002", "\"step\": 0.003")],
    );
    fails_with(
        &["run", "--scenario", &uneven, "--out", &dir],
        &format!(
            "error: {uneven}: `step` (0.003 s) does not divide `duration` (2.8 s) into whole steps \
             (933.3333 steps): the run would end early at 2.799 s; choose a step that divides it"
        ),
    );
    fails_with(
        &[
            "run",
            "--scenario",
            "scenarios/paper.json",
            "--method",
            "norm-switching",
            "--alpha",
            "-3",
        ],
        "error: --method norm-switching: parameter `alpha` must be > 0, found -3",
    );
    fails_with(
        &["eval", "--urdf", "robots/planar3.urdf", "--q", "0,0"],
        "error: --q: expected 3 values (nq: one per position coordinate), found 2",
    );
}

/// Case 12: the bare command runs the paper's scenario only on a planar 3-DOF arm and says so
/// for any other.
#[test]
fn the_bare_command_needs_a_planar_three_joint_arm() {
    let hint = "write a scenario for this arm (docs/scenarios.md) and use `rbd-sim compare \
                --scenario FILE`, e.g. scenarios/iiwa-position.json";
    fails_with(
        &["--urdf", "robots/iiwa.urdf"],
        &format!(
            "error: robots/iiwa.urdf: this arm has 7 DOF; the bare `rbd-sim --urdf` runs the \
             paper's scenario, which needs a planar 3-DOF arm like robots/planar3.urdf: {hint}"
        ),
    );
    let dir = out_dir("bare");
    let spatial = chain_urdf(&dir, 3);
    fails_with(
        &["--urdf", &spatial, "--frame", "l3"],
        &format!(
            "error: {spatial}: joint 'j1' does not turn about the world z axis; the bare \
             `rbd-sim --urdf` runs the paper's scenario, which needs a planar 3-DOF arm: {hint}"
        ),
    );
}

/// Case 12: the table fits its longest names, explains its headings underneath and in
/// `--help`, and times print without float noise.
#[test]
fn the_table_is_aligned_explained_and_clean() {
    let dir = out_dir("table");
    let table = stdout_text(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/iiwa-position.json",
        "--out",
        &dir,
    ]));
    let lines: Vec<&str> = table.lines().collect();
    let width = rbd_cli::commands::display_width;
    // heading and the eight rows: every column ends where its heading ends
    let heading = lines[1];
    let ends = |line: &str| -> Vec<usize> {
        let chars: Vec<char> = line
            .chars()
            .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
            .collect();
        (1..chars.len())
            .filter(|&i| chars[i] == ' ' && chars[i - 1] != ' ')
            .chain([chars.len()])
            .collect()
    };
    for row in &lines[2..10] {
        assert_eq!(width(row), width(heading), "{row}");
        let (row_ends, heading_ends) = (ends(row), ends(heading));
        for column in ["rms τ", "limits q/v/τ"] {
            let end = heading
                .find(column)
                .map(|i| width(&heading[..i]) + width(column))
                .unwrap();
            assert!(
                heading_ends.contains(&end) && row_ends.contains(&end),
                "{column} in\n{heading}\n{row}"
            );
        }
    }
    for heading in [
        "idx>0",
        "flips",
        "aspect",
        "peak θ̇h·θ̈h",
        "limits q/v/τ",
        "max ori rad",
    ] {
        assert!(
            table.contains(&format!("  {heading}")),
            "{heading} explained under the table"
        );
        for help in [&["--help"][..], &["compare", "--help"], &["run", "--help"]] {
            let text = stdout_text(&rbd_sim(help));
            assert!(
                text.contains(&format!("  {heading}")),
                "{heading} in {help:?}"
            );
        }
    }
    // times: multiples of the 2 ms step, printed as such
    let summaries = stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--out",
        &dir,
        "--json",
    ]));
    let mut times = Vec::new();
    for s in summaries.as_array().unwrap() {
        for key in [
            "peak_torque_time",
            "diverged_at",
            "simulated_time",
            "first_limit_violation",
        ] {
            times.extend(s[key].as_f64());
        }
        times.extend(
            s["aspect_switches"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| num(a, "time")),
        );
    }
    assert!(times.len() > 50);
    for t in times {
        let text = t.to_string();
        let decimals = text.split('.').nth(1).map_or(0, str::len);
        assert!(decimals <= 3, "{text}");
    }
    let csv_header = std::fs::read_to_string(Path::new(&dir).join("paper/summary.csv")).unwrap();
    let columns: Vec<&str> = csv_header.lines().next().unwrap().split(',').collect();
    for key in [
        "stop_reason",
        "limit_violations",
        "steps",
        "simulated_time",
        "file_stem",
        "max_position_error",
    ] {
        assert!(columns.contains(&key), "{key} in summary.csv");
    }
}

/// The I/O errors: a CSV that cannot be written and a stdout that cannot take the output are
/// errors; a pipe closed by its reader (`| head`) is not.
#[cfg(target_os = "linux")]
#[test]
fn output_errors_are_errors() {
    let dir = out_dir("full");
    let folder = Path::new(&dir).join("paper");
    std::fs::create_dir_all(&folder).unwrap();
    std::os::unix::fs::symlink("/dev/full", folder.join("minimum-norm.csv")).unwrap();
    fails_with(
        &[
            "compare",
            "--scenario",
            "scenarios/paper.json",
            "--methods",
            "minimum-norm",
            "--out",
            &dir,
        ],
        &format!(
            "error: {}/minimum-norm.csv: cannot write the CSV: No space left on device (os error 28)",
            folder.display()
        ),
    );
    // every other file a run writes: the figures, the summaries, run's JSON
    for (file, command, message) in [
        (
            "minimum-norm.svg",
            "compare",
            "cannot draw figure: backend error: Drawing backend error: No space left on device (os error 28)",
        ),
        (
            "torques.svg",
            "compare",
            "cannot draw figure: backend error: Drawing backend error: No space left on device (os error 28)",
        ),
        (
            "summary.json",
            "compare",
            "No space left on device (os error 28)",
        ),
        (
            "summary.csv",
            "compare",
            "No space left on device (os error 28)",
        ),
        (
            "minimum-norm.json",
            "run",
            "No space left on device (os error 28)",
        ),
    ] {
        let dir = out_dir(&format!("full-{file}"));
        let folder = Path::new(&dir).join("paper");
        std::fs::create_dir_all(&folder).unwrap();
        std::os::unix::fs::symlink("/dev/full", folder.join(file)).unwrap();
        let method = if command == "run" {
            "--method"
        } else {
            "--methods"
        };
        let out = rbd_sim(&[
            command,
            "--scenario",
            "scenarios/paper.json",
            method,
            "minimum-norm",
            "--out",
            &dir,
        ]);
        assert!(!out.status.success(), "{file}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim_end(),
            format!("error: {}/{file}: {message}", folder.display()),
        );
    }
    // a stdout that cannot take the output, for a result and for the help text
    for args in [&["info", "--urdf", "robots/planar3.urdf"][..], &["--help"]] {
        let full = std::fs::File::create("/dev/full").unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rbd-sim"))
            .args(args)
            .current_dir(root())
            .stdout(full)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim_end(),
            "error: cannot write to stdout: No space left on device (os error 28)",
            "{args:?}"
        );
    }
    // a reader that stops early: more output than a pipe holds, the pipe closed after 100 bytes
    let states = Path::new(&dir).join("states.json");
    std::fs::write(
        &states,
        format!("[{}]", vec![r#"{"q": [0.1, 0.2, 0.3]}"#; 2000].join(",")),
    )
    .unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rbd-sim"))
        .args([
            "eval",
            "--urdf",
            "robots/planar3.urdf",
            "--states",
            states.to_str().unwrap(),
        ])
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 100];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut head).unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
}
