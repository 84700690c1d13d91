//! # rbd-core
//!
//! Rigid-body dynamics of robot arms, trees and floating-base robots (legged, humanoid) loaded
//! from URDF: forward kinematics,
//! inverse dynamics (RNEA, with or without external forces), the joint-space inertia matrix (CRBA), forward dynamics (ABA, and
//! CRBA + Cholesky as a cross-check), nonlinear effects, gravity torques, energies and the
//! Coriolis matrix, the centre of mass and its Jacobian, centroidal momentum (A_g, Ȧ_g) and
//! the joint-torque regressor, and the analytical derivatives of RNEA and ABA.
//!
//! A [`Model`] is immutable after loading; a [`Data`] holds every buffer the algorithms write.
//! Algorithms are free functions `f(&model, &mut data, q, v, …)` that allocate nothing.
//!
//! Units are SI; joint-space vectors are in [`Model::joint_names`] order (depth-first over the
//! URDF tree, children in file order, or in Pinocchio's order with [`urdf::LoadOptions`]).
//! Spatial vectors are `[linear; angular]`.
//! Internally the names follow Featherstone's RBDA: `S` motion subspace, `ⁱX_λ` the transform
//! from parent λ to body i (here [`Pose::inv_act_motion`] of `data.joint_poses[i]`).
//!
//! ```
//! let model = rbd_core::Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
//! let mut data = rbd_core::Data::new(&model);
//! let m = rbd_core::crba(&model, &mut data, &[std::f64::consts::PI, -std::f64::consts::FRAC_PI_2, 0.0]);
//! assert!((m[(2, 2)] - 10.0 / 3.0).abs() < 1e-12); // a 10 kg, 1 m rod about its end
//! ```

#![warn(missing_docs)]

#[macro_use]
pub mod instruction_set;
pub mod aba;
pub mod aba_derivatives;
pub mod articulated_solve;
pub mod center_of_mass;
pub mod centroidal;
pub mod configuration;
pub mod configuration_derivatives;
pub mod coriolis;
pub mod crba;
pub mod data;
pub mod energy;
pub mod error;
pub mod external_force;
pub mod forward_dynamics;
pub mod joint;
pub mod joint_block;
mod joint_poses;
pub mod kinematics;
pub mod mimic;
pub mod mimic_derivatives;
pub mod minverse;
pub mod model;
pub mod regressor;
pub mod rnea;
pub mod rnea_derivatives;
mod se3;
pub mod shifted_solve;
mod sincos;
pub mod spatial;
pub mod state_kinematics;
pub mod step_derivatives;
pub mod urdf;

pub use aba::{aba, aba_with_forces};
pub use aba_derivatives::{aba_derivatives, aba_derivatives_with_forces};
pub use articulated_solve::ArticulatedSolver;
pub use center_of_mass::{
    center_of_mass, center_of_mass_jacobian, center_of_mass_motion, center_of_mass_velocity,
};
pub use centroidal::{
    centroidal_momentum, centroidal_momentum_matrix, centroidal_momentum_matrix_dot,
};
pub use configuration::{difference, integrate, local_rate};
pub use configuration_derivatives::{difference_jacobians, integrate_jacobians};
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use data::Data;
pub use energy::{kinetic_energy, potential_energy};
pub use error::{DynamicsError, StateError, UrdfError, UrdfErrorKind, Warning};
pub use external_force::{ApplicationPoint, add_world_wrench, world_wrench_on_joint};
pub use forward_dynamics::forward_dynamics_cholesky;
pub use instruction_set::{InstructionSet, instruction_set, set_instruction_set};
pub use joint::JointKind;
pub use kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
    frame_placement, world_motion_subspace,
};
pub use mimic::{MimicError, MimicReduction};
pub use mimic_derivatives::MimicDerivatives;
pub use minverse::minverse;
pub use model::{DEFAULT_GRAVITY, Frame, Joint, JointLimits, Mimic, Model};
pub use regressor::{dynamic_parameters, joint_torque_regressor};
pub use rnea::{
    gravity_torque, nonlinear_effects, nonlinear_effects_with_forces, rnea, rnea_with_forces,
};
pub use rnea_derivatives::{
    gravity_derivatives, rnea_derivatives, rnea_derivatives_with_forces, static_torque_derivatives,
};
pub use shifted_solve::ShiftedSolver;
pub use spatial::{Force, Inertia, Motion, Pose};
pub use state_kinematics::StateKinematics;
pub use step_derivatives::EulerStep;
pub use urdf::{JointOrder, LoadOptions, Visual, VisualGeometry};

pub use faer;
pub use nalgebra;
pub use rbd_dense::cholesky;
pub use urdf_rs;

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctest;
