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
//!   "max_deceleration": 20,                  // rad/s² (or m/s²), the torque QPs' viability bound: one or one per DOF; default ½ effort / M_jj(q₀)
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
//!   "external_force": {                      // a wrench on a link (default: none; or an array)
//!     "frame": "tip", "force": [0, 0, -20],  // N, world axes; "torque" N·m, "point", "point_in"
//!     "start": 0.5, "end": 1.5,              // s, while start ≤ t < end (default: always)
//!     "known": false                         // the controller compensates it (default false)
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
//!
//! Each key has its module: the raw file (`file`), `task` and `pointing` (`task`),
//! `trajectory` (`trajectory`, and `motion` for the controller's trajectory), `orientation`,
//! `gains` and per-DOF values (`gain`), `plant`, `secondary`, `external_force` and `methods`
//! (`method`); none of
//! them uses this one. This module holds the validated [`Scenario`]: [`Scenario::from_json`],
//! which checks the file's values across keys, how its time divides into steps and control
//! periods, and its task rows.

mod error;
mod external_force;
mod file;
mod gain;
mod method;
mod motion;
mod orientation;
mod plant;
mod secondary;
mod task;
mod trajectory;

pub use error::{DuplicateMethod, KeyError, MethodError, NameError, TaskError};
pub use external_force::{ExternalForceSpec, PointFrame};
pub use gain::{Gain, PerDof};
pub use method::{check_distinct, parse_method};
pub use motion::{from_spec, with_orientation};
pub use orientation::OrientationSpec;
pub use plant::{FrictionSpec, PlantSpec};
pub use task::{POINTING_ROW_NAMES, PointingSpec, parse_task, row_name};
pub use trajectory::TrajectorySpec;

use std::path::{Path, PathBuf};

use rbd_jacobian::TaskRow;
use rbd_resolve::Strategy;
use serde_json::Value;

pub use crate::limits::JointLimitPolicy;
use rbd_control::secondary::SecondarySpec;

use external_force::parse_external_forces;
use file::{File, json_kind};
use orientation::parse_orientation;
use plant::parse_friction;
use secondary::parse_secondary;
use trajectory::check_trajectory;

/// A scenario that failed to load: the file and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {source}")]
pub struct ScenarioError {
    /// The scenario file.
    pub file: String,
    /// What is wrong, naming the key at fault.
    pub source: KeyError,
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
    /// Start position, rad (or m), one entry per position coordinate of the run's state
    /// (`crate::Coordinates`); `None`: the neutral configuration (all zeros, a planar joint at
    /// `(0, 0, 1, 0)`).
    pub q0: Option<Vec<f64>>,
    /// Whether `q0` was given in degrees (`q0_deg`), which a joint with several position
    /// coordinates (a planar joint) refuses.
    pub q0_in_degrees: bool,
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
    /// The maximum deceleration of each DOF (rad/s² or m/s², > 0) in the torque QPs' viability
    /// bounds (`stability-qp`, `tsid-qp`); `None`: ½ effort / M_jj(q₀)
    /// ([`crate::qp_limits::torque_qp_limits`]).
    pub max_deceleration: Option<PerDof>,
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
    /// Wrenches the plant applies to named frames (`external_force`), known to the
    /// controller or not; empty: none.
    pub external_forces: Vec<ExternalForceSpec>,
    /// `"mimic": true`: the URDF's mimic joints are constraints, and the controller and the
    /// plant run on the reduced model (only the independent joints in q, v, a, τ; see
    /// `docs/urdf-support.md`). Default false: every joint is a DOF.
    pub mimic: bool,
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
pub use error::MAX_NAME_LENGTH;

/// Checks that a scenario name can be the output folder `out/<name>/`: one path component of
/// 1 to [`MAX_NAME_LENGTH`] ASCII letters, digits, `-`, `_` or `.`, starting with a letter or
/// a digit (so not `.`, `..`, a hidden name, an absolute path or a path with separators).
pub fn check_name(name: &str) -> Result<(), NameError> {
    let safe = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    let starts_well = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric());
    if starts_well && name.len() <= MAX_NAME_LENGTH && name.chars().all(safe) {
        Ok(())
    } else {
        Err(NameError {
            name: name.to_owned(),
        })
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: file.clone(),
            source: KeyError::Read(e),
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_json(&text, folder, &stem).map_err(|source| ScenarioError { file, source })
    }

    /// Parses scenario JSON; `folder` resolves a relative URDF path, `default_name` names an
    /// unnamed scenario. The error names the key at fault.
    pub fn from_json(text: &str, folder: &Path, default_name: &str) -> Result<Scenario, KeyError> {
        let mut f: File =
            serde_json::from_str(text).map_err(|e| match serde_json::from_str(text) {
                Ok(Value::Object(_)) | Err(_) => KeyError::Json(e),
                Ok(other) => KeyError::NotAnObject {
                    found: json_kind(&other),
                },
            })?;
        let joint_space = matches!(f.trajectory, TrajectorySpec::Joint { .. });
        if joint_space {
            refuse_task_keys(&f)?;
        }
        let name = match f.name {
            Some(name) => {
                check_name(&name).map_err(KeyError::Name)?;
                name
            }
            None => {
                check_name(default_name).map_err(KeyError::FileName)?;
                default_name.to_owned()
            }
        };
        let task = match &f.task {
            Some(task) => parse_task(task)?,
            None if joint_space => Vec::new(),
            None => {
                return Err(KeyError::rule(
                    "task",
                    "required (\"planar\", \"position\", \"pose\" or a list of rows)",
                ));
            }
        };
        let pointing = match f.pointing {
            None => None,
            Some(p) => {
                if let Some(r) = task.iter().find(|r| r.is_angular()) {
                    return Err(KeyError::PointingOrientation { row: row_name(*r) });
                }
                for (key, v) in [("axis", p.axis), ("direction", p.direction)] {
                    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if !(norm.is_finite() && norm > 1e-9) {
                        return Err(KeyError::expected(
                            format!("pointing.{key}"),
                            "a finite non-zero vector",
                            format!("{v:?}"),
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
        let q0_in_degrees = f.q0_deg.is_some();
        let q0 = match (f.q0, f.q0_deg) {
            (Some(_), Some(_)) => {
                return Err(KeyError::Refused(
                    "give either `q0` (rad) or `q0_deg`, not both",
                ));
            }
            (Some(q), None) => Some(q),
            (None, Some(q)) => Some(q.iter().map(|d| d.to_radians()).collect()),
            (None, None) => None,
        };
        for (key, v) in [("q0", &q0), ("v0", &f.v0)] {
            if let Some(v) = v
                && v.iter().any(|x| !x.is_finite())
            {
                return Err(KeyError::rule(key, "every value must be finite"));
            }
        }
        let linear_rows = task.iter().filter(|r| !r.is_angular()).count();
        if let TrajectorySpec::Csv { file, samples } = &mut f.trajectory {
            let path = folder.join(&*file);
            let text = std::fs::read_to_string(&path).map_err(|source| KeyError::ReadSamples {
                file: path.clone(),
                source,
            })?;
            *samples = Some(
                rbd_control::trajectory::Sampled::from_csv(&text, linear_rows).map_err(
                    |source| KeyError::Samples {
                        file: path.clone(),
                        source,
                    },
                )?,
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
                    return Err(KeyError::rule(
                        "trajectory",
                        "joint-space goals take exactly one of `goals` (rad) or `goals_deg`, \
                         with one of `durations` per goal",
                    ));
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
                        return Err(KeyError::expected(
                            key,
                            format!("one gain per task row ({rows})"),
                            v.len(),
                        ));
                    }
                    v
                }
            };
            if values.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err(KeyError::rule(key, "gains must be finite and ≥ 0"));
            }
        }
        let step = f.step.unwrap_or(DEFAULT_STEP);
        if !(step.is_finite() && step > 0.0) {
            return Err(KeyError::invalid(
                "step",
                "must be a positive number of seconds",
                step,
            ));
        }
        let motion = orientation.as_ref().map_or(f.trajectory.duration(), |o| {
            f.trajectory.duration().max(o.duration())
        });
        let duration = f.duration.unwrap_or(motion);
        if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
            return Err(KeyError::Duration {
                max: MAX_DURATION,
                found: duration,
            });
        }
        if step > duration {
            return Err(KeyError::StepLonger { step, duration });
        }
        let max_steps = f.max_steps.unwrap_or(MAX_STEPS);
        if max_steps == 0 {
            return Err(KeyError::rule("max_steps", "must be at least 1"));
        }
        let record_every = f.record_every.unwrap_or(1);
        if record_every == 0 {
            return Err(KeyError::rule(
                "record_every",
                "must be at least 1 (every step)",
            ));
        }
        let methods = match &f.methods {
            // no method resolves anything: the run is the joint controller's
            None if joint_space => Vec::new(),
            None => Strategy::all_default().to_vec(),
            Some(list) if list.is_empty() => {
                return Err(KeyError::rule("methods", "the list is empty"));
            }
            Some(list) => list
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    parse_method(v).map_err(|source| KeyError::Method { index: k, source })
                })
                .collect::<Result<_, _>>()?,
        };
        check_distinct(&methods, "methods")?;
        if let Some(g) = f.gravity
            && g.iter().any(|x| !x.is_finite())
        {
            return Err(KeyError::rule("gravity", "every value must be finite"));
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
            return Err(KeyError::rule(
                "armature",
                "every value must be finite and ≥ 0",
            ));
        }
        let deceleration_values: &[f64] = match &f.max_deceleration {
            Some(PerDof::Scalar(a)) => std::slice::from_ref(a),
            Some(PerDof::PerDof(v)) => v,
            None => &[],
        };
        if deceleration_values
            .iter()
            .any(|a| !(a.is_finite() && *a > 0.0))
        {
            return Err(KeyError::rule(
                "max_deceleration",
                "every value must be finite and > 0",
            ));
        }
        let divergence_torque = f.divergence_torque.unwrap_or(DEFAULT_DIVERGENCE_TORQUE);
        if divergence_torque.is_nan() || divergence_torque <= 0.0 {
            return Err(KeyError::invalid(
                "divergence_torque",
                "must be a positive torque",
                divergence_torque,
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
                return Err(KeyError::PeriodNotMultiple {
                    period: control_period,
                    step,
                });
            }
            if f.controller_in_rk4_stages && ratio.round() > 1.0 {
                return Err(KeyError::Refused(
                    "`control_period` longer than `step` holds the torque over several steps; it \
                     cannot be combined with `controller_in_rk4_stages`",
                ));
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
                                return Err(KeyError::invalid(
                                    format!("plant.sensor_noise.{key}"),
                                    "a standard deviation must be finite and ≥ 0",
                                    x,
                                ));
                            }
                        }
                        if f.controller_in_rk4_stages {
                            return Err(KeyError::Refused(
                                "`plant.sensor_noise` samples the state once per control \
                                 period; it cannot be combined with `controller_in_rk4_stages`",
                            ));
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
            q0_in_degrees,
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
            max_deceleration: f.max_deceleration,
            controller_in_rk4_stages: f.controller_in_rk4_stages,
            divergence_torque,
            joint_limits: f.joint_limits.unwrap_or(JointLimitPolicy::Report),
            max_steps,
            record_every,
            control_period: f.control_period,
            plant,
            secondary: f.secondary.as_ref().map(parse_secondary).transpose()?,
            external_forces: f
                .external_force
                .as_ref()
                .map(parse_external_forces)
                .transpose()?
                .unwrap_or_default(),
            mimic: f.mimic,
        };
        scenario.step_count()?;
        scenario.control_steps()?;
        Ok(scenario)
    }

    /// The number of RK4 steps, `duration / step`. Refused when the step does not divide the
    /// duration (the run would end early without saying so) or when there are more than
    /// `max_steps`.
    pub fn step_count(&self) -> Result<u64, KeyError> {
        let (step, duration) = (self.step, self.duration);
        let ratio = duration / step;
        if ratio > self.max_steps as f64 + 0.5 {
            return Err(KeyError::TooManySteps {
                duration,
                step,
                ratio,
                limit: self.max_steps,
            });
        }
        let steps = ratio.round();
        if (ratio - steps).abs() > 1e-6 {
            return Err(KeyError::StepNotWhole {
                step,
                duration,
                ratio,
                ends_at: crate::time::tidy_time(ratio.floor() * step),
            });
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
    pub fn control_steps(&self) -> Result<u64, KeyError> {
        let steps = self.step_count()?;
        let k = self.substeps();
        if !steps.is_multiple_of(k) {
            return Err(KeyError::PeriodNotWhole {
                period: self.control_period(),
                duration: self.duration,
            });
        }
        Ok(steps / k)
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

/// The keys a joint-space trajectory contradicts, refused with one error naming the key: it
/// drives every joint, so there is no task for `task`, `pointing`, `orientation` or a
/// null space for `secondary`, and no redundancy for `methods` to resolve.
fn refuse_task_keys(f: &File) -> Result<(), KeyError> {
    let given = [
        ("task", f.task.is_some()),
        ("pointing", f.pointing.is_some()),
        ("orientation", f.orientation.is_some()),
        ("secondary", f.secondary.is_some()),
        ("methods", f.methods.is_some()),
    ];
    match given.iter().find(|(_, present)| *present) {
        None => Ok(()),
        Some((key, _)) => Err(KeyError::JointSpaceKey { key }),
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
        Scenario::from_json(text, Path::new("/s"), "x").map_err(|e| e.to_string())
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
