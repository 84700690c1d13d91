//! The torque QPs (`rbd_control::torque_qp`) on random states of a 7-DOF arm-sized problem:
//! stability-qp equals its closed form when no limit is active and never violates the
//! stability condition; both QPs keep every torque and acceleration bound; a task the limits
//! cannot allow is relaxed with the limits kept and the residual reported; tsid-qp without
//! active limits is the unconstrained weighted minimiser.

// the checks index matrices and vectors together, as the formulas they test are written
#![allow(clippy::needless_range_loop)]

use faer::Mat;
use faer::linalg::solvers::Solve;
use rbd_control::torque_qp::{
    QpInputs, QpLimits, QpMethod, TorqueQp, TsidWeights, stability_closed_form,
};
use rbd_control::viability::{JointBounds, acceleration_bounds};
use rbd_dense::qp::QpStatus;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

struct State {
    mass: Mat<f64>,
    nle: Vec<f64>,
    jacobian: Mat<f64>,
    r: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    q_ref: Vec<f64>,
}

impl State {
    fn inputs(&self) -> QpInputs<'_> {
        QpInputs {
            inertia: self.mass.as_ref(),
            nonlinear: &self.nle,
            jacobian: self.jacobian.as_ref(),
            task_acceleration: &self.r,
            position: &self.q,
            velocity: &self.v,
            posture_reference: &self.q_ref,
        }
    }
}

/// M = BᵀB + 0.2 I (kg·m²-sized), N up to 20 N·m, a 6 × 7 J, r up to 5, q within ±1, q̇ ±1.
fn random_state(rng: &mut Rng, n: usize, m: usize) -> State {
    let b = Mat::from_fn(n, n, |_, _| rng.next());
    let mut mass = b.transpose() * &b;
    for i in 0..n {
        mass[(i, i)] += 0.2;
    }
    State {
        mass,
        nle: (0..n).map(|_| 20.0 * rng.next()).collect(),
        jacobian: Mat::from_fn(m, n, |_, _| rng.next()),
        r: (0..m).map(|_| 5.0 * rng.next()).collect(),
        q: (0..n).map(|_| rng.next()).collect(),
        v: (0..n).map(|_| rng.next()).collect(),
        q_ref: vec![0.0; n],
    }
}

fn unlimited(n: usize) -> QpLimits {
    QpLimits {
        effort: vec![f64::INFINITY; n],
        joints: vec![
            JointBounds {
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
                velocity: f64::INFINITY,
                max_deceleration: f64::INFINITY,
            };
            n
        ],
    }
}

fn limited(n: usize, effort: f64) -> QpLimits {
    QpLimits {
        effort: vec![effort; n],
        joints: vec![
            JointBounds {
                lower: -1.2,
                upper: 1.2,
                velocity: 2.0,
                max_deceleration: 30.0,
            };
            n
        ],
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |e, (x, y)| e.max((x - y).abs()))
}

/// θ̇_hᵀ θ̈ with θ̇_h = (I − J⁺J) q̇, by the closed form's projector (J⁺ from the normal
/// equations, J of full row rank here).
fn stability_index(state: &State, qdd: &[f64]) -> f64 {
    let j = &state.jacobian;
    let jjt = j * j.transpose();
    let jv = j * Mat::from_fn(state.v.len(), 1, |i, _| state.v[i]);
    let y = jjt.partial_piv_lu().solve(&jv);
    let correction = j.transpose() * &y;
    let hv: Vec<f64> = (0..state.v.len())
        .map(|i| state.v[i] - correction[(i, 0)])
        .collect();
    hv.iter().zip(qdd).map(|(a, b)| a * b).sum()
}

#[test]
fn stability_qp_without_limits_is_its_closed_form() {
    let (n, m) = (7, 6);
    let mut rng = Rng(0xC0FFEE);
    let mut qp = TorqueQp::new(n, m, unlimited(n), 0.002);
    let (mut constrained, mut free) = (0, 0);
    for case in 0..200 {
        let state = random_state(&mut rng, n, m);
        let qdd = qp
            .solve(QpMethod::Stability, &state.inputs())
            .unwrap()
            .to_vec();
        let outcome = qp.outcome();
        assert_eq!(outcome.status, QpStatus::Solved, "case {case}");
        assert!(!outcome.task_relaxed && !outcome.limits_dropped);
        let expected = stability_closed_form(
            state.mass.as_ref(),
            &state.nle,
            state.jacobian.as_ref(),
            &state.r,
            &state.v,
        );
        let scale = expected.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        assert!(
            max_diff(&qdd, &expected) <= 1e-9 * scale,
            "case {case}: off the closed form by {:e}",
            max_diff(&qdd, &expected)
        );
        assert!(
            outcome.task_residual <= 1e-9 * scale,
            "case {case}: residual {:e}",
            outcome.task_residual
        );
        let index = stability_index(&state, &qdd);
        assert!(index <= 1e-9 * scale, "case {case}: θ̇_hᵀθ̈ = {index:e} > 0");
        if outcome.active_stability {
            constrained += 1;
        } else {
            free += 1;
        }
    }
    // both branches of the closed form were exercised
    assert!(
        constrained > 20 && free > 20,
        "{constrained} constrained, {free} free"
    );
}

#[test]
fn both_qps_keep_the_torque_and_acceleration_limits() {
    let (n, m) = (7, 6);
    let mut rng = Rng(17);
    let limits = limited(n, 40.0);
    let dt = 0.002;
    let mut qp = TorqueQp::new(n, m, limits.clone(), dt);
    let mut relaxed = 0;
    let mut active = 0;
    for case in 0..200 {
        let state = random_state(&mut rng, n, m);
        for method in [QpMethod::Stability, QpMethod::Tsid(TsidWeights::default())] {
            let qdd = qp.solve(method, &state.inputs()).unwrap().to_vec();
            let outcome = qp.outcome();
            assert_eq!(outcome.status, QpStatus::Solved, "case {case} {method:?}");
            assert!(
                outcome.viable && !outcome.limits_dropped,
                "case {case} {method:?}"
            );
            for i in 0..n {
                let tau = qp.torque()[i];
                assert!(
                    tau.abs() <= 60.0 * (1.0 + 1e-9),
                    "case {case} {method:?}: τ{i} = {tau}"
                );
                let b = acceleration_bounds(state.q[i], state.v[i], &limits.joints[i], dt);
                let tol = 1e-9 * (1.0 + b.upper.abs().max(b.lower.abs()));
                assert!(
                    qdd[i] <= b.upper + tol && qdd[i] >= b.lower - tol,
                    "case {case}: θ̈{i} = {} outside [{}, {}]",
                    qdd[i],
                    b.lower,
                    b.upper
                );
            }
            if matches!(method, QpMethod::Stability) {
                assert!(stability_index(&state, &qdd) <= 1e-8, "case {case}");
                relaxed += usize::from(outcome.task_relaxed);
                if !outcome.task_relaxed {
                    assert!(
                        outcome.task_residual <= 1e-8,
                        "case {case}: residual {:e}",
                        outcome.task_residual
                    );
                } else {
                    assert!(outcome.task_residual > 0.0);
                }
            }
            active += outcome.active_torque + outcome.active_acceleration;
        }
    }
    // the limits bit: some steps had active rows, some tasks had to be relaxed
    assert!(active > 50, "{active} active limit rows");
    assert!(relaxed > 5, "{relaxed} relaxed tasks");
}

#[test]
fn a_relaxed_task_is_met_as_closely_as_the_limits_allow() {
    // one joint, a 1-row task θ̈ = 10 and a torque limit allowing θ̈ ≤ 3 (M = 1, N = 0)
    let limits = QpLimits {
        effort: vec![3.0],
        joints: unlimited(1).joints,
    };
    let mut qp = TorqueQp::new(1, 1, limits, 0.01);
    let state = State {
        mass: Mat::identity(1, 1),
        nle: vec![0.0],
        jacobian: Mat::identity(1, 1),
        r: vec![10.0],
        q: vec![0.0],
        v: vec![0.0],
        q_ref: vec![0.0],
    };
    let qdd = qp.solve(QpMethod::Stability, &state.inputs()).unwrap()[0];
    let outcome = qp.outcome();
    assert!(outcome.task_relaxed && outcome.status == QpStatus::Solved);
    assert!((qdd - 3.0).abs() < 1e-9, "θ̈ = {qdd}");
    assert!(
        (outcome.task_residual - 7.0).abs() < 1e-6,
        "residual {}",
        outcome.task_residual
    );
    assert_eq!(outcome.active_torque, 1);
}

#[test]
fn limits_that_cannot_hold_are_dropped_and_reported() {
    // gravity 50 N·m against a 10 N·m effort limit, with |θ̈| ≤ 1 (M = 1): no θ̈ keeps both
    let mut joints = unlimited(1).joints;
    joints[0].max_deceleration = 1.0;
    let limits = QpLimits {
        effort: vec![10.0],
        joints,
    };
    let mut qp = TorqueQp::new(1, 1, limits, 0.01);
    let state = State {
        mass: Mat::identity(1, 1),
        nle: vec![50.0],
        jacobian: Mat::zeros(1, 1),
        r: vec![0.0],
        q: vec![0.0],
        v: vec![0.0],
        q_ref: vec![0.0],
    };
    // J = 0: the task row is dependent, and the relaxed problem infeasible with the limits
    let qdd = qp.solve(QpMethod::Stability, &state.inputs()).unwrap()[0];
    let outcome = qp.outcome();
    assert!(
        outcome.task_relaxed && outcome.limits_dropped,
        "{outcome:?}"
    );
    assert_eq!(qdd, -50.0, "the free problem: θ̈ = −M⁻¹N");
    // tsid-qp drops them too
    qp.solve(QpMethod::Tsid(TsidWeights::default()), &state.inputs())
        .unwrap();
    assert!(qp.outcome().limits_dropped);
}

#[test]
fn tsid_qp_without_active_limits_is_the_weighted_minimiser() {
    let (n, m) = (7, 6);
    let mut rng = Rng(99);
    let mut qp = TorqueQp::new(n, m, unlimited(n), 0.002);
    let w = TsidWeights::default();
    for case in 0..50 {
        let state = random_state(&mut rng, n, m);
        let qdd = qp
            .solve(QpMethod::Tsid(w), &state.inputs())
            .unwrap()
            .to_vec();
        // H = w_t JᵀJ + w_p I + w_τ MᵀM, H θ̈ = w_t Jᵀr + w_p θ̈_post − w_τ MᵀN
        let (j, mm) = (&state.jacobian, &state.mass);
        let mut h = j.transpose() * j * w.task + mm.transpose() * mm * w.torque;
        for i in 0..n {
            h[(i, i)] += w.posture;
        }
        let post = Mat::from_fn(n, 1, |i, _| {
            w.kp * (state.q_ref[i] - state.q[i]) - w.kd * state.v[i]
        });
        let r = Mat::from_fn(m, 1, |i, _| state.r[i]);
        let nle = Mat::from_fn(n, 1, |i, _| state.nle[i]);
        let rhs =
            j.transpose() * &r * w.task + &post * w.posture - mm.transpose() * &nle * w.torque;
        let expected = h.partial_piv_lu().solve(&rhs);
        let expected: Vec<f64> = (0..n).map(|i| expected[(i, 0)]).collect();
        let scale = expected.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        assert!(
            max_diff(&qdd, &expected) <= 1e-8 * scale,
            "case {case}: {:e}",
            max_diff(&qdd, &expected)
        );
    }
}

/// The inequality rows of a step rebuilt from the state (the stability row with θ̇_h = P q̇ by
/// the normal equations, ±M rows, ±identity rows with the viability bounds) and their bounds.
fn inequalities(
    state: &State,
    limits: &QpLimits,
    dt: f64,
    stability: bool,
) -> (Mat<f64>, Vec<f64>) {
    let n = state.v.len();
    let mut c = Mat::zeros(1 + 4 * n, n);
    let mut d = vec![0.0; 1 + 4 * n];
    if stability {
        let j = &state.jacobian;
        let jjt = j * j.transpose();
        let jv = j * Mat::from_fn(n, 1, |i, _| state.v[i]);
        let y = jjt.partial_piv_lu().solve(&jv);
        let correction = j.transpose() * &y;
        for k in 0..n {
            c[(0, k)] = state.v[k] - correction[(k, 0)];
        }
    } else {
        d[0] = f64::INFINITY;
    }
    for i in 0..n {
        for k in 0..n {
            c[(1 + i, k)] = state.mass[(i, k)];
            c[(1 + n + i, k)] = -state.mass[(i, k)];
        }
        d[1 + i] = limits.effort[i] - state.nle[i];
        d[1 + n + i] = limits.effort[i] + state.nle[i];
        let b = acceleration_bounds(state.q[i], state.v[i], &limits.joints[i], dt);
        c[(1 + 2 * n + i, i)] = 1.0;
        c[(1 + 3 * n + i, i)] = -1.0;
        d[1 + 2 * n + i] = b.upper;
        d[1 + 3 * n + i] = -b.lower;
    }
    (c, d)
}

/// The KKT conditions of both QPs at the returned θ̈ and multipliers, on random states with
/// active limits: stationarity `Hθ̈ + g + Jᵀλ + Cᵀμ = 0`, primal feasibility, `μ ≥ 0` and
/// complementary slackness, with the problem rebuilt here from the state.
#[test]
fn the_kkt_conditions_hold_at_the_returned_solutions() {
    let (n, m) = (7, 6);
    let mut rng = Rng(2024);
    let limits = limited(n, 40.0);
    let dt = 0.002;
    let mut qp = TorqueQp::new(n, m, limits.clone(), dt);
    let w = TsidWeights::default();
    let (mut checked, mut active) = (0, 0);
    for case in 0..200 {
        let state = random_state(&mut rng, n, m);
        for method in [QpMethod::Stability, QpMethod::Tsid(w)] {
            let stability = matches!(method, QpMethod::Stability);
            let x = qp.solve(method, &state.inputs()).unwrap().to_vec();
            let Some((lambda, mu)) = qp.multipliers() else {
                assert!(
                    qp.outcome().task_relaxed,
                    "case {case}: multipliers of a kept step"
                );
                continue;
            };
            let (lambda, mu) = (lambda.to_vec(), mu.to_vec());
            let (c, d) = inequalities(&state, &limits, dt, stability);
            // the objective's gradient H x + g
            let (j, mm) = (&state.jacobian, &state.mass);
            let xm = Mat::from_fn(n, 1, |i, _| x[i]);
            let mut gradient = if stability {
                let minv_n = mm
                    .partial_piv_lu()
                    .solve(&Mat::from_fn(n, 1, |i, _| state.nle[i]));
                &xm + &minv_n
            } else {
                let mut h = j.transpose() * j * w.task + mm.transpose() * mm * w.torque;
                for i in 0..n {
                    h[(i, i)] += w.posture;
                }
                let post = Mat::from_fn(n, 1, |i, _| {
                    w.kp * (state.q_ref[i] - state.q[i]) - w.kd * state.v[i]
                });
                let r = Mat::from_fn(m, 1, |i, _| state.r[i]);
                let nle = Mat::from_fn(n, 1, |i, _| state.nle[i]);
                &h * &xm - j.transpose() * &r * w.task - &post * w.posture
                    + mm.transpose() * &nle * w.torque
            };
            if stability {
                gradient += j.transpose() * Mat::from_fn(m, 1, |i, _| lambda[i]);
            }
            gradient += c.transpose() * Mat::from_fn(c.nrows(), 1, |i, _| mu[i]);
            let scale = 1.0
                + x.iter()
                    .chain(&lambda)
                    .chain(&mu)
                    .fold(0.0f64, |s, v| s.max(v.abs()))
                + state.nle.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..n {
                assert!(
                    gradient[(i, 0)].abs() <= 1e-8 * scale,
                    "case {case} {method:?}: stationarity row {i}: {:e}",
                    gradient[(i, 0)]
                );
            }
            for row in 0..c.nrows() {
                let cx: f64 = (0..n).map(|k| c[(row, k)] * x[k]).sum();
                let slack = d[row] - cx;
                assert!(
                    slack >= -1e-8 * scale,
                    "case {case} {method:?}: row {row} violated by {:e}",
                    -slack
                );
                assert!(mu[row] >= 0.0, "case {case}: μ_{row} < 0");
                if slack.is_finite() {
                    assert!(
                        (mu[row] * slack).abs() <= 1e-8 * scale * scale,
                        "case {case} {method:?}: complementarity row {row}"
                    );
                } else {
                    assert_eq!(mu[row], 0.0);
                }
                active += usize::from(mu[row] > 0.0);
            }
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked} steps checked");
    assert!(
        active > 50,
        "{active} active rows with positive multipliers"
    );
}
