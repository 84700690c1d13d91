//! An orientation path: spherical linear interpolation (SLERP) from the start orientation
//! through goal orientations, one segment per goal with its own duration, each following the
//! minimum-jerk time law and at rest at every goal.
//!
//! Segment k turns `R_k` into `R_{k+1}` about the fixed world axis of `φ_k = log(R_{k+1} R_kᵀ)`
//! (the shortest rotation, angle < π): with σ(t) the minimum-jerk profile of the segment,
//!
//! `R_d(t) = exp(σ φ_k) R_k`,  `ω_d = σ̇ φ_k`,  `α_d = σ̈ φ_k`  (world axes),
//!
//! since `Ṙ_d R_dᵀ = σ̇ [φ_k]×` and φ_k is constant. This is SLERP `R_k exp(σ log(R_kᵀ R_{k+1}))`
//! written with the axis in world coordinates, the axes of the task's angular rows
//! (docs/conventions.md). The feed-forward is exact: ω_d is the derivative of R_d and α_d that
//! of ω_d. Rest at every goal makes ω_d and α_d continuous (zero) at the joins.

use nalgebra::{Matrix3, Rotation3, Vector3};
use rbd_jacobian::orientation_error;

use super::hermite::minimum_jerk;
use super::motion::OrientationSample;
use super::waypoints::segment_at;

/// Largest angle of one segment, rad: at π the shortest rotation has two opposite axes, and
/// just below it the path would flip under a rounding error of the goal.
pub const MAX_SEGMENT_ANGLE: f64 = std::f64::consts::PI - 1e-6;

/// SLERP segments start → `goals[0]` → `goals[1]` → …, segment k lasting `durations[k]` s.
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationPath {
    /// The start followed by the goals (`world_R_frame`).
    rotations: Vec<Matrix3<f64>>,
    /// φ_k = log(R_{k+1} R_kᵀ) of each segment, world axes, rad.
    turns: Vec<Vector3<f64>>,
    /// Start time of each segment, s, and the end time last.
    times: Vec<f64>,
}

/// A segment that turns by π or more ([`MAX_SEGMENT_ANGLE`]): its shortest rotation is not
/// unique. Holds the segment's index and angle (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfTurn {
    /// Segment index (0: from the start to the first goal).
    pub segment: usize,
    /// The rotation angle between its ends, rad.
    pub angle: f64,
}

impl OrientationPath {
    /// From the start rotation, the goal rotations and one positive duration (s) per goal.
    /// Refused when a segment turns by [`MAX_SEGMENT_ANGLE`] or more (add a goal half-way).
    pub fn new(
        start: Matrix3<f64>,
        goals: &[Matrix3<f64>],
        durations: &[f64],
    ) -> Result<Self, HalfTurn> {
        debug_assert_eq!(goals.len(), durations.len());
        let mut rotations = vec![start];
        rotations.extend_from_slice(goals);
        let mut turns = Vec::with_capacity(goals.len());
        for (segment, pair) in rotations.windows(2).enumerate() {
            let phi = orientation_error(&pair[1], &pair[0]);
            if phi.norm() >= MAX_SEGMENT_ANGLE {
                return Err(HalfTurn {
                    segment,
                    angle: phi.norm(),
                });
            }
            turns.push(phi);
        }
        let mut times = vec![0.0];
        for d in durations {
            times.push(times.last().unwrap() + d);
        }
        Ok(Self {
            rotations,
            turns,
            times,
        })
    }

    /// Duration of the whole path, s.
    pub fn duration(&self) -> f64 {
        *self.times.last().unwrap()
    }

    /// The rotation vector φ_k of each segment (world axes, rad).
    pub fn turns(&self) -> &[Vector3<f64>] {
        &self.turns
    }

    /// R_d, ω_d and α_d at time `t` (s); before 0 the start at rest, after the end the last
    /// goal at rest. Allocates nothing.
    pub fn sample(&self, t: f64, out: &mut OrientationSample) {
        let k = segment_at(&self.times, t);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let (s, ds, dds) = minimum_jerk(t - t0, t1 - t0);
        let phi = self.turns[k];
        out.rotation = Rotation3::new(phi * s).matrix() * self.rotations[k];
        out.angular_velocity = phi * ds;
        out.angular_acceleration = phi * dds;
    }
}
