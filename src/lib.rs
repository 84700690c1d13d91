//! # rbd
//!
//! Rigid-body dynamics for robot arms loaded from URDF, and acceleration-level redundancy
//! resolution. This facade re-exports the workspace crates:
//!
//! - [`core`] (`rbd-core`): model from URDF, spatial algebra, FK, RNEA, CRBA, ABA, energies.
//! - [`jacobian`] (`rbd-jacobian`): frame Jacobians, J̇q̇, tasks, full-row-rank minors, aspects.
//! - [`batch`] (`rbd-batch`): the dynamics and frame kinematics above on (B, n) batches of
//!   states, bit-identical to the one-state calls, on rayon with the `parallel` feature.
//! - [`resolve`] (`rbd-resolve`): SVD pseudoinverses and the redundancy-resolution strategies.
//! - [`control`] (`rbd-control`): trajectories, the resolved-acceleration controller, null-space
//!   objectives, joint computed torque, the `Controller` trait.

#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub use rbd_batch as batch;
pub use rbd_control as control;
pub use rbd_core as core;
pub use rbd_jacobian as jacobian;
pub use rbd_resolve as resolve;
