//! `summary.json`, built from whatever chunk files the folder holds (one shard's, all of them,
//! or the union copied together from a cluster): run counts by status per method and the
//! median and 95th percentile of the peak torque, and for a torque-QP method the totals of its
//! runs' QP outcome counts.
//!
//! Peak-torque statistics are over the runs that were simulated (`completed`, `diverged`,
//! `limit-reached`): an unreachable path is not a method's result, and a diverged run's peak is
//! part of what the method did.

use std::path::Path;

use serde::Serialize;

use crate::sweep::error::SweepError;

use crate::sweep::run::UNREACHABLE;
use crate::sweep::spec::Spec;
use crate::sweep::table::Table;
pub use crate::sweep::table::{floats, strings};

/// Counts and peak-torque statistics of one method.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MethodSummary {
    /// Rows of this method.
    pub runs: u64,
    /// Ran their full duration.
    pub completed: u64,
    /// Stopped as diverged.
    pub diverged: u64,
    /// Stopped at a joint limit.
    pub limit_reached: u64,
    /// Path beyond reach: not run.
    pub unreachable: u64,
    /// Could not be set up.
    pub failed: u64,
    /// Median peak |τ| over the simulated runs, N·m; `null` without any.
    pub peak_torque_median: Option<f64>,
    /// 95th percentile of the peak |τ| over the simulated runs, N·m.
    pub peak_torque_p95: Option<f64>,
    /// A torque-QP method's QP outcomes totalled over its runs (absent from `summary.json`
    /// for the other methods, whose summaries are unchanged by it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_qp: Option<QpTotals>,
}

/// The `torque_qp.*` columns of one torque-QP method, totalled over its rows that have them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct QpTotals {
    /// Runs with QP counts (the method's simulated runs).
    pub runs: u64,
    /// Control steps solved by a QP.
    pub steps: u64,
    /// Steps whose task could not be met within the limits (relaxed to a least-squares term).
    pub task_relaxed: u64,
    /// Steps whose limits could not hold even without the task (solved without them).
    pub limits_dropped: u64,
    /// Steps that started outside some joint's viable set.
    pub not_viable: u64,
    /// Steps whose QP ended otherwise than solved (iteration limit, dependent task rows).
    pub unsolved: u64,
    /// Runs with at least one step relaxed, dropped, not viable or unsolved.
    pub runs_with_outcomes: u64,
    /// Largest task residual ‖Jθ̈ − r‖ of any run, m/s² or rad/s².
    pub max_task_residual: f64,
}

/// The QP totals over rows `rows` of `table` (`None` when none has a `torque_qp.steps`).
fn qp_totals(table: &Table, rows: &[usize]) -> Option<QpTotals> {
    let column = |name: &str| floats(table, &format!("torque_qp.{name}"));
    let steps = column("steps");
    let counts = ["task_relaxed", "limits_dropped", "not_viable", "unsolved"].map(column);
    let residual = column("max_task_residual");
    let mut totals: Option<QpTotals> = None;
    for &i in rows {
        let Some(run_steps) = steps[i] else { continue };
        let t = totals.get_or_insert_with(QpTotals::default);
        // the columns hold counts of steps, written from usize: exact in f64 below 2^53
        let [relaxed, dropped, not_viable, unsolved] =
            counts.each_ref().map(|c| c[i].unwrap_or(0.0) as u64);
        t.runs += 1;
        t.steps += run_steps as u64;
        t.task_relaxed += relaxed;
        t.limits_dropped += dropped;
        t.not_viable += not_viable;
        t.unsolved += unsolved;
        t.runs_with_outcomes += u64::from(relaxed + dropped + not_viable + unsolved > 0);
        t.max_task_residual = t.max_task_residual.max(residual[i].unwrap_or(0.0));
    }
    totals
}

/// The whole summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepSummary {
    /// The spec's name.
    pub name: String,
    /// Rows found.
    pub runs: u64,
    /// Rows the whole spec has.
    pub expected_runs: u64,
    /// Chunk files found.
    pub chunks_found: u64,
    /// Chunks of the whole spec.
    pub chunks: u64,
    /// Samples (units) whose path is beyond reach, counted once for all methods.
    pub unreachable_samples: u64,
    /// Per method label, in the spec's order.
    #[serde(serialize_with = "ordered")]
    pub by_method: Vec<(String, MethodSummary)>,
}

fn ordered<S: serde::Serializer>(v: &[(String, MethodSummary)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(v.iter().map(|(k, m)| (k, m)))
}

/// The `q`-quantile of sorted values, linear between order statistics (NumPy's default).
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64))
}

/// The rows of every chunk file in `out` that belongs to `spec` (chunk index below its count),
/// in chunk order, and the number of files.
pub fn read_rows(spec: &Spec, out: &Path) -> Result<(Table, u64), SweepError> {
    let mut table = Table::default();
    let mut files = 0;
    for k in 0..spec.chunks() {
        let path = crate::sweep::folder::chunk_path(out, k);
        if path.exists() {
            table
                .append(Table::read_parquet(&path)?)
                .map_err(|e| SweepError::InFile {
                    file: path.clone(),
                    source: Box::new(e),
                })?;
            files += 1;
        }
    }
    Ok((table, files))
}

/// Whether a run with this status was simulated.
pub fn simulated(status: &str) -> bool {
    matches!(status, "completed" | "diverged" | "limit-reached")
}

/// The summary of the rows in `table`.
pub fn summarise(spec: &Spec, table: &Table, chunks_found: u64) -> SweepSummary {
    let methods = strings(table, "method");
    let status = strings(table, "status");
    let peak = floats(table, "peak_torque");
    let units = floats(table, "sample")
        .into_iter()
        .zip(floats(table, "grid_point"))
        .zip(&status)
        .filter(|(_, s)| **s == UNREACHABLE)
        .map(|((s, g), _)| (s.map(|x| x as u64), g.map(|x| x as u64)))
        .collect::<std::collections::BTreeSet<_>>();
    let mut by_method = Vec::new();
    for label in &spec.methods {
        let mut m = MethodSummary::default();
        let mut peaks = Vec::new();
        let rows: Vec<usize> = (0..table.rows()).filter(|&i| methods[i] == label).collect();
        for &i in &rows {
            m.runs += 1;
            match status[i] {
                "completed" => m.completed += 1,
                "diverged" => m.diverged += 1,
                "limit-reached" => m.limit_reached += 1,
                UNREACHABLE => m.unreachable += 1,
                _ => m.failed += 1,
            }
            if simulated(status[i])
                && let Some(p) = peak[i]
            {
                peaks.push(p);
            }
        }
        peaks.sort_by(f64::total_cmp);
        m.peak_torque_median = quantile(&peaks, 0.5);
        m.peak_torque_p95 = quantile(&peaks, 0.95);
        m.torque_qp = qp_totals(table, &rows);
        by_method.push((label.clone(), m));
    }
    SweepSummary {
        name: spec.name.clone(),
        runs: table.rows() as u64,
        expected_runs: spec.runs(),
        chunks_found,
        chunks: spec.chunks(),
        unreachable_samples: units.len() as u64,
        by_method,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        // numpy.percentile([1, 2, 3, 4], 95) = 3.85
        assert!((quantile(&v, 0.95).unwrap() - 3.85).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.95), Some(7.0));
        assert_eq!(quantile(&[], 0.5), None);
    }
}
