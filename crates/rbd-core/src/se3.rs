//! The exponential and logarithm of SE(3) for twists `[linear; angular]`: how a free-flyer's
//! position coordinates move along a constant body velocity (Pinocchio's `exp6`, `log6`;
//! Murray, Li & Sastry, §2.3, and Sola et al., "A micro Lie theory", App. D).
//!
//! With `θ = |ω|` and `W = [ω]×`, `exp([v; ω]) = (exp₃(ω), V(ω) v)` with
//! `V = I + (1 − cos θ)/θ² W + (θ − sin θ)/θ³ W²`, and `log` inverts it with
//! `V⁻¹ = I − ½ W + (1/θ²)(1 − (θ/2) cot(θ/2)) W²`. The coefficients are written without
//! cancellation (`(1 − cos θ)/θ² = ½ sinc²(θ/2)`) or, below [`SERIES_ANGLE`], taken from their
//! Taylor series: the closed forms of the other two subtract nearly equal numbers there.

use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3};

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

/// `(θ − sin θ)/θ³`, `(θ²/2 + cos θ − 1)/θ⁴` and `(2θ − 3 sin θ + θ cos θ)/(2θ⁵)`, the
/// coefficients of [`left_jacobian_coupling`]: below [`SERIES_ANGLE`] from their Taylor series
/// to θ⁶, where the closed forms subtract nearly equal numbers.
fn coupling_coefficients(t: f64) -> (f64, f64, f64) {
    if t < SERIES_ANGLE {
        coupling_series(t)
    } else {
        let (sin, cos) = t.sin_cos();
        let t2 = t * t;
        (
            (t - sin) / (t2 * t),
            (0.5 * t2 + cos - 1.0) / (t2 * t2),
            (2.0 * t - 3.0 * sin + t * cos) / (2.0 * t2 * t2 * t),
        )
    }
}

fn coupling_series(t: f64) -> (f64, f64, f64) {
    let t2 = t * t;
    let t4 = t2 * t2;
    (
        1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t4 * t2 / 362_880.0,
        1.0 / 24.0 - t2 / 720.0 + t4 / 40_320.0 - t4 * t2 / 3_628_800.0,
        1.0 / 120.0 - t2 / 2520.0 + t4 / 120_960.0 - t4 * t2 / 9_979_200.0,
    )
}

/// The coupling block `Q(ρ, φ)` of the left Jacobian of SE(3), `J_l(ξ) = [[V(φ), Q], [0, V(φ)]]`
/// for `ξ = [ρ; φ]` (Barfoot, *State Estimation for Robotics*, eq. 7.86): the derivative of
/// exp's translation, `V(φ) ρ`, with respect to φ, folded with the rotation's.
fn left_jacobian_coupling(xi: &Motion) -> Matrix3<f64> {
    let (rho, phi) = (skew(&xi.linear), skew(&xi.angular));
    let t = xi.angular.norm();
    let (c1, c2, c3) = coupling_coefficients(t);
    let phi_rho_phi = phi * rho * phi;
    rho * 0.5
        + (phi * rho + rho * phi + phi_rho_phi) * c1
        + (phi * phi * rho + rho * phi * phi - phi_rho_phi * 3.0) * c2
        + (phi_rho_phi * phi + phi * phi_rho_phi) * c3
}

/// The right Jacobian of exp at the twist `xi` (Pinocchio's `Jexp6`): the 6×6 matrix `J_r` with
/// `exp(ξ + δ) = exp(ξ) exp(J_r δ + O(δ²))`, perturbations `[linear; angular]` in the body
/// frame of `exp(ξ)`. `J_r(ξ) = J_l(−ξ)`.
pub(crate) fn right_jacobian(xi: &Motion) -> Matrix6<f64> {
    let minus = xi.scale(-1.0);
    let v = left_jacobian(&minus.angular);
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&v);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&v);
    j.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&left_jacobian_coupling(&minus));
    j
}

/// The inverse of [`right_jacobian`] (Pinocchio's `Jlog6` at `exp(ξ)`):
/// `log(exp(ξ) exp(δ)) = ξ + J_r(ξ)⁻¹ δ + O(δ²)`, for a rotation angle below 2π. Block
/// triangular: `[[V⁻¹, −V⁻¹ Q V⁻¹], [0, V⁻¹]]` with the blocks of `J_l(−ξ)`.
pub(crate) fn right_jacobian_inverse(xi: &Motion) -> Matrix6<f64> {
    let minus = xi.scale(-1.0);
    let v_inv = left_jacobian_inverse(&minus.angular);
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&v_inv);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&v_inv);
    j.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-(v_inv * left_jacobian_coupling(&minus) * v_inv)));
    j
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

    /// `J_r` against central differences of exp, `J_r⁻¹` its inverse, at angles on both sides
    /// of the series' switch and near π.
    #[test]
    fn right_jacobian_is_the_derivative_of_exp() {
        for scale in [0.0, 1e-6, 0.05, 0.0999, 0.1001, 0.7, 2.0, 3.1] {
            let xi = Motion::new(
                Vector3::new(0.4, -1.2, 0.7),
                Vector3::new(-0.3, 0.5, 0.8).normalize() * scale,
            );
            let jr = right_jacobian(&xi);
            let (r0, p0) = exp6(&xi);
            let h = 1e-6;
            for k in 0..6 {
                let mut plus = xi.to_vector6();
                let mut minus = plus;
                plus[k] += h;
                minus[k] -= h;
                let (rp, pp) = exp6(&Motion::from_vector6(&plus));
                let (rm, pm) = exp6(&Motion::from_vector6(&minus));
                // exp(ξ ± h e_k) = exp(ξ) exp(δ±): δ± = log(exp(ξ)⁻¹ exp(ξ ± h e_k))
                let dp = log6(&(r0.inverse() * rp), &(r0.inverse() * (pp - p0)));
                let dm = log6(&(r0.inverse() * rm), &(r0.inverse() * (pm - p0)));
                let column = (dp - dm).to_vector6() / (2.0 * h);
                let error = (column - jr.column(k)).norm();
                assert!(error < 1e-8, "{scale}, column {k}: {error:e}");
            }
            let product = right_jacobian_inverse(&xi) * jr;
            let error = (product - Matrix6::identity()).norm();
            assert!(error < 1e-13, "{scale}: {error:e}");
        }
    }

    /// The Taylor series of the coupling coefficients against their closed forms at 0.3 rad,
    /// where the series' first dropped terms are below 2e-12 (θ⁸/11! for the first) and the
    /// closed forms' cancellation ~ε/θ⁴ = 3e-14; the θ⁶ terms are above 7e-11, so a wrong
    /// series coefficient, down to the θ⁶ ones, shows.
    #[test]
    fn coupling_series_match_the_closed_forms() {
        let t = 0.3;
        let (sin, cos) = f64::sin_cos(t);
        let closed = [
            (t - sin) / t.powi(3),
            (0.5 * t * t + cos - 1.0) / t.powi(4),
            (2.0 * t - 3.0 * sin + t * cos) / (2.0 * t.powi(5)),
        ];
        let (a, b, c) = coupling_series(t);
        for (series, closed) in [a, b, c].into_iter().zip(closed) {
            assert!((series - closed).abs() < 5e-12, "{series} vs {closed}");
        }
    }
}
