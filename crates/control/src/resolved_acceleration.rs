//! The resolved-acceleration controller (paper Eq. 18 with Eq. 3): from the tracking error
//! to a commanded task acceleration, through a redundancy-resolution strategy to θ̈, and to the
//! computed torque τ = M θ̈ + N.
//!
//! `ẍ_cmd = ẍ_d + K_v (ẋ_d − ẋ) + K_p (x_d − x)`, `r = ẍ_cmd − J̇q̇`, θ̈ from the strategy.
//! Position rows track the trajectory; orientation rows (if any) hold the orientation the frame
//! had at the start, their error being the rotation vector `log(R_target Rᵀ)`, or, when the
//! trajectory has an orientation path ([`Trajectory::sample_orientation`]), follow it:
//! `ẍ_cmd = α_d + K_v (ω_d − ω) + K_p log(R_d Rᵀ)` on those rows (world axes).
//! With secondary objectives ([`ResolvedAcceleration::set_secondary`], `crate::secondary`) the
//! strategy's θ̈ gets `(I − J⁺J)φ` added before τ is formed, on either path.
//! Every buffer is sized by [`ResolvedAcceleration::new`]; an evaluation allocates nothing.
//!
//! Two paths compute θ̈ and τ ([`ResolvePath`]): the dense one forms M (CRBA), its Cholesky
//! factor and, for the strategies that need them, n×n products — O(n³); the recursive one
//! factors M(q) by the articulated-body recursion and resolves through `M⁻¹x` / `Mx` products
//! (`rbd_resolve::OperatorResolver`) — O(n) in the joints, O(m²n) with the task. By default
//! ([`ResolvePath::Auto`]) the recursive path runs from [`RECURSIVE_CROSSOVER`] joints on
//! ([`DAMPED_TORQUE_CROSSOVER`] for damped torque); both give the same θ̈ to round-off (1e-10
//! relative on random robots below 100 joints).
//!
//! With mimic joints ([`ResolvedAcceleration::with_mimic`]) the controller runs on the
//! reduced model of [`rbd_core::MimicReduction`]: q, v, θ̈ and τ have one entry per
//! independent joint; the kinematics, J, J̇q̇, N and M are the full model's at
//! `(expand(q), G v)`, reduced to `J G`, `Gᵀ N` and `Gᵀ M G` (J̇q̇ needs no term of its own: G
//! is constant). The recursive path's factorisation does not hold once two bodies share a
//! coordinate, so a mimic controller always takes the dense path.

use faer::Mat;
use rbd_core::{
    ArticulatedSolver, Data, DynamicsError, Force, MimicReduction, Model, Pose, ShiftedSolver,
    StateKinematics,
};
use rbd_jacobian::{JacobianError, Task};
use rbd_resolve::{
    Diagnostics, Inputs, OperatorInputs, OperatorResolver, ResolveError, Resolver, Strategy,
    torque_into,
};

use crate::articulated_inertia::ArticulatedInertia;
use crate::secondary::{SecondaryCosts, SecondaryObjectives};
use crate::torque_qp::{
    QpInputs, QpLimits, QpMethod, QpOutcome, TorqueQp, TorqueQpError, TsidWeights,
};
use crate::trajectory::{OrientationSample, Trajectory};

/// Joints from which [`ResolvePath::Auto`] takes the recursive path: measured with
/// `rbd-sim bench --scaling` (see `docs/performance.md`), where the two paths of the
/// stability-switching step cost the same.
pub const RECURSIVE_CROSSOVER: usize = 20;

/// Joints from which [`ResolvePath::Auto`] takes the recursive path for damped torque, whose
/// operator form (m + 1 solves with the complex-shifted articulated factorisation) costs
/// about as much as the dense path's `(1 − β)I + βMᵀM` and its Cholesky at 60–72 joints.
pub const DAMPED_TORQUE_CROSSOVER: usize = 64;

/// Which computation of θ̈ and τ a controller uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ResolvePath {
    /// Recursive from [`RECURSIVE_CROSSOVER`] joints on ([`DAMPED_TORQUE_CROSSOVER`] for damped
    /// torque), dense below. Default.
    #[default]
    Auto,
    /// Always M from the CRBA and the dense resolver.
    Dense,
    /// The articulated-body operator whenever the strategy has an operator form (every
    /// strategy has one).
    Recursive,
}

impl ResolvePath {
    /// Whether this path resolves `strategy` on `n` joints recursively.
    pub fn is_recursive(self, strategy: Strategy, n: usize) -> bool {
        let supported = OperatorResolver::supports(strategy);
        let crossover = match strategy {
            Strategy::DampedTorque { .. } => DAMPED_TORQUE_CROSSOVER,
            _ => RECURSIVE_CROSSOVER,
        };
        match self {
            ResolvePath::Auto => supported && n >= crossover,
            ResolvePath::Dense => false,
            ResolvePath::Recursive => supported,
        }
    }
}

/// An evaluation of the controller failed.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// The task could not be evaluated.
    #[error(transparent)]
    Task(#[from] JacobianError),
    /// The strategy could not resolve the instant.
    #[error(transparent)]
    Resolve(#[from] ResolveError),
    /// The articulated-body factorisation of M failed (a joint moves no inertia).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A torque QP could not be set up (M not positive definite, the Jacobian's SVD failed).
    #[error(transparent)]
    TorqueQp(#[from] TorqueQpError),
    /// A torque-QP strategy on a controller without its limits and control period.
    #[error(
        "strategy `{strategy}` is a torque QP: give the controller the joint limits and the control period (ResolvedAcceleration::with_torque_qp)"
    )]
    TorqueQpNotConfigured {
        /// The strategy's name.
        strategy: &'static str,
    },
    /// Secondary objectives with a torque QP (they would need a term of the QP's objective).
    #[error("strategy `{strategy}` takes no secondary objectives")]
    SecondaryWithTorqueQp {
        /// The strategy's name.
        strategy: &'static str,
    },
    /// Secondary objectives on a mimic controller (they are written on the full model's
    /// joints).
    #[error("secondary objectives are not supported with mimic joints")]
    SecondaryWithMimic,
}

/// The reduction of a mimic controller and its buffers (see the module documentation).
struct Mimic {
    reduction: MimicReduction,
    /// The full configuration and velocity of the evaluated state.
    q_full: Vec<f64>,
    v_full: Vec<f64>,
    /// `Gᵀ M G` and `Gᵀ N`.
    mass: Mat<f64>,
    nle: Vec<f64>,
}

/// Resolved-acceleration control of one task with one strategy.
pub struct ResolvedAcceleration {
    /// The redundancy-resolution strategy.
    pub strategy: Strategy,
    /// Dense or recursive computation of θ̈ and τ; default [`ResolvePath::Auto`].
    pub path: ResolvePath,
    task: Task,
    resolver: Resolver,
    operator_resolver: OperatorResolver,
    solver: ArticulatedSolver,
    shifted: ShiftedSolver,
    /// Whether the last evaluation took the recursive path.
    recursive: bool,
    kp: Vec<f64>,
    kv: Vec<f64>,
    /// Target pose of the tip frame; position rows are overwritten from the trajectory.
    target: Pose,
    /// For each position row of the task: (task row, world axis 0..3).
    position_rows: Vec<(usize, usize)>,
    /// For each orientation row of the task: (task row, world axis 0..3).
    angular_rows: Vec<(usize, usize)>,
    /// The desired orientation of the last evaluation, when the trajectory has one.
    orientation: OrientationSample,
    jacobian: Mat<f64>,
    bias: Vec<f64>,
    error: Vec<f64>,
    command: Vec<f64>,
    desired: [Vec<f64>; 3],
    tau: Vec<f64>,
    diagnostics: Option<Diagnostics>,
    /// Secondary objectives added through the null space of J after the strategy, if any.
    secondary: Option<SecondaryObjectives>,
    /// The torque QP of the `stability-qp` and `tsid-qp` strategies, with its limits.
    torque_qp: Option<TorqueQp>,
    /// `q_ref` of tsid-qp's posture task (the start configuration given to
    /// [`with_torque_qp`](ResolvedAcceleration::with_torque_qp)).
    posture_reference: Vec<f64>,
    /// `r = ẍ_cmd − J̇q̇` of the last torque-QP evaluation.
    task_target: Vec<f64>,
    /// The known external forces (one per joint, joint frames), in N when `forces_known`.
    fext: Vec<Force>,
    forces_known: bool,
    /// The reduction of the mimic joints, if the controller runs on the reduced model.
    mimic: Option<Mimic>,
    /// Per velocity coordinate: its position coordinate when its joint has one coordinate
    /// (`None` on a planar joint); for the torque QPs' per-DOF positions.
    unit_position: Vec<Option<usize>>,
    /// The torque QPs' per-DOF positions and posture reference on a model with planar joints,
    /// and `difference(q_ref, q)`.
    qp_position: Vec<f64>,
    qp_reference: Vec<f64>,
    qp_delta: Vec<f64>,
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
        let angular_rows: Vec<(usize, usize)> = task
            .rows()
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_angular())
            .map(|(k, r)| (k, r.index() - 3))
            .collect();
        let dim = position_rows.len();
        Self {
            strategy,
            path: ResolvePath::default(),
            resolver: Resolver::new(m, n),
            operator_resolver: OperatorResolver::new(m, n),
            solver: ArticulatedSolver::new(model),
            shifted: ShiftedSolver::new(model),
            recursive: false,
            kp,
            kv,
            target: start_pose,
            position_rows,
            angular_rows,
            orientation: OrientationSample::default(),
            jacobian: Mat::zeros(m, n),
            bias: vec![0.0; m],
            error: vec![0.0; m],
            command: vec![0.0; m],
            desired: [vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]],
            tau: vec![0.0; n],
            diagnostics: None,
            secondary: None,
            torque_qp: None,
            posture_reference: vec![0.0; model.nq()],
            task_target: vec![0.0; m],
            fext: vec![Force::ZERO; model.joints().len()],
            forces_known: false,
            mimic: None,
            unit_position: (0..n)
                .map(|d| {
                    let body = model.dof_body(d);
                    model.joint_kind(body).is_unit().then(|| model.idx_q(body))
                })
                .collect(),
            qp_position: vec![0.0; n],
            qp_reference: vec![0.0; n],
            qp_delta: vec![0.0; n],
            task,
        }
    }

    /// The same controller on the reduced model of `reduction` (built from this controller's
    /// model): q, v, θ̈ and τ have one entry per independent joint (see the module
    /// documentation); the dense path is always taken. Call it before
    /// [`with_torque_qp`](Self::with_torque_qp), whose limits and posture are then the
    /// reduced coordinates'.
    pub fn with_mimic(mut self, model: &Model, reduction: MimicReduction) -> Self {
        let (m, n) = (self.task.dim(), reduction.nv());
        self.resolver = Resolver::new(m, n);
        self.operator_resolver = OperatorResolver::new(m, n);
        self.jacobian = Mat::zeros(m, n);
        self.tau = vec![0.0; n];
        self.posture_reference = vec![0.0; n];
        self.unit_position = (0..n).map(Some).collect();
        self.qp_position = vec![0.0; n];
        self.qp_reference = vec![0.0; n];
        self.qp_delta = vec![0.0; n];
        self.path = ResolvePath::Dense;
        self.mimic = Some(Mimic {
            reduction,
            q_full: vec![0.0; model.nq()],
            v_full: vec![0.0; model.nv()],
            mass: Mat::zeros(n, n),
            nle: vec![0.0; n],
        });
        self
    }

    /// The reduction of the mimic joints, when the controller runs on the reduced model.
    pub fn mimic(&self) -> Option<&MimicReduction> {
        self.mimic.as_ref().map(|m| &m.reduction)
    }

    /// Gives the controller what the torque QPs (`stability-qp`, `tsid-qp`) need: the joint
    /// limits (one entry per DOF), the control period (s) and the posture reference `q_ref`
    /// of tsid-qp (a configuration: nq entries, a planar joint's 4; the reduced coordinates
    /// with [`with_mimic`](Self::with_mimic)). A planar joint's coordinates have no position
    /// limits; its posture error is `difference(q, q_ref)` in its tangent space. The other
    /// strategies ignore it.
    ///
    /// # Panics
    ///
    /// If `limits` does not have one entry per DOF, `posture_reference` one per position
    /// coordinate, or `period` is not positive.
    pub fn with_torque_qp(
        mut self,
        limits: QpLimits,
        period: f64,
        posture_reference: &[f64],
    ) -> Self {
        let (m, n) = (self.task.dim(), self.tau.len());
        assert_eq!(
            posture_reference.len(),
            self.posture_reference.len(),
            "posture reference: one entry per position coordinate"
        );
        self.posture_reference.copy_from_slice(posture_reference);
        self.torque_qp = Some(TorqueQp::new(n, m, limits, period));
        self
    }

    /// The torque QP of a `stability-qp` or `tsid-qp` controller (`None` for the other
    /// strategies): its last solution, outcome and problem ([`TorqueQp::problem`]).
    pub fn torque_qp(&self) -> Option<&TorqueQp> {
        self.torque_qp
            .as_ref()
            .filter(|_| self.strategy.is_torque_qp())
    }

    /// How the last torque-QP step ended (`None` for the other strategies or before one).
    pub fn torque_qp_outcome(&self) -> Option<QpOutcome> {
        if self.strategy.is_torque_qp() {
            self.torque_qp.as_ref().map(TorqueQp::outcome)
        } else {
            None
        }
    }

    /// The external forces the controller compensates from now on: `Some(fext)`, one per
    /// joint of `model.joints()` in its URDF joint frame (as [`rbd_core::rnea_with_forces`];
    /// [`rbd_core::add_world_wrench`] builds them from world forces), enters N as
    /// `N − Σ Jᵀ f`, so that every strategy resolves with the torque the forces leave to the
    /// motors and `τ = M θ̈ + N − Σ Jᵀ f` cancels them; `None` forgets them. Allocates
    /// nothing. Panics if `fext` has not one force per joint.
    pub fn set_external_forces(&mut self, fext: Option<&[Force]>) {
        crate::joint_control::set_known_forces(&mut self.fext, &mut self.forces_known, fext);
    }

    /// Joint torques (N·m or N) at time `t` (s) and state (`q`, `v`) for `trajectory`.
    /// Leaves in `data` the kinematics and N of that state (the full state's with mimic
    /// joints), and M on the dense path.
    pub fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError> {
        let Some(mimic) = self.mimic.as_mut() else {
            return self.evaluate(model, data, trajectory, t, q, v, None);
        };
        // the full state, out of `self` for the evaluation (moving the buffers allocates
        // nothing)
        mimic.reduction.expand_configuration(q, &mut mimic.q_full);
        mimic.reduction.expand_velocity(v, &mut mimic.v_full);
        let (q_full, v_full) = (
            std::mem::take(&mut mimic.q_full),
            std::mem::take(&mut mimic.v_full),
        );
        let result = self
            .evaluate(model, data, trajectory, t, q, v, Some((&q_full, &v_full)))
            .map(|_| ());
        if let Some(mimic) = self.mimic.as_mut() {
            (mimic.q_full, mimic.v_full) = (q_full, v_full);
        }
        result.map(|()| &self.tau[..])
    }

    /// [`torque`](Self::torque) at the controller's state (`q`, `v`), whose full state is
    /// `full` with mimic joints (`None`: the state is the model's).
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
        full: Option<(&[f64], &[f64])>,
    ) -> Result<&[f64], ControlError> {
        let (q_model, v_model) = full.unwrap_or((q, v));
        // one kinematics pass for the whole step: J, J̇q̇, the error, N, M or its factorisation
        // and the objectives all read these joint poses, which cannot go stale while it lives
        let mut kinematics = StateKinematics::new(model, data, q_model, v_model);
        // task-space state: J, J̇q̇, ẋ and the error towards the desired pose
        let jacobian = self.task.jacobian(model, kinematics.data())?;
        match &self.mimic {
            Some(mimic) => mimic
                .reduction
                .reduce_columns(jacobian, self.jacobian.as_mut()),
            None => self.jacobian.copy_from(jacobian),
        }
        self.bias
            .copy_from_slice(self.task.bias_acceleration(model, kinematics.data())?);
        let [xd, vd, ad] = &mut self.desired;
        trajectory.sample(t, xd, vd, ad);
        for (p, &(_, axis)) in self.position_rows.iter().enumerate() {
            self.target.translation[axis] = xd[p];
        }
        let oriented = trajectory.sample_orientation(t, &mut self.orientation);
        if oriented {
            self.target.rotation = self.orientation.rotation;
        }
        self.error.copy_from_slice(
            self.task
                .pose_error(model, kinematics.data(), &self.target)?,
        );
        let velocity = self.task.velocity(model, kinematics.data())?;

        // ẍ_cmd = ẍ_d + K_v ė + K_p e (orientation rows: desired rate and acceleration zero)
        for (k, command) in self.command.iter_mut().enumerate() {
            *command = -self.kv[k] * velocity[k] + self.kp[k] * self.error[k];
        }
        for (p, &(k, _)) in self.position_rows.iter().enumerate() {
            self.command[k] += ad[p] + self.kv[k] * vd[p];
        }
        if oriented {
            // the orientation path's feed-forward α_d + K_v ω_d (world axes, as the rows)
            let (omega, alpha) = (
                &self.orientation.angular_velocity,
                &self.orientation.angular_acceleration,
            );
            for &(k, axis) in &self.angular_rows {
                self.command[k] += alpha[axis] + self.kv[k] * omega[axis];
            }
        }

        // joint space: M (or its articulated-body factorisation), N (with the known external
        // forces), θ̈ and τ = Mθ̈ + N
        if self.forces_known {
            kinematics.nonlinear_effects_with_forces(&self.fext);
        } else {
            kinematics.nonlinear_effects();
        }
        if let Some(mimic) = self.mimic.as_mut() {
            mimic
                .reduction
                .reduce_torque(&kinematics.data().nle, &mut mimic.nle);
            if self.secondary.is_some() {
                return Err(ControlError::SecondaryWithMimic);
            }
        }
        if self.strategy.is_torque_qp() {
            return self.torque_qp_step(model, kinematics, q, v);
        }
        // the recursive path holds on the model's own coordinates only
        self.recursive = self.mimic.is_none() && self.path.is_recursive(self.strategy, model.nv());
        if self.recursive {
            kinematics.factor(&mut self.solver)?;
            let data = kinematics.data();
            let mut inertia =
                ArticulatedInertia::with_weight(model, &mut self.solver, &mut self.shifted);
            let inputs = OperatorInputs {
                nonlinear: &data.nle,
                jacobian: self.jacobian.as_ref(),
                bias: &self.bias,
                task_acceleration: &self.command,
                velocity: v,
            };
            let (_, diagnostics) =
                self.operator_resolver
                    .resolve(self.strategy, &inputs, &mut inertia)?;
            self.diagnostics = Some(diagnostics);
            if let Some(secondary) = self.secondary.as_mut() {
                let phi = secondary.acceleration_at(&kinematics)?;
                self.operator_resolver.add_null_space_acceleration(phi)?;
            }
            let tau = self.operator_resolver.torque(&mut inertia, &data.nle)?;
            self.tau.copy_from_slice(tau);
            return Ok(&self.tau);
        }
        kinematics.crba();
        let data = kinematics.data();
        let (inertia, nonlinear) = match self.mimic.as_mut() {
            Some(mimic) => {
                mimic
                    .reduction
                    .reduce_matrix(data.mass_matrix.as_ref(), mimic.mass.as_mut());
                (mimic.mass.as_ref(), &mimic.nle[..])
            }
            None => (data.mass_matrix.as_ref(), &data.nle[..]),
        };
        let inputs = Inputs {
            inertia,
            nonlinear,
            jacobian: self.jacobian.as_ref(),
            bias: &self.bias,
            task_acceleration: &self.command,
            velocity: v,
        };
        let (_, diagnostics) = self.resolver.resolve(self.strategy, &inputs)?;
        if let Some(secondary) = self.secondary.as_mut() {
            let phi = secondary.acceleration_at(&kinematics)?;
            self.resolver.add_null_space_acceleration(phi)?;
        }
        let qdd = self.resolver.acceleration();
        torque_into(inertia, qdd, nonlinear, &mut self.tau);
        self.diagnostics = Some(diagnostics);
        Ok(&self.tau)
    }

    /// The torque-QP strategies' step, after the task-space state and N: M, r, the QP, τ.
    /// `q`, `v` are the controller's state, `kinematics` the model's (the full state's with
    /// mimic joints).
    fn torque_qp_step(
        &mut self,
        model: &Model,
        mut kinematics: StateKinematics<'_>,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], ControlError> {
        let strategy = self.strategy;
        let Some(qp) = self.torque_qp.as_mut() else {
            return Err(ControlError::TorqueQpNotConfigured {
                strategy: strategy.name(),
            });
        };
        if self.secondary.is_some() {
            return Err(ControlError::SecondaryWithTorqueQp {
                strategy: strategy.name(),
            });
        }
        strategy.validate().map_err(ResolveError::from)?;
        self.recursive = false;
        let reduced = self.mimic.is_some();
        kinematics.crba();
        let data = kinematics.data();
        let (inertia, nonlinear) = match self.mimic.as_mut() {
            Some(mimic) => {
                mimic
                    .reduction
                    .reduce_matrix(data.mass_matrix.as_ref(), mimic.mass.as_mut());
                (mimic.mass.as_ref(), &mimic.nle[..])
            }
            None => (data.mass_matrix.as_ref(), &data.nle[..]),
        };
        // the QP's positions are per DOF: a planar joint's coordinates (no position limits)
        // carry its posture error `difference(q_ref, q)` against a zero reference
        let (position, posture_reference) = if !reduced && model.has_multi_dof_joints() {
            rbd_core::difference(model, &self.posture_reference, q, &mut self.qp_delta);
            for (d, unit) in self.unit_position.iter().enumerate() {
                (self.qp_position[d], self.qp_reference[d]) = match unit {
                    Some(i) => (q[*i], self.posture_reference[*i]),
                    None => (self.qp_delta[d], 0.0),
                };
            }
            (&self.qp_position[..], &self.qp_reference[..])
        } else {
            (q, &self.posture_reference[..])
        };
        for ((r, c), b) in self
            .task_target
            .iter_mut()
            .zip(&self.command)
            .zip(&self.bias)
        {
            *r = c - b;
        }
        let method = match strategy {
            Strategy::TsidQp {
                task,
                posture,
                torque,
                kp,
                kd,
            } => QpMethod::Tsid(TsidWeights {
                task,
                posture,
                torque,
                kp,
                kd: kd.unwrap_or(2.0 * kp.sqrt()),
            }),
            _ => QpMethod::Stability,
        };
        let inputs = QpInputs {
            inertia,
            nonlinear,
            jacobian: self.jacobian.as_ref(),
            task_acceleration: &self.task_target,
            position,
            velocity: v,
            posture_reference,
        };
        let qdd = qp.solve(method, &inputs)?;
        let acceleration_norm = qdd.iter().map(|x| x * x).sum::<f64>().sqrt();
        self.tau.copy_from_slice(qp.torque());
        self.diagnostics = Some(Diagnostics {
            stability_index: qp.stability_index(),
            homogeneous_applied: qp.rank() < qp.dof(),
            acceleration_norm,
            rank: qp.rank(),
            inner_rank: None,
        });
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
        if self.strategy.is_torque_qp()
            && let Some(qp) = &self.torque_qp
        {
            return qp.acceleration();
        }
        if self.recursive {
            self.operator_resolver.acceleration()
        } else {
            self.resolver.acceleration()
        }
    }

    /// Whether the last evaluation took the recursive path (see [`ResolvePath`]).
    pub fn used_recursive_path(&self) -> bool {
        self.recursive
    }

    /// The strategy's diagnostics from the last evaluation.
    pub fn diagnostics(&self) -> Option<Diagnostics> {
        self.diagnostics
    }

    /// Adds (or, with `None`, removes) secondary objectives: from the next evaluation on, θ̈
    /// is the strategy's plus `(I − J⁺J)φ` (`rbd_resolve::null_space`),
    /// on either path. `objectives` must be built for this controller's model and task.
    pub fn set_secondary(&mut self, objectives: Option<SecondaryObjectives>) {
        self.secondary = objectives;
    }

    /// The objectives' costs at the last evaluation; `None` without objectives.
    pub fn secondary_costs(&self) -> Option<SecondaryCosts> {
        self.secondary.as_ref().map(SecondaryObjectives::costs)
    }

    /// The task this controller drives.
    pub fn task(&self) -> &Task {
        &self.task
    }
}
