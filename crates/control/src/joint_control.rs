//! Joint-space goals: a desired joint motion q_d(t) through goal configurations (minimum-jerk
//! segments, [`Waypoints`] in joint space) tracked by computed torque,
//!
//! `θ̈ = q̈_d + K_v (q̇_d − q̇) + K_p (q_d − q)`,  `τ = M θ̈ + N = RNEA(q, q̇, θ̈)`,
//!
//! so that each joint's error obeys `ë + K_v ė + K_p e = 0` on the model. Every joint is
//! driven: there is no task and no redundancy, hence nothing for a redundancy-resolution
//! strategy to resolve, and none is involved. τ comes from one RNEA pass (O(n), the identity
//! RNEA = M a + N), allocation-free.
//!
//! A goal outside a joint's position limits is refused, not warned about: the law tracks q_d,
//! so it would drive the joint past the limit on purpose. Checking the goals suffices, since a
//! minimum-jerk segment moves every joint monotonically from one goal to the next
//! (σ ∈ [0, 1] is monotone), so the path stays inside the box the goals span. A floating
//! base (q holds the base quaternion, nq ≠ nv) is refused: the path interpolates q linearly.

use rbd_core::{Data, Force, Model, rnea, rnea_with_forces};

use crate::trajectory::{Trajectory, Waypoints};

/// A joint-space goal that does not fit the model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JointGoalError {
    /// The model has a floating base (nq ≠ nv).
    #[error(
        "joint-space goals drive fixed-base arms: this model has a floating base (nq = {nq}, nv = {nv}), whose quaternion a joint path cannot interpolate linearly"
    )]
    FloatingBase {
        /// `model.nq()`.
        nq: usize,
        /// `model.nv()`.
        nv: usize,
    },
    /// A vector of the wrong length.
    #[error("{what}: expected {expected} values (one per joint), found {found}")]
    Length {
        /// Which vector (`goal`, `points[1]`, `gains.kp`).
        what: String,
        /// `model.nv()`.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A value that is not finite (or a gain or duration out of range).
    #[error("{what}: {why}")]
    Value {
        /// Which input.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// A goal outside a joint's position limits.
    #[error(
        "{what}: {value} is outside the limits [{lower}, {upper}] of joint '{joint}' (index {index})"
    )]
    OutsideLimits {
        /// Which goal.
        what: String,
        /// Joint name.
        joint: String,
        /// Joint index.
        index: usize,
        /// The goal's value, rad or m.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
}

/// The joint path from `q0` through `goals` (rad or m, joint order), segment k lasting
/// `durations[k]` s: minimum-jerk segments at rest at every goal. `what` names the goals in
/// errors (`goals[k]` is called `{what}[k]`). Refused: a floating base, a goal of the wrong
/// length, non-finite or outside the position limits, a duration that is not positive, a count
/// of durations that is not the goals'.
pub fn joint_path(
    model: &Model,
    q0: &[f64],
    goals: &[Vec<f64>],
    durations: &[f64],
    what: &str,
) -> Result<Waypoints, JointGoalError> {
    let n = fixed_base_dof(model)?;
    check_length("q0", q0, n)?;
    if goals.is_empty() || goals.len() != durations.len() {
        return Err(JointGoalError::Value {
            what: what.to_owned(),
            why: format!(
                "expected at least one goal and one duration per goal ({} goals, {} durations)",
                goals.len(),
                durations.len()
            ),
        });
    }
    for (k, d) in durations.iter().enumerate() {
        if !(d.is_finite() && *d > 0.0) {
            return Err(JointGoalError::Value {
                what: format!("durations[{k}]"),
                why: format!("a segment must last a positive time (s), found {d}"),
            });
        }
    }
    for (k, goal) in goals.iter().enumerate() {
        let name = format!("{what}[{k}]");
        check_length(&name, goal, n)?;
        for (j, (joint, &value)) in model.joints().iter().zip(goal).enumerate() {
            if !value.is_finite() {
                return Err(JointGoalError::Value {
                    what: name,
                    why: format!("joint '{}' has the non-finite value {value}", joint.name),
                });
            }
            if !joint.limits.contains(value) {
                return Err(JointGoalError::OutsideLimits {
                    what: name,
                    joint: joint.name.clone(),
                    index: j,
                    value,
                    lower: joint.limits.lower,
                    upper: joint.limits.upper,
                });
            }
        }
    }
    Ok(Waypoints::new(q0.to_vec(), goals.to_vec(), durations))
}

/// Computed-torque control of every joint along a joint path.
#[derive(Clone, Debug)]
pub struct JointComputedTorque {
    kp: Vec<f64>,
    kv: Vec<f64>,
    desired: [Vec<f64>; 3],
    error: Vec<f64>,
    acceleration: Vec<f64>,
    /// τ of the last evaluation, for [`crate::Controller`] (whose torque borrows the controller).
    tau: Vec<f64>,
    /// The known external forces (one per joint, joint frames), used when `forces_known`.
    fext: Vec<Force>,
    forces_known: bool,
}

impl JointComputedTorque {
    /// A controller for `model` with gains per joint (`kp` in 1/s², `kv` in 1/s, ≥ 0).
    /// Refused: a floating base, gains of the wrong length or not finite and ≥ 0.
    pub fn new(model: &Model, kp: Vec<f64>, kv: Vec<f64>) -> Result<Self, JointGoalError> {
        let n = fixed_base_dof(model)?;
        for (what, gains) in [("gains.kp", &kp), ("gains.kv", &kv)] {
            check_length(what, gains, n)?;
            if gains.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err(JointGoalError::Value {
                    what: what.to_owned(),
                    why: "gains must be finite and ≥ 0".into(),
                });
            }
        }
        Ok(Self {
            kp,
            kv,
            desired: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            error: vec![0.0; n],
            acceleration: vec![0.0; n],
            tau: vec![0.0; n],
            fext: vec![Force::ZERO; model.joints().len()],
            forces_known: false,
        })
    }

    /// The external forces the law compensates from now on: `Some(fext)`, one per joint of
    /// `model.joints()` in its URDF joint frame (as [`rbd_core::rnea_with_forces`]), makes
    /// `τ = M θ̈ + N − Σ Jᵀ f`, so that the forces do not disturb the tracking; `None` forgets
    /// them. Allocates nothing. Panics if `fext` has not one force per joint.
    pub fn set_external_forces(&mut self, fext: Option<&[Force]>) {
        set_known_forces(&mut self.fext, &mut self.forces_known, fext);
    }

    /// Joint torques (N·m or N) at time `t` (s) and state (`q`, `v`) for the joint path
    /// `trajectory` (one coordinate per joint). Leaves in `data` the RNEA pass of this state.
    /// Allocates nothing.
    pub fn torque<'d>(
        &mut self,
        model: &Model,
        data: &'d mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> &'d [f64] {
        let [qd, vd, ad] = &mut self.desired;
        trajectory.sample(t, qd, vd, ad);
        for j in 0..q.len() {
            self.error[j] = qd[j] - q[j];
            self.acceleration[j] = ad[j] + self.kv[j] * (vd[j] - v[j]) + self.kp[j] * self.error[j];
        }
        // τ = M θ̈ + N in one pass (less the generalised known external forces)
        if self.forces_known {
            return rnea_with_forces(model, data, q, v, &self.acceleration, &self.fext);
        }
        rnea(model, data, q, v, &self.acceleration)
    }

    /// [`Self::torque`], with τ copied into the controller (what [`crate::Controller`]
    /// returns). Allocates nothing.
    pub fn torque_held(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> &[f64] {
        let tau = self.torque(model, data, trajectory, t, q, v);
        self.tau.copy_from_slice(tau);
        &self.tau
    }

    /// `q_d − q` of the last evaluation (rad or m, joint order).
    pub fn error(&self) -> &[f64] {
        &self.error
    }

    /// The commanded θ̈ of the last evaluation.
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }

    /// q_d, q̇_d, q̈_d of the last evaluation.
    pub fn desired(&self) -> &[Vec<f64>; 3] {
        &self.desired
    }
}

/// Copies `fext` into a controller's buffer of known forces (or forgets them with `None`).
pub(crate) fn set_known_forces(buffer: &mut [Force], known: &mut bool, fext: Option<&[Force]>) {
    match fext {
        Some(fext) => {
            assert_eq!(
                fext.len(),
                buffer.len(),
                "set_external_forces: expected one force per joint ({}), found {}",
                buffer.len(),
                fext.len()
            );
            buffer.copy_from_slice(fext);
            *known = true;
        }
        None => *known = false,
    }
}

/// nv of a fixed-base model; a floating base refused.
fn fixed_base_dof(model: &Model) -> Result<usize, JointGoalError> {
    if model.has_floating_base() || model.nq() != model.nv() {
        return Err(JointGoalError::FloatingBase {
            nq: model.nq(),
            nv: model.nv(),
        });
    }
    Ok(model.nv())
}

fn check_length(what: &str, values: &[f64], n: usize) -> Result<(), JointGoalError> {
    if values.len() == n {
        Ok(())
    } else {
        Err(JointGoalError::Length {
            what: what.to_owned(),
            expected: n,
            found: values.len(),
        })
    }
}
