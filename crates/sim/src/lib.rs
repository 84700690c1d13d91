//! # rbd-sim
//!
//! What a user runs: desired task-space trajectories, the resolved-acceleration controller of
//! the paper on any URDF arm, an RK4 plant integrating ABA forward dynamics, a recorder and
//! scenario files, and the `rbd-sim` command line.
//!
//! Data flows `Scenario → Prepared → run() → RunResult { Summary, Record }`; the recorder can
//! stream CSV as the run goes.

#![warn(missing_docs)]

pub mod alloc_count;
pub mod bench;
pub mod cli;
pub mod controller;
pub mod plot;
pub mod recorder;
pub mod rk4;
pub mod scenario;
pub mod simulate;
pub mod trajectory;

pub use controller::{ControlError, ResolvedAcceleration};
pub use recorder::{CsvSink, Record, Status, Summary};
pub use rk4::Rk4;
pub use scenario::{JointLimitPolicy, Scenario, ScenarioError};
pub use simulate::{Prepared, RunResult, SimError, run};
pub use trajectory::{BangBangLine, QuinticLine, Trajectory};
