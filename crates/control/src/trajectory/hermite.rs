//! Quintic Hermite interpolation on one interval: the polynomial of degree 5 that matches
//! position, velocity and acceleration at both ends (the minimum-jerk profile is its rest-to-rest
//! case). Used by the waypoint, arc and sampled trajectories.

/// Coefficients (in s = (t − t₀)/h, ascending powers) of the six basis functions of quintic
/// Hermite interpolation, in the order p₀, h v₀, h² a₀, h² a₁, h v₁, p₁.
const BASIS: [[f64; 6]; 6] = [
    [1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
    [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
    [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
    [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
    [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
];

/// A polynomial c₀ + c₁s + … + c₅s⁵ and its first two derivatives in s, at s.
fn polynomial(c: &[f64; 6], s: f64) -> (f64, f64, f64) {
    let (mut p, mut dp, mut ddp) = (0.0, 0.0, 0.0);
    for k in (0..6).rev() {
        ddp = ddp * s + dp * 2.0;
        dp = dp * s + p;
        p = p * s + c[k];
    }
    (p, dp, ddp)
}

/// One end of an interval: position, velocity, acceleration of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knot {
    /// Position (m or rad).
    pub p: f64,
    /// Velocity (per s).
    pub v: f64,
    /// Acceleration (per s²).
    pub a: f64,
}

/// The quintic through `k0` at t = 0 and `k1` at t = h, evaluated at t in [0, h]: position,
/// velocity, acceleration (per s, per s²).
pub fn quintic(k0: Knot, k1: Knot, h: f64, t: f64) -> (f64, f64, f64) {
    let s = t / h;
    let weights = [k0.p, h * k0.v, h * h * k0.a, h * h * k1.a, h * k1.v, k1.p];
    let (mut p, mut v, mut a) = (0.0, 0.0, 0.0);
    for (w, basis) in weights.iter().zip(&BASIS) {
        let (b, db, ddb) = polynomial(basis, s);
        p += w * b;
        v += w * db;
        a += w * ddb;
    }
    (p, v / h, a / (h * h))
}

/// The minimum-jerk profile σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ from 0 to 1 over `duration` s at time
/// t (clamped to [0, duration]): σ, σ̇ (1/s), σ̈ (1/s²); zero rate and acceleration at both ends.
pub fn minimum_jerk(t: f64, duration: f64) -> (f64, f64, f64) {
    let t = t.clamp(0.0, duration);
    let (s, ds, dds) = polynomial(&BASIS[5], t / duration);
    (s, ds / duration, dds / (duration * duration))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_both_ends_and_its_derivatives() {
        let k0 = Knot {
            p: 0.3,
            v: -1.2,
            a: 4.0,
        };
        let k1 = Knot {
            p: -0.7,
            v: 0.5,
            a: -2.5,
        };
        let h = 0.37;
        let (p, v, a) = quintic(k0, k1, h, 0.0);
        assert!((p - k0.p).abs() < 1e-15 && (v - k0.v).abs() < 1e-13 && (a - k0.a).abs() < 1e-12);
        let (p, v, a) = quintic(k0, k1, h, h);
        assert!((p - k1.p).abs() < 1e-14 && (v - k1.v).abs() < 1e-12 && (a - k1.a).abs() < 1e-10);
        let e = 1e-6;
        for k in 1..20 {
            let t = h * k as f64 / 20.0;
            let (_, v, a) = quintic(k0, k1, h, t);
            let (pp, vp, _) = quintic(k0, k1, h, t + e);
            let (pm, vm, _) = quintic(k0, k1, h, t - e);
            assert!(((pp - pm) / (2.0 * e) - v).abs() < 1e-7);
            assert!(((vp - vm) / (2.0 * e) - a).abs() < 1e-5);
        }
    }

    #[test]
    fn minimum_jerk_is_the_rest_to_rest_quintic() {
        let rest0 = Knot {
            p: 0.0,
            v: 0.0,
            a: 0.0,
        };
        let rest1 = Knot {
            p: 1.0,
            v: 0.0,
            a: 0.0,
        };
        for k in 0..=10 {
            let t = 0.2 * k as f64;
            let (s, ds, dds) = minimum_jerk(t, 2.0);
            let (p, v, a) = quintic(rest0, rest1, 2.0, t);
            assert!((s - p).abs() < 1e-15 && (ds - v).abs() < 1e-14 && (dds - a).abs() < 1e-13);
        }
    }
}
