//! Joint limits in a run: what a run does when the arm leaves its URDF position, velocity or
//! effort limits.

use serde::{Deserialize, Serialize};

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
