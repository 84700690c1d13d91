//! sin and cos of every joint angle at once.
//!
//! Every algorithm starts by turning q into joint poses, and libm's `sincos` was a tenth of
//! CRBA's and a third of forward kinematics' instructions: one call per joint, each one a
//! branchy scalar routine that also forces the loop around it to spill its registers. Here the
//! angles are reduced and evaluated in one branch-free loop over the slice, which the compiler
//! vectorises (two lanes with SSE2), and the recursions then read finished poses.
//!
//! Method (Cephes `sin.c`, Moshier): `x = j π/2 + r` with `j` the nearest integer, `r` from a
//! three-part Cody–Waite subtraction (the first two parts have 24 significant bits, so `j·Pᵢ`
//! is exact for |j| < 2²⁹), the minimax polynomials of sin and cos on |r| ≤ π/4, and the
//! quadrant `j mod 4` choosing and signing them. Error against correctly rounded values: a
//! few units in the last place (tested against `f64::sin_cos`). Angles with |x| > 10⁵ rad
//! (a continuous joint after many turns) and non-finite ones go to `f64::sin_cos`.

// The constants are written as Cephes publishes them, digit for digit, so that they can be
// checked against the source; the compiler rounds them to the same doubles.
#![allow(clippy::excessive_precision)]

/// |x| above which the reduction hands over to `f64::sin_cos` (its error grows with |j|).
const REDUCTION_LIMIT: f64 = 1e5;

// π/2 = P1 + P2 + P3 to about 1e-31.
const P1: f64 = 1.570_796_251_296_997_070_31;
const P2: f64 = 7.549_789_415_861_596_353_35e-8;
const P3: f64 = 5.390_302_858_158_119_052_90e-15;

/// 1.5·2⁵²: adding it rounds a number below 2⁵¹ in magnitude to an integer (ties to even),
/// and leaves that integer's low bits as the low bits of the sum's mantissa.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// Writes `sin[k] = sin(x[k])` and `cos[k] = cos(x[k])` for every `k`, x in rad.
/// The three slices must have one length.
// Inlined into each model shape's joint-pose loop (crate::joint): out of line, the call cost
// the fixed-base iiwa 21 instructions per RNEA, N, FK or CRBA.
#[inline(always)]
pub(crate) fn sin_cos_into(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = x.len();
    let (sin, cos) = (&mut sin[..n], &mut cos[..n]);
    for k in 0..n {
        let (s, c) = sin_cos_reduced(x[k]);
        sin[k] = s;
        cos[k] = c;
    }
    // rare: large or non-finite angles
    for k in 0..n {
        if x[k].is_nan() || x[k].abs() > REDUCTION_LIMIT {
            (sin[k], cos[k]) = x[k].sin_cos();
        }
    }
}

/// sin and cos of `x` for |x| ≤ [`REDUCTION_LIMIT`]; branch-free so that a loop of it
/// vectorises.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    let shifted = x * TWO_OVER_PI + ROUNDER;
    let quadrant = shifted.to_bits();
    let j = shifted - ROUNDER;
    let r = ((x - j * P1) - j * P2) - j * P3;
    let z = r * r;
    // Cephes minimax coefficients on [−π/4, π/4]
    let sin_poly = 1.589_623_015_765_465_680_60e-10;
    let sin_poly = sin_poly * z - 2.505_074_776_285_780_728_66e-8;
    let sin_poly = sin_poly * z + 2.755_731_362_138_572_452_13e-6;
    let sin_poly = sin_poly * z - 1.984_126_982_958_953_859_96e-4;
    let sin_poly = sin_poly * z + 8.333_333_333_322_118_588_78e-3;
    let sin_poly = sin_poly * z - 1.666_666_666_666_663_072_95e-1;
    let sin_r = r + r * z * sin_poly;
    let cos_poly = -1.135_853_652_138_768_173_00e-11;
    let cos_poly = cos_poly * z + 2.087_570_084_197_473_167_78e-9;
    let cos_poly = cos_poly * z - 2.755_731_417_929_673_881_12e-7;
    let cos_poly = cos_poly * z + 2.480_158_728_885_170_453_48e-5;
    let cos_poly = cos_poly * z - 1.388_888_888_887_305_641_16e-3;
    let cos_poly = cos_poly * z + 4.166_666_666_666_659_292_18e-2;
    let cos_r = 1.0 - 0.5 * z + z * z * cos_poly;
    // quadrant j mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s)
    let odd = quadrant & 1 == 1;
    let (s, c) = if odd { (cos_r, sin_r) } else { (sin_r, cos_r) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(s.to_bits() ^ sin_sign),
        f64::from_bits(c.to_bits() ^ cos_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Error of `a` against libm's `b` in units in the last place of `b`, after forgiving
    /// 1e-30 absolute: within about 1e-15 rad of a multiple of π/2 the value itself is below
    /// 1e-15 and the three-part π/2 (good to about 1e-31) limits its relative accuracy there.
    fn ulps(a: f64, b: f64) -> f64 {
        ((a - b).abs() - 1e-30).max(0.0) / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    fn worst_error(xs: &[f64]) -> (f64, f64) {
        let mut sin = vec![0.0; xs.len()];
        let mut cos = vec![0.0; xs.len()];
        sin_cos_into(xs, &mut sin, &mut cos);
        let mut worst = (0.0f64, 0.0f64);
        for (k, &x) in xs.iter().enumerate() {
            let (s, c) = x.sin_cos();
            worst = (worst.0.max(ulps(sin[k], s)), worst.1.max(ulps(cos[k], c)));
        }
        worst
    }

    #[test]
    fn joint_range_angles_are_within_two_ulps_of_libm() {
        // a deterministic sweep over ±4π, denser than any joint range, plus the quadrant edges
        let mut xs: Vec<f64> = (-400_000..=400_000)
            .map(|k| k as f64 * (4.0 * std::f64::consts::PI / 400_000.0))
            .collect();
        for j in -8..=8 {
            let edge = j as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([edge, edge.next_up(), edge.next_down()]);
        }
        xs.extend([0.0, -0.0, 1e-300, -1e-300, 1e-8, f64::MIN_POSITIVE]);
        let (s, c) = worst_error(&xs);
        assert!(
            s <= 2.0 && c <= 2.0,
            "worst error: sin {s} ulp, cos {c} ulp"
        );
    }

    #[test]
    fn many_turns_stay_accurate_and_huge_angles_fall_back_to_libm() {
        let xs: Vec<f64> = (0..200_000)
            .map(|k| (k as f64 - 100_000.0) * 1.000_123_7)
            .chain([1e5, -1e5, 1e5 + 1.0, 3e7, -1e300, f64::MAX])
            .collect();
        let (s, c) = worst_error(&xs);
        assert!(
            s <= 2.0 && c <= 2.0,
            "worst error: sin {s} ulp, cos {c} ulp"
        );
    }

    #[test]
    fn non_finite_angles_give_nan() {
        let xs = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        let mut sin = [0.0; 3];
        let mut cos = [0.0; 3];
        sin_cos_into(&xs, &mut sin, &mut cos);
        assert!(sin.iter().chain(&cos).all(|v| v.is_nan()));
    }
}
