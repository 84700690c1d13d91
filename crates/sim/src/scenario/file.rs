//! The scenario file as serde reads it, before any value is checked: the top-level object
//! ([`File`]) and the objects nested in it. Unknown keys are refused here, by name.

use serde::Deserialize;
use serde_json::Value;

use super::gain::{Gain, PerDof};
use super::trajectory::TrajectorySpec;
use crate::limits::JointLimitPolicy;

/// The top-level object of a scenario file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct File {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) urdf: String,
    pub(super) tip_frame: String,
    pub(super) task: Option<Value>,
    pub(super) pointing: Option<PointingFile>,
    pub(super) q0: Option<Vec<f64>>,
    pub(super) q0_deg: Option<Vec<f64>>,
    pub(super) v0: Option<Vec<f64>>,
    pub(super) trajectory: TrajectorySpec,
    pub(super) orientation: Option<OrientationFile>,
    pub(super) gains: Gains,
    pub(super) step: Option<f64>,
    pub(super) duration: Option<f64>,
    pub(super) methods: Option<Vec<Value>>,
    pub(super) gravity: Option<[f64; 3]>,
    pub(super) armature: Option<PerDof>,
    pub(super) max_deceleration: Option<PerDof>,
    #[serde(default)]
    pub(super) controller_in_rk4_stages: bool,
    pub(super) divergence_torque: Option<f64>,
    pub(super) joint_limits: Option<JointLimitPolicy>,
    pub(super) max_steps: Option<u64>,
    pub(super) record_every: Option<u64>,
    pub(super) control_period: Option<f64>,
    pub(super) plant: Option<PlantFile>,
    pub(super) secondary: Option<Value>,
    pub(super) external_force: Option<Value>,
    #[serde(default)]
    pub(super) mimic: bool,
}

/// `gains`: K_p and K_v.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Gains {
    pub(super) kp: Gain,
    pub(super) kv: Gain,
}

/// `orientation`: one goal with `duration`, or `waypoints` with `durations`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OrientationFile {
    pub(super) goal_rpy_deg: Option<[f64; 3]>,
    pub(super) goal_quaternion: Option<[f64; 4]>,
    pub(super) duration: Option<f64>,
    pub(super) waypoints: Option<Vec<OrientationGoalFile>>,
    pub(super) durations: Option<Vec<f64>>,
}

/// One of `orientation.waypoints`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OrientationGoalFile {
    pub(super) rpy_deg: Option<[f64; 3]>,
    pub(super) quaternion: Option<[f64; 4]>,
}

/// `pointing`: the tool axis and the world direction.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PointingFile {
    pub(super) axis: [f64; 3],
    pub(super) direction: [f64; 3],
}

/// `plant`: the simulated arm.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlantFile {
    pub(super) urdf: Option<String>,
    pub(super) friction: Option<Value>,
    pub(super) sensor_noise: Option<NoiseFile>,
}

/// `plant.sensor_noise`: standard deviations and seed.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct NoiseFile {
    #[serde(default)]
    pub(super) q: f64,
    #[serde(default)]
    pub(super) v: f64,
    pub(super) seed: u64,
}

/// What kind of JSON value `value` is, for messages ("a number", "an object").
pub(super) fn json_kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
