//! Criterion bench of the torque QP's solver against Clarabel on the QPs of `rbd-sim bench`'s
//! `qp_step` (the iiwa, full-pose task of its last link, `stability-qp` with the URDF's limits
//! at a 2 ms control period, on the bench's random states): per QP, `DualActiveSet::solve` as
//! the controller calls it, beside Clarabel's set-up and solve of the same problem (it has no
//! warm start: every control step is a new problem). Before timing, both solve every problem
//! and the largest difference of their solutions is printed. The bench's states are random
//! (q̇ too): on most of them the task and the limits cannot all hold, the QP is infeasible
//! (both solvers must say so) and the controller goes on to its relaxed QP; those verdicts
//! are timed as a second group.
//!
//! With the `osqp` feature of `rbd-cli`, OSQP (ADMM, the C library) is measured on the same
//! problems too (`osqp_solver.rs`): it is an optional dependency rather than a
//! dev-dependency because its build needs CMake, which a plain build must not.
//!
//! `cargo bench --workspace --bench qp_solvers [--features rbd-cli/osqp]` (options after
//! `--`). Each result is the time of the whole set of problems; criterion's throughput line
//! gives it per QP.

use std::hint::black_box;
use std::path::Path;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus, ZeroConeT,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use faer::Mat;
use rbd_control::{QuinticLine, ResolvedAcceleration};
use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_dense::qp::{DualActiveSet, QpProblem, QpStatus};
use rbd_jacobian::Task;
use rbd_resolve::Strategy;
use rbd_sim::qp_limits::torque_qp_limits;
use rbd_sim::workload::random_states;

#[cfg(feature = "osqp")]
#[path = "qp_solvers/osqp_solver.rs"]
mod osqp_solver;

/// QPs timed (the bench's first states).
const PROBLEMS: usize = 200;

/// One control step's QP, owned.
pub(crate) struct Problem {
    pub(crate) h: Mat<f64>,
    pub(crate) g: Vec<f64>,
    pub(crate) a: Mat<f64>,
    pub(crate) b: Vec<f64>,
    pub(crate) c: Mat<f64>,
    pub(crate) d: Vec<f64>,
}

impl Problem {
    fn of(p: &QpProblem<'_>) -> Self {
        Self {
            h: p.hessian.to_owned(),
            g: p.gradient.to_vec(),
            a: p.eq_matrix.to_owned(),
            b: p.eq_rhs.to_vec(),
            c: p.ineq_matrix.to_owned(),
            d: p.ineq_rhs.to_vec(),
        }
    }

    pub(crate) fn view(&self) -> QpProblem<'_> {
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

/// The QPs of `qp_step`: the bench's controller run on its states, the problem copied after
/// each step.
fn problems() -> Vec<Problem> {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/iiwa.urdf");
    let model = Model::from_urdf_file(urdf).expect("the iiwa URDF");
    let frame = model.frames().len() - 1;
    let name = model.frames()[frame].name.clone();
    let states = random_states(&model, PROBLEMS, 0x5EED);
    let mut data = Data::new(&model);
    let [q, _, _] = &states[0];
    forward_kinematics(&model, &mut data, q);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    let zeros = vec![0.0; model.nv()];
    let limits =
        torque_qp_limits(&model, q, &zeros, None, Strategy::StabilityQp).expect("viable start");
    let task = Task::full_pose(&model, &name).expect("the last frame");
    let mut controller = ResolvedAcceleration::new(
        &model,
        task,
        Strategy::StabilityQp,
        vec![256.0; 6],
        vec![32.0; 6],
        start,
    )
    .with_torque_qp(limits, 0.002, q);
    states
        .iter()
        .enumerate()
        .map(|(k, [q, v, _])| {
            let t = 0.5 * k as f64 / PROBLEMS as f64;
            controller
                .torque(&model, &mut data, &trajectory, t, q, v)
                .expect("a control step");
            Problem::of(&controller.torque_qp().expect("a QP controller").problem())
        })
        .collect()
}

/// Clarabel's form of `problem`: P the upper triangle of H, the equalities in the zero cone,
/// the finite inequalities in the non-negative cone (a row without a limit dropped).
struct Conic {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    eq: usize,
    ineq: usize,
}

fn conic(problem: &Problem) -> Conic {
    let n = problem.h.nrows();
    let upper: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if j >= i { problem.h[(i, j)] } else { 0.0 })
                .collect()
        })
        .collect();
    let finite: Vec<usize> = (0..problem.d.len())
        .filter(|&i| problem.d[i].is_finite())
        .collect();
    let rows: Vec<Vec<f64>> = (0..problem.a.nrows())
        .map(|i| (0..n).map(|j| problem.a[(i, j)]).collect())
        .chain(
            finite
                .iter()
                .map(|&i| (0..n).map(|j| problem.c[(i, j)]).collect()),
        )
        .collect();
    Conic {
        p: CscMatrix::from(upper.iter().map(|r| r.iter())),
        q: problem.g.clone(),
        a: CscMatrix::from(rows.iter().map(|r| r.iter())),
        b: problem
            .b
            .iter()
            .copied()
            .chain(finite.iter().map(|&i| problem.d[i]))
            .collect(),
        eq: problem.a.nrows(),
        ineq: finite.len(),
    }
}

/// Tolerances 1e-10 (gap, feasibility): as tight as the comparison tests
/// (`crates/dense/tests/qp_clarabel.rs`); Clarabel's defaults are 1e-8.
fn settings(tight: bool) -> DefaultSettings<f64> {
    let mut s = DefaultSettingsBuilder::default();
    s.verbose(false);
    if tight {
        s.tol_gap_abs(1e-10).tol_gap_rel(1e-10).tol_feas(1e-10);
    }
    s.build().expect("valid settings")
}

fn clarabel_solve(problem: &Conic, tight: bool) -> (SolverStatus, Vec<f64>) {
    let cones = [ZeroConeT(problem.eq), NonnegativeConeT(problem.ineq)];
    let mut solver = DefaultSolver::new(
        &problem.p,
        &problem.q,
        &problem.a,
        &problem.b,
        &cones,
        settings(tight),
    )
    .expect("consistent dimensions");
    solver.solve();
    (solver.solution.status, solver.solution.x.clone())
}

fn qp_solvers(c: &mut Criterion) {
    let all = problems();
    let (n, p, m) = (all[0].h.nrows(), all[0].a.nrows(), all[0].c.nrows());
    let mut solver = DualActiveSet::new(n, p, m);
    // the steps whose task the limits do not allow (the controller then relaxes it): both
    // solvers must call them infeasible; timed apart (the controller pays for the verdict)
    let (mut problems, mut infeasible) = (Vec::new(), Vec::new());
    for problem in all {
        let status = solver.solve(&problem.view());
        if status == QpStatus::Infeasible {
            let (reference, _) = clarabel_solve(&conic(&problem), true);
            assert_eq!(reference, SolverStatus::PrimalInfeasible);
            infeasible.push(problem);
        } else {
            assert_eq!(status, QpStatus::Solved);
            problems.push(problem);
        }
    }
    let conics: Vec<Conic> = problems.iter().map(conic).collect();
    let (mut worst, mut active) = (0.0f64, 0);
    for (problem, conic) in problems.iter().zip(&conics) {
        assert_eq!(solver.solve(&problem.view()), QpStatus::Solved);
        active += solver.active_inequalities().count();
        let (status, x) = clarabel_solve(conic, true);
        assert_eq!(status, SolverStatus::Solved);
        let size = 1.0 + x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let diff = solver
            .solution()
            .iter()
            .zip(&x)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        worst = worst.max(diff / size);
    }
    eprintln!(
        "{} QPs solved, {} infeasible for both: n = {n}, {p} equalities, \
         {} finite inequalities of {m}; {:.1} active rows per QP; largest |x_GI − x_Clarabel| \
         {worst:.1e} (relative)",
        problems.len(),
        infeasible.len(),
        conics[0].ineq,
        active as f64 / problems.len() as f64
    );

    let mut group = c.benchmark_group("stability_qp_iiwa");
    group.throughput(Throughput::Elements(problems.len() as u64));
    group.bench_function("dual_active_set", |b| {
        b.iter(|| {
            for problem in &problems {
                black_box(solver.solve(black_box(&problem.view())));
            }
        })
    });
    for (name, tight) in [("clarabel_1e-10", true), ("clarabel_defaults", false)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for conic in &conics {
                    black_box(clarabel_solve(black_box(conic), tight));
                }
            })
        });
    }
    group.finish();

    let infeasible_conics: Vec<Conic> = infeasible.iter().map(conic).collect();
    let mut group = c.benchmark_group("stability_qp_iiwa_infeasible");
    group.throughput(Throughput::Elements(infeasible.len() as u64));
    group.bench_function("dual_active_set", |b| {
        b.iter(|| {
            for problem in &infeasible {
                black_box(solver.solve(black_box(&problem.view())));
            }
        })
    });
    group.bench_function("clarabel_1e-10", |b| {
        b.iter(|| {
            for conic in &infeasible_conics {
                black_box(clarabel_solve(black_box(conic), true));
            }
        })
    });
    group.finish();

    #[cfg(feature = "osqp")]
    osqp_solver::bench(c, &mut solver, &problems, &infeasible);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = qp_solvers
}
criterion_main!(benches);
