//! Aspect switches: sign changes of the full-row-rank minors along a motion (paper §4,
//! Eqs. 24–26, Figs. 2(d) and 3(d)). An *aspect* is a region of joint space in which no
//! full-row-rank minor vanishes; the arm changes aspect when a minor changes sign.
//!
//! **What counts as a switch.** Each minor `k` keeps the sign of the most recent sample at
//! which it was *definite*, `|δ_k| > tolerance`. A sample at which minor `k` is definite with
//! the opposite sign records one [`AspectSwitch`] of minor `k`. Samples with `|δ_k| ≤ tolerance`
//! are ignored for that minor: they neither start nor end a switch. Hence
//! - a start exactly on a boundary (θ₀ = (180°, −90°, 0°) has δ₂ = 0) is not a switch: the
//!   first definite sign is taken as the reference;
//! - touching zero and coming back with the same sign is not a switch;
//! - crossing zero through any number of near-zero samples is one switch, dated at the first
//!   definite sample of the new sign, with the last definite sample of the old sign kept
//!   as the other end of the bracket (the zero crossing lies between the two times).
//!
//! Two minors changing sign in the same sample are two switches.

use crate::error::JacobianError;

/// The sign of a definite minor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sign {
    /// δ < −tolerance.
    Negative,
    /// δ > tolerance.
    Positive,
}

/// One sign change of one minor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AspectSwitch {
    /// Index of the minor (in the order the minors are fed, e.g.
    /// [`crate::FullRowRankMinors::values`]).
    pub minor: usize,
    /// Time of the first sample with the new sign, s.
    pub time: f64,
    /// Time of the last sample with the old sign, s: the zero crossing lies in
    /// `(last_time_before, time]`.
    pub last_time_before: f64,
    /// The new sign.
    pub to: Sign,
}

/// Records sign changes of a fixed number of minors fed sample by sample (see the
/// [module documentation](self) for what counts as a switch).
#[derive(Clone, Debug)]
pub struct AspectTracker {
    tolerance: f64,
    /// Last definite sign of each minor and the time it was seen.
    last_definite: Vec<Option<(Sign, f64)>>,
    switches: Vec<AspectSwitch>,
    last_time: Option<f64>,
    samples: usize,
}

impl AspectTracker {
    /// A tracker for `minor_count` minors treating `|δ| ≤ tolerance` as "on the boundary"
    /// (`tolerance` ≥ 0 and finite, in the minors' units, e.g. m² for the planar arm).
    pub fn new(minor_count: usize, tolerance: f64) -> Result<Self, JacobianError> {
        Self::with_capacity(minor_count, tolerance, 64)
    }

    /// As [`Self::new`], with room for `switch_capacity` switches before the switch list has
    /// to grow (the only allocation [`Self::record`] can make).
    pub fn with_capacity(
        minor_count: usize,
        tolerance: f64,
        switch_capacity: usize,
    ) -> Result<Self, JacobianError> {
        if !tolerance.is_finite() || tolerance < 0.0 {
            return Err(JacobianError::NonFinite {
                what: "aspect tracker tolerance (finite, ≥ 0)",
                value: tolerance,
            });
        }
        Ok(Self {
            tolerance,
            last_definite: vec![None; minor_count],
            switches: Vec::with_capacity(switch_capacity),
            last_time: None,
            samples: 0,
        })
    }

    /// Feeds the minors at time `time` (s, non-decreasing from call to call); returns how many
    /// switches this sample recorded. Allocates only if the switch list outgrows its capacity.
    pub fn record(&mut self, time: f64, minors: &[f64]) -> Result<usize, JacobianError> {
        if minors.len() != self.last_definite.len() {
            return Err(JacobianError::Length {
                what: "minors fed to the aspect tracker",
                expected: self.last_definite.len(),
                found: minors.len(),
            });
        }
        if !time.is_finite() {
            return Err(JacobianError::NonFinite {
                what: "aspect tracker time",
                value: time,
            });
        }
        if let Some(&bad) = minors.iter().find(|d| !d.is_finite()) {
            return Err(JacobianError::NonFinite {
                what: "minor fed to the aspect tracker",
                value: bad,
            });
        }
        if let Some(previous) = self.last_time
            && time < previous
        {
            return Err(JacobianError::TimeWentBack { time, previous });
        }
        self.last_time = Some(time);
        self.samples += 1;
        let mut found = 0;
        for (k, (&delta, last)) in minors.iter().zip(self.last_definite.iter_mut()).enumerate() {
            let sign = if delta > self.tolerance {
                Sign::Positive
            } else if delta < -self.tolerance {
                Sign::Negative
            } else {
                continue; // on the boundary: no information about the aspect
            };
            if let Some((previous, seen)) = *last
                && previous != sign
            {
                self.switches.push(AspectSwitch {
                    minor: k,
                    time,
                    last_time_before: seen,
                    to: sign,
                });
                found += 1;
            }
            *last = Some((sign, time));
        }
        Ok(found)
    }

    /// Every switch recorded so far, in time order.
    pub fn switches(&self) -> &[AspectSwitch] {
        &self.switches
    }

    /// Number of switches recorded so far.
    pub fn switch_count(&self) -> usize {
        self.switches.len()
    }

    /// Last definite sign of minor `k` (`None` if it has only been seen within the tolerance,
    /// or `k` is out of range).
    pub fn sign(&self, k: usize) -> Option<Sign> {
        self.last_definite.get(k).copied().flatten().map(|(s, _)| s)
    }

    /// Number of samples fed.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The tolerance below which a minor counts as zero.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Forgets every sample and switch (keeps the capacity).
    pub fn reset(&mut self) {
        self.last_definite.iter_mut().for_each(|s| *s = None);
        self.switches.clear();
        self.last_time = None;
        self.samples = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_on_boundary_is_not_a_switch() {
        let mut t = AspectTracker::new(3, 1e-9).unwrap();
        // θ₀: (−2, 0, 1); then δ₂ leaves zero in either direction
        assert_eq!(t.record(0.0, &[-2.0, 0.0, 1.0]).unwrap(), 0);
        assert_eq!(t.sign(1), None);
        assert_eq!(t.record(0.002, &[-2.0, -1e-6, 1.0]).unwrap(), 0);
        assert_eq!(t.sign(1), Some(Sign::Negative));
        assert_eq!(t.switch_count(), 0);
    }

    #[test]
    fn crossings_touches_and_brackets() {
        let mut t = AspectTracker::new(2, 0.1).unwrap();
        let samples = [
            (0.0, [1.0, 1.0]),
            (1.0, [0.05, 0.5]),  // minor 0 within tolerance: ignored
            (2.0, [-0.05, 0.0]), // still ignored; minor 1 touches zero
            (3.0, [-1.0, 0.7]),  // minor 0 switched (bracket 0..3); minor 1 did not
            (4.0, [-1.0, -0.7]), // minor 1 switched (bracket 3..4)
            (5.0, [2.0, 0.7]),   // both switch in one sample
        ];
        let counts: Vec<usize> = samples
            .iter()
            .map(|(time, d)| t.record(*time, d).unwrap())
            .collect();
        assert_eq!(counts, vec![0, 0, 0, 1, 1, 2]);
        let s = t.switches();
        assert_eq!(
            (s[0].minor, s[0].time, s[0].last_time_before, s[0].to),
            (0, 3.0, 0.0, Sign::Negative)
        );
        assert_eq!(
            (s[1].minor, s[1].time, s[1].last_time_before, s[1].to),
            (1, 4.0, 3.0, Sign::Negative)
        );
        assert_eq!((s[2].minor, s[2].to), (0, Sign::Positive));
        assert_eq!((s[3].minor, s[3].to), (1, Sign::Positive));
        t.reset();
        assert_eq!((t.switch_count(), t.samples(), t.sign(0)), (0, 0, None));
    }

    #[test]
    fn refuses_bad_input() {
        let mut t = AspectTracker::new(2, 0.0).unwrap();
        assert!(matches!(
            t.record(0.0, &[1.0]),
            Err(JacobianError::Length {
                expected: 2,
                found: 1,
                ..
            })
        ));
        assert!(t.record(1.0, &[1.0, f64::NAN]).is_err());
        t.record(1.0, &[1.0, 1.0]).unwrap();
        assert!(matches!(
            t.record(0.5, &[1.0, 1.0]),
            Err(JacobianError::TimeWentBack { .. })
        ));
        assert!(AspectTracker::new(2, -1.0).is_err());
        assert!(AspectTracker::new(2, f64::NAN).is_err());
    }
}
