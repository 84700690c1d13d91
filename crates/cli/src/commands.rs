//! The work behind each `rbd-sim` subcommand, returning `Err(message)` for the binary to print
//! as one line. Kept in the library so that tests can call it. The clap argument structs are
//! derived here, where they are used; the binary only assembles them into its command tree.

use std::fmt;
use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::Vector3;
use rbd_core::{
    Data, JointOrder, LoadOptions, Model, aba, crba, forward_kinematics,
    forward_kinematics_velocity, frame_placement, gravity_torque, nonlinear_effects, rnea,
};
use rbd_jacobian::{ReferenceFrame, frame_bias_acceleration, frame_jacobian};
use rbd_resolve::Strategy;
use serde::{Deserialize, Serialize};

use rbd_sim::recorder::{CsvSink, Sink, Summary, file_stem};
use rbd_sim::scenario::{JointLimitPolicy, Scenario, check_distinct};
use rbd_sim::simulate::{RunResult, run as simulate};
use rbd_sim::{Prepared, SimError};

/// Writes one line on stdout; an error is returned, except a closed pipe: `rbd-sim … | head`
/// has already given its reader what it wanted, so exiting 0 is right, and the rest of the
/// output has nowhere to go.
pub fn write_stdout(line: fmt::Arguments<'_>) -> Result<(), String> {
    match writeln!(std::io::stdout(), "{line}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to stdout: {e}"))
        }
        _ => Ok(()),
    }
}

/// `println!` through [`write_stdout`], returning its error from the enclosing function.
macro_rules! outln {
    ($($arg:tt)*) => {
        write_stdout(format_args!($($arg)*))?
    };
}

/// The paper's scenario, shipped in `scenarios/paper.json`.
pub const PAPER_SCENARIO: &str = include_str!("../scenarios/paper.json");

/// What the columns of a comparison table mean; printed under every table and in `--help`.
pub const TABLE_LEGEND: &str = "\
Table columns:
  method         strategy and its parameters (files: <out>/<scenario>/<stem>.csv|svg|json,
                 stem = method with ':' and ',' replaced by '_')
  status         completed, or div@T / lim@T: diverged / stopped at a joint limit at T s
                 (why: stop_reason in summary.json)
  peak|τ|, at s, joint   largest |τᵢ| over the run (N·m or N), when, at which joint
  rms τ          root mean square of τ over every step and joint
  peak θ̇h·θ̈h     largest |θ̇_h·θ̈_h|, the stability index of the homogeneous term (Eq. 16)
  idx>0          share of steps with θ̇_h·θ̈_h > 0 (where the homogeneous term destabilises)
  flips          steps at which the homogeneous term went on or off (switching chatter)
  aspect         aspect switches: sign changes of the minors δᵢ of J ('-': not tracked)
  max pos m      largest error of the task's position rows, m
  max ori rad    largest error of the task's orientation rows, rad ('-': no such rows)
  limits q/v/τ   steps outside the position / velocity / effort limits ('-': not checked)";

/// The legend's lines for a joint-space run (`trajectory.type` "joint").
pub const JOINT_TABLE_LEGEND: &str = concat!(
    "  max q̃ rad      joint-space run: largest joint error ‖q_d − q‖, rad (in place of max pos m)\n",
    "  n/a            does not apply: a joint-space run has no task, homogeneous term or minors"
);

/// Output options of the commands that run scenarios.
#[derive(Args, Clone, Debug)]
pub struct OutputArgs {
    /// Output folder; a scenario's files go to its subfolder DIR/NAME, NAME the scenario's name.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Write every K-th step to the CSV files (default: the scenario's `record_every`, 1).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub record_every: Option<u64>,
    /// Do not write the per-step CSV files (summaries and figures are still written).
    #[arg(long)]
    pub no_csv: bool,
    /// Allow runs of up to N steps (default: the scenario's `max_steps`, 10⁷).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_steps: Option<u64>,
}

impl OutputArgs {
    fn apply(&self, scenario: &mut Scenario) {
        if let Some(k) = self.record_every {
            scenario.record_every = k;
        }
        if let Some(n) = self.max_steps {
            scenario.max_steps = n;
        }
    }
}

/// Arguments of the bare `rbd-sim --urdf FILE`: the paper's comparison on a planar 3-DOF arm.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// URDF of a planar three-joint arm to run the paper's scenario on.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// Tip frame (URDF link) the task controls.
    #[arg(long, value_name = "NAME", default_value = "tip")]
    pub frame: String,
    /// A method to compare, `name` or `name:key=value,...`; repeat the flag for several
    /// (default: all eight).
    #[arg(long = "methods", value_name = "METHOD")]
    pub methods: Vec<Strategy>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
}

/// Arguments of `rbd-sim run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scenario JSON file.
    #[arg(long, value_name = "FILE")]
    pub scenario: PathBuf,
    /// Method (default: the scenario's first); `name` or `name:key=value,...`.
    #[arg(long, value_name = "METHOD")]
    pub method: Option<Strategy>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: MethodParams,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `rbd-sim compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Scenario JSON file.
    #[arg(long, value_name = "FILE")]
    pub scenario: PathBuf,
    /// A method to run, `name` or `name:key=value,...`; repeat the flag for several
    /// (default: the scenario's list).
    #[arg(long = "methods", value_name = "METHOD")]
    pub methods: Vec<Strategy>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
    /// Print the summaries as a JSON array on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Strategy parameters that override the method's defaults in `rbd-sim run`.
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct MethodParams {
    /// α of norm-switching, rad/s² (> 0).
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// β of damped-torque, in [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// γ of damped-null-space, in [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub gamma: Option<f64>,
}

/// `rbd-sim --urdf FILE`: the paper's comparison on that arm, which must be a planar 3-DOF
/// arm (the paper's start posture and path are those of its three-rod arm).
pub fn paper(args: &PaperArgs) -> Result<(), String> {
    let Some(urdf) = &args.urdf else {
        return Err(
            "no --urdf given: try `rbd-sim --urdf robots/planar3.urdf`, or `rbd-sim --help`".into(),
        );
    };
    let mut scenario = Scenario::from_json(PAPER_SCENARIO, Path::new("."), "paper")
        .map_err(|e| format!("scenarios/paper.json: {e}"))?;
    let model = Model::from_urdf_file(urdf).map_err(|e| e.to_string())?;
    check_planar_three_joint(&model, &args.frame, scenario.q0.as_deref().unwrap_or(&[]))
        .map_err(|e| format!("{}: {e}", urdf.display()))?;
    scenario.urdf = urdf.clone();
    scenario.tip_frame = args.frame.clone();
    if !args.methods.is_empty() {
        check_distinct(&args.methods, "--methods")?;
        scenario.methods = args.methods.clone();
    }
    args.output.apply(&mut scenario);
    compare_scenario(scenario, &urdf.display().to_string(), &args.output, false)
}

/// The bare command runs the paper's scenario, whose start posture (180°, −90°, 0°) and path
/// only make sense on a three-joint arm turning about parallel z axes: every column of the
/// tip's Jacobian has the angular part (0, 0, ±1) at q₀.
fn check_planar_three_joint(model: &Model, frame: &str, q0: &[f64]) -> Result<(), String> {
    let hint = "write a scenario for this arm (docs/scenarios.md) and use `rbd-sim compare \
                --scenario FILE`, e.g. scenarios/iiwa-position.json";
    if model.nv() != 3 {
        return Err(format!(
            "this arm has {} DOF; the bare `rbd-sim --urdf` runs the paper's scenario, which \
             needs a planar 3-DOF arm like robots/planar3.urdf: {hint}",
            model.nv()
        ));
    }
    let tip = model
        .frame_index(frame)
        .ok_or_else(|| format!("--frame: no link named '{frame}'"))?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q0);
    let mut j = faer::Mat::zeros(6, 3);
    frame_jacobian(model, &data, tip, ReferenceFrame::World, j.as_mut())
        .map_err(|e| e.to_string())?;
    for (c, joint) in model.joints().iter().enumerate() {
        let about_z = j[(3, c)].abs() < 1e-9
            && j[(4, c)].abs() < 1e-9
            && (j[(5, c)].abs() - 1.0).abs() < 1e-9;
        if !about_z {
            return Err(format!(
                "joint '{}' does not turn about the world z axis; the bare `rbd-sim --urdf` \
                 runs the paper's scenario, which needs a planar 3-DOF arm: {hint}",
                joint.name
            ));
        }
    }
    Ok(())
}

/// `rbd-sim run --scenario FILE`.
pub fn run(args: &RunArgs) -> Result<(), String> {
    let mut scenario = Scenario::from_file(&args.scenario).map_err(|e| e.to_string())?;
    args.output.apply(&mut scenario);
    // a joint-space scenario has one controller and no method to choose or tune
    let strategy = if scenario.is_joint_space() {
        let given = [
            ("--method", args.method.is_some()),
            ("--alpha", args.params.alpha.is_some()),
            ("--beta", args.params.beta.is_some()),
            ("--gamma", args.params.gamma.is_some()),
        ];
        if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
            return Err(format!(
                "{flag}: {} has joint-space goals, tracked by joint computed torque; there is \
                 no redundancy-resolution method to choose or tune",
                args.scenario.display()
            ));
        }
        None
    } else {
        let mut strategy = args.method.unwrap_or(scenario.methods[0]);
        apply_overrides(&mut strategy, args.params)?;
        Some(strategy)
    };
    let file = args.scenario.display().to_string();
    let prepared = Prepared::new(scenario, &file).map_err(|e| e.to_string())?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    warn_unreachable(&prepared);
    let folder = scenario_folder(&args.output.out, &prepared.scenario);
    let result = run_one(&prepared, strategy, &folder, !args.output.no_csv)?;
    write_json(
        &folder.join(format!("{}.json", result.summary.file_stem)),
        &result.summary,
    )?;
    let figure = folder.join(format!("{}.svg", result.summary.file_stem));
    rbd_sim::plot::run_figure(&prepared, &result, &figure)
        .map_err(|e| format!("{}: {e}", figure.display()))?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&result.summary).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&prepared, std::slice::from_ref(&result.summary))?;
        eprintln!("files: {}", folder.display());
    }
    Ok(())
}

/// Warns when the desired path leaves the arm's reach: every method would fail on it, which
/// says nothing about the methods (see [`rbd_sim::sweep::reach`]).
fn warn_unreachable(prepared: &Prepared) {
    // a joint path's goals are checked against the joint limits instead
    if prepared.scenario.is_joint_space() {
        return;
    }
    if let Err(why) = rbd_sim::sweep::reach::check(prepared) {
        eprintln!("warning: {why}; every method will fail to follow it");
    }
}

/// `rbd-sim compare --scenario FILE`.
pub fn compare(args: &CompareArgs) -> Result<(), String> {
    let mut scenario = Scenario::from_file(&args.scenario).map_err(|e| e.to_string())?;
    if !args.methods.is_empty() {
        if scenario.is_joint_space() {
            return Err(format!(
                "--methods: {} has joint-space goals, tracked by joint computed torque; there \
                 is no redundancy-resolution method to compare",
                args.scenario.display()
            ));
        }
        check_distinct(&args.methods, "--methods")?;
        scenario.methods = args.methods.clone();
    }
    args.output.apply(&mut scenario);
    compare_scenario(
        scenario,
        &args.scenario.display().to_string(),
        &args.output,
        args.json,
    )
}

fn compare_scenario(
    scenario: Scenario,
    file: &str,
    output: &OutputArgs,
    json: bool,
) -> Result<(), String> {
    let prepared = Prepared::new(scenario, file).map_err(|e| e.to_string())?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    warn_unreachable(&prepared);
    let folder = scenario_folder(&output.out, &prepared.scenario);
    let summaries = write_comparison(&prepared, &folder, !output.no_csv)?;
    if json {
        outln!(
            "{}",
            serde_json::to_string(&summaries).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&prepared, &summaries)?;
        eprintln!("files: {}", folder.display());
    }
    Ok(())
}

/// Runs every method of the prepared scenario and writes its files under `folder`: per method
/// `<stem>.csv` (unless `csv` is false) and `<stem>.svg`, then `summary.json`, `summary.csv`
/// and `torques.svg`. Returns the summaries, in the scenario's order. A joint-space scenario
/// has one run, `joint-computed-torque`.
pub fn write_comparison(
    prepared: &Prepared,
    folder: &Path,
    csv: bool,
) -> Result<Vec<Summary>, String> {
    check_distinct(&prepared.scenario.methods, "methods")?;
    let runs: Vec<Option<Strategy>> = if prepared.scenario.is_joint_space() {
        vec![None]
    } else {
        prepared
            .scenario
            .methods
            .iter()
            .copied()
            .map(Some)
            .collect()
    };
    let mut results = Vec::with_capacity(runs.len());
    for strategy in runs {
        let result = run_one(prepared, strategy, folder, csv)?;
        let figure = folder.join(format!("{}.svg", result.summary.file_stem));
        rbd_sim::plot::run_figure(prepared, &result, &figure)
            .map_err(|e| format!("{}: {e}", figure.display()))?;
        results.push(result);
    }
    let summaries: Vec<Summary> = results.iter().map(|r| r.summary.clone()).collect();
    write_json(&folder.join("summary.json"), &summaries)?;
    write_summary_csv(&folder.join("summary.csv"), &summaries)?;
    let figure = folder.join("torques.svg");
    rbd_sim::plot::comparison_figure(prepared, &results, &figure)
        .map_err(|e| format!("{}: {e}", figure.display()))?;
    Ok(summaries)
}

/// A progress bar of `steps` control periods labelled `label` on stderr, when stderr is a
/// terminal.
fn progress_bar(steps: usize, label: String) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(steps as u64);
        bar.set_message(label);
        bar
    })
}

/// Runs one method (`None`: the joint controller of a joint-space scenario), streaming its CSV
/// to `folder/<stem>.csv` when `csv` is true.
fn run_one(
    prepared: &Prepared,
    strategy: Option<Strategy>,
    folder: &Path,
    csv: bool,
) -> Result<RunResult, String> {
    fs::create_dir_all(folder)
        .map_err(|e| format!("{}: cannot create folder: {e}", folder.display()))?;
    let go = |sink: Option<&mut dyn Sink>| {
        let label = strategy.map_or_else(
            || rbd_sim::prepared::JOINT_COMPUTED_TORQUE.to_owned(),
            |s| s.to_string(),
        );
        let bar = progress_bar(prepared.steps, label);
        let mut tick = |done: usize, _steps: usize| {
            if let Some(bar) = &bar {
                bar.set_position(done as u64);
            }
        };
        let result = match strategy {
            Some(strategy) => simulate(prepared, strategy, sink, Some(&mut tick)),
            None => rbd_sim::simulate::run_joint_space(prepared, sink, Some(&mut tick)),
        };
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
        result
    };
    if !csv {
        return go(None).map_err(|e| e.to_string());
    }
    let stem = strategy.map_or_else(
        || rbd_sim::prepared::JOINT_COMPUTED_TORQUE.to_owned(),
        file_stem,
    );
    let csv_path = folder.join(format!("{stem}.csv"));
    let in_csv = |e: &dyn fmt::Display| format!("{}: {e}", csv_path.display());
    let file = fs::File::create(&csv_path).map_err(|e| in_csv(&e))?;
    let joint_names: Vec<String> = prepared.model.joint_names().map(str::to_owned).collect();
    let rows = prepared.scenario.row_names();
    let writer: Box<dyn Write> = Box::new(std::io::BufWriter::new(file));
    let sink = match strategy {
        Some(_) => CsvSink::new(writer, &joint_names, &rows, &prepared.minor_names()),
        None => CsvSink::joint_space(writer, &joint_names),
    };
    let mut sink = sink.map_err(|e| in_csv(&e))?;
    go(Some(&mut sink)).map_err(|e| match e {
        SimError::Csv(_) | SimError::Io(_) => in_csv(&e),
        other => other.to_string(),
    })
}

fn apply_overrides(strategy: &mut Strategy, o: MethodParams) -> Result<(), String> {
    let name = strategy.name();
    for (flag, value) in [("alpha", o.alpha), ("beta", o.beta), ("gamma", o.gamma)] {
        let Some(value) = value else { continue };
        match (&mut *strategy, flag) {
            (Strategy::NormSwitching { alpha, .. }, "alpha") => *alpha = value,
            (Strategy::DampedTorque { beta }, "beta") => *beta = value,
            (Strategy::DampedNullSpace { gamma }, "gamma") => *gamma = value,
            _ => return Err(format!("--{flag} does not apply to method {name}")),
        }
    }
    strategy
        .validate()
        .map_err(|e| format!("--method {name}: {e}"))
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

fn write_summary_csv(path: &Path, summaries: &[Summary]) -> Result<(), String> {
    let fail = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    w.write_record([
        "method",
        "file_stem",
        "status",
        "peak_torque",
        "peak_torque_time",
        "peak_torque_joint",
        "rms_torque",
        "torque_squared_integral",
        "torque_total_variation",
        "peak_stability_index",
        "positive_index_fraction",
        "branch_flips",
        "aspect_switches",
        "final_position_error",
        "max_position_error",
        "final_orientation_error",
        "max_orientation_error",
        "final_joint_error",
        "max_joint_error",
        "diverged_at",
        "stop_reason",
        "joint_limits",
        "limit_violations",
        "position_limit_violations",
        "velocity_limit_violations",
        "effort_limit_violations",
        "first_limit_violation",
        "steps",
        "simulated_time",
        "notes",
    ])
    .map_err(fail)?;
    // numbers as summary.json writes them (shortest round-trip form, 1e-300 not 300 zeros)
    let number =
        |x: f64| serde_json::Number::from_f64(x).map_or_else(|| x.to_string(), |n| n.to_string());
    let opt = |x: Option<f64>| x.map(number).unwrap_or_default();
    for s in summaries {
        let limits = &s.limit_violations_by_kind;
        w.write_record([
            s.method.clone(),
            s.file_stem.clone(),
            s.status.as_str().to_owned(),
            number(s.peak_torque),
            number(s.peak_torque_time),
            s.peak_torque_joint.clone(),
            number(s.rms_torque),
            number(s.torque_squared_integral),
            number(s.torque_total_variation),
            opt(s.peak_stability_index),
            opt(s.positive_index_fraction),
            s.branch_flips.map(|f| f.to_string()).unwrap_or_default(),
            s.aspect_switches
                .as_ref()
                .map(|a| a.len().to_string())
                .unwrap_or_default(),
            opt(s.final_position_error),
            opt(s.max_position_error),
            opt(s.final_orientation_error),
            opt(s.max_orientation_error),
            opt(s.final_joint_error),
            opt(s.max_joint_error),
            opt(s.diverged_at),
            s.stop_reason.clone().unwrap_or_default(),
            s.joint_limits.as_str().to_owned(),
            s.limit_violations.to_string(),
            limits.position.to_string(),
            limits.velocity.to_string(),
            limits.effort.to_string(),
            opt(s.first_limit_violation),
            s.steps.to_string(),
            number(s.simulated_time),
            s.notes.join("; "),
        ])
        .map_err(fail)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

/// The comparison table, its legend and the runs' notes, on stdout.
fn print_table(prepared: &Prepared, summaries: &[Summary]) -> Result<(), String> {
    let sc = &prepared.scenario;
    outln!(
        "{} — {} ({} DOF), frame {}, {}, {} s at {} ms{}, joint limits: {}",
        sc.name,
        prepared.model.name(),
        prepared.model.nv(),
        sc.tip_frame,
        if sc.is_joint_space() {
            "joint-space goals".to_owned()
        } else {
            format!("{} task rows", sc.task_dim())
        },
        sc.duration,
        rbd_sim::time::tidy_time(sc.step * 1e3),
        match sc.control_period {
            Some(period) => format!(
                " (control every {} ms)",
                rbd_sim::time::tidy_time(period * 1e3)
            ),
            None => String::new(),
        },
        sc.joint_limits.as_str()
    );
    let width = |heading: &str, values: &mut dyn Iterator<Item = &str>| {
        values
            .map(display_width)
            .chain([display_width(heading)])
            .max()
            .unwrap_or(0)
    };
    let method_width = width("method", &mut summaries.iter().map(|s| s.method.as_str()));
    // a joint-space run's tracking error is ‖q_d − q‖ in rad, in its own column
    let joint_space = summaries.iter().any(|s| s.max_joint_error.is_some());
    let joint_width = width(
        "joint",
        &mut summaries.iter().map(|s| s.peak_torque_joint.as_str()),
    );
    // (heading, width, left-aligned)
    let columns = [
        ("method", method_width, true),
        ("status", 9, false),
        ("peak|τ| N·m", 12, false),
        ("at s", 7, false),
        ("joint", joint_width, true),
        ("rms τ", 10, false),
        ("peak θ̇h·θ̈h", 11, false),
        ("idx>0", 7, false),
        ("flips", 6, false),
        ("aspect", 6, false),
        if joint_space {
            ("max q̃ rad", 10, false)
        } else {
            ("max pos m", 10, false)
        },
        ("max ori rad", 11, false),
        ("limits q/v/τ", 12, false),
    ];
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&columns)
            .map(|(text, &(_, width, left))| pad(text, width, left))
            .collect();
        padded.join(" ").trim_end().to_owned()
    };
    let headings: Vec<String> = columns.iter().map(|c| c.0.to_owned()).collect();
    outln!("{}", line(&headings));
    for s in summaries {
        let status = match s.diverged_at {
            Some(t) => format!("{}@{t:.2}", &s.status.as_str()[..3]),
            None => s.status.as_str().to_owned(),
        };
        // n/a: what a joint-space run has no task for
        let na = || "n/a".to_owned();
        let aspect = match &s.aspect_switches {
            Some(a) => a.len().to_string(),
            None if s.max_joint_error.is_some() => na(),
            None => "-".to_owned(),
        };
        let orientation = match s.max_orientation_error {
            Some(e) => format!("{e:.3e}"),
            None if s.max_joint_error.is_some() => na(),
            None => "-".to_owned(),
        };

        let limits = if s.joint_limits == JointLimitPolicy::Ignore {
            "-".to_owned()
        } else {
            let k = &s.limit_violations_by_kind;
            format!("{}/{}/{}", k.position, k.velocity, k.effort)
        };
        let mut cells = [
            s.method.clone(),
            status,
            format!("{:.4e}", s.peak_torque),
            format!("{:.3}", s.peak_torque_time),
            s.peak_torque_joint.clone(),
            format!("{:.4e}", s.rms_torque),
            s.peak_stability_index
                .map_or_else(na, |x| format!("{x:.3e}")),
            s.positive_index_fraction
                .map_or_else(na, |x| format!("{:.1}%", 100.0 * x)),
            s.branch_flips.map_or_else(na, |f| f.to_string()),
            aspect,
            s.max_position_error
                .or(s.max_joint_error)
                .map_or_else(na, |x| format!("{x:.3e}")),
            orientation,
            limits,
        ];
        if s.steps == 0 {
            // nothing was measured: no numbers to show
            for cell in &mut cells[2..] {
                *cell = "-".to_owned();
            }
        }
        outln!("{}", line(&cells));
    }
    // each note once, with the runs it concerns unless it concerns them all
    let mut notes: Vec<&String> = Vec::new();
    for note in summaries.iter().flat_map(|s| &s.notes) {
        if !notes.contains(&note) {
            notes.push(note);
        }
    }
    for note in notes {
        let runs: Vec<&str> = summaries
            .iter()
            .filter(|s| s.notes.contains(note))
            .map(|s| s.method.as_str())
            .collect();
        if runs.len() == summaries.len() {
            outln!("note: {note}");
        } else {
            outln!("note: {}: {note}", runs.join(", "));
        }
    }
    outln!("{TABLE_LEGEND}");
    if joint_space {
        outln!("{JOINT_TABLE_LEGEND}");
    }
    Ok(())
}

/// Width of `text` on a terminal: its characters without the combining marks (the dots of
/// `θ̇`), which take no column.
pub fn display_width(text: &str) -> usize {
    text.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// `text` padded with spaces to `width` terminal columns, on the right (`left`) or the left.
fn pad(text: &str, width: usize, left: bool) -> String {
    let fill = " ".repeat(width.saturating_sub(display_width(text)));
    if left {
        format!("{text}{fill}")
    } else {
        format!("{fill}{text}")
    }
}

/// Arguments of `rbd-sim eval`.
#[derive(Args, Debug, Default)]
pub struct EvalArgs {
    /// URDF file.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Joint positions, comma-separated, rad or m, in joint order.
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities (default zero).
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub v: Option<String>,
    /// Joint accelerations (default zero).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub a: Option<String>,
    /// Joint torques: also report ABA forward dynamics.
    #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Frame for placement, Jacobian and J̇q̇ (default: the last link of the file's tree walk).
    #[arg(long, value_name = "NAME")]
    pub frame: Option<String>,
    /// Gravity gx,gy,gz in m/s² (default 0,0,-9.81).
    #[arg(long, value_name = "G", allow_hyphen_values = true)]
    pub gravity: Option<String>,
    /// A JSON array of {"q", "v", "a", "tau"} objects to evaluate in a batch.
    #[arg(long, value_name = "FILE", conflicts_with = "q")]
    pub states: Option<PathBuf>,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Whether the robot gets a floating base (`--floating-base`).
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct FloatingBaseArg {
    /// Add a 6-DOF free-flyer root joint (`root_joint`, as Pinocchio's JointModelFreeFlyer):
    /// q then starts with the base position x,y,z (m) and quaternion qx,qy,qz,qw (nq = nv + 1),
    /// v with the base's linear and angular velocity in the base frame.
    #[arg(long = "floating-base")]
    pub enabled: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    q: Vec<f64>,
    v: Option<Vec<f64>>,
    a: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
}

/// The order of sibling joints, and so of every joint-space vector (`--joint-order`).
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct JointOrderArg {
    /// Order of sibling joints in q, v, a and τ: `file` (depth-first, children in file order)
    /// or `pinocchio` (children sorted by joint name, as Pinocchio's URDF parser orders them).
    #[arg(long = "joint-order", value_name = "ORDER", value_enum, default_value_t = JointOrderChoice::File)]
    pub order: JointOrderChoice,
}

/// The values of `--joint-order`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointOrderChoice {
    /// Depth-first over the URDF tree, children in file order (rbd's default).
    #[default]
    File,
    /// Depth-first, children sorted by joint name (Pinocchio's order).
    Pinocchio,
}

/// Loads `urdf` with the joint order asked for; the error is the loader's (one line per error).
pub fn load_model(urdf: &Path, order: JointOrderArg) -> Result<Model, String> {
    load_model_with(urdf, order, FloatingBaseArg::default())
}

/// Loads `urdf` with the joint order and the floating base asked for.
pub fn load_model_with(
    urdf: &Path,
    order: JointOrderArg,
    floating_base: FloatingBaseArg,
) -> Result<Model, String> {
    let order = match order.order {
        JointOrderChoice::File => JointOrder::File,
        JointOrderChoice::Pinocchio => JointOrder::Pinocchio,
    };
    let options = LoadOptions::default()
        .with_joint_order(order)
        .with_floating_base(floating_base.enabled);
    Model::from_urdf_file_with(urdf, options).map_err(|e| e.to_string())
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

/// Everything `rbd-sim eval` reports for one state (SI units, joint order). Every number is
/// finite: a state whose results overflow is an error naming the quantity.
#[derive(Clone, Debug, Serialize)]
pub struct Evaluation {
    /// Joint names, in the order of every vector.
    pub joint_names: Vec<String>,
    /// The name of each velocity coordinate (the joint's, with `[k]` for the floating base's
    /// six), for messages.
    #[serde(skip)]
    pub dof_names: Vec<String>,
    /// Inverse dynamics τ = M a + C v + g (RNEA), N·m or N.
    pub tau: Vec<f64>,
    /// Joint-space inertia M(q) (CRBA), rows.
    pub mass_matrix: Vec<Vec<f64>>,
    /// Nonlinear effects N = C v + g.
    pub nonlinear_effects: Vec<f64>,
    /// Gravity torque g(q).
    pub gravity_torque: Vec<f64>,
    /// Forward dynamics (ABA) under the given τ, rad/s² or m/s²; absent without `--tau`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ddq: Option<Vec<f64>>,
    /// The frame of the quantities below.
    pub frame: String,
    /// World rotation of the frame, rows.
    pub rotation: [[f64; 3]; 3],
    /// World position of the frame origin, m.
    pub translation: [f64; 3],
    /// 6×n frame Jacobian, LocalWorldAligned, `[linear; angular]` rows.
    pub jacobian: Vec<Vec<f64>>,
    /// J̇q̇ of the frame, LocalWorldAligned, `[linear; angular]`.
    pub jdot_qdot: [f64; 6],
}

impl Evaluation {
    /// The first non-finite number, named by quantity and joint (or by index for the frame's
    /// quantities), with its value.
    fn first_non_finite(&self) -> Option<(String, f64)> {
        let names = &self.dof_names;
        let per_joint = |what: &str, x: &[f64]| {
            let i = x.iter().position(|x| !x.is_finite())?;
            Some((format!("{what} at joint '{}'", names[i]), x[i]))
        };
        let indexed = |what: &str, x: &[f64]| {
            let i = x.iter().position(|x| !x.is_finite())?;
            Some((format!("{what}[{i}]"), x[i]))
        };
        let mass = self.mass_matrix.iter().enumerate().find_map(|(i, row)| {
            let j = row.iter().position(|x| !x.is_finite())?;
            Some((
                format!("mass_matrix at joints '{}', '{}'", names[i], names[j]),
                row[j],
            ))
        });
        let rows = |what: &str, rows: &[Vec<f64>]| {
            rows.iter()
                .enumerate()
                .find_map(|(i, r)| indexed(&format!("{what}[{i}]"), r))
        };
        let rotation: Vec<Vec<f64>> = self.rotation.iter().map(|r| r.to_vec()).collect();
        per_joint("tau", &self.tau)
            .or(mass)
            .or_else(|| per_joint("nonlinear_effects", &self.nonlinear_effects))
            .or_else(|| per_joint("gravity_torque", &self.gravity_torque))
            .or_else(|| self.ddq.as_ref().and_then(|d| per_joint("ddq", d)))
            .or_else(|| rows("rotation", &rotation))
            .or_else(|| indexed("translation", &self.translation))
            .or_else(|| rows("jacobian", &self.jacobian))
            .or_else(|| indexed("jdot_qdot", &self.jdot_qdot))
    }
}

/// Evaluates the states `rbd-sim eval` was given: the model (with `--gravity`), the frame and
/// one [`Evaluation`] per state. An input or a result that is not finite is an error.
pub fn evaluate_states(args: &EvalArgs) -> Result<(Model, Vec<Evaluation>), String> {
    let mut model = load_model_with(&args.urdf, args.joint_order, args.floating_base)?;
    if let Some(g) = &args.gravity {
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
    let frame = match &args.frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", args.urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let batch = args.states.is_some();
    let states: Vec<State> = match (&args.states, &args.q) {
        (Some(path), _) => {
            let text = fs::read_to_string(path)
                .map_err(|e| format!("{}: cannot read file: {e}", path.display()))?;
            serde_json::from_str(&text).map_err(|e| {
                format!(
                    "{}: expected a JSON array of {{\"q\", \"v\", \"a\", \"tau\"}} objects: {e}",
                    path.display()
                )
            })?
        }
        (None, Some(q)) => vec![State {
            q: parse_vector("--q", q)?,
            v: args
                .v
                .as_deref()
                .map(|v| parse_vector("--v", v))
                .transpose()?,
            a: args
                .a
                .as_deref()
                .map(|a| parse_vector("--a", a))
                .transpose()?,
            tau: args
                .tau
                .as_deref()
                .map(|t| parse_vector("--tau", t))
                .transpose()?,
        }],
        (None, None) => return Err("eval needs --q (or --states FILE)".into()),
    };
    if let (Some(path), true) = (&args.states, states.is_empty()) {
        return Err(format!(
            "{}: no states to evaluate (the array is empty)",
            path.display()
        ));
    }
    let mut data = Data::new(&model);
    let mut out = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let at = |what: &str| {
            if batch {
                format!("state {k}: `{what}`")
            } else {
                format!("--{what}")
            }
        };
        let zeros = vec![0.0; model.nv()];
        let v = s.v.as_deref().unwrap_or(&zeros);
        let a = s.a.as_deref().unwrap_or(&zeros);
        model
            .check_configuration(&at("q"), &s.q)
            .map_err(|e| e.to_string())?;
        for (what, x) in [("v", Some(v)), ("a", Some(a)), ("tau", s.tau.as_deref())] {
            if let Some(x) = x {
                model
                    .check_vector(&at(what), x)
                    .map_err(|e| e.to_string())?;
            }
        }
        // an algorithm that refuses the state (ABA on a subtree without inertia) names it
        let evaluation = evaluate(&model, &mut data, frame, &s.q, v, a, s.tau.as_deref())
            .map_err(|e| format!("{}: {}: {e}", args.urdf.display(), at("tau")))?;
        if let Some((what, value)) = evaluation.first_non_finite() {
            let state = if batch {
                format!("state {k}: ")
            } else {
                String::new()
            };
            return Err(format!(
                "{state}{what} is {value}, not a finite number: the inputs overflow f64 \
                 arithmetic, or the model cannot be evaluated there"
            ));
        }
        out.push(evaluation);
    }
    Ok((model, out))
}

/// `rbd-sim eval`.
pub fn eval(args: &EvalArgs) -> Result<(), String> {
    let (model, out) = evaluate_states(args)?;
    if args.json {
        let text = if args.states.is_some() {
            serde_json::to_string(&out)
        } else {
            serde_json::to_string(&out[0])
        };
        outln!("{}", text.map_err(|e| e.to_string())?);
        return Ok(());
    }
    outln!(
        "{} ({} DOF), frame {}; joints: {}",
        model.name(),
        model.nv(),
        out.first().map_or("", |e| e.frame.as_str()),
        model.joint_names().collect::<Vec<_>>().join(", ")
    );
    // numbers as --json writes them (shortest round-trip form); all are finite by now
    let list = |x: &[f64]| serde_json::to_string(x).unwrap_or_default();
    for (k, e) in out.iter().enumerate() {
        if out.len() > 1 {
            outln!("state {k}:");
        }
        outln!("  {:<18} {}", "tau", list(&e.tau));
        outln!(
            "  {:<18} {}",
            "nonlinear_effects",
            list(&e.nonlinear_effects)
        );
        outln!("  {:<18} {}", "gravity_torque", list(&e.gravity_torque));
        if let Some(ddq) = &e.ddq {
            outln!("  {:<18} {}", "ddq", list(ddq));
        }
        outln!("  {:<18} {}", "translation", list(&e.translation));
        outln!("  {:<18} {}", "jdot_qdot", list(&e.jdot_qdot));
        for (what, rows) in [
            ("mass_matrix", &e.mass_matrix),
            ("rotation", &e.rotation.iter().map(|r| r.to_vec()).collect()),
            ("jacobian", &e.jacobian),
        ] {
            outln!("  {what}:");
            for r in rows {
                outln!("    {}", list(r));
            }
        }
    }
    Ok(())
}

fn rows_of(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn evaluate(
    model: &Model,
    data: &mut Data,
    frame: usize,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: Option<&[f64]>,
) -> Result<Evaluation, String> {
    let n = model.nv();
    let inverse = rnea(model, data, q, v, a).to_vec();
    let mass_matrix = rows_of(crba(model, data, q).as_ref());
    let nle = nonlinear_effects(model, data, q, v).to_vec();
    let gravity = gravity_torque(model, data, q).to_vec();
    let ddq = match tau {
        Some(tau) => Some(
            aba(model, data, q, v, tau)
                .map_err(|e| e.to_string())?
                .to_vec(),
        ),
        None => None,
    };
    forward_kinematics_velocity(model, data, q, v);
    let pose = frame_placement(model, data, frame);
    let r = pose.rotation;
    let mut j = faer::Mat::zeros(6, n);
    frame_jacobian(
        model,
        data,
        frame,
        ReferenceFrame::LocalWorldAligned,
        j.as_mut(),
    )
    .map_err(|e| format!("jacobian: {e}"))?;
    let bias =
        frame_bias_acceleration(model, data, frame).map_err(|e| format!("jdot_qdot: {e}"))?;
    Ok(Evaluation {
        joint_names: model.joint_names().map(str::to_owned).collect(),
        dof_names: (0..n).map(|k| model.dof_name(k)).collect(),
        tau: inverse,
        mass_matrix,
        nonlinear_effects: nle,
        gravity_torque: gravity,
        ddq,
        frame: model.frames()[frame].name.clone(),
        rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
        translation: [pose.translation.x, pose.translation.y, pose.translation.z],
        jacobian: rows_of(j.as_ref()),
        jdot_qdot: bias.to_array(),
    })
}

/// Arguments of `rbd-sim info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// URDF file.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Print JSON (limits the URDF does not give are `null`: no limit).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct InfoMimic<'a> {
    joint: &'a str,
    multiplier: f64,
    offset: f64,
}

#[derive(Serialize)]
struct InfoJoint<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'static str,
    child_link: &'a str,
    axis: [f64; 3],
    lower: Option<f64>,
    upper: Option<f64>,
    velocity: Option<f64>,
    effort: Option<f64>,
    mimic: Option<InfoMimic<'a>>,
}

#[derive(Serialize)]
struct InfoFrame<'a> {
    name: &'a str,
    joint: Option<&'a str>,
    translation: [f64; 3],
}

#[derive(Serialize)]
struct Info<'a> {
    robot: &'a str,
    file: String,
    dof: usize,
    nq: usize,
    total_mass: f64,
    gravity: [f64; 3],
    joints: Vec<InfoJoint<'a>>,
    frames: Vec<InfoFrame<'a>>,
    warnings: Vec<String>,
}

/// `rbd-sim info`.
pub fn info(args: &InfoArgs) -> Result<(), String> {
    let urdf = &args.urdf;
    let model = load_model_with(urdf, args.joint_order, args.floating_base)?;
    // an infinite limit is "no limit"; a NaN would be a loader defect, refused here
    let limit = |x: f64| x.is_finite().then_some(x);
    let joints: Vec<InfoJoint<'_>> = model
        .joints()
        .iter()
        .map(|j| InfoJoint {
            name: &j.name,
            kind: j.kind.urdf_name(),
            child_link: &j.child_link,
            axis: [j.axis.x, j.axis.y, j.axis.z],
            lower: limit(j.limits.lower),
            upper: limit(j.limits.upper),
            velocity: limit(j.limits.velocity),
            effort: limit(j.limits.effort),
            mimic: j.mimic.as_ref().map(|m| InfoMimic {
                joint: &m.joint,
                multiplier: m.multiplier,
                offset: m.offset,
            }),
        })
        .collect();
    let frames: Vec<InfoFrame<'_>> = model
        .frames()
        .iter()
        .map(|f| InfoFrame {
            name: &f.name,
            joint: (f.body > 0).then(|| model.joints()[f.body - 1].name.as_str()),
            translation: [
                f.placement.translation.x,
                f.placement.translation.y,
                f.placement.translation.z,
            ],
        })
        .collect();
    let g = model.gravity();
    let info = Info {
        robot: model.name(),
        file: urdf.display().to_string(),
        dof: model.nv(),
        nq: model.nq(),
        total_mass: model.total_mass(),
        gravity: [g.x, g.y, g.z],
        joints,
        frames,
        warnings: model.warnings().iter().map(|w| w.to_string()).collect(),
    };
    // what info prints must be finite numbers (or `null`/`none` for an absent limit)
    let at_fault = |what: String| format!("{}: {what} is not finite", urdf.display());
    if !info.total_mass.is_finite() {
        return Err(at_fault("the total mass".into()));
    }
    for j in model.joints() {
        let l = &j.limits;
        if j.axis.iter().any(|x| !x.is_finite())
            || [l.lower, l.upper, l.velocity, l.effort]
                .iter()
                .any(|x| x.is_nan())
        {
            return Err(at_fault(format!(
                "the axis or a limit of joint '{}'",
                j.name
            )));
        }
    }
    for f in &info.frames {
        if f.translation.iter().any(|x| !x.is_finite()) {
            return Err(at_fault(format!("the position of frame '{}'", f.name)));
        }
    }
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&info).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    outln!(
        "{} ({}): {} DOF, moving mass {:.4} kg",
        info.robot,
        urdf.display(),
        info.dof,
        info.total_mass
    );
    let w = info
        .joints
        .iter()
        .map(|j| j.name.chars().count())
        .max()
        .unwrap_or(0)
        .max("joint".len());
    outln!(
        "{:<4} {:<w$} {:<11} {:>10} {:>10} {:>9} {:>9}",
        "#",
        "joint",
        "type",
        "lower",
        "upper",
        "velocity",
        "effort"
    );
    let show =
        |x: Option<f64>, digits: usize| x.map_or("none".to_owned(), |x| format!("{x:.digits$}"));
    for (k, j) in info.joints.iter().enumerate() {
        outln!(
            "{:<4} {:<w$} {:<11} {:>10} {:>10} {:>9} {:>9}",
            k,
            j.name,
            j.kind,
            show(j.lower, 4),
            show(j.upper, 4),
            show(j.velocity, 3),
            show(j.effort, 3)
        );
    }
    let frame_names: Vec<&str> = info.frames.iter().map(|f| f.name).collect();
    outln!("frames: {}", frame_names.join(", "));
    for w in &info.warnings {
        outln!("warning: {w}");
    }
    Ok(())
}

/// Where figures and files go for a scenario under `out`: `out/<name>/` (the name is one safe
/// path component, [`crate::scenario::check_name`]).
pub fn scenario_folder(out: &Path, scenario: &Scenario) -> PathBuf {
    out.join(&scenario.name)
}

/// Arguments of `rbd-sim bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// URDF file (not with `--scaling`).
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "scaling",
        conflicts_with = "scaling"
    )]
    pub urdf: Option<PathBuf>,
    /// Time generated spatial chains instead of a URDF: RNEA, ABA, Jacobian, CRBA and the
    /// control step of every strategy on the dense and the recursive path (Markdown tables).
    #[arg(long)]
    pub scaling: bool,
    /// Chain sizes (joints) of `--scaling`, comma-separated.
    #[arg(long, value_name = "N,N,…", value_delimiter = ',', default_values_t = crate::scaling::DEFAULT_SIZES, requires = "scaling")]
    pub sizes: Vec<usize>,
    /// Frame for the Jacobian, J̇q̇ and the task (default: the last link of the tree walk).
    #[arg(long, value_name = "NAME")]
    pub frame: Option<String>,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Print JSON: {"robot", "dof", "results": {key: ns}, "allocations": {key: count}}; with
    /// `--scaling`, one object per chain: {"dof", "rnea", "aba", "jacobian", "crba": {"ns",
    /// "allocations"}, "steps": [{"strategy", "dense", "recursive"}]}.
    #[arg(long)]
    pub json: bool,
}

/// `rbd-sim bench`: times every hot path on `urdf`; `allocations` reads the binary's counter.
pub fn bench(args: &BenchArgs, allocations: &dyn Fn() -> usize) -> Result<(), String> {
    if args.scaling {
        if let Some(bad) = args.sizes.iter().find(|n| **n == 0) {
            return Err(format!(
                "--sizes: a chain needs at least one joint, found {bad}"
            ));
        }
        let chains = crate::scaling::scaling(&args.sizes, allocations)?;
        if args.json {
            outln!(
                "{}",
                serde_json::to_string(&chains).map_err(|e| e.to_string())?
            );
        } else {
            outln!("{}", crate::scaling::markdown(&chains));
        }
        return Ok(());
    }
    let Some(urdf) = &args.urdf else {
        return Err("bench: --urdf FILE or --scaling is required".to_owned());
    };
    let model = load_model_with(urdf, args.joint_order, args.floating_base)?;
    let frame = match &args.frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let report = crate::bench::bench(&model, frame, allocations)
        .map_err(|e| format!("{}: {e}", urdf.display()))?;
    if args.json {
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

/// Arguments of `rbd-sim sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Sweep spec JSON file (docs/sweeps.md).
    #[arg(long, value_name = "FILE")]
    pub spec: PathBuf,
    /// Output folder: rows/chunk-*.parquet, summary.json, manifest.json, figures.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Run only part I of K (0 ≤ I < K): chunk k belongs to part k mod K.
    #[arg(long, value_name = "I/K")]
    pub shard: Option<rbd_sim::sweep::Shard>,
    /// Print summary.json on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `rbd-sim sweep --spec FILE --out DIR`.
pub fn sweep(args: &SweepArgs) -> Result<(), String> {
    let spec = rbd_sim::sweep::Spec::from_file(&args.spec)?;
    let shard = args.shard.unwrap_or(rbd_sim::sweep::Shard::ALL);
    let threads = args
        .threads
        .map(|n| usize::try_from(n).unwrap_or(usize::MAX));
    let progress = rbd_sim::sweep::sweep(&spec, &args.out, shard, threads, true)?;
    if progress.skipped > 0 {
        eprintln!(
            "skipped {} of {} chunks already written",
            progress.skipped, progress.chunks
        );
    }
    let summary = rbd_sim::sweep::finish(&spec, &args.out)?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&summary).map_err(|e| e.to_string())?
        );
    } else {
        eprintln!(
            "{} runs in {} ({} of {} chunks present); files: {}",
            progress.runs,
            if progress.ran == 1 {
                "1 chunk".to_owned()
            } else {
                format!("{} chunks", progress.ran)
            },
            summary.chunks_found,
            summary.chunks,
            args.out.display()
        );
    }
    Ok(())
}
