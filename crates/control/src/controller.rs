//! The control law a simulation (or a user's own loop) calls once per control period: joint
//! torques from the time and the measured state, and what the law saw on the way.
//!
//! Both controllers of this crate implement it: [`ResolvedAcceleration`] (a task tracked
//! through a redundancy-resolution strategy) and [`JointComputedTorque`] (every joint along a
//! joint path). A law of one's own implements the three required methods and can be stepped
//! by `rbd_sim::Simulation` like these.

use faer::MatRef;
use rbd_core::{Data, Force, Model};
use rbd_resolve::Diagnostics;

use crate::joint_control::JointComputedTorque;
use crate::resolved_acceleration::{ControlError, ResolvedAcceleration};
use crate::secondary::SecondaryCosts;
use crate::trajectory::Trajectory;

/// A control law: τ at (t, q, v), and what the last evaluation computed.
pub trait Controller {
    /// Joint torques (N·m or N, one per velocity coordinate, the model's joint order) at time
    /// `t` (s) for the measured state (`q`, `v`) and the desired motion `trajectory`. May leave
    /// in `data` whatever the law computed (kinematics, N, M): the caller must not read `data`
    /// as being of another state.
    fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError>;

    /// The tracking error of the last evaluation: `x_d − x` of the task rows (m or rad) for a
    /// task controller, `q_d − q` of the joints for a joint-space one.
    fn error(&self) -> &[f64];

    /// The commanded joint acceleration θ̈ of the last evaluation (rad/s² or m/s², nv).
    fn acceleration(&self) -> &[f64];

    /// The redundancy-resolution diagnostics of the last evaluation (θ̇_h·θ̈_h, whether the
    /// homogeneous term was applied, ‖θ̈‖, the rank of J); `None` for a law that resolves no
    /// redundancy.
    fn diagnostics(&self) -> Option<Diagnostics> {
        None
    }

    /// The task Jacobian of the last evaluation (m × nv, the task's rows and frame); `None`
    /// for a law without a task.
    fn task_jacobian(&self) -> Option<MatRef<'_, f64>> {
        None
    }

    /// How the last evaluation's torque QP ended (`stability-qp`, `tsid-qp`); `None` for a
    /// law that solves none.
    fn torque_qp_outcome(&self) -> Option<crate::torque_qp::QpOutcome> {
        None
    }

    /// The secondary objectives' costs at the last evaluation; `None` without objectives.
    fn secondary_costs(&self) -> Option<SecondaryCosts> {
        None
    }

    /// Tells the law the external forces on the robot (`Some`: one per joint of
    /// `model.joints()`, `[f; n]` in the URDF joint frame as [`rbd_core::rnea_with_forces`];
    /// `None`: none known) so that its next torques compensate them. Returns whether it does:
    /// a law that cannot (the default) returns false and ignores them.
    fn set_external_forces(&mut self, fext: Option<&[Force]>) -> bool {
        let _ = fext;
        false
    }
}

impl Controller for ResolvedAcceleration {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError> {
        ResolvedAcceleration::torque(self, model, data, trajectory, t, q, v)
    }

    fn error(&self) -> &[f64] {
        ResolvedAcceleration::error(self)
    }

    fn acceleration(&self) -> &[f64] {
        ResolvedAcceleration::acceleration(self)
    }

    fn diagnostics(&self) -> Option<Diagnostics> {
        ResolvedAcceleration::diagnostics(self)
    }

    fn task_jacobian(&self) -> Option<MatRef<'_, f64>> {
        Some(self.jacobian())
    }

    fn torque_qp_outcome(&self) -> Option<crate::torque_qp::QpOutcome> {
        ResolvedAcceleration::torque_qp_outcome(self)
    }

    fn secondary_costs(&self) -> Option<SecondaryCosts> {
        ResolvedAcceleration::secondary_costs(self)
    }

    fn set_external_forces(&mut self, fext: Option<&[Force]>) -> bool {
        ResolvedAcceleration::set_external_forces(self, fext);
        true
    }
}

impl Controller for JointComputedTorque {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError> {
        Ok(self.torque_held(model, data, trajectory, t, q, v))
    }

    fn error(&self) -> &[f64] {
        JointComputedTorque::error(self)
    }

    fn acceleration(&self) -> &[f64] {
        JointComputedTorque::acceleration(self)
    }

    fn set_external_forces(&mut self, fext: Option<&[Force]>) -> bool {
        JointComputedTorque::set_external_forces(self, fext);
        true
    }
}
