//! The pointing task: a tool axis `a` (unit vector, tip frame) kept along a desired direction
//! `d` (unit vector, world frame) — two rows, the rotation about `d` left free.
//!
//! **Coordinates.** With the world axis of the tool `u = R a` and a fixed orthonormal basis
//! `(b₁, b₂)` orthogonal to `d` (`(b₁, b₂, d)` right-handed), the task coordinates are the
//! stereographic chart of the unit sphere seen from `−d`, scaled by 2:
//!
//! `xᵢ = 2 (bᵢ · u) / (1 + d · u)`, i = 1, 2,  `|x| = 2 tan(θ/2)` (θ the angle from u to d).
//!
//! x = 0 only at `u = d`, and the chart covers every axis but the opposite one `u = −d`, so a
//! PD law on `e = −x` turns the axis towards `d` from anywhere else (a projection `bᵢ · u`
//! alone also vanishes at `u = −d` and would drive a far axis there). Near alignment
//! `x ≈ θ` in rad, so the gains mean what they mean for an orientation row.
//!
//! **Jacobian.** With ω the world angular velocity (`J_ω q̇`), `u̇ = ω × u`; with `pᵢ = bᵢ · u`
//! and `s = 1 + d · u`, `ṗᵢ = (u × bᵢ) · ω`, `ṡ = (u × d) · ω`, and
//!
//! `ẋᵢ = 2 (ṗᵢ s − pᵢ ṡ) / s²`, so row i of J is `2 [s (u × bᵢ) − pᵢ (u × d)]ᵀ J_ω / s²`.
//!
//! At alignment (s = 2, p = 0) the rows are `(d × b₁, d × b₂) J_ω = (b₂, −b₁) J_ω`: two
//! orthonormal directions times J_ω, as well-conditioned as J_ω itself.
//!
//! **Bias J̇q̇.** With α₀ = the angular part of the frame bias acceleration (α at q̈ = 0),
//! `ü₀ = α₀ × u + ω × (ω × u)`, `p̈ᵢ = bᵢ · ü₀`, `s̈ = d · ü₀`:
//!
//! `ẍᵢ = 2 [p̈ᵢ / s − (2 ṗᵢ ṡ + pᵢ s̈) / s² + 2 pᵢ ṡ² / s³]`.
//!
//! Everything here is fixed-size and allocates nothing.

use nalgebra::{Matrix3, Vector3};

use crate::error::JacobianError;

/// A pointing objective: tool axis `a` (tip frame) along direction `d` (world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pointing {
    axis: Vector3<f64>,
    direction: Vector3<f64>,
    basis: [Vector3<f64>; 2],
}

/// The state of the pointing coordinates at one instant: u, p, s and their rates.
struct Chart {
    u: Vector3<f64>,
    p: [f64; 2],
    s: f64,
}

impl Pointing {
    /// Tool axis `axis` (tip frame) along `direction` (world frame); both are normalised and
    /// must be finite and non-zero. `frame` names the task frame in errors.
    pub fn new(frame: &str, axis: [f64; 3], direction: [f64; 3]) -> Result<Self, JacobianError> {
        let unit = |v: [f64; 3], what: &'static str| -> Result<Vector3<f64>, JacobianError> {
            let v = Vector3::from(v);
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(JacobianError::NonFinite { what, value: *x });
            }
            let norm = v.norm();
            if norm < 1e-9 {
                return Err(JacobianError::ZeroPointingVector {
                    frame: frame.to_owned(),
                    what,
                });
            }
            Ok(v / norm)
        };
        let axis = unit(axis, "pointing axis")?;
        let direction = unit(direction, "pointing direction")?;
        // b₁ from the world axis least aligned with d, so that it is far from parallel to d
        let k = direction.iamin();
        let b1 = Vector3::ith(k, 1.0).cross(&direction).normalize();
        let b2 = direction.cross(&b1);
        Ok(Self {
            axis,
            direction,
            basis: [b1, b2],
        })
    }

    /// The tool axis `a`, unit, tip frame.
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }

    /// The desired direction `d`, unit, world frame.
    pub fn direction(&self) -> Vector3<f64> {
        self.direction
    }

    /// The basis `(b₁, b₂)` of the plane orthogonal to `d` the coordinates are taken in.
    pub fn basis(&self) -> [Vector3<f64>; 2] {
        self.basis
    }

    fn chart(&self, rotation: &Matrix3<f64>) -> Chart {
        let u = rotation * self.axis;
        Chart {
            u,
            p: [self.basis[0].dot(&u), self.basis[1].dot(&u)],
            s: 1.0 + self.direction.dot(&u),
        }
    }

    /// The coordinates `x = 2 (b · u) / (1 + d · u)` (dimensionless, ≈ rad near alignment)
    /// for the tip-frame orientation `rotation` (tip axes in world coordinates). Infinite at
    /// `u = −d` exactly.
    pub fn coordinates(&self, rotation: &Matrix3<f64>) -> [f64; 2] {
        let c = self.chart(rotation);
        [2.0 * c.p[0] / c.s, 2.0 * c.p[1] / c.s]
    }

    /// The angle θ between the tool axis and `d`, rad (0…π).
    pub fn angle(&self, rotation: &Matrix3<f64>) -> f64 {
        let u = rotation * self.axis;
        u.cross(&self.direction)
            .norm()
            .atan2(u.dot(&self.direction))
    }

    /// The two row vectors `gᵢ` with `ẋᵢ = gᵢ · ω` (ω world angular velocity, rad/s): row i
    /// of the task Jacobian is `gᵢᵀ J_ω`.
    pub fn angular_rows(&self, rotation: &Matrix3<f64>) -> [Vector3<f64>; 2] {
        let c = self.chart(rotation);
        let ud = c.u.cross(&self.direction);
        let row = |i: usize| (c.u.cross(&self.basis[i]) * c.s - ud * c.p[i]) * (2.0 / (c.s * c.s));
        [row(0), row(1)]
    }

    /// The rate ẋ for world angular velocity `omega` (rad/s), 1/s.
    pub fn velocity(&self, rotation: &Matrix3<f64>, omega: &Vector3<f64>) -> [f64; 2] {
        let [g1, g2] = self.angular_rows(rotation);
        [g1.dot(omega), g2.dot(omega)]
    }

    /// The bias J̇q̇ of the two rows (1/s²) for world angular velocity `omega` (rad/s) and the
    /// frame's angular acceleration at q̈ = 0, `alpha0` (rad/s², world axes).
    pub fn bias(
        &self,
        rotation: &Matrix3<f64>,
        omega: &Vector3<f64>,
        alpha0: &Vector3<f64>,
    ) -> [f64; 2] {
        let c = self.chart(rotation);
        let du = omega.cross(&c.u);
        let ddu = alpha0.cross(&c.u) + omega.cross(&du);
        let (ds, dds) = (self.direction.dot(&du), self.direction.dot(&ddu));
        let s = c.s;
        let row = |i: usize| {
            let (dp, ddp) = (self.basis[i].dot(&du), self.basis[i].dot(&ddu));
            2.0 * (ddp / s - (2.0 * dp * ds + c.p[i] * dds) / (s * s)
                + 2.0 * c.p[i] * ds * ds / (s * s * s))
        };
        [row(0), row(1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn coordinates_are_twice_the_half_angle_tangent_and_rows_orthonormal_at_alignment() {
        let p = Pointing::new("tip", [0.0, 0.0, 2.0], [1.0, -1.0, 0.5]).unwrap();
        for theta in [0.0, 0.3, 1.5, 3.0] {
            // rotate the tool z axis away from d by θ about b₁
            let align = Rotation3::rotation_between(&Vector3::z(), &p.direction()).unwrap();
            let r = Rotation3::new(p.basis()[0] * theta) * align;
            let x = p.coordinates(r.matrix());
            let norm = x[0].hypot(x[1]);
            assert!(
                (norm - 2.0 * (theta / 2.0).tan()).abs() < 1e-12,
                "{theta}: {x:?}"
            );
            assert!((p.angle(r.matrix()) - theta).abs() < 1e-12);
            if theta == 0.0 {
                let [g1, g2] = p.angular_rows(r.matrix());
                assert!((g1.norm() - 1.0).abs() < 1e-12 && (g2.norm() - 1.0).abs() < 1e-12);
                assert!(g1.dot(&g2).abs() < 1e-12 && g1.dot(&p.direction()).abs() < 1e-12);
            }
        }
        assert!(matches!(
            Pointing::new("tip", [0.0; 3], [0.0, 0.0, 1.0]),
            Err(JacobianError::ZeroPointingVector { .. })
        ));
    }
}
