//! `rbd-sim run` and `rbd-sim compare`: one method or several of a scenario, simulated, their
//! CSV, JSON and SVG files written and their table printed. The two share how one run is
//! simulated and written ([`write_comparison`] and the private `run_one`).

use std::fmt;
use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::Args;
use rbd_resolve::Strategy;

use rbd_sim::recorder::{CsvSink, Sink, Summary, file_stem};
use rbd_sim::scenario::{Scenario, check_distinct};
use rbd_sim::simulate::{RunResult, run as simulate};
use rbd_sim::{Prepared, SimError};

use super::output::{OutputArgs, scenario_folder, write_json, write_summary_csv};
use super::report::{ReportArgs, write_report};
use super::table::print_table;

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
    #[command(flatten)]
    #[allow(missing_docs)]
    pub report: ReportArgs,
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
    #[command(flatten)]
    #[allow(missing_docs)]
    pub report: ReportArgs,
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
    if let Some(path) = &args.report.report {
        let page = rbd_sim::report::run_report(&prepared, &result, &args.report.options());
        write_report(page, path)?;
    }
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
        check_distinct(&args.methods, "--methods").map_err(|e| e.to_string())?;
        scenario.methods = args.methods.clone();
    }
    args.output.apply(&mut scenario);
    compare_scenario(
        scenario,
        &args.scenario.display().to_string(),
        &args.output,
        args.json,
        &args.report,
    )
}

/// Prepares `scenario` (read from `file`), runs and writes its methods under `output` (and
/// the HTML page of `report`, if asked), and prints their table (or, with `json`, their
/// summaries as a JSON array).
pub(super) fn compare_scenario(
    scenario: Scenario,
    file: &str,
    output: &OutputArgs,
    json: bool,
    report: &ReportArgs,
) -> Result<(), String> {
    let prepared = Prepared::new(scenario, file).map_err(|e| e.to_string())?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    warn_unreachable(&prepared);
    let folder = scenario_folder(&output.out, &prepared.scenario);
    let results = write_runs(&prepared, &folder, !output.no_csv)?;
    if let Some(path) = &report.report {
        let page = rbd_sim::report::comparison_report(&prepared, &results, &report.options());
        write_report(page, path)?;
    }
    let summaries: Vec<Summary> = results.into_iter().map(|r| r.summary).collect();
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
    let results = write_runs(prepared, folder, csv)?;
    Ok(results.into_iter().map(|r| r.summary).collect())
}

/// [`write_comparison`], returning the runs with their records (for the report).
fn write_runs(prepared: &Prepared, folder: &Path, csv: bool) -> Result<Vec<RunResult>, String> {
    check_distinct(&prepared.scenario.methods, "methods").map_err(|e| e.to_string())?;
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
    Ok(results)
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
    // one column per coordinate of the run's state (a planar joint's, the reduced state's)
    let coordinates = &prepared.coordinates;
    let rows = prepared.scenario.row_names();
    let writer: Box<dyn Write> = Box::new(std::io::BufWriter::new(file));
    let sink = match strategy {
        Some(_) => CsvSink::on(writer, coordinates, &rows, &prepared.minor_names()),
        None => CsvSink::with_layout(writer, rbd_sim::Layout::joint_space_on(coordinates)),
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
