//! One kinematics pass per state, shared by every algorithm that needs the joint poses:
//! Pinocchio's `computeAllTerms` habit, made safe by the borrow checker.
//!
//! A control step needs, at one state (q, v), the frame Jacobians and J̇q̇ (`rbd-jacobian`),
//! the nonlinear effects N, and M (CRBA) or its articulated-body factorisation. Each one-call
//! algorithm ([`crate::crba()`], [`crate::nonlinear_effects`], [`ArticulatedSolver::factor`])
//! computes the joint poses at q again (the sin and cos of every coordinate, then every
//! joint's pose). [`StateKinematics::new`] computes them once, with the body placements and
//! velocities ([`crate::forward_kinematics_velocity`]), and its methods run the rest of each
//! algorithm on them.
//!
//! **No stale kinematics.** A `StateKinematics` borrows the model and `Data` mutably, and q
//! and v immutably, for as long as it lives: while it exists nothing else can write into that
//! `Data` (another call's poses), change q or v (in place, even by one ulp), or pair its poses
//! with another model, and it hands the `Data` out read-only ([`StateKinematics::data`]). So
//! every quantity read through it is of the (model, q, v) it was built from; a new state needs
//! a new `StateKinematics` (a new pass). This is checked at compile time, not by comparing
//! states at run time:
//!
//! ```compile_fail,E0502
//! # use rbd_core::{Data, Model, StateKinematics};
//! # let model = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
//! # let mut data = Data::new(&model);
//! let mut q = model.neutral();
//! let v = vec![0.0; model.nv()];
//! let mut kinematics = StateKinematics::new(&model, &mut data, &q, &v);
//! q[0] += 1e-3; // error: `q` is borrowed by the kinematics of the old state
//! kinematics.crba();
//! ```
//!
//! ```compile_fail,E0499
//! # use rbd_core::{Data, Model, StateKinematics, crba};
//! # let model = Model::from_urdf_str(include_str!("../../../robots/planar3.urdf")).unwrap();
//! # let mut data = Data::new(&model);
//! let (q, v) = (model.neutral(), vec![0.0; model.nv()]);
//! let mut kinematics = StateKinematics::new(&model, &mut data, &q, &v);
//! crba(&model, &mut data, &q); // error: `data` is borrowed by the kinematics
//! kinematics.nonlinear_effects();
//! ```
//!
//! Results are bit for bit those of the one-call algorithms at the same state: the same
//! operations in the same order, minus the repeated joint poses. Allocates nothing.

use faer::Mat;

use crate::articulated_solve::ArticulatedSolver;
use crate::crba::crba_at_poses;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::external_force::check_forces;
use crate::kinematics::forward_kinematics_velocity;
use crate::model::Model;
use crate::rnea::newton_euler;
use crate::spatial::Force;

/// The kinematics of one state (q, v) of one model: joint poses, body placements (world) and
/// body velocities (body frames) in the `Data` it borrows, and the algorithms that continue
/// from them. See the [module documentation](self) for why it cannot be stale.
#[derive(Debug)]
pub struct StateKinematics<'a> {
    model: &'a Model,
    data: &'a mut Data,
    q: &'a [f64],
    v: &'a [f64],
}

impl<'a> StateKinematics<'a> {
    /// The kinematics pass at joint positions `q` (length nq, rad or m) and velocities `v`
    /// (length nv, rad/s or m/s): [`crate::forward_kinematics_velocity`] into `data`. Panics
    /// if `data`, `q` or `v` does not fit `model` (see [`Data::fits`]), as every algorithm.
    pub fn new(model: &'a Model, data: &'a mut Data, q: &'a [f64], v: &'a [f64]) -> Self {
        forward_kinematics_velocity(model, data, q, v);
        Self { model, data, q, v }
    }

    /// The model these kinematics are of.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// The `Data`, read-only: `joint_poses`, `placements` (world) and `velocities` (body
    /// frames) are of this state, as is every result the methods wrote (`mass_matrix`, `nle`);
    /// what `rbd-jacobian` reads (frame Jacobians, J̇q̇, task errors) can be computed from it.
    pub fn data(&self) -> &Data {
        self.data
    }

    /// The joint positions of this state (nq).
    pub fn q(&self) -> &'a [f64] {
        self.q
    }

    /// The joint velocities of this state (nv).
    pub fn v(&self) -> &'a [f64] {
        self.v
    }

    /// M(q), nv × nv, kg·m² (see [`crate::crba()`], which it equals bit for bit), from this
    /// state's joint poses. Writes `data.mass_matrix` and `data.composite_inertias`.
    pub fn crba(&mut self) -> &Mat<f64> {
        crba_at_poses(self.model, self.data)
    }

    /// N = C(q, q̇) q̇ + g(q), N·m or N (see [`crate::nonlinear_effects`], which it equals
    /// bit for bit), from this state's joint poses. Writes `data.nle` (and `tau`, `forces`,
    /// `accelerations_gravity`; `velocities` again with the same values).
    pub fn nonlinear_effects(&mut self) -> &[f64] {
        newton_euler(self.model, self.data, None, Some(self.v), None, None);
        self.data.nle.copy_from_slice(&self.data.tau);
        &self.data.nle
    }

    /// N − Σ_j J_jᵀ `fext[j]` (see [`crate::nonlinear_effects_with_forces`], which it equals bit
    /// for bit; one force per joint, `[f; n]` in its URDF joint frame), from this state's joint
    /// poses. Writes `data.nle`. Panics if `fext` has not one entry per joint.
    pub fn nonlinear_effects_with_forces(&mut self, fext: &[Force]) -> &[f64] {
        check_forces(
            "StateKinematics::nonlinear_effects_with_forces",
            self.model,
            fext,
        );
        newton_euler(self.model, self.data, None, Some(self.v), None, Some(fext));
        self.data.nle.copy_from_slice(&self.data.tau);
        &self.data.nle
    }

    /// Factors M(q) into `solver` by the articulated-body recursion (see
    /// [`ArticulatedSolver::factor`], which it equals bit for bit) from this state's joint
    /// poses. Fails as `factor` does, naming the joint that moves no inertia. Panics if
    /// `solver` was built for another model.
    pub fn factor(&self, solver: &mut ArticulatedSolver) -> Result<(), DynamicsError> {
        solver.factor_at_poses(self.model, self.data)
    }
}
