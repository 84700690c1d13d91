//! The dual active-set QP solver (`rbd_dense::qp`) against Clarabel, an interior-point conic
//! solver written independently of it, on random strictly convex problems of a control step's
//! sizes (7–30 variables, 14–60 inequalities, with and without equalities): well-posed ones,
//! active-heavy ones (the unconstrained minimum far outside the feasible set), degenerate ones
//! (repeated and weakly active rows) and infeasible ones.
//!
//! Clarabel stops at a duality gap and a feasibility residual of 1e-10 (set below), not at a
//! vertex of the active set, so its x is compared in two ways:
//!
//! - **raw**: strong convexity bounds the distance of any point to the optimum by its
//!   objective excess: with ℒ the Lagrangian at Clarabel's multipliers (λ, μ ≥ 0), its value
//!   `L = min_x ℒ` is a lower bound of the optimum f* (weak duality), ℒ is strongly convex in
//!   x with modulus `σ = λ_min(H)`, and at the optimum x* (feasible) `ℒ(x*) ≤ f*`; so
//!   `½ σ ‖x* − x̄‖² ≤ f* − L` with `x̄ = argmin ℒ`. Clarabel's gap tolerance makes `f* − L`
//!   about 1e-10 relative, which bounds the distance by `√(2 (f* − L)/σ)`: the test computes
//!   this bound from Clarabel's own multipliers and requires the active-set x within it
//!   (plus Clarabel's distance to x̄, which its dual residual bounds);
//! - **polished**: Clarabel's slacks and multipliers name the active inequalities (slack below
//!   multiplier); the equality-constrained KKT system with those rows gives the vertex
//!   Clarabel converges to, and the active-set solver must agree with it to 1e-9 — where that
//!   vertex is feasible with non-negative multipliers (it is the optimum then), which holds
//!   for 167 of the 216 problems (the others are degenerate vertices whose multipliers are not
//!   unique; the test requires at least half).
//!
//! Measured: the raw distance is at most 4e-6 relative (0.09 of its bound: Clarabel stops
//! early in x where rows are weakly active), the polished one at most 2e-11.

// the checks index matrices and vectors together, as the formulas they test are written
#![allow(clippy::needless_range_loop)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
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

/// The kinds of random problem.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Margins in [0, 1) at a feasible point, a moderate gradient.
    Plain,
    /// A gradient 30× larger: the unconstrained minimum far outside, many rows active.
    ActiveHeavy,
    /// Every third row repeated, scaled, and tight at the feasible point (margin zero).
    Degenerate,
}

/// H = BᵀB + 0.1 I (so λ_min(H) ≥ 0.1), feasible by construction: a point x₀ meets the
/// equalities and every inequality with a margin.
fn random_problem(rng: &mut Rng, n: usize, p: usize, m: usize, kind: Kind) -> Problem {
    let b_mat = Mat::from_fn(n, n, |_, _| rng.next());
    let mut h = b_mat.transpose() * &b_mat;
    for i in 0..n {
        h[(i, i)] += 0.1;
    }
    let x0: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    let gain = match kind {
        Kind::ActiveHeavy => 90.0,
        _ => 3.0,
    };
    let g = (0..n).map(|_| gain * rng.next()).collect();
    let a = Mat::from_fn(p, n, |_, _| rng.next());
    let b = (0..p)
        .map(|i| (0..n).map(|k| a[(i, k)] * x0[k]).sum())
        .collect();
    let mut c = Mat::from_fn(m, n, |_, _| rng.next());
    if let Kind::Degenerate = kind {
        for i in (1..m).step_by(3) {
            let scale = 0.5 + rng.next().abs();
            for k in 0..n {
                c[(i, k)] = scale * c[(i - 1, k)];
            }
        }
    }
    let d = (0..m)
        .map(|i| {
            let cx: f64 = (0..n).map(|k| c[(i, k)] * x0[k]).sum();
            let margin = match kind {
                Kind::Degenerate if i % 3 != 2 => 0.0,
                _ => 0.5 * (rng.next() + 1.0) * (i % 3) as f64 / 2.0,
            };
            cx + margin
        })
        .collect();
    Problem { h, g, a, b, c, d }
}

/// Clarabel's answer: status, x, the equality multipliers λ and the inequality multipliers μ
/// and slacks (`d − Cx`).
struct Reference {
    status: SolverStatus,
    x: Vec<f64>,
    lambda: Vec<f64>,
    mu: Vec<f64>,
    slack: Vec<f64>,
}

/// Solves `problem` with Clarabel: `A x + s = b` with s in the zero cone (p rows) then the
/// non-negative cone (m rows), P the upper triangle of H. Tolerances 1e-10 on the gap (absolute
/// and relative) and on feasibility; the reduced-accuracy statuses are not accepted as solved.
fn clarabel(problem: &Problem) -> Reference {
    let (n, p, m) = (problem.h.nrows(), problem.a.nrows(), problem.c.nrows());
    let upper: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if j >= i { problem.h[(i, j)] } else { 0.0 })
                .collect()
        })
        .collect();
    let rows: Vec<Vec<f64>> = (0..p)
        .map(|i| (0..n).map(|j| problem.a[(i, j)]).collect())
        .chain((0..m).map(|i| (0..n).map(|j| problem.c[(i, j)]).collect()))
        .collect();
    let hessian = CscMatrix::from(upper.iter().map(|r| r.iter()));
    let constraints = CscMatrix::from(rows.iter().map(|r| r.iter()));
    let rhs: Vec<f64> = problem.b.iter().chain(&problem.d).copied().collect();
    let cones = [ZeroConeT(p), NonnegativeConeT(m)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .tol_ktratio(1e-8)
        .max_iter(400)
        .build()
        .expect("valid settings");
    let mut solver = DefaultSolver::new(&hessian, &problem.g, &constraints, &rhs, &cones, settings)
        .expect("consistent dimensions");
    solver.solve();
    let solution = &solver.solution;
    Reference {
        status: solution.status,
        x: solution.x.clone(),
        lambda: solution.z[..p].to_vec(),
        mu: solution.z[p..].to_vec(),
        slack: solution.s[p..].to_vec(),
    }
}

/// `min_x ℒ(x, λ, μ)` and its minimiser `x̄ = −H⁻¹(g + Aᵀλ + Cᵀμ)`: a lower bound of the
/// optimum for any λ and μ ≥ 0 (weak duality).
fn dual_bound(problem: &Problem, lambda: &[f64], mu: &[f64]) -> (f64, Vec<f64>) {
    let (n, p, m) = (problem.h.nrows(), problem.a.nrows(), problem.c.nrows());
    let h = DMatrix::from_fn(n, n, |i, j| problem.h[(i, j)]);
    let w = DVector::from_fn(n, |i, _| {
        problem.g[i]
            + (0..p).map(|k| problem.a[(k, i)] * lambda[k]).sum::<f64>()
            + (0..m).map(|k| problem.c[(k, i)] * mu[k]).sum::<f64>()
    });
    let xbar = -h
        .clone()
        .cholesky()
        .expect("H is positive definite")
        .solve(&w);
    let value = 0.5 * xbar.dot(&(&h * &xbar))
        + w.dot(&xbar)
        + (0..p).map(|k| -lambda[k] * problem.b[k]).sum::<f64>()
        + (0..m).map(|k| -mu[k] * problem.d[k]).sum::<f64>();
    (value, xbar.iter().copied().collect())
}

/// The smallest eigenvalue of H.
fn smallest_eigenvalue(problem: &Problem) -> f64 {
    let n = problem.h.nrows();
    let h = DMatrix::from_fn(n, n, |i, j| problem.h[(i, j)]);
    h.symmetric_eigenvalues().min()
}

/// The vertex of Clarabel's active set (slack below multiplier): the KKT system with those
/// rows as equalities, solved by SVD; `None` unless its x is feasible and its multipliers are
/// ≥ 0 (to 1e-9), that is unless it is certified the optimum.
fn polished(problem: &Problem, reference: &Reference) -> Option<Vec<f64>> {
    let (n, p, m) = (problem.h.nrows(), problem.a.nrows(), problem.c.nrows());
    let set: Vec<usize> = (0..m)
        .filter(|&i| reference.slack[i] < reference.mu[i])
        .collect();
    let k = n + p + set.len();
    let mut kkt = DMatrix::<f64>::zeros(k, k);
    let mut rhs = DVector::<f64>::zeros(k);
    for i in 0..n {
        for j in 0..n {
            kkt[(i, j)] = problem.h[(i, j)];
        }
        rhs[i] = -problem.g[i];
    }
    let rows = (0..p)
        .map(|i| (problem.a.row(i), problem.b[i]))
        .chain(set.iter().map(|&i| (problem.c.row(i), problem.d[i])));
    for (r, (row, bound)) in rows.enumerate() {
        for j in 0..n {
            kkt[(n + r, j)] = row[j];
            kkt[(j, n + r)] = row[j];
        }
        rhs[n + r] = bound;
    }
    // repeated rows make the system singular (x is still unique, H being positive definite):
    // the least-squares solution by SVD, with the multipliers of minimum norm
    let sol = kkt.svd(true, true).solve(&rhs, 1e-12).ok()?;
    let x: Vec<f64> = (0..n).map(|i| sol[i]).collect();
    let scale = 1.0 + sol.amax();
    let feasible = (0..m).all(|i| {
        let cx: f64 = (0..n).map(|j| problem.c[(i, j)] * x[j]).sum();
        cx <= problem.d[i] + 1e-9 * scale
    });
    let dual = (0..set.len()).all(|s| sol[n + p + s] >= -1e-9 * scale);
    (feasible && dual).then_some(x)
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |e, (x, y)| e.max((x - y).abs()))
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[test]
fn feasible_random_problems_agree_with_clarabel() {
    let mut rng = Rng(0xC1A5_AB1E);
    let sizes = [
        (7, 6, 14),
        (7, 0, 29),
        (12, 3, 40),
        (20, 6, 60),
        (30, 6, 60),
        (30, 0, 60),
    ];
    let kinds = [Kind::Plain, Kind::ActiveHeavy, Kind::Degenerate];
    let (mut cases, mut polished_cases, mut active_total) = (0, 0, 0);
    let (mut worst_raw, mut worst_bound_use, mut worst_polished) = (0.0f64, 0.0f64, 0.0f64);
    for &(n, p, m) in &sizes {
        let mut solver = DualActiveSet::new(n, p, m);
        for &kind in &kinds {
            for round in 0..12 {
                let what = format!("n {n}, p {p}, m {m}, {kind:?}, round {round}");
                let problem = random_problem(&mut rng, n, p, m, kind);
                assert_eq!(solver.solve(&problem.view()), QpStatus::Solved, "{what}");
                let reference = clarabel(&problem);
                assert_eq!(reference.status, SolverStatus::Solved, "{what}: Clarabel");
                let x = solver.solution();
                let size = 1.0 + x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
                active_total += solver.active_inequalities().count();

                // raw: the distance bound from Clarabel's multipliers (see the file's doc)
                let (lower, xbar) = dual_bound(&problem, &reference.lambda, &reference.mu);
                let excess = (solver.objective() - lower).max(0.0);
                let sigma = smallest_eigenvalue(&problem);
                let bound = (2.0 * excess / sigma).sqrt()
                    + norm(
                        &reference
                            .x
                            .iter()
                            .zip(&xbar)
                            .map(|(a, b)| a - b)
                            .collect::<Vec<_>>(),
                    )
                    + 1e-12 * size;
                let raw = norm(
                    &x.iter()
                        .zip(&reference.x)
                        .map(|(a, b)| a - b)
                        .collect::<Vec<_>>(),
                );
                assert!(
                    raw <= bound,
                    "{what}: |x − x_clarabel| = {raw:e} beyond the bound {bound:e}"
                );
                // the bound itself is as tight as Clarabel's tolerances make it
                assert!(
                    excess <= 1e-8 * (1.0 + solver.objective().abs()),
                    "{what}: objective {} above Clarabel's dual bound {lower} by {excess:e}",
                    solver.objective()
                );
                assert!(
                    lower <= solver.objective() + 1e-9 * (1.0 + lower.abs()),
                    "{what}: the active-set objective {} below a lower bound {lower}",
                    solver.objective()
                );
                worst_raw = worst_raw.max(raw / size);
                worst_bound_use = worst_bound_use.max(raw / bound);

                // polished: Clarabel's active set solved exactly
                if let Some(vertex) = polished(&problem, &reference) {
                    let error = max_difference(x, &vertex);
                    assert!(
                        error <= 1e-9 * size,
                        "{what}: x off Clarabel's polished vertex by {error:e}"
                    );
                    worst_polished = worst_polished.max(error / size);
                    polished_cases += 1;
                }
                cases += 1;
            }
        }
    }
    eprintln!(
        "{cases} problems, {polished_cases} polished, {active_total} active rows; worst \
         |x − x_clarabel| {worst_raw:.1e} (relative), {worst_bound_use:.2} of its bound; \
         worst against the polished vertex {worst_polished:.1e}"
    );
    // the vertex is certified from Clarabel's answer for most problems; the others are
    // degenerate vertices (every third row of every kind passes through x₀, so more rows than
    // free directions meet at some optima) where the multipliers are not unique and the
    // minimum-norm ones can be negative: the raw bound checks those. And the problems exercise
    // the active set.
    assert!(
        polished_cases * 2 >= cases,
        "{polished_cases} of {cases} polished"
    );
    assert!(
        active_total >= 4 * cases,
        "{active_total} active rows in {cases} problems"
    );
}

#[test]
fn infeasible_random_problems_are_infeasible_for_both() {
    let mut rng = Rng(0xBAD_5EED);
    for &(n, p, m) in &[(7, 6, 14), (12, 3, 40), (30, 6, 60), (30, 0, 60)] {
        let mut solver = DualActiveSet::new(n, p, m);
        for round in 0..10 {
            let what = format!("n {n}, p {p}, m {m}, round {round}");
            let mut problem = random_problem(&mut rng, n, p, m, Kind::Plain);
            // two rows that cannot hold together: cᵀx ≤ d and −cᵀx ≤ −d − gap
            let (i, j) = (round % m, (round + 1 + round % 5) % m);
            let gap = 0.01 + rng.next().abs();
            for k in 0..n {
                problem.c[(j, k)] = -problem.c[(i, k)];
            }
            problem.d[j] = -problem.d[i] - gap;
            if round % 2 == 1 && p > 0 {
                // or an inequality against the equalities: cᵀx ≤ aᵀx₀ − gap with c = a
                for k in 0..n {
                    problem.c[(i, k)] = problem.a[(0, k)];
                }
                problem.d[i] = problem.b[0] - gap;
                problem.d[j] = -problem.d[i] - gap;
            }
            assert_eq!(
                solver.solve(&problem.view()),
                QpStatus::Infeasible,
                "{what}"
            );
            let reference = clarabel(&problem);
            assert_eq!(
                reference.status,
                SolverStatus::PrimalInfeasible,
                "{what}: Clarabel"
            );
        }
    }
}
