//! Gradient of the manipulability `w(q) = √det(J Jᵀ)` (Yoshikawa; paper Eq. 22) with respect
//! to the joint positions, for gradient ascent in the null space of a task.
//!
//! With `A = (J Jᵀ)⁻¹ J` (m×n, the transpose of J⁺ at full row rank),
//!
//! ```text
//! ∂w/∂qᵢ = ½ w tr((J Jᵀ)⁻¹ ∂(J Jᵀ)/∂qᵢ) = w Σ_ab A_ab (∂J/∂qᵢ)_ab
//! ```
//!
//! and `∂J/∂qᵢ` is the Jacobian's time derivative along the joint velocity `q̇ = eᵢ`
//! (`J̇ = Σₖ ∂J/∂qₖ q̇ₖ`): with `Sₖ` the world column of joint k (`ReferenceFrame::World`, at the
//! world origin) the body velocity along `eᵢ` is `Sᵢ` on every body joint i moves, so
//! [`crate::frame_jacobian_time_derivative`]'s `Ṡₖ = v ×ₘ Sₖ` becomes
//!
//! ```text
//! ∂Sₖ/∂qᵢ = Sᵢ ×ₘ Sₖ   (joint i an ancestor of joint k; else 0)
//! ∂(Jₖ)_lin/∂qᵢ = ∂Sₖ,lin/∂qᵢ + ∂Sₖ,ang/∂qᵢ × p + Sₖ,ang × Jᵢ,lin,   ∂(Jₖ)_ang/∂qᵢ = ∂Sₖ,ang/∂qᵢ
//! ```
//!
//! for the local-world-aligned columns `Jₖ = (Sₖ,lin + Sₖ,ang × p, Sₖ,ang)`, p the frame origin:
//! one kinematics pass and n² motion cross products per gradient, no finite differences (the
//! same formula as J̇ with a unit velocity, written out once for every i instead of n kinematics
//! passes). `w` itself is `Π Lₖₖ` from the Cholesky factor `J Jᵀ = L Lᵀ`.
//!
//! At a singularity (J Jᵀ not positive definite) `w = 0` is not differentiable; the gradient is
//! then reported as zero (`compute` returns w = 0) and an ascent step makes no move from it.

use faer::Mat;
use nalgebra::Vector3;
use rbd_core::spatial::Motion;
use rbd_core::{Data, Model, StateKinematics, forward_kinematics, frame_placement};
use rbd_dense::cholesky;

use crate::error::JacobianError;
use crate::jacobian::{ReferenceFrame, frame_id, frame_jacobian};
use crate::task::{Task, TaskRow};

/// Workspace for `w(q)` and `∇w(q)` of the selected local-world-aligned rows of one frame's
/// Jacobian; owns a [`Data`] of its own, so the caller's kinematics are left untouched. Sized
/// by [`ManipulabilityGradient::new`]; [`compute`](Self::compute) allocates nothing.
pub struct ManipulabilityGradient {
    /// The kinematics of [`compute`](Self::compute) (not of [`compute_at`](Self::compute_at)).
    data: Data,
    work: Workspace,
}

/// Everything but the kinematics.
struct Workspace {
    frame: usize,
    rows: Vec<TaskRow>,
    /// `moves[i * n + k]`: whether joint i is an ancestor of (or is) joint k.
    moves: Vec<bool>,
    /// World columns `Sₖ` (at the world origin) of the frame's joints, zero for the others.
    world: Vec<Motion>,
    /// Linear rows of the local-world-aligned columns, `∂p/∂qₖ`.
    point: Vec<Vector3<f64>>,
    full: Mat<f64>,
    jacobian: Mat<f64>,
    weighted: Mat<f64>,
    gram: Mat<f64>,
    chol: Mat<f64>,
    column: Vec<f64>,
    gradient: Vec<f64>,
}

impl ManipulabilityGradient {
    /// For the rows `rows` (1…6, the rows of [`Task`]) of the frame (URDF link) `frame`.
    pub fn new(model: &Model, frame: &str, rows: &[TaskRow]) -> Result<Self, JacobianError> {
        // `Task::new` checks the frame and the rows (none, or one twice)
        Task::new(model, frame, rows)?;
        let (m, n) = (rows.len(), model.nv());
        if model.nq() != n {
            return Err(JacobianError::Length {
                what: "manipulability gradient: joint positions (nq = nv is needed)",
                expected: n,
                found: model.nq(),
            });
        }
        let mut moves = vec![false; n * n];
        for i in 0..n {
            for k in 0..n {
                moves[i * n + k] = model.is_ancestor(model.dof_body(i), model.dof_body(k));
            }
        }
        let work = Workspace {
            frame: frame_id(model, frame)?,
            rows: rows.to_vec(),
            moves,
            world: vec![Motion::ZERO; n],
            point: vec![Vector3::zeros(); n],
            full: Mat::zeros(6, n),
            jacobian: Mat::zeros(m, n),
            weighted: Mat::zeros(m, n),
            gram: Mat::zeros(m, m),
            chol: Mat::zeros(m, m),
            column: vec![0.0; m],
            gradient: vec![0.0; n],
        };
        Ok(Self {
            data: Data::new(model),
            work,
        })
    }

    /// For the frame rows of `task` (its pointing rows, if any, are not part of w: see
    /// `docs/methods.md`); an error when the task has no frame row.
    pub fn for_task(model: &Model, task: &Task) -> Result<Self, JacobianError> {
        Self::new(model, task.frame_name(), task.rows())
    }

    /// Rows m of the Jacobian whose manipulability this is.
    pub fn dim(&self) -> usize {
        self.work.rows.len()
    }

    /// `w(q)` (product of the rows' units, e.g. m³ per rad³ for a position task), and `∇w`
    /// (read with [`gradient`](Self::gradient); per rad). Allocates nothing.
    pub fn compute(&mut self, model: &Model, q: &[f64]) -> Result<f64, JacobianError> {
        self.check_configuration(q)?;
        forward_kinematics(model, &mut self.data, q);
        self.work.evaluate(model, &self.data)
    }

    /// q has one finite entry per joint.
    fn check_configuration(&self, q: &[f64]) -> Result<(), JacobianError> {
        let n = self.work.world.len();
        if q.len() != n {
            return Err(JacobianError::Length {
                what: "manipulability gradient: q",
                expected: n,
                found: q.len(),
            });
        }
        if let Some(&value) = q.iter().find(|x| !x.is_finite()) {
            return Err(JacobianError::NonFinite {
                what: "manipulability gradient: q",
                value,
            });
        }
        Ok(())
    }

    /// [`compute`](Self::compute) at the state of `kinematics`, from its body placements
    /// instead of a kinematics pass of its own (the same w and ∇w, bit for bit). Allocates
    /// nothing.
    pub fn compute_at(&mut self, kinematics: &StateKinematics<'_>) -> Result<f64, JacobianError> {
        let (model, q) = (kinematics.model(), kinematics.q());
        self.check_configuration(q)?;
        self.work.evaluate(model, kinematics.data())
    }

    /// `∇w` (n, w's units per rad or m) of the last [`compute`](Self::compute).
    pub fn gradient(&self) -> &[f64] {
        &self.work.gradient
    }
}

impl Workspace {
    /// w and ∇w from the body placements in `data` (of the state to evaluate).
    fn evaluate(&mut self, model: &Model, data: &Data) -> Result<f64, JacobianError> {
        let (m, n) = (self.rows.len(), self.world.len());
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::World,
            self.full.as_mut(),
        )?;
        let p = frame_placement(model, data, self.frame).translation;
        for k in 0..n {
            let column = |r: usize| {
                Vector3::new(
                    self.full[(r, k)],
                    self.full[(r + 1, k)],
                    self.full[(r + 2, k)],
                )
            };
            self.world[k] = Motion::new(column(0), column(3));
            self.point[k] = self.world[k].linear + self.world[k].angular.cross(&p);
            // the local-world-aligned column (its rows are the task's)
            for r in 0..3 {
                self.full[(r, k)] = self.point[k][r];
            }
        }
        select_rows(&self.full, &self.rows, &mut self.jacobian);
        // J Jᵀ = L Lᵀ: w = Π Lₖₖ;  A = (J Jᵀ)⁻¹ J column by column
        for r in 0..m {
            for c in 0..=r {
                let mut s = 0.0;
                for k in 0..n {
                    s += self.jacobian[(r, k)] * self.jacobian[(c, k)];
                }
                self.gram[(r, c)] = s;
                self.gram[(c, r)] = s;
            }
        }
        if cholesky::factor(self.gram.as_ref(), &mut self.chol).is_err() {
            self.gradient.fill(0.0);
            return Ok(0.0);
        }
        let w: f64 = (0..m).map(|k| self.chol[(k, k)]).product();
        for c in 0..n {
            for r in 0..m {
                self.column[r] = self.jacobian[(r, c)];
            }
            cholesky::solve_in_place(&self.chol, &mut self.column);
            for r in 0..m {
                self.weighted[(r, c)] = self.column[r];
            }
        }
        // ∂w/∂qᵢ = w ⟨A, ∂J/∂qᵢ⟩, column k of ∂J/∂qᵢ from Sᵢ ×ₘ Sₖ and ∂p/∂qᵢ
        for i in 0..n {
            let (si, dp) = (self.world[i], self.point[i]);
            let mut inner = 0.0;
            for k in 0..n {
                let sk = &self.world[k];
                let ds = if self.moves[i * n + k] {
                    si.cross_motion(sk)
                } else {
                    Motion::ZERO
                };
                let lin = ds.linear + ds.angular.cross(&p) + sk.angular.cross(&dp);
                for (r, row) in self.rows.iter().enumerate() {
                    let x = row.index();
                    let d = if x < 3 { lin[x] } else { ds.angular[x - 3] };
                    inner += self.weighted[(r, k)] * d;
                }
            }
            self.gradient[i] = w * inner;
        }
        Ok(w)
    }
}

/// `out` (m×n) ← the rows `rows` of the 6×n `full`.
fn select_rows(full: &Mat<f64>, rows: &[TaskRow], out: &mut Mat<f64>) {
    for (r, row) in rows.iter().enumerate() {
        for c in 0..full.ncols() {
            out[(r, c)] = full[(row.index(), c)];
        }
    }
}
