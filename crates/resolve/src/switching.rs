//! Switching without chatter: the decision rules of the variants of Eq. 20.
//!
//! Eq. 20 adds the homogeneous acceleration `θ̈_h` to `θ̈_m` when the stability index
//! `s = θ̇_h·θ̈_h` (Eq. 16) is ≤ 0 and withholds it otherwise, re-deciding at every call. Adding
//! `θ̈_h` for one control period h raises the index by about `h‖θ̈_h‖²` (θ̇_h grows along θ̈_h),
//! so whenever `−h‖θ̈_h‖² < s ≤ 0` the next call finds `s > 0`, withholds the term, the index
//! drifts back below zero, and the switch flips at up to half the control rate (530 flips in
//! 1400 steps on the paper's path). The two rules below keep Eq. 20's guarantee — the
//! homogeneous term is never added with a positive index beyond a stated bound — and lose the
//! chatter:
//!
//! - [`Hysteresis`]: a band on the normalised index and a minimum dwell between switches;
//! - [`predictive_weight`]: a continuous weight `w ∈ [0, 1]` on `θ̈_h`, the largest that keeps
//!   the index predicted one horizon ahead non-positive.
//!
//! Both are pure decisions on numbers the [`crate::Resolver`] already has (s, ‖θ̇_h‖, ‖θ̈_h‖);
//! the hysteresis keeps one branch and one counter between calls, nothing else.

use rbd_dense::products::norm;

/// The stability index normalised to the cosine of the angle between `θ̇_h` and `θ̈_h`,
/// `c = s / (‖θ̇_h‖ ‖θ̈_h‖)` in [−1, 1]; 0 when the index is 0 (at rest, or within round-off,
/// see [`crate::Diagnostics::stability_index`]) or either norm is 0.
///
/// A band on c is dimensionless and independent of how fast the arm moves, which a band on s
/// (rad²/s³) is not.
pub fn normalised_index(index: f64, velocity_norm: f64, acceleration_norm: f64) -> f64 {
    let scale = velocity_norm * acceleration_norm;
    if index == 0.0 || scale == 0.0 || !scale.is_finite() {
        0.0
    } else {
        (index / scale).clamp(-1.0, 1.0)
    }
}

/// The weight on `θ̈_h` of `blended-switching`: the largest `w ∈ [0, 1]` for which the index
/// predicted `horizon` seconds ahead, `s + w·horizon·‖θ̈_h‖²`, is ≤ 0:
///
/// `w = clamp(−s / (horizon ‖θ̈_h‖²), 0, 1)`.
///
/// `w = 0` whenever `s ≥ 0` (Eq. 20's region of instability, and rest), so the term applied,
/// `w θ̈_h`, has index `w s ≤ 0` at every call: never more homogeneous speed than Eq. 20 allows.
/// `w` is continuous in (s, ‖θ̈_h‖), hence in the state, so τ has no steps; `horizon → 0`
/// recovers Eq. 20's on/off switch away from s = 0. `‖θ̈_h‖ = 0` gives w = 0 (nothing to add).
pub fn predictive_weight(index: f64, acceleration_norm: f64, horizon: f64) -> f64 {
    let rise = horizon * acceleration_norm * acceleration_norm;
    if index >= 0.0 || rise == 0.0 {
        return 0.0;
    }
    if !rise.is_finite() {
        return 0.0;
    }
    (-index / rise).min(1.0)
}

/// The memory of `hysteresis-switching` between calls: the branch taken and the calls since
/// it last changed.
///
/// Rule, with c the [`normalised_index`], b the band and d the dwell (calls):
///
/// - first call: on iff `s ≤ 0` (Eq. 20);
/// - on → off when `c > b`, at once (never held on past the band: the safety side);
/// - off → on when `c ≤ −b` and at least d calls have passed since the call that switched
///   it off.
///
/// b = 0, d = 0 is Eq. 20 exactly. While on, the term is applied with `c ≤ b`, so the
/// homogeneous speed it feeds, `d/dt ½‖θ̇_h‖² ⊇ θ̇_h·θ̈_h`, is at most `b ‖θ̇_h‖ ‖θ̈_h‖`; the dwell
/// bounds the switches to two per d + 2 calls (on for ≥ 1 call, off for ≥ d + 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hysteresis {
    on: Option<bool>,
    calls_since_switch: u64,
}

impl Hysteresis {
    /// A memory with no call yet (the next call decides by Eq. 20).
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the branch: the next call decides by Eq. 20, as at the start of a run.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Whether the homogeneous term is applied at this call, given the index `s`, its
    /// normalised value `c` ([`normalised_index`]), the band `b` (in [0, 1]) and the dwell
    /// `d` (calls).
    pub fn decide(&mut self, index: f64, normalised: f64, band: f64, dwell: u64) -> bool {
        let next = match self.on {
            None => index <= 0.0,
            Some(true) => normalised <= band,
            Some(false) => normalised <= -band && self.calls_since_switch >= dwell,
        };
        if self.on == Some(next) {
            self.calls_since_switch = self.calls_since_switch.saturating_add(1);
        } else {
            self.calls_since_switch = 0;
        }
        self.on = Some(next);
        next
    }
}

/// The factor on `θ̈_h` that the stability-switching family applies at this call: 1 or 0 for
/// `stability-switching` (Eq. 20) and `hysteresis-switching` ([`Hysteresis`]), w in [0, 1] for
/// `blended-switching` ([`predictive_weight`]); `None` for every other strategy. One decision for
/// the dense and the operator resolver. `qd_h` is `θ̇_h = P q̇`, `qdd_h` is `θ̈_h = −P M⁻¹N`.
pub(crate) fn switching_weight(
    strategy: crate::Strategy,
    index: f64,
    qd_h: &[f64],
    qdd_h: &[f64],
    hysteresis: &mut Hysteresis,
) -> Option<f64> {
    use crate::Strategy;
    let on_off = |on: bool| if on { 1.0 } else { 0.0 };
    Some(match strategy {
        // Eq. 20: add θ̈_h unless Eq. 16 holds (θ̇_h·θ̈_h > 0)
        Strategy::StabilitySwitching => on_off(index <= 0.0),
        Strategy::HysteresisSwitching { band, dwell } => {
            let c = normalised_index(index, norm(qd_h), norm(qdd_h));
            on_off(hysteresis.decide(index, c, band, dwell))
        }
        Strategy::BlendedSwitching { horizon } => predictive_weight(index, norm(qdd_h), horizon),
        _ => return None,
    })
}

/// `qdd = qdd_m + w qdd_h` (`qdd = qdd_m` exactly when w = 0).
pub(crate) fn add_weighted(qdd: &mut [f64], qdd_m: &[f64], qdd_h: &[f64], w: f64) {
    if w == 0.0 {
        qdd.copy_from_slice(qdd_m);
        return;
    }
    for ((q, a), b) in qdd.iter_mut().zip(qdd_m).zip(qdd_h) {
        *q = a + w * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_band_and_dwell_is_eq_20() {
        let mut h = Hysteresis::new();
        for s in [0.0, 1.0, -1.0, 0.5, -1e-9, 0.0, 2.0, -3.0] {
            let c = normalised_index(s, 1.0, 3.0);
            assert_eq!(h.decide(s, c, 0.0, 0), s <= 0.0, "s = {s}");
        }
    }

    #[test]
    fn band_holds_the_branch_inside_it() {
        let mut h = Hysteresis::new();
        assert!(h.decide(-1.0, -0.5, 0.1, 0));
        assert!(h.decide(0.05, 0.05, 0.1, 0), "on stays on up to +b");
        assert!(!h.decide(0.2, 0.2, 0.1, 0), "off past +b");
        assert!(!h.decide(-0.05, -0.05, 0.1, 0), "off stays off down to −b");
        assert!(h.decide(-0.2, -0.2, 0.1, 0), "on below −b");
    }

    #[test]
    fn dwell_delays_switching_back_on() {
        let mut h = Hysteresis::new();
        assert!(!h.decide(1.0, 1.0, 0.0, 3));
        // off for 1, 2, 3 calls: back on only once 3 calls have passed since the switch
        let decisions: Vec<bool> = (0..5).map(|_| h.decide(-1.0, -1.0, 0.0, 3)).collect();
        assert_eq!(decisions, [false, false, false, true, true]);
        // turning off is never delayed
        assert!(!h.decide(1.0, 1.0, 0.0, 3));
    }

    #[test]
    fn predicted_index_stays_non_positive() {
        for &(s, a, h) in &[(-1.0, 2.0, 0.01), (-1e-3, 5.0, 0.002), (-10.0, 0.5, 0.1)] {
            let w = predictive_weight(s, a, h);
            assert!((0.0..=1.0).contains(&w));
            assert!(
                s + w * h * a * a <= 1e-15,
                "s = {s}: predicted {}",
                s + w * h * a * a
            );
            if w < 1.0 {
                assert!((s + w * h * a * a).abs() < 1e-12, "largest such w");
            }
        }
        assert_eq!(predictive_weight(0.0, 1.0, 0.01), 0.0);
        assert_eq!(predictive_weight(0.3, 1.0, 0.01), 0.0);
        assert_eq!(predictive_weight(-0.3, 0.0, 0.01), 0.0);
    }

    #[test]
    fn predictive_weight_is_continuous_in_the_index() {
        let (a, h) = (3.0, 0.004);
        let mut last = predictive_weight(-1.0, a, h);
        for k in 1..=2000 {
            let s = -1.0 + k as f64 * 1e-3;
            let w = predictive_weight(s, a, h);
            assert!(
                (w - last).abs() <= 1e-3 / (h * a * a) + 1e-12,
                "jump at s = {s}"
            );
            last = w;
        }
    }

    #[test]
    fn normalised_index_is_a_cosine() {
        assert_eq!(normalised_index(0.0, 0.0, 1.0), 0.0);
        assert_eq!(normalised_index(1.0, 0.0, 1.0), 0.0);
        assert!((normalised_index(-2.0, 1.0, 4.0) + 0.5).abs() < 1e-15);
        assert_eq!(normalised_index(5.0, 1.0, 1.0), 1.0);
    }
}
