//! The exponential and logarithm of SE(3) for twists `[linear; angular]`: how a free-flyer's
//! position coordinates move along a constant body velocity (Pinocchio's `exp6`, `log6`;
//! Murray, Li & Sastry, §2.3, and Sola et al., "A micro Lie theory", App. D).
//!
//! With `θ = |ω|` and `W = [ω]×`, `exp([v; ω]) = (exp₃(ω), V(ω) v)` with
//! `V = I + (1 − cos θ)/θ² W + (θ − sin θ)/θ³ W²`, and `log` inverts it with
//! `V⁻¹ = I − ½ W + (1/θ²)(1 − (θ/2) cot(θ/2)) W²`. The coefficients are written without
//! cancellation (`(1 − cos θ)/θ² = ½ sinc²(θ/2)`) or, below [`SERIES_ANGLE`], taken from their
//! Taylor series: the closed forms of the other two subtract nearly equal numbers there.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::spatial::{Motion, skew};

/// Below this angle (rad) `(θ − sin θ)/θ³` and `(1 − (θ/2) cot(θ/2))/θ²` come from their
/// Taylor series to θ⁶: at 0.1 the first dropped term is below 1e-16 of the value, and above
/// it the closed forms lose fewer than four digits to cancellation (3e-13 relative).
const SERIES_ANGLE: f64 = 0.1;

/// `V(ω)` (see the module documentation).
fn left_jacobian(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    let t = t2.sqrt();
    let w = skew(omega);
    let half = 0.5 * t;
    // (1 − cos θ)/θ² = ½ (sin(θ/2) / (θ/2))², without cancellation
    let a = if half == 0.0 {
        0.5
    } else {
        0.5 * (half.sin() / half).powi(2)
    };
    let b = if t < SERIES_ANGLE {
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362_880.0
    } else {
        (t - t.sin()) / (t2 * t)
    };
    Matrix3::identity() + w * a + w * w * b
}

/// `V(ω)⁻¹` (see the module documentation).
fn left_jacobian_inverse(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    let t = t2.sqrt();
    let w = skew(omega);
    let c = if t < SERIES_ANGLE {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30_240.0 + t2 * t2 * t2 / 1_209_600.0
    } else {
        let half = 0.5 * t;
        (1.0 - half * half.cos() / half.sin()) / t2
    };
    Matrix3::identity() - w * 0.5 + w * w * c
}

/// `exp(twist)`: the rotation (as a unit quaternion) and the translation (m) reached from the
/// identity moving at the constant body twist `twist` for one second.
pub(crate) fn exp6(twist: &Motion) -> (UnitQuaternion<f64>, Vector3<f64>) {
    let rotation = UnitQuaternion::from_scaled_axis(twist.angular);
    (rotation, left_jacobian(&twist.angular) * twist.linear)
}

/// `log(rotation, translation)`: the constant body twist that reaches the placement in one
/// second from the identity, with a rotation angle in [0, π].
pub(crate) fn log6(rotation: &UnitQuaternion<f64>, translation: &Vector3<f64>) -> Motion {
    let omega = rotation.scaled_axis();
    Motion::new(left_jacobian_inverse(&omega) * translation, omega)
}

/// `dexp⁻¹` of the local coordinates ξ (`M = M₀ exp(ξ)`) applied to the body twist `v`, to the
/// order Runge–Kutta–Munthe-Kaas methods of order 4 need: `ξ̇ = v + ½ ξ × v + 1/12 ξ × (ξ × v)`
/// (× the motion cross product, the Lie bracket of se(3)).
pub(crate) fn dexp_inv(xi: &Motion, v: &Motion) -> Motion {
    let bracket = xi.cross_motion(v);
    *v + bracket.scale(0.5) + xi.cross_motion(&bracket).scale(1.0 / 12.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_inverts_exp_at_small_and_large_angles() {
        for scale in [0.0, 1e-9, 1e-5, 1e-4, 2e-4, 0.0999, 0.1001, 0.3, 1.5, 3.0] {
            let twist = Motion::new(
                Vector3::new(0.4, -1.2, 0.7),
                Vector3::new(-0.3, 0.5, 0.8).normalize() * scale,
            );
            let (r, p) = exp6(&twist);
            let back = log6(&r, &p);
            assert!(
                (back - twist).to_vector6().norm() < 1e-14,
                "{scale}: {back:?}"
            );
        }
    }

    /// The closed form of V and the series agree where they meet, and V is the integral of the
    /// rotation: `V v = ∫₀¹ exp(s ω) v ds`.
    #[test]
    fn v_is_the_integral_of_the_rotation() {
        let v = Vector3::new(0.4, -1.2, 0.7);
        for omega in [
            Vector3::new(0.0, 0.0, 1e-4),
            Vector3::new(0.0, 0.0, 0.0999),
            Vector3::new(0.0, 0.0, 0.1001),
            Vector3::new(0.3, -1.1, 0.6),
        ] {
            let steps = 2000;
            let integral = (0..steps)
                .map(|k| {
                    let s = (k as f64 + 0.5) / steps as f64;
                    UnitQuaternion::from_scaled_axis(omega * s) * v
                })
                .sum::<Vector3<f64>>()
                / steps as f64;
            assert!((left_jacobian(&omega) * v - integral).norm() < 1e-7);
            let inverse = left_jacobian_inverse(&omega) * left_jacobian(&omega);
            assert!((inverse - Matrix3::identity()).norm() < 1e-14);
        }
    }
}
