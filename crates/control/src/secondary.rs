//! Secondary objectives of the controller (scenario key `secondary`): a joint acceleration
//!
//! ```text
//! φ = −k_l ∇H_limits(q) − k_p ∇H_posture(q) + k_m ∇w(q) − k_d q̇        (rad/s²)
//! ```
//!
//! that the controller adds to the strategy's θ̈ through the null space of the task Jacobian
//! (`rbd_resolve::null_space`): joint-limit avoidance and posture descend their costs
//! (`rbd_resolve::objectives`), manipulability ascends `w = √det(J Jᵀ)` of the task's frame
//! rows (`rbd_jacobian::ManipulabilityGradient`). The damping term `−k_d q̇` is needed: the
//! gradients alone act like springs on the self-motion, which then oscillates or drifts with
//! nothing to take its energy out (a pure null-space acceleration has no friction); projected,
//! it is `−k_d θ̇_h`, a viscous damper on the self-motion only.
//!
//! Each objective's cost at every control step is kept ([`SecondaryObjectives::costs`]) so a
//! run can report it; an objective with gain 0 is measured and exerts nothing.

use rbd_core::{Model, StateKinematics};
use rbd_jacobian::{JacobianError, ManipulabilityGradient, Task};
use rbd_resolve::objectives::{joint_limit_barrier, mid_range, posture};

/// Joint-limit avoidance (`secondary.joint_limits`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimitObjective {
    /// Gain k_l ≥ 0, 1/s²: the barrier pushes with `k_l d` rad/s², d (rad) the depth into the
    /// margin.
    pub gain: f64,
    /// Margin μ in (0, 0.5]: the barrier acts in this fraction of the range next to each
    /// limit. Default [`rbd_resolve::objectives::DEFAULT_LIMIT_MARGIN`].
    pub margin: f64,
}

/// The rest configuration of the posture objective.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum RestPosture {
    /// The scenario's start configuration q₀ (`"rest": "q0"`, default): hold the posture the
    /// run starts in, which the scenario author chose away from limits and singularities.
    #[default]
    Start,
    /// The mid-point of each joint's limits, q₀ for a joint without limits
    /// (`"rest": "mid-range"`): classic joint centering.
    MidRange,
    /// Given positions, rad (or m), one per joint (`"q"` or `"q_deg"`).
    Given(Vec<f64>),
}

/// Joint centering (`secondary.posture`).
#[derive(Clone, Debug, PartialEq)]
pub struct PostureObjective {
    /// Gain k_p ≥ 0, 1/s².
    pub gain: f64,
    /// Rest configuration.
    pub rest: RestPosture,
}

/// The `secondary` key: which objectives, their gains and the null-space damping.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SecondarySpec {
    /// Joint-limit avoidance, if asked.
    pub joint_limits: Option<JointLimitObjective>,
    /// Posture, if asked.
    pub posture: Option<PostureObjective>,
    /// Manipulability ascent gain k_m ≥ 0 (rad/s² per unit of ∇w), if asked.
    pub manipulability: Option<f64>,
    /// Null-space damping k_d ≥ 0, 1/s (default [`SecondarySpec::default_damping`]).
    pub damping: f64,
}

impl SecondarySpec {
    /// Default damping: `2√k`, k the largest of the joint-limit and posture gains (critical
    /// damping of a unit-inertia spring of stiffness k), and
    /// [`SecondarySpec::MANIPULABILITY_DAMPING`] when only manipulability is asked.
    pub fn default_damping(
        joint_limits: Option<&JointLimitObjective>,
        posture: Option<&PostureObjective>,
    ) -> f64 {
        let k = joint_limits
            .map(|o| o.gain)
            .into_iter()
            .chain(posture.map(|o| o.gain))
            .fold(0.0f64, f64::max);
        if k > 0.0 {
            2.0 * k.sqrt()
        } else {
            Self::MANIPULABILITY_DAMPING
        }
    }

    /// Default damping, 1/s, when no spring-like objective sets it: 4 1/s (a 0.25 s time
    /// constant on the self-motion, a few times slower than the task's K_v = 32 1/s).
    pub const MANIPULABILITY_DAMPING: f64 = 4.0;
}

/// The costs of the objectives at one instant (`null` for an objective not asked).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SecondaryCosts {
    /// Joint-limit barrier `½ Σ d²`, rad².
    pub joint_limits: Option<f64>,
    /// Posture `½ ‖q − q_rest‖²`, rad².
    pub posture: Option<f64>,
    /// Manipulability w of the task's frame rows (product of the rows' units).
    pub manipulability: Option<f64>,
}

/// The workspace of the objectives for one model and task; [`acceleration`](Self::acceleration)
/// allocates nothing.
pub struct SecondaryObjectives {
    spec: SecondarySpec,
    lower: Vec<f64>,
    upper: Vec<f64>,
    rest: Vec<f64>,
    manipulability: Option<ManipulabilityGradient>,
    gradient: Vec<f64>,
    phi: Vec<f64>,
    costs: SecondaryCosts,
}

/// Objectives that do not fit the model or the task; the message names the `secondary` key.
#[derive(Debug, thiserror::Error)]
pub enum SecondaryError {
    /// q has more entries than v (a floating base).
    #[error("`secondary`: the objectives need one position per DOF (nq = nv)")]
    FloatingBase,
    /// A gain is negative or not finite.
    #[error("`secondary.{key}`: expected a finite number ≥ 0, found {value}")]
    Gain {
        /// The key under `secondary`.
        key: &'static str,
        /// The value given.
        value: f64,
    },
    /// The joint-limit margin is outside (0, 0.5].
    #[error(
        "`secondary.joint_limits.margin`: expected a fraction of the range in (0, 0.5], found {0}"
    )]
    Margin(f64),
    /// A given rest posture has a value that is not finite.
    #[error("`secondary.posture.q`: every value must be finite")]
    RestNotFinite,
    /// A given rest posture has the wrong length.
    #[error("`secondary.posture.q`: expected one position per joint ({expected}), found {found}")]
    RestLength {
        /// Joints.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// Manipulability asked of a task with only pointing rows.
    #[error(
        "`secondary.manipulability`: the task has no position or orientation row (the pointing \
         rows are not part of w)"
    )]
    NoFrameRows,
    /// The manipulability gradient cannot be set up for the task.
    #[error("`secondary.manipulability`: {0}")]
    Manipulability(JacobianError),
}

impl SecondaryObjectives {
    /// The objectives of `spec` for `task` on `model`, `q0` (rad) filling the rest
    /// configuration of joints without limits. Errors name the `secondary` key at fault.
    pub fn new(
        model: &Model,
        task: &Task,
        spec: &SecondarySpec,
        q0: &[f64],
    ) -> Result<Self, SecondaryError> {
        let n = model.nv();
        if model.nq() != n {
            return Err(SecondaryError::FloatingBase);
        }
        // a spec built in code has not been through the scenario parser's checks
        let gains = [
            ("joint_limits.gain", spec.joint_limits.map(|o| o.gain)),
            ("posture.gain", spec.posture.as_ref().map(|o| o.gain)),
            ("manipulability", spec.manipulability),
            ("damping", Some(spec.damping)),
        ];
        for (key, gain) in gains {
            if let Some(g) = gain
                && !(g.is_finite() && g >= 0.0)
            {
                return Err(SecondaryError::Gain { key, value: g });
            }
        }
        if let Some(o) = spec.joint_limits
            && !(o.margin > 0.0 && o.margin <= 0.5)
        {
            return Err(SecondaryError::Margin(o.margin));
        }
        if let Some(PostureObjective {
            rest: RestPosture::Given(r),
            ..
        }) = &spec.posture
            && r.iter().any(|x| !x.is_finite())
        {
            return Err(SecondaryError::RestNotFinite);
        }
        let lower: Vec<f64> = model.joints().iter().map(|j| j.limits.lower).collect();
        let upper: Vec<f64> = model.joints().iter().map(|j| j.limits.upper).collect();
        let mut rest = vec![0.0; n];
        if let Some(p) = &spec.posture {
            match &p.rest {
                RestPosture::Given(r) if r.len() != n => {
                    return Err(SecondaryError::RestLength {
                        expected: n,
                        found: r.len(),
                    });
                }
                RestPosture::Given(r) => rest.copy_from_slice(r),
                RestPosture::Start => rest.copy_from_slice(q0),
                RestPosture::MidRange => mid_range(&lower, &upper, q0, &mut rest),
            }
        }
        let manipulability = match spec.manipulability {
            None => None,
            Some(_) if task.rows().is_empty() => {
                return Err(SecondaryError::NoFrameRows);
            }
            Some(_) => Some(
                ManipulabilityGradient::for_task(model, task)
                    .map_err(SecondaryError::Manipulability)?,
            ),
        };
        Ok(Self {
            spec: spec.clone(),
            lower,
            upper,
            rest,
            manipulability,
            gradient: vec![0.0; n],
            phi: vec![0.0; n],
            costs: SecondaryCosts::default(),
        })
    }

    /// The rest configuration of the posture objective, rad (zeros when it is not asked).
    pub fn rest(&self) -> &[f64] {
        &self.rest
    }

    /// φ at the state (q, q̇) (n, rad/s²), and the costs at q into
    /// [`costs`](Self::costs). The caller projects φ (it is handed out mutable for that).
    pub fn acceleration(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
    ) -> Result<&mut [f64], JacobianError> {
        self.evaluate(model, q, v, None)
    }

    /// [`acceleration`](Self::acceleration) at the state of `kinematics`, whose body
    /// placements the manipulability objective reads instead of a kinematics pass of its own
    /// (the same φ and costs, bit for bit).
    pub fn acceleration_at(
        &mut self,
        kinematics: &StateKinematics<'_>,
    ) -> Result<&mut [f64], JacobianError> {
        let (model, q, v) = (kinematics.model(), kinematics.q(), kinematics.v());
        self.evaluate(model, q, v, Some(kinematics))
    }

    /// φ at (q, q̇); the manipulability objective reads the placements of `kinematics` (of this
    /// state) or, with `None`, computes its own.
    fn evaluate(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        kinematics: Option<&StateKinematics<'_>>,
    ) -> Result<&mut [f64], JacobianError> {
        let kd = self.spec.damping;
        for (p, qd) in self.phi.iter_mut().zip(v) {
            *p = -kd * qd;
        }
        self.costs = SecondaryCosts::default();
        if let Some(o) = self.spec.joint_limits {
            let h = joint_limit_barrier(q, &self.lower, &self.upper, o.margin, &mut self.gradient);
            add_scaled(&mut self.phi, -o.gain, &self.gradient);
            self.costs.joint_limits = Some(h);
        }
        if let Some(o) = &self.spec.posture {
            let h = posture(q, &self.rest, &mut self.gradient);
            add_scaled(&mut self.phi, -o.gain, &self.gradient);
            self.costs.posture = Some(h);
        }
        if let (Some(k), Some(m)) = (self.spec.manipulability, self.manipulability.as_mut()) {
            let w = match kinematics {
                Some(kinematics) => m.compute_at(kinematics)?,
                None => m.compute(model, q)?,
            };
            add_scaled(&mut self.phi, k, m.gradient());
            self.costs.manipulability = Some(w);
        }
        Ok(&mut self.phi)
    }

    /// The costs at the q of the last [`acceleration`](Self::acceleration).
    pub fn costs(&self) -> SecondaryCosts {
        self.costs
    }
}

/// `y += a x`.
fn add_scaled(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}
