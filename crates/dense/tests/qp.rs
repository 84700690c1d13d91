//! The dual active-set QP solver (`rbd_dense::qp`) against an independent oracle — the
//! enumeration of every candidate active set, each solved as an equality-constrained KKT
//! system, the feasible one with non-negative multipliers being the unique optimum of a
//! strictly convex problem — and against the KKT conditions on larger random problems; plus
//! infeasible, dependent, non-convex and degenerate (repeated-row) problems.

// the checks index matrices and vectors together, as the formulas they test are written
#![allow(clippy::needless_range_loop)]

use faer::Mat;
use nalgebra::{DMatrix, DVector};
use rbd_dense::qp::{DualActiveSet, QpProblem, QpStatus};

/// xorshift64*: a seeded generator of its own, so the problems do not change with a library.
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

struct Problem {
    h: Mat<f64>,
    g: Vec<f64>,
    a: Mat<f64>,
    b: Vec<f64>,
    c: Mat<f64>,
    d: Vec<f64>,
}

impl Problem {
    fn view(&self) -> QpProblem<'_> {
        QpProblem {
            hessian: self.h.as_ref(),
            gradient: &self.g,
            eq_matrix: self.a.as_ref(),
            eq_rhs: &self.b,
            ineq_matrix: self.c.as_ref(),
            ineq_rhs: &self.d,
        }
    }
}

/// H = BᵀB + 0.1 I, feasible by construction (a point x₀ meets the equalities and every
/// inequality with a margin in [0, 1), some with none).
fn random_problem(rng: &mut Rng, n: usize, p: usize, m: usize) -> Problem {
    let b_mat = Mat::from_fn(n, n, |_, _| rng.next());
    let mut h = b_mat.transpose() * &b_mat;
    for i in 0..n {
        h[(i, i)] += 0.1;
    }
    let x0: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    let g = (0..n).map(|_| 3.0 * rng.next()).collect();
    let a = Mat::from_fn(p, n, |_, _| rng.next());
    let b = (0..p)
        .map(|i| (0..n).map(|k| a[(i, k)] * x0[k]).sum())
        .collect();
    let c = Mat::from_fn(m, n, |_, _| rng.next());
    let d = (0..m)
        .map(|i| {
            let cx: f64 = (0..n).map(|k| c[(i, k)] * x0[k]).sum();
            cx + 0.5 * (rng.next() + 1.0) * (i % 3) as f64 / 2.0
        })
        .collect();
    Problem { h, g, a, b, c, d }
}

/// The optimum by enumeration: every subset S of the inequalities (|S| ≤ n − p) solved with
/// S as equalities through the KKT system; the answer is the one whose x satisfies every
/// inequality and whose multipliers are ≥ 0 (a strictly convex problem has exactly one).
fn oracle(problem: &Problem) -> Option<Vec<f64>> {
    let (n, p, m) = (problem.h.nrows(), problem.a.nrows(), problem.c.nrows());
    let mut best: Option<(f64, Vec<f64>)> = None;
    for mask in 0u32..(1 << m) {
        let set: Vec<usize> = (0..m).filter(|i| mask & (1 << i) != 0).collect();
        if set.len() + p > n {
            continue;
        }
        let k = n + p + set.len();
        let mut kkt = DMatrix::<f64>::zeros(k, k);
        let mut rhs = DVector::<f64>::zeros(k);
        for i in 0..n {
            for j in 0..n {
                kkt[(i, j)] = problem.h[(i, j)];
            }
            rhs[i] = -problem.g[i];
        }
        for (r, i) in (0..p).map(|i| (n + i, i)) {
            for j in 0..n {
                kkt[(r, j)] = problem.a[(i, j)];
                kkt[(j, r)] = problem.a[(i, j)];
            }
            rhs[r] = problem.b[i];
        }
        for (s, &i) in set.iter().enumerate() {
            let r = n + p + s;
            for j in 0..n {
                kkt[(r, j)] = problem.c[(i, j)];
                kkt[(j, r)] = problem.c[(i, j)];
            }
            rhs[r] = problem.d[i];
        }
        let Some(sol) = kkt.lu().solve(&rhs) else {
            continue;
        };
        let x: Vec<f64> = (0..n).map(|i| sol[i]).collect();
        let feasible = (0..m).all(|i| {
            let cx: f64 = (0..n).map(|j| problem.c[(i, j)] * x[j]).sum();
            cx <= problem.d[i] + 1e-9
        });
        let dual = (0..set.len()).all(|s| sol[n + p + s] >= -1e-9);
        if feasible && dual {
            let f = objective(problem, &x);
            if best.as_ref().is_none_or(|(bf, _)| f < *bf - 1e-12) {
                best = Some((f, x));
            }
        }
    }
    best.map(|(_, x)| x)
}

fn objective(problem: &Problem, x: &[f64]) -> f64 {
    let n = x.len();
    let mut f = 0.0;
    for i in 0..n {
        f += problem.g[i] * x[i];
        for j in 0..n {
            f += 0.5 * x[i] * problem.h[(i, j)] * x[j];
        }
    }
    f
}

/// Stationarity `Hx + g + Aᵀλ + Cᵀμ = 0`, primal feasibility, `μ ≥ 0` and complementary
/// slackness, each relative to the size of the numbers involved.
fn assert_kkt(problem: &Problem, solver: &DualActiveSet, tol: f64, what: &str) {
    let (n, p, m) = (problem.h.nrows(), problem.a.nrows(), problem.c.nrows());
    let x = solver.solution();
    let (lambda, mu) = (solver.eq_multipliers(), solver.ineq_multipliers());
    let scale = 1.0
        + x.iter()
            .chain(lambda)
            .chain(mu)
            .fold(0.0f64, |s, v| s.max(v.abs()))
        + problem.g.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..n {
        let mut r = problem.g[i];
        for j in 0..n {
            r += problem.h[(i, j)] * x[j];
        }
        for k in 0..p {
            r += problem.a[(k, i)] * lambda[k];
        }
        for k in 0..m {
            r += problem.c[(k, i)] * mu[k];
        }
        assert!(
            r.abs() <= tol * scale,
            "{what}: stationarity row {i} off by {r:e}"
        );
    }
    for k in 0..p {
        let ax: f64 = (0..n).map(|j| problem.a[(k, j)] * x[j]).sum();
        assert!(
            (ax - problem.b[k]).abs() <= tol * scale,
            "{what}: equality {k} off by {:e}",
            ax - problem.b[k]
        );
    }
    for k in 0..m {
        let slack = problem.d[k] - (0..n).map(|j| problem.c[(k, j)] * x[j]).sum::<f64>();
        assert!(
            slack >= -tol * scale,
            "{what}: inequality {k} violated by {:e}",
            -slack
        );
        assert!(mu[k] >= 0.0, "{what}: multiplier {k} = {:e} < 0", mu[k]);
        assert!(
            (mu[k] * slack).abs() <= tol * scale * scale,
            "{what}: complementarity {k}: μ {:e}, slack {slack:e}",
            mu[k]
        );
    }
    let active: Vec<usize> = solver.active_inequalities().collect();
    for k in 0..m {
        if mu[k] > 0.0 {
            assert!(active.contains(&k), "{what}: μ_{k} > 0 but inactive");
        }
    }
}

#[test]
fn small_random_problems_match_the_enumeration_of_active_sets() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut checked = 0;
    let mut with_active = 0;
    for case in 0..400 {
        let n = 1 + case % 5;
        let p = (case / 5) % n.min(3);
        let m = (case / 3) % 9;
        let problem = random_problem(&mut rng, n, p, m);
        let mut solver = DualActiveSet::new(n, p, m);
        let status = solver.solve(&problem.view());
        let expected = oracle(&problem).expect("feasible by construction");
        assert_eq!(
            status,
            QpStatus::Solved,
            "case {case} (n {n}, p {p}, m {m})"
        );
        let error = solver
            .solution()
            .iter()
            .zip(&expected)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        let size = expected.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        assert!(
            error <= 1e-9 * size,
            "case {case}: x off the oracle's by {error:e}"
        );
        assert!(
            (solver.objective() - objective(&problem, &expected)).abs()
                <= 1e-9 * (1.0 + objective(&problem, &expected).abs())
        );
        assert_kkt(&problem, &solver, 1e-10, &format!("case {case}"));
        checked += 1;
        with_active += usize::from(solver.active_inequalities().next().is_some());
    }
    assert_eq!(checked, 400);
    // the cases exercise the active set, not only the unconstrained minimum
    assert!(
        with_active > 150,
        "{with_active} cases with an active inequality"
    );
}

#[test]
fn larger_random_problems_meet_the_kkt_conditions_and_reuse_the_solver() {
    let mut rng = Rng(42);
    for (n, p, m) in [(7, 6, 28), (12, 3, 40), (30, 6, 60), (30, 0, 120)] {
        let mut solver = DualActiveSet::new(n, p, m);
        for round in 0..10 {
            let problem = random_problem(&mut rng, n, p, m);
            assert_eq!(
                solver.solve(&problem.view()),
                QpStatus::Solved,
                "n {n} m {m} round {round}"
            );
            assert_kkt(
                &problem,
                &solver,
                1e-9,
                &format!("n {n}, p {p}, m {m}, round {round}"),
            );
        }
    }
}

#[test]
fn repeated_and_dependent_inequalities_are_handled() {
    // minimise ½|x − (2, 2)|² with x₁ + x₂ ≤ 1 three times, 2x₁ + 2x₂ ≤ 2 and x₁ ≤ 5:
    // the optimum (0.5, 0.5) with the first copy (or any) active
    let h = Mat::<f64>::identity(2, 2);
    let g = vec![-2.0, -2.0];
    let c = Mat::from_fn(5, 2, |i, j| match i {
        0..=2 => 1.0,
        3 => 2.0,
        _ => [1.0, 0.0][j],
    });
    let problem = Problem {
        h,
        g,
        a: Mat::zeros(0, 2),
        b: vec![],
        c,
        d: vec![1.0, 1.0, 1.0, 2.0, 5.0],
    };
    let mut solver = DualActiveSet::new(2, 0, 5);
    assert_eq!(solver.solve(&problem.view()), QpStatus::Solved);
    let x = solver.solution();
    assert!(
        (x[0] - 0.5).abs() < 1e-12 && (x[1] - 0.5).abs() < 1e-12,
        "{x:?}"
    );
    assert_kkt(&problem, &solver, 1e-12, "repeated rows");
}

#[test]
fn an_empty_feasible_set_is_reported() {
    // x ≤ −1 and −x ≤ −1 (x ≥ 1)
    let problem = Problem {
        h: Mat::identity(1, 1),
        g: vec![0.0],
        a: Mat::zeros(0, 1),
        b: vec![],
        c: Mat::from_fn(2, 1, |i, _| if i == 0 { 1.0 } else { -1.0 }),
        d: vec![-1.0, -1.0],
    };
    let mut solver = DualActiveSet::new(1, 0, 2);
    assert_eq!(solver.solve(&problem.view()), QpStatus::Infeasible);
    // an inequality against an equality: x₁ = 2 and x₁ ≤ 1
    let problem = Problem {
        h: Mat::identity(2, 2),
        g: vec![0.0, 0.0],
        a: Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]),
        b: vec![2.0],
        c: Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]),
        d: vec![1.0],
    };
    let mut solver = DualActiveSet::new(2, 1, 1);
    assert_eq!(solver.solve(&problem.view()), QpStatus::Infeasible);
}

#[test]
fn dependent_equalities_and_an_indefinite_hessian_are_refused() {
    let problem = Problem {
        h: Mat::identity(2, 2),
        g: vec![0.0, 0.0],
        a: Mat::from_fn(2, 2, |i, j| [[1.0, 1.0], [2.0, 2.0]][i][j]),
        b: vec![1.0, 2.0],
        c: Mat::zeros(0, 2),
        d: vec![],
    };
    let mut solver = DualActiveSet::new(2, 2, 0);
    assert_eq!(solver.solve(&problem.view()), QpStatus::DependentEqualities);
    let mut h = Mat::<f64>::identity(2, 2);
    h[(1, 1)] = -1.0;
    let problem = Problem {
        h,
        g: vec![0.0, 0.0],
        a: Mat::zeros(0, 2),
        b: vec![],
        c: Mat::zeros(0, 2),
        d: vec![],
    };
    let mut solver = DualActiveSet::new(2, 0, 0);
    assert_eq!(solver.solve(&problem.view()), QpStatus::NotConvex);
}

#[test]
fn equalities_alone_give_the_kkt_solution() {
    let mut rng = Rng(7);
    for n in 2..8 {
        let p = n / 2;
        let problem = random_problem(&mut rng, n, p, 0);
        let mut solver = DualActiveSet::new(n, p, 0);
        assert_eq!(solver.solve(&problem.view()), QpStatus::Solved);
        let expected = oracle(&problem).unwrap();
        for (a, b) in solver.solution().iter().zip(&expected) {
            assert!((a - b).abs() < 1e-10, "n {n}: {a} vs {b}");
        }
        assert_kkt(&problem, &solver, 1e-10, "equalities");
    }
}

#[test]
fn the_iteration_limit_is_reported() {
    let mut rng = Rng(3);
    let problem = random_problem(&mut rng, 6, 0, 30);
    let mut solver = DualActiveSet::new(6, 0, 30);
    assert_eq!(solver.solve(&problem.view()), QpStatus::Solved);
    let needed = solver.iterations();
    assert!(needed >= 2, "{needed} iterations");
    let mut limited = DualActiveSet::new(6, 0, 30).with_max_iterations(needed - 1);
    assert_eq!(limited.solve(&problem.view()), QpStatus::IterationLimit);
}

#[test]
fn a_badly_scaled_hessian_keeps_its_directions() {
    // minimise ½x² + ½ 10⁸ s² with x − s = 10 and x ≤ 3: the task slack of a relaxed QP. The
    // Hessian's scale once made a genuine primal direction look like zero (QuadProg++'s
    // absolute test zᵀz > ε), and the problem was reported infeasible.
    for weight in [1.0, 1e4, 1e8, 1e12] {
        let mut h = Mat::<f64>::zeros(2, 2);
        h[(0, 0)] = 1.0;
        h[(1, 1)] = weight;
        let problem = Problem {
            h,
            g: vec![0.0, 0.0],
            a: Mat::from_fn(1, 2, |_, j| [1.0, -1.0][j]),
            b: vec![10.0],
            c: Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]),
            d: vec![3.0],
        };
        let mut solver = DualActiveSet::new(2, 1, 1);
        assert_eq!(
            solver.solve(&problem.view()),
            QpStatus::Solved,
            "weight {weight}"
        );
        let x = solver.solution();
        assert!(
            (x[0] - 3.0).abs() < 1e-9 && (x[1] + 7.0).abs() < 1e-9,
            "weight {weight}: {x:?}"
        );
        assert_kkt(&problem, &solver, 1e-9, &format!("weight {weight}"));
    }
    // random problems with the variables scaled over six orders of magnitude
    let mut rng = Rng(5);
    for round in 0..20 {
        let (n, p, m) = (8, 2, 24);
        let mut problem = random_problem(&mut rng, n, p, m);
        let scale: Vec<f64> = (0..n).map(|_| 10f64.powf(3.0 * rng.next())).collect();
        for i in 0..n {
            for j in 0..n {
                problem.h[(i, j)] *= scale[i] * scale[j];
            }
        }
        let mut solver = DualActiveSet::new(n, p, m);
        assert_eq!(
            solver.solve(&problem.view()),
            QpStatus::Solved,
            "round {round}"
        );
        assert_kkt(&problem, &solver, 1e-7, &format!("scaled round {round}"));
    }
}
