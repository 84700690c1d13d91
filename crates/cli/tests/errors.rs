//! Every error path of `rbd-sim` that a user can reach, with its exact one-line message: a
//! scenario key at fault, a scenario that does not fit its robot, a flag given wrong.

mod common;

use std::path::Path;

use common::{fails_with, out_dir, scenario};

/// Each scenario-file mistake, as a patch of `scenarios/paper.json`, and what `run` says.
#[test]
fn scenario_errors_name_the_key_at_fault() {
    let dir = out_dir("scenario-errors");
    let cases: &[(&str, &str, &str)] = &[
        (
            "\"task\": \"planar\"",
            "\"task\": [\"x\", \"w\"]",
            "`task`: unknown row `w` (expected x, y, z, rx, ry, rz)",
        ),
        (
            "\"task\": \"planar\"",
            "\"task\": \"plane\"",
            "`task`: unknown task `plane` (expected planar, position, pose or a list of rows)",
        ),
        (
            "\"task\": \"planar\"",
            "\"task\": 3",
            "`task`: expected a string or a list of rows",
        ),
        (
            "\"task\": \"planar\"",
            "\"task\": [1]",
            "`task`: rows must be strings",
        ),
        ("\"task\": \"planar\"", "\"task\": []", "`task`: no rows"),
        (
            "\"task\": \"planar\"",
            "\"task\": [\"x\", \"x\"]",
            "`task`: row `x` given twice",
        ),
        (
            "\"task\": \"planar\"",
            "\"task\": [\"rz\"]",
            "`task`: needs at least one position row (x, y or z)",
        ),
        (
            "\"q0_deg\"",
            "\"q0\": [0, 0, 0], \"q0_deg\"",
            "give either `q0` (rad) or `q0_deg`, not both",
        ),
        (
            "\"duration\": 2.8 }",
            "\"duration\": -1 }",
            "`trajectory.duration`: must be positive, found -1",
        ),
        (
            "[2, -1]",
            "[2, -1, 3]",
            "`trajectory.acceleration`: expected 2 values (one per position row of the task), found 3",
        ),
        (
            "\"acceleration\": [2, -1]",
            "\"acceleration\": [2, -1], \"end\": [1, 1]",
            "`trajectory`: a bang-bang-line takes exactly one of `acceleration` or `end`",
        ),
        (
            "\"kp\": 256",
            "\"kp\": [1, 2, 3]",
            "`gains.kp`: expected one gain per task row (2), found 3",
        ),
        (
            "\"kv\": 32",
            "\"kv\": -1",
            "`gains.kv`: gains must be finite and ≥ 0",
        ),
        (
            "\"step\": 0.002",
            "\"step\": -0.002",
            "`step`: must be a positive number of seconds, found -0.002",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 0.002, \"duration\": 4000",
            "`duration`: must be in (0, 3600] s, found 4000",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 3",
            "`step` (3 s) is longer than `duration` (2.8 s)",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 0.002, \"max_steps\": 0",
            "`max_steps`: must be at least 1",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 0.002, \"record_every\": 0",
            "`record_every`: must be at least 1 (every step)",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 0.002, \"divergence_torque\": -1",
            "`divergence_torque`: must be a positive torque, found -1",
        ),
        (
            "\"minimum-norm\",",
            "\"fastest\",",
            "`methods[0]`: unknown strategy `fastest`; expected one of minimum-norm, hollerbach-suh, inertia-weighted, norm-switching, damped-torque, damped-null-space, unweighted-null-space, stability-switching, hysteresis-switching, blended-switching, stability-qp, tsid-qp",
        ),
        (
            "\"minimum-norm\",",
            "{\"beta\": 1},",
            "`methods[0]`: expected a `name` string",
        ),
        (
            "\"minimum-norm\",",
            "{\"name\": \"damped-torque\", \"beta\": [1]},",
            "`methods[0]`: parameter `beta`: expected a number or a string",
        ),
        (
            "\"hollerbach-suh\",",
            "\"minimum-norm\",",
            "`methods`: minimum-norm is given twice (entries 0 and 1); each method and parameter set runs once",
        ),
        (
            "\"methods\": [\n    \"minimum-norm\",\n    \"hollerbach-suh\",\n    \"inertia-weighted\",\n    \"norm-switching\",\n    \"damped-torque\",\n    \"damped-null-space\",\n    \"unweighted-null-space\",\n    \"stability-switching\"\n  ]",
            "\"methods\": []",
            "`methods`: the list is empty",
        ),
        (
            "\"tip_frame\": \"tip\"",
            "\"tip_frame\": \"hand\"",
            "`tip_frame`: no frame called 'hand' in the model (every URDF link is a frame)",
        ),
        (
            "\"q0_deg\"",
            "\"v0\": [1, 2], \"q0_deg\"",
            "`v0`: expected 3 values (nv: one per degree of freedom), found 2",
        ),
        (
            "[2, -1]",
            "[1e308, -1]",
            "`trajectory`: the desired motion is not finite at t = 2.8 s (positions, speeds or accelerations beyond f64)",
        ),
        (
            "\"step\": 0.002",
            "\"step\": 0.002, \"joint_limits\": \"clamp\"",
            "invalid scenario: unknown variant `clamp`, expected one of `ignore`, `report`, `stop`, `saturate` at line 10 column 40",
        ),
    ];
    for (k, (from, to, message)) in cases.iter().enumerate() {
        let file = scenario(&dir, &format!("case{k}"), "paper.json", &[(from, to)]);
        fails_with(
            &["run", "--scenario", &file, "--out", &dir],
            &format!("error: {file}: {message}"),
        );
    }
    let missing = Path::new(&dir).join("missing.json");
    let missing = missing.to_str().unwrap();
    fails_with(
        &["run", "--scenario", missing],
        &format!("error: {missing}: cannot read file: No such file or directory (os error 2)"),
    );
}

/// Flags given wrong, for every subcommand that takes them.
#[test]
fn flag_errors_name_the_flag() {
    let dir = out_dir("flag-errors");
    let states = Path::new(&dir).join("states.json");
    std::fs::write(&states, r#"{"q": 1}"#).unwrap();
    let states = states.to_str().unwrap();
    let empty = Path::new(&dir).join("empty.json");
    std::fs::write(&empty, "[]").unwrap();
    let empty = empty.to_str().unwrap();
    let missing = Path::new(&dir).join("none.json");
    let missing = missing.to_str().unwrap();
    let planar = ["eval", "--urdf", "robots/planar3.urdf"];
    let with = |extra: &[&str]| -> Vec<String> {
        planar.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let cases: Vec<(Vec<String>, String)> = vec![
        (with(&["--q", "0,0,0", "--gravity", "0,x,0"]), "error: --gravity: `x` is not a finite number".into()),
        (with(&["--q", "0,0,0", "--gravity", "0,0"]), "error: --gravity: expected 3 values gx,gy,gz, found 2".into()),
        (with(&["--q", "0,nan,0"]), "error: --q: `nan` is not a finite number".into()),
        (with(&["--q", "0,0,0", "--v", "1,2,3,4"]), "error: --v: expected 3 values (nv: one per degree of freedom), found 4".into()),
        (with(&["--q", "0,0,0", "--tau", "1"]), "error: --tau: expected 3 values (nv: one per degree of freedom), found 1".into()),
        (with(&["--q", "0,0,0", "--frame", "hand"]), "error: robots/planar3.urdf: --frame: no link named 'hand'".into()),
        (with(&[]), "error: eval needs --q (or --states FILE)".into()),
        (with(&["--states", empty]), format!("error: {empty}: no states to evaluate (the array is empty)")),
        (with(&["--states", missing]), format!("error: {missing}: cannot read file: No such file or directory (os error 2)")),
        (with(&["--states", states]), format!("error: {states}: expected a JSON array of {{\"q\", \"v\", \"a\", \"tau\", \"fext\"}} objects: invalid type: map, expected a sequence at line 1 column 0")),
        (
            ["bench", "--urdf", "robots/planar3.urdf", "--frame", "hand"].map(String::from).to_vec(),
            "error: robots/planar3.urdf: --frame: no link named 'hand'".into(),
        ),
        (
            ["--urdf", "robots/planar3.urdf", "--frame", "hand"].map(String::from).to_vec(),
            "error: robots/planar3.urdf: --frame: no link named 'hand'".into(),
        ),
        (Vec::new(), "error: no --urdf given: try `rbd-sim --urdf robots/planar3.urdf`, or `rbd-sim --help`".into()),
        (
            ["run", "--scenario", "scenarios/paper.json", "--method", "minimum-norm", "--gamma", "0.3"].map(String::from).to_vec(),
            "error: --gamma does not apply to method minimum-norm".into(),
        ),
        (
            ["run", "--scenario", "scenarios/paper.json", "--method", "damped-torque", "--beta", "7"].map(String::from).to_vec(),
            "error: --method damped-torque: parameter `beta` must be in [0, 1], found 7".into(),
        ),
        (
            ["compare", "--scenario", "scenarios/paper.json", "--out", "/proc/no-such-folder"].map(String::from).to_vec(),
            "error: /proc/no-such-folder/paper: cannot create folder: No such file or directory (os error 2)".into(),
        ),
        (
            ["run", "--scenario", "scenarios/paper.json", "--max-steps", "0"].map(String::from).to_vec(),
            "error: invalid value '0' for '--max-steps <N>': 0 is not in 1..18446744073709551615 (see rbd-sim --help)".into(),
        ),
        (
            ["run", "--scenario", "scenarios/paper.json", "--alpha", "x"].map(String::from).to_vec(),
            "error: invalid value 'x' for '--alpha <ALPHA>': invalid float literal (see rbd-sim --help)".into(),
        ),
        (
            ["frobnicate"].map(String::from).to_vec(),
            "error: unrecognized subcommand 'frobnicate' (see rbd-sim --help)".into(),
        ),
        (
            ["info"].map(String::from).to_vec(),
            "error: the following required arguments were not provided: --urdf <FILE> (see rbd-sim --help)".into(),
        ),
    ];
    for (args, expected) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        fails_with(&args, expected);
    }
}
