//! Weighted generalised inverse `J_W⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹` (Eq. 10, 13) for an SPD weight W
//! built from the inertia matrix M (n×n) — the minimiser of `xᵀWx` subject to `Jx = b`.
//!
//! W is written `W = FᵀF` with F invertible; then `J_W⁺ = F⁻¹ A⁺` with `A = J F⁻¹` (m×n), which
//! is Eq. 10/13 when J has full row rank and stays defined (least squares in the task, then least
//! `xᵀWx`) when it does not.
//!
//! - [`Weight::InertiaSquared`]: `B = MᵀM`, F = M, `Aᵀ = M⁻¹Jᵀ` (Kazerounian–Nedungadi).
//! - [`Weight::DampedTorque`]: `W = (1 − β)I + βMᵀM`, `W = LLᵀ` (Cholesky), F = Lᵀ,
//!   `Aᵀ = L⁻¹Jᵀ` (Ma–Hirose–Nenchev).
//!
//! Two paths give A⁺: [`WeightedPinv::compute_full_rank`] uses `A⁺ = Aᵀ(AAᵀ)⁻¹ = Q R⁻ᵀ` from a
//! Householder QR `Aᵀ = QR` (cheap, ~2nm² flops, and without the squared conditioning of a
//! Cholesky of `AAᵀ`; for a J known to have full row rank, falls back to the SVD if a pivot is
//! exactly zero); [`WeightedPinv::compute`] always uses the SVD pseudoinverse of A with the
//! configured rank tolerance. Allocates nothing after [`WeightedPinv::new`].
//!
//! The resolvers build `J_B⁺` through an [`InertiaOperator`] instead (`InertiaWeightedPinv`:
//! the same factor F = M, its Cholesky solves become operator solves, so on [`crate::DenseInertia`]
//! it is this `Weight::InertiaSquared` path operation for operation); damped torque's `J_W⁺`
//! is this type on the dense path.

use faer::{Mat, MatRef};
use rbd_dense::cholesky;
use rbd_dense::products::gram_lower_into;
use rbd_dense::qr::HouseholderQr;

use crate::error::{ParameterError, ResolveError, check_matrix};
use crate::operator::InertiaOperator;
use crate::pinv::{Pinv, PinvSettings};

/// The SPD weight W of a weighted inverse, built from the inertia matrix M.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Weight {
    /// `B = MᵀM` (Eq. 10): `J_B⁺ r` is the task solution of least joint torque `‖Mθ̈‖`.
    InertiaSquared,
    /// `W = (1 − β)I + βMᵀM` (Eq. 14), β in [0, 1]: β = 0 gives J⁺, β = 1 gives J_B⁺.
    DampedTorque {
        /// Blend β in [0, 1] (dimensionless; M's units are mixed, so β trades rad²/s⁴ against
        /// N²·m²).
        beta: f64,
    },
}

impl Weight {
    /// Checks β in [0, 1].
    pub fn validate(&self) -> Result<(), ParameterError> {
        match *self {
            Weight::InertiaSquared => Ok(()),
            Weight::DampedTorque { beta } => crate::strategy::check_unit_interval("beta", beta),
        }
    }
}

/// Which factor F (W = FᵀF) the last computation used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Factor {
    /// F = M; `chol` holds the Cholesky factor of M.
    Inertia,
    /// F = Lᵀ; `chol` holds L with W = LLᵀ.
    Lower,
}

/// Workspace for `J_W⁺` of an m×n Jacobian, sized once and reused.
pub struct WeightedPinv {
    m: usize,
    n: usize,
    factor: Factor,
    w: Mat<f64>,
    chol: Mat<f64>,
    at: Mat<f64>,
    qr: HouseholderQr,
    use_qr: bool,
    pinv: Pinv,
    tmp_n: Vec<f64>,
    unit: Vec<f64>,
    matrix: Mat<f64>,
    rank: usize,
}

impl WeightedPinv {
    /// Workspace for an m×n Jacobian and n×n inertia, default SVD settings for the fallback.
    pub fn new(m: usize, n: usize) -> Self {
        Self {
            m,
            n,
            factor: Factor::Inertia,
            w: Mat::zeros(n, n),
            chol: Mat::zeros(n, n),
            at: Mat::zeros(n, m),
            qr: HouseholderQr::new(n, m),
            use_qr: false,
            pinv: Pinv::new(m, n),
            tmp_n: vec![0.0; n],
            unit: vec![0.0; m],
            matrix: Mat::zeros(n, m),
            rank: 0,
        }
    }

    /// Sets the tolerance used by the SVD path (damping is ignored: always 0 here).
    pub fn set_settings(&mut self, settings: PinvSettings) -> Result<(), ParameterError> {
        self.pinv.set_settings(PinvSettings {
            damping: 0.0,
            ..settings
        })
    }

    /// Factors W and forms `A = JF⁻¹`, then its pseudoinverse by SVD with the rank tolerance;
    /// returns rank(A) (= rank J up to the tolerance). `inertia` n×n SPD, `jacobian` m×n.
    pub fn compute(
        &mut self,
        weight: Weight,
        inertia: MatRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
    ) -> Result<usize, ResolveError> {
        self.check(weight, inertia, jacobian)?;
        self.compute_unchecked(weight, inertia, jacobian, false)
    }

    /// As [`compute`](Self::compute) for a J the caller knows has full row rank: A⁺ from a
    /// Householder QR of Aᵀ (n×m) instead of an SVD; if a pivot is exactly zero it falls back
    /// to the SVD. Returns the rank (m on the QR path).
    pub fn compute_full_rank(
        &mut self,
        weight: Weight,
        inertia: MatRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
    ) -> Result<usize, ResolveError> {
        self.check(weight, inertia, jacobian)?;
        self.compute_unchecked(weight, inertia, jacobian, true)
    }

    fn check(
        &self,
        weight: Weight,
        inertia: MatRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
    ) -> Result<(), ResolveError> {
        weight.validate()?;
        check_matrix("inertia", inertia, self.n, self.n)?;
        check_matrix("jacobian", jacobian, self.m, self.n)
    }

    pub(crate) fn compute_unchecked(
        &mut self,
        weight: Weight,
        inertia: MatRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
        full_rank: bool,
    ) -> Result<usize, ResolveError> {
        let m = self.m;
        // factor W = FᵀF and form Aᵀ = F⁻ᵀJᵀ column by column
        match weight {
            Weight::InertiaSquared => {
                cholesky::factor(inertia, &mut self.chol).map_err(|e| {
                    ResolveError::NotPositiveDefinite {
                        matrix: "inertia",
                        column: e.column,
                        pivot: e.pivot,
                    }
                })?;
                self.factor = Factor::Inertia;
            }
            Weight::DampedTorque { beta } => {
                // lower triangle of W = (1 − β)I + βMᵀM
                gram_lower_into(inertia, beta, 1.0 - beta, self.w.as_mut());
                cholesky::factor(self.w.as_ref(), &mut self.chol).map_err(|e| {
                    ResolveError::NotPositiveDefinite {
                        matrix: "weight",
                        column: e.column,
                        pivot: e.pivot,
                    }
                })?;
                self.factor = Factor::Lower;
            }
        }
        for i in 0..m {
            let col = self.at.col_as_slice_mut(i);
            for (l, x) in col.iter_mut().enumerate() {
                *x = jacobian[(i, l)];
            }
            match self.factor {
                Factor::Inertia => cholesky::solve_in_place(&self.chol, col),
                Factor::Lower => cholesky::solve_lower_in_place(&self.chol, col),
            }
        }
        if full_rank && self.qr.factor(self.at.as_ref()) {
            self.use_qr = true;
            self.rank = m;
            return Ok(m);
        }
        self.use_qr = false;
        self.rank = self
            .pinv
            .factor_unchecked(self.at.as_ref().transpose(), "weighted jacobian")?;
        Ok(self.rank)
    }

    /// Rank found by the last computation.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// `x = J_W⁺ b` (b length m, x length n) from the last computation; O(n² + nm).
    pub fn apply(&mut self, b: &[f64], x: &mut [f64]) {
        debug_assert_eq!(b.len(), self.m);
        debug_assert_eq!(x.len(), self.n);
        // u = A⁺ b
        if self.use_qr {
            // Aᵀ = QR  ⇒  A⁺ = Q R⁻ᵀ
            self.qr.solve_transpose_min_norm(b, x);
        } else {
            self.pinv.apply(b, x);
        }
        // x = F⁻¹ u
        match self.factor {
            Factor::Inertia => cholesky::solve_in_place(&self.chol, x),
            Factor::Lower => cholesky::solve_lower_transpose_in_place(&self.chol, x),
        }
    }

    /// Writes the explicit n×m matrix J_W⁺ of the last computation and returns it (m solves).
    pub fn form_matrix(&mut self) -> MatRef<'_, f64> {
        // moving the Vec buffers out and back does not allocate
        let mut unit = std::mem::take(&mut self.unit);
        let mut column = std::mem::take(&mut self.tmp_n);
        for i in 0..self.m {
            unit.iter_mut().for_each(|x| *x = 0.0);
            unit[i] = 1.0;
            self.apply(&unit, &mut column);
            self.matrix.col_as_slice_mut(i).copy_from_slice(&column);
        }
        self.unit = unit;
        self.tmp_n = column;
        self.matrix.as_ref()
    }
}

/// `J_B⁺ = B⁻¹Jᵀ(JB⁻¹Jᵀ)⁻¹` with `B = MᵀM` through an [`InertiaOperator`]: `B = FᵀF` with F = M,
/// so `J_B⁺ = M⁻¹A⁺` with `A = J M⁻¹` (as [`WeightedPinv`] with [`Weight::InertiaSquared`],
/// whose Cholesky solves become operator solves).
pub(crate) struct InertiaWeightedPinv {
    /// `Aᵀ = M⁻¹Jᵀ` (M symmetric), n×m: one solve per task row.
    at: Mat<f64>,
    /// Householder QR of `Aᵀ` when J has full row rank: `A⁺ = Q R⁻ᵀ`.
    qr: HouseholderQr,
    /// SVD of A otherwise (or when a QR pivot is exactly zero).
    pinv: Pinv,
    use_qr: bool,
}

impl InertiaWeightedPinv {
    pub(crate) fn new(m: usize, n: usize) -> Self {
        Self {
            at: Mat::zeros(n, m),
            qr: HouseholderQr::new(n, m),
            pinv: Pinv::new(m, n),
            use_qr: false,
        }
    }

    /// Sets the tolerance of the SVD path (damping is ignored: always 0 here).
    pub(crate) fn set_settings(&mut self, settings: PinvSettings) -> Result<(), ParameterError> {
        self.pinv.set_settings(PinvSettings {
            damping: 0.0,
            ..settings
        })
    }

    /// Forms `Aᵀ = M⁻¹Jᵀ` and factors it; returns rank(A). `full_rank`: J is known to have
    /// full row rank, so the QR is tried first.
    pub(crate) fn factor<I: InertiaOperator + ?Sized>(
        &mut self,
        inertia: &mut I,
        jac: MatRef<'_, f64>,
        full_rank: bool,
    ) -> Result<usize, ResolveError> {
        let m = jac.nrows();
        for i in 0..m {
            let col = self.at.col_as_slice_mut(i);
            for (l, x) in col.iter_mut().enumerate() {
                *x = jac[(i, l)];
            }
            inertia.solve_in_place(col);
        }
        if full_rank && self.qr.factor(self.at.as_ref()) {
            self.use_qr = true;
            return Ok(m);
        }
        self.use_qr = false;
        self.pinv
            .factor_unchecked(self.at.as_ref().transpose(), "weighted jacobian")
    }

    /// `x = J_B⁺ b = M⁻¹ A⁺ b` (b length m, x length n).
    pub(crate) fn apply<I: InertiaOperator + ?Sized>(
        &mut self,
        inertia: &mut I,
        b: &[f64],
        x: &mut [f64],
    ) {
        if self.use_qr {
            self.qr.solve_transpose_min_norm(b, x);
        } else {
            self.pinv.apply(b, x);
        }
        inertia.solve_in_place(x);
    }
}
