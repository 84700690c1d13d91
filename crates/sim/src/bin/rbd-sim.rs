//! `rbd-sim`: run the paper's comparison and other scenarios, evaluate dynamics, inspect URDFs.
//!
//! Errors are one line on stderr and a non-zero exit; nothing here panics on user input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use rbd_sim::alloc_count::{CountingAllocator, allocations};
use rbd_sim::cli;

/// Dynamics and redundancy resolution for robot arms.
///
/// With no subcommand, runs the paper's comparison (scenarios/paper.json: every method on the
/// three-rod planar arm) on the URDF given by --urdf, prints a table and writes CSV, JSON and
/// SVG files under --out.
#[derive(Parser, Debug)]
#[command(name = "rbd-sim", version, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    paper: PaperArgs,
}

#[derive(Args, Debug)]
struct PaperArgs {
    /// URDF of the arm to run the paper's scenario on.
    #[arg(long, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// Tip frame (URDF link) the task controls.
    #[arg(long, value_name = "NAME", default_value = "tip")]
    frame: String,
    /// Methods to compare, comma-separated (default: all eight).
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    methods: Vec<String>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one method of a scenario.
    Run {
        /// Scenario JSON file.
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// Method (default: the scenario's first); `name` or `name:key=value,...`.
        #[arg(long, value_name = "NAME")]
        method: Option<String>,
        #[command(flatten)]
        params: MethodParams,
        /// Output folder for the CSV, JSON and figures.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Print the summary as one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run several methods of a scenario and compare them.
    Compare {
        /// Scenario JSON file.
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// Methods, comma-separated (default: the scenario's list).
        #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
        methods: Vec<String>,
        /// Output folder.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Print the summaries as a JSON array on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Evaluate dynamics at one state (or a batch of states).
    Eval {
        /// URDF file.
        #[arg(long, value_name = "FILE")]
        urdf: PathBuf,
        /// Joint positions, comma-separated, rad or m, in joint order.
        #[arg(long, value_name = "Q", allow_hyphen_values = true)]
        q: Option<String>,
        /// Joint velocities (default zero).
        #[arg(long, value_name = "V", allow_hyphen_values = true)]
        v: Option<String>,
        /// Joint accelerations (default zero).
        #[arg(long, value_name = "A", allow_hyphen_values = true)]
        a: Option<String>,
        /// Joint torques: also report ABA forward dynamics.
        #[arg(long, value_name = "TAU", allow_hyphen_values = true)]
        tau: Option<String>,
        /// Frame for placement, Jacobian and J̇q̇ (default: the last link of the file's tree walk).
        #[arg(long, value_name = "NAME")]
        frame: Option<String>,
        /// Gravity gx,gy,gz in m/s² (default 0,0,-9.81).
        #[arg(long, value_name = "G", allow_hyphen_values = true)]
        gravity: Option<String>,
        /// A JSON array of {"q", "v", "a", "tau"} objects to evaluate in a batch.
        #[arg(long, value_name = "FILE", conflicts_with = "q")]
        states: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Time every hot path (FK, RNEA, CRBA, ABA, N, Jacobian, J̇q̇, pseudoinverse, a full
    /// resolution step) and count heap allocations inside the timed loops.
    Bench {
        /// URDF file.
        #[arg(long, value_name = "FILE")]
        urdf: PathBuf,
        /// Frame for the Jacobian, J̇q̇ and the task (default: the last link of the tree walk).
        #[arg(long, value_name = "NAME")]
        frame: Option<String>,
        /// Print JSON: {"robot", "dof", "results": {key: ns}, "allocations": {key: count}}.
        #[arg(long)]
        json: bool,
    },
    /// Describe a URDF: joints, limits, frames, mass.
    Info {
        /// URDF file.
        #[arg(long, value_name = "FILE")]
        urdf: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Strategy parameters that override the method's defaults.
#[derive(Args, Debug)]
struct MethodParams {
    /// α of norm-switching, rad/s².
    #[arg(long)]
    alpha: Option<f64>,
    /// β of damped-torque, in [0, 1].
    #[arg(long)]
    beta: Option<f64>,
    /// γ of damped-null-space, in [0, 1].
    #[arg(long)]
    gamma: Option<f64>,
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
                print!("{e}");
                return ExitCode::SUCCESS;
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
    let result = match cli.command {
        None => match cli.paper.urdf {
            None => Err(
                "no --urdf given: try `rbd-sim --urdf robots/planar3.urdf`, or `rbd-sim --help`"
                    .into(),
            ),
            Some(urdf) => cli::paper(&urdf, &cli.paper.frame, &cli.paper.methods, &cli.paper.out),
        },
        Some(Command::Run {
            scenario,
            method,
            params,
            out,
            json,
        }) => cli::run(
            &scenario,
            method.as_deref(),
            cli::Overrides {
                alpha: params.alpha,
                beta: params.beta,
                gamma: params.gamma,
            },
            &out,
            json,
        ),
        Some(Command::Compare {
            scenario,
            methods,
            out,
            json,
        }) => cli::compare(&scenario, &methods, &out, json),
        Some(Command::Eval {
            urdf,
            q,
            v,
            a,
            tau,
            frame,
            gravity,
            states,
            json,
        }) => cli::eval(&cli::EvalArgs {
            urdf: &urdf,
            q: q.as_deref(),
            v: v.as_deref(),
            a: a.as_deref(),
            tau: tau.as_deref(),
            frame: frame.as_deref(),
            gravity: gravity.as_deref(),
            states: states.as_deref(),
            json,
        }),
        Some(Command::Info { urdf, json }) => cli::info(&urdf, json),
        Some(Command::Bench { urdf, frame, json }) => {
            cli::bench(&urdf, frame.as_deref(), json, &allocations)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {}", one_line(&message));
            ExitCode::FAILURE
        }
    }
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}
