//! Joint acceleration bounds that keep the next state inside the position and velocity
//! limits and the position limits reachable without crossing them: the viability-based bounds
//! of Del Prete, "Joint position and velocity bounds in discrete-time acceleration/torque
//! control of robot manipulators" (IEEE RA-L 2018), at the control period.
//!
//! A joint at position q with velocity q̇, accelerating at a constant q̈ over the period dt,
//! reaches `q⁺ = q + dt q̇ + ½ dt² q̈` and `q̇⁺ = q̇ + dt q̈`. The bound on q̈ is the intersection
//! of four intervals:
//!
//! 1. **position**: q⁺ within `[q_min, q_max]`, where the parabola's vertex matters (a joint
//!    moving towards a limit and braking could cross it inside the step: then the bound keeps
//!    the vertex `q − q̇²/(2q̈)` inside);
//! 2. **velocity**: `|q̇⁺| ≤ (1 − m) q̇_max`, m = [`VELOCITY_MARGIN`];
//! 3. **acceleration**: `|q̈| ≤ q̈_max`, the joint's maximum deceleration;
//! 4. **viability**: from q⁺ the joint can still stop before the limit decelerating at
//!    q̈_max: `q̇⁺² ≤ 2 q̈_max (q_max − q⁺)` moving up (and the mirror moving down), a
//!    quadratic inequality in q̈ solved in closed form.
//!
//! The state itself is viable when stopping is possible from it: `q̇² ≤ 2 q̈_max (q_max − q)`
//! for q̇ > 0 (mirrored below) and q within its limits. A state outside is reported
//! ([`AccelerationBounds::viable`] false): the bounds then still point back inside (braking
//! at q̈_max) but cannot promise the limit holds.

/// Relative margin the velocity bound keeps below the velocity limit (interval 2 is
/// `|q̇ + dt q̈| ≤ (1 − VELOCITY_MARGIN) q̇_max`). The bounds hold in the QP's model, q̈
/// constant over the step; the plant holds the torque instead, and the acceleration it gives
/// drifts within the step as the state moves, so a joint held exactly at its velocity limit
/// ended up to 0.075 % past it (the torque-limited Panda sweep, docs/study-stability.md) and
/// its next state was not viable. 1e-3 covers that drift with some room, and costs a joint
/// 0.1 % of its top speed.
pub const VELOCITY_MARGIN: f64 = 1e-3;

/// One joint's limits for [`acceleration_bounds`]: position (rad or m; ±∞ for none),
/// velocity and maximum deceleration (absolute values, > 0; ∞ for none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointBounds {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Velocity limit |q̇| ≤ velocity, rad/s or m/s.
    pub velocity: f64,
    /// The deceleration the joint can always produce, rad/s² or m/s² (> 0).
    pub max_deceleration: f64,
}

/// The acceleration interval of one joint for one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelerationBounds {
    /// Lowest admissible q̈, rad/s² or m/s².
    pub lower: f64,
    /// Highest admissible q̈.
    pub upper: f64,
    /// Whether the state (q, q̇) was viable: inside the position and velocity limits and able
    /// to stop before a position limit at the maximum deceleration.
    pub viable: bool,
}

/// The bounds on q̈ at (q, q̇) (rad, rad/s or m, m/s) for a control period `dt` (s, > 0).
/// When the intervals do not intersect (a non-viable state), braking at the maximum
/// deceleration towards the inside, limited to what keeps |q̇ + dt q̈| within the velocity
/// limit (less its margin), is returned as both bounds.
pub fn acceleration_bounds(q: f64, qd: f64, limits: &JointBounds, dt: f64) -> AccelerationBounds {
    let a_max = limits.max_deceleration;
    let (position_lower, position_upper) = from_position(q, qd, limits, dt);
    let held = limits.velocity * (1.0 - VELOCITY_MARGIN);
    let (velocity_lower, velocity_upper) = ((-held - qd) / dt, (held - qd) / dt);
    let (viability_lower, viability_upper) = from_viability(q, qd, limits, dt);
    let lower = position_lower
        .max(velocity_lower)
        .max(-a_max)
        .max(viability_lower);
    let upper = position_upper
        .min(velocity_upper)
        .min(a_max)
        .min(viability_upper);
    let viable = is_viable(q, qd, limits);
    if lower <= upper {
        return AccelerationBounds {
            lower,
            upper,
            viable,
        };
    }
    // No admissible acceleration. From a viable state braking at q̈_max towards the inside
    // is admissible (it keeps the stopping point, within the limits, and lowers |q̇|): an
    // empty interval there is round-off on the boundary. From a state that is not viable it
    // is the best there is.
    let brake = if qd > 0.0 || q > limits.upper {
        -a_max
    } else if qd < 0.0 || q < limits.lower {
        a_max
    } else {
        0.0
    };
    let brake = if brake.is_finite() { brake } else { -qd / dt };
    // but never so hard that the joint leaves its velocity limits the other way: q̈_max of a
    // light joint (½ effort / M_jj) can reverse a fast joint far beyond them in one period
    let brake = brake.clamp(velocity_lower, velocity_upper);
    AccelerationBounds {
        lower: brake,
        upper: brake,
        viable,
    }
}

/// Whether (q, q̇) is viable: inside the limits and able to stop before them at the maximum
/// deceleration (with a relative slack of 1e-9 for round-off).
pub fn is_viable(q: f64, qd: f64, limits: &JointBounds) -> bool {
    let slack = 1e-9 * (1.0 + q.abs());
    let inside = q >= limits.lower - slack && q <= limits.upper + slack;
    let fast = qd.abs() <= limits.velocity * (1.0 + 1e-9);
    let stopping = qd * qd / (2.0 * limits.max_deceleration);
    let can_stop = if qd > 0.0 {
        q + stopping <= limits.upper + slack
    } else {
        q - stopping >= limits.lower - slack
    };
    inside && fast && can_stop
}

/// Interval 1: the position over the whole step, `q(t) = q + q̇ t + ½ q̈ t²` for t in [0, dt],
/// within the limits. Moving down (q̇ ≤ 0), q̈ up to the one that stops the joint exactly at the
/// end of the step (`−q̇/dt`) keeps q(t) decreasing, so q⁺ ≥ q_min is the condition; beyond it
/// the joint turns back inside the step and its lowest point `q − q̇²/(2q̈)` must stay above
/// q_min. Above, q(t) is convex: q⁺ ≤ q_max suffices. The mirror moving up.
fn from_position(q: f64, qd: f64, limits: &JointBounds, dt: f64) -> (f64, f64) {
    let two_over_dt2 = 2.0 / (dt * dt);
    // q⁺ = q_max and q⁺ = q_min solved for q̈
    let upper_end = two_over_dt2 * (limits.upper - q - dt * qd);
    let lower_end = two_over_dt2 * (limits.lower - q - dt * qd);
    let stop_in_step = -qd / dt;
    if qd <= 0.0 {
        let lower = if lower_end <= stop_in_step {
            lower_end
        } else {
            qd * qd / (2.0 * (q - limits.lower))
        };
        (lower, upper_end)
    } else {
        let upper = if upper_end >= stop_in_step {
            upper_end
        } else {
            -qd * qd / (2.0 * (limits.upper - q))
        };
        (lower_end, upper)
    }
}

/// Interval 4: from (q⁺, q̇⁺) the joint can stop before either limit at the maximum
/// deceleration. Moving up, `(q̇ + dt q̈)² ≤ 2 q̈_max (q_max − q − dt q̇ − ½ dt² q̈)` is
/// `dt² q̈² + dt (2q̇ + q̈_max dt) q̈ + q̇² − 2 q̈_max (q_max − q − dt q̇) ≤ 0`, whose larger root
/// bounds q̈ above; the mirror below. A bound never asks for more than stopping within the
/// step (`−q̇/dt`), which is always viable from a viable state.
fn from_viability(q: f64, qd: f64, limits: &JointBounds, dt: f64) -> (f64, f64) {
    let a_max = limits.max_deceleration;
    if !a_max.is_finite() {
        return (f64::NEG_INFINITY, f64::INFINITY);
    }
    let stop_in_step = -qd / dt;
    let a = dt * dt;
    let q_next_free = q + dt * qd;
    // upper limit: a q̈² + b q̈ + c ≤ 0
    let b = dt * (2.0 * qd + a_max * dt);
    let c = qd * qd - 2.0 * a_max * (limits.upper - q_next_free);
    let delta = b * b - 4.0 * a * c;
    let upper = if delta >= 0.0 {
        (-b + delta.sqrt()) / (2.0 * a)
    } else {
        stop_in_step
    };
    // lower limit, mirrored: a q̈² + b' q̈ + c' ≤ 0 with b' = dt (2q̇ − q̈_max dt)
    let b = dt * (2.0 * qd - a_max * dt);
    let c = qd * qd - 2.0 * a_max * (q_next_free - limits.lower);
    let delta = b * b - 4.0 * a * c;
    let lower = if delta >= 0.0 {
        (-b - delta.sqrt()) / (2.0 * a)
    } else {
        stop_in_step
    };
    (lower.min(stop_in_step), upper.max(stop_in_step))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drives one joint with q̈ at the upper (or lower) bound every period, integrating
    /// exactly (constant acceleration over the period), and checks it never leaves its
    /// position or velocity limits.
    fn drive(start_q: f64, start_qd: f64, up: bool) {
        let limits = JointBounds {
            lower: -1.0,
            upper: 1.2,
            velocity: 2.0,
            max_deceleration: 5.0,
        };
        let dt = 0.002;
        let (mut q, mut qd) = (start_q, start_qd);
        assert!(is_viable(q, qd, &limits), "start ({q}, {qd}) viable");
        for step in 0..20_000 {
            let bounds = acceleration_bounds(q, qd, &limits, dt);
            assert!(bounds.viable, "step {step}: ({q}, {qd}) viable: {bounds:?}");
            assert!(bounds.lower <= bounds.upper);
            let qdd = if up { bounds.upper } else { bounds.lower };
            q += dt * qd + 0.5 * dt * dt * qdd;
            qd += dt * qdd;
            let tol = 1e-9;
            assert!(
                q <= limits.upper + tol && q >= limits.lower - tol,
                "step {step}: q = {q}"
            );
            assert!(qd.abs() <= limits.velocity + tol, "step {step}: q̇ = {qd}");
        }
        // it got to the limit it was pushed to, and stays there
        let target = if up { limits.upper } else { limits.lower };
        assert!((q - target).abs() < 1e-3, "ends at {q}, pushed to {target}");
    }

    #[test]
    fn a_joint_pushed_at_its_bound_stays_inside_its_limits() {
        for (q, qd) in [
            (0.0, 0.0),
            (0.5, 1.9),
            (-0.9, -0.5),
            (1.1, 0.3),
            (0.0, -2.0),
        ] {
            drive(q, qd, true);
            drive(q, qd, false);
        }
    }

    /// A joint accelerated at its bound every period levels off at the velocity limit less
    /// its margin, not at the limit; a joint just inside the limit but above the margin is
    /// brought back under it in one period, and stays viable.
    #[test]
    fn the_velocity_bound_keeps_its_margin_below_the_limit() {
        let limits = JointBounds {
            lower: -100.0,
            upper: 100.0,
            velocity: 2.0,
            max_deceleration: 50.0,
        };
        let (dt, held) = (0.002, 2.0 * (1.0 - VELOCITY_MARGIN));
        let (mut q, mut qd) = (0.0, 0.0);
        for _ in 0..1000 {
            let bounds = acceleration_bounds(q, qd, &limits, dt);
            q += dt * qd + 0.5 * dt * dt * bounds.upper;
            qd += dt * bounds.upper;
        }
        assert!(
            (qd - held).abs() <= 1e-12 * held,
            "q̇ = {qd}, held at {held}"
        );
        for qd in [1.9995, -1.9995, 2.0] {
            let b = acceleration_bounds(0.0, qd, &limits, dt);
            assert!(b.viable && b.lower <= b.upper, "q̇ = {qd}: {b:?}");
            for qdd in [b.lower, b.upper] {
                assert!(
                    (qd + dt * qdd).abs() <= held * (1.0 + 1e-12),
                    "q̇ = {qd}: {b:?}"
                );
            }
        }
    }

    #[test]
    fn the_bounds_are_those_of_the_limits_far_from_them() {
        let limits = JointBounds {
            lower: -10.0,
            upper: 10.0,
            velocity: 100.0,
            max_deceleration: 5.0,
        };
        let b = acceleration_bounds(0.0, 0.1, &limits, 0.002);
        assert_eq!((b.lower, b.upper), (-5.0, 5.0));
        assert!(b.viable);
    }

    #[test]
    fn a_state_that_cannot_stop_in_time_is_reported() {
        let limits = JointBounds {
            lower: -1.0,
            upper: 1.0,
            velocity: 10.0,
            max_deceleration: 1.0,
        };
        // 2 rad/s at 0.5 rad below the limit needs 2 rad to stop at 1 rad/s²
        assert!(!is_viable(0.5, 2.0, &limits));
        let b = acceleration_bounds(0.5, 2.0, &limits, 0.002);
        assert!(!b.viable);
        assert!(b.upper <= -1.0 + 1e-12, "brakes: {b:?}");
        // outside the limits
        assert!(!acceleration_bounds(1.5, 0.0, &limits, 0.002).viable);
        assert!(!acceleration_bounds(0.0, 11.0, &limits, 0.002).viable);
    }

    #[test]
    fn braking_from_a_state_that_is_not_viable_keeps_the_velocity_limit() {
        // a light joint: q̈_max 10⁵ rad/s² would reverse 3.66 rad/s to −196 rad/s in 2 ms
        let limits = JointBounds {
            lower: -1.0,
            upper: 1.0,
            velocity: 10.0,
            max_deceleration: 1e5,
        };
        let dt = 0.002;
        for (q, qd) in [(0.99999, 3.66), (-0.99999, -9.0), (1.001, 0.0), (0.0, 10.5)] {
            let b = acceleration_bounds(q, qd, &limits, dt);
            assert!(!b.viable, "({q}, {qd})");
            assert!(b.lower <= b.upper, "({q}, {qd}): {b:?}");
            for qdd in [b.lower, b.upper] {
                let next = qd + dt * qdd;
                assert!(
                    next.abs() <= limits.velocity * (1.0 + 1e-12),
                    "({q}, {qd}): q̇ goes to {next}"
                );
            }
            // and every admissible q̈ still brakes towards the inside
            let outward = if q > 0.5 || qd > 0.0 {
                b.upper
            } else {
                -b.lower
            };
            assert!(outward < 0.0, "({q}, {qd}): {b:?}");
        }
    }

    #[test]
    fn unlimited_joints_have_only_the_deceleration_bound() {
        let limits = JointBounds {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            max_deceleration: 3.0,
        };
        let b = acceleration_bounds(100.0, -40.0, &limits, 0.01);
        assert_eq!((b.lower, b.upper), (-3.0, 3.0));
        assert!(b.viable);
    }
}
