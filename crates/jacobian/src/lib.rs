//! # rbd-jacobian
//!
//! Frame Jacobians and what a task-space controller builds from them, on top of `rbd-core`:
//!
//! - [`frame_jacobian`]: the 6×n Jacobian of any named frame (URDF link, including links
//!   merged through fixed joints) in [`ReferenceFrame::World`],
//!   [`ReferenceFrame::LocalWorldAligned`] or [`ReferenceFrame::Local`];
//! - [`frame_jacobian_time_derivative`]: its time derivative J̇ in the same frames;
//! - [`frame_bias_acceleration`]: J̇q̇, the frame origin's classical acceleration at q̈ = 0
//!   (world axes) that `ẍ = J q̈ + J̇ q̇` (paper Eq. 1) needs, without forming J̇;
//! - [`Task`]: a chosen subset of the six local-world-aligned rows (planar x-y, 3D position,
//!   full pose, …) with its m×n Jacobian, J̇q̇, velocity, position and pose error, optionally
//!   with the two rows of a [`Pointing`] objective (a tool axis along a world direction);
//! - [`FullRowRankMinors`], [`manipulability`], [`determinant()`]: the minors δᵢ and
//!   `w = √det(JJᵀ) = (Σ δᵢ²)^½` of paper Eq. 22, with a documented sign convention
//!   (lexicographic, or the paper's cyclic `δ₃ = det[J³ J¹]`);
//! - [`ManipulabilityGradient`]: `∇w(q)`, each ∂J/∂qᵢ being J̇ along the unit velocity eᵢ
//!   (written out from one kinematics pass), for gradient ascent in the null space of a task;
//! - [`AspectTracker`]: sign changes of the minors along a motion (aspect switches).
//!
//! Conventions: 6D vectors and Jacobian rows are `[linear; angular]`, SI units, joint order
//! of `rbd_core::Model::joint_names`. Jacobians are faer matrices in caller-owned storage
//! (`MatMut<f64>`, 6 × nv); small 3D/6D quantities are nalgebra / `rbd_core::Motion`. Every
//! function reads the placements (and, for J̇ and J̇q̇, the body velocities) that the last
//! `rbd_core::forward_kinematics*` call wrote into `Data`, runs in O(depth of the frame) and
//! allocates nothing. Errors are [`JacobianError`]s naming what does not fit.
//!
//! ```
//! use rbd_core::{Data, Model, forward_kinematics};
//! use rbd_jacobian::{FullRowRankMinors, Task};
//! use std::f64::consts::{FRAC_PI_2, PI};
//!
//! let model = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
//! let mut data = Data::new(&model);
//! let mut task = Task::planar_position(&model, "tip").unwrap();
//! forward_kinematics(&model, &mut data, &[PI, -FRAC_PI_2, 0.0]);
//! let j = task.jacobian(&model, &data).unwrap();
//! // the paper's minors δ₁ = det[J¹ J²], δ₂ = det[J² J³], δ₃ = det[J³ J¹] at θ₀ (Eqs. 24–26)
//! let mut minors = FullRowRankMinors::cyclic(2, 3).unwrap();
//! let d = minors.compute(j).unwrap();
//! assert!((d[0] + 2.0).abs() < 1e-12 && d[1].abs() < 1e-12 && (d[2] - 1.0).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

pub mod aspect;
pub mod bias_acceleration;
pub mod determinant;
pub mod error;
pub mod frame_derivatives;
pub mod jacobian;
pub mod jacobian_derivative;
pub mod manipulability_gradient;
pub mod minors;
pub mod pointing;
pub mod task;
pub mod task_row;

pub use aspect::{AspectSwitch, AspectTracker, Sign};
pub use bias_acceleration::frame_bias_acceleration;
pub use determinant::{MAX_MINOR_SIZE, determinant};
pub use error::JacobianError;
pub use frame_derivatives::FrameDerivatives;
pub use jacobian::{ReferenceFrame, frame_id, frame_jacobian};
pub use jacobian_derivative::frame_jacobian_time_derivative;
pub use manipulability_gradient::ManipulabilityGradient;
pub use minors::{
    FullRowRankMinors, MAX_MINOR_COUNT, MinorOrdering, binomial, manipulability,
    planar3_paper_minors,
};
pub use pointing::Pointing;
pub use task::{Task, orientation_error};
pub use task_row::TaskRow;
