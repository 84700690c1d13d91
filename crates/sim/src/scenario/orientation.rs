//! The `orientation` key: a SLERP path of the task's orientation rows, from roll-pitch-yaw
//! angles or quaternions to the checked [`OrientationSpec`].

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};
use rbd_jacobian::TaskRow;

use super::KeyError;
use super::file::OrientationFile;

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
    rpy_name: &'static str,
    quaternion_name: &'static str,
) -> Result<(Matrix3<f64>, String), KeyError> {
    match (rpy_deg, quaternion) {
        (Some(rpy), None) => {
            if rpy.iter().any(|x| !x.is_finite()) {
                return Err(KeyError::rule(
                    format!("{key}.{rpy_name}"),
                    "every angle must be finite",
                ));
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
                return Err(KeyError::expected(
                    format!("{key}.{quaternion_name}"),
                    "a finite non-zero quaternion [x, y, z, w]",
                    format!("{:?}", [x, y, z, w]),
                ));
            }
            let rotation = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
            Ok((*rotation.matrix(), format!("{key}.{quaternion_name}")))
        }
        _ => Err(KeyError::RotationKeys {
            key: key.to_owned(),
            rpy: rpy_name,
            quaternion: quaternion_name,
        }),
    }
}

/// `orientation` as the file gives it, checked; `task` the task rows.
pub(super) fn parse_orientation(
    f: OrientationFile,
    task: &[TaskRow],
) -> Result<OrientationSpec, KeyError> {
    if !task.iter().any(|r| r.is_angular()) {
        return Err(KeyError::rule(
            "orientation",
            "the task has no orientation row (rx, ry, rz) to follow it; use `task: \"pose\"` or \
             add the rows",
        ));
    }
    let positive = |key: &str, d: f64| {
        if d.is_finite() && d > 0.0 {
            Ok(d)
        } else {
            Err(KeyError::invalid(
                key,
                "a segment must last a positive time (s)",
                d,
            ))
        }
    };
    let single = f.goal_rpy_deg.is_some() || f.goal_quaternion.is_some();
    match (single, f.waypoints) {
        (true, Some(_)) => Err(KeyError::rule(
            "orientation",
            "give either one goal (`goal_rpy_deg` or `goal_quaternion`, with `duration`) or \
             `waypoints` (with `durations`), not both",
        )),
        (true, None) => {
            if f.durations.is_some() {
                return Err(KeyError::Refused(
                    "`orientation.durations` goes with `waypoints`; one goal takes `duration`",
                ));
            }
            let (goal, key) = rotation_of(
                f.goal_rpy_deg,
                f.goal_quaternion,
                "orientation",
                "goal_rpy_deg",
                "goal_quaternion",
            )?;
            let duration = f.duration.ok_or_else(|| {
                KeyError::rule("orientation.duration", "required with a goal (s)")
            })?;
            Ok(OrientationSpec {
                goals: vec![goal],
                durations: vec![positive("orientation.duration", duration)?],
                keys: vec![key],
            })
        }
        (false, Some(waypoints)) => {
            if f.duration.is_some() {
                return Err(KeyError::Refused(
                    "`orientation.duration` goes with one goal; `waypoints` take `durations`, \
                     one per waypoint",
                ));
            }
            let durations = f.durations.unwrap_or_default();
            if waypoints.is_empty() || waypoints.len() != durations.len() {
                return Err(KeyError::Durations {
                    key: "orientation",
                    rule: "waypoints need one of `durations` per waypoint and at least one \
                           waypoint",
                    items: waypoints.len(),
                    noun: "waypoints",
                    durations: durations.len(),
                });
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
        (false, None) => Err(KeyError::rule(
            "orientation",
            "expected a goal (`goal_rpy_deg` or `goal_quaternion`, with `duration`) or \
             `waypoints` with `durations`",
        )),
    }
}
