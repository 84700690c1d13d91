//! iLQR on the KUKA iiwa: reach a pose of the flange in 1 s at 10 ms with a torque cost, the
//! dynamics discretised by semi-implicit Euler on the manifold and linearised with rbd's
//! analytical ABA derivatives through [`EulerStep`] (docs/derivatives.md).
//!
//! Cost: `Σ_k ½ w_u |u_k − g(q_k)|² + ½ w_p |p(q_T) − p*|² + ½ w_R |log(R*ᵀ R(q_T))|² + ½ w_v |v_T|²`,
//! u the joint torques (N·m; the torque beyond gravity compensation is what costs), the target the flange's placement at another posture. The
//! terminal cost is Gauss–Newton (its gradient exact, its Hessian JᵀWJ); the backward pass is
//! the textbook one with a Levenberg regularisation of Q_uu, the forward pass a backtracking
//! line search on the true cost, the feedback acting on the state difference on the manifold.
//! Converged when the relative cost decrease of an accepted step falls below 1e-6.
//!
//! The same problem is then solved with the step's Jacobians taken by central differences
//! (2 × 3 × 7 steps per knot) for comparison: iterations, cost and wall time of both.
//!
//! `cargo run --release --example ilqr_reach [URDF]`; prints one line per solve, and exits
//! non-zero when a solve does not converge or misses the pose by more than 1 mm / 1 mrad.

use std::time::Instant;

use rbd::core::nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use rbd::core::{
    Data, EulerStep, Model, aba, difference, frame_placement, gravity_derivatives, integrate,
};
use rbd::jacobian::{ReferenceFrame, frame_id, frame_jacobian};

const DT: f64 = 0.01;
const STEPS: usize = 100;
const W_U: f64 = 1e-2;
const W_P: f64 = 1e6;
const W_R: f64 = 1e5;
const W_V: f64 = 1e2;
const MAX_ITERATIONS: usize = 200;
const TOLERANCE: f64 = 1e-6;

/// How the step's Jacobians are obtained.
#[derive(Clone, Copy, PartialEq)]
enum Derivatives {
    Analytical,
    FiniteDifferences,
}

struct Problem {
    model: Model,
    frame: usize,
    q0: Vec<f64>,
    /// A posture at the target pose (the initial guess's end).
    goal: Vec<f64>,
    target_p: Vector3<f64>,
    target_r: Matrix3<f64>,
}

/// A trajectory: states x_0..x_T (q, v) and torques u_0..u_{T−1}.
#[derive(Clone)]
struct Trajectory {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    u: Vec<Vec<f64>>,
}

/// SO(3)'s right-Jacobian inverse at `r`: `log(exp(r) exp(δ)) = r + J_r⁻¹(r) δ + O(δ²)`.
fn right_jacobian_inverse_so3(r: &Vector3<f64>) -> Matrix3<f64> {
    let t = r.norm();
    let w = r.cross_matrix();
    let c = if t < 1e-4 {
        1.0 / 12.0 + t * t / 720.0
    } else {
        1.0 / (t * t) - (1.0 + t.cos()) / (2.0 * t * t.sin())
    };
    Matrix3::identity() + w * 0.5 + w * w * c
}

impl Problem {
    /// One step without derivatives.
    fn step(&self, data: &mut Data, q: &[f64], v: &[f64], u: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let ddq = aba(&self.model, data, q, v, u).expect("the iiwa has inertia everywhere");
        let v_next: Vec<f64> = v.iter().zip(ddq).map(|(v, a)| v + DT * a).collect();
        let mut q_next = vec![0.0; self.model.nq()];
        integrate(&self.model, q, &v_next, DT, &mut q_next);
        (q_next, v_next)
    }

    fn rollout(&self, data: &mut Data, u: &[Vec<f64>]) -> Trajectory {
        let mut q = vec![self.q0.clone()];
        let mut v = vec![vec![0.0; self.model.nv()]];
        for uk in u {
            let (qn, vn) = self.step(data, q.last().unwrap(), v.last().unwrap(), uk);
            q.push(qn);
            v.push(vn);
        }
        Trajectory {
            q,
            v,
            u: u.to_vec(),
        }
    }

    /// The terminal residuals (position, orientation, velocity) and their Jacobian on the
    /// tangent space of (q, v), rows [p (3); log R (3); v (n)], columns [δq; δv].
    fn terminal(&self, data: &mut Data, q: &[f64], v: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.model.nv();
        rbd::core::forward_kinematics(&self.model, data, q);
        let pose = frame_placement(&self.model, data, self.frame);
        let e_p = pose.translation - self.target_p;
        let e_r = Rotation3::from_matrix_unchecked(self.target_r.transpose() * pose.rotation)
            .scaled_axis();
        let mut j_lwa = rbd::core::faer::Mat::zeros(6, n);
        let mut j_local = rbd::core::faer::Mat::zeros(6, n);
        let world = ReferenceFrame::LocalWorldAligned;
        frame_jacobian(&self.model, data, self.frame, world, j_lwa.as_mut()).unwrap();
        frame_jacobian(
            &self.model,
            data,
            self.frame,
            ReferenceFrame::Local,
            j_local.as_mut(),
        )
        .unwrap();
        let jr_inv = right_jacobian_inverse_so3(&e_r);
        let mut r = DVector::zeros(6 + n);
        let mut jac = DMatrix::zeros(6 + n, 2 * n);
        for i in 0..3 {
            r[i] = W_P.sqrt() * e_p[i];
            r[3 + i] = W_R.sqrt() * e_r[i];
            for c in 0..n {
                jac[(i, c)] = W_P.sqrt() * j_lwa[(i, c)];
                let angular: f64 = (0..3).map(|k| jr_inv[(i, k)] * j_local[(3 + k, c)]).sum();
                jac[(3 + i, c)] = W_R.sqrt() * angular;
            }
        }
        for i in 0..n {
            r[6 + i] = W_V.sqrt() * v[i];
            jac[(6 + i, n + i)] = W_V.sqrt();
        }
        (r, jac)
    }

    /// The running residual `e = u − g(q)` (the torque beyond gravity compensation, N·m) and
    /// `G = ∂g/∂q` on the tangent space.
    fn effort(&self, data: &mut Data, q: &[f64], u: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.model.nv();
        gravity_derivatives(&self.model, data, q);
        let e = DVector::from_iterator(n, u.iter().zip(&data.gravity_torque).map(|(u, g)| u - g));
        (e, DMatrix::from_fn(n, n, |r, c| data.dtau_dq[(r, c)]))
    }

    fn cost(&self, data: &mut Data, t: &Trajectory) -> f64 {
        let running: f64 = (0..STEPS)
            .map(|k| 0.5 * W_U * self.effort(data, &t.q[k], &t.u[k]).0.norm_squared())
            .sum();
        let (r, _) = self.terminal(data, &t.q[STEPS], &t.v[STEPS]);
        running + 0.5 * r.norm_squared()
    }

    /// A = ∂x_{k+1}/∂x_k, B = ∂x_{k+1}/∂u_k at every knot.
    fn linearize(
        &self,
        data: &mut Data,
        euler: &mut EulerStep,
        t: &Trajectory,
        how: Derivatives,
    ) -> Vec<Knot> {
        let n = self.model.nv();
        (0..STEPS)
            .map(|k| {
                let (q, v, u) = (&t.q[k], &t.v[k], &t.u[k]);
                let (a, b) = match how {
                    Derivatives::Analytical => {
                        euler.linearize(&self.model, data, q, v, u, None).unwrap();
                        let a = euler.state_jacobian();
                        let b = euler.control_jacobian();
                        (
                            DMatrix::from_fn(2 * n, 2 * n, |r, c| a[(r, c)]),
                            DMatrix::from_fn(2 * n, n, |r, c| b[(r, c)]),
                        )
                    }
                    Derivatives::FiniteDifferences => self.finite_differences(data, q, v, u),
                };
                let (e, g) = self.effort(data, q, u);
                Knot { a, b, e, g }
            })
            .collect()
    }

    /// The step's Jacobians by central differences on the manifold (h = 1e-6).
    fn finite_differences(
        &self,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        u: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let (nq, n, h) = (self.model.nq(), self.model.nv(), 1e-6);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, n);
        let mut dq = vec![0.0; n];
        for c in 0..3 * n {
            let column = |data: &mut Data, sign: f64| {
                let (mut qp, mut vp, mut up) = (vec![0.0; nq], v.to_vec(), u.to_vec());
                let mut e = vec![0.0; n];
                if c < n {
                    e[c] = sign * h;
                }
                integrate(&self.model, q, &e, 1.0, &mut qp);
                if (n..2 * n).contains(&c) {
                    vp[c - n] += sign * h;
                } else if c >= 2 * n {
                    up[c - 2 * n] += sign * h;
                }
                self.step(data, &qp, &vp, &up)
            };
            let (q1, v1) = column(data, 1.0);
            let (q0, v0) = column(data, -1.0);
            difference(&self.model, &q0, &q1, &mut dq);
            for r in 0..n {
                let (dqr, dvr) = (dq[r] / (2.0 * h), (v1[r] - v0[r]) / (2.0 * h));
                if c < 2 * n {
                    a[(r, c)] = dqr;
                    a[(n + r, c)] = dvr;
                } else {
                    b[(r, c - 2 * n)] = dqr;
                    b[(n + r, c - 2 * n)] = dvr;
                }
            }
        }
        (a, b)
    }
}

/// The linearisation at one knot: the step's A, B and the running residual e with G = ∂g/∂q.
struct Knot {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    e: DVector<f64>,
    g: DMatrix<f64>,
}

/// ∂ℓ/∂x, ∂²ℓ/∂x² (Gauss–Newton) and ∂²ℓ/∂u∂x of the running cost ½ w_u |u − g(q)|² at a knot.
fn running_derivatives(knot: &Knot, n: usize) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut lx = DVector::zeros(2 * n);
    lx.rows_mut(0, n)
        .copy_from(&(-(knot.g.transpose() * &knot.e) * W_U));
    let mut lxx = DMatrix::zeros(2 * n, 2 * n);
    lxx.view_mut((0, 0), (n, n))
        .copy_from(&(knot.g.transpose() * &knot.g * W_U));
    let mut lux = DMatrix::zeros(n, 2 * n);
    lux.view_mut((0, 0), (n, n)).copy_from(&(-&knot.g * W_U));
    (lx, lxx, lux)
}

/// The result of one solve.
struct Solve {
    iterations: usize,
    cost: f64,
    position_error: f64,
    orientation_error: f64,
    converged: bool,
    seconds: f64,
    /// Of `seconds`, the time spent in the step's Jacobians (and the running cost's).
    linearize_seconds: f64,
}

fn solve(problem: &Problem, how: Derivatives) -> Solve {
    let model = &problem.model;
    let n = model.nv();
    let mut data = Data::new(model);
    let mut euler = EulerStep::new(model, DT);
    let start = Instant::now();
    // initial guess: the inverse dynamics of a quintic joint path from the start posture to an
    // inverse-kinematics solution of the pose (here the posture the target was taken from),
    // rest to rest; iLQR then trades its torques against the terminal cost
    let guess: Vec<Vec<f64>> = (0..STEPS)
        .map(|k| {
            let s = k as f64 / STEPS as f64;
            let (blend, rate, accel) = (
                s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
                30.0 * s * s * (1.0 - s) * (1.0 - s),
                60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
            );
            let duration = STEPS as f64 * DT;
            let path = |i: usize| problem.goal[i] - problem.q0[i];
            let q: Vec<f64> = (0..n).map(|i| problem.q0[i] + blend * path(i)).collect();
            let v: Vec<f64> = (0..n).map(|i| rate * path(i) / duration).collect();
            let a: Vec<f64> = (0..n)
                .map(|i| accel * path(i) / (duration * duration))
                .collect();
            rbd::core::rnea(model, &mut data, &q, &v, &a).to_vec()
        })
        .collect();
    let mut t = problem.rollout(&mut data, &guess);
    let mut cost = problem.cost(&mut data, &t);
    let mut mu = 1e-6;
    let (mut iterations, mut converged) = (0, false);
    let mut linearize_seconds = 0.0;
    while iterations < MAX_ITERATIONS && !converged {
        iterations += 1;
        let started = Instant::now();
        let dynamics = problem.linearize(&mut data, &mut euler, &t, how);
        linearize_seconds += started.elapsed().as_secs_f64();
        // backward pass
        let (r, jac) = problem.terminal(&mut data, &t.q[STEPS], &t.v[STEPS]);
        let mut vx = jac.transpose() * &r;
        let mut vxx = jac.transpose() * &jac;
        let mut gains = Vec::with_capacity(STEPS);
        let mut expected = (0.0, 0.0);
        let mut failed = false;
        for k in (0..STEPS).rev() {
            let knot = &dynamics[k];
            let (a, b) = (&knot.a, &knot.b);
            let (lx, lxx, lux) = running_derivatives(knot, n);
            let qx = lx + a.transpose() * &vx;
            let qu = &knot.e * W_U + b.transpose() * &vx;
            let qxx = lxx + a.transpose() * &vxx * a;
            let quu = DMatrix::identity(n, n) * (W_U + mu) + b.transpose() * &vxx * b;
            let qux = lux + b.transpose() * &vxx * a;
            let Some(chol) = quu.clone().cholesky() else {
                failed = true;
                break;
            };
            let kff = -chol.solve(&qu);
            let kfb = -chol.solve(&qux);
            expected.0 += kff.dot(&qu);
            expected.1 += 0.5 * kff.dot(&(&quu * &kff));
            vx = &qx
                + kfb.transpose() * &quu * &kff
                + kfb.transpose() * &qu
                + qux.transpose() * &kff;
            vxx = &qxx
                + kfb.transpose() * &quu * &kfb
                + kfb.transpose() * &qux
                + qux.transpose() * &kfb;
            vxx = (&vxx + vxx.transpose()) * 0.5;
            gains.push((kff, kfb));
        }
        if failed {
            mu *= 10.0;
            continue;
        }
        gains.reverse();
        // forward pass: backtracking on the true cost
        let mut accepted = false;
        let mut alpha = 1.0;
        while alpha > 1e-4 {
            let mut q = problem.q0.clone();
            let mut v = vec![0.0; n];
            let mut u_new = Vec::with_capacity(STEPS);
            let mut dq = vec![0.0; n];
            for (k, (kff, kfb)) in gains.iter().enumerate() {
                difference(model, &t.q[k], &q, &mut dq);
                let dx: DVector<f64> = DVector::from_iterator(
                    2 * n,
                    dq.iter()
                        .copied()
                        .chain(v.iter().zip(&t.v[k]).map(|(a, b)| a - b)),
                );
                let du = kff * alpha + kfb * dx;
                let uk: Vec<f64> = t.u[k].iter().zip(du.iter()).map(|(u, d)| u + d).collect();
                let (qn, vn) = problem.step(&mut data, &q, &v, &uk);
                q = qn;
                v = vn;
                u_new.push(uk);
            }
            let candidate = problem.rollout(&mut data, &u_new);
            let new_cost = problem.cost(&mut data, &candidate);
            let predicted = -(alpha * expected.0 + alpha * alpha * expected.1);
            if new_cost < cost && (cost - new_cost) >= 1e-4 * predicted.max(0.0) {
                if std::env::var_os("ILQR_TRACE").is_some() {
                    eprintln!("{iterations} cost {new_cost:.6e} alpha {alpha} mu {mu:e}");
                }
                converged = (cost - new_cost) / cost < TOLERANCE;
                t = candidate;
                cost = new_cost;
                accepted = true;
                // a full step trusts the model: regularise less; a short one: more
                mu = if alpha == 1.0 {
                    (mu / 10.0).max(1e-9)
                } else {
                    mu * 10.0
                };
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            mu *= 10.0;
            if mu > 1e6 {
                break;
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    rbd::core::forward_kinematics(model, &mut data, &t.q[STEPS]);
    let pose = frame_placement(model, &data, problem.frame);
    Solve {
        iterations,
        cost,
        position_error: (pose.translation - problem.target_p).norm(),
        orientation_error: Rotation3::from_matrix_unchecked(
            problem.target_r.transpose() * pose.rotation,
        )
        .angle(),
        converged,
        seconds,
        linearize_seconds,
    }
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| format!("{}/robots/iiwa.urdf", env!("CARGO_MANIFEST_DIR")));
    let model = match Model::from_urdf_file(&path) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("ilqr_reach: {e}");
            std::process::exit(2);
        }
    };
    // the flange: the last link of the chain
    let flange = model
        .frames()
        .last()
        .map(|f| f.name.clone())
        .unwrap_or_default();
    let frame = match frame_id(&model, &flange) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("ilqr_reach: {path}: {e}");
            std::process::exit(2);
        }
    };
    // start and goal postures (rad); the target is the flange's placement at the goal
    let q0 = vec![0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0];
    let goal = vec![0.3, 0.7, -0.2, -1.0, 0.2, 0.6, 0.2];
    let mut data = Data::new(&model);
    rbd::core::forward_kinematics(&model, &mut data, &goal);
    let target = frame_placement(&model, &data, frame);
    let problem = Problem {
        model,
        frame,
        q0,
        goal,
        target_p: target.translation,
        target_r: target.rotation,
    };
    let mut ok = true;
    for (name, how) in [
        ("analytical", Derivatives::Analytical),
        ("finite differences", Derivatives::FiniteDifferences),
    ] {
        let s = solve(&problem, how);
        println!(
            "{name:>18}: {} iterations, cost {:.6e}, final error {:.3} mm / {:.3} mrad, {:.3} s ({:.3} s in the Jacobians), {}",
            s.iterations,
            s.cost,
            s.position_error * 1e3,
            s.orientation_error * 1e3,
            s.seconds,
            s.linearize_seconds,
            if s.converged {
                "converged"
            } else {
                "NOT converged"
            }
        );
        ok &= s.converged && s.position_error <= 1e-3 && s.orientation_error <= 1e-3;
    }
    if !ok {
        eprintln!("ilqr_reach: a solve did not converge to the pose within 1 mm / 1 mrad");
        std::process::exit(1);
    }
}
