//! # rbd-batch
//!
//! Batch evaluation of `rbd-core`'s dynamics and `rbd-jacobian`'s frame kinematics: the same
//! function on B states at once, each state a row of a row-major (B, n) slice, results written
//! row-major into a caller's (B, …) slice. The layout is numpy's C order, so a (B, 7) float64
//! array maps onto a slice without a copy.
//!
//! | function | inputs per state | output per state |
//! |---|---|---|
//! | [`rnea`] | q (nq), v, a (nv) | τ (nv), N·m or N |
//! | [`nonlinear_effects`] | q, v | N = C v + g (nv) |
//! | [`gravity_torque`] | q | g (nv) |
//! | [`crba`] | q | M (nv × nv, row-major, full) |
//! | [`aba`] | q, v, τ | q̈ (nv) |
//! | [`minverse`] | q | M⁻¹ (nv × nv, row-major, full) |
//! | [`rnea_with_forces`], [`nonlinear_effects_with_forces`], [`aba_with_forces`] | as without, and fext (nj × 6, one `[f; n]` per joint in its joint frame) | τ, N − Σ Jᵀ f, q̈ (nv) |
//! | [`coriolis_matrix`] | q, v | C (nv × nv, row-major) |
//! | [`kinetic_energy`], [`potential_energy`] | q, v / q | one value, J |
//! | [`frame_placement`] | q | translation (3), rotation (3 × 3, row-major) |
//! | [`frame_jacobian`] | q | J (6 × nv, row-major) |
//! | [`frame_jdot_qdot`] | q, v | J̇ v (6) |
//! | [`center_of_mass`] | q | c (3), m, world frame |
//! | [`center_of_mass_motion`] | q, v, a | c, ċ, c̈ (3 each) |
//! | [`center_of_mass_jacobian`] | q | J_c (3 × nv, row-major) |
//! | [`centroidal_momentum`] | q, v | h_g (6) |
//! | [`centroidal_momentum_matrix`], [`centroidal_momentum_matrix_dot`] | q / q, v | A_g, Ȧ_g (6 × nv, row-major) |
//! | [`joint_torque_regressor`] | q, v, a | Y (nv × 10·(nbodies − 1), row-major) |
//! | [`rnea_derivatives`] | q, v, a (and fext) | ∂τ/∂q, ∂τ/∂v (nv × nv each, row-major) |
//! | [`aba_derivatives`] | q, v, τ (and fext) | ∂q̈/∂q, ∂q̈/∂v, M⁻¹ (nv × nv each, row-major) |
//! | [`rollout()`], [`rollout_feedback`] | q0 (nq), v0 (nv), τ (T × nv) (and references, gains) | q (T + 1 × nq), v (T + 1 × nv) (and the applied τ) |
//!
//! A [`BatchData`] holds one [`rbd_core::Data`] (and a 6 × nv scratch matrix) per worker,
//! created once and reused by every call; a call splits its B states into at most
//! [`BatchData::threads`] contiguous chunks, one worker each, and allocates nothing per state.
//! With the `parallel` feature the chunks run on the current rayon pool (choose one with
//! `ThreadPool::install`); without it, or with one thread, they run on the calling thread.
//! Each state's result depends on its inputs alone, so **a batch equals the loop of one-state
//! calls bit for bit, for every thread count**. RNEA, the nonlinear effects, gravity, ABA,
//! CRBA, frame placements, frame Jacobians and the rollouts evaluate groups of 4 states (AVX2)
//! or 8 (AVX-512) at once in SIMD lanes on models whose joints all have one coordinate; the
//! lanes repeat the scalar operations in the same order, so the contract holds at every SIMD
//! level ([`BatchData::set_simd`]).
//!
//! Every argument's length is checked before any state is evaluated: a [`BatchError`] names
//! the argument, the size it expected and the size it found; a state that fails (ABA at a
//! singular mass matrix) is named by its row. No input can make a call panic.
//!
//! ```
//! use rbd_batch::BatchData;
//! use rbd_core::Model;
//!
//! let model = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
//! let mut data = BatchData::new(&model).with_threads(2).unwrap();
//! let (b, n) = (5, model.nv());
//! let q: Vec<f64> = (0..b * n).map(|k| 0.1 * k as f64).collect();
//! let (v, a) = (vec![0.5; b * n], vec![1.0; b * n]);
//! let mut tau = vec![0.0; b * n];
//! rbd_batch::rnea(&model, &mut data, &q, &v, &a, &mut tau).unwrap();
//! // row 3 is the one-state call on row 3
//! let mut one = rbd_core::Data::new(&model);
//! let row = 3 * n..4 * n;
//! let expected = rbd_core::rnea(&model, &mut one, &q[row.clone()], &v[row.clone()], &a[row.clone()]);
//! assert_eq!(&tau[row], expected);
//! ```

#![warn(missing_docs)]

pub mod centroidal;
pub mod derivatives;
mod driver;
pub mod dynamics;
pub mod error;
pub mod kinematics;
mod lanes;
pub mod mimic;
pub mod rollout;

pub use centroidal::{
    center_of_mass, center_of_mass_jacobian, center_of_mass_motion, centroidal_momentum,
    centroidal_momentum_matrix, centroidal_momentum_matrix_dot, joint_torque_regressor,
};
pub use derivatives::{aba_derivatives, rnea_derivatives};
pub use dynamics::{
    aba, aba_with_forces, coriolis_matrix, crba, gravity_torque, kinetic_energy, minverse,
    nonlinear_effects, nonlinear_effects_with_forces, potential_energy, rnea, rnea_with_forces,
};
pub use error::BatchError;
pub use kinematics::{frame_jacobian, frame_jdot_qdot, frame_placement};
pub use lanes::SimdLevel;
pub use rbd_jacobian::ReferenceFrame;
pub use rollout::{Feedback, rollout, rollout_feedback};

use faer::Mat;
use rbd_core::{Data, Model};

/// One worker's buffers: the engine's `Data`, a 6 × nv scratch matrix (J̇) and one external
/// force per joint (a state's `fext` rows read into [`rbd_core::Force`]s).
#[derive(Clone, Debug)]
pub(crate) struct Workspace {
    pub(crate) data: Data,
    pub(crate) scratch: Mat<f64>,
    pub(crate) forces: Vec<rbd_core::Force>,
    /// The mimic reduction of [`crate::mimic`]'s calls (its buffers), copied in by the first.
    pub(crate) mimic: Option<rbd_core::MimicReduction>,
    /// The lane buffers ([`crate::lanes`]), per lane count, created by the first lane call.
    pub(crate) lanes: lanes::LaneSlots,
    /// The RK4 buffers of a rollout on the scalar path, created by the first.
    pub(crate) rk4: Option<Box<rollout::Rk4Buffers>>,
}

impl Workspace {
    fn new(model: &Model) -> Self {
        Workspace {
            data: Data::new(model),
            scratch: Mat::zeros(6, model.nv()),
            forces: vec![rbd_core::Force::ZERO; model.joints().len()],
            mimic: None,
            lanes: lanes::LaneSlots::default(),
            rk4: None,
        }
    }

    fn fits(&self, model: &Model) -> bool {
        self.data.fits(model)
            && self.scratch.ncols() == model.nv()
            && self.forces.len() == model.joints().len()
    }
}

/// The work space of batch calls on one model: a thread count and one set of buffers per
/// worker thread, created when first needed and reused by every later call.
///
/// Not shared between calls that run at once (every call takes `&mut`); one per caller.
#[derive(Clone, Debug)]
pub struct BatchData {
    workers: Vec<Workspace>,
    threads: usize,
    simd: SimdLevel,
}

impl BatchData {
    /// Buffers for `model`, one thread.
    pub fn new(model: &Model) -> Self {
        BatchData {
            workers: vec![Workspace::new(model)],
            threads: 1,
            simd: SimdLevel::detect(),
        }
    }

    /// The same, splitting batches over `threads` workers; see [`BatchData::set_threads`].
    pub fn with_threads(mut self, threads: usize) -> Result<Self, BatchError> {
        self.set_threads(threads)?;
        Ok(self)
    }

    /// Splits later batches into at most `threads` contiguous chunks (fewer when the batch has
    /// fewer states), each evaluated by one worker's buffers; a worker's buffers are created
    /// by the first call that needs them. With the `parallel` feature the chunks run on the
    /// current rayon pool, so the cores used are at most the pool's size; without it they run
    /// one after the other. Results do not depend on it. [`BatchError::Threads`] for 0.
    pub fn set_threads(&mut self, threads: usize) -> Result<(), BatchError> {
        if threads == 0 {
            return Err(BatchError::Threads);
        }
        self.threads = threads;
        Ok(())
    }

    /// The SIMD level later batches run at: the lane functions ([`rnea`], [`nonlinear_effects`],
    /// [`gravity_torque`], [`aba`], [`crba`], [`frame_placement`], [`frame_jacobian`],
    /// [`rollout`](crate::rollout())) evaluate groups of
    /// [`SimdLevel::lanes`] states at once on models whose joints all have one coordinate;
    /// every other call, and other models, run state by state. Results do not depend on it
    /// (the lanes equal the one-state calls bit for bit). The default is
    /// [`SimdLevel::detect`]; [`BatchError::Simd`] for a level this CPU does not run.
    pub fn set_simd(&mut self, level: SimdLevel) -> Result<(), BatchError> {
        if !level.is_available() {
            return Err(BatchError::Simd {
                level: level.name(),
            });
        }
        self.simd = level;
        Ok(())
    }

    /// The same, by value; see [`BatchData::set_simd`].
    pub fn with_simd(mut self, level: SimdLevel) -> Result<Self, BatchError> {
        self.set_simd(level)?;
        Ok(self)
    }

    /// The SIMD level batches run at (see [`BatchData::set_simd`]).
    pub fn simd(&self) -> SimdLevel {
        self.simd
    }

    /// The thread count batches are split over (at least 1).
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Degrees of freedom (nv) of the model the buffers were created for.
    pub fn nv(&self) -> usize {
        self.workers[0].data.tau.len()
    }

    /// Whether these buffers were created for `model` (or one of the same sizes), as
    /// [`rbd_core::Data::fits`].
    pub fn fits(&self, model: &Model) -> bool {
        self.workers.iter().all(|w| w.fits(model))
    }

    /// The engine buffers of the first worker, the one a batch of one state runs on: for a
    /// caller that evaluates one state with the `rbd-core` function itself (the Python
    /// binding's one-state calls), which gives the bits of the batch of one (whose scalar path
    /// calls that function on these buffers) without the batch's length checks and chunk
    /// plan. The caller checks `q`, `v`… against the model first: `rbd-core` panics otherwise.
    pub fn first_data_mut(&mut self) -> &mut Data {
        &mut self.workers[0].data
    }

    /// ABA's singular-pivot threshold of the model these buffers are for
    /// ([`rbd_core::Data::aba_singular_pivot`]).
    pub(crate) fn singular_pivot(&self) -> f64 {
        self.workers[0].data.aba_singular_pivot
    }

    /// The buffers of `count` workers, creating the missing ones for `model`.
    fn workers(&mut self, model: &Model, count: usize) -> &mut [Workspace] {
        while self.workers.len() < count {
            self.workers.push(Workspace::new(model));
        }
        &mut self.workers[..count]
    }
}
