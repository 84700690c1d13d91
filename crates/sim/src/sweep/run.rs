//! The sweep engine: units (grid point, sample) grouped in chunks, chunks run on a rayon pool,
//! each chunk's rows written atomically to its own Parquet file.
//!
//! A chunk's rows depend only on the spec and the chunk's number, never on the thread that ran
//! it or on the other chunks, so 1 thread and N threads, one machine or a cluster, write the
//! same rows (but for `wall_time`). A finished chunk is a file `rows/chunk-NNNNNN.parquet`,
//! renamed into place only once complete: a rerun skips the chunks whose file exists, and an
//! interrupted write leaves only a temporary file, which is ignored and overwritten.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::Value;

use crate::prepared::Prepared;
use crate::qp_stats::QpSummary;
use crate::recorder::Summary;
use crate::simulate::run_summary;
use crate::sweep::error::SweepError;
pub use crate::sweep::folder::{chunk_path, rows_folder};
use crate::sweep::reach;
use crate::sweep::spec::{Spec, Unit};
use crate::sweep::table::{Table, Values};

/// Status of a run whose path leaves the arm's reach (no method was run).
pub const UNREACHABLE: &str = "unreachable";
/// Status of a run that could not be set up (e.g. a drawn q₀ the scenario refuses).
pub const FAILED: &str = "failed";

/// One run's row. `None` where a value does not apply (an unreachable run has no torque).
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Hash of (spec, sample, method, grid point), 16 hex digits.
    pub run_id: String,
    /// Sample index.
    pub sample: u64,
    /// Grid point index.
    pub grid_point: u64,
    /// Method label with every parameter.
    pub method: String,
    /// Grid values, one per grid key.
    pub grid: Vec<Value>,
    /// Start posture, rad (or m), joint order.
    pub q0: Vec<f64>,
    /// Path end over the task's position rows, m.
    pub path_end: Option<Vec<f64>>,
    /// Path length, m.
    pub path_length: Option<f64>,
    /// `completed`, `diverged`, `limit-reached`, `unreachable` or `failed`.
    pub status: String,
    /// Why the run stopped early, was not run or failed.
    pub reason: Option<String>,
    /// Simulated time at the run's end, s.
    pub stop_time: Option<f64>,
    /// Largest |τᵢ|, N·m (or N).
    pub peak_torque: Option<f64>,
    /// Its time, s.
    pub peak_torque_time: Option<f64>,
    /// Its joint.
    pub peak_torque_joint: Option<String>,
    /// RMS of τ over the steps and joints, N·m.
    pub rms_torque: Option<f64>,
    /// Largest position error, m.
    pub max_position_error: Option<f64>,
    /// Largest orientation error, rad (tasks with orientation rows).
    pub max_orientation_error: Option<f64>,
    /// Steps at which the homogeneous term went on or off.
    pub branch_flips: Option<i64>,
    /// Aspect switches (where minors are tracked).
    pub aspect_switches: Option<i64>,
    /// Steps outside some joint limit.
    pub limit_violations: Option<i64>,
    /// Steps outside a position limit.
    pub position_limit_steps: Option<i64>,
    /// Steps above a velocity limit.
    pub velocity_limit_steps: Option<i64>,
    /// Steps above an effort limit.
    pub effort_limit_steps: Option<i64>,
    /// Steps simulated.
    pub steps: Option<i64>,
    /// What a torque-QP method's QPs did over the run (the run summary's `torque_qp`); `None`
    /// for the other methods and for runs not simulated.
    pub torque_qp: Option<QpSummary>,
    /// Wall-clock time of the run, s (the one value that differs between machines).
    pub wall_time: f64,
}

fn count(n: usize) -> Option<i64> {
    i64::try_from(n).ok()
}

impl Row {
    fn new(spec: &Spec, unit: &Unit, method: &str, status: &str, reason: Option<String>) -> Row {
        let grid = spec
            .grid_point(unit.grid_point)
            .into_iter()
            .map(|(_, v)| v)
            .collect();
        Row {
            run_id: spec.run_id(unit.sample, method, unit.grid_point),
            sample: unit.sample,
            grid_point: unit.grid_point,
            method: method.to_owned(),
            grid,
            q0: unit.q0.clone(),
            path_end: unit.path_end.clone(),
            path_length: unit.path_length,
            status: status.to_owned(),
            reason,
            stop_time: None,
            peak_torque: None,
            peak_torque_time: None,
            peak_torque_joint: None,
            rms_torque: None,
            max_position_error: None,
            max_orientation_error: None,
            branch_flips: None,
            aspect_switches: None,
            limit_violations: None,
            position_limit_steps: None,
            velocity_limit_steps: None,
            effort_limit_steps: None,
            steps: None,
            torque_qp: None,
            wall_time: 0.0,
        }
    }

    fn from_summary(spec: &Spec, unit: &Unit, s: &Summary, wall_time: f64) -> Row {
        let mut row = Row::new(
            spec,
            unit,
            &s.method,
            s.status.as_str(),
            s.stop_reason.clone(),
        );
        row.stop_time = Some(s.simulated_time);
        row.peak_torque = Some(s.peak_torque);
        row.peak_torque_time = Some(s.peak_torque_time);
        row.peak_torque_joint = Some(s.peak_torque_joint.clone());
        row.rms_torque = Some(s.rms_torque);
        row.max_position_error = s.max_position_error;
        row.max_orientation_error = s.max_orientation_error;
        row.branch_flips = s.branch_flips.and_then(count);
        row.aspect_switches = s.aspect_switches.as_ref().and_then(|a| count(a.len()));
        row.limit_violations = count(s.limit_violations);
        row.position_limit_steps = count(s.limit_violations_by_kind.position);
        row.velocity_limit_steps = count(s.limit_violations_by_kind.velocity);
        row.effort_limit_steps = count(s.limit_violations_by_kind.effort);
        row.steps = count(s.steps);
        row.torque_qp = s.torque_qp;
        row.wall_time = wall_time;
        row
    }
}

/// The rows of unit `u`, one per method, in the spec's method order.
pub fn run_unit(spec: &Spec, u: u64) -> Vec<Row> {
    let unit = spec.unit(u);
    let all = |status: &str, reason: &str| {
        spec.methods
            .iter()
            .map(|m| Row::new(spec, &unit, m, status, Some(reason.to_owned())))
            .collect()
    };
    let scenario = match &unit.scenario {
        Ok(s) => s.clone(),
        Err(e) => return all(FAILED, &e.to_string()),
    };
    let file = spec.scenario_file.display().to_string();
    let prepared = match Prepared::new(scenario, &file) {
        Ok(p) => p,
        Err(e) => return all(FAILED, &e.to_string()),
    };
    if let Err(why) = reach::check(&prepared) {
        return all(UNREACHABLE, &why.to_string());
    }
    prepared
        .scenario
        .methods
        .iter()
        .map(|&strategy| {
            let start = Instant::now();
            match run_summary(&prepared, strategy) {
                Ok(summary) => {
                    Row::from_summary(spec, &unit, &summary, start.elapsed().as_secs_f64())
                }
                Err(e) => Row::new(
                    spec,
                    &unit,
                    &strategy.to_string(),
                    FAILED,
                    Some(e.to_string()),
                ),
            }
        })
        .collect()
}

/// Rows as columns: `run_id, sample, grid_point, method, grid.<key>…, q0.<joint>…,
/// path_end.<row>…, path_length, status, reason, stop_time, peak_torque, peak_torque_time,
/// peak_torque_joint, rms_torque, max_position_error, max_orientation_error, branch_flips,
/// aspect_switches, limit_violations, position_limit_steps, velocity_limit_steps,
/// effort_limit_steps, steps, torque_qp.steps, torque_qp.task_relaxed,
/// torque_qp.limits_dropped, torque_qp.not_viable, torque_qp.unsolved,
/// torque_qp.max_task_residual, wall_time` (the `torque_qp.*` columns null but for a
/// torque-QP method's simulated runs). A grid key whose values are all numbers is a float
/// column, any other a string column (a JSON string's text, or the JSON of another value).
pub fn to_table(spec: &Spec, rows: &[Row]) -> Table {
    let mut t = Table::default();
    let f64s = |f: &dyn Fn(&Row) -> Option<f64>| Values::F64(rows.iter().map(f).collect());
    let i64s = |f: &dyn Fn(&Row) -> Option<i64>| Values::I64(rows.iter().map(f).collect());
    let strs = |f: &dyn Fn(&Row) -> Option<String>| Values::Str(rows.iter().map(f).collect());
    let mut push = |name: &str, v: Values| t.columns.push((name.to_owned(), v));
    push("run_id", strs(&|r| Some(r.run_id.clone())));
    push("sample", i64s(&|r| i64::try_from(r.sample).ok()));
    push("grid_point", i64s(&|r| i64::try_from(r.grid_point).ok()));
    push("method", strs(&|r| Some(r.method.clone())));
    for (k, key) in spec.grid_keys.iter().enumerate() {
        let name = format!("grid.{key}");
        if spec.grid_values[k].iter().all(Value::is_number) {
            push(&name, f64s(&|r| r.grid[k].as_f64()));
        } else {
            push(
                &name,
                strs(&|r| {
                    Some(match &r.grid[k] {
                        Value::String(s) => s.clone(),
                        other => other.to_string(),
                    })
                }),
            );
        }
    }
    for (j, joint) in spec.joint_names.iter().enumerate() {
        push(&format!("q0.{joint}"), f64s(&|r| r.q0.get(j).copied()));
    }
    for (k, row) in spec.path_rows.iter().enumerate() {
        push(
            &format!("path_end.{row}"),
            f64s(&|r| r.path_end.as_ref().map(|e| e[k])),
        );
    }
    push("path_length", f64s(&|r| r.path_length));
    push("status", strs(&|r| Some(r.status.clone())));
    push("reason", strs(&|r| r.reason.clone()));
    push("stop_time", f64s(&|r| r.stop_time));
    push("peak_torque", f64s(&|r| r.peak_torque));
    push("peak_torque_time", f64s(&|r| r.peak_torque_time));
    push("peak_torque_joint", strs(&|r| r.peak_torque_joint.clone()));
    push("rms_torque", f64s(&|r| r.rms_torque));
    push("max_position_error", f64s(&|r| r.max_position_error));
    push("max_orientation_error", f64s(&|r| r.max_orientation_error));
    push("branch_flips", i64s(&|r| r.branch_flips));
    push("aspect_switches", i64s(&|r| r.aspect_switches));
    push("limit_violations", i64s(&|r| r.limit_violations));
    push("position_limit_steps", i64s(&|r| r.position_limit_steps));
    push("velocity_limit_steps", i64s(&|r| r.velocity_limit_steps));
    push("effort_limit_steps", i64s(&|r| r.effort_limit_steps));
    push("steps", i64s(&|r| r.steps));
    // a torque-QP run's outcome counts (docs/sweeps.md): never left to the run summary alone
    let qp = |f: fn(&QpSummary) -> usize| i64s(&|r| r.torque_qp.as_ref().and_then(|q| count(f(q))));
    push("torque_qp.steps", qp(|q| q.steps));
    push("torque_qp.task_relaxed", qp(|q| q.task_relaxed));
    push("torque_qp.limits_dropped", qp(|q| q.limits_dropped));
    push("torque_qp.not_viable", qp(|q| q.not_viable));
    push("torque_qp.unsolved", qp(|q| q.unsolved));
    push(
        "torque_qp.max_task_residual",
        f64s(&|r| r.torque_qp.map(|q| q.max_task_residual)),
    );
    push("wall_time", f64s(&|r| Some(r.wall_time)));
    t
}

/// Runs chunk `k` and writes its rows atomically (a temporary file in the same folder, then a
/// rename). Returns the number of runs.
pub fn run_chunk(spec: &Spec, out: &Path, k: u64) -> Result<u64, SweepError> {
    run_chunk_with(spec, out, k, &|_| ())
}

fn run_chunk_with(
    spec: &Spec,
    out: &Path,
    k: u64,
    on_unit: &(dyn Fn(u64) + Sync),
) -> Result<u64, SweepError> {
    if k >= spec.chunks() {
        return Err(SweepError::Chunk {
            chunk: k,
            chunks: spec.chunks(),
        });
    }
    let mut rows = Vec::new();
    for u in spec.chunk_units(k) {
        rows.extend(run_unit(spec, u));
        on_unit(spec.method_count());
    }
    let path = chunk_path(out, k);
    let tmp = rows_folder(out).join(format!(".chunk-{k:06}.parquet.{}.tmp", std::process::id()));
    to_table(spec, &rows).write_parquet(&tmp)?;
    std::fs::rename(&tmp, &path).map_err(|source| SweepError::Rename { file: path, source })?;
    Ok(rows.len() as u64)
}

/// A part of the chunks: `index` of `count` (0 ≤ index < count); chunk k is in part k mod count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This part, from 0.
    pub index: u64,
    /// Number of parts.
    pub count: u64,
}

impl Shard {
    /// Every chunk.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether chunk `k` is in this part.
    pub fn holds(&self, k: u64) -> bool {
        k % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard {
            found: s.to_owned(),
        };
        let (i, k) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<u64>().map_err(|_| bad())?,
            k.trim().parse::<u64>().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What a call of [`sweep`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Chunks of this shard.
    pub chunks: u64,
    /// Chunks found finished and skipped.
    pub skipped: u64,
    /// Chunks run now.
    pub ran: u64,
    /// Runs done now.
    pub runs: u64,
}

/// The chunks of `shard` that have no file in `out` yet.
pub fn missing_chunks(spec: &Spec, out: &Path, shard: Shard) -> Vec<u64> {
    (0..spec.chunks())
        .filter(|&k| shard.holds(k) && !chunk_path(out, k).exists())
        .collect()
}

/// Runs the missing chunks of `shard` on `threads` threads (`None`: one per core), with a
/// progress bar on stderr when `progress` is set and stderr is a terminal.
pub fn sweep(
    spec: &Spec,
    out: &Path,
    shard: Shard,
    threads: Option<usize>,
    progress: bool,
) -> Result<Progress, SweepError> {
    crate::sweep::manifest::prepare(spec, out)?;
    let chunks = (0..spec.chunks()).filter(|&k| shard.holds(k)).count() as u64;
    let todo = missing_chunks(spec, out, shard);
    let skipped = chunks - todo.len() as u64;
    let total_runs: u64 = todo
        .iter()
        .map(|&k| spec.chunk_units(k).count() as u64 * spec.method_count())
        .sum();
    let bar = if progress {
        let bar = indicatif::ProgressBar::new(total_runs);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {per_sec}, ETA {eta}",
            )
            .expect("a valid template"),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let done = AtomicU64::new(0);
    let on_unit = |runs: u64| {
        done.fetch_add(runs, Ordering::Relaxed);
        bar.inc(runs);
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(SweepError::ThreadPool)?;
    let results: Vec<Result<u64, SweepError>> = pool.install(|| {
        todo.par_iter()
            .map(|&k| run_chunk_with(spec, out, k, &on_unit))
            .collect()
    });
    bar.finish_and_clear();
    let mut runs = 0;
    for r in results {
        runs += r?;
    }
    Ok(Progress {
        chunks,
        skipped,
        ran: todo.len() as u64,
        runs,
    })
}
