//! OSQP (0.6, ADMM with a sparse LDLᵀ of its KKT matrix) on the bench's QPs: its verdicts,
//! iterations and distance to the dual active set's vertex, printed, and then timed beside
//! the others: set up from scratch per QP (one control step is one new problem) at tight
//! tolerances with polishing and at its defaults, and one workspace kept across the problems
//! as a controller would keep it (new H, A and bounds written into it, its symbolic
//! factorisation reused, the previous problem's solution its warm start).

use std::hint::black_box;

use criterion::{Criterion, Throughput};
use osqp::{CscMatrix, PolishStatus, Settings, Status};
use rbd_dense::qp::{DualActiveSet, QpStatus};

use super::Problem;

/// OSQP's stand-in for an infinite bound (`OSQP_INFTY`): a row without a limit.
const OSQP_INFTY: f64 = 1e30;

/// OSQP's form of a problem: `l ≤ A x ≤ u` with A = [A_eq; C], l = [b; −∞], u = [b; d]
/// (every row kept, a missing limit as OSQP's infinity, so that every problem has the same
/// sparsity and one workspace can take them all).
struct Admm {
    p: CscMatrix<'static>,
    q: Vec<f64>,
    a: CscMatrix<'static>,
    l: Vec<f64>,
    u: Vec<f64>,
}

fn admm(problem: &Problem) -> Admm {
    let n = problem.h.nrows();
    let (p, m) = (problem.a.nrows(), problem.c.nrows());
    let row = |i: usize, j: usize| {
        if i < p {
            problem.a[(i, j)]
        } else {
            problem.c[(i - p, j)]
        }
    };
    Admm {
        p: CscMatrix::from_column_iter_dense(
            n,
            n,
            (0..n).flat_map(|j| (0..n).map(move |i| problem.h[(i, j)])),
        )
        .into_upper_tri(),
        q: problem.g.clone(),
        a: CscMatrix::from_column_iter_dense(
            p + m,
            n,
            (0..n).flat_map(|j| (0..p + m).map(move |i| row(i, j))),
        ),
        l: problem
            .b
            .iter()
            .copied()
            .chain(std::iter::repeat_n(-OSQP_INFTY, m))
            .collect(),
        u: problem
            .b
            .iter()
            .copied()
            .chain(problem.d.iter().map(|d| d.min(OSQP_INFTY)))
            .collect(),
    }
}

/// `tight`: eps_abs = eps_rel = 1e-9 with polishing (the ADMM iterate replaced by the
/// solution of its active set's KKT system) and room for the iterations; otherwise OSQP's
/// defaults (eps 1e-3, no polishing, at most 4000 iterations).
fn settings(tight: bool) -> Settings {
    let s = Settings::default().verbose(false);
    if tight {
        s.eps_abs(1e-9).eps_rel(1e-9).polish(true).max_iter(100_000)
    } else {
        s
    }
}

/// What OSQP said, coarsely.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Solved,
    Inaccurate,
    MaxIterations,
    Infeasible,
    Other,
}

/// One solve's report: the outcome, the iterations, x (empty without one) and whether
/// polishing succeeded.
struct Report {
    outcome: Outcome,
    iterations: u32,
    x: Vec<f64>,
    polished: bool,
}

fn report(status: &Status<'_>) -> Report {
    let outcome = match status {
        Status::Solved(_) => Outcome::Solved,
        Status::SolvedInaccurate(_) => Outcome::Inaccurate,
        Status::MaxIterationsReached(_) => Outcome::MaxIterations,
        Status::PrimalInfeasible(_) | Status::PrimalInfeasibleInaccurate(_) => Outcome::Infeasible,
        _ => Outcome::Other,
    };
    Report {
        outcome,
        iterations: status.iter(),
        x: status.x().map(<[f64]>::to_vec).unwrap_or_default(),
        polished: status
            .solution()
            .is_some_and(|s| s.polish_status() == PolishStatus::Successful),
    }
}

/// OSQP's set-up (its factorisation) and solve of `problem`, from scratch.
fn solve(problem: &Admm, settings: &Settings) -> Report {
    let mut solver = osqp::Problem::new(
        &problem.p, &problem.q, &problem.a, &problem.l, &problem.u, settings,
    )
    .expect("a convex problem");
    report(&solver.solve())
}

/// `problem` written into a kept workspace (same sparsity), solved from its last iterate.
fn solve_in(workspace: &mut osqp::Problem, problem: &Admm) -> Report {
    workspace.update_P_A(&problem.p, &problem.a);
    workspace.update_lin_cost(&problem.q);
    workspace.update_bounds(&problem.l, &problem.u);
    report(&workspace.solve())
}

/// Largest |x − x_ref| relative to 1 + max |x_ref|.
fn relative_gap(x: &[f64], reference: &[f64]) -> f64 {
    let size = 1.0 + reference.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    x.iter()
        .zip(reference)
        .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
        / size
}

/// Prints OSQP's accuracy and verdicts on `problems` (solved by the dual active set) and
/// `infeasible` (infeasible for it), then times it in the groups `stability_qp_iiwa_osqp`
/// and `stability_qp_iiwa_infeasible_osqp`.
pub(crate) fn bench(
    c: &mut Criterion,
    solver: &mut DualActiveSet,
    problems: &[Problem],
    infeasible: &[Problem],
) {
    let admms: Vec<Admm> = problems.iter().map(admm).collect();
    let infeasible_admms: Vec<Admm> = infeasible.iter().map(admm).collect();
    let references: Vec<Vec<f64>> = problems
        .iter()
        .map(|problem| {
            assert_eq!(solver.solve(&problem.view()), QpStatus::Solved);
            solver.solution().to_vec()
        })
        .collect();

    for (name, tight) in [("1e-9, polished", true), ("defaults", false)] {
        let settings = settings(tight);
        let (mut worst, mut iterations, mut polished, mut outcomes) = (0.0f64, 0u64, 0, vec![]);
        for (admm, reference) in admms.iter().zip(&references) {
            let r = solve(admm, &settings);
            outcomes.push(r.outcome);
            iterations += u64::from(r.iterations);
            polished += usize::from(r.polished);
            if !r.x.is_empty() {
                worst = worst.max(relative_gap(&r.x, reference));
            }
        }
        let (mut found, mut iterations_infeasible, mut others) = (0, 0u64, vec![]);
        for admm in &infeasible_admms {
            let r = solve(admm, &settings);
            iterations_infeasible += u64::from(r.iterations);
            if r.outcome == Outcome::Infeasible {
                found += 1;
            } else {
                others.push(r.outcome);
            }
        }
        let solved = outcomes.iter().filter(|&&k| k == Outcome::Solved).count();
        eprintln!(
            "OSQP {name}: {solved} of {} solved {outcomes:?}, {polished} polished, {:.0} \
             iterations per QP, largest |x_OSQP − x_GI| {worst:.1e} (relative); infeasible: \
             {found} of {} found ({:.0} iterations each), the others {others:?}",
            admms.len(),
            iterations as f64 / admms.len() as f64,
            infeasible_admms.len(),
            iterations_infeasible as f64 / infeasible_admms.len().max(1) as f64,
        );
    }

    // one workspace across the problems: the bench's states are random, not consecutive, so
    // the previous problem's solution is an arbitrary start; a start from each problem's own
    // solution (an oracle) bounds what a warm start could give
    let tight = settings(true);
    let first = &admms[0];
    let mut workspace =
        osqp::Problem::new(&first.p, &first.q, &first.a, &first.l, &first.u, &tight)
            .expect("a convex problem");
    let (mut worst, mut iterations) = (0.0f64, 0u64);
    for (admm, reference) in admms.iter().zip(&references) {
        let r = solve_in(&mut workspace, admm);
        iterations += u64::from(r.iterations);
        worst = worst.max(relative_gap(&r.x, reference));
    }
    let (mut worst_oracle, mut iterations_oracle) = (0.0f64, 0u64);
    for (admm, reference) in admms.iter().zip(&references) {
        let mut fresh = osqp::Problem::new(&admm.p, &admm.q, &admm.a, &admm.l, &admm.u, &tight)
            .expect("a convex problem");
        let status = fresh.solve();
        let own = status.solution().expect("solved at 1e-9");
        let (x, y) = (own.x().to_vec(), own.y().to_vec());
        workspace.update_P_A(&admm.p, &admm.a);
        workspace.update_lin_cost(&admm.q);
        workspace.update_bounds(&admm.l, &admm.u);
        workspace.warm_start(&x, &y);
        let r = report(&workspace.solve());
        iterations_oracle += u64::from(r.iterations);
        worst_oracle = worst_oracle.max(relative_gap(&r.x, reference));
    }
    eprintln!(
        "OSQP 1e-9, polished, one workspace: {:.0} iterations per QP warm-started from the \
         previous problem (largest gap {worst:.1e}), {:.0} from the problem's own solution \
         (largest gap {worst_oracle:.1e})",
        iterations as f64 / admms.len() as f64,
        iterations_oracle as f64 / admms.len() as f64,
    );

    let mut group = c.benchmark_group("stability_qp_iiwa_osqp");
    group.throughput(Throughput::Elements(admms.len() as u64));
    for (name, tight) in [("osqp_1e-9_polished", true), ("osqp_defaults", false)] {
        let settings = settings(tight);
        group.bench_function(name, |b| {
            b.iter(|| {
                for admm in &admms {
                    black_box(solve(black_box(admm), &settings));
                }
            })
        });
    }
    group.bench_function("osqp_1e-9_polished_one_workspace", |b| {
        b.iter(|| {
            for admm in &admms {
                black_box(solve_in(&mut workspace, black_box(admm)));
            }
        })
    });
    group.finish();

    let mut group = c.benchmark_group("stability_qp_iiwa_infeasible_osqp");
    group.throughput(Throughput::Elements(infeasible_admms.len() as u64));
    for (name, tight) in [("osqp_1e-9_polished", true), ("osqp_defaults", false)] {
        let settings = settings(tight);
        group.bench_function(name, |b| {
            b.iter(|| {
                for admm in &infeasible_admms {
                    black_box(solve(black_box(admm), &settings));
                }
            })
        });
    }
    group.finish();
}
