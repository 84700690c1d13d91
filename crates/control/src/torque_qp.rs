//! Torque-level redundancy resolution as a quadratic program per control step, with the
//! joint limits as constraints: the paper's stability condition as a constraint
//! (`stability-qp`) and the weighted task-space inverse dynamics practitioners deploy
//! (`tsid-qp`, the formulation of TSID and PlaCo). Both solve for θ̈ (n) with
//! τ = M θ̈ + N, by the dual active-set method of [`rbd_dense::qp`].
//!
//! **stability-qp** (docs/methods.md): with P = I − J⁺J (undamped Moore–Penrose J⁺) and
//! θ̇_h = P q̇,
//!
//! ```text
//!     minimise ½ ‖θ̈ + M⁻¹N‖²   subject to   J θ̈ = r,   θ̇_hᵀ θ̈ ≤ 0,   limits.
//! ```
//!
//! Without the stability row and the limits its minimiser is Eq. 17's unweighted null-space
//! solution `J⁺r − P M⁻¹N`; with the row and no active limit it is
//! `θ̈_m + θ̈_h − max(0, θ̇_hᵀθ̈_h)/‖θ̇_h‖² θ̇_h` ([`stability_closed_form`]): where Eq. 20
//! switches the whole homogeneous term off, this removes only its destabilising component.
//!
//! **tsid-qp**: minimise `½ [w_t ‖Jθ̈ − r‖² + w_p ‖θ̈ − θ̈_post‖² + w_τ ‖τ‖²]` subject to the
//! limits, with the posture task `θ̈_post = k_p (q_ref − q) − k_d q̇`.
//!
//! **Limits** (both): `|τ| ≤ τ_max` and `lower ≤ θ̈ ≤ upper` from the viability bounds of
//! [`crate::viability`] (position, velocity and the maximum deceleration at the control
//! period). When the task and the limits cannot all hold (stability-qp), the limits win: the
//! task becomes a least-squares term of weight [`SLACK_WEIGHT`] (a slack s with `Jθ̈ − s = r`),
//! and the residual `‖Jθ̈ − r‖` is reported. When the limits alone cannot hold (gravity beyond
//! the effort limits, a state outside the viable set), the step falls back to the QP without
//! the limits and says so.
//!
//! Allocation-free after [`TorqueQp::new`].

use faer::{Mat, MatRef};
/// How a QP ended (rbd-dense's, re-exported for the outcome's readers).
pub use rbd_dense::qp::QpStatus;
use rbd_dense::qp::{DualActiveSet, QpProblem};
use rbd_resolve::Pinv;

use crate::viability::{JointBounds, acceleration_bounds};

/// Weight of the task slack when the task cannot be met within the limits (stability-qp): the
/// objective `½‖θ̈ + M⁻¹N‖² + ½ w ‖s‖²` makes the task a least-squares term 10⁸ times the
/// torque term, so the residual is that of the closest reachable task acceleration to about
/// 1e-8 relative.
pub const SLACK_WEIGHT: f64 = 1e8;

/// The parameters of `tsid-qp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TsidWeights {
    /// Weight w_t of the task term ‖Jθ̈ − r‖². Default 1.
    pub task: f64,
    /// Weight w_p of the posture term ‖θ̈ − θ̈_post‖². Default 1e-2.
    pub posture: f64,
    /// Weight w_τ of the torque term ‖τ‖². Default 1e-4.
    pub torque: f64,
    /// Posture stiffness k_p, 1/s². Default 10.
    pub kp: f64,
    /// Posture damping k_d, 1/s. Default 2√k_p (critically damped).
    pub kd: f64,
}

impl Default for TsidWeights {
    fn default() -> Self {
        Self {
            task: 1.0,
            posture: 1e-2,
            torque: 1e-4,
            kp: 10.0,
            kd: 2.0 * 10f64.sqrt(),
        }
    }
}

/// Which QP a [`TorqueQp`] solves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum QpMethod {
    /// `stability-qp`: the stability condition as a constraint.
    Stability,
    /// `tsid-qp`: the weighted task-space inverse dynamics.
    Tsid(TsidWeights),
}

/// Per joint: the effort limit (N·m or N, ∞ for none) and the bounds of its acceleration
/// interval ([`JointBounds`]).
#[derive(Clone, Debug, PartialEq)]
pub struct QpLimits {
    /// `|τᵢ| ≤ effort[i]`, N·m or N.
    pub effort: Vec<f64>,
    /// Position, velocity and maximum deceleration of each joint.
    pub joints: Vec<JointBounds>,
}

/// One control step's state and task: M (n × n), N (n), J (m × n), `r = ẍ_cmd − J̇q̇` (m),
/// q and q̇ (n), and the posture reference (n) of `tsid-qp`.
#[derive(Clone, Copy, Debug)]
pub struct QpInputs<'a> {
    /// Joint-space inertia M(q), full and symmetric.
    pub inertia: MatRef<'a, f64>,
    /// Nonlinear effects N(q, q̇).
    pub nonlinear: &'a [f64],
    /// Task Jacobian J.
    pub jacobian: MatRef<'a, f64>,
    /// `r = ẍ_cmd − J̇q̇`, the task acceleration the joints must produce.
    pub task_acceleration: &'a [f64],
    /// Joint positions q.
    pub position: &'a [f64],
    /// Joint velocities q̇.
    pub velocity: &'a [f64],
    /// `q_ref` of the posture task (tsid-qp; ignored by stability-qp).
    pub posture_reference: &'a [f64],
}

/// How one step's QP ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpOutcome {
    /// The status of the QP whose solution was used.
    pub status: QpStatus,
    /// Whether the task had to become a least-squares term (stability-qp: the task and the
    /// limits could not all hold).
    pub task_relaxed: bool,
    /// Whether the limits had to be dropped (they could not hold even without the task).
    pub limits_dropped: bool,
    /// Whether every joint's state was viable (inside its limits and able to stop before them).
    pub viable: bool,
    /// `‖J θ̈ − r‖`, m/s² or rad/s².
    pub task_residual: f64,
    /// Whether the stability row `θ̇_hᵀθ̈ ≤ 0` is active at the solution (stability-qp).
    pub active_stability: bool,
    /// Number of active torque-limit rows.
    pub active_torque: usize,
    /// Number of active acceleration-bound rows.
    pub active_acceleration: usize,
    /// Constraint additions and removals of the solve(s).
    pub iterations: usize,
}

/// The QP of one control step and its buffers, for n joints and an m-row task.
pub struct TorqueQp {
    n: usize,
    m: usize,
    period: f64,
    limits: QpLimits,
    /// stability-qp: the task as equalities, the inequalities.
    exact: DualActiveSet,
    /// tsid-qp: no equalities, the inequalities.
    weighted: DualActiveSet,
    /// stability-qp with the task relaxed (variables θ̈ and the slack s).
    relaxed: DualActiveSet,
    /// stability-qp without inequalities.
    free_exact: DualActiveSet,
    /// tsid-qp without inequalities.
    free_weighted: DualActiveSet,
    pinv: Pinv,
    cholesky: Mat<f64>,
    hessian: Mat<f64>,
    gradient: Vec<f64>,
    eq_matrix: Mat<f64>,
    ineq_matrix: Mat<f64>,
    ineq_rhs: Vec<f64>,
    /// The task's right-hand side r of the last solve (m).
    task_rhs: Vec<f64>,
    /// Whether the last solve was stability-qp's.
    stability: bool,
    relaxed_hessian: Mat<f64>,
    relaxed_gradient: Vec<f64>,
    relaxed_eq: Mat<f64>,
    relaxed_ineq: Mat<f64>,
    minv_n: Vec<f64>,
    homogeneous_velocity: Vec<f64>,
    acceleration: Vec<f64>,
    torque: Vec<f64>,
    rank: usize,
    outcome: QpOutcome,
    /// Which QP gave the last step's θ̈ (for its multipliers).
    used: Used,
}

/// The QP whose solution a step used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Used {
    Exact,
    Weighted,
    Relaxed,
    Free,
}

/// Rows of the inequality block: the stability row, then `τ ≤ τ_max` and `−τ ≤ τ_max` (n
/// each), then `θ̈ ≤ upper` and `−θ̈ ≤ −lower` (n each).
fn inequality_rows(n: usize) -> usize {
    1 + 4 * n
}

impl TorqueQp {
    /// A QP for `n` joints with `limits`, an `m`-row task and the control period `period` (s).
    ///
    /// # Panics
    ///
    /// If `limits` does not have n entries or `period` is not positive and finite.
    pub fn new(n: usize, m: usize, limits: QpLimits, period: f64) -> Self {
        assert!(
            limits.effort.len() == n && limits.joints.len() == n,
            "TorqueQp::new: limits for {} and {} joints, expected {n}",
            limits.effort.len(),
            limits.joints.len()
        );
        assert!(
            period > 0.0 && period.is_finite(),
            "TorqueQp::new: the control period must be positive, got {period}"
        );
        let mi = inequality_rows(n);
        Self {
            n,
            m,
            period,
            limits,
            exact: DualActiveSet::new(n, m, mi),
            weighted: DualActiveSet::new(n, 0, mi),
            relaxed: DualActiveSet::new(n + m, m, mi),
            free_exact: DualActiveSet::new(n, m, 0),
            free_weighted: DualActiveSet::new(n, 0, 0),
            pinv: Pinv::new(m, n),
            cholesky: Mat::zeros(n, n),
            hessian: Mat::zeros(n, n),
            gradient: vec![0.0; n],
            eq_matrix: Mat::zeros(m, n),
            ineq_matrix: Mat::zeros(mi, n),
            ineq_rhs: vec![0.0; mi],
            task_rhs: vec![0.0; m],
            stability: true,
            relaxed_hessian: Mat::zeros(n + m, n + m),
            relaxed_gradient: vec![0.0; n + m],
            relaxed_eq: Mat::zeros(m, n + m),
            relaxed_ineq: Mat::zeros(mi, n + m),
            minv_n: vec![0.0; n],
            homogeneous_velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            torque: vec![0.0; n],
            rank: m,
            used: Used::Exact,
            outcome: QpOutcome {
                status: QpStatus::Solved,
                task_relaxed: false,
                limits_dropped: false,
                viable: true,
                task_residual: 0.0,
                active_stability: false,
                active_torque: 0,
                active_acceleration: 0,
                iterations: 0,
            },
        }
    }

    /// The QP the last [`solve`](Self::solve) posed first, before any relaxation: for
    /// stability-qp `minimise ½‖θ̈‖² + (M⁻¹N)ᵀθ̈` with the task `Jθ̈ = r` as equalities, for
    /// tsid-qp its weighted objective without equalities; the inequality rows of both (the
    /// stability row — `0 ≤ ∞` for tsid-qp — then `±Mθ̈ ≤ τ_max ∓ N`, then the acceleration
    /// bounds; a row without a limit has an infinite bound). Variables θ̈ in rad/s² (m/s²).
    /// For handing the same problem to another solver (the comparison with Clarabel).
    pub fn problem(&self) -> QpProblem<'_> {
        let p = if self.stability { self.m } else { 0 };
        QpProblem {
            hessian: self.hessian.as_ref(),
            gradient: &self.gradient,
            eq_matrix: self.eq_matrix.as_ref().subrows(0, p),
            eq_rhs: &self.task_rhs[..p],
            ineq_matrix: self.ineq_matrix.as_ref(),
            ineq_rhs: &self.ineq_rhs,
        }
    }

    /// The limits the QP enforces.
    pub fn limits(&self) -> &QpLimits {
        &self.limits
    }

    /// θ̈ of the last step (n), rad/s².
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }

    /// τ = M θ̈ + N of the last step (n), N·m.
    pub fn torque(&self) -> &[f64] {
        &self.torque
    }

    /// How the last step's QP ended.
    pub fn outcome(&self) -> QpOutcome {
        self.outcome
    }

    /// The Lagrange multipliers of the last step's QP when it kept the task and the limits:
    /// (λ of the task rows, m; μ ≥ 0 of the inequality rows: the stability row, `Mθ̈ ≤ τ_max − N`
    /// and `−Mθ̈ ≤ τ_max + N` (n each), `θ̈ ≤ upper` and `−θ̈ ≤ −lower` (n each)), in the
    /// convention `Hθ̈ + g + Jᵀλ + Cᵀμ = 0` with `½θ̈ᵀHθ̈ + gᵀθ̈` the objective (stability-qp:
    /// H = I, g = M⁻¹N; tsid-qp: no task rows, the objective of the module docs). `None` when
    /// the step relaxed the task or dropped the limits.
    pub fn multipliers(&self) -> Option<(&[f64], &[f64])> {
        match self.used {
            Used::Exact if self.outcome.status == QpStatus::Solved => {
                Some((self.exact.eq_multipliers(), self.exact.ineq_multipliers()))
            }
            Used::Weighted if self.outcome.status == QpStatus::Solved => {
                Some((&[], self.weighted.ineq_multipliers()))
            }
            _ => None,
        }
    }

    /// Joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The rank of J found by the last step's SVD.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The paper's stability index `θ̇_h·θ̈_h` (Eq. 16) of the unweighted homogeneous term
    /// `θ̈_h = −P M⁻¹N` at the last step, rad²/s³, whatever the method (as the resolvers'
    /// diagnostics): positive where Eq. 20 would switch the term off and stability-qp's row is
    /// active.
    pub fn stability_index(&self) -> f64 {
        // θ̇_h = P q̇ lies in the null space, and P is symmetric and idempotent
        -self
            .homogeneous_velocity
            .iter()
            .zip(&self.minv_n)
            .map(|(a, b)| a * b)
            .sum::<f64>()
    }

    /// Solves one control step's QP; returns θ̈ (n). Allocates nothing.
    ///
    /// # Errors
    ///
    /// [`TorqueQpError::NotPositiveDefinite`] when M (or the tsid Hessian) is not positive
    /// definite, [`TorqueQpError::Singular`] when the task Jacobian's SVD fails.
    pub fn solve(
        &mut self,
        method: QpMethod,
        inputs: &QpInputs<'_>,
    ) -> Result<&[f64], TorqueQpError> {
        let (n, m) = (self.n, self.m);
        debug_assert_eq!(inputs.inertia.nrows(), n);
        debug_assert_eq!(inputs.jacobian.nrows(), m);
        rbd_dense::cholesky::factor(inputs.inertia, &mut self.cholesky)
            .map_err(|_| TorqueQpError::NotPositiveDefinite)?;
        self.minv_n.copy_from_slice(inputs.nonlinear);
        rbd_dense::cholesky::solve_in_place(&self.cholesky, &mut self.minv_n);
        self.eq_matrix.copy_from(inputs.jacobian);
        self.task_rhs.copy_from_slice(inputs.task_acceleration);
        let viable = self.fill_inequalities(method, inputs)?;
        match method {
            QpMethod::Stability => {
                self.hessian.fill(0.0);
                for i in 0..n {
                    self.hessian[(i, i)] = 1.0;
                }
                self.gradient.copy_from_slice(&self.minv_n);
            }
            QpMethod::Tsid(weights) => self.tsid_objective(&weights, inputs),
        }
        let eq_rhs = inputs.task_acceleration;
        let stability = matches!(method, QpMethod::Stability);
        self.stability = stability;
        let solver = if stability {
            &mut self.exact
        } else {
            &mut self.weighted
        };
        let status = solver.solve(&QpProblem {
            hessian: self.hessian.as_ref(),
            gradient: &self.gradient,
            eq_matrix: self
                .eq_matrix
                .as_ref()
                .subrows(0, if stability { m } else { 0 }),
            eq_rhs: if stability { eq_rhs } else { &[] },
            ineq_matrix: self.ineq_matrix.as_ref(),
            ineq_rhs: &self.ineq_rhs,
        });
        let mut outcome = QpOutcome {
            status,
            task_relaxed: false,
            limits_dropped: false,
            viable,
            task_residual: 0.0,
            active_stability: false,
            active_torque: 0,
            active_acceleration: 0,
            iterations: solver.iterations(),
        };
        let solved = status == QpStatus::Solved;
        if solved {
            self.acceleration.copy_from_slice(solver.solution());
            count_active(&mut outcome, solver.active_inequalities(), n);
        }
        self.used = if stability {
            Used::Exact
        } else {
            Used::Weighted
        };
        if !solved && stability {
            outcome.task_relaxed = true;
            let status = self.solve_relaxed(eq_rhs);
            self.used = Used::Relaxed;
            outcome.status = status;
            outcome.iterations += self.relaxed.iterations();
            if status == QpStatus::Solved {
                self.acceleration
                    .copy_from_slice(&self.relaxed.solution()[..n]);
                count_active(&mut outcome, self.relaxed.active_inequalities(), n);
            }
        }
        if outcome.status != QpStatus::Solved {
            // the limits cannot hold: the QP without them (the stability row dropped too)
            outcome.limits_dropped = true;
            let solver = if stability {
                &mut self.free_exact
            } else {
                &mut self.free_weighted
            };
            outcome.status = solver.solve(&QpProblem {
                hessian: self.hessian.as_ref(),
                gradient: &self.gradient,
                eq_matrix: self
                    .eq_matrix
                    .as_ref()
                    .subrows(0, if stability { m } else { 0 }),
                eq_rhs: if stability { eq_rhs } else { &[] },
                ineq_matrix: self.ineq_matrix.as_ref().subrows(0, 0),
                ineq_rhs: &[],
            });
            outcome.iterations += solver.iterations();
            self.acceleration.copy_from_slice(solver.solution());
            self.used = Used::Free;
        }
        // τ = M θ̈ + N and the task residual
        for i in 0..n {
            let mut t = inputs.nonlinear[i];
            for k in 0..n {
                t += inputs.inertia[(i, k)] * self.acceleration[k];
            }
            self.torque[i] = t;
        }
        let mut residual = 0.0;
        for (row, target) in eq_rhs.iter().enumerate().take(m) {
            let mut x = -target;
            for k in 0..n {
                x += inputs.jacobian[(row, k)] * self.acceleration[k];
            }
            residual += x * x;
        }
        outcome.task_residual = residual.sqrt();
        self.outcome = outcome;
        Ok(&self.acceleration)
    }

    /// The inequality rows: the stability row `θ̇_hᵀ θ̈ ≤ 0` (stability-qp; `0 ≤ ∞` for
    /// tsid-qp), `±M θ̈ ≤ τ_max ∓ N`, and the acceleration bounds. Returns whether every joint
    /// was viable.
    fn fill_inequalities(
        &mut self,
        method: QpMethod,
        inputs: &QpInputs<'_>,
    ) -> Result<bool, TorqueQpError> {
        let n = self.n;
        // θ̇_h = P q̇: the stability row of stability-qp, and the paper's index for both
        self.rank = self
            .pinv
            .factor(inputs.jacobian)
            .map_err(|_| TorqueQpError::Singular)?;
        self.homogeneous_velocity.copy_from_slice(inputs.velocity);
        self.pinv
            .project_null_in_place(&mut self.homogeneous_velocity);
        if matches!(method, QpMethod::Stability) {
            for k in 0..n {
                self.ineq_matrix[(0, k)] = self.homogeneous_velocity[k];
            }
            self.ineq_rhs[0] = 0.0;
        } else {
            for k in 0..n {
                self.ineq_matrix[(0, k)] = 0.0;
            }
            self.ineq_rhs[0] = f64::INFINITY;
        }
        for i in 0..n {
            for k in 0..n {
                let m_ik = inputs.inertia[(i, k)];
                self.ineq_matrix[(1 + i, k)] = m_ik;
                self.ineq_matrix[(1 + n + i, k)] = -m_ik;
            }
            let effort = self.limits.effort[i];
            self.ineq_rhs[1 + i] = effort - inputs.nonlinear[i];
            self.ineq_rhs[1 + n + i] = effort + inputs.nonlinear[i];
        }
        let mut viable = true;
        for i in 0..n {
            let bounds = acceleration_bounds(
                inputs.position[i],
                inputs.velocity[i],
                &self.limits.joints[i],
                self.period,
            );
            viable &= bounds.viable;
            for k in 0..n {
                let e = if k == i { 1.0 } else { 0.0 };
                self.ineq_matrix[(1 + 2 * n + i, k)] = e;
                self.ineq_matrix[(1 + 3 * n + i, k)] = -e;
            }
            self.ineq_rhs[1 + 2 * n + i] = bounds.upper;
            self.ineq_rhs[1 + 3 * n + i] = -bounds.lower;
        }
        Ok(viable)
    }

    /// `H = w_t JᵀJ + w_p I + w_τ MᵀM`, `g = −w_t Jᵀr − w_p θ̈_post + w_τ MᵀN`.
    fn tsid_objective(&mut self, w: &TsidWeights, inputs: &QpInputs<'_>) {
        let (n, m) = (self.n, self.m);
        let (j, mass, r) = (inputs.jacobian, inputs.inertia, inputs.task_acceleration);
        for a in 0..n {
            for b in 0..n {
                let mut jtj = 0.0;
                for k in 0..m {
                    jtj += j[(k, a)] * j[(k, b)];
                }
                let mut mtm = 0.0;
                for k in 0..n {
                    mtm += mass[(k, a)] * mass[(k, b)];
                }
                let identity = if a == b { w.posture } else { 0.0 };
                self.hessian[(a, b)] = w.task * jtj + identity + w.torque * mtm;
            }
            let posture = w.kp * (inputs.posture_reference[a] - inputs.position[a])
                - w.kd * inputs.velocity[a];
            let mut jtr = 0.0;
            for k in 0..m {
                jtr += j[(k, a)] * r[k];
            }
            let mut mtn = 0.0;
            for k in 0..n {
                mtn += mass[(k, a)] * inputs.nonlinear[k];
            }
            self.gradient[a] = -w.task * jtr - w.posture * posture + w.torque * mtn;
        }
    }

    /// stability-qp with the task as a least-squares term: variables (θ̈, s), `Jθ̈ − s = r`,
    /// objective `½‖θ̈ + M⁻¹N‖² + ½ w‖s‖²`, the same inequalities on θ̈.
    fn solve_relaxed(&mut self, r: &[f64]) -> QpStatus {
        let (n, m) = (self.n, self.m);
        self.relaxed_hessian.fill(0.0);
        for i in 0..n {
            self.relaxed_hessian[(i, i)] = 1.0;
        }
        for i in n..n + m {
            self.relaxed_hessian[(i, i)] = SLACK_WEIGHT;
        }
        self.relaxed_gradient[..n].copy_from_slice(&self.minv_n);
        self.relaxed_gradient[n..].fill(0.0);
        for row in 0..m {
            for k in 0..n {
                self.relaxed_eq[(row, k)] = self.eq_matrix[(row, k)];
            }
            for k in 0..m {
                self.relaxed_eq[(row, n + k)] = if k == row { -1.0 } else { 0.0 };
            }
        }
        for row in 0..self.ineq_matrix.nrows() {
            for k in 0..n {
                self.relaxed_ineq[(row, k)] = self.ineq_matrix[(row, k)];
            }
        }
        self.relaxed.solve(&QpProblem {
            hessian: self.relaxed_hessian.as_ref(),
            gradient: &self.relaxed_gradient,
            eq_matrix: self.relaxed_eq.as_ref(),
            eq_rhs: r,
            ineq_matrix: self.relaxed_ineq.as_ref(),
            ineq_rhs: &self.ineq_rhs,
        })
    }
}

/// Sorts the active inequality rows into the stability row, torque rows and acceleration rows.
fn count_active(outcome: &mut QpOutcome, active: impl Iterator<Item = usize>, n: usize) {
    for row in active {
        match row {
            0 => outcome.active_stability = true,
            r if r <= 2 * n => outcome.active_torque += 1,
            _ => outcome.active_acceleration += 1,
        }
    }
}

/// Why a QP step could not be set up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TorqueQpError {
    /// M (or the tsid-qp Hessian) is not symmetric positive definite.
    #[error("the joint-space inertia matrix is not positive definite")]
    NotPositiveDefinite,
    /// The SVD of the task Jacobian did not converge.
    #[error("the SVD of the task Jacobian failed")]
    Singular,
}

/// The closed form of stability-qp without limits (n): `θ̈_m + θ̈_h − max(0, θ̇_hᵀθ̈_h)/‖θ̇_h‖²
/// θ̇_h` with `θ̈_m = J⁺r`, `θ̈_h = −P M⁻¹N`, `θ̇_h = P q̇` — the reference the tests compare
/// the QP against. Allocates (a test helper, not a control path).
pub fn stability_closed_form(
    inertia: MatRef<'_, f64>,
    nonlinear: &[f64],
    jacobian: MatRef<'_, f64>,
    r: &[f64],
    velocity: &[f64],
) -> Vec<f64> {
    let (m, n) = (jacobian.nrows(), jacobian.ncols());
    let mut pinv = Pinv::new(m, n);
    pinv.factor(jacobian).expect("SVD converges");
    let mut particular = vec![0.0; n];
    pinv.apply(r, &mut particular);
    let mut chol = Mat::zeros(n, n);
    rbd_dense::cholesky::factor(inertia, &mut chol).expect("M positive definite");
    let mut homogeneous = nonlinear.to_vec();
    rbd_dense::cholesky::solve_in_place(&chol, &mut homogeneous);
    pinv.project_null_in_place(&mut homogeneous);
    homogeneous.iter_mut().for_each(|x| *x = -*x);
    let mut hv = velocity.to_vec();
    pinv.project_null_in_place(&mut hv);
    let index: f64 = hv.iter().zip(&homogeneous).map(|(a, b)| a * b).sum();
    let norm2: f64 = hv.iter().map(|a| a * a).sum();
    let correction = if index > 0.0 && norm2 > 0.0 {
        index / norm2
    } else {
        0.0
    };
    (0..n)
        .map(|k| particular[k] + homogeneous[k] - correction * hv[k])
        .collect()
}
