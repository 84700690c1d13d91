//! The operator path: [`OperatorResolver`] resolves through an [`InertiaOperator`] the caller
//! factored at the instant's configuration — the strategies of `resolution.rs` need only
//! `M⁻¹x` and `Mx` for a few vectors, never an n×n matrix. With the articulated-body operator
//! every step below is O(n) or O(m²n); with [`crate::DenseInertia`] it runs the same formulas
//! as [`crate::Resolver`] on the same SVD of J, but for the two forms below.
//!
//! Per call, whatever the strategy (n joints, m task rows):
//!
//! | step | operation | cost |
//! |---|---|---|
//! | J = UΣVᵀ, J⁺ | SVD of the m×n Jacobian | O(m²n) |
//! | `M⁻¹N` | one solve | O(n) recursive |
//! | `θ̈_m = J⁺r` | from the factors | O(mn) |
//! | `θ̈_h = −(I − J⁺J)M⁻¹N`, `θ̇_h = (I − J⁺J)q̇` | `x − V(Vᵀx)`, V the n×rank right singular vectors | O(mn) |
//!
//! and for the weighted strategies (`inertia-weighted`, `norm-switching`) with `B = MᵀM`:
//! `Aᵀ = M⁻¹Jᵀ` (m solves), `A⁺` by a Householder QR of the n×m `Aᵀ` (O(m²n); the SVD of A
//! when J is rank-deficient) and `J_B⁺b = M⁻¹A⁺b` (one more solve). `τ = Mθ̈ + N` is one
//! product ([`OperatorResolver::torque`]).
//!
//! The operator forms (the hooks of `resolution.rs`): Hollerbach–Suh and damped null-space
//! invert `M(I − J⁺J)` (n×n, rank n − m) in its cheapest
//! exact form: `[M(I − J⁺J)]⁺ = Z(MZ)⁺`, Z an orthonormal basis of null J, a least-squares
//! problem in n − m unknowns (n − m products for MZ, a Householder QR of the n×(n − m) MZ:
//! O(n(n − m)²), cubic but without the n×n SVD, and without its rank decision on m round-off
//! singular values). `damped-torque` weights by `W = (1 − β)I + βMᵀM`: `J_W⁺ = W⁻¹V H⁻¹Σ⁻¹Uᵀ`
//! from the SVD of J and the ρ×ρ `H = VᵀW⁻¹V`, with ρ solves `W⁻¹x` that the operator provides
//! ([`InertiaOperator::solve_damped_weight_in_place`]; O(n) each with the complex-shifted
//! articulated factorisation, `rbd_core::ShiftedSolver`). [`OperatorResolver::supports`] and
//! [`OperatorResolver::is_linear`] say which strategy is O(n), and `docs/methods.md` gives the
//! costs. Allocates nothing after [`Resolution::new`] (which sizes the n×n workspace of
//! the least-squares form once).

use faer::{Mat, MatRef};
use rbd_dense::cholesky;
use rbd_dense::qr::HouseholderQr;

use crate::error::{ParameterError, ResolveError, check_vector};
use crate::operator::InertiaOperator;
use crate::pinv::{Pinv, PinvSettings};
use crate::resolution::{Diagnostics, Forms, OperatorInputs, Path, Resolution};
use crate::strategy::Strategy;

/// Resolution through an [`InertiaOperator`]; holds no n×n buffer but the least-squares
/// form's. Sized once by [`Resolution::new`].
pub type OperatorResolver = Resolution<OperatorPath>;

/// The operator path's workspace: the least-squares form of `[M(I − J⁺J)]⁺` and damped
/// torque's `J_W⁺` from weight solves.
pub struct OperatorPath {
    null_space: NullSpaceLeastSquares,
    damped: DampedWeightedPinv,
}

impl Path for OperatorPath {
    fn new(m: usize, n: usize) -> Self {
        Self {
            null_space: NullSpaceLeastSquares::new(m, n),
            damped: DampedWeightedPinv::new(m, n),
        }
    }

    /// Nothing to set: neither form has a rank tolerance.
    fn set_settings(&mut self, _: PinvSettings) -> Result<(), ParameterError> {
        Ok(())
    }
}

impl<I: InertiaOperator + ?Sized> Forms<I> for OperatorPath {
    /// `x = Z(MZ)⁺ b`; the rank is n − rank J.
    fn null_space_inverse(
        &mut self,
        inertia: &mut I,
        jpinv: &Pinv,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<usize, ResolveError> {
        self.null_space
            .solve(inertia, jpinv.kept_right_singular_vectors(), b, x)
    }

    /// W factored by the operator, then `H = VᵀW⁻¹V`; the rank is rank J.
    fn factor_damped_torque(
        &mut self,
        inertia: &mut I,
        jpinv: &Pinv,
        _: MatRef<'_, f64>,
        beta: f64,
    ) -> Result<usize, ResolveError> {
        inertia.factor_damped_weight(beta)?;
        self.damped.factor(inertia, jpinv)
    }

    fn apply_damped_torque(&mut self, _: &mut I, jpinv: &Pinv, b: &[f64], x: &mut [f64]) {
        self.damped.apply(jpinv, b, x);
    }
}

impl OperatorResolver {
    /// Whether `strategy` has an operator form (resolves here): every strategy but the torque
    /// QPs, which the controller solves on a dense M. (Kept for
    /// callers that choose a path per strategy; an operator may still refuse damped torque
    /// when it has no solve with its weight, see [`InertiaOperator::factor_damped_weight`].)
    pub fn supports(strategy: Strategy) -> bool {
        match strategy {
            Strategy::MinimumNorm
            | Strategy::UnweightedNullSpace
            | Strategy::StabilitySwitching
            | Strategy::HysteresisSwitching { .. }
            | Strategy::BlendedSwitching { .. }
            | Strategy::InertiaWeighted
            | Strategy::NormSwitching { .. }
            | Strategy::HollerbachSuh
            | Strategy::DampedNullSpace { .. }
            | Strategy::DampedTorque { .. } => true,
            Strategy::StabilityQp | Strategy::TsidQp { .. } => false,
        }
    }

    /// Whether the operator form of `strategy` is O(n) with the articulated-body operator
    /// (every strategy but Hollerbach–Suh and damped null-space, whose least-squares problem in
    /// the null space of J is O(n(n − m)²)).
    pub fn is_linear(strategy: Strategy) -> bool {
        !matches!(
            strategy,
            Strategy::HollerbachSuh | Strategy::DampedNullSpace { .. }
        )
    }

    /// Resolves one instant with `inertia` factored at the instant's configuration: returns θ̈
    /// (n, rad/s²) and the same [`Diagnostics`] as [`crate::Resolver::resolve`]. Checks the
    /// strategy (parameters, and that [`supports`](Self::supports) it), sizes and finiteness
    /// first; allocates nothing.
    pub fn resolve(
        &mut self,
        strategy: Strategy,
        inputs: &OperatorInputs<'_>,
        inertia: &mut dyn InertiaOperator,
    ) -> Result<(&[f64], Diagnostics), ResolveError> {
        strategy.validate()?;
        if strategy.is_torque_qp() {
            return Err(ResolveError::NeedsController {
                strategy: strategy.name(),
            });
        }
        if !Self::supports(strategy) {
            return Err(ResolveError::NeedsInertiaMatrix {
                strategy: strategy.name(),
            });
        }
        check_operator(inertia, self.dof())?;
        self.work.check(inputs)?;
        self.work.resolve(strategy, inputs, inertia, &mut self.path)
    }

    /// τ = M θ̈ + N (Eq. 3) for the θ̈ of the last [`resolve`](Self::resolve), through one
    /// product with `inertia` (the operator of that call); n, N·m / N.
    pub fn torque(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        nonlinear: &[f64],
    ) -> Result<&[f64], ResolveError> {
        check_operator(inertia, self.dof())?;
        check_vector("nonlinear", nonlinear, self.dof())?;
        inertia.apply_add(&self.work.qdd, nonlinear, &mut self.work.tau);
        Ok(&self.work.tau)
    }
}

/// `J_W⁺ b` for an SPD weight W known only through solves `W⁻¹x`, from the SVD of J
/// (`J = UΣVᵀ` over the ρ kept singular values): `J_W⁺ = W⁻¹V H⁻¹ Σ⁻¹Uᵀ` with the ρ×ρ SPD
/// `H = VᵀW⁻¹V`. It is `F⁻¹(JF⁻¹)⁺` for any `W = FᵀF` (the dense resolver's form): `JF⁻¹ =
/// UΣ(VᵀF⁻¹)` with both factors of full rank ρ, so `(JF⁻¹)⁺ = F⁻ᵀV H⁻¹ Σ⁻¹Uᵀ`. Least squares
/// in the task first when J is rank-deficient, at the rank of J's SVD. ρ weight solves, O(ρ²n)
/// for H, a ρ×ρ Cholesky.
struct DampedWeightedPinv {
    /// `W⁻¹V`, n × ρ (capacity m columns).
    z: Mat<f64>,
    /// H, then its Cholesky factor (leading ρ×ρ blocks).
    h: Mat<f64>,
    h_chol: Mat<f64>,
    c: Vec<f64>,
}

impl DampedWeightedPinv {
    fn new(m: usize, n: usize) -> Self {
        let k = m.min(n);
        Self {
            z: Mat::zeros(n, k),
            h: Mat::zeros(k, k),
            h_chol: Mat::zeros(k, k),
            c: vec![0.0; k],
        }
    }

    /// `W⁻¹V` and the Cholesky factor of `H = VᵀW⁻¹V`, with J factored in `jpinv` and W in
    /// `inertia`; returns ρ.
    fn factor<I: InertiaOperator + ?Sized>(
        &mut self,
        inertia: &mut I,
        jpinv: &Pinv,
    ) -> Result<usize, ResolveError> {
        let v = jpinv.kept_right_singular_vectors();
        let rank = v.ncols();
        for j in 0..rank {
            let col = self.z.col_as_slice_mut(j);
            for (l, x) in col.iter_mut().enumerate() {
                *x = v[(l, j)];
            }
            inertia.solve_damped_weight_in_place(col);
        }
        // lower triangle of H = Vᵀ W⁻¹ V
        for a in 0..rank {
            for c in a..rank {
                let mut acc = 0.0;
                for l in 0..v.nrows() {
                    acc += v[(l, c)] * self.z[(l, a)];
                }
                self.h[(c, a)] = acc;
            }
        }
        cholesky::factor(
            self.h.as_ref().submatrix(0, 0, rank, rank),
            &mut self.h_chol,
        )
        .map_err(|e| ResolveError::NotPositiveDefinite {
            matrix: "weight",
            column: e.column,
            pivot: e.pivot,
        })?;
        Ok(rank)
    }

    /// `x = J_W⁺ b` from the last [`factor`](Self::factor) (J factored in `jpinv`).
    fn apply(&mut self, jpinv: &Pinv, b: &[f64], x: &mut [f64]) {
        let u = jpinv.kept_left_singular_vectors();
        let rank = u.ncols();
        // c = Σ⁻¹Uᵀb (undamped: the weighted inverse never is), then y = H⁻¹c
        let sigma = jpinv.singular_values();
        let c = &mut self.c[..rank];
        for (j, cj) in c.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (i, bi) in b.iter().enumerate() {
                acc += u[(i, j)] * bi;
            }
            *cj = acc / sigma[j];
        }
        cholesky::solve_in_place(&self.h_chol, c);
        // x = W⁻¹V y
        x.fill(0.0);
        for (j, cj) in c.iter().enumerate() {
            for (xl, zl) in x.iter_mut().zip(self.z.col_as_slice(j)) {
                *xl += zl * cj;
            }
        }
    }
}

/// `[M(I − J⁺J)]⁺ b` in its cheapest exact form: with Z (n×k, k = n − rank J) an orthonormal
/// basis of null J, `M(I − J⁺J) = MZZᵀ` and `[MZZᵀ]⁺ = Z(MZ)⁺` (MZ has full column rank, M being
/// SPD), so the correction is `Z y` with y the least-squares solution of `MZ y ≈ b`, k unknowns.
/// Z comes from a Householder QR of the kept right singular vectors V of J (`Z = Q[:, rank..]`),
/// MZ from k operator products, y from a Householder QR of MZ. Costs O(n·rank²) + k products
/// (O(nk) with the articulated operator) + O(nk²) for the QR: cubic in n, but no n×n SVD, and
/// no rank decision on `M(I − J⁺J)` (whose m zero singular values come out as round-off).
struct NullSpaceLeastSquares {
    /// QR of V (n × rank).
    basis_qr: HouseholderQr,
    /// MZ, n×k (capacity n columns).
    mz: Mat<f64>,
    /// QR of MZ.
    ls_qr: HouseholderQr,
    z: Vec<f64>,
    b: Vec<f64>,
    y: Vec<f64>,
}

impl NullSpaceLeastSquares {
    fn new(m: usize, n: usize) -> Self {
        Self {
            basis_qr: HouseholderQr::new(n, m.min(n)),
            mz: Mat::zeros(n, n),
            ls_qr: HouseholderQr::new(n, n),
            z: vec![0.0; n],
            b: vec![0.0; n],
            y: vec![0.0; n],
        }
    }

    /// `x = Z(MZ)⁺ b` for the null space of the rows `basis` (n × rank, orthonormal columns)
    /// span; returns k = n − rank.
    fn solve<I: InertiaOperator + ?Sized>(
        &mut self,
        inertia: &mut I,
        basis: MatRef<'_, f64>,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<usize, ResolveError> {
        let (n, rank) = (basis.nrows(), basis.ncols());
        let k = n - rank;
        if !self.basis_qr.factor(basis) {
            return Err(ResolveError::RankDeficient {
                matrix: "right singular vectors of the jacobian",
            });
        }
        // column j of MZ = M (Q e_{rank+j})
        for j in 0..k {
            self.z.fill(0.0);
            self.z[rank + j] = 1.0;
            self.basis_qr.apply_q(&mut self.z);
            inertia.apply(&self.z, self.mz.col_as_slice_mut(j));
        }
        if !self.ls_qr.factor(self.mz.as_ref().subcols(0, k)) {
            return Err(ResolveError::RankDeficient {
                matrix: "inertia times a null-space basis of the jacobian",
            });
        }
        self.b.copy_from_slice(b);
        self.ls_qr
            .solve_least_squares(&mut self.b, &mut self.y[..k]);
        // x = Z y = Q [0; y]
        x[..rank].fill(0.0);
        x[rank..].copy_from_slice(&self.y[..k]);
        self.basis_qr.apply_q(x);
        Ok(k)
    }
}

/// Checks the operator has n joints.
fn check_operator(inertia: &dyn InertiaOperator, n: usize) -> Result<(), ResolveError> {
    let found = inertia.dof();
    if found != n {
        return Err(ResolveError::Shape {
            input: "inertia",
            expected_rows: n,
            expected_cols: n,
            found_rows: found,
            found_cols: found,
        });
    }
    Ok(())
}
