//! The O(n) resolution path agrees with the dense one on random chains and trees of 3–200
//! joints: `ArticulatedSolver` solves and products against CRBA + Cholesky (and ABA), and
//! `OperatorResolver` (articulated-body operator, and the dense operator) against `Resolver`
//! on M from the CRBA, for every strategy it supports: θ̈, τ = Mθ̈ + N and the diagnostics.

mod common;

use common::assert_close;
use common::random_robot::{seeded_robot, urdf};
use faer::Mat;
use rbd_core::{
    ArticulatedSolver, Data, Model, ShiftedSolver, aba, cholesky, crba, nonlinear_effects,
};
use rbd_jacobian::Task;
use rbd_resolve::{
    DenseInertia, InertiaOperator, Inputs, NormFallback, OperatorInputs, OperatorResolver,
    ResolveError, Resolver, Strategy, torque_into,
};
use rbd_sim::ArticulatedInertia;
use rbd_test_support::Rng;
use rbd_test_support::random_robot::random_state;

/// 1e-10 relative to the size of the quantity, as the issue asks.
const REL: f64 = 1e-10;

/// (seed, movable joints, tree) of the robots compared: chains and trees from 3 to 200 joints.
fn robots() -> Vec<(u64, usize, bool)> {
    let mut out = Vec::new();
    for (k, &n) in [3usize, 4, 7, 9, 13, 25, 40, 64, 100, 150, 200]
        .iter()
        .enumerate()
    {
        out.push((100 + k as u64, n, false));
        out.push((200 + k as u64, n, true));
    }
    out
}

fn model(seed: u64, n: usize, tree: bool) -> Model {
    Model::from_urdf_str(&urdf(&seeded_robot(seed, n, tree))).expect("generated URDF loads")
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn strategies() -> Vec<Strategy> {
    let mut s: Vec<Strategy> = Strategy::all_default()
        .into_iter()
        .filter(|s| OperatorResolver::supports(*s))
        .collect();
    // the chatter-free variants of Eq. 20
    for name in Strategy::SWITCHING_VARIANT_NAMES {
        s.push(Strategy::from_name(name).expect("known variant"));
    }
    // both branches of norm switching, both fallbacks
    for alpha in [1e-9, 1e9] {
        for fallback in [
            NormFallback::WeightedParticular,
            NormFallback::Pseudoinverse,
        ] {
            s.push(Strategy::NormSwitching { alpha, fallback });
        }
    }
    s
}

#[test]
fn articulated_solver_matches_crba_cholesky_and_aba() {
    for (seed, n, tree) in robots() {
        let mut model = model(seed, n, tree);
        let mut rng = Rng::new(seed ^ 0xA5A5);
        let (q, _) = random_state(&model, &mut rng);
        if seed % 2 == 1 {
            // rotor inertia on every other robot: joint-space inertia on M's diagonal
            let armature: Vec<f64> = (0..model.nv()).map(|_| rng.uniform(0.0, 0.5)).collect();
            model.set_armature(&armature).unwrap();
        }
        let x: Vec<f64> = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, &q).clone();
        let mut l = Mat::zeros(model.nv(), model.nv());
        cholesky::factor(m.as_ref(), &mut l).unwrap();
        let mut solver = ArticulatedSolver::new(&model);
        solver.factor(&model, &mut data, &q).unwrap();

        // M x against the CRBA's M
        let mut mx = vec![0.0; model.nv()];
        solver.apply(&model, &x, &mut mx);
        let want: Vec<f64> = (0..model.nv())
            .map(|i| (0..model.nv()).map(|j| m[(i, j)] * x[j]).sum())
            .collect();
        assert_close(
            &format!("Mx, robot {seed} ({n}, tree {tree})"),
            &mx,
            &want,
            REL,
        );
        // M⁻¹x against the Cholesky solve, and M⁻¹(Mx) = x
        let mut sx = x.clone();
        solver.solve_in_place(&model, &mut sx);
        let mut want = x.clone();
        cholesky::solve_in_place(&l, &mut want);
        assert_close(&format!("M⁻¹x, robot {seed}"), &sx, &want, REL);
        solver.solve_in_place(&model, &mut mx);
        assert_close(&format!("M⁻¹Mx, robot {seed}"), &mx, &x, REL);
        // M⁻¹x is ABA at zero velocity and zero gravity
        model.set_gravity(nalgebra::Vector3::zeros());
        let mut data0 = Data::new(&model);
        let zero = vec![0.0; model.nv()];
        let ddq = aba(&model, &mut data0, &q, &zero, &x).unwrap().to_vec();
        assert_close(&format!("ABA, robot {seed}"), &sx, &ddq, REL);
    }
}

/// The instant of a random robot: M, N, J of the last link's full pose, J̇q̇-like bias and a
/// commanded acceleration, both random.
struct Instant {
    model: Model,
    q: Vec<f64>,
    v: Vec<f64>,
    m: Mat<f64>,
    nl: Vec<f64>,
    jac: Mat<f64>,
    bias: Vec<f64>,
    task: Vec<f64>,
}

fn instant(seed: u64, n: usize, tree: bool) -> Instant {
    let model = model(seed, n, tree);
    let mut rng = Rng::new(seed ^ 0x5A5A);
    let (q, v) = random_state(&model, &mut rng);
    let mut data = Data::new(&model);
    rbd_core::forward_kinematics_velocity(&model, &mut data, &q, &v);
    let tip = model.frames().last().unwrap().name.clone();
    let mut task = Task::full_pose(&model, &tip).unwrap();
    let jac = task.jacobian(&model, &data).unwrap().to_owned();
    let m = crba(&model, &mut data, &q).clone();
    let nl = nonlinear_effects(&model, &mut data, &q, &v).to_vec();
    let rows = jac.nrows();
    let bias = (0..rows).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let task = (0..rows).map(|_| rng.uniform(-3.0, 3.0)).collect();
    Instant {
        model,
        q,
        v,
        m,
        nl,
        jac,
        bias,
        task,
    }
}

#[test]
fn operator_resolver_matches_dense_resolver_on_random_trees() {
    let mut compared = 0;
    let mut worst_conditioned = Vec::new();
    for (seed, n, tree) in robots() {
        let s = instant(seed, n, tree);
        let (rows, nv) = (s.jac.nrows(), s.model.nv());
        let inputs = Inputs {
            inertia: s.m.as_ref(),
            nonlinear: &s.nl,
            jacobian: s.jac.as_ref(),
            bias: &s.bias,
            task_acceleration: &s.task,
            velocity: &s.v,
        };
        let op_inputs = OperatorInputs {
            nonlinear: &s.nl,
            jacobian: s.jac.as_ref(),
            bias: &s.bias,
            task_acceleration: &s.task,
            velocity: &s.v,
        };
        let mut data = Data::new(&s.model);
        let mut solver = ArticulatedSolver::new(&s.model);
        solver.factor(&s.model, &mut data, &s.q).unwrap();
        let mut shifted = ShiftedSolver::new(&s.model);
        let mut dense_op = DenseInertia::new(nv);
        dense_op.factor(s.m.as_ref()).unwrap();
        let mut dense = Resolver::new(rows, nv);
        let m_norm = (0..nv)
            .map(|i| (0..nv).map(|j| s.m[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let mut recursive = OperatorResolver::new(rows, nv);
        for strategy in strategies() {
            let what = format!("{strategy} on robot {seed} ({n} joints, tree {tree})");
            let (want, want_d) = dense.resolve(strategy, &inputs).unwrap();
            let (want, want_d) = (want.to_vec(), want_d);
            let mut want_tau = vec![0.0; nv];
            torque_into(s.m.as_ref(), &want, &s.nl, &mut want_tau);
            for name in ["articulated", "dense"] {
                let mut articulated =
                    ArticulatedInertia::with_weight(&s.model, &mut solver, &mut shifted);
                let op: &mut dyn rbd_resolve::InertiaOperator = if name == "articulated" {
                    &mut articulated
                } else {
                    &mut dense_op
                };
                let (got, got_d) = recursive.resolve(strategy, &op_inputs, op).unwrap();
                let got = got.to_vec();
                // every strategy solves the task exactly when J has full row rank
                if got_d.rank == rows {
                    let residual = task_residual(&s, &got);
                    assert!(
                        residual <= REL,
                        "task residual {residual:e} of {what}, {name}"
                    );
                }
                // the least-squares form of [M(I − J⁺J)]⁺ and the damped-torque weight
                // (W ≈ M², conditioned as M squared) meet their defining conditions to 1e-10
                // everywhere; their θ̈ and the dense path's agree to 1e-10 below 100 joints, and
                // beyond, where the conditioning of M Z or W on long chains amplifies round-off
                // in both paths, to 1e-9 (2e-8 for W, conditioned as M squared; the worst
                // differences seen are printed)
                let mut limit = REL;
                // (a task with a null space; with rank 0 there is no optimum to check)
                let redundant = got_d.rank > 0 && got_d.rank < nv;
                if let Some(got_optimality) = optimality(&s, &got, strategy).filter(|_| redundant) {
                    assert!(
                        got_optimality <= REL,
                        "{what}, {name}: optimality {got_optimality:e}"
                    );
                    if n >= 100 {
                        // W's condition number is about M's squared
                        limit = if matches!(strategy, Strategy::DampedTorque { .. }) {
                            2e-8
                        } else {
                            1e-9
                        };
                    }
                    let dense_optimality = optimality(&s, &want, strategy).unwrap_or(0.0);
                    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                    let err = got
                        .iter()
                        .zip(&want)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    worst_conditioned.push((
                        strategy.name(),
                        seed,
                        n,
                        err / scale,
                        got_optimality,
                        dense_optimality,
                    ));
                }
                assert_close(&format!("θ̈ of {what}, {name} operator"), &got, &want, limit);
                assert_eq!(got_d.rank, want_d.rank, "{what}");
                assert_eq!(got_d.inner_rank, want_d.inner_rank, "{what}");
                assert_eq!(
                    got_d.homogeneous_applied, want_d.homogeneous_applied,
                    "{what}"
                );
                // a dot product is accurate relative to the product of its factors' norms
                let scale = (norm(dense.homogeneous_velocity())
                    * norm(dense.homogeneous_acceleration()))
                .max(1.0);
                assert!(
                    (got_d.stability_index - want_d.stability_index).abs() <= REL * scale,
                    "stability index of {what}: {} vs {}",
                    got_d.stability_index,
                    want_d.stability_index
                );
                // τ = Mθ̈ + N is accurate relative to the terms it sums, ‖M‖‖θ̈‖ + ‖N‖: θ̈'s
                // own error (1e-10 of ‖θ̈‖) reaches τ multiplied by M, and the torque-optimal
                // strategies cancel N down to a small τ (entries of 0.01 N·m against an N of
                // thousands on a 40-link chain)
                let tau = recursive.torque(op, &s.nl).unwrap().to_vec();
                let max_abs = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let scale = (m_norm * max_abs(&want) + max_abs(&s.nl)).max(1.0);
                let err = tau
                    .iter()
                    .zip(&want_tau)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    err <= limit * scale,
                    "τ of {what}, {name} operator: error {err:e}, scale {scale}"
                );
                compared += 1;
            }
        }
    }
    worst_conditioned.sort_by(|a, b| b.3.total_cmp(&a.3));
    eprintln!(
        "Hollerbach–Suh, damped null-space, damped torque: largest relative θ̈ differences (strategy, seed, joints, difference, optimality of the operator path, of the dense path): {:?}",
        &worst_conditioned[..6]
    );
    assert_eq!(compared, robots().len() * strategies().len() * 2);
}

/// `‖Jθ̈ − r‖∞` relative to `‖J‖∞‖θ̈‖∞ + ‖r‖∞` (the round-off of the product).
fn task_residual(s: &Instant, x: &[f64]) -> f64 {
    let (rows, nv) = (s.jac.nrows(), s.model.nv());
    let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0f64;
    for i in 0..rows {
        let jx: f64 = (0..nv).map(|l| s.jac[(i, l)] * x[l]).sum();
        let jrow: f64 = (0..nv).map(|l| s.jac[(i, l)].abs()).sum();
        let r = s.task[i] - s.bias[i];
        worst = worst.max((jx - r).abs() / (jrow * xmax + r.abs()).max(1e-300));
    }
    worst
}

/// The defining optimality condition of the strategies whose exact form is ill-conditioned on
/// long chains, relative to its scale; `None` for the others.
fn optimality(s: &Instant, qdd: &[f64], strategy: Strategy) -> Option<f64> {
    match strategy {
        Strategy::HollerbachSuh | Strategy::DampedNullSpace { .. } => {
            Some(torque_optimality(s, qdd, strategy))
        }
        Strategy::DampedTorque { beta } => Some(weight_optimality(s, qdd, beta)),
        _ => None,
    }
}

/// Damped torque's optimality: `θ̈ + βM⁻¹N = J_W⁺(·)` lies in `W⁻¹ range Jᵀ`, so
/// `(I − J⁺J) W (θ̈ + βM⁻¹N) = 0`, `W = (1 − β)I + βM²`; returns its ∞-norm relative to
/// `‖W‖ ‖θ̈ + βM⁻¹N‖`.
fn weight_optimality(s: &Instant, qdd: &[f64], beta: f64) -> f64 {
    let nv = s.model.nv();
    let mul = |y: &[f64]| -> Vec<f64> {
        (0..nv)
            .map(|i| (0..nv).map(|j| s.m[(i, j)] * y[j]).sum())
            .collect()
    };
    let mut l = Mat::zeros(nv, nv);
    cholesky::factor(s.m.as_ref(), &mut l).unwrap();
    let mut y = s.nl.clone();
    cholesky::solve_in_place(&l, &mut y);
    let y: Vec<f64> = qdd.iter().zip(&y).map(|(q, h)| q + beta * h).collect();
    let my = mul(&y);
    let mmy = mul(&my);
    let mut wy: Vec<f64> = (0..nv)
        .map(|i| (1.0 - beta) * y[i] + beta * mmy[i])
        .collect();
    let mut pinv = rbd_resolve::Pinv::new(s.jac.nrows(), nv);
    pinv.factor(s.jac.as_ref()).unwrap();
    pinv.project_null_in_place(&mut wy);
    let m_norm = (0..nv)
        .map(|i| (0..nv).map(|j| s.m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let w_norm = (1.0 - beta) + beta * m_norm * m_norm;
    let ymax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    wy.iter().fold(0.0f64, |m, x| m.max(x.abs())) / (w_norm * ymax)
}

/// Hollerbach–Suh's optimality: θ̈ minimises ‖Mθ̈ + N‖ over the task's solutions, so τ = Mθ̈ + N
/// is orthogonal to M null J: `(I − J⁺J) M τ = 0`; returns its ∞-norm relative to
/// `‖M‖(‖N‖ + ‖τ‖)`. Damped null-space with γ: the same for `θ̈_HS = θ̈_m + (θ̈ − θ̈_m)/γ`.
fn torque_optimality(s: &Instant, qdd: &[f64], strategy: Strategy) -> f64 {
    let nv = s.model.nv();
    let mut pinv = rbd_resolve::Pinv::new(s.jac.nrows(), nv);
    pinv.factor(s.jac.as_ref()).unwrap();
    let mut qdd_m = vec![0.0; nv];
    let r: Vec<f64> = s.task.iter().zip(&s.bias).map(|(x, b)| x - b).collect();
    pinv.apply(&r, &mut qdd_m);
    let gamma = match strategy {
        Strategy::DampedNullSpace { gamma } => gamma,
        _ => 1.0,
    };
    let hs: Vec<f64> = qdd
        .iter()
        .zip(&qdd_m)
        .map(|(q, m)| m + (q - m) / gamma)
        .collect();
    let mut tau = vec![0.0; nv];
    torque_into(s.m.as_ref(), &hs, &s.nl, &mut tau);
    let mut mtau = vec![0.0; nv];
    torque_into(s.m.as_ref(), &tau, &vec![0.0; nv], &mut mtau);
    pinv.project_null_in_place(&mut mtau);
    let m_norm = (0..nv)
        .map(|i| (0..nv).map(|j| s.m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let tau_scale = s.nl.iter().chain(&tau).fold(1.0f64, |m, x| m.max(x.abs()));
    let worst = mtau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    worst / (m_norm * tau_scale)
}

#[test]
fn damped_torque_needs_the_weight_solver() {
    let s = instant(7, 9, false);
    let nv = s.model.nv();
    let mut data = Data::new(&s.model);
    let mut solver = ArticulatedSolver::new(&s.model);
    solver.factor(&s.model, &mut data, &s.q).unwrap();
    let mut resolver = OperatorResolver::new(s.jac.nrows(), nv);
    let inputs = OperatorInputs {
        nonlinear: &s.nl,
        jacobian: s.jac.as_ref(),
        bias: &s.bias,
        task_acceleration: &s.task,
        velocity: &s.v,
    };
    // without a ShiftedSolver the articulated operator refuses 0 < β < 1, by name
    let mut op = ArticulatedInertia::new(&s.model, &mut solver);
    let e = resolver
        .resolve(Strategy::DampedTorque { beta: 0.5 }, &inputs, &mut op)
        .unwrap_err();
    assert_eq!(
        e,
        ResolveError::NeedsInertiaMatrix {
            strategy: "damped-torque"
        }
    );
    assert!(e.to_string().contains("damped-torque"), "{e}");
    // β = 0 and β = 1 need no shifted solve: minimum norm and inertia-weighted
    for (beta, same_as) in [
        (0.0, Strategy::MinimumNorm),
        (1.0, Strategy::InertiaWeighted),
    ] {
        let got = resolver
            .resolve(Strategy::DampedTorque { beta }, &inputs, &mut op)
            .unwrap()
            .0
            .to_vec();
        let want = resolver
            .resolve(same_as, &inputs, &mut op)
            .unwrap()
            .0
            .to_vec();
        assert_close(&format!("damped torque at β = {beta}"), &got, &want, REL);
    }
    // an operator of the wrong size is a shape error naming the inertia
    let mut small = DenseInertia::new(nv - 1);
    let e = resolver
        .resolve(Strategy::MinimumNorm, &inputs, &mut small)
        .unwrap_err();
    assert!(
        matches!(
            e,
            ResolveError::Shape {
                input: "inertia",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn shifted_solve_is_the_damped_torque_weight() {
    // ((1 − β)I + βM²)⁻¹x from the complex-shifted articulated solve against Cholesky of W
    for (seed, n, tree) in robots() {
        let s = instant(seed, n, tree);
        let nv = s.model.nv();
        let mut data = Data::new(&s.model);
        let mut solver = ArticulatedSolver::new(&s.model);
        solver.factor(&s.model, &mut data, &s.q).unwrap();
        let mut shifted = ShiftedSolver::new(&s.model);
        let mut dense = DenseInertia::new(nv);
        dense.factor(s.m.as_ref()).unwrap();
        let mut rng = Rng::new(seed);
        let x: Vec<f64> = (0..nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
        for beta in [1e-3, 0.3, 0.5, 0.9, 1.0 - 1e-6] {
            let mut op = ArticulatedInertia::with_weight(&s.model, &mut solver, &mut shifted);
            op.factor_damped_weight(beta).unwrap();
            let mut got = x.clone();
            op.solve_damped_weight_in_place(&mut got);
            dense.factor_damped_weight(beta).unwrap();
            let mut want = x.clone();
            dense.solve_damped_weight_in_place(&mut want);
            // W x back: the residual of each solve relative to ‖W‖‖x‖ (W is formed densely)
            let w_apply = |y: &[f64]| -> Vec<f64> {
                let my: Vec<f64> = (0..nv)
                    .map(|i| (0..nv).map(|j| s.m[(i, j)] * y[j]).sum())
                    .collect();
                (0..nv)
                    .map(|i| {
                        (1.0 - beta) * y[i]
                            + beta * (0..nv).map(|j| s.m[(i, j)] * my[j]).sum::<f64>()
                    })
                    .collect()
            };
            let residual = |y: &[f64]| {
                let wy = w_apply(y);
                let ymax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let m_norm = (0..nv)
                    .map(|i| (0..nv).map(|j| s.m[(i, j)].abs()).sum::<f64>())
                    .fold(0.0, f64::max);
                let w_norm = (1.0 - beta) + beta * m_norm * m_norm;
                wy.iter()
                    .zip(&x)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
                    / (w_norm * ymax)
            };
            let (r_got, r_want) = (residual(&got), residual(&want));
            assert!(
                r_got <= 1e-13,
                "shifted solve, robot {seed} ({n}), β = {beta}: residual {r_got:e} (Cholesky {r_want:e})"
            );
        }
    }
}

#[test]
fn a_joint_without_inertia_is_named_by_the_factorisation() {
    // as ABA: the bodies joint j2 moves have no inertia along its motion
    let model = Model::from_urdf_str(include_str!("urdf-malformed/massless-leaf.urdf")).unwrap();
    let mut data = Data::new(&model);
    let mut solver = ArticulatedSolver::new(&model);
    let e = solver.factor(&model, &mut data, &[0.3, -0.2]).unwrap_err();
    assert!(
        matches!(&e, rbd_core::DynamicsError::NoInertia { joint, link, .. } if joint == "j2" && link == "link2"),
        "{e}"
    );
    assert!(!solver.is_factored());
}
