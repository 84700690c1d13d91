//! Whether a desired path lies within the arm's reach: a path that leaves it makes every
//! method fail, which says nothing about the methods.
//!
//! 1. The bound: no point of the tip frame is farther from the first joint's origin than the
//!    sum of the distances between successive joint origins up the chain (fixed for a
//!    revolute joint; for a prismatic one its offset plus its longest travel), plus the tip's
//!    offset from the last joint. Distances are taken over the task's position rows only (a
//!    planar task leaves the other coordinate free). A point beyond the bound is unreachable.
//! 2. Near the bound (beyond [`IK_FRACTION`] of it) the bound is loose (joint offsets keep an
//!    arm from stretching straight), so damped least-squares IK follows the path point by
//!    point from q₀; a point it cannot bring within [`IK_TOLERANCE`] is unreachable.
//!
//! Joint limits are not part of this check: a run reports them (or stops at them) itself.

use faer::Mat;
use nalgebra::{DMatrix, DVector, Vector3};
use rbd_core::{Data, JointKind, Model, forward_kinematics, frame_placement};
use rbd_jacobian::{ReferenceFrame, frame_jacobian};

use crate::prepared::Prepared;

/// Points of the path checked, evenly spaced in time, the end included.
pub const PATH_POINTS: usize = 16;
/// Beyond this share of the bound, IK decides.
pub const IK_FRACTION: f64 = 0.8;
/// IK residual accepted as reaching a point, m.
pub const IK_TOLERANCE: f64 = 1e-3;
/// IK iterations per path point.
pub const IK_ITERATIONS: usize = 100;
/// Damping of the IK step, m.
const IK_DAMPING: f64 = 0.02;

/// The radius of the ball (about the first joint's origin) that holds every position of frame
/// `frame`, m, and its centre in world coordinates; `None` when a joint without finite
/// limits makes the reach unbounded.
pub fn reach_bound(model: &Model, frame: usize, q: &[f64]) -> Option<(f64, Vector3<f64>)> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let tip = frame_placement(model, &data, frame).translation;
    let mut body = model.frames()[frame].body;
    if body == 0 {
        return Some((0.0, tip));
    }
    let mut radius = (tip - data.placements[body].translation).norm();
    loop {
        let parent = model.parent(body);
        let here = data.placements[body].translation;
        // a planar joint (or a free flyer) travels without bound
        if !model.joint_kind(body).is_unit() {
            return None;
        }
        if model.joint_kind(body) == JointKind::Prismatic {
            let j = &model.joints()[body - 1];
            let travel = j.limits.lower.abs().max(j.limits.upper.abs());
            if !travel.is_finite() {
                return None;
            }
            // distance at q = 0 is the fixed offset; the joint adds at most its travel
            let q_here = q[model.idx_q(body)];
            let offset = (here - data.placements[parent].translation).norm() + q_here.abs();
            radius += offset + travel;
        } else if parent == 0 {
            // the first joint turns about its own origin: the ball's centre
            return Some((radius, here));
        } else {
            radius += (here - data.placements[parent].translation).norm();
        }
        if parent == 0 {
            return Some((radius, data.placements[0].translation));
        }
        body = parent;
    }
}

/// A point of the desired path beyond the arm's reach (the row's `unreachable` reason).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReachError {
    /// The point is farther from the first joint than the sum of the link lengths.
    #[error(
        "the path point {} m (t = {t:.3} s) is {distance:.3} m from the first joint, beyond \
         the arm's reach of {radius:.3} m (sum of link lengths)",
        format_point(point)
    )]
    BeyondRadius {
        /// The point, m, over the task's position rows.
        point: Vec<f64>,
        /// Its time on the path, s.
        t: f64,
        /// Its distance from the first joint, m.
        distance: f64,
        /// The arm's reach bound, m.
        radius: f64,
    },
    /// Inverse kinematics along the path stays away from the point.
    #[error(
        "the path point {} m (t = {t:.3} s) is beyond the arm's reach: IK stays {residual:.3} \
         m away",
        format_point(point)
    )]
    Ik {
        /// The point, m, over the task's position rows.
        point: Vec<f64>,
        /// Its time on the path, s.
        t: f64,
        /// The distance IK leaves, m.
        residual: f64,
    },
}

/// Checks a prepared scenario's desired path: `Err` names the first point beyond reach.
pub fn check(prepared: &Prepared) -> Result<(), ReachError> {
    let model = &prepared.model;
    let scenario = &prepared.scenario;
    let Some(frame) = model.frame_index(&scenario.tip_frame) else {
        return Ok(());
    };
    let rows: Vec<usize> = scenario
        .task
        .iter()
        .filter(|r| !r.is_angular())
        .map(|r| r.index())
        .collect();
    // the bound and the IK move every joint: a reduced start (mimic joints) is expanded, its
    // mimics then moved by IK as free joints (a looser check, never a stricter one)
    let q0 = match &prepared.mimic {
        Some(reduction) => {
            let mut full = vec![0.0; model.nq()];
            reduction.expand_configuration(&prepared.q0, &mut full);
            full
        }
        None => prepared.q0.clone(),
    };
    let Some((radius, centre)) = reach_bound(model, frame, &q0) else {
        return Ok(());
    };
    let trajectory = prepared.trajectory.as_ref();
    let dim = trajectory.dim();
    let (mut x, mut xd, mut xdd) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let duration = trajectory.duration();
    let mut points = Vec::with_capacity(PATH_POINTS);
    let mut loose = false;
    for k in 1..=PATH_POINTS {
        let t = duration * k as f64 / PATH_POINTS as f64;
        trajectory.sample(t, &mut x, &mut xd, &mut xdd);
        let distance = rows
            .iter()
            .zip(&x)
            .map(|(&r, xi)| (xi - centre[r]).powi(2))
            .sum::<f64>()
            .sqrt();
        if distance > radius {
            return Err(ReachError::BeyondRadius {
                point: x.clone(),
                t,
                distance,
                radius,
            });
        }
        loose |= distance > IK_FRACTION * radius;
        points.push((t, x.clone()));
    }
    if !loose {
        return Ok(());
    }
    // near the bound: follow the path with IK from q₀, each point from the last one's solution
    let mut q = q0;
    let mut data = Data::new(model);
    let mut jacobian = Mat::<f64>::zeros(6, model.nv());
    for (t, target) in points {
        let residual = solve_position(
            model,
            &mut data,
            frame,
            &rows,
            &target,
            &mut q,
            &mut jacobian,
        );
        if residual > IK_TOLERANCE {
            return Err(ReachError::Ik {
                point: target,
                t,
                residual,
            });
        }
    }
    Ok(())
}

fn format_point(x: &[f64]) -> String {
    let parts: Vec<String> = x.iter().map(|v| format!("{v:.3}")).collect();
    format!("({})", parts.join(", "))
}

/// Damped least squares on the position rows: q ← q + Jᵀ(JJᵀ + λ²I)⁻¹ e until ‖e‖ is within
/// tolerance or the iterations run out. Returns the last ‖e‖, m.
fn solve_position(
    model: &Model,
    data: &mut Data,
    frame: usize,
    rows: &[usize],
    target: &[f64],
    q: &mut [f64],
    jacobian: &mut Mat<f64>,
) -> f64 {
    let m = rows.len();
    let n = model.nv();
    let mut residual = f64::INFINITY;
    for _ in 0..IK_ITERATIONS {
        forward_kinematics(model, data, q);
        let p = frame_placement(model, data, frame).translation;
        let e = DVector::from_iterator(m, rows.iter().zip(target).map(|(&r, t)| t - p[r]));
        residual = e.norm();
        if residual <= IK_TOLERANCE * 0.1 || !residual.is_finite() {
            break;
        }
        if frame_jacobian(
            model,
            data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            jacobian.as_mut(),
        )
        .is_err()
        {
            break;
        }
        let j = DMatrix::from_fn(m, n, |i, c| jacobian[(rows[i], c)]);
        let jjt = &j * j.transpose() + DMatrix::identity(m, m) * IK_DAMPING * IK_DAMPING;
        let Some(chol) = jjt.cholesky() else { break };
        let dq = j.transpose() * chol.solve(&e);
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += d;
        }
    }
    residual
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planar3() -> Model {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/planar3.urdf");
        Model::from_urdf_file(path).unwrap()
    }

    #[test]
    fn the_bound_of_the_planar_arm_is_its_three_links() {
        let model = planar3();
        let frame = model.frame_index("tip").unwrap();
        // any posture: the bound does not depend on it
        for q in [[0.0, 0.0, 0.0], [3.1, -1.6, 0.4]] {
            let (radius, centre) = reach_bound(&model, frame, &q).unwrap();
            let mut data = Data::new(&model);
            forward_kinematics(&model, &mut data, &[0.0; 3]);
            let stretched = (frame_placement(&model, &data, frame).translation - centre).norm();
            assert!(
                (radius - stretched).abs() < 1e-12,
                "{radius} vs {stretched}"
            );
        }
    }
}
