//! A scenario's motion as the controller's trajectory: the `trajectory` key's spec turned into
//! an `rbd_control` [`Trajectory`] starting at the tip, with the `orientation` key's path on the
//! task's orientation rows. The errors name the key.

use nalgebra::Matrix3;
use rbd_control::trajectory::{
    Arc, BangBangLine, OrientationPath, Oriented, QuinticLine, SharedTrajectory, Waypoints,
};
use rbd_jacobian::TaskRow;

use super::KeyError;
use super::orientation::OrientationSpec;
use super::trajectory::TrajectorySpec;

/// The trajectory a scenario describes, starting at `start` (the tip's position rows at q₀;
/// a `csv` path starts at its first sample), and a warning when a `csv` path starts more than
/// 1 mm away from `start`. The error names the key.
pub fn from_spec(
    spec: &TrajectorySpec,
    start: Vec<f64>,
) -> Result<(SharedTrajectory, Option<String>), KeyError> {
    let trajectory: SharedTrajectory = match spec {
        TrajectorySpec::BangBangLine {
            acceleration: Some(a),
            duration,
            ..
        } => Box::new(BangBangLine::from_acceleration(start, a.clone(), *duration)),
        TrajectorySpec::BangBangLine {
            end: Some(e),
            duration,
            ..
        } => Box::new(BangBangLine::from_end(start, e, *duration)),
        TrajectorySpec::BangBangLine { .. } => {
            return Err(KeyError::Trajectory {
                rule: "needs `acceleration` or `end`",
            });
        }
        TrajectorySpec::QuinticLine { end, duration } => {
            Box::new(QuinticLine::new(start, end.clone(), *duration))
        }
        TrajectorySpec::Waypoints { points, durations } => {
            Box::new(Waypoints::new(start, points.clone(), durations))
        }
        TrajectorySpec::Arc {
            center,
            angle,
            normal,
            duration,
        } => Box::new(Arc::new(&start, center, *normal, *angle, *duration).ok_or(
            KeyError::Trajectory {
                rule: "the arc needs 2 or 3 position rows and a non-zero axis",
            },
        )?),
        // a joint path starts at q₀, not at the tip: crate::joint_path builds it
        TrajectorySpec::Joint { .. } => {
            return Err(KeyError::Trajectory {
                rule: "joint-space goals are a joint path (rbd_sim::joint_path), not a \
                       task-space trajectory",
            });
        }
        TrajectorySpec::Csv { samples, file } => {
            let samples = samples
                .clone()
                .ok_or_else(|| KeyError::SamplesNotRead { file: file.clone() })?;
            let gap = samples
                .start()
                .iter()
                .zip(&start)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let warning = (gap > 1e-3).then(|| {
                format!(
                    "`trajectory.file` {file}: the first sample is {gap:.3e} m from the tip at \
                     q0; the run starts with that error"
                )
            });
            return Ok((Box::new(samples), warning));
        }
    };
    Ok((trajectory, None))
}

/// `trajectory` with the orientation path `spec` describes (`orientation` key) for the task
/// `rows`, starting at the tip frame's rotation `start` (`world_R_frame` at q₀); `trajectory`
/// itself without one. The error names the key: a goal the task's single orientation row
/// cannot reach (not a turn about that row's world axis) or a segment of half a turn or more.
pub fn with_orientation(
    trajectory: SharedTrajectory,
    spec: Option<&OrientationSpec>,
    start: &Matrix3<f64>,
    rows: &[TaskRow],
) -> Result<SharedTrajectory, KeyError> {
    let Some(spec) = spec else {
        return Ok(trajectory);
    };
    let previous = |k: usize| k.checked_sub(1).map(|p| spec.keys[p].clone());
    let path = OrientationPath::new(*start, &spec.goals, &spec.durations).map_err(|turn| {
        KeyError::HalfTurn {
            goal: spec.keys[turn.segment].clone(),
            degrees: turn.angle.to_degrees(),
            previous: previous(turn.segment),
        }
    })?;
    let angular: Vec<usize> = rows
        .iter()
        .filter(|r| r.is_angular())
        .map(|r| r.index() - 3)
        .collect();
    if let [axis] = angular[..] {
        // one orientation row (a planar arm's rz): only turns about its world axis are reachable
        for (k, phi) in path.turns().iter().enumerate() {
            let off_axis = (0..3)
                .filter(|&i| i != axis)
                .map(|i| phi[i].abs())
                .fold(0.0, f64::max);
            if off_axis > 1e-6 {
                return Err(KeyError::OffAxis {
                    goal: spec.keys[k].clone(),
                    axis: ["x", "y", "z"][axis],
                    previous: previous(k),
                    turn: [phi.x, phi.y, phi.z],
                    off_axis,
                });
            }
        }
    }
    Ok(Box::new(Oriented {
        position: trajectory,
        orientation: path,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rbd_control::trajectory::{OrientationSample, Trajectory};

    fn sample(t: &dyn Trajectory, at: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = t.dim();
        let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        t.sample(at, &mut p, &mut v, &mut a);
        (p, v, a)
    }

    #[test]
    fn oriented_trajectories_carry_both_motions() {
        use nalgebra::Rotation3;
        let line: SharedTrajectory = Box::new(QuinticLine::new(vec![0.0; 3], vec![1.0; 3], 1.0));
        let goal = *Rotation3::from_euler_angles(0.0, 0.0, 0.5).matrix();
        let spec = OrientationSpec {
            goals: vec![goal],
            durations: vec![2.0],
            keys: vec!["orientation.goal_rpy_deg".into()],
        };
        let rows = [TaskRow::LinearX, TaskRow::LinearY, TaskRow::AngularZ];
        let both = with_orientation(line, Some(&spec), &Matrix3::identity(), &rows).unwrap();
        assert_eq!((both.dim(), both.duration()), (3, 2.0));
        let mut out = OrientationSample::default();
        assert!(both.sample_orientation(1.0, &mut out));
        assert!((out.angular_velocity.z - 0.5 * 30.0 * 0.0625 / 2.0).abs() < 1e-15);
        let (p, _, _) = sample(both.as_ref(), 1.0);
        assert_eq!(p, vec![1.0; 3]);
        // without the key, nothing changes; a single rz row cannot reach a tilt
        let line: SharedTrajectory = Box::new(QuinticLine::new(vec![0.0; 3], vec![1.0; 3], 1.0));
        assert!(
            !with_orientation(line, None, &Matrix3::identity(), &rows)
                .unwrap()
                .sample_orientation(0.5, &mut out)
        );
        let tilt = OrientationSpec {
            goals: vec![*Rotation3::from_euler_angles(0.1, 0.0, 0.5).matrix()],
            ..spec
        };
        let line: SharedTrajectory = Box::new(QuinticLine::new(vec![0.0; 3], vec![1.0; 3], 1.0));
        let e = with_orientation(line, Some(&tilt), &Matrix3::identity(), &rows)
            .err()
            .unwrap();
        assert!(matches!(&e, KeyError::OffAxis { axis: "z", .. }), "{e}");
        let e = e.to_string();
        assert!(
            e.contains("`orientation.goal_rpy_deg`") && e.contains("world z axis"),
            "{e}"
        );
    }
}
