//! The work behind each `rbd-sim` subcommand, returning `Err(message)` for the binary to print
//! as one line. Kept in the library so that tests can call it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use rbd_core::{
    Data, Model, aba, crba, forward_kinematics_velocity, frame_placement, gravity_torque,
    nonlinear_effects, rnea,
};
use rbd_jacobian::{ReferenceFrame, frame_bias_acceleration, frame_jacobian};
use rbd_resolve::Strategy;
use serde::Deserialize;
use serde_json::{Value, json};

use crate::recorder::{CsvSink, Summary};
use crate::scenario::{Scenario, parse_method};
use crate::simulate::{Prepared, RunResult, run as simulate};

/// `println!` that ignores a closed stdout (`rbd-sim … | head` must not panic).
macro_rules! outln {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// The paper's scenario, shipped in `scenarios/paper.json`.
pub const PAPER_SCENARIO: &str = include_str!("../scenarios/paper.json");

/// Strategy parameters given as flags.
#[derive(Clone, Copy, Debug, Default)]
pub struct Overrides {
    /// α of norm-switching.
    pub alpha: Option<f64>,
    /// β of damped-torque.
    pub beta: Option<f64>,
    /// γ of damped-null-space.
    pub gamma: Option<f64>,
}

/// `rbd-sim --urdf FILE`: the paper's comparison on that arm.
pub fn paper(urdf: &Path, frame: &str, methods: &[String], out: &Path) -> Result<(), String> {
    let mut scenario = Scenario::from_json(PAPER_SCENARIO, Path::new("."), "paper")
        .map_err(|e| format!("scenarios/paper.json: {e}"))?;
    scenario.urdf = urdf.to_path_buf();
    scenario.tip_frame = frame.to_owned();
    if !methods.is_empty() {
        scenario.methods = parse_methods(methods)?;
    }
    compare_scenario(scenario, &urdf.display().to_string(), out, false)
}

/// `rbd-sim run --scenario FILE`.
pub fn run(
    scenario_path: &Path,
    method: Option<&str>,
    overrides: Overrides,
    out: &Path,
    json: bool,
) -> Result<(), String> {
    let scenario = Scenario::from_file(scenario_path).map_err(|e| e.to_string())?;
    let mut strategy = match method {
        Some(name) => parse_methods(&[name.to_owned()])?[0],
        None => scenario.methods[0],
    };
    apply_overrides(&mut strategy, overrides)?;
    let file = scenario_path.display().to_string();
    let prepared = Prepared::new(scenario, &file).map_err(|e| e.to_string())?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    let folder = out.join(&prepared.scenario.name);
    let result = run_one(&prepared, strategy, &folder, true)?;
    write_json(
        &folder.join(format!("{}.json", file_stem(strategy))),
        &result.summary,
    )?;
    crate::plot::run_figure(
        &prepared,
        &result,
        &folder.join(format!("{}.svg", file_stem(strategy))),
    )
    .map_err(|e| format!("{}: {e}", folder.display()))?;
    if json {
        outln!(
            "{}",
            serde_json::to_string(&result.summary).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&prepared, std::slice::from_ref(&result.summary));
        eprintln!("files: {}", folder.display());
    }
    Ok(())
}

/// `rbd-sim compare --scenario FILE`.
pub fn compare(
    scenario_path: &Path,
    methods: &[String],
    out: &Path,
    json: bool,
) -> Result<(), String> {
    let mut scenario = Scenario::from_file(scenario_path).map_err(|e| e.to_string())?;
    if !methods.is_empty() {
        scenario.methods = parse_methods(methods)?;
    }
    compare_scenario(scenario, &scenario_path.display().to_string(), out, json)
}

fn compare_scenario(scenario: Scenario, file: &str, out: &Path, json: bool) -> Result<(), String> {
    let methods = scenario.methods.clone();
    let prepared = Prepared::new(scenario, file).map_err(|e| e.to_string())?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    let folder = out.join(&prepared.scenario.name);
    let mut results = Vec::with_capacity(methods.len());
    for strategy in methods {
        let result = run_one(&prepared, strategy, &folder, true)?;
        crate::plot::run_figure(
            &prepared,
            &result,
            &folder.join(format!("{}.svg", file_stem(strategy))),
        )
        .map_err(|e| format!("{}: {e}", folder.display()))?;
        results.push(result);
    }
    let summaries: Vec<Summary> = results.iter().map(|r| r.summary.clone()).collect();
    write_json(&folder.join("summary.json"), &summaries)?;
    write_summary_csv(&folder.join("summary.csv"), &summaries)?;
    crate::plot::comparison_figure(&prepared, &results, &folder.join("torques.svg"))
        .map_err(|e| format!("{}: {e}", folder.display()))?;
    if json {
        outln!(
            "{}",
            serde_json::to_string(&summaries).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&prepared, &summaries);
        eprintln!("files: {}", folder.display());
    }
    Ok(())
}

/// Runs one method, streaming its CSV to `folder/<method>.csv`.
fn run_one(
    prepared: &Prepared,
    strategy: Strategy,
    folder: &Path,
    progress: bool,
) -> Result<RunResult, String> {
    fs::create_dir_all(folder)
        .map_err(|e| format!("{}: cannot create folder: {e}", folder.display()))?;
    let csv_path = folder.join(format!("{}.csv", file_stem(strategy)));
    let file = fs::File::create(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let joint_names: Vec<String> = prepared.model.joint_names().map(str::to_owned).collect();
    let rows: Vec<String> = prepared
        .scenario
        .task
        .iter()
        .map(|r| row_name(*r).to_owned())
        .collect();
    let writer: Box<dyn Write> = Box::new(std::io::BufWriter::new(file));
    let mut sink = CsvSink::new(writer, &joint_names, &rows, &prepared.minor_names())
        .map_err(|e| format!("{}: {e}", csv_path.display()))?;
    simulate(prepared, strategy, Some(&mut sink), progress).map_err(|e| e.to_string())
}

/// A file name for a strategy: its name, with parameters where it has some.
pub fn file_stem(strategy: Strategy) -> String {
    strategy.name().to_owned()
}

fn row_name(row: rbd_jacobian::TaskRow) -> &'static str {
    ["x", "y", "z", "rx", "ry", "rz"][row.index()]
}

fn parse_methods(names: &[String]) -> Result<Vec<Strategy>, String> {
    names
        .iter()
        .map(|n| {
            parse_method(&Value::String(n.trim().to_owned()))
                .map_err(|e| format!("--method {n}: {e}"))
        })
        .collect()
}

fn apply_overrides(strategy: &mut Strategy, o: Overrides) -> Result<(), String> {
    let name = strategy.name();
    let accepts = match strategy {
        Strategy::NormSwitching { .. } => "alpha",
        Strategy::DampedTorque { .. } => "beta",
        Strategy::DampedNullSpace { .. } => "gamma",
        _ => "",
    };
    for (flag, value) in [("alpha", o.alpha), ("beta", o.beta), ("gamma", o.gamma)] {
        let Some(value) = value else { continue };
        if flag != accepts {
            return Err(format!("--{flag} does not apply to method {name}"));
        }
        match strategy {
            Strategy::NormSwitching { alpha, .. } => *alpha = value,
            Strategy::DampedTorque { beta } => *beta = value,
            Strategy::DampedNullSpace { gamma } => *gamma = value,
            _ => {}
        }
    }
    strategy.validate().map_err(|e| e.to_string())
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

fn write_summary_csv(path: &Path, summaries: &[Summary]) -> Result<(), String> {
    let fail = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    w.write_record([
        "method",
        "status",
        "peak_torque",
        "peak_torque_time",
        "peak_torque_joint",
        "rms_torque",
        "torque_squared_integral",
        "peak_stability_index",
        "positive_index_fraction",
        "branch_flips",
        "aspect_switches",
        "final_error",
        "max_error",
        "diverged_at",
    ])
    .map_err(fail)?;
    for s in summaries {
        w.write_record([
            s.method.clone(),
            status_name(s),
            s.peak_torque.to_string(),
            s.peak_torque_time.to_string(),
            s.peak_torque_joint.clone(),
            s.rms_torque.to_string(),
            s.torque_squared_integral.to_string(),
            s.peak_stability_index.to_string(),
            s.positive_index_fraction.to_string(),
            s.branch_flips.to_string(),
            s.aspect_switches.len().to_string(),
            s.final_error.to_string(),
            s.max_error.to_string(),
            s.diverged_at.map(|t| t.to_string()).unwrap_or_default(),
        ])
        .map_err(fail)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

fn status_name(s: &Summary) -> String {
    serde_json::to_value(s.status)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

fn print_table(prepared: &Prepared, summaries: &[Summary]) {
    let sc = &prepared.scenario;
    outln!(
        "{} — {} ({} DOF), frame {}, {} task rows, {:.3} s at {} ms",
        sc.name,
        prepared.model.name(),
        prepared.model.nv(),
        sc.tip_frame,
        sc.task.len(),
        sc.duration,
        sc.step * 1e3
    );
    outln!(
        "{:<24} {:>9} {:>12} {:>7} {:>8} {:>10} {:>11} {:>7} {:>6} {:>7} {:>10}",
        "method",
        "status",
        "peak|τ| N·m",
        "at s",
        "joint",
        "rms τ",
        "peak θ̇h·θ̈h",
        "idx>0",
        "flips",
        "aspect",
        "max err m"
    );
    for s in summaries {
        let status = match s.diverged_at {
            Some(t) => format!("{}@{t:.2}", &status_name(s)[..3]),
            None => status_name(s),
        };
        outln!(
            "{:<24} {:>9} {:>12.4e} {:>7.3} {:>8} {:>10.4e} {:>11.3e} {:>6.1}% {:>6} {:>7} {:>10.3e}",
            s.method.split(':').next().unwrap_or(&s.method),
            status,
            s.peak_torque,
            s.peak_torque_time,
            s.peak_torque_joint,
            s.rms_torque,
            s.peak_stability_index,
            100.0 * s.positive_index_fraction,
            s.branch_flips,
            s.aspect_switches.len(),
            s.max_error,
        );
    }
}

/// Arguments of `rbd-sim eval`.
pub struct EvalArgs<'a> {
    /// URDF file.
    pub urdf: &'a Path,
    /// q as comma-separated text.
    pub q: Option<&'a str>,
    /// v as comma-separated text.
    pub v: Option<&'a str>,
    /// a as comma-separated text.
    pub a: Option<&'a str>,
    /// τ as comma-separated text.
    pub tau: Option<&'a str>,
    /// Frame name.
    pub frame: Option<&'a str>,
    /// Gravity as gx,gy,gz.
    pub gravity: Option<&'a str>,
    /// Batch file.
    pub states: Option<&'a Path>,
    /// JSON output.
    pub json: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    v: Option<Vec<f64>>,
    a: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
}

/// Parses a comma-separated vector; `what` names the flag in errors.
pub fn parse_vector(what: &str, text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|x| {
            let x = x.trim();
            x.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{what}: `{x}` is not a finite number"))
        })
        .collect()
}

/// `rbd-sim eval`.
pub fn eval(args: &EvalArgs<'_>) -> Result<(), String> {
    let mut model = Model::from_urdf_file(args.urdf).map_err(|e| e.to_string())?;
    if let Some(g) = args.gravity {
        let g = parse_vector("--gravity", g)?;
        if g.len() != 3 {
            return Err(format!(
                "--gravity: expected 3 values gx,gy,gz, found {}",
                g.len()
            ));
        }
        model.set_gravity(Vector3::new(g[0], g[1], g[2]));
    }
    for w in model.warnings() {
        eprintln!("warning: {}: {w}", args.urdf.display());
    }
    let frame = match args.frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", args.urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let states: Vec<State> = match (args.states, args.q) {
        (Some(path), _) => {
            let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
        (None, Some(q)) => vec![State {
            q: parse_vector("--q", q)?,
            v: args.v.map(|v| parse_vector("--v", v)).transpose()?,
            a: args.a.map(|a| parse_vector("--a", a)).transpose()?,
            tau: args.tau.map(|t| parse_vector("--tau", t)).transpose()?,
        }],
        (None, None) => return Err("eval needs --q (or --states FILE)".into()),
    };
    let mut data = Data::new(&model);
    let mut out = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let at = |what: &str| {
            if states.len() > 1 || args.states.is_some() {
                format!("state {k}: {what}")
            } else {
                format!("--{what}")
            }
        };
        let n = model.nv();
        let zeros = vec![0.0; n];
        let v = s.v.as_deref().unwrap_or(&zeros);
        let a = s.a.as_deref().unwrap_or(&zeros);
        for (what, x) in [
            ("q", Some(&s.q[..])),
            ("v", Some(v)),
            ("a", Some(a)),
            ("tau", s.tau.as_deref()),
        ] {
            if let Some(x) = x {
                model
                    .check_vector(what, x)
                    .map_err(|e| format!("{}: {e}", at(what)))?;
            }
        }
        out.push(
            evaluate(&model, &mut data, frame, &s.q, v, a, s.tau.as_deref())
                .map_err(|e| format!("{}: {}: {e}", args.urdf.display(), at("tau")))?,
        );
    }
    let names: Vec<&str> = model.joint_names().collect();
    if args.json {
        let value = if args.states.is_some() {
            Value::Array(out)
        } else {
            out.remove(0)
        };
        outln!(
            "{}",
            serde_json::to_string(&value).map_err(|e| e.to_string())?
        );
    } else {
        outln!(
            "{} ({} DOF), frame {}; joints: {}",
            model.name(),
            model.nv(),
            model.frames()[frame].name,
            names.join(", ")
        );
        for (k, v) in out.iter().enumerate() {
            if out.len() > 1 {
                outln!("state {k}:");
            }
            for key in [
                "tau",
                "nonlinear_effects",
                "gravity_torque",
                "ddq",
                "translation",
                "jdot_qdot",
            ] {
                if let Some(x) = v.get(key) {
                    outln!("  {key:<18} {x}");
                }
            }
            for key in ["mass_matrix", "rotation", "jacobian"] {
                if let Some(Value::Array(rows)) = v.get(key) {
                    outln!("  {key}:");
                    for r in rows {
                        outln!("    {r}");
                    }
                }
            }
        }
    }
    Ok(())
}

fn rows_of(m: faer::MatRef<'_, f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::from((0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>()))
            .collect(),
    )
}

fn evaluate(
    model: &Model,
    data: &mut Data,
    frame: usize,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: Option<&[f64]>,
) -> Result<Value, String> {
    let n = model.nv();
    let mut value = json!({ "joint_names": model.joint_names().collect::<Vec<_>>() });
    value["tau"] = json!(rnea(model, data, q, v, a));
    value["mass_matrix"] = rows_of(crba(model, data, q).as_ref());
    value["nonlinear_effects"] = json!(nonlinear_effects(model, data, q, v));
    value["gravity_torque"] = json!(gravity_torque(model, data, q));
    if let Some(tau) = tau {
        value["ddq"] = json!(aba(model, data, q, v, tau).map_err(|e| e.to_string())?);
    }
    forward_kinematics_velocity(model, data, q, v);
    let pose = frame_placement(model, data, frame);
    value["frame"] = json!(model.frames()[frame].name);
    value["rotation"] = rows_of(faer::MatRef::from_column_major_slice(
        pose.rotation.as_slice(),
        3,
        3,
    ));
    value["translation"] = json!(pose.translation.as_slice());
    let mut j = faer::Mat::zeros(6, n);
    if frame_jacobian(
        model,
        data,
        frame,
        ReferenceFrame::LocalWorldAligned,
        j.as_mut(),
    )
    .is_ok()
    {
        value["jacobian"] = rows_of(j.as_ref());
    }
    if let Ok(bias) = frame_bias_acceleration(model, data, frame) {
        value["jdot_qdot"] = json!(bias.to_array());
    }
    Ok(value)
}

/// `rbd-sim info`.
pub fn info(urdf: &Path, json: bool) -> Result<(), String> {
    let model = Model::from_urdf_file(urdf).map_err(|e| e.to_string())?;
    let finite = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    let joints: Vec<Value> = model
        .joints()
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "type": j.kind.urdf_name(),
                "child_link": j.child_link,
                "axis": j.axis.as_slice(),
                "lower": finite(j.limits.lower),
                "upper": finite(j.limits.upper),
                "velocity": finite(j.limits.velocity),
                "effort": finite(j.limits.effort),
                "mimic": j.mimic.as_ref().map(|m| json!({"joint": m.joint, "multiplier": m.multiplier, "offset": m.offset})),
            })
        })
        .collect();
    let frames: Vec<Value> = model
        .frames()
        .iter()
        .map(|f| {
            let joint = if f.body == 0 { Value::Null } else { json!(model.joints()[f.body - 1].name) };
            json!({ "name": f.name, "joint": joint, "translation": f.placement.translation.as_slice() })
        })
        .collect();
    let warnings: Vec<String> = model.warnings().iter().map(|w| w.to_string()).collect();
    if json {
        let value = json!({
            "robot": model.name(),
            "file": urdf.display().to_string(),
            "dof": model.nv(),
            "total_mass": model.total_mass(),
            "gravity": model.gravity().as_slice(),
            "joints": joints,
            "frames": frames,
            "warnings": warnings,
        });
        outln!(
            "{}",
            serde_json::to_string_pretty(&value).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    outln!(
        "{} ({}): {} DOF, moving mass {:.4} kg",
        model.name(),
        urdf.display(),
        model.nv(),
        model.total_mass()
    );
    outln!(
        "{:<4} {:<28} {:<11} {:>10} {:>10} {:>9} {:>9}",
        "#",
        "joint",
        "type",
        "lower",
        "upper",
        "velocity",
        "effort"
    );
    for (k, j) in model.joints().iter().enumerate() {
        outln!(
            "{:<4} {:<28} {:<11} {:>10.4} {:>10.4} {:>9.3} {:>9.3}",
            k,
            j.name,
            j.kind.urdf_name(),
            j.limits.lower,
            j.limits.upper,
            j.limits.velocity,
            j.limits.effort
        );
    }
    let frame_names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
    outln!("frames: {}", frame_names.join(", "));
    for w in warnings {
        outln!("warning: {w}");
    }
    Ok(())
}

/// Where figures and files go for a scenario under `out`.
pub fn scenario_folder(out: &Path, scenario: &Scenario) -> PathBuf {
    out.join(&scenario.name)
}

/// `rbd-sim bench`: times every hot path on `urdf`; `allocations` reads the binary's counter.
pub fn bench(
    urdf: &Path,
    frame: Option<&str>,
    json: bool,
    allocations: &dyn Fn() -> usize,
) -> Result<(), String> {
    let model = Model::from_urdf_file(urdf).map_err(|e| e.to_string())?;
    let frame = match frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let report = crate::bench::bench(&model, frame, allocations);
    if json {
        outln!(
            "{}",
            serde_json::to_string(&report).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    outln!(
        "{} ({} DOF), frame {}, {}-row task; median of {} batches of {} calls over {} states",
        report.robot,
        report.dof,
        report.frame,
        report.task_rows,
        crate::bench::REPEATS,
        crate::bench::BATCH,
        crate::bench::STATES
    );
    for key in crate::bench::KEYS {
        if let (Some(ns), Some(allocs)) = (report.results.get(key), report.allocations.get(key)) {
            outln!("  {key:<13} {ns:>10.1} ns   {allocs} allocations");
        }
    }
    Ok(())
}
