//! # rbd-control
//!
//! The controllers of rbd, for embedding in any simulator or a robot's control loop: desired
//! task-space motions ([`trajectory`]), the paper's resolved-acceleration controller with
//! every redundancy-resolution strategy of `rbd-resolve` ([`ResolvedAcceleration`]),
//! secondary objectives in the null space ([`secondary`]), joint computed torque along a joint
//! path ([`JointComputedTorque`]), and the [`Controller`] trait both implement.
//!
//! This crate owns no time: it knows nothing of time stepping, files or output formats (those
//! are `rbd-sim`'s). Its dependencies are the engine crates, nalgebra, faer and thiserror;
//! `serde` (feature `serde`) derives `Serialize` for the objectives' costs. Every controller
//! sizes its buffers when built; an evaluation allocates nothing.
//!
//! ```
//! use rbd_control::{Controller, QuinticLine, ResolvedAcceleration};
//! use rbd_core::{Data, Model, forward_kinematics, frame_placement};
//! use rbd_jacobian::Task;
//! use rbd_resolve::Strategy;
//!
//! let model = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf"))?;
//! let task = Task::planar_position(&model, "tip")?;
//! let q = [3.0, -1.5, 0.2];
//! let mut data = Data::new(&model);
//! forward_kinematics(&model, &mut data, &q);
//! let start = frame_placement(&model, &data, task.frame());
//! let path = QuinticLine::new(
//!     vec![start.translation.x, start.translation.y],
//!     vec![start.translation.x + 0.1, start.translation.y],
//!     1.0,
//! );
//! let mut controller = ResolvedAcceleration::new(
//!     &model, task, Strategy::StabilitySwitching, vec![256.0; 2], vec![32.0; 2], start,
//! );
//! let tau = Controller::torque(&mut controller, &model, &mut data, &path, 0.0, &q, &[0.0; 3])?;
//! assert_eq!(tau.len(), 3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod articulated_inertia;
pub mod controller;
pub mod joint_control;
pub mod resolved_acceleration;
pub mod secondary;
pub mod torque_qp;
pub mod trajectory;
pub mod viability;

pub use articulated_inertia::ArticulatedInertia;
pub use controller::Controller;
pub use joint_control::{JointComputedTorque, JointGoalError, joint_path};
pub use resolved_acceleration::{
    ControlError, DAMPED_TORQUE_CROSSOVER, RECURSIVE_CROSSOVER, ResolvePath, ResolvedAcceleration,
};
pub use secondary::{SecondaryCosts, SecondaryError, SecondaryObjectives, SecondarySpec};
pub use trajectory::{
    Arc, BangBangLine, OrientationPath, OrientationSample, Oriented, QuinticLine, Sampled,
    SampledError, SharedTrajectory, Trajectory, Waypoints,
};
