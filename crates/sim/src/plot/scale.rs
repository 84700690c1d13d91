//! Value axes of the figures: linear, log and symlog scales, the rule that picks one, and tick
//! labels in scientific notation.
//!
//! plotters has linear and log axes but no symlog, and its tick labels print `120000.0`; the
//! [`Axis`] here is one plotters coordinate for the three scales, with ticks at round values
//! (1, 2, 5 steps on a linear axis, decades on the others) labelled by [`tick_label`].

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// A signed quantity is drawn on a symlog scale when its largest |y| exceeds this many times
/// its median |y| (it spans more than three decades: a spike that would flatten the rest of
/// the curve onto zero on a linear axis).
pub const DECADES_RATIO: f64 = 1e3;

/// Values below this magnitude (or at or above [`SCI_ABOVE`]) get scientific tick labels.
pub const SCI_BELOW: f64 = 1e-2;

/// See [`SCI_BELOW`].
pub const SCI_ABOVE: f64 = 1e4;

/// How values map to the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    /// y itself.
    Linear,
    /// log₁₀ y (positive values; smaller ones are drawn at the axis' low end).
    Log,
    /// y/c within ±c (linear, as tall as one decade), sign(y)·(1 + log₁₀(|y|/c)) beyond
    /// (logarithmic).
    SymLog {
        /// The linear threshold c (a power of ten).
        linear: f64,
    },
}

/// One value axis: a scale over `lo..hi` (in the values' units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// The scale.
    pub scale: Scale,
    /// Low end of the axis.
    pub lo: f64,
    /// High end of the axis.
    pub hi: f64,
}

impl Axis {
    /// A linear axis over `lo..hi`.
    pub fn linear(lo: f64, hi: f64) -> Self {
        Self {
            scale: Scale::Linear,
            lo,
            hi,
        }
    }

    /// Where `v` lies on the scale (before the axis' affine map to pixels).
    fn warp(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log => v.max(self.lo).log10(),
            // one decade's height for the linear part |v| ≤ c, then one per decade
            Scale::SymLog { linear } => {
                let a = v.abs() / linear;
                v.signum() * if a <= 1.0 { a } else { 1.0 + a.log10() }
            }
        }
    }

    /// The value at `fraction` of the axis' height (0: `lo`, 1: `hi`).
    pub fn at_fraction(&self, fraction: f64) -> f64 {
        let (a, b) = (self.warp(self.lo), self.warp(self.hi));
        let w = a + fraction * (b - a);
        match self.scale {
            Scale::Linear => w,
            Scale::Log => 10f64.powf(w),
            Scale::SymLog { linear } if w.abs() <= 1.0 => w * linear,
            Scale::SymLog { linear } => w.signum() * linear * 10f64.powf(w.abs() - 1.0),
        }
    }

    /// `v` brought within the axis (a non-finite `v` is `None`): what a series draws, so that
    /// an SVG coordinate is never NaN, infinite, or far outside its panel.
    pub fn clamp(&self, v: f64) -> Option<f64> {
        v.is_finite().then(|| v.clamp(self.lo, self.hi))
    }

    /// Whether the axis has a non-linear scale (its caption says so).
    pub fn describe(&self) -> &'static str {
        match self.scale {
            Scale::Linear => "",
            Scale::Log => " (log scale)",
            Scale::SymLog { .. } => " (symlog scale)",
        }
    }

    /// Ticks at round values within the axis, at most about `max` of them.
    fn ticks(&self, max: usize) -> Vec<f64> {
        let max = max.max(2);
        match self.scale {
            Scale::Linear => linear_ticks(self.lo, self.hi, max),
            Scale::Log => {
                // the ends are powers of ten: ±1e-9 keeps log10's round-off from dropping them
                let a = (self.lo.log10() - 1e-9).ceil() as i32;
                let b = (self.hi.log10() + 1e-9).floor() as i32;
                let every = ((b - a + 1) as usize).div_ceil(max).max(1);
                (a..=b).step_by(every).map(pow10).collect()
            }
            Scale::SymLog { linear } => {
                // 0 and ±c·10ᵏ, thinned to fit
                let top = self.lo.abs().max(self.hi.abs());
                let decades = ((top / linear).log10().floor().max(0.0)) as i32;
                let count = 2 * (decades as usize + 1) + 1;
                let every = count.div_ceil(max).max(1);
                let mut ticks = vec![0.0];
                for k in (0..=decades).step_by(every) {
                    let v = linear * pow10(k);
                    ticks.extend([-v, v]);
                }
                ticks.retain(|v| *v >= self.lo && *v <= self.hi);
                ticks.sort_by(f64::total_cmp);
                ticks
            }
        }
    }

    /// Light grid lines between the ticks of a log axis (2…9 × 10ᵏ); none on the others.
    fn light_ticks(&self) -> Vec<f64> {
        if self.scale != Scale::Log {
            return Vec::new();
        }
        let a = (self.lo.log10() + 1e-9).floor() as i32;
        let b = (self.hi.log10() - 1e-9).ceil() as i32;
        if b - a > 4 {
            return Vec::new();
        }
        (a..b)
            .flat_map(|e| (2..10).map(move |m| f64::from(m) * pow10(e)))
            .filter(|v| *v >= self.lo && *v <= self.hi)
            .collect()
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let v = self.clamp(*value).unwrap_or(self.lo);
        let (a, b) = (self.warp(self.lo), self.warp(self.hi));
        let frac = if b > a {
            (self.warp(v) - a) / (b - a)
        } else {
            0.5
        };
        limit.0 + (f64::from(limit.1 - limit.0) * frac).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light_ticks()
        } else {
            self.ticks(hint.max_num_points())
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Ticks at multiples of 1, 2 or 5 × 10ᵏ within `lo..hi`, at most `max`.
fn linear_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let raw = (hi - lo) / max as f64;
    let e = raw.log10().floor() as i32;
    let m = [1, 2, 5, 10]
        .into_iter()
        .find(|&m| (hi - lo) / (f64::from(m) * pow10(e)) <= max as f64)
        .unwrap_or(10);
    let step = f64::from(m) * pow10(e);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    // i·m·10ᵉ as one correctly rounded operation, so that ticks are round (0.6, not
    // 0.6000000000000001)
    (first..=last)
        .map(|i| {
            let units = (i * i64::from(m)) as f64;
            if e < 0 {
                units / pow10(-e)
            } else {
                units * pow10(e)
            }
        })
        .collect()
}

/// 10ᵉ, exactly as the literal `1e<e>` reads.
pub fn pow10(e: i32) -> f64 {
    format!("1e{e}").parse().unwrap_or(f64::NAN)
}

/// Finite values of `values` as |y|, sorted, zeros dropped.
fn magnitudes(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut m: Vec<f64> = values
        .filter(|v| v.is_finite() && *v != 0.0)
        .map(f64::abs)
        .collect();
    m.sort_by(f64::total_cmp);
    m
}

/// The axis of a signed quantity (torques, the stability index, minors): symlog when its
/// largest |y| is over [`DECADES_RATIO`] × its median |y|, with the linear threshold the
/// median's decade; else linear over the values' range, padded by 5 %. `also` are values the
/// axis must show besides the data (limits), ignored when not finite.
pub fn signed_axis(values: impl Iterator<Item = f64> + Clone, also: &[f64]) -> Axis {
    let m = magnitudes(values.clone());
    let extra = also.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .chain(extra)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return Axis {
            scale: Scale::Linear,
            lo: -1.0,
            hi: 1.0,
        };
    }
    let median = m.get(m.len() / 2).copied().unwrap_or(0.0);
    let top = lo.abs().max(hi.abs());
    if median > 0.0 && top > DECADES_RATIO * median {
        let linear = pow10(median.log10().floor() as i32);
        // a margin of a fifth of a decade beyond the extremes
        let widen = |v: f64| {
            if v.abs() > linear {
                v * 1.6
            } else {
                v.signum() * linear
            }
        };
        return Axis {
            scale: Scale::SymLog { linear },
            lo: widen(lo.min(0.0)).min(-linear),
            hi: widen(hi.max(0.0)).max(linear),
        };
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * top.max(1.0));
    Axis {
        scale: Scale::Linear,
        lo: lo - pad,
        hi: hi + pad,
    }
}

/// The log axis of a positive quantity (tracking errors, torque magnitudes): whole decades
/// from the largest value down to the smallest positive one, at most `decades` below the
/// largest (smaller values, and zeros, are drawn at the bottom).
pub fn log_axis(values: impl Iterator<Item = f64>, decades: i32) -> Axis {
    let m = magnitudes(values.filter(|v| *v > 0.0));
    let (Some(&small), Some(&large)) = (m.first(), m.last()) else {
        return Axis {
            scale: Scale::Log,
            lo: 1e-3,
            hi: 1.0,
        };
    };
    let top = large.log10().ceil() as i32;
    // a value on a decade gets the next one above it, so that it is not drawn on the frame
    let top = if pow10(top) == large { top + 1 } else { top };
    let bottom = (small.log10().floor() as i32).max(top - decades.max(1));
    let (lo, hi) = (pow10(bottom), pow10(top));
    Axis {
        scale: Scale::Log,
        lo,
        hi,
    }
}

/// A tick label: `0`, plain decimals between [`SCI_BELOW`] and [`SCI_ABOVE`] in magnitude
/// (`0.25`, `120`), scientific notation outside (`10⁻³`, `−2.5×10⁴`).
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let sign = if v < 0.0 { "−" } else { "" };
    let a = v.abs();
    if (SCI_BELOW..SCI_ABOVE).contains(&a) {
        // at most 4 significant digits, trailing zeros dropped
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let text = format!("{a:.digits$}");
        let text = if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        };
        return format!("{sign}{text}");
    }
    let mut exponent = a.log10().floor() as i32;
    let mut mantissa = a / pow10(exponent);
    // 9.9999 → 10: carry into the exponent
    if (mantissa * 100.0).round() >= 1000.0 {
        mantissa /= 10.0;
        exponent += 1;
    }
    let power = format!("10{}", superscript(exponent));
    let mantissa = format!("{mantissa:.2}");
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    if mantissa == "1" {
        format!("{sign}{power}")
    } else {
        format!("{sign}{mantissa}×{power}")
    }
}

/// `e` in superscript digits (`−3` → `⁻³`).
fn superscript(e: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_plain_in_the_middle_and_scientific_outside() {
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(120.0), "120");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(-1.5), "−1.5");
        assert_eq!(tick_label(1e-3), "10⁻³");
        assert_eq!(tick_label(-2.5e4), "−2.5×10⁴");
        assert_eq!(tick_label(1e5), "10⁵");
        assert_eq!(tick_label(9.9999e5), "10⁶");
    }

    #[test]
    fn a_spike_three_decades_above_the_median_gets_a_symlog_axis() {
        let mut tau: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.01).sin() * 50.0).collect();
        let linear = signed_axis(tau.iter().copied(), &[]);
        assert_eq!(linear.scale, Scale::Linear);
        tau[500] = -1.2e5;
        let axis = signed_axis(tau.iter().copied(), &[]);
        assert_eq!(axis.scale, Scale::SymLog { linear: 10.0 });
        assert!(axis.lo <= -1.2e5 && axis.hi >= 50.0);
        let ticks = axis.ticks(12);
        assert!(ticks.contains(&0.0) && ticks.contains(&-1e5) && ticks.contains(&10.0));
        // monotone map, within the pixel range
        let px: Vec<i32> = [-1.2e5, -10.0, 0.0, 10.0, 50.0]
            .iter()
            .map(|v| axis.map(v, (400, 0)))
            .collect();
        assert!(px.windows(2).all(|w| w[0] > w[1]), "{px:?}");
        assert!(px.iter().all(|p| (0..=400).contains(p)));
        // at_fraction inverts the map
        for v in [-1.2e5, -3.0, 0.0, 7.0, 50.0] {
            let f = f64::from(axis.map(&v, (0, 1_000_000))) / 1e6;
            assert!(
                (axis.at_fraction(f) - v).abs() <= 1e-4 * v.abs().max(1.0),
                "{v}"
            );
        }
    }

    #[test]
    fn log_axes_span_whole_decades_and_keep_coordinates_finite() {
        let axis = log_axis([0.0, 3e-7, 2e-3, 0.04].into_iter(), 12);
        assert_eq!((axis.lo, axis.hi), (1e-7, 0.1));
        assert_eq!(axis.ticks(10), [1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1]);
        for v in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            let p = axis.map(&v, (0, 300));
            assert!((0..=300).contains(&p), "{v} → {p}");
        }
        assert_eq!(axis.clamp(f64::NAN), None);
    }

    #[test]
    fn linear_ticks_are_round() {
        assert_eq!(linear_ticks(-0.05, 1.05, 6), [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(linear_ticks(-130.0, 20.0, 5), [-100.0, -50.0, 0.0]);
    }
}
