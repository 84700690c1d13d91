//! Scenario files: one JSON object describing a robot, a task, a motion, gains and the methods
//! to compare. Unknown keys and bad values are refused with a message naming them.
//!
//! ```json
//! {
//!   "name": "paper",
//!   "urdf": "../robots/planar3.urdf",        // relative to the scenario file
//!   "tip_frame": "tip",
//!   "task": "planar",                        // "planar" | "position" | "pose" | ["x","y","z","rx","ry","rz"] subset
//!   "pointing": {"axis": [0, 0, 1], "direction": [0, 0, -1]},  // 2 more rows: tool axis (tip frame) along a world direction
//!   "q0_deg": [180, -90, 0],                 // or "q0" in rad; "v0" (rad/s) defaults to rest
//!   "trajectory": {"type": "bang-bang-line", "acceleration": [2, -1], "duration": 2.8},
//!   "orientation": {"goal_rpy_deg": [0, 180, 0], "duration": 2},  // with orientation rows in `task`: SLERP to a goal
//!   "gains": {"kp": 256, "kv": 32},          // a number (all rows) or one per task row
//!   "step": 0.002,                           // s, RK4 step; default 0.002
//!   "duration": 2.8,                         // s; default the trajectory's duration
//!   "methods": ["minimum-norm", "norm-switching:alpha=20", {"name": "damped-torque", "beta": 0.5}],
//!   "gravity": [0, 0, -9.81],                // default the model's (0, 0, −9.81)
//!   "armature": 0.1,                         // rotor inertia, kg·m² (or kg): one for all DOF or one per DOF; default 0
//!   "controller_in_rk4_stages": false,       // default: torque held over each step
//!   "divergence_torque": 1e9,                // N·m; |τ| beyond it stops the run as diverged
//!   "joint_limits": "report",                // "ignore" | "report" | "stop" | "saturate"
//!   "max_steps": 10000000,                   // refuse a longer run (default 10⁷)
//!   "record_every": 1,                       // CSV rows: every K-th step (default 1)
//!   "control_period": 0.002,                 // s, a multiple of `step` (default `step`)
//!   "plant": {                               // the simulated arm (default: the model)
//!     "urdf": "../robots/iiwa-heavy.urdf",   // same joints as `urdf`
//!     "friction": "urdf",                    // "none" | "urdf" | {"viscous", "coulomb", "smoothing"}
//!     "sensor_noise": {"q": 1e-5, "v": 1e-4, "seed": 1}
//!   },
//!   "secondary": {                           // null-space objectives (default: none)
//!     "joint_limits": 50,                    // gain 1/s², or {"gain": 50, "margin": 0.1}
//!     "posture": {"gain": 4, "rest": "q0"},  // or a gain; rest "q0" | "mid-range", or "q"/"q_deg": [...]
//!     "manipulability": 20,                  // gain
//!     "damping": 14                          // k_d, 1/s; default 2√(largest spring gain)
//!   }
//! }
//! ```
//!
//! A `"trajectory": {"type": "joint", "goals_deg": [[…], …], "durations": […]}` (or `goals` in
//! rad) drives every joint instead: no `task`, `pointing`, `orientation`, `secondary` or
//! `methods` (each refused by name), `gains` one number or one per joint, `tip_frame` the frame
//! whose path is recorded.
//!
//! Trajectories run over the task's linear rows (their count is the trajectory's dimension);
//! angular rows hold the start orientation, or follow `orientation` (SLERP from the start
//! orientation to `goal_rpy_deg` / `goal_quaternion` over `duration`, or through `waypoints`
//! with one of `durations` each). `bang-bang-line` takes `acceleration` (first half, m/s²) or
//! `end` (m); `quintic-line` takes `end`. Both start where the tip frame is at q₀.

mod motion;

pub use motion::{from_spec, with_orientation};

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};
use rbd_jacobian::TaskRow;
use rbd_resolve::Strategy;
use serde::Deserialize;
use serde_json::Value;

pub use crate::limits::JointLimitPolicy;
use rbd_control::secondary::{JointLimitObjective, PostureObjective, RestPosture, SecondarySpec};

/// A scenario that failed to load: the file and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct ScenarioError {
    /// The scenario file.
    pub file: String,
    /// What is wrong, naming the key at fault.
    pub message: String,
}

/// A desired motion as the file gives it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrajectorySpec {
    /// Constant acceleration for half the duration, then its negative.
    BangBangLine {
        /// First-half acceleration, m/s², one per linear task row.
        acceleration: Option<Vec<f64>>,
        /// End point, m (alternative to `acceleration`).
        end: Option<Vec<f64>>,
        /// Duration, s.
        duration: f64,
    },
    /// Minimum-jerk straight line to `end`.
    QuinticLine {
        /// End point, m.
        end: Vec<f64>,
        /// Duration, s.
        duration: f64,
    },
    /// Minimum-jerk segments from the start through `points`, at rest at each.
    Waypoints {
        /// Waypoints, m, one value per position row each.
        points: Vec<Vec<f64>>,
        /// Duration of each segment, s (one per waypoint).
        durations: Vec<f64>,
    },
    /// A circular arc from the start about `center` through `angle` (minimum-jerk in angle).
    Arc {
        /// Centre, m (one value per position row; 2 or 3 rows).
        center: Vec<f64>,
        /// Angle swept, rad (2π: a full circle); positive counter-clockwise about the normal.
        angle: f64,
        /// Rotation axis (3 position rows only; the plane's z for 2 rows).
        normal: Option<[f64; 3]>,
        /// Duration, s.
        duration: f64,
    },
    /// Joint-space goals: minimum-jerk segments of every joint from q₀ through `goals`, at rest
    /// at each, tracked by joint computed torque ([`crate::JointComputedTorque`]); the scenario
    /// then has no task.
    Joint {
        /// Goal configurations, rad (or m), one value per joint each. After loading, this
        /// holds every goal (those of `goals_deg` converted) and `goals_deg` is empty.
        #[serde(default)]
        goals: Vec<Vec<f64>>,
        /// Goal configurations in degrees (alternative to `goals`).
        #[serde(default)]
        goals_deg: Vec<Vec<f64>>,
        /// Duration of each segment, s (one per goal).
        durations: Vec<f64>,
    },
    /// Samples read from a CSV file (`t, p, v, a` per position row), interpolated.
    Csv {
        /// The file, relative to the scenario file.
        file: String,
        /// The samples, read when the scenario is loaded.
        #[serde(skip)]
        samples: Option<rbd_control::trajectory::Sampled>,
    },
}

impl TrajectorySpec {
    /// Duration of the motion, s.
    pub fn duration(&self) -> f64 {
        use rbd_control::trajectory::Trajectory;
        match self {
            TrajectorySpec::BangBangLine { duration, .. }
            | TrajectorySpec::QuinticLine { duration, .. }
            | TrajectorySpec::Arc { duration, .. } => *duration,
            TrajectorySpec::Waypoints { durations, .. }
            | TrajectorySpec::Joint { durations, .. } => durations.iter().sum(),
            TrajectorySpec::Csv { samples, .. } => samples.as_ref().map_or(0.0, |s| s.duration()),
        }
    }
}

/// A gain given as one number for every task row or as one per row.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Gain {
    /// Same gain on every row.
    Scalar(f64),
    /// One gain per task row.
    PerRow(Vec<f64>),
}

/// A per-DOF quantity given as one number for every DOF or as one per DOF.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerDof {
    /// Same value on every DOF.
    Scalar(f64),
    /// One value per DOF, in joint order.
    PerDof(Vec<f64>),
}

impl PerDof {
    /// The values for a model of `nv` DOF; an error naming `key` when a list has another
    /// length.
    pub fn values(&self, nv: usize, key: &str) -> Result<Vec<f64>, String> {
        match self {
            PerDof::Scalar(x) => Ok(vec![*x; nv]),
            PerDof::PerDof(v) if v.len() == nv => Ok(v.clone()),
            PerDof::PerDof(v) => Err(format!(
                "`{key}`: expected one value per DOF ({nv}), found {}",
                v.len()
            )),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Gains {
    kp: Gain,
    kv: Gain,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    description: Option<String>,
    urdf: String,
    tip_frame: String,
    task: Option<Value>,
    pointing: Option<PointingFile>,
    q0: Option<Vec<f64>>,
    q0_deg: Option<Vec<f64>>,
    v0: Option<Vec<f64>>,
    trajectory: TrajectorySpec,
    orientation: Option<OrientationFile>,
    gains: Gains,
    step: Option<f64>,
    duration: Option<f64>,
    methods: Option<Vec<Value>>,
    gravity: Option<[f64; 3]>,
    armature: Option<PerDof>,
    #[serde(default)]
    controller_in_rk4_stages: bool,
    divergence_torque: Option<f64>,
    joint_limits: Option<JointLimitPolicy>,
    max_steps: Option<u64>,
    record_every: Option<u64>,
    control_period: Option<f64>,
    plant: Option<PlantFile>,
    secondary: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OrientationFile {
    goal_rpy_deg: Option<[f64; 3]>,
    goal_quaternion: Option<[f64; 4]>,
    duration: Option<f64>,
    waypoints: Option<Vec<OrientationGoalFile>>,
    durations: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OrientationGoalFile {
    rpy_deg: Option<[f64; 3]>,
    quaternion: Option<[f64; 4]>,
}

/// An orientation path for the task's orientation rows (`orientation`): SLERP segments from
/// the tip's orientation at q₀ through `goals`, segment k lasting `durations[k]` s
/// ([`crate::trajectory::OrientationPath`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationSpec {
    /// Goal orientations of the tip frame, `world_R_frame`.
    pub goals: Vec<Matrix3<f64>>,
    /// Duration of each segment, s (one per goal).
    pub durations: Vec<f64>,
    /// The key each goal came from (`orientation.goal_rpy_deg`, `orientation.waypoints[1]`).
    pub keys: Vec<String>,
}

impl OrientationSpec {
    /// The scenario key of goal `k`, in backquotes.
    pub fn goal_key(&self, k: usize) -> String {
        format!("`{}`", self.keys[k])
    }

    /// Duration of the whole path, s.
    pub fn duration(&self) -> f64 {
        self.durations.iter().sum()
    }
}

/// A rotation from URDF roll-pitch-yaw in degrees (R = Rz(yaw) Ry(pitch) Rx(roll)) or a
/// quaternion `[x, y, z, w]` (normalised); exactly one of them, the keys `rpy_name` and
/// `quaternion_name` of the object `key`. Returns the rotation and the key it came from; the
/// error names the key.
fn rotation_of(
    rpy_deg: Option<[f64; 3]>,
    quaternion: Option<[f64; 4]>,
    key: &str,
    rpy_name: &str,
    quaternion_name: &str,
) -> Result<(Matrix3<f64>, String), String> {
    match (rpy_deg, quaternion) {
        (Some(rpy), None) => {
            if rpy.iter().any(|x| !x.is_finite()) {
                return Err(format!("`{key}.{rpy_name}`: every angle must be finite"));
            }
            let [r, p, y] = rpy.map(f64::to_radians);
            Ok((
                *Rotation3::from_euler_angles(r, p, y).matrix(),
                format!("{key}.{rpy_name}"),
            ))
        }
        (None, Some([x, y, z, w])) => {
            let q = Quaternion::new(w, x, y, z);
            let norm = q.norm();
            if !(norm.is_finite() && norm > 1e-9) {
                return Err(format!(
                    "`{key}.{quaternion_name}`: expected a finite non-zero quaternion [x, y, z, w], \
                     found {:?}",
                    [x, y, z, w]
                ));
            }
            let rotation = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
            Ok((*rotation.matrix(), format!("{key}.{quaternion_name}")))
        }
        _ => Err(format!(
            "`{key}`: give exactly one of `{rpy_name}` (roll, pitch, yaw in degrees, world axes) \
             or `{quaternion_name}` ([x, y, z, w])"
        )),
    }
}

/// `orientation` as the file gives it, checked; `task` the task rows.
fn parse_orientation(f: OrientationFile, task: &[TaskRow]) -> Result<OrientationSpec, String> {
    if !task.iter().any(|r| r.is_angular()) {
        return Err(
            "`orientation`: the task has no orientation row (rx, ry, rz) to follow it; use \
             `task: \"pose\"` or add the rows"
                .into(),
        );
    }
    let positive = |key: &str, d: f64| {
        if d.is_finite() && d > 0.0 {
            Ok(d)
        } else {
            Err(format!(
                "`{key}`: a segment must last a positive time (s), found {d}"
            ))
        }
    };
    let single = f.goal_rpy_deg.is_some() || f.goal_quaternion.is_some();
    match (single, f.waypoints) {
        (true, Some(_)) => Err(
            "`orientation`: give either one goal (`goal_rpy_deg` or `goal_quaternion`, with \
             `duration`) or `waypoints` (with `durations`), not both"
                .into(),
        ),
        (true, None) => {
            if f.durations.is_some() {
                return Err(
                    "`orientation.durations` goes with `waypoints`; one goal takes `duration`"
                        .into(),
                );
            }
            let (goal, key) = rotation_of(
                f.goal_rpy_deg,
                f.goal_quaternion,
                "orientation",
                "goal_rpy_deg",
                "goal_quaternion",
            )?;
            let duration = f
                .duration
                .ok_or("`orientation.duration`: required with a goal (s)")?;
            Ok(OrientationSpec {
                goals: vec![goal],
                durations: vec![positive("orientation.duration", duration)?],
                keys: vec![key],
            })
        }
        (false, Some(waypoints)) => {
            if f.duration.is_some() {
                return Err(
                    "`orientation.duration` goes with one goal; `waypoints` take `durations`, \
                     one per waypoint"
                        .into(),
                );
            }
            let durations = f.durations.unwrap_or_default();
            if waypoints.is_empty() || waypoints.len() != durations.len() {
                return Err(format!(
                    "`orientation`: waypoints need one of `durations` per waypoint and at least \
                     one waypoint ({} waypoints, {} durations)",
                    waypoints.len(),
                    durations.len()
                ));
            }
            let mut spec = OrientationSpec {
                goals: Vec::new(),
                durations: Vec::new(),
                keys: Vec::new(),
            };
            for (k, (w, d)) in waypoints.iter().zip(&durations).enumerate() {
                let key = format!("orientation.waypoints[{k}]");
                let (goal, _) =
                    rotation_of(w.rpy_deg, w.quaternion, &key, "rpy_deg", "quaternion")?;
                spec.goals.push(goal);
                spec.durations
                    .push(positive(&format!("orientation.durations[{k}]"), *d)?);
                spec.keys.push(key);
            }
            Ok(spec)
        }
        (false, None) => Err(
            "`orientation`: expected a goal (`goal_rpy_deg` or `goal_quaternion`, with \
             `duration`) or `waypoints` with `durations`"
                .into(),
        ),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointingFile {
    axis: [f64; 3],
    direction: [f64; 3],
}

/// A pointing objective (`pointing`): the tool axis kept along a world direction, two task
/// rows after the position rows ([`rbd_jacobian::Pointing`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointingSpec {
    /// Tool axis, tip frame (any non-zero length).
    pub axis: [f64; 3],
    /// Desired direction, world frame (any non-zero length).
    pub direction: [f64; 3],
}

/// Names of the two pointing rows in CSV headers and tables.
pub const POINTING_ROW_NAMES: [&str; 2] = ["point_1", "point_2"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlantFile {
    urdf: Option<String>,
    friction: Option<Value>,
    sensor_noise: Option<NoiseFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NoiseFile {
    #[serde(default)]
    q: f64,
    #[serde(default)]
    v: f64,
    seed: u64,
}

/// Where the plant's joint friction comes from (`plant.friction`).
#[derive(Clone, Debug, PartialEq)]
pub enum FrictionSpec {
    /// No friction (default; also `"none"`).
    None,
    /// The URDF's `<dynamics damping friction>` of each joint (`"urdf"`).
    Urdf,
    /// Given values (`{"viscous": …, "coulomb": …, "smoothing": …}`); a coefficient not given
    /// is the URDF's.
    Given {
        /// Viscous b, N·m·s/rad: one number for every joint or one per joint.
        viscous: Option<Gain>,
        /// Coulomb f_c, N·m: one number for every joint or one per joint.
        coulomb: Option<Gain>,
        /// Coulomb smoothing speed v_s, rad/s.
        smoothing: f64,
    },
}

/// The simulated arm, when it is not the controller's model (`plant`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantSpec {
    /// The plant's URDF, resolved against the scenario's folder; `None`: the controller's.
    pub urdf: Option<PathBuf>,
    /// Joint friction.
    pub friction: FrictionSpec,
    /// Sensor noise on the q and q̇ the controller reads; `None`: exact measurements.
    pub sensor_noise: Option<crate::noise::NoiseLevel>,
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            urdf: None,
            friction: FrictionSpec::None,
            sensor_noise: None,
        }
    }
}

/// A validated scenario. The robot is referenced by path; [`crate::simulate`] loads it.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Short name (file stem when the file has none).
    pub name: String,
    /// Free text.
    pub description: String,
    /// URDF path, resolved against the scenario file's folder.
    pub urdf: PathBuf,
    /// Frame the task controls.
    pub tip_frame: String,
    /// Task rows (position and orientation rows; the pointing rows, if any, come after them).
    pub task: Vec<TaskRow>,
    /// Two pointing rows after `task`, if any.
    pub pointing: Option<PointingSpec>,
    /// Start position, rad (or m), joint order; `None`: all zeros.
    pub q0: Option<Vec<f64>>,
    /// Start velocity; `None`: at rest.
    pub v0: Option<Vec<f64>>,
    /// The desired motion.
    pub trajectory: TrajectorySpec,
    /// The orientation path of the orientation rows; `None`: they hold the start orientation.
    pub orientation: Option<OrientationSpec>,
    /// Position gains K_p, one per task row, 1/s².
    pub kp: Gain,
    /// Velocity gains K_v, one per task row, 1/s.
    pub kv: Gain,
    /// RK4 step, s.
    pub step: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Methods to run, in order.
    pub methods: Vec<Strategy>,
    /// Gravity override, m/s², world frame.
    pub gravity: Option<[f64; 3]>,
    /// Rotor inertia per DOF (kg·m² or kg; [`rbd_core::Model::armature`]); `None`: none.
    pub armature: Option<PerDof>,
    /// Re-evaluate the controller in every RK4 stage instead of holding τ over the step.
    pub controller_in_rk4_stages: bool,
    /// |τ| (N·m or N) beyond which a run stops as diverged.
    pub divergence_torque: f64,
    /// Joint-limit handling.
    pub joint_limits: JointLimitPolicy,
    /// Most RK4 steps a run may take ([`MAX_STEPS`] unless raised).
    pub max_steps: u64,
    /// CSV rows: every `record_every`-th step (≥ 1; the summary always covers every step).
    pub record_every: u64,
    /// Control period, s: the controller runs every `control_period / step` RK4 steps and its
    /// torque is held in between; `None`: every step ([`Scenario::control_period`]).
    pub control_period: Option<f64>,
    /// The plant: its URDF, friction and sensor noise.
    pub plant: PlantSpec,
    /// Secondary objectives in the null space of the task (`secondary`); `None`: none.
    pub secondary: Option<SecondarySpec>,
}

/// Default RK4 step, s (the paper's 2 ms).
pub const DEFAULT_STEP: f64 = 0.002;
/// Default divergence threshold on |τ|, N·m.
pub const DEFAULT_DIVERGENCE_TORQUE: f64 = 1e9;
/// Longest simulated time accepted, s.
pub const MAX_DURATION: f64 = 3600.0;
/// Default bound on the RK4 steps of a run (`duration / step`): 10⁷, about a minute of work
/// per method on a 7-DOF arm. Raise it with the scenario key `max_steps` or `--max-steps`.
pub const MAX_STEPS: u64 = 10_000_000;
/// Longest scenario name, characters.
pub const MAX_NAME_LENGTH: usize = 64;

/// Checks that a scenario name can be the output folder `out/<name>/`: one path component of
/// 1 to [`MAX_NAME_LENGTH`] ASCII letters, digits, `-`, `_` or `.`, starting with a letter or
/// a digit (so not `.`, `..`, a hidden name, an absolute path or a path with separators).
pub fn check_name(name: &str) -> Result<(), String> {
    let safe = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    let starts_well = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric());
    if starts_well && name.len() <= MAX_NAME_LENGTH && name.chars().all(safe) {
        Ok(())
    } else {
        Err(format!(
            "{name:?} is not a safe folder name: use 1 to {MAX_NAME_LENGTH} letters, digits, \
             `-`, `_` or `.`, starting with a letter or a digit"
        ))
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: file.clone(),
            message: format!("cannot read file: {e}"),
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_json(&text, folder, &stem).map_err(|message| ScenarioError { file, message })
    }

    /// Parses scenario JSON; `folder` resolves a relative URDF path, `default_name` names an
    /// unnamed scenario. The error names the key at fault.
    pub fn from_json(text: &str, folder: &Path, default_name: &str) -> Result<Scenario, String> {
        let mut f: File = serde_json::from_str(text).map_err(|e| match serde_json::from_str(text) {
            Ok(Value::Object(_)) | Err(_) => format!("invalid scenario: {e}"),
            Ok(other) => format!(
                "invalid scenario: expected a JSON object {{\"urdf\": …, \"task\": …}}, found {}",
                json_kind(&other)
            ),
        })?;
        let joint_space = matches!(f.trajectory, TrajectorySpec::Joint { .. });
        if joint_space {
            refuse_task_keys(&f)?;
        }
        let name = match f.name {
            Some(name) => {
                check_name(&name).map_err(|e| format!("`name`: {e}"))?;
                name
            }
            None => {
                check_name(default_name).map_err(|e| {
                    format!("no `name`, and the file name {e}; give the scenario a `name`")
                })?;
                default_name.to_owned()
            }
        };
        let task = match &f.task {
            Some(task) => parse_task(task)?,
            None if joint_space => Vec::new(),
            None => {
                return Err(
                    "`task`: required (\"planar\", \"position\", \"pose\" or a list of rows)"
                        .into(),
                );
            }
        };
        let pointing = match f.pointing {
            None => None,
            Some(p) => {
                if let Some(r) = task.iter().find(|r| r.is_angular()) {
                    return Err(format!(
                        "`pointing`: the task has the orientation row `{}`; a pointing task takes \
                         position rows only (orientation rows would control the same rotation)",
                        row_name(*r)
                    ));
                }
                for (key, v) in [("axis", p.axis), ("direction", p.direction)] {
                    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if !(norm.is_finite() && norm > 1e-9) {
                        return Err(format!(
                            "`pointing.{key}`: expected a finite non-zero vector, found {v:?}"
                        ));
                    }
                }
                Some(PointingSpec {
                    axis: p.axis,
                    direction: p.direction,
                })
            }
        };
        let rows = task.len() + if pointing.is_some() { 2 } else { 0 };
        let q0 = match (f.q0, f.q0_deg) {
            (Some(_), Some(_)) => return Err("give either `q0` (rad) or `q0_deg`, not both".into()),
            (Some(q), None) => Some(q),
            (None, Some(q)) => Some(q.iter().map(|d| d.to_radians()).collect()),
            (None, None) => None,
        };
        for (key, v) in [("q0", &q0), ("v0", &f.v0)] {
            if let Some(v) = v
                && v.iter().any(|x| !x.is_finite())
            {
                return Err(format!("`{key}`: every value must be finite"));
            }
        }
        let linear_rows = task.iter().filter(|r| !r.is_angular()).count();
        if let TrajectorySpec::Csv { file, samples } = &mut f.trajectory {
            let path = folder.join(&*file);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("`trajectory.file`: cannot read {}: {e}", path.display()))?;
            *samples = Some(
                rbd_control::trajectory::Sampled::from_csv(&text, linear_rows)
                    .map_err(|e| format!("`trajectory.file` {}: {e}", path.display()))?,
            );
        }
        if let TrajectorySpec::Joint {
            goals, goals_deg, ..
        } = &mut f.trajectory
        {
            match (goals.is_empty(), goals_deg.is_empty()) {
                (false, true) => {}
                (true, false) => {
                    *goals = goals_deg
                        .drain(..)
                        .map(|g| g.iter().map(|d| d.to_radians()).collect())
                        .collect();
                }
                _ => {
                    return Err(
                        "`trajectory`: joint-space goals take exactly one of `goals` (rad) or \
                         `goals_deg`, with one of `durations` per goal"
                            .into(),
                    );
                }
            }
        }
        check_trajectory(&f.trajectory, linear_rows)?;
        let orientation = f
            .orientation
            .map(|o| parse_orientation(o, &task))
            .transpose()?;
        for (key, gain) in [("gains.kp", &f.gains.kp), ("gains.kv", &f.gains.kv)] {
            let values: &[f64] = match gain {
                Gain::Scalar(g) => std::slice::from_ref(g),
                // one per joint: checked against the robot when it is loaded
                Gain::PerRow(v) if joint_space => v,
                Gain::PerRow(v) => {
                    if v.len() != rows {
                        return Err(format!(
                            "`{key}`: expected one gain per task row ({rows}), found {}",
                            v.len()
                        ));
                    }
                    v
                }
            };
            if values.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err(format!("`{key}`: gains must be finite and ≥ 0"));
            }
        }
        let step = f.step.unwrap_or(DEFAULT_STEP);
        if !(step.is_finite() && step > 0.0) {
            return Err(format!(
                "`step`: must be a positive number of seconds, found {step}"
            ));
        }
        let motion = orientation.as_ref().map_or(f.trajectory.duration(), |o| {
            f.trajectory.duration().max(o.duration())
        });
        let duration = f.duration.unwrap_or(motion);
        if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
            return Err(format!(
                "`duration`: must be in (0, {MAX_DURATION}] s, found {duration}"
            ));
        }
        if step > duration {
            return Err(format!(
                "`step` ({step} s) is longer than `duration` ({duration} s)"
            ));
        }
        let max_steps = f.max_steps.unwrap_or(MAX_STEPS);
        if max_steps == 0 {
            return Err("`max_steps`: must be at least 1".into());
        }
        let record_every = f.record_every.unwrap_or(1);
        if record_every == 0 {
            return Err("`record_every`: must be at least 1 (every step)".into());
        }
        let methods = match &f.methods {
            // no method resolves anything: the run is the joint controller's
            None if joint_space => Vec::new(),
            None => Strategy::all_default().to_vec(),
            Some(list) if list.is_empty() => return Err("`methods`: the list is empty".into()),
            Some(list) => list
                .iter()
                .enumerate()
                .map(|(k, v)| parse_method(v).map_err(|e| format!("`methods[{k}]`: {e}")))
                .collect::<Result<_, _>>()?,
        };
        check_distinct(&methods, "methods")?;
        if let Some(g) = f.gravity
            && g.iter().any(|x| !x.is_finite())
        {
            return Err("`gravity`: every value must be finite".into());
        }
        let armature_values: &[f64] = match &f.armature {
            Some(PerDof::Scalar(a)) => std::slice::from_ref(a),
            Some(PerDof::PerDof(v)) => v,
            None => &[],
        };
        if armature_values
            .iter()
            .any(|a| !(a.is_finite() && *a >= 0.0))
        {
            return Err("`armature`: every value must be finite and ≥ 0".into());
        }
        let divergence_torque = f.divergence_torque.unwrap_or(DEFAULT_DIVERGENCE_TORQUE);
        if divergence_torque.is_nan() || divergence_torque <= 0.0 {
            return Err(format!(
                "`divergence_torque`: must be a positive torque, found {divergence_torque}"
            ));
        }
        let resolve = |path: &str| {
            let path = PathBuf::from(path);
            if path.is_absolute() {
                path
            } else {
                folder.join(path)
            }
        };
        let urdf = resolve(&f.urdf);
        if let Some(control_period) = f.control_period {
            let ratio = control_period / step;
            if !(control_period.is_finite() && ratio >= 1.0 - 1e-9)
                || (ratio - ratio.round()).abs() > 1e-6
            {
                return Err(format!(
                    "`control_period` ({control_period} s) must be a whole multiple of `step` \
                     ({step} s)"
                ));
            }
            if f.controller_in_rk4_stages && ratio.round() > 1.0 {
                return Err(
                    "`control_period` longer than `step` holds the torque over several \
                            steps; it cannot be combined with `controller_in_rk4_stages`"
                        .into(),
                );
            }
        }
        let plant = match f.plant {
            None => PlantSpec::default(),
            Some(p) => PlantSpec {
                urdf: p.urdf.as_deref().map(resolve),
                friction: parse_friction(p.friction.as_ref())?,
                sensor_noise: match p.sensor_noise {
                    None => None,
                    Some(n) => {
                        for (key, x) in [("q", n.q), ("v", n.v)] {
                            if !(x.is_finite() && x >= 0.0) {
                                return Err(format!(
                                    "`plant.sensor_noise.{key}`: a standard deviation must be \
                                     finite and ≥ 0, found {x}"
                                ));
                            }
                        }
                        if f.controller_in_rk4_stages {
                            return Err("`plant.sensor_noise` samples the state once per \
                                        control period; it cannot be combined with \
                                        `controller_in_rk4_stages`"
                                .into());
                        }
                        Some(crate::noise::NoiseLevel {
                            position: n.q,
                            velocity: n.v,
                            seed: n.seed,
                        })
                    }
                },
            },
        };
        let scenario = Scenario {
            name,
            description: f.description.unwrap_or_default(),
            urdf,
            tip_frame: f.tip_frame,
            task,
            pointing,
            q0,
            v0: f.v0,
            trajectory: f.trajectory,
            orientation,
            kp: f.gains.kp,
            kv: f.gains.kv,
            step,
            duration,
            methods,
            gravity: f.gravity,
            armature: f.armature,
            controller_in_rk4_stages: f.controller_in_rk4_stages,
            divergence_torque,
            joint_limits: f.joint_limits.unwrap_or(JointLimitPolicy::Report),
            max_steps,
            record_every,
            control_period: f.control_period,
            plant,
            secondary: f.secondary.as_ref().map(parse_secondary).transpose()?,
        };
        scenario.step_count()?;
        scenario.control_steps()?;
        Ok(scenario)
    }

    /// The number of RK4 steps, `duration / step`. Refused when the step does not divide the
    /// duration (the run would end early without saying so) or when there are more than
    /// `max_steps`.
    pub fn step_count(&self) -> Result<u64, String> {
        let (step, duration) = (self.step, self.duration);
        let ratio = duration / step;
        if ratio > self.max_steps as f64 + 0.5 {
            return Err(format!(
                "`duration` {duration} s at `step` {step} s is {ratio:.4e} steps, more than the \
                 limit of {} steps; raise it with `max_steps` in the scenario or --max-steps N \
                 (the run needs memory and time in proportion), or take a longer `step`",
                self.max_steps
            ));
        }
        let steps = ratio.round();
        if (ratio - steps).abs() > 1e-6 {
            return Err(format!(
                "`step` ({step} s) does not divide `duration` ({duration} s) into whole steps \
                 ({ratio:.4} steps): the run would end early at {} s; choose a step that divides it",
                crate::time::tidy_time(ratio.floor() * step)
            ));
        }
        Ok(steps as u64)
    }
}

impl Scenario {
    /// The control period, s: `control_period`, or `step` when it is not given.
    pub fn control_period(&self) -> f64 {
        self.control_period.unwrap_or(self.step)
    }

    /// RK4 steps per control period (≥ 1).
    pub fn substeps(&self) -> u64 {
        match self.control_period {
            None => 1,
            Some(period) => ((period / self.step).round() as u64).max(1),
        }
    }

    /// Controller evaluations of a run, `duration / control_period`; refused when the control
    /// period does not divide the duration.
    pub fn control_steps(&self) -> Result<u64, String> {
        let steps = self.step_count()?;
        let k = self.substeps();
        if !steps.is_multiple_of(k) {
            return Err(format!(
                "`control_period` ({} s) does not divide `duration` ({} s) into whole periods",
                self.control_period(),
                self.duration
            ));
        }
        Ok(steps / k)
    }
}

/// `plant.friction`: `"none"`, `"urdf"` or `{"viscous": …, "coulomb": …, "smoothing": …}`.
fn parse_friction(value: Option<&Value>) -> Result<FrictionSpec, String> {
    let gain = |map: &serde_json::Map<String, Value>, key: &str| -> Result<Option<Gain>, String> {
        let Some(v) = map.get(key) else {
            return Ok(None);
        };
        let g: Gain = serde_json::from_value(v.clone()).map_err(|_| {
            format!("`plant.friction.{key}`: expected a number or one number per joint")
        })?;
        let values: &[f64] = match &g {
            Gain::Scalar(x) => std::slice::from_ref(x),
            Gain::PerRow(v) => v,
        };
        if values.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(format!(
                "`plant.friction.{key}`: coefficients must be finite and ≥ 0"
            ));
        }
        Ok(Some(g))
    };
    match value {
        None => Ok(FrictionSpec::None),
        Some(Value::String(s)) if s == "none" => Ok(FrictionSpec::None),
        Some(Value::String(s)) if s == "urdf" => Ok(FrictionSpec::Urdf),
        Some(Value::Object(map)) => {
            if let Some(key) = map
                .keys()
                .find(|k| !["viscous", "coulomb", "smoothing"].contains(&k.as_str()))
            {
                return Err(format!(
                    "`plant.friction`: unknown key `{key}`, expected `viscous`, `coulomb` or \
                     `smoothing`"
                ));
            }
            let smoothing = match map.get("smoothing") {
                None => crate::plant::DEFAULT_COULOMB_SMOOTHING,
                Some(v) => match v.as_f64() {
                    Some(x) if x.is_finite() && x > 0.0 => x,
                    _ => {
                        return Err(
                            "`plant.friction.smoothing`: expected a speed > 0 (rad/s)".into()
                        );
                    }
                },
            };
            Ok(FrictionSpec::Given {
                viscous: gain(map, "viscous")?,
                coulomb: gain(map, "coulomb")?,
                smoothing,
            })
        }
        Some(_) => Err(
            "`plant.friction`: expected \"none\", \"urdf\" or an object {\"viscous\": …, \
             \"coulomb\": …, \"smoothing\": …}"
                .into(),
        ),
    }
}

/// `secondary`: `{"joint_limits", "posture", "manipulability", "damping"}`, each optional but
/// at least one objective; every error names the key.
fn parse_secondary(value: &Value) -> Result<SecondarySpec, String> {
    let Value::Object(map) = value else {
        return Err(format!(
            "`secondary`: expected an object {{\"joint_limits\": …, \"posture\": …, \
             \"manipulability\": …, \"damping\": …}}, found {}",
            json_kind(value)
        ));
    };
    const KEYS: [&str; 4] = ["joint_limits", "posture", "manipulability", "damping"];
    if let Some(key) = map.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!(
            "`secondary`: unknown key `{key}`, expected `joint_limits`, `posture`, \
             `manipulability` or `damping`"
        ));
    }
    let number = |v: &Value, key: &str, what: &str| -> Result<f64, String> {
        match v.as_f64() {
            Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
            _ => Err(format!(
                "`{key}`: expected {what} (a finite number ≥ 0), found {v}"
            )),
        }
    };
    // an objective given as a number (its gain) or as an object of the listed keys
    let fields = |v: &'_ Value,
                  key: &str,
                  allowed: &[&str]|
     -> Result<Option<serde_json::Map<String, Value>>, String> {
        match v {
            Value::Number(_) => Ok(None),
            Value::Object(m) => {
                if let Some(k) = m.keys().find(|k| !allowed.contains(&k.as_str())) {
                    return Err(format!(
                        "`{key}`: unknown key `{k}`, expected {}",
                        allowed
                            .iter()
                            .map(|a| format!("`{a}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
                Ok(Some(m.clone()))
            }
            _ => Err(format!(
                "`{key}`: expected a gain or an object, found {}",
                json_kind(v)
            )),
        }
    };
    let gain_of = |v: &Value, key: &str, m: &Option<serde_json::Map<String, Value>>| match m {
        None => number(v, key, "a gain"),
        Some(m) => match m.get("gain") {
            Some(g) => number(g, &format!("{key}.gain"), "a gain"),
            None => Err(format!("`{key}`: missing `gain`")),
        },
    };
    let joint_limits = match map.get("joint_limits") {
        None => None,
        Some(v) => {
            let key = "secondary.joint_limits";
            let m = fields(v, key, &["gain", "margin"])?;
            let gain = gain_of(v, key, &m)?;
            let margin = match m.as_ref().and_then(|m| m.get("margin")) {
                None => rbd_resolve::objectives::DEFAULT_LIMIT_MARGIN,
                Some(x) => match x.as_f64() {
                    Some(x) if x > 0.0 && x <= 0.5 => x,
                    _ => {
                        return Err(format!(
                            "`{key}.margin`: expected a fraction of the range in (0, 0.5], found {x}"
                        ));
                    }
                },
            };
            Some(JointLimitObjective { gain, margin })
        }
    };
    let posture = match map.get("posture") {
        None => None,
        Some(v) => {
            let key = "secondary.posture";
            let m = fields(v, key, &["gain", "rest", "q", "q_deg"])?;
            let gain = gain_of(v, key, &m)?;
            let list = |k: &str| -> Result<Option<Vec<f64>>, String> {
                match m.as_ref().and_then(|m| m.get(k)) {
                    None => Ok(None),
                    Some(x) => {
                        let values: Vec<f64> = serde_json::from_value(x.clone()).map_err(|_| {
                            format!("`{key}.{k}`: expected a list of numbers, one per joint")
                        })?;
                        if values.iter().any(|x| !x.is_finite()) {
                            return Err(format!("`{key}.{k}`: every value must be finite"));
                        }
                        Ok(Some(values))
                    }
                }
            };
            let named = match m.as_ref().and_then(|m| m.get("rest")) {
                None => None,
                Some(Value::String(s)) if s == "q0" => Some(RestPosture::Start),
                Some(Value::String(s)) if s == "mid-range" => Some(RestPosture::MidRange),
                Some(x) => {
                    return Err(format!(
                        "`{key}.rest`: expected \"q0\" or \"mid-range\" (or give `q` / `q_deg`), \
                         found {x}"
                    ));
                }
            };
            let rest = match (named, list("q")?, list("q_deg")?) {
                (None, None, None) => RestPosture::Start,
                (Some(r), None, None) => r,
                (None, Some(q), None) => RestPosture::Given(q),
                (None, None, Some(q)) => {
                    RestPosture::Given(q.iter().map(|d| d.to_radians()).collect())
                }
                _ => {
                    return Err(format!(
                        "`{key}`: give one of `rest`, `q` (rad) or `q_deg`, not several"
                    ));
                }
            };
            Some(PostureObjective { gain, rest })
        }
    };
    let manipulability = map
        .get("manipulability")
        .map(|v| number(v, "secondary.manipulability", "a gain"))
        .transpose()?;
    if joint_limits.is_none() && posture.is_none() && manipulability.is_none() {
        return Err(
            "`secondary`: no objective; give `joint_limits`, `posture` or `manipulability`".into(),
        );
    }
    let damping = match map.get("damping") {
        None => SecondarySpec::default_damping(joint_limits.as_ref(), posture.as_ref()),
        Some(v) => number(v, "secondary.damping", "a damping in 1/s")?,
    };
    Ok(SecondarySpec {
        joint_limits,
        posture,
        manipulability,
        damping,
    })
}

/// Refuses a list in which the same method with the same parameters appears twice: its runs
/// would be identical and write the same files. `what` names the list in the message.
pub fn check_distinct(methods: &[Strategy], what: &str) -> Result<(), String> {
    for (k, m) in methods.iter().enumerate() {
        if let Some(first) = methods[..k].iter().position(|x| x == m) {
            return Err(format!(
                "`{what}`: {m} is given twice (entries {first} and {k}); each method and \
                 parameter set runs once"
            ));
        }
    }
    Ok(())
}

fn json_kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The keys a joint-space trajectory contradicts, refused with one error naming the key: it
/// drives every joint, so there is no task for `task`, `pointing`, `orientation` or a
/// null space for `secondary`, and no redundancy for `methods` to resolve.
fn refuse_task_keys(f: &File) -> Result<(), String> {
    let given = [
        ("task", f.task.is_some()),
        ("pointing", f.pointing.is_some()),
        ("orientation", f.orientation.is_some()),
        ("secondary", f.secondary.is_some()),
        ("methods", f.methods.is_some()),
    ];
    match given.iter().find(|(_, present)| *present) {
        None => Ok(()),
        Some((key, _)) => Err(format!(
            "`{key}`: a joint-space trajectory (`trajectory.type` \"joint\") drives every joint \
             by computed torque: there is no task, null space or redundancy-resolution method; \
             remove `{key}`"
        )),
    }
}

impl Scenario {
    /// Whether the trajectory is joint-space goals ([`TrajectorySpec::Joint`]): no task, no
    /// methods; every joint tracks the joint path by computed torque.
    pub fn is_joint_space(&self) -> bool {
        matches!(self.trajectory, TrajectorySpec::Joint { .. })
    }

    /// Task dimension m: the rows of `task`, plus two with `pointing`.
    pub fn task_dim(&self) -> usize {
        self.task.len() + if self.pointing.is_some() { 2 } else { 0 }
    }

    /// Row names in task order: [`row_name`]s, then [`POINTING_ROW_NAMES`].
    pub fn row_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.task.iter().map(|r| row_name(*r).to_owned()).collect();
        if self.pointing.is_some() {
            names.extend(POINTING_ROW_NAMES.map(String::from));
        }
        names
    }

    /// Whether task row `k` (task order) is an orientation row (error in rad): the angular
    /// rows and the pointing rows.
    pub fn row_is_orientation(&self, k: usize) -> bool {
        self.task.get(k).is_none_or(|r| r.is_angular())
    }

    /// The task on `model`: `task` rows on `tip_frame`, then the pointing rows.
    pub fn build_task(
        &self,
        model: &rbd_core::Model,
    ) -> Result<rbd_jacobian::Task, rbd_jacobian::JacobianError> {
        match self.pointing {
            None => rbd_jacobian::Task::new(model, &self.tip_frame, &self.task),
            Some(p) => {
                let pointing = rbd_jacobian::Pointing::new(&self.tip_frame, p.axis, p.direction)?;
                rbd_jacobian::Task::with_pointing(model, &self.tip_frame, &self.task, pointing)
            }
        }
    }
}

impl Gain {
    /// The gain of task row `k`.
    pub fn row(&self, k: usize) -> f64 {
        match self {
            Gain::Scalar(g) => *g,
            Gain::PerRow(v) => v[k],
        }
    }
}

/// The scenario-file name of a task row: `x`, `y`, `z`, `rx`, `ry` or `rz`.
pub fn row_name(row: TaskRow) -> &'static str {
    ["x", "y", "z", "rx", "ry", "rz"][row.index()]
}

/// Task rows from `"planar"`, `"position"`, `"pose"` or a list of `x y z rx ry rz`.
pub fn parse_task(value: &Value) -> Result<Vec<TaskRow>, String> {
    use TaskRow::*;
    let row = |name: &str| -> Result<TaskRow, String> {
        Ok(match name {
            "x" => LinearX,
            "y" => LinearY,
            "z" => LinearZ,
            "rx" => AngularX,
            "ry" => AngularY,
            "rz" => AngularZ,
            _ => {
                return Err(format!(
                    "`task`: unknown row `{name}` (expected x, y, z, rx, ry, rz)"
                ));
            }
        })
    };
    let rows = match value {
        Value::String(s) => match s.as_str() {
            "planar" => vec![LinearX, LinearY],
            "position" => vec![LinearX, LinearY, LinearZ],
            "pose" => TaskRow::ALL.to_vec(),
            other => {
                return Err(format!(
                    "`task`: unknown task `{other}` (expected planar, position, pose or a list of rows)"
                ));
            }
        },
        Value::Array(items) => items
            .iter()
            .map(|v| {
                v.as_str()
                    .ok_or("`task`: rows must be strings".to_owned())
                    .and_then(row)
            })
            .collect::<Result<Vec<_>, _>>()?,
        _ => return Err("`task`: expected a string or a list of rows".into()),
    };
    if rows.is_empty() {
        return Err("`task`: no rows".into());
    }
    for (k, r) in rows.iter().enumerate() {
        if rows[..k].contains(r) {
            return Err(format!("`task`: row `{}` given twice", row_name(*r)));
        }
    }
    if rows.iter().all(|r| r.is_angular()) {
        return Err("`task`: needs at least one position row (x, y or z)".into());
    }
    Ok(rows)
}

fn check_trajectory(t: &TrajectorySpec, dim: usize) -> Result<(), String> {
    check_trajectory_keys(t, dim)?;
    let duration = t.duration();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(format!(
            "`trajectory.duration`: must be positive, found {duration}"
        ));
    }
    Ok(())
}

fn check_trajectory_keys(t: &TrajectorySpec, dim: usize) -> Result<(), String> {
    let check = |key: &str, v: &Vec<f64>| {
        if v.len() != dim {
            return Err(format!(
                "`trajectory.{key}`: expected {dim} values (one per position row of the task), found {}",
                v.len()
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(format!("`trajectory.{key}`: every value must be finite"));
        }
        Ok(())
    };
    match t {
        TrajectorySpec::BangBangLine {
            acceleration, end, ..
        } => match (acceleration, end) {
            (Some(a), None) => check("acceleration", a),
            (None, Some(e)) => check("end", e),
            _ => Err(
                "`trajectory`: a bang-bang-line takes exactly one of `acceleration` or `end`"
                    .into(),
            ),
        },
        TrajectorySpec::QuinticLine { end, .. } => check("end", end),
        TrajectorySpec::Waypoints { points, durations } => {
            if points.is_empty() || points.len() != durations.len() {
                return Err(format!(
                    "`trajectory`: waypoints need one duration per point and at least one \
                     point ({} points, {} durations)",
                    points.len(),
                    durations.len()
                ));
            }
            if let Some(d) = durations.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                return Err(format!(
                    "`trajectory.durations`: every segment must last a positive time, found {d}"
                ));
            }
            for (k, p) in points.iter().enumerate() {
                check(&format!("points[{k}]"), p)?;
            }
            Ok(())
        }
        TrajectorySpec::Arc {
            center,
            angle,
            normal,
            ..
        } => {
            check("center", center)?;
            if !angle.is_finite() {
                return Err("`trajectory.angle`: must be finite (rad)".into());
            }
            match (dim, normal) {
                (2, None) => Ok(()),
                (2, Some(_)) => Err(
                    "`trajectory.normal`: a planar arc (2 position rows) turns about the \
                     plane's z; give no normal"
                        .into(),
                ),
                (3, Some(n)) if n.iter().all(|x| x.is_finite()) && n.iter().any(|x| *x != 0.0) => {
                    Ok(())
                }
                (3, _) => Err(
                    "`trajectory.normal`: an arc in space needs a finite, non-zero rotation \
                     axis [nx, ny, nz]"
                        .into(),
                ),
                _ => Err(format!(
                    "`trajectory`: an arc needs 2 or 3 position rows, the task has {dim}"
                )),
            }
        }
        // the goals' lengths, values and limits are checked against the robot
        // (crate::joint_path); the durations' count and signs here
        TrajectorySpec::Joint {
            goals, durations, ..
        } => {
            if goals.len() != durations.len() {
                return Err(format!(
                    "`trajectory`: joint-space goals need one duration per goal and at least \
                     one goal ({} goals, {} durations)",
                    goals.len(),
                    durations.len()
                ));
            }
            if let Some(d) = durations.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                return Err(format!(
                    "`trajectory.durations`: every segment must last a positive time, found {d}"
                ));
            }
            Ok(())
        }
        TrajectorySpec::Csv { .. } => Ok(()),
    }
}

/// A method as `"name"`, `"name:key=value,…"` or `{"name": …, key: value}`.
pub fn parse_method(value: &Value) -> Result<Strategy, String> {
    match value {
        Value::String(s) => s.parse::<Strategy>().map_err(|e| e.to_string()),
        Value::Object(map) => {
            let name = map
                .get("name")
                .and_then(Value::as_str)
                .ok_or("expected a `name` string")?;
            let params: Vec<String> = map
                .iter()
                .filter(|(k, _)| k.as_str() != "name")
                .map(|(k, v)| match v {
                    Value::String(s) => Ok(format!("{k}={s}")),
                    Value::Number(n) => Ok(format!("{k}={n}")),
                    _ => Err(format!("parameter `{k}`: expected a number or a string")),
                })
                .collect::<Result<_, _>>()?;
            let text = if params.is_empty() {
                name.to_owned()
            } else {
                format!("{name}:{}", params.join(","))
            };
            text.parse::<Strategy>().map_err(|e| e.to_string())
        }
        _ => Err("expected a method name or an object with a `name`".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = r#"{
        "name": "paper", "urdf": "../robots/planar3.urdf", "tip_frame": "tip", "task": "planar",
        "q0_deg": [180, -90, 0],
        "trajectory": {"type": "bang-bang-line", "acceleration": [2, -1], "duration": 2.8},
        "gains": {"kp": 256, "kv": 32}
    }"#;

    fn parse(text: &str) -> Result<Scenario, String> {
        Scenario::from_json(text, Path::new("/s"), "x")
    }

    #[test]
    fn paper_scenario_parses_with_defaults() {
        let s = parse(PAPER).unwrap();
        assert_eq!(s.urdf, PathBuf::from("/s/../robots/planar3.urdf"));
        assert_eq!(s.task, vec![TaskRow::LinearX, TaskRow::LinearY]);
        assert_eq!(s.methods.len(), 8);
        assert_eq!((s.step, s.duration), (0.002, 2.8));
        assert!((s.q0.unwrap()[0] - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(s.joint_limits, JointLimitPolicy::Report);
    }

    fn error_of(patch: (&str, &str)) -> String {
        parse(&PAPER.replace(patch.0, patch.1)).unwrap_err()
    }

    #[test]
    fn bad_keys_and_values_are_named() {
        let unknown = error_of((
            "\"task\": \"planar\",",
            "\"task\": \"planar\", \"stepp\": 1,",
        ));
        assert!(unknown.contains("stepp"), "{unknown}");
        let nested = error_of(("\"duration\": 2.8}", "\"duration\": 2.8, \"speed\": 1}"));
        assert!(nested.contains("speed"), "{nested}");
        let task = error_of(("\"planar\"", "\"plane\""));
        assert!(task.contains("plane"), "{task}");
        let length = error_of(("[2, -1]", "[2, -1, 0]"));
        assert!(length.contains("trajectory.acceleration"), "{length}");
        let step = error_of(("\"gains\"", "\"step\": -0.1, \"gains\""));
        assert!(step.contains("`step`"), "{step}");
        let zero = error_of(("\"gains\"", "\"duration\": 0, \"gains\""));
        assert!(zero.contains("`duration`"), "{zero}");
        let method = error_of(("\"gains\"", "\"methods\": [\"fastest\"], \"gains\""));
        assert!(
            method.contains("methods[0]") && method.contains("fastest"),
            "{method}"
        );
        let param = error_of((
            "\"gains\"",
            "\"methods\": [{\"name\": \"damped-torque\", \"beta\": 2}], \"gains\"",
        ));
        assert!(param.contains("beta"), "{param}");
        let gains = error_of(("\"kp\": 256", "\"kp\": [1, 2, 3]"));
        assert!(gains.contains("gains.kp"), "{gains}");
        let both = error_of(("\"q0_deg\"", "\"q0\": [0, 0, 0], \"q0_deg\""));
        assert!(both.contains("q0"), "{both}");
    }

    #[test]
    fn methods_take_strings_and_objects() {
        let s = parse(&PAPER.replace(
            "\"gains\"",
            "\"methods\": [\"norm-switching:alpha=5\", {\"name\": \"damped-null-space\", \"gamma\": 0.25}], \"gains\"",
        ))
        .unwrap();
        assert_eq!(
            s.methods,
            vec![
                Strategy::NormSwitching {
                    alpha: 5.0,
                    fallback: Default::default()
                },
                Strategy::DampedNullSpace { gamma: 0.25 }
            ]
        );
    }
}
