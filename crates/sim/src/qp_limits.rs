//! The limits a torque QP (`stability-qp`, `tsid-qp`) enforces on a scenario's robot, and the
//! default maximum deceleration of each joint.

use rbd_control::torque_qp::QpLimits;
use rbd_control::viability::{JointBounds, is_viable};
use rbd_core::{Data, MimicReduction, Model, crba};
use rbd_resolve::Strategy;

use crate::coordinates::Coordinates;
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
    torque_qp_limits_on(model, None, q0, v0, max_deceleration, strategy)
}

/// [`torque_qp_limits`] on the state of a run: the model's (a planar joint's three
/// coordinates have no position, velocity or effort limit, and no q of their own), or, with
/// `mimic`, the reduced one (`q0`, `v0` one entry per independent joint, its limits and the
/// diagonal of the reduced inertia `Gᵀ M G`).
pub fn torque_qp_limits_on(
    model: &Model,
    mimic: Option<&MimicReduction>,
    q0: &[f64],
    v0: &[f64],
    max_deceleration: Option<&[f64]>,
    strategy: Strategy,
) -> Result<QpLimits, SetupError> {
    let mut data = Data::new(model);
    let mass = match mimic {
        Some(reduction) => reduction.clone().crba(model, &mut data, q0).clone(),
        None => crba(model, &mut data, q0).clone(),
    };
    let coordinates = Coordinates::new(model, mimic);
    let n = coordinates.nv();
    let mut effort = Vec::with_capacity(n);
    let mut joints = Vec::with_capacity(n);
    for (j, (limits, name)) in coordinates
        .limits()
        .iter()
        .zip(coordinates.v_names())
        .enumerate()
    {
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
        // a coordinate without position limits is viable wherever it is
        let q = coordinates.position_of(j).map_or(0.0, |i| q0[i]);
        let qd = v0[j];
        if !is_viable(q, qd, &bounds) {
            return Err(SetupError::NotViable {
                method: strategy.to_string(),
                joint: name.clone(),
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
