//! Joint limits in a run: what a run does when the arm leaves its URDF position, velocity or
//! effort limits.

use serde::{Deserialize, Serialize};

use crate::coordinates::Coordinates;
use crate::plant::Plant;

/// What a run does when it leaves the joint position, velocity or effort limits of the URDF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointLimitPolicy {
    /// Do not check.
    Ignore,
    /// Count the steps outside the limits, by kind, and report the first time (default).
    Report,
    /// Stop the run at the first step outside a limit (status `limit-reached`).
    Stop,
    /// The plant applies the commanded torque clamped to ±effort (an actuator that
    /// saturates); the steps at which it clamps are counted as effort violations, and
    /// position and velocity limits are reported as under `Report`.
    Saturate,
}

impl JointLimitPolicy {
    /// `ignore`, `report`, `stop` or `saturate` (the JSON spelling).
    pub fn as_str(self) -> &'static str {
        match self {
            JointLimitPolicy::Ignore => "ignore",
            JointLimitPolicy::Report => "report",
            JointLimitPolicy::Stop => "stop",
            JointLimitPolicy::Saturate => "saturate",
        }
    }
}

/// Steps outside the joint limits, by kind. A step counts once per kind however many joints
/// are outside.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LimitCounts {
    /// Steps with some q outside [lower, upper].
    pub position: usize,
    /// Steps with some |q̇| above the velocity limit.
    pub velocity: usize,
    /// Steps with some commanded |τ| above the effort limit (under `saturate`: steps at which
    /// the torque was clamped).
    pub effort: usize,
}

/// Steps outside the joint limits, counted as a run goes.
#[derive(Clone, Debug, Default)]
pub struct LimitLog {
    /// Steps at which some joint was outside some limit.
    pub any: usize,
    /// The same steps by kind.
    pub by_kind: LimitCounts,
    /// Time of the first such step, s.
    pub first: Option<f64>,
}

impl LimitLog {
    /// Checks the state (`q`, `v`) and the commanded torque `tau` at time `t` against the
    /// limits of `coordinates` under `policy` (under `saturate`, `tau` is clamped to ±effort by
    /// the plant and a clamp counts as an effort violation); counts what is outside and
    /// returns the first velocity coordinate outside and the kind (`position`, `velocity`,
    /// `effort`), if any. Only one-coordinate joints have position limits.
    #[allow(clippy::too_many_arguments)]
    pub fn check(
        &mut self,
        coordinates: &Coordinates,
        policy: JointLimitPolicy,
        plant: &mut Plant,
        t: f64,
        q: &[f64],
        v: &[f64],
        tau: &mut [f64],
    ) -> Option<(usize, &'static str)> {
        if policy == JointLimitPolicy::Ignore {
            return None;
        }
        let limits = coordinates.limits();
        let n = limits.len();
        let position = coordinates.outside_position(q);
        let velocity = (0..n).find(|&j| v[j].abs() > limits[j].velocity);
        let effort = if policy == JointLimitPolicy::Saturate {
            plant.saturate(tau)
        } else {
            (0..n).find(|&j| tau[j].abs() > limits[j].effort)
        };
        self.by_kind.position += usize::from(position.is_some());
        self.by_kind.velocity += usize::from(velocity.is_some());
        self.by_kind.effort += usize::from(effort.is_some());
        let outside = position
            .map(|j| (j, "position"))
            .or(velocity.map(|j| (j, "velocity")))
            .or(effort.map(|j| (j, "effort")));
        if outside.is_some() {
            self.any += 1;
            self.first.get_or_insert(t);
        }
        outside
    }
}
