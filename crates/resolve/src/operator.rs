//! The joint-space inertia as an operator: what the resolution needs of M is `M⁻¹x` and `Mx`
//! for a few vectors, not the n×n matrix.
//!
//! [`InertiaOperator`] is that contract, with the inverse of the damped squared-torque weight
//! `(1 − β)I + βMᵀM` as a third operation; [`DenseInertia`] implements it from an explicit M
//! (Cholesky factors: O(n³) once, O(n²) per vector; the dense [`crate::Resolver`] resolves
//! through it), and a recursive implementation on the
//! articulated-body factorisation (O(n) once and per vector) lives where the robot model is
//! known (`rbd_core::ArticulatedSolver` and `ShiftedSolver`, wrapped by
//! `rbd_sim::ArticulatedInertia`). This crate does not depend on the model: M may come from
//! anywhere.

use faer::{Mat, MatRef};
use rbd_dense::cholesky;
use rbd_dense::products::{gram_lower_into, mul_add_into};

use crate::error::{ResolveError, check_matrix};

/// Products with a symmetric positive definite joint-space inertia M (n×n, kg·m² / kg) at one
/// configuration, without requiring M itself. Implementations allocate nothing per call.
pub trait InertiaOperator {
    /// Joints n (the length of every vector passed in).
    fn dof(&self) -> usize;
    /// `x ← M⁻¹x`: torques (N·m, N) in, accelerations (rad/s², m/s²) out.
    fn solve_in_place(&mut self, x: &mut [f64]);
    /// `out = M x`: accelerations in, torques out.
    fn apply(&mut self, x: &[f64], out: &mut [f64]);
    /// `out = M x + b` (Eq. 3 with b = N): [`apply`](Self::apply), then b added. An
    /// implementation may fuse the two (the dense one accumulates onto b, as `torque_into`).
    fn apply_add(&mut self, x: &[f64], b: &[f64], out: &mut [f64]) {
        self.apply(x, out);
        for (o, b) in out.iter_mut().zip(b) {
            *o += b;
        }
    }
    /// Prepares solves with the damped squared-torque weight `W = (1 − β)I + βMᵀM`, β in
    /// [0, 1] (dimensionless; checked by the caller); fails if the operator cannot (or W is not
    /// positive definite).
    fn factor_damped_weight(&mut self, beta: f64) -> Result<(), ResolveError>;
    /// `x ← W⁻¹x` with the W of the last successful
    /// [`factor_damped_weight`](Self::factor_damped_weight).
    fn solve_damped_weight_in_place(&mut self, x: &mut [f64]);
}

/// [`InertiaOperator`] of an explicit M: its Cholesky factor `M = LLᵀ` (for solves) and a copy
/// of M (for products). Sized once by [`DenseInertia::new`].
pub struct DenseInertia {
    matrix: Mat<f64>,
    chol: Mat<f64>,
    /// Lower triangle of the damped-torque weight, then its Cholesky factor.
    weight: Mat<f64>,
    weight_chol: Mat<f64>,
    zero: Vec<f64>,
}

impl DenseInertia {
    /// Workspace for an n×n inertia (nothing factored yet: call [`factor`](Self::factor)).
    pub fn new(n: usize) -> Self {
        Self {
            matrix: Mat::zeros(n, n),
            chol: Mat::zeros(n, n),
            weight: Mat::zeros(n, n),
            weight_chol: Mat::zeros(n, n),
            zero: vec![0.0; n],
        }
    }

    /// Copies and factors M (n×n, finite, SPD); O(n³). Allocates nothing.
    pub fn factor(&mut self, inertia: MatRef<'_, f64>) -> Result<(), ResolveError> {
        let n = self.zero.len();
        check_matrix("inertia", inertia, n, n)?;
        self.factor_unchecked(inertia)
    }

    /// [`factor`](Self::factor) of an M already checked (n×n, finite).
    pub(crate) fn factor_unchecked(
        &mut self,
        inertia: MatRef<'_, f64>,
    ) -> Result<(), ResolveError> {
        // column by column: a slice copy for column-major M (CRBA's), faer's copy otherwise
        for j in 0..inertia.ncols() {
            match inertia.col(j).try_as_col_major() {
                Some(col) => self
                    .matrix
                    .col_as_slice_mut(j)
                    .copy_from_slice(col.as_slice()),
                None => self.matrix.col_mut(j).copy_from(inertia.col(j)),
            }
        }
        cholesky::factor(inertia, &mut self.chol).map_err(|e| ResolveError::NotPositiveDefinite {
            matrix: "inertia",
            column: e.column,
            pivot: e.pivot,
        })
    }

    /// M of the last [`factor`](Self::factor), n×n.
    pub(crate) fn matrix(&self) -> MatRef<'_, f64> {
        self.matrix.as_ref()
    }
}

impl InertiaOperator for DenseInertia {
    fn dof(&self) -> usize {
        self.zero.len()
    }

    fn solve_in_place(&mut self, x: &mut [f64]) {
        cholesky::solve_in_place(&self.chol, x);
    }

    fn apply(&mut self, x: &[f64], out: &mut [f64]) {
        mul_add_into(self.matrix.as_ref(), x, &self.zero, out);
    }

    /// `Mx + b` accumulated onto b, the operation order of [`crate::torque_into`].
    fn apply_add(&mut self, x: &[f64], b: &[f64], out: &mut [f64]) {
        mul_add_into(self.matrix.as_ref(), x, b, out);
    }

    /// `W = (1 − β)I + βMᵀM` formed (n³) and factored (n³/6), as the dense resolver does.
    fn factor_damped_weight(&mut self, beta: f64) -> Result<(), ResolveError> {
        gram_lower_into(self.matrix.as_ref(), beta, 1.0 - beta, self.weight.as_mut());
        cholesky::factor(self.weight.as_ref(), &mut self.weight_chol).map_err(|e| {
            ResolveError::NotPositiveDefinite {
                matrix: "weight",
                column: e.column,
                pivot: e.pivot,
            }
        })
    }

    fn solve_damped_weight_in_place(&mut self, x: &mut [f64]) {
        cholesky::solve_in_place(&self.weight_chol, x);
    }
}
