//! `rbd-sim`: run the paper's comparison and other scenarios, evaluate dynamics, inspect URDFs.
//!
//! Errors are one line on stderr and a non-zero exit; nothing here panics on user input. The
//! argument structs live in `commands`, next to the code that uses them.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use rbd_cli::commands::{self as cli, TABLE_LEGEND};
use rbd_sim::alloc_count::{CountingAllocator, allocations};

/// Dynamics and redundancy resolution for robot arms.
///
/// With no subcommand, runs the paper's comparison (scenarios/paper.json: every method on the
/// three-rod planar arm) on the URDF given by --urdf, which must be a planar arm with three
/// joints about parallel z axes (for any other arm, write a scenario: docs/scenarios.md);
/// prints a table and writes CSV, JSON and SVG files under --out.
#[derive(Parser, Debug)]
#[command(
    name = "rbd-sim",
    version,
    args_conflicts_with_subcommands = true,
    after_help = TABLE_LEGEND
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    paper: cli::PaperArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one method of a scenario.
    #[command(after_help = TABLE_LEGEND)]
    Run(cli::RunArgs),
    /// Run several methods of a scenario and compare them.
    #[command(after_help = TABLE_LEGEND)]
    Compare(cli::CompareArgs),
    /// Evaluate dynamics at one state (or a batch of states).
    Eval(cli::EvalArgs),
    /// Time every hot path (FK, RNEA, CRBA, ABA, N, Jacobian, J̇q̇, pseudoinverse, a full
    /// resolution step) and count heap allocations inside the timed loops.
    Bench(cli::BenchArgs),
    /// Describe a URDF: joints, limits, frames, mass.
    Info(cli::InfoArgs),
    /// Run every method of a scenario over random start postures, paths and a grid of keys;
    /// write Parquet rows, summary.json and figures.
    Sweep(cli::SweepArgs),
}

/// Counts heap allocations so that `rbd-sim bench` can report them (one thread-local add per
/// allocation; nothing else changes).
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                // through write_stdout: `rbd-sim --help | head` must not panic
                let text = e.to_string();
                return match cli::write_stdout(format_args!("{}", text.trim_end())) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(message) => {
                        eprintln!("error: {message}");
                        ExitCode::FAILURE
                    }
                };
            }
            // clap's message without its usage block, on one line
            let text = e.to_string();
            let message: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{} (see rbd-sim --help)", message.join(" "));
            return ExitCode::from(2);
        }
    };
    let result = match &cli.command {
        None => cli::paper(&cli.paper),
        Some(Command::Run(args)) => cli::run(args),
        Some(Command::Compare(args)) => cli::compare(args),
        Some(Command::Eval(args)) => cli::eval(args),
        Some(Command::Info(args)) => cli::info(args),
        Some(Command::Bench(args)) => cli::bench(args, &allocations),
        Some(Command::Sweep(args)) => cli::sweep(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            // one line per error (a URDF with several faults reports each), white space folded
            for line in message.lines().filter(|l| !l.trim().is_empty()) {
                eprintln!("error: {}", one_line(line));
            }
            ExitCode::FAILURE
        }
    }
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}
