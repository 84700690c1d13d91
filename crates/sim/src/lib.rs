//! # rbd-sim
//!
//! Closed-loop simulation of the controllers of `rbd-control` on any URDF arm: an RK4 plant
//! integrating ABA forward dynamics (friction, armature, a plant model of its own, sensor
//! noise), joint limits, a recorder and scenario files.
//!
//! Data flows `Scenario → Prepared → run() → RunResult { Summary, Record }`: the summary is
//! folded from every step as the run goes, the CSV is streamed (every `record_every`-th step),
//! and the record kept in memory for the figures is decimated on long runs, so memory does not
//! grow with the run. SVG figures ([`plot`]) and parameter sweeps ([`sweep`]) are behind the
//! features `figures` and `sweep`; the `rbd-sim` command line is the package `rbd-cli`.

#![warn(missing_docs)]

pub mod alloc_count;
pub mod coordinates;
pub mod error;
pub mod limits;
pub mod noise;
pub mod plant;
#[cfg(feature = "figures")]
pub mod plot;
pub mod prepared;
pub mod qp_limits;
pub mod qp_stats;
pub mod recorder;
#[cfg(feature = "report")]
pub mod report;
pub mod rk4;
pub mod scenario;
pub mod simulate;
pub mod simulation;
#[cfg(feature = "sweep")]
pub mod sweep;
pub mod time;
pub mod workload;

pub use coordinates::Coordinates;
pub use error::{SetupError, SimError};
pub use limits::JointLimitPolicy;
pub use plant::{ExternalWrench, Friction, Plant, external_forces_at};
pub use prepared::Prepared;
pub use recorder::{
    Columns, CsvSink, Layout, LimitCounts, Record, Sink, Status, StepValues, Stop, Summary,
    file_stem,
};
pub use rk4::Rk4;
pub use scenario::{Scenario, ScenarioError};
pub use simulate::{run, run_joint_space, run_summary};
pub use simulation::{RunResult, Simulation};

// The controllers moved to rbd-control; re-exported here for one release.
pub use rbd_control::{
    self as control, ArticulatedInertia, ControlError, DAMPED_TORQUE_CROSSOVER,
    JointComputedTorque, JointGoalError, RECURSIVE_CROSSOVER, ResolvePath, ResolvedAcceleration,
    SecondaryObjectives, SecondarySpec, joint_path,
};
pub use rbd_control::{
    Arc, BangBangLine, QuinticLine, Sampled, Trajectory, Waypoints, secondary, trajectory,
};
