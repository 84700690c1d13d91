//! What a run of a torque-QP strategy (`stability-qp`, `tsid-qp`) reports of its QPs: how
//! many steps relaxed the task, dropped the limits or started outside the viable set, which
//! constraints were active, the largest task residual and the solver's work — never silent.

use rbd_control::torque_qp::{QpOutcome, QpStatus};
use serde::Serialize;

/// Folds each step's [`QpOutcome`] into a [`QpSummary`].
#[derive(Clone, Debug, Default)]
pub struct QpStats {
    summary: QpSummary,
    iterations: usize,
}

/// The summary's `torque_qp` key: counts of control steps, and the task residual.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct QpSummary {
    /// Control steps solved by a QP.
    pub steps: usize,
    /// Steps whose task could not be met within the limits (made a least-squares term).
    pub task_relaxed: usize,
    /// Steps whose limits could not hold even without the task (solved without them).
    pub limits_dropped: usize,
    /// Steps at which some joint's state was outside its viable set.
    pub not_viable: usize,
    /// Steps at which the QP used still ended otherwise than solved (iteration limit, or
    /// dependent task rows at a singular Jacobian).
    pub unsolved: usize,
    /// Steps with the stability row θ̇_hᵀθ̈ ≤ 0 active (stability-qp).
    pub stability_active: usize,
    /// Steps with some torque limit active.
    pub torque_active: usize,
    /// Steps with some acceleration bound (position, velocity, viability) active.
    pub acceleration_active: usize,
    /// Largest task residual ‖Jθ̈ − r‖ over the run, m/s² or rad/s².
    pub max_task_residual: f64,
    /// Mean constraint additions and removals per step.
    pub mean_iterations: f64,
    /// Most constraint additions and removals of a step.
    pub max_iterations: usize,
}

impl QpStats {
    /// Adds one step's outcome.
    pub fn add(&mut self, outcome: &QpOutcome) {
        let s = &mut self.summary;
        s.steps += 1;
        s.task_relaxed += usize::from(outcome.task_relaxed);
        s.limits_dropped += usize::from(outcome.limits_dropped);
        s.not_viable += usize::from(!outcome.viable);
        s.unsolved += usize::from(outcome.status != QpStatus::Solved);
        s.stability_active += usize::from(outcome.active_stability);
        s.torque_active += usize::from(outcome.active_torque > 0);
        s.acceleration_active += usize::from(outcome.active_acceleration > 0);
        s.max_task_residual = s.max_task_residual.max(outcome.task_residual);
        s.max_iterations = s.max_iterations.max(outcome.iterations);
        self.iterations += outcome.iterations;
    }

    /// The summary of the steps added; `None` when no step was a QP step.
    pub fn finish(&self) -> Option<QpSummary> {
        (self.summary.steps > 0).then(|| QpSummary {
            mean_iterations: self.iterations as f64 / self.summary.steps as f64,
            ..self.summary
        })
    }
}
