//! The resolved-acceleration controller (paper Eq. 18 with Eq. 3): from the tracking error
//! to a commanded task acceleration, through a redundancy-resolution strategy to θ̈, and to the
//! computed torque τ = M θ̈ + N.
//!
//! `ẍ_cmd = ẍ_d + K_v (ẋ_d − ẋ) + K_p (x_d − x)`, `r = ẍ_cmd − J̇q̇`, θ̈ from the strategy.
//! Position rows track the trajectory; orientation rows (if any) hold the orientation the frame
//! had at the start, their error being the rotation vector `log(R_target Rᵀ)`.
//! Every buffer is sized by [`ResolvedAcceleration::new`]; an evaluation allocates nothing.

use faer::Mat;
use rbd_core::{Data, Model, Pose, crba, forward_kinematics_velocity, nonlinear_effects};
use rbd_jacobian::{JacobianError, Task};
use rbd_resolve::{Diagnostics, Inputs, ResolveError, Resolver, Strategy, torque_into};

use crate::trajectory::Trajectory;

/// An evaluation of the controller failed.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// The task could not be evaluated.
    #[error(transparent)]
    Task(#[from] JacobianError),
    /// The strategy could not resolve the instant.
    #[error(transparent)]
    Resolve(#[from] ResolveError),
}

/// Resolved-acceleration control of one task with one strategy.
pub struct ResolvedAcceleration {
    /// The redundancy-resolution strategy.
    pub strategy: Strategy,
    task: Task,
    resolver: Resolver,
    kp: Vec<f64>,
    kv: Vec<f64>,
    /// Target pose of the tip frame; position rows are overwritten from the trajectory.
    target: Pose,
    /// For each position row of the task: (task row, world axis 0..3).
    position_rows: Vec<(usize, usize)>,
    jacobian: Mat<f64>,
    bias: Vec<f64>,
    error: Vec<f64>,
    command: Vec<f64>,
    desired: [Vec<f64>; 3],
    tau: Vec<f64>,
    diagnostics: Option<Diagnostics>,
}

impl ResolvedAcceleration {
    /// A controller for `task` on `model`, gains per task row (`kp` in 1/s², `kv` in 1/s),
    /// holding `start_pose` (world) for the rows the trajectory does not drive. The trajectory
    /// must have one coordinate per position row of the task, in task order.
    pub fn new(
        model: &Model,
        task: Task,
        strategy: Strategy,
        kp: Vec<f64>,
        kv: Vec<f64>,
        start_pose: Pose,
    ) -> Self {
        let (m, n) = (task.dim(), model.nv());
        debug_assert_eq!(kp.len(), m);
        debug_assert_eq!(kv.len(), m);
        let position_rows: Vec<(usize, usize)> = task
            .rows()
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_angular())
            .map(|(k, r)| (k, r.index()))
            .collect();
        let dim = position_rows.len();
        Self {
            strategy,
            resolver: Resolver::new(m, n),
            kp,
            kv,
            target: start_pose,
            position_rows,
            jacobian: Mat::zeros(m, n),
            bias: vec![0.0; m],
            error: vec![0.0; m],
            command: vec![0.0; m],
            desired: [vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]],
            tau: vec![0.0; n],
            diagnostics: None,
            task,
        }
    }

    /// Joint torques (N·m or N) at time `t` (s) and state (`q`, `v`) for `trajectory`.
    /// Leaves in `data` the kinematics, M and N of that state.
    pub fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError> {
        // task-space state: J, J̇q̇, ẋ and the error towards the desired pose
        forward_kinematics_velocity(model, data, q, v);
        self.jacobian.copy_from(self.task.jacobian(model, data)?);
        self.bias
            .copy_from_slice(self.task.bias_acceleration(model, data)?);
        let [xd, vd, ad] = &mut self.desired;
        trajectory.sample(t, xd, vd, ad);
        for (p, &(_, axis)) in self.position_rows.iter().enumerate() {
            self.target.translation[axis] = xd[p];
        }
        self.error
            .copy_from_slice(self.task.pose_error(model, data, &self.target)?);
        let velocity = self.task.velocity(model, data)?;

        // ẍ_cmd = ẍ_d + K_v ė + K_p e (orientation rows: desired rate and acceleration zero)
        for (k, command) in self.command.iter_mut().enumerate() {
            *command = -self.kv[k] * velocity[k] + self.kp[k] * self.error[k];
        }
        for (p, &(k, _)) in self.position_rows.iter().enumerate() {
            self.command[k] += ad[p] + self.kv[k] * vd[p];
        }

        // joint space: M, N, the strategy's θ̈ and the computed torque
        crba(model, data, q);
        nonlinear_effects(model, data, q, v);
        let inputs = Inputs {
            inertia: data.mass_matrix.as_ref(),
            nonlinear: &data.nle,
            jacobian: self.jacobian.as_ref(),
            bias: &self.bias,
            task_acceleration: &self.command,
            velocity: v,
        };
        let (qdd, diagnostics) = self.resolver.resolve(self.strategy, &inputs)?;
        torque_into(data.mass_matrix.as_ref(), qdd, &data.nle, &mut self.tau);
        self.diagnostics = Some(diagnostics);
        Ok(&self.tau)
    }

    /// The task Jacobian of the last evaluation (m × n).
    pub fn jacobian(&self) -> faer::MatRef<'_, f64> {
        self.jacobian.as_ref()
    }

    /// The task error `x_d − x` of the last evaluation (m; m or rad).
    pub fn error(&self) -> &[f64] {
        &self.error
    }

    /// The joint accelerations θ̈ the strategy returned last (n).
    pub fn acceleration(&self) -> &[f64] {
        self.resolver.acceleration()
    }

    /// The strategy's diagnostics from the last evaluation.
    pub fn diagnostics(&self) -> Option<Diagnostics> {
        self.diagnostics
    }

    /// The task this controller drives.
    pub fn task(&self) -> &Task {
        &self.task
    }
}
