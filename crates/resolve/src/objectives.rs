//! Costs over the joint positions that a secondary objective descends in the null space of
//! the task ([`crate::null_space`]): each returns H(q) and writes ∇H (n), with no allocation.
//! The third objective, manipulability, needs the robot's kinematics and lives in
//! `rbd_jacobian::ManipulabilityGradient`.
//!
//! - [`joint_limit_barrier`]: a quadratic barrier active near the limits,
//!   `H = ½ Σᵢ dᵢ(qᵢ)²` with `dᵢ = qᵢ − (uᵢ − μRᵢ)` above the upper threshold,
//!   `(lᵢ + μRᵢ) − qᵢ` below the lower one, 0 in between (`Rᵢ = uᵢ − lᵢ`, μ the margin as a
//!   fraction of the range), rad².
//! - [`posture`]: joint centering towards a rest configuration, `H = ½ ‖q − q_rest‖²`, rad².
//!
//! Why a barrier rather than Zghal's `Σ R²/(4(u − q)(q − l))`: Zghal's cost is smooth but its
//! gradient grows like `1/(distance to the limit)²`, so a fixed gain gives unbounded
//! accelerations next to a limit, and it changes sign (pulls *outwards*) once a joint is past
//! it, which a plant under torque limits, friction or model error does do. The barrier's
//! gradient is bounded (`μR` at the limit), keeps pushing inwards beyond the limit, and is
//! exactly zero in the middle of the range, where it leaves the null space to the strategy and
//! the other objectives. Its gradient is continuous (the cost C¹), which is what a gradient
//! step needs.

/// Default margin μ of [`joint_limit_barrier`]: the barrier acts in the outer 10 % of each
/// joint's range.
pub const DEFAULT_LIMIT_MARGIN: f64 = 0.1;

/// The joint-limit barrier: returns `H = ½ Σᵢ dᵢ²` (rad²) and writes `∇H = d` (rad) into
/// `gradient`. `lower`, `upper` are the position limits (rad or m, `lower < upper`); a joint
/// with an infinite limit (continuous) or an empty range has no barrier (dᵢ = 0). `margin` μ in
/// (0, ½]: the fraction of the range, next to each limit, where the barrier acts. All slices
/// have the length n. Allocates nothing.
pub fn joint_limit_barrier(
    q: &[f64],
    lower: &[f64],
    upper: &[f64],
    margin: f64,
    gradient: &mut [f64],
) -> f64 {
    debug_assert!(q.len() == lower.len() && q.len() == upper.len());
    debug_assert_eq!(q.len(), gradient.len());
    let mut cost = 0.0;
    for (((g, &qi), &lo), &hi) in gradient.iter_mut().zip(q).zip(lower).zip(upper) {
        let range = hi - lo;
        *g = if range.is_finite() && range > 0.0 {
            let (on_low, on_high) = (lo + margin * range, hi - margin * range);
            if qi > on_high {
                qi - on_high
            } else if qi < on_low {
                qi - on_low
            } else {
                0.0
            }
        } else {
            0.0
        };
        cost += 0.5 * *g * *g;
    }
    cost
}

/// Joint centering: returns `H = ½ ‖q − q_rest‖²` (rad²) and writes `∇H = q − q_rest` (rad)
/// into `gradient` (slices of length n). Allocates nothing.
pub fn posture(q: &[f64], rest: &[f64], gradient: &mut [f64]) -> f64 {
    debug_assert!(q.len() == rest.len() && q.len() == gradient.len());
    let mut cost = 0.0;
    for ((g, &qi), &ri) in gradient.iter_mut().zip(q).zip(rest) {
        *g = qi - ri;
        cost += 0.5 * *g * *g;
    }
    cost
}

/// The rest configuration of joint centering by default: the mid-point of each joint's limits,
/// and `fallback` (usually q₀) for a joint with an infinite limit. Writes into `rest`.
pub fn mid_range(lower: &[f64], upper: &[f64], fallback: &[f64], rest: &mut [f64]) {
    for (((r, &lo), &hi), &f) in rest.iter_mut().zip(lower).zip(upper).zip(fallback) {
        *r = if lo.is_finite() && hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            f
        };
    }
}
