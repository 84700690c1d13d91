//! `rbd-sim sweep`: a sweep spec run (or resumed) into Parquet rows, then summarised.

use std::path::PathBuf;

use clap::Args;
use rbd_resolve::Strategy;

use super::output::OutputArgs;
use super::report::{ReportArgs, write_report};
use super::run::compare_scenario;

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
    #[command(flatten)]
    #[allow(missing_docs)]
    pub report: ReportArgs,
    /// Rows of each method in the report's table of worst runs.
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub worst: usize,
    /// Rerun the one run whose `run_id` (a row's) is RUN_ID alone, as `rbd-sim compare` runs
    /// a scenario: its CSV, figure and summary under `--out`, and with `--report` its page
    /// with the 3-D replay. Nothing else of the sweep is run.
    #[arg(long, value_name = "RUN_ID")]
    pub rerun: Option<String>,
}

/// `rbd-sim sweep --spec FILE --out DIR`.
pub fn sweep(args: &SweepArgs) -> Result<(), String> {
    let spec = rbd_sim::sweep::Spec::from_file(&args.spec).map_err(|e| e.to_string())?;
    if let Some(run_id) = &args.rerun {
        return rerun(&spec, args, run_id);
    }
    let shard = args.shard.unwrap_or(rbd_sim::sweep::Shard::ALL);
    let threads = args
        .threads
        .map(|n| usize::try_from(n).unwrap_or(usize::MAX));
    let progress =
        rbd_sim::sweep::sweep(&spec, &args.out, shard, threads, true).map_err(|e| e.to_string())?;
    if progress.skipped > 0 {
        eprintln!(
            "skipped {} of {} chunks already written",
            progress.skipped, progress.chunks
        );
    }
    let summary = rbd_sim::sweep::finish(&spec, &args.out).map_err(|e| e.to_string())?;
    // a torque-QP method's relaxed, dropped, non-viable and unsolved steps are told, not
    // only written into the rows and summary.json
    for (method, m) in &summary.by_method {
        if let Some(qp) = &m.torque_qp {
            eprintln!(
                "{method}: of {} QP steps in {} runs, {} relaxed the task, {} dropped the limits, \
                 {} started outside the viable set, {} unsolved ({} runs with any); largest task \
                 residual {:.3e}",
                qp.steps,
                qp.runs,
                qp.task_relaxed,
                qp.limits_dropped,
                qp.not_viable,
                qp.unsolved,
                qp.runs_with_outcomes,
                qp.max_task_residual
            );
        }
    }
    if let Some(path) = &args.report.report {
        let spec_file = args.spec.display().to_string();
        let page = rbd_sim::report::sweep_report(&spec, &spec_file, &args.out, args.worst);
        write_report(page, path)?;
    }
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

/// `rbd-sim sweep --spec FILE --rerun RUN_ID --out DIR`: the one run of the sweep, alone.
fn rerun(spec: &rbd_sim::sweep::Spec, args: &SweepArgs, run_id: &str) -> Result<(), String> {
    let (unit, method) = spec.find_run(run_id).ok_or_else(|| {
        format!(
            "--rerun {run_id}: no run of {} has that id (ids are the rows' run_id column)",
            args.spec.display()
        )
    })?;
    let mut scenario = spec
        .unit(unit)
        .scenario
        .map_err(|e| format!("--rerun {run_id}: {e}"))?;
    let strategy: Strategy = method
        .parse()
        .map_err(|e| format!("--rerun {run_id}: method {method}: {e}"))?;
    scenario.methods = vec![strategy];
    let output = OutputArgs {
        out: args.out.clone(),
        record_every: None,
        no_csv: false,
        max_steps: None,
    };
    let file = spec.scenario_file.display().to_string();
    compare_scenario(scenario, &file, &output, args.json, &args.report)
}
