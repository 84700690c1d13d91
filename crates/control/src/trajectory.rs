//! Desired task-space motions x_d(t), ẋ_d(t), ẍ_d(t).
//!
//! A [`Trajectory`] fills caller-owned slices (no allocation per sample). Straight lines:
//! [`BangBangLine`] (the paper's constant acceleration, then its negative) and [`QuinticLine`]
//! (minimum jerk); [`Waypoints`] (minimum-jerk segments through points), [`Arc`] (circles and
//! arcs) and [`Sampled`] (samples from a CSV file, quintic Hermite between them). After its
//! duration a trajectory holds its end point at rest.
//!
//! The orientation rows of a task follow an [`OrientationPath`] (SLERP through goal
//! orientations) when the trajectory carries one ([`Oriented`]);
//! otherwise they hold the start orientation ([`Trajectory::sample_orientation`] is `false`).

mod arc;
pub mod hermite;
mod motion;
mod sampled;
mod slerp;
mod waypoints;

pub use arc::Arc;
pub use motion::{OrientationSample, SharedTrajectory, Trajectory};
pub use sampled::{Sampled, SampledError};
pub use slerp::{HalfTurn, MAX_SEGMENT_ANGLE, OrientationPath};
pub use waypoints::Waypoints;

/// A position trajectory and an orientation path for the task's orientation rows, both from
/// t = 0; it lasts as long as the longer of the two (the other holds its end at rest).
pub struct Oriented {
    /// The motion of the position rows.
    pub position: SharedTrajectory,
    /// The motion of the orientation rows.
    pub orientation: OrientationPath,
}

impl Trajectory for Oriented {
    fn dim(&self) -> usize {
        self.position.dim()
    }

    fn duration(&self) -> f64 {
        self.position.duration().max(self.orientation.duration())
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        self.position.sample(t, position, velocity, acceleration);
    }

    fn sample_orientation(&self, t: f64, out: &mut OrientationSample) -> bool {
        self.orientation.sample(t, out);
        true
    }
}

/// A straight line from `start`, accelerating at `acceleration` for the first half of
/// `duration` and at its negative for the second half: zero start and end velocity, and
/// `end = start + acceleration · duration² / 4`.
#[derive(Clone, Debug, PartialEq)]
pub struct BangBangLine {
    start: Vec<f64>,
    acceleration: Vec<f64>,
    duration: f64,
}

impl BangBangLine {
    /// From the start point and the first half's acceleration (m/s²), over `duration` s.
    pub fn from_acceleration(start: Vec<f64>, acceleration: Vec<f64>, duration: f64) -> Self {
        debug_assert_eq!(start.len(), acceleration.len());
        Self {
            start,
            acceleration,
            duration,
        }
    }

    /// From the start and end points, over `duration` s.
    pub fn from_end(start: Vec<f64>, end: &[f64], duration: f64) -> Self {
        let acceleration = start
            .iter()
            .zip(end)
            .map(|(s, e)| 4.0 * (e - s) / (duration * duration))
            .collect();
        Self::from_acceleration(start, acceleration, duration)
    }

    /// The end point.
    pub fn end(&self) -> Vec<f64> {
        let quarter = self.duration * self.duration / 4.0;
        self.start
            .iter()
            .zip(&self.acceleration)
            .map(|(s, a)| s + a * quarter)
            .collect()
    }
}

impl Trajectory for BangBangLine {
    fn dim(&self) -> usize {
        self.start.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        let half = 0.5 * self.duration;
        let t = t.clamp(0.0, self.duration);
        for k in 0..self.start.len() {
            let a = self.acceleration[k];
            let (p, v, acc) = if t <= half {
                (0.5 * a * t * t, a * t, a)
            } else {
                // second half: decelerate from the midpoint speed a·T/2
                let s = t - half;
                let v_mid = a * half;
                (
                    0.5 * a * half * half + v_mid * s - 0.5 * a * s * s,
                    v_mid - a * s,
                    -a,
                )
            };
            position[k] = self.start[k] + p;
            velocity[k] = v;
            acceleration[k] = if t >= self.duration { 0.0 } else { acc };
        }
    }
}

/// A straight line from `start` to `end` along the minimum-jerk profile
/// `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, τ = t / duration: zero velocity and acceleration at both ends.
#[derive(Clone, Debug, PartialEq)]
pub struct QuinticLine {
    start: Vec<f64>,
    end: Vec<f64>,
    duration: f64,
}

impl QuinticLine {
    /// From the start and end points, over `duration` s.
    pub fn new(start: Vec<f64>, end: Vec<f64>, duration: f64) -> Self {
        debug_assert_eq!(start.len(), end.len());
        Self {
            start,
            end,
            duration,
        }
    }
}

impl Trajectory for QuinticLine {
    fn dim(&self) -> usize {
        self.start.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        let d = self.duration;
        let tau = (t / d).clamp(0.0, 1.0);
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
        let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / d;
        let dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (d * d);
        for k in 0..self.start.len() {
            let delta = self.end[k] - self.start[k];
            position[k] = self.start[k] + s * delta;
            velocity[k] = ds * delta;
            acceleration[k] = dds * delta;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};
    use rbd_jacobian::orientation_error;

    fn sample(t: &dyn Trajectory, at: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = t.dim();
        let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        t.sample(at, &mut p, &mut v, &mut a);
        (p, v, a)
    }

    /// Velocity is the derivative of position, acceleration that of velocity.
    fn check_derivatives(t: &dyn Trajectory) {
        let h = 1e-6;
        for k in 1..50 {
            let at = t.duration() * k as f64 / 50.0 + 1e-4;
            let (p0, v0, a0) = sample(t, at);
            let (pp, vp, _) = sample(t, at + h);
            let (pm, vm, _) = sample(t, at - h);
            for i in 0..t.dim() {
                assert!(
                    ((pp[i] - pm[i]) / (2.0 * h) - v0[i]).abs() < 1e-6,
                    "velocity at {at}"
                );
                assert!(
                    ((vp[i] - vm[i]) / (2.0 * h) - a0[i]).abs() < 1e-5,
                    "acceleration at {at}"
                );
                let _ = p0[i];
            }
        }
    }

    #[test]
    fn paper_bang_bang_line_covers_its_distance() {
        // ẍ_d = (2, −1) for 1.4 s then (−2, 1) for 1.4 s: 1.96 m and 0.98 m per half.
        let line = BangBangLine::from_acceleration(vec![-1.0, 2.0], vec![2.0, -1.0], 2.8);
        let (p, v, a) = sample(&line, 1.4);
        assert!((p[0] - (-1.0 + 1.96)).abs() < 1e-12 && (p[1] - (2.0 - 0.98)).abs() < 1e-12);
        assert!((v[0] - 2.8).abs() < 1e-12 && (v[1] + 1.4).abs() < 1e-12);
        assert_eq!(a, vec![2.0, -1.0]);
        let (p, v, a) = sample(&line, 2.8);
        assert!(
            (p[0] - 2.92).abs() < 1e-12 && (p[1] - 0.04).abs() < 1e-12,
            "{p:?}"
        );
        assert!(v.iter().all(|v| v.abs() < 1e-12));
        assert_eq!(a, vec![0.0, 0.0]);
        let (_, _, a) = sample(&line, 2.0);
        assert_eq!(a, vec![-2.0, 1.0]);
        let end = line.end();
        assert!((end[0] - 2.92).abs() < 1e-12 && (end[1] - 0.04).abs() < 1e-12);
        check_derivatives(&line);
    }

    #[test]
    fn bang_bang_from_end_reaches_it() {
        let line = BangBangLine::from_end(vec![0.1, 0.2, 0.3], &[0.5, -0.2, 0.3], 1.5);
        let (p, _, _) = sample(&line, 1.5);
        assert!(
            (p[0] - 0.5).abs() < 1e-12 && (p[1] + 0.2).abs() < 1e-12 && (p[2] - 0.3).abs() < 1e-12
        );
    }

    #[test]
    fn waypoints_pass_through_their_points_at_rest() {
        let path = Waypoints::new(
            vec![0.0, 0.0, 0.5],
            vec![
                vec![0.3, 0.1, 0.5],
                vec![0.3, -0.2, 0.7],
                vec![0.0, 0.0, 0.5],
            ],
            &[0.7, 1.1, 0.4],
        );
        assert!((path.duration() - 2.2).abs() < 1e-15);
        for (t, point) in [
            (0.7, [0.3, 0.1, 0.5]),
            (1.8, [0.3, -0.2, 0.7]),
            (2.2, [0.0, 0.0, 0.5]),
        ] {
            let (p, v, a) = sample(&path, t);
            for i in 0..3 {
                assert!((p[i] - point[i]).abs() < 1e-12, "{p:?} at {t}");
                assert!(v[i].abs() < 1e-12 && a[i].abs() < 1e-9, "rest at {t}");
            }
        }
        check_derivatives(&path);
    }

    #[test]
    fn arcs_stay_on_their_circle() {
        // a quarter circle in the plane and a full circle about a tilted axis in space
        let planar = Arc::new(
            &[1.0, 0.0],
            &[0.0, 0.0],
            None,
            std::f64::consts::FRAC_PI_2,
            1.0,
        )
        .unwrap();
        let (p, v, _) = sample(&planar, 1.0);
        assert!(
            p[0].abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15 && v.iter().all(|x| x.abs() < 1e-12)
        );
        check_derivatives(&planar);
        let spatial = Arc::new(
            &[0.4, 0.1, 0.6],
            &[0.3, 0.0, 0.5],
            Some([1.0, -1.0, 2.0]),
            std::f64::consts::TAU,
            2.0,
        )
        .unwrap();
        // the start and the half-way point of a full circle are diametrically opposite
        let (x0, _, _) = sample(&spatial, 0.0);
        let (x1, _, _) = sample(&spatial, 1.0);
        let centre: Vec<f64> = x0.iter().zip(&x1).map(|(a, b)| 0.5 * (a + b)).collect();
        let radius = |p: &[f64]| {
            p.iter()
                .zip(&centre)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let r0 = radius(&sample(&spatial, 0.0).0);
        for k in 0..=20 {
            let (p, _, _) = sample(&spatial, 0.1 * k as f64);
            assert!(
                (radius(&p) - r0).abs() < 1e-12,
                "off the circle at {}",
                0.1 * k as f64
            );
        }
        let (end, _, _) = sample(&spatial, 2.0);
        let (start, _, _) = sample(&spatial, 0.0);
        assert!(
            end.iter().zip(&start).all(|(a, b)| (a - b).abs() < 1e-12),
            "full circle"
        );
        check_derivatives(&spatial);
        assert!(Arc::new(&[1.0, 0.0, 0.0], &[0.0; 3], None, 1.0, 1.0).is_none());
        assert!(Arc::new(&[1.0, 0.0, 0.0], &[0.0; 3], Some([0.0; 3]), 1.0, 1.0).is_none());
    }

    #[test]
    fn sampled_trajectories_meet_their_samples() {
        let csv = "t,x,vx,ax,y,vy,ay\n0,0,0,0,1,0,0\n0.5,0.2,0.6,0,1.1,0,-1\n1.2,0.5,0,0,1.0,0,0\n";
        let path = Sampled::from_csv(csv, 2).unwrap();
        assert_eq!(path.start(), vec![0.0, 1.0]);
        let (p, v, a) = sample(&path, 0.5);
        assert!((p[0] - 0.2).abs() < 1e-14 && (v[0] - 0.6).abs() < 1e-12 && a[0].abs() < 1e-10);
        assert!((p[1] - 1.1).abs() < 1e-14 && v[1].abs() < 1e-12 && (a[1] + 1.0).abs() < 1e-10);
        check_derivatives(&path);
        for (bad, why) in [
            ("t,x,vx\n0,0,0\n", "line 1: expected 4 columns"),
            ("t,x,vx,ax\n0.1,0,0,0\n1,0,0,0\n", "first time must be 0"),
            (
                "t,x,vx,ax\n0,0,0,0\n0,1,0,0\n",
                "line 3: times must increase",
            ),
            (
                "t,x,vx,ax\n0,0,0,0\n1,a,0,0\n",
                "line 3: expected 4 numbers",
            ),
            ("t,x,vx,ax\n0,0,0,0\n", "at least two rows"),
            ("", "empty"),
        ] {
            let e = Sampled::from_csv(bad, 1).unwrap_err();
            assert!(e.to_string().contains(why), "{e}");
        }
    }

    fn orientation(path: &OrientationPath, t: f64) -> OrientationSample {
        let mut out = OrientationSample::default();
        path.sample(t, &mut out);
        out
    }

    /// ω_d = log(R(t+h) R(t−h)ᵀ) / 2h and α_d = (ω(t+h) − ω(t−h)) / 2h, at 400 times and at
    /// the joins of the segments. At a join (and at both ends) the jerk steps from one
    /// segment's to the next's (60 σ‴ / d³ per unit angle), so the central difference of ω is
    /// off by at most `h · jerk` there: O(h), where a step in α would leave an O(1) error.
    fn check_orientation_derivatives(path: &OrientationPath, joins: &[f64], kink: f64) {
        let h = 1e-6;
        let times = (0..=400)
            .map(|k| path.duration() * k as f64 / 400.0)
            .chain(joins.iter().copied());
        for t in times {
            let (p, m, c) = (
                orientation(path, t + h),
                orientation(path, t - h),
                orientation(path, t),
            );
            let omega = orientation_error(&p.rotation, &m.rotation) / (2.0 * h);
            let alpha = (p.angular_velocity - m.angular_velocity) / (2.0 * h);
            assert!(
                (omega - c.angular_velocity).norm() < 1e-8 * (1.0 + c.angular_velocity.norm()),
                "ω at {t}: {omega} vs {}",
                c.angular_velocity
            );
            assert!(
                (alpha - c.angular_acceleration).norm()
                    < 1e-6 * (1.0 + c.angular_acceleration.norm()) + h * kink,
                "α at {t}: {alpha} vs {}",
                c.angular_acceleration
            );
            // R_d stays a rotation
            assert!((c.rotation * c.rotation.transpose() - Matrix3::identity()).norm() < 1e-14);
        }
    }

    #[test]
    fn orientation_paths_have_their_derivatives_and_reach_their_goals() {
        use nalgebra::Rotation3;
        use rbd_jacobian::orientation_error;
        let start = *Rotation3::from_euler_angles(0.3, -0.7, 2.0).matrix();
        let goals = [
            *Rotation3::from_euler_angles(0.0, std::f64::consts::PI, 0.0).matrix(),
            *Rotation3::from_euler_angles(1.2, 0.4, -0.5).matrix(),
            *Rotation3::from_euler_angles(-0.2, 0.1, 0.9).matrix(),
        ];
        let path = OrientationPath::new(start, &goals, &[0.8, 1.3, 0.5]).unwrap();
        assert!((path.duration() - 2.6).abs() < 1e-15);
        // the largest jerk step: 60 |φ| / d³ of the shortest, widest segment
        let kink = path
            .turns()
            .iter()
            .zip([0.8, 1.3, 0.5])
            .map(|(phi, d): (&Vector3<f64>, f64)| 60.0 * phi.norm() / (d * d * d))
            .fold(0.0, f64::max)
            * 2.0;
        check_orientation_derivatives(&path, &[0.8, 2.1, 0.8 - 1e-9, 2.1 + 1e-9], kink);
        for (t, goal) in [
            (0.0, start),
            (0.8, goals[0]),
            (2.1, goals[1]),
            (2.6, goals[2]),
        ] {
            let s = orientation(&path, t);
            assert!(
                orientation_error(&goal, &s.rotation).norm() < 1e-14,
                "goal at {t}"
            );
            assert!(s.angular_velocity.norm() < 1e-12, "rest at {t}");
            assert!(s.angular_acceleration.norm() < 1e-9, "rest at {t}");
        }
        // mid-segment: ω_d is along the segment's fixed axis, the rotation between its ends
        let axis = orientation_error(&goals[1], &goals[0]);
        let w = orientation(&path, 1.1).angular_velocity;
        assert!(w.cross(&axis).norm() < 1e-12 * w.norm() * axis.norm() && w.dot(&axis) > 0.0);
        // held after the end and before the start
        let after = orientation(&path, 5.0);
        assert!(orientation_error(&goals[2], &after.rotation).norm() < 1e-14);
        assert_eq!(after.angular_velocity, Vector3::zeros());
        let before = orientation(&path, -1.0);
        assert!(orientation_error(&start, &before.rotation).norm() < 1e-15);
        // half a turn has no unique shortest rotation: refused, naming the segment
        let yaw = |a: f64| *Rotation3::from_euler_angles(0.0, 0.0, a).matrix();
        let e = OrientationPath::new(
            Matrix3::identity(),
            &[yaw(1.0), yaw(1.0 + std::f64::consts::PI)],
            &[1.0; 2],
        )
        .unwrap_err();
        assert_eq!(e.segment, 1);
        assert!((e.angle - std::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn quintic_line_starts_and_ends_at_rest() {
        let line = QuinticLine::new(vec![0.0, 1.0], vec![1.0, -1.0], 2.0);
        let (p, v, a) = sample(&line, 0.0);
        assert_eq!(p, vec![0.0, 1.0]);
        assert!(v.iter().chain(&a).all(|x| x.abs() < 1e-15));
        let (p, v, a) = sample(&line, 2.0);
        assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] + 1.0).abs() < 1e-15);
        assert!(v.iter().chain(&a).all(|x| x.abs() < 1e-12));
        let (p, _, _) = sample(&line, 1.0);
        assert!((p[0] - 0.5).abs() < 1e-15, "symmetric profile");
        check_derivatives(&line);
    }
}
