//! The limits a torque QP (`stability-qp`, `tsid-qp`) enforces on a scenario's robot, and the
//! default maximum deceleration of each joint.

use rbd_control::torque_qp::QpLimits;
use rbd_control::viability::{JointBounds, is_viable};
use rbd_core::{Data, JointLimits, Model, crba};
use rbd_resolve::Strategy;

use crate::error::SetupError;

/// Fraction of a joint's effort limit its default maximum deceleration uses: the rest is left to
/// gravity and the coupling of the other joints (a heuristic; see docs/methods.md).
pub const DEFAULT_DECELERATION_EFFORT_SHARE: f64 = 0.5;

/// The torque QPs' limits on the model, per DOF (`max_deceleration`: one per DOF, the
/// scenario's key of that name, or `None` for the default below): its joint's URDF effort, position and velocity limits,
/// and a maximum deceleration of [`DEFAULT_DECELERATION_EFFORT_SHARE`] × effort / M_jj(q₀) (the
/// acceleration half the effort gives the joint alone at the start; ∞ without an effort limit).
/// A start (`q0`, `v0`; a fixed-base model) outside the viable set is refused, naming the
/// joint. The controllers of `rbd-sim` and of Python build their torque QPs from it.
pub fn torque_qp_limits(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    max_deceleration: Option<&[f64]>,
    strategy: Strategy,
) -> Result<QpLimits, SetupError> {
    let mut data = Data::new(model);
    let mass = crba(model, &mut data, q0);
    let mut effort = Vec::with_capacity(model.nv());
    let mut joints = Vec::with_capacity(model.nv());
    for j in 0..model.nv() {
        let joint = &model.joints()[model.dof_body(j) - 1];
        // a joint of several coordinates (planar) has no scalar limits
        let limits = if joint.kind.nv() == 1 {
            joint.limits
        } else {
            JointLimits::NONE
        };
        let max_deceleration = if let Some(given) = max_deceleration {
            given[j]
        } else if limits.effort.is_finite() {
            DEFAULT_DECELERATION_EFFORT_SHARE * limits.effort / mass[(j, j)]
        } else {
            f64::INFINITY
        };
        let bounds = JointBounds {
            lower: limits.lower,
            upper: limits.upper,
            velocity: limits.velocity,
            max_deceleration,
        };
        let (q, qd) = (q0[j], v0[j]);
        if !is_viable(q, qd, &bounds) {
            return Err(SetupError::NotViable {
                method: strategy.to_string(),
                joint: joint.name.clone(),
                q,
                qd,
                lower: limits.lower,
                upper: limits.upper,
                max_deceleration,
            });
        }
        effort.push(limits.effort);
        joints.push(bounds);
    }
    Ok(QpLimits { effort, joints })
}
