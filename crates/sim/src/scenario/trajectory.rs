//! The `trajectory` key: the desired motion as the file gives it ([`TrajectorySpec`]) and the
//! checks of its keys against the task's position rows. [`super::from_spec`] turns it into a
//! controller's trajectory.

use serde::Deserialize;

use super::KeyError;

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

/// Checks the keys of `t` against `dim` position rows, and that its duration is positive.
pub(super) fn check_trajectory(t: &TrajectorySpec, dim: usize) -> Result<(), KeyError> {
    check_trajectory_keys(t, dim)?;
    let duration = t.duration();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(KeyError::invalid(
            "trajectory.duration",
            "must be positive",
            duration,
        ));
    }
    Ok(())
}

/// The keys of `t`: their lengths against `dim` position rows, finite values, positive
/// segment durations, one of two alternative keys.
fn check_trajectory_keys(t: &TrajectorySpec, dim: usize) -> Result<(), KeyError> {
    let check = |key: &str, v: &Vec<f64>| {
        if v.len() != dim {
            return Err(KeyError::expected(
                format!("trajectory.{key}"),
                format!("{dim} values (one per position row of the task)"),
                v.len(),
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(KeyError::rule(
                format!("trajectory.{key}"),
                "every value must be finite",
            ));
        }
        Ok(())
    };
    match t {
        TrajectorySpec::BangBangLine {
            acceleration, end, ..
        } => match (acceleration, end) {
            (Some(a), None) => check("acceleration", a),
            (None, Some(e)) => check("end", e),
            _ => Err(KeyError::rule(
                "trajectory",
                "a bang-bang-line takes exactly one of `acceleration` or `end`",
            )),
        },
        TrajectorySpec::QuinticLine { end, .. } => check("end", end),
        TrajectorySpec::Waypoints { points, durations } => {
            if points.is_empty() || points.len() != durations.len() {
                return Err(KeyError::Durations {
                    key: "trajectory",
                    rule: "waypoints need one duration per point and at least one point",
                    items: points.len(),
                    noun: "points",
                    durations: durations.len(),
                });
            }
            if let Some(d) = durations.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                return Err(KeyError::invalid(
                    "trajectory.durations",
                    "every segment must last a positive time",
                    d,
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
                return Err(KeyError::rule("trajectory.angle", "must be finite (rad)"));
            }
            match (dim, normal) {
                (2, None) => Ok(()),
                (2, Some(_)) => Err(KeyError::rule(
                    "trajectory.normal",
                    "a planar arc (2 position rows) turns about the plane's z; give no normal",
                )),
                (3, Some(n)) if n.iter().all(|x| x.is_finite()) && n.iter().any(|x| *x != 0.0) => {
                    Ok(())
                }
                (3, _) => Err(KeyError::rule(
                    "trajectory.normal",
                    "an arc in space needs a finite, non-zero rotation axis [nx, ny, nz]",
                )),
                _ => Err(KeyError::ArcRows { rows: dim }),
            }
        }
        // the goals' lengths, values and limits are checked against the robot
        // (crate::joint_path); the durations' count and signs here
        TrajectorySpec::Joint {
            goals, durations, ..
        } => {
            if goals.len() != durations.len() {
                return Err(KeyError::Durations {
                    key: "trajectory",
                    rule: "joint-space goals need one duration per goal and at least one goal",
                    items: goals.len(),
                    noun: "goals",
                    durations: durations.len(),
                });
            }
            if let Some(d) = durations.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                return Err(KeyError::invalid(
                    "trajectory.durations",
                    "every segment must last a positive time",
                    d,
                ));
            }
            Ok(())
        }
        TrajectorySpec::Csv { .. } => Ok(()),
    }
}
