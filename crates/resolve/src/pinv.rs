//! Moore–Penrose pseudoinverse A⁺ from faer's thin SVD, with an explicit rank tolerance relative
//! to the largest singular value, and optional damped least squares.
//!
//! `A = U Σ Vᵀ` (A is r×c, k = min(r, c)). A singular value counts towards the rank when
//! `σᵢ > relative_tolerance · σ₁`; the pseudoinverse is `A⁺ = V_ρ Σ_ρ⁻¹ U_ρᵀ` over the ρ kept
//! values. With damping λ > 0 the kept values are inverted as `σ / (σ² + λ²)` instead of `1/σ`
//! (damped least squares, `Aᵀ(AAᵀ + λ²I)⁻¹` restricted to the kept subspace), which stays below
//! `1/(2λ)` near a singularity.
//!
//! Allocation contract: [`Pinv::new`] sizes every buffer (factors, the explicit matrix, and the
//! SVD scratch from [`faer::linalg::svd::svd_scratch`]); [`Pinv::factor`], [`Pinv::compute`],
//! [`Pinv::apply`] and the projector routines allocate nothing.
//!
//! # Why the default relative tolerance is 1e-12
//!
//! The matrix Hollerbach–Suh inverts, `M(I − J⁺J)`, has exactly m zero singular values; computed
//! in double precision they come out as round-off, ≈ 1e-16 … 1e-14 · σ₁ (forming J⁺J, the
//! product with M and the SVD's backward error each contribute a few ulps of σ₁; the largest
//! seen over 10⁴ random cases with n ≤ 8 was 1.1e-14 · σ₁). numpy's
//! `pinv` cutoff (1e-15 · σ₁) and MATLAB's `max(r, c) · eps · σ₁` (≈ 1.8e-15 for 8×8) sit inside
//! that band, so some round-off values get inverted, the "null-space" correction picks up
//! components of size 1e14 and Hollerbach–Suh blows up although the method itself is fine at
//! that instant. Any cutoff ≥ 1e-13 · σ₁ removes them. 1e-12 keeps a factor 10–100 of margin
//! over the worst round-off seen, and is still far below every physically meaningful singular
//! value: a genuine near-singularity with `σ_min/σ₁` down to 1e-12 is inverted as such (the
//! blow-up that follows is the method's, and damped least squares is the remedy), and an inertia
//! condition number up to ~1e11 keeps the nonzero part of `M(I − J⁺J)` above the cutoff.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::svd::{self, ComputeSvdVectors};
use faer::{Mat, MatMut, MatRef, Par};

use crate::error::{ParameterError, ResolveError, check_matrix};
use crate::jacobi;

/// Default relative rank tolerance: σᵢ counts when `σᵢ > 1e-12 · σ₁` (see the module docs).
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-12;

/// How singular values are cut and inverted. Dimensionless tolerance; damping in the units of A's
/// singular values (for a Jacobian of a position task: m per rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinvSettings {
    /// σᵢ is kept when `σᵢ > relative_tolerance · σ₁`. Default
    /// [`DEFAULT_RELATIVE_TOLERANCE`] = 1e-12. Must be finite and ≥ 0.
    pub relative_tolerance: f64,
    /// Damped-least-squares factor λ ≥ 0: kept values are inverted as `σ/(σ² + λ²)`.
    /// Default 0 (plain pseudoinverse).
    pub damping: f64,
}

impl Default for PinvSettings {
    fn default() -> Self {
        Self {
            relative_tolerance: DEFAULT_RELATIVE_TOLERANCE,
            damping: 0.0,
        }
    }
}

impl PinvSettings {
    /// Checks `relative_tolerance` and `damping` are finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ParameterError> {
        if !(self.relative_tolerance >= 0.0 && self.relative_tolerance.is_finite()) {
            return Err(ParameterError::OutOfRange {
                name: "relative_tolerance",
                expected: "finite and >= 0",
                found: self.relative_tolerance,
            });
        }
        if !(self.damping >= 0.0 && self.damping.is_finite()) {
            return Err(ParameterError::OutOfRange {
                name: "damping",
                expected: "finite and >= 0",
                found: self.damping,
            });
        }
        Ok(())
    }
}

/// SVD pseudoinverse workspace for one r×c shape, sized once and reused.
///
/// After [`factor`](Self::factor) it holds the thin SVD and the inverted kept singular values, so
/// `A⁺ b`, `(I − A⁺A) x` and the projector can be formed without the explicit matrix;
/// [`compute`](Self::compute) also writes the explicit c×r matrix A⁺.
pub struct Pinv {
    nrows: usize,
    ncols: usize,
    settings: PinvSettings,
    s: Diag<f64>,
    sigma: Vec<f64>,
    inv_sigma: Vec<f64>,
    u: Mat<f64>,
    v: Mat<f64>,
    coeff: Vec<f64>,
    matrix: Mat<f64>,
    rank: usize,
    mem: MemBuffer,
}

impl Pinv {
    /// Workspace for `nrows × ncols` matrices with the default settings (relative tolerance
    /// 1e-12, no damping).
    pub fn new(nrows: usize, ncols: usize) -> Self {
        let k = nrows.min(ncols);
        let req = svd::svd_scratch::<f64>(
            nrows,
            ncols,
            ComputeSvdVectors::Thin,
            ComputeSvdVectors::Thin,
            Par::Seq,
            Default::default(),
        );
        Self {
            nrows,
            ncols,
            settings: PinvSettings::default(),
            s: Diag::zeros(k),
            sigma: vec![0.0; k],
            inv_sigma: vec![0.0; k],
            u: Mat::zeros(nrows, k),
            v: Mat::zeros(ncols, k),
            coeff: vec![0.0; k],
            matrix: Mat::zeros(ncols, nrows),
            rank: 0,
            mem: MemBuffer::new(req),
        }
    }

    /// Workspace with the given settings; fails if they are invalid.
    pub fn with_settings(
        nrows: usize,
        ncols: usize,
        settings: PinvSettings,
    ) -> Result<Self, ParameterError> {
        settings.validate()?;
        let mut p = Self::new(nrows, ncols);
        p.settings = settings;
        Ok(p)
    }

    /// Replaces the settings (takes effect at the next [`factor`](Self::factor)).
    pub fn set_settings(&mut self, settings: PinvSettings) -> Result<(), ParameterError> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// The current settings.
    pub fn settings(&self) -> PinvSettings {
        self.settings
    }

    /// Rows r of the matrices this workspace takes.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Columns c of the matrices this workspace takes.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Thin SVD of `a` (r×c, finite) and the inverted kept singular values; returns the rank
    /// found, `#{σᵢ > relative_tolerance · σ₁}`. Does not form the explicit matrix.
    pub fn factor(&mut self, a: MatRef<'_, f64>) -> Result<usize, ResolveError> {
        check_matrix("matrix", a, self.nrows, self.ncols)?;
        self.factor_unchecked(a, "matrix")
    }

    /// [`factor`](Self::factor) for callers that already checked shape and finiteness.
    pub(crate) fn factor_unchecked(
        &mut self,
        a: MatRef<'_, f64>,
        name: &'static str,
    ) -> Result<usize, ResolveError> {
        let k = self.sigma.len();
        self.rank = 0;
        if k == 0 {
            return Ok(0);
        }
        if self.nrows.max(self.ncols) <= jacobi::MAX_JACOBI_DIM {
            // small: one-sided Jacobi, several times faster than the general SVD here
            let converged = jacobi::svd(a, &mut self.sigma, self.u.as_mut(), self.v.as_mut());
            if !converged {
                return Err(ResolveError::SvdNoConvergence { matrix: name });
            }
        } else {
            let stack = MemStack::new(&mut self.mem);
            svd::svd(
                a,
                self.s.as_mut(),
                Some(self.u.as_mut()),
                Some(self.v.as_mut()),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|_| ResolveError::SvdNoConvergence { matrix: name })?;
            let s = self.s.column_vector();
            for j in 0..k {
                self.sigma[j] = s[j];
            }
        }
        // singular values come sorted non-increasing: the kept ones are a prefix
        let cutoff = self.settings.relative_tolerance * self.sigma[0];
        let lambda2 = self.settings.damping * self.settings.damping;
        for j in 0..k {
            let sj = self.sigma[j];
            if sj > cutoff && sj > 0.0 {
                self.inv_sigma[j] = sj / (sj * sj + lambda2);
                self.rank += 1;
            } else {
                self.inv_sigma[j] = 0.0;
            }
        }
        Ok(self.rank)
    }

    /// [`factor`](Self::factor), then writes the explicit c×r matrix A⁺ (read it with
    /// [`matrix`](Self::matrix)); returns the rank found.
    pub fn compute(&mut self, a: MatRef<'_, f64>) -> Result<usize, ResolveError> {
        self.factor(a)?;
        self.form_matrix();
        Ok(self.rank)
    }

    /// Writes A⁺ = V_ρ Σ_ρ⁻¹ U_ρᵀ from the last factorisation into the explicit matrix.
    pub fn form_matrix(&mut self) {
        for i in 0..self.nrows {
            for l in 0..self.ncols {
                let mut acc = 0.0;
                for j in 0..self.rank {
                    acc += self.v[(l, j)] * self.inv_sigma[j] * self.u[(i, j)];
                }
                self.matrix[(l, i)] = acc;
            }
        }
    }

    /// The explicit pseudoinverse (c×r) written by the last [`compute`](Self::compute) or
    /// [`form_matrix`](Self::form_matrix).
    pub fn matrix(&self) -> MatRef<'_, f64> {
        self.matrix.as_ref()
    }

    /// Rank found by the last factorisation.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The right singular vectors of the kept singular values (c × rank, orthonormal columns):
    /// an orthonormal basis of the row space of A at the rank found.
    pub fn kept_right_singular_vectors(&self) -> MatRef<'_, f64> {
        self.v.as_ref().subcols(0, self.rank)
    }

    /// The left singular vectors of the kept singular values (r × rank, orthonormal columns).
    pub fn kept_left_singular_vectors(&self) -> MatRef<'_, f64> {
        self.u.as_ref().subcols(0, self.rank)
    }

    /// Singular values of the last factorisation, non-increasing (length min(r, c)).
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma
    }

    /// `x = A⁺ b` from the factors (b has length r, x length c); O(rank·(r + c)).
    pub fn apply(&mut self, b: &[f64], x: &mut [f64]) {
        debug_assert_eq!(b.len(), self.nrows);
        debug_assert_eq!(x.len(), self.ncols);
        // coefficients in the left singular basis, scaled by the inverted singular values
        for j in 0..self.rank {
            self.coeff[j] = dot(column(&self.u, j), b) * self.inv_sigma[j];
        }
        combine(&self.v, &self.coeff[..self.rank], x, false);
    }

    /// Whether the null space of A is empty at the rank found (rank = c, so `I − A⁺A = 0`).
    pub fn null_space_is_empty(&self) -> bool {
        self.rank == self.ncols
    }

    /// `x ← (I − V_ρV_ρᵀ) x`: projects a length-c vector onto the null space of A at the rank
    /// found. This is `I − A⁺A` of the undamped pseudoinverse; damping does not change it.
    /// When the null space is empty (rank = c) the result is exactly zero, not the round-off of
    /// `x − V Vᵀ x`.
    pub fn project_null_in_place(&mut self, x: &mut [f64]) {
        debug_assert_eq!(x.len(), self.ncols);
        if self.null_space_is_empty() {
            x.fill(0.0);
            return;
        }
        for j in 0..self.rank {
            self.coeff[j] = dot(column(&self.v, j), x);
        }
        combine(&self.v, &self.coeff[..self.rank], x, true);
    }

    /// Writes the c×c null-space projector `P = I − V_ρV_ρᵀ` (= I − A⁺A, exactly symmetric)
    /// into `p`; exactly zero when the null space is empty (rank = c).
    pub fn null_projector_into(&self, mut p: MatMut<'_, f64>) {
        debug_assert_eq!((p.nrows(), p.ncols()), (self.ncols, self.ncols));
        if self.null_space_is_empty() {
            p.fill(0.0);
            return;
        }
        for c in 0..self.ncols {
            for l in c..self.ncols {
                let mut acc = 0.0;
                for j in 0..self.rank {
                    acc += self.v[(l, j)] * self.v[(c, j)];
                }
                let delta = if l == c { 1.0 } else { 0.0 };
                p[(l, c)] = delta - acc;
                p[(c, l)] = delta - acc;
            }
        }
    }
}

/// Column j of a faer matrix as a slice (faer stores columns contiguously).
#[inline]
fn column(m: &Mat<f64>, j: usize) -> &[f64] {
    m.col(j)
        .try_as_col_major()
        .expect("faer columns are contiguous")
        .as_slice()
}

#[inline]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).fold(0.0, |acc, (a, b)| acc + a * b)
}

/// `x = Σⱼ coeff[j]·m[:, j]`, or `x −= …` when `subtract`; each entry summed over j in order.
#[inline]
fn combine(m: &Mat<f64>, coeff: &[f64], x: &mut [f64], subtract: bool) {
    let rows = x.len();
    let mut acc = [0.0f64; jacobi::MAX_JACOBI_DIM];
    if rows <= acc.len() {
        let acc = &mut acc[..rows];
        for (j, cj) in coeff.iter().enumerate() {
            for (a, mj) in acc.iter_mut().zip(column(m, j)) {
                *a += mj * cj;
            }
        }
        for (xl, a) in x.iter_mut().zip(acc.iter()) {
            *xl = if subtract { *xl - a } else { *a };
        }
    } else {
        for (l, xl) in x.iter_mut().enumerate() {
            let mut a = 0.0;
            for (j, cj) in coeff.iter().enumerate() {
                a += m[(l, j)] * cj;
            }
            *xl = if subtract { *xl - a } else { a };
        }
    }
}
