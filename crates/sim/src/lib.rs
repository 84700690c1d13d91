//! # rbd-sim
//!
//! What a user runs: desired task-space trajectories, the resolved-acceleration controller of
//! the paper on any URDF arm, an RK4 plant integrating ABA forward dynamics, a recorder and
//! scenario files, and the `rbd-sim` command line.
//!
//! Data flows `Scenario → Prepared → run() → RunResult { Summary, Record }`: the summary is
//! folded from every step as the run goes, the CSV is streamed (every `record_every`-th step),
//! and the record kept in memory for the figures is decimated on long runs, so memory does not
//! grow with the run. [`cli`] holds the work and the argument structs of every subcommand.

#![warn(missing_docs)]

pub mod alloc_count;
pub mod articulated_inertia;
pub mod bench;
pub mod cli;
pub mod controller;
pub mod joint_control;
pub mod noise;
pub mod plant;
pub mod plot;
pub mod recorder;
pub mod rk4;
pub mod scaling;
pub mod scenario;
pub mod secondary;
pub mod simulate;
pub mod sweep;
pub mod trajectory;

pub use articulated_inertia::ArticulatedInertia;
pub use controller::{
    ControlError, DAMPED_TORQUE_CROSSOVER, RECURSIVE_CROSSOVER, ResolvePath, ResolvedAcceleration,
};
pub use joint_control::{JointComputedTorque, JointGoalError, joint_path};
pub use plant::{Friction, Plant};
pub use recorder::{CsvSink, LimitCounts, Record, Status, Stop, Summary};
pub use rk4::Rk4;
pub use scenario::{JointLimitPolicy, Scenario, ScenarioError};
pub use secondary::{SecondaryObjectives, SecondarySpec};
pub use simulate::{Prepared, RunResult, SimError, run, run_joint_space};
pub use trajectory::{Arc, BangBangLine, QuinticLine, Sampled, Trajectory, Waypoints};
