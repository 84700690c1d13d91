//! Times as a run reports them.

/// `t` rounded to 12 significant digits: `k · dt` without its float noise
/// (`206 × 0.002 = 0.41200000000000003` is reported as `0.412`).
pub fn tidy_time(t: f64) -> f64 {
    format!("{t:.11e}").parse().unwrap_or(t)
}
