//! A circular arc about a centre: the start point turned by an angle θ(t) that follows the
//! minimum-jerk profile, in the task's plane (2 position rows) or about a unit normal (3 rows).
//!
//! With r = x − c the radius vector, n the unit normal (the plane's z for 2 rows) and
//! θ̇, θ̈ the profile's rate and acceleration:
//! `ẋ = θ̇ n × r`, `ẍ = θ̈ n × r + θ̇² n × (n × r)` (tangential and centripetal terms).
//! A full circle is an angle of 2π.

use nalgebra::{Rotation3, Unit, Vector3};

use super::hermite::minimum_jerk;
use super::motion::Trajectory;

/// An arc from `start` about `center`, through `angle` rad over `duration` s.
#[derive(Clone, Debug, PartialEq)]
pub struct Arc {
    dim: usize,
    center: Vector3<f64>,
    radius: Vector3<f64>,
    normal: Unit<Vector3<f64>>,
    angle: f64,
    duration: f64,
}

impl Arc {
    /// `start` and `center` with 2 or 3 coordinates; `normal` (3 rows only; need not be unit)
    /// the rotation axis, right-handed: a positive `angle` turns counter-clockwise about it.
    /// The radius vector `start − center` is projected onto the plane normal to the axis, so
    /// the arc is a circle whatever the start; `None` if the normal is zero or 2 ≠ dim ≠ 3.
    pub fn new(
        start: &[f64],
        center: &[f64],
        normal: Option<[f64; 3]>,
        angle: f64,
        duration: f64,
    ) -> Option<Self> {
        let dim = start.len();
        let lift = |v: &[f64]| match v.len() {
            2 => Some(Vector3::new(v[0], v[1], 0.0)),
            3 => Some(Vector3::new(v[0], v[1], v[2])),
            _ => None,
        };
        let (s, c) = (lift(start)?, lift(center)?);
        let normal = match (dim, normal) {
            (2, _) => Vector3::z_axis(),
            (_, Some(n)) => Unit::try_new(Vector3::from(n), 1e-12)?,
            (_, None) => return None,
        };
        let r = s - c;
        let radius = r - normal.into_inner() * normal.dot(&r);
        Some(Self {
            dim,
            center: s - radius,
            radius,
            normal,
            angle,
            duration,
        })
    }
}

impl Trajectory for Arc {
    fn dim(&self) -> usize {
        self.dim
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        let (s, ds, dds) = minimum_jerk(t, self.duration);
        let (theta, rate, accel) = (self.angle * s, self.angle * ds, self.angle * dds);
        let r = Rotation3::from_axis_angle(&self.normal, theta) * self.radius;
        let n = self.normal.into_inner();
        let tangent = n.cross(&r);
        let x = self.center + r;
        let v = tangent * rate;
        let a = tangent * accel + n.cross(&tangent) * (rate * rate);
        for i in 0..self.dim {
            position[i] = x[i];
            velocity[i] = v[i];
            acceleration[i] = a[i];
        }
    }
}
