//! A path through waypoints: one minimum-jerk segment per pair of consecutive points, each with
//! its own duration, at rest at every waypoint.
//!
//! Rest-to-rest segments are chosen over a spline through the points with non-zero speeds at
//! the waypoints: each segment is then the straight line between its points (no overshoot
//! between waypoints, which a spline has), and a segment's duration alone sets its speed.

use super::hermite::minimum_jerk;
use super::motion::Trajectory;

/// Straight minimum-jerk segments start → `points[0]` → `points[1]` → …, segment k lasting
/// `durations[k]` s.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    /// The start followed by the waypoints.
    points: Vec<Vec<f64>>,
    /// Start time of each segment, s, and the end time last.
    times: Vec<f64>,
}

impl Waypoints {
    /// From the start point, the waypoints (each of the start's length) and one positive
    /// duration (s) per segment (`points.len()`).
    pub fn new(start: Vec<f64>, points: Vec<Vec<f64>>, durations: &[f64]) -> Self {
        debug_assert_eq!(points.len(), durations.len());
        let mut times = vec![0.0];
        for d in durations {
            times.push(times.last().unwrap() + d);
        }
        let mut all = vec![start];
        all.extend(points);
        Self { points: all, times }
    }
}

impl Trajectory for Waypoints {
    fn dim(&self) -> usize {
        self.points[0].len()
    }

    fn duration(&self) -> f64 {
        *self.times.last().unwrap()
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        let k = segment_at(&self.times, t);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let (s, ds, dds) = minimum_jerk(t - t0, t1 - t0);
        let (from, to) = (&self.points[k], &self.points[k + 1]);
        for i in 0..from.len() {
            let delta = to[i] - from[i];
            position[i] = from[i] + s * delta;
            velocity[i] = ds * delta;
            acceleration[i] = dds * delta;
        }
    }
}

/// The segment holding `t` among segments starting at `times[k]` (the end time last): the last
/// one after the end, the first one before the start.
pub(super) fn segment_at(times: &[f64], t: f64) -> usize {
    let segments = times.len() - 1;
    times[1..segments]
        .iter()
        .take_while(|&&end| t >= end)
        .count()
}
