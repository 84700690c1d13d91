//! A dense convex quadratic program solved by the dual active-set method of Goldfarb and
//! Idnani (1983; the algorithm of quadprog, QuadProg++ and eiquadprog, which TSID and PlaCo use):
//!
//! ```text
//!     minimise   ½ xᵀ H x + gᵀ x
//!     subject to A x = b          (equalities, rows of A)
//!                C x ≤ d          (inequalities, rows of C)
//! ```
//!
//! with H symmetric positive definite. The method starts at the unconstrained minimum
//! `x = −H⁻¹ g` and adds the most violated constraint one at a time, keeping the solution
//! optimal for the constraints taken so far (dual feasible) and dropping a constraint whose
//! multiplier would turn negative; it ends when no constraint is violated (the optimum) or when
//! a violated constraint cannot be satisfied (the problem is infeasible). The active set is
//! kept as `J = L⁻ᵀ Q` and the upper triangular `R` of the QR factorisation of `Jᵀ N` (N the
//! active constraints' normals), updated by Givens rotations.
//!
//! Sizes of a control step: n ≤ 60 variables, a handful of equalities and up to a few hundred
//! inequalities. A [`DualActiveSet`] owns every buffer for its sizes and allocates nothing
//! per solve. The multipliers follow the Lagrangian `½ xᵀHx + gᵀx + λᵀ(Ax − b) + μᵀ(Cx − d)`:
//! at the solution `Hx + g + Aᵀλ + Cᵀμ = 0` with `μ ≥ 0` and `μᵢ (Cx − d)ᵢ = 0`.

use faer::{Mat, MatRef};

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpStatus {
    /// The optimum was found: every constraint holds to the tolerance.
    Solved,
    /// A violated inequality cannot be satisfied together with the active constraints (and
    /// the equalities): the feasible set is empty.
    Infeasible,
    /// The equality rows are linearly dependent (or one is zero): the problem is ill-posed as
    /// given, even if it were consistent.
    DependentEqualities,
    /// H is not symmetric positive definite (its Cholesky factorisation failed).
    NotConvex,
    /// The iteration limit was reached before the optimum.
    IterationLimit,
}

/// The problem's data, borrowed: H (n × n, lower triangle read), g (n), A (p × n), b (p),
/// C (m × n), d (m). `p` or `m` may be zero.
#[derive(Clone, Copy, Debug)]
pub struct QpProblem<'a> {
    /// The Hessian H, symmetric positive definite (only its lower triangle is read).
    pub hessian: MatRef<'a, f64>,
    /// The linear term g.
    pub gradient: &'a [f64],
    /// Equality rows A (p × n).
    pub eq_matrix: MatRef<'a, f64>,
    /// Equality right-hand side b (p).
    pub eq_rhs: &'a [f64],
    /// Inequality rows C (m × n).
    pub ineq_matrix: MatRef<'a, f64>,
    /// Inequality bounds d (m): `C x ≤ d`.
    pub ineq_rhs: &'a [f64],
}

/// The solver and its buffers, for at most `n` variables, `p` equalities and `m` inequalities.
#[derive(Clone, Debug)]
pub struct DualActiveSet {
    n: usize,
    p: usize,
    m: usize,
    max_iterations: usize,
    /// Cholesky factor of H (lower), then scratch.
    chol: Mat<f64>,
    /// `J = L⁻ᵀ Q`: columns 0..active span the active normals' range, the rest its complement.
    j: Mat<f64>,
    /// Upper triangular R of the active normals (columns 0..active).
    r: Mat<f64>,
    x: Vec<f64>,
    x_saved: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    r_step: Vec<f64>,
    normal: Vec<f64>,
    /// Multipliers of the active constraints, in active order (length n + 1: the candidate's).
    u: Vec<f64>,
    u_saved: Vec<f64>,
    /// The active constraints' identifiers ([`ConstraintId`]), in the order added (length
    /// n + 1: the candidate's slot).
    active: Vec<usize>,
    active_saved: Vec<usize>,
    /// Slack `d − C x` of every inequality (≥ 0 when it holds).
    slack: Vec<f64>,
    /// Per inequality: whether it is in the active set.
    is_active: Vec<bool>,
    /// Per inequality: still a candidate in this round (false after a degenerate addition).
    candidate: Vec<bool>,
    /// Per equality and inequality, the multipliers of the last solution (λ then μ).
    multipliers: Vec<f64>,
    objective: f64,
    iterations: usize,
}

/// Identifier of an active constraint: equalities first (`0..p`), then inequality `i` as
/// `p + i`.
type ConstraintId = usize;

impl DualActiveSet {
    /// A solver for at most `n` variables, `p` equalities and `m` inequalities, with an
    /// iteration limit of `10 (n + m) + 100` (each iteration adds or drops one constraint).
    pub fn new(n: usize, p: usize, m: usize) -> Self {
        Self {
            n,
            p,
            m,
            max_iterations: 10 * (n + m) + 100,
            chol: Mat::zeros(n, n),
            j: Mat::zeros(n, n),
            r: Mat::zeros(n, n + 1),
            x: vec![0.0; n],
            x_saved: vec![0.0; n],
            d: vec![0.0; n],
            z: vec![0.0; n],
            r_step: vec![0.0; n + 1],
            normal: vec![0.0; n],
            u: vec![0.0; n + 1],
            u_saved: vec![0.0; n + 1],
            active: vec![0; n + 1],
            active_saved: vec![0; n + 1],
            slack: vec![0.0; m],
            is_active: vec![false; m],
            candidate: vec![true; m],
            multipliers: vec![0.0; p + m],
            objective: 0.0,
            iterations: 0,
        }
    }

    /// Sets the iteration limit (additions and removals of constraints).
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The solution x of the last solve (n); after another status, the last iterate.
    pub fn solution(&self) -> &[f64] {
        &self.x
    }

    /// The equality multipliers λ of the last solve (p).
    pub fn eq_multipliers(&self) -> &[f64] {
        &self.multipliers[..self.p]
    }

    /// The inequality multipliers μ ≥ 0 of the last solve (m; zero for inactive rows).
    pub fn ineq_multipliers(&self) -> &[f64] {
        &self.multipliers[self.p..]
    }

    /// The objective `½ xᵀHx + gᵀx` at the last solution.
    pub fn objective(&self) -> f64 {
        self.objective
    }

    /// Constraint additions and removals of the last solve.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The inequalities active at the last solution (indices into C's rows), in the order they
    /// were added.
    pub fn active_inequalities(&self) -> impl Iterator<Item = usize> + '_ {
        let active = self.active_count();
        self.active[..active]
            .iter()
            .filter(|&&id| id >= self.p)
            .map(|id| id - self.p)
    }

    fn active_count(&self) -> usize {
        self.is_active.iter().filter(|a| **a).count() + self.p
    }

    /// Solves `problem` (its sizes must be those given to [`new`](Self::new)). Allocates
    /// nothing.
    ///
    /// # Panics
    ///
    /// If a size of `problem` differs from the solver's.
    pub fn solve(&mut self, problem: &QpProblem<'_>) -> QpStatus {
        let (n, p, m) = (self.n, self.p, self.m);
        assert!(
            problem.hessian.nrows() == n
                && problem.hessian.ncols() == n
                && problem.gradient.len() == n
                && problem.eq_matrix.nrows() == p
                && (p == 0 || problem.eq_matrix.ncols() == n)
                && problem.eq_rhs.len() == p
                && problem.ineq_matrix.nrows() == m
                && (m == 0 || problem.ineq_matrix.ncols() == n)
                && problem.ineq_rhs.len() == m,
            "DualActiveSet::solve: the problem's sizes differ from the solver's (n = {n}, p = {p}, m = {m})"
        );
        self.iterations = 0;
        self.multipliers.fill(0.0);
        self.is_active.fill(false);
        if crate::cholesky::factor(problem.hessian, &mut self.chol).is_err() {
            return QpStatus::NotConvex;
        }
        self.start_unconstrained(problem);
        let mut count = 0;
        // the equalities, each with a full step onto it
        for i in 0..p {
            self.load_normal(problem, i);
            self.update_directions(count);
            let zn = crate::products::dot(&self.z, &self.normal);
            let step = if self.has_primal_direction(count) {
                (problem.eq_rhs[i] - crate::products::dot(&self.normal, &self.x)) / zn
            } else {
                0.0
            };
            self.u[count] = 0.0;
            self.take_step(step, count);
            self.active[count] = i;
            if !self.add_constraint(&mut count) {
                return QpStatus::DependentEqualities;
            }
        }
        let scale = self.tolerance_scale(problem);
        self.candidate.fill(true);
        loop {
            // step 1: the most violated inequality (slack d − Cx most negative)
            let mut total_violation = 0.0;
            for i in 0..m {
                self.slack[i] = problem.ineq_rhs[i] - row_dot(problem.ineq_matrix, i, &self.x);
                total_violation += self.slack[i].min(0.0);
            }
            if -total_violation <= m as f64 * f64::EPSILON * scale * 100.0 {
                return self.finish(count, problem);
            }
            let saved = count;
            self.u_saved[..count].copy_from_slice(&self.u[..count]);
            self.active_saved[..count].copy_from_slice(&self.active[..count]);
            self.x_saved.copy_from_slice(&self.x);
            // step 2: a violated candidate, most violated first
            'choose: loop {
                let mut worst = 0.0;
                let mut chosen = None;
                for i in 0..m {
                    if self.slack[i] < worst && !self.is_active[i] && self.candidate[i] {
                        worst = self.slack[i];
                        chosen = Some(i);
                    }
                }
                let Some(chosen) = chosen else {
                    return self.finish(count, problem);
                };
                self.load_normal(problem, p + chosen);
                self.u[count] = 0.0;
                self.active[count] = p + chosen;
                loop {
                    self.iterations += 1;
                    if self.iterations > self.max_iterations {
                        return QpStatus::IterationLimit;
                    }
                    self.update_directions(count);
                    // step 2b: the largest dual step keeping the active inequalities' multipliers
                    // non-negative, and the primal step onto the chosen constraint
                    let mut dual_step = f64::INFINITY;
                    let mut blocking = None;
                    for k in p..count {
                        if self.r_step[k] > 0.0 {
                            let t = self.u[k] / self.r_step[k];
                            if t < dual_step {
                                dual_step = t;
                                blocking = Some(self.active[k]);
                            }
                        }
                    }
                    let zn = crate::products::dot(&self.z, &self.normal);
                    let primal_step = if self.has_primal_direction(count) {
                        -self.slack[chosen] / zn
                    } else {
                        f64::INFINITY
                    };
                    let step = dual_step.min(primal_step);
                    // step 2c
                    if step == f64::INFINITY {
                        return QpStatus::Infeasible;
                    }
                    if primal_step == f64::INFINITY {
                        // a dual step only: the chosen normal is in the active normals' span
                        for k in 0..count {
                            self.u[k] -= step * self.r_step[k];
                        }
                        self.u[count] += step;
                        let blocking = blocking.expect("a finite dual step has a blocking row");
                        self.remove_constraint(&mut count, blocking);
                        continue;
                    }
                    self.take_step(step, count);
                    if step == primal_step {
                        if !self.add_constraint(&mut count) {
                            // degenerate: restore and try another violated inequality
                            self.candidate[chosen] = false;
                            count = self.restore_saved(problem, saved);
                            continue 'choose;
                        }
                        self.is_active[chosen] = true;
                        break 'choose;
                    }
                    // a partial step: the blocking inequality leaves the active set
                    let blocking = blocking.expect("a partial step has a blocking row");
                    self.remove_constraint(&mut count, blocking);
                    self.slack[chosen] =
                        problem.ineq_rhs[chosen] - row_dot(problem.ineq_matrix, chosen, &self.x);
                }
            }
        }
    }

    /// `x = −H⁻¹ g` and `J = L⁻ᵀ` (no constraint active), from the Cholesky factor.
    fn start_unconstrained(&mut self, problem: &QpProblem<'_>) {
        self.start_factorisation();
        self.x.copy_from_slice(problem.gradient);
        crate::cholesky::solve_in_place(&self.chol, &mut self.x);
        self.x.iter_mut().for_each(|x| *x = -*x);
        self.objective = 0.5 * crate::products::dot(problem.gradient, &self.x);
    }

    /// `J = L⁻ᵀ` and `R = 0`: the factorisation with no constraint active.
    fn start_factorisation(&mut self) {
        let n = self.n;
        // J = L⁻ᵀ: column k of L⁻¹ by forward substitution, written as row k of J
        for k in 0..n {
            for i in 0..n {
                self.d[i] = if i == k { 1.0 } else { 0.0 };
            }
            crate::cholesky::solve_lower_in_place(&self.chol, &mut self.d[..n]);
            for i in 0..n {
                self.j[(k, i)] = self.d[i];
            }
        }
        self.r.fill(0.0);
    }

    /// For the constraint in `self.normal` with `count` active: `d = Jᵀ n`, the primal
    /// direction `z = J₂ d₂` (the part of J beyond the active columns) and the dual direction
    /// `r = R⁻¹ d₁`.
    fn update_directions(&mut self, count: usize) {
        let n = self.n;
        for i in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += self.j[(k, i)] * self.normal[k];
            }
            self.d[i] = s;
        }
        for i in 0..n {
            let mut s = 0.0;
            for k in count..n {
                s += self.j[(i, k)] * self.d[k];
            }
            self.z[i] = s;
        }
        for i in (0..count).rev() {
            let mut s = self.d[i];
            for k in i + 1..count {
                s -= self.r[(i, k)] * self.r_step[k];
            }
            self.r_step[i] = s / self.r[(i, i)];
        }
    }

    /// Whether the last [`update_directions`](Self::update_directions) found a primal
    /// direction: `d₂ = J₂ᵀ n` (the normal's coordinates beyond the active ones, `zᵀn = ‖d₂‖²`)
    /// not round-off relative to the whole `d`. QuadProg++ tests `zᵀz > ε` instead, which
    /// depends on the scale of H: a weight of 10⁸ on a variable makes a genuine direction look
    /// like zero (its J has entries of 10⁻⁴).
    fn has_primal_direction(&self, count: usize) -> bool {
        let tail: f64 = self.d[count..].iter().map(|x| x * x).sum();
        let whole: f64 = self.d.iter().map(|x| x * x).sum();
        let relative = 100.0 * f64::EPSILON;
        tail > relative * relative * whole && tail > 0.0
    }

    /// `x += t z`, the multipliers along `−t r` and the candidate's (slot `count`) by `t`, the
    /// objective by `t zᵀn (½ t + u_candidate)`.
    fn take_step(&mut self, t: f64, count: usize) {
        let zn = crate::products::dot(&self.z, &self.normal);
        for (x, z) in self.x.iter_mut().zip(&self.z) {
            *x += t * z;
        }
        self.objective += t * zn * (0.5 * t + self.u[count]);
        for k in 0..count {
            self.u[k] -= t * self.r_step[k];
        }
        self.u[count] += t;
    }

    /// Makes `d` (= Jᵀ n of the new constraint) zero below entry `count` by Givens rotations
    /// applied to J's columns, and appends it to R as column `count`. False when the new
    /// constraint depends on the active ones (its diagonal entry is round-off).
    fn add_constraint(&mut self, count: &mut usize) -> bool {
        let n = self.n;
        for k in (*count + 1..n).rev() {
            let (c, s) = (self.d[k - 1], self.d[k]);
            let h = c.hypot(s);
            if h == 0.0 {
                continue;
            }
            self.d[k] = 0.0;
            let (mut c, mut s) = (c / h, s / h);
            if c < 0.0 {
                c = -c;
                s = -s;
                self.d[k - 1] = -h;
            } else {
                self.d[k - 1] = h;
            }
            let nu = s / (1.0 + c);
            for i in 0..n {
                let (a, b) = (self.j[(i, k - 1)], self.j[(i, k)]);
                let rotated = a * c + b * s;
                self.j[(i, k - 1)] = rotated;
                self.j[(i, k)] = nu * (a + rotated) - b;
            }
        }
        *count += 1;
        for i in 0..*count {
            self.r[(i, *count - 1)] = self.d[i];
        }
        let diagonal = self.d[*count - 1].abs();
        // relative to the factor's scale: R's entries are those of Jᵀ N
        let scale = (0..*count).fold(1.0f64, |s, i| s.max(self.r[(i, i)].abs()));
        if diagonal <= f64::EPSILON * scale {
            *count -= 1;
            return false;
        }
        true
    }

    /// Removes constraint `id` from the active set (its slot, multiplier and R's column; the
    /// candidate in slot `count` moves down with the rest) and restores R's triangle by Givens
    /// rotations applied to J.
    fn remove_constraint(&mut self, count: &mut usize, id: ConstraintId) {
        let n = self.n;
        let Some(slot) = self.active[self.p..*count]
            .iter()
            .position(|&a| a == id)
            .map(|k| k + self.p)
        else {
            return;
        };
        if id >= self.p {
            self.is_active[id - self.p] = false;
        }
        for k in slot..*count {
            self.active[k] = self.active[k + 1];
            self.u[k] = self.u[k + 1];
            for i in 0..n {
                self.r[(i, k)] = self.r[(i, k + 1)];
            }
        }
        for i in 0..n {
            self.r[(i, *count)] = 0.0;
        }
        *count -= 1;
        self.u[*count + 1] = 0.0;
        // R is now upper Hessenberg from `slot` on: rotate rows k, k + 1 back
        for k in slot..*count {
            let (c, s) = (self.r[(k, k)], self.r[(k + 1, k)]);
            let h = c.hypot(s);
            if h == 0.0 {
                continue;
            }
            let (mut c, mut s) = (c / h, s / h);
            self.r[(k + 1, k)] = 0.0;
            if c < 0.0 {
                self.r[(k, k)] = -h;
                c = -c;
                s = -s;
            } else {
                self.r[(k, k)] = h;
            }
            let nu = s / (1.0 + c);
            for col in k + 1..*count {
                let (a, b) = (self.r[(k, col)], self.r[(k + 1, col)]);
                let rotated = a * c + b * s;
                self.r[(k, col)] = rotated;
                self.r[(k + 1, col)] = nu * (a + rotated) - b;
            }
            for i in 0..n {
                let (a, b) = (self.j[(i, k)], self.j[(i, k + 1)]);
                let rotated = a * c + b * s;
                self.j[(i, k)] = rotated;
                self.j[(i, k + 1)] = nu * (a + rotated) - b;
            }
        }
    }

    /// Back to the state saved at the start of the round (after a degenerate addition): x, the
    /// active set and its multipliers; J and R are rebuilt from `J = L⁻ᵀ` by adding the saved
    /// active constraints again (they were independent, so every addition succeeds). Returns
    /// the active count.
    fn restore_saved(&mut self, problem: &QpProblem<'_>, saved: usize) -> usize {
        self.start_factorisation();
        self.is_active.fill(false);
        let mut count = 0;
        for k in 0..saved {
            let id = self.active_saved[k];
            self.load_normal(problem, id);
            self.update_directions(count);
            self.active[k] = id;
            let added = self.add_constraint(&mut count);
            debug_assert!(
                added,
                "a constraint of the saved active set became dependent"
            );
            if id >= self.p {
                self.is_active[id - self.p] = true;
            }
        }
        self.u[..saved].copy_from_slice(&self.u_saved[..saved]);
        self.x.copy_from_slice(&self.x_saved);
        for i in 0..self.m {
            self.slack[i] = problem.ineq_rhs[i] - row_dot(problem.ineq_matrix, i, &self.x);
        }
        count
    }

    /// The normal of constraint `id` into `self.normal`: row `id` of A for an equality, minus
    /// row `id − p` of C for an inequality (GI's form `nᵀx + d ≥ 0`).
    fn load_normal(&mut self, problem: &QpProblem<'_>, id: ConstraintId) {
        if id < self.p {
            row(problem.eq_matrix, id, &mut self.normal);
        } else {
            row(problem.ineq_matrix, id - self.p, &mut self.normal);
            self.normal.iter_mut().for_each(|x| *x = -*x);
        }
    }

    /// The multipliers in the Lagrangian's convention and the status of a finished solve.
    fn finish(&mut self, count: usize, _problem: &QpProblem<'_>) -> QpStatus {
        for k in 0..count {
            let id = self.active[k];
            // GI's multipliers are those of `n_eqᵀx − b = 0` (n = a) and of `−c x + d ≥ 0`:
            // H x + g = Σ uₖ nₖ, so λ = −u for equalities and μ = u for inequalities
            self.multipliers[id] = if id < self.p { -self.u[k] } else { self.u[k] };
        }
        QpStatus::Solved
    }

    /// The scale of the problem's numbers for the violation test: trace(H) trace(H⁻¹) as
    /// QuadProg++ (with trace(J) for trace(L⁻ᵀ)), at least 1.
    fn tolerance_scale(&self, problem: &QpProblem<'_>) -> f64 {
        let n = self.n;
        let trace_h: f64 = (0..n).map(|i| problem.hessian[(i, i)]).sum();
        let trace_j: f64 = (0..n).map(|i| self.j[(i, i)].abs()).sum();
        (trace_h * trace_j).max(1.0)
    }
}

/// Copies row `i` of `a` into `out` and returns it.
fn row<'o>(a: MatRef<'_, f64>, i: usize, out: &'o mut [f64]) -> &'o [f64] {
    for (k, x) in out.iter_mut().enumerate() {
        *x = a[(i, k)];
    }
    out
}

/// Row `i` of `a` times `x`.
fn row_dot(a: MatRef<'_, f64>, i: usize, x: &[f64]) -> f64 {
    x.iter().enumerate().map(|(k, x)| a[(i, k)] * x).sum()
}
