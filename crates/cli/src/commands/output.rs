//! Where the commands' output goes and how it is written: one line on stdout ([`write_stdout`],
//! `outln!`), the output folder of a scenario and its options, pretty JSON files and
//! `summary.csv`.

use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use rbd_sim::recorder::Summary;
use rbd_sim::scenario::Scenario;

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
        $crate::commands::write_stdout(format_args!($($arg)*))?
    };
}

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
    pub(super) fn apply(&self, scenario: &mut Scenario) {
        if let Some(k) = self.record_every {
            scenario.record_every = k;
        }
        if let Some(n) = self.max_steps {
            scenario.max_steps = n;
        }
    }
}

/// Where figures and files go for a scenario under `out`: `out/<name>/` (the name is one safe
/// path component, [`rbd_sim::scenario::check_name`]).
pub fn scenario_folder(out: &Path, scenario: &Scenario) -> PathBuf {
    out.join(&scenario.name)
}

/// Writes `value` to `path` as pretty JSON and a final newline.
pub(super) fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `summary.csv`: a heading row and one row per run, numbers as `summary.json` has them.
pub(super) fn write_summary_csv(path: &Path, summaries: &[Summary]) -> Result<(), String> {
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
