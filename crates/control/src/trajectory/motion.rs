//! What every desired motion answers: the [`Trajectory`] trait, and the desired orientation of
//! one instant it may fill. Below every trajectory kind, which all implement it.

use nalgebra::{Matrix3, Vector3};

/// A desired motion that threads can share.
pub type SharedTrajectory = Box<dyn Trajectory + Send + Sync>;

/// A desired motion in task space: `dim()` coordinates (m or rad) over `[0, duration()]` s.
pub trait Trajectory {
    /// Number of task coordinates.
    fn dim(&self) -> usize;
    /// Duration of the motion, s.
    fn duration(&self) -> f64;
    /// Desired position, velocity and acceleration at time `t` (s), each of length `dim()`.
    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]);
    /// Writes the desired orientation of the task frame at `t` (s) to `out` and returns `true`
    /// when the trajectory has an orientation path; `false` (the default, `out` untouched)
    /// when the orientation rows hold the start orientation.
    fn sample_orientation(&self, _t: f64, _out: &mut OrientationSample) -> bool {
        false
    }
}

/// The desired orientation at one instant: `world_R_frame`, and its angular velocity (rad/s)
/// and acceleration (rad/s²) in world axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationSample {
    /// Desired rotation of the task frame, frame axes in world coordinates.
    pub rotation: Matrix3<f64>,
    /// Desired angular velocity ω_d, world axes, rad/s.
    pub angular_velocity: Vector3<f64>,
    /// Desired angular acceleration α_d, world axes, rad/s².
    pub angular_acceleration: Vector3<f64>,
}

impl Default for OrientationSample {
    fn default() -> Self {
        Self {
            rotation: Matrix3::identity(),
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }
}
