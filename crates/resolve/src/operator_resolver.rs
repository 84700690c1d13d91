//! Redundancy resolution through an [`InertiaOperator`]: the strategies whose θ̈ needs only
//! `M⁻¹x` and `Mx` for a few vectors, never an n×n matrix. With the articulated-body operator
//! every step below is O(n) or O(m²n); with [`crate::DenseInertia`] it reproduces
//! [`crate::Resolver`] (the same formulas, the same SVD of J).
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
//! Hollerbach–Suh and damped null-space invert `M(I − J⁺J)` (n×n, rank n − m) in its cheapest
//! exact form: `[M(I − J⁺J)]⁺ = Z(MZ)⁺`, Z an orthonormal basis of null J, a least-squares
//! problem in n − m unknowns (n − m products for MZ, a Householder QR of the n×(n − m) MZ:
//! O(n(n − m)²), cubic but without the n×n SVD, and without its rank decision on m round-off
//! singular values). `damped-torque` weights by `W = (1 − β)I + βMᵀM`: `J_W⁺ = W⁻¹V H⁻¹Σ⁻¹Uᵀ`
//! from the SVD of J and the ρ×ρ `H = VᵀW⁻¹V`, with ρ solves `W⁻¹x` that the operator provides
//! ([`InertiaOperator::solve_damped_weight_in_place`]; O(n) each with the complex-shifted
//! articulated factorisation, `rbd_core::ShiftedSolver`). [`OperatorResolver::supports`] and
//! [`OperatorResolver::is_linear`] say which strategy is O(n), and `docs/methods.md` gives the
//! costs. Allocates nothing after [`OperatorResolver::new`] (which sizes the n×n workspace of
//! the least-squares form once).

use faer::{Mat, MatRef};
use rbd_dense::cholesky;
use rbd_dense::products::{dot, norm};
use rbd_dense::qr::HouseholderQr;

use crate::error::{ParameterError, ResolveError, check_matrix, check_vector};
use crate::operator::InertiaOperator;
use crate::pinv::{Pinv, PinvSettings};
use crate::resolver::{Diagnostics, signed_index};
use crate::strategy::{NormFallback, Strategy};
use crate::switching::{Hysteresis, add_weighted, switching_weight};

/// The quantities of one instant without the inertia matrix (sizes n joints, m task rows); the
/// inertia comes as an [`InertiaOperator`] factored at the same configuration.
#[derive(Clone, Copy, Debug)]
pub struct OperatorInputs<'a> {
    /// N = C(q, q̇)q̇ + g(q), length n (N·m / N).
    pub nonlinear: &'a [f64],
    /// J, m×n task Jacobian.
    pub jacobian: MatRef<'a, f64>,
    /// Task bias J̇q̇, length m (m/s², rad/s²).
    pub bias: &'a [f64],
    /// Commanded task acceleration ẍ_cmd, length m.
    pub task_acceleration: &'a [f64],
    /// Joint velocities q̇, length n (rad/s, m/s).
    pub velocity: &'a [f64],
}

/// Workspace for resolving an m-row task on an n-joint arm through an [`InertiaOperator`];
/// holds no n×n buffer. Sized once by [`OperatorResolver::new`].
///
/// Allocation contract: [`resolve`](Self::resolve) and [`torque`](Self::torque) allocate
/// nothing (as far as the operator does not).
pub struct OperatorResolver {
    m: usize,
    n: usize,
    jpinv: Pinv,
    weighted: InertiaWeightedPinv,
    damped: DampedWeightedPinv,
    null_space: NullSpaceLeastSquares,
    r: Vec<f64>,
    rhs_m: Vec<f64>,
    minv_n: Vec<f64>,
    qdd_m: Vec<f64>,
    qdd_h: Vec<f64>,
    qd_h: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    rhs_n: Vec<f64>,
    qdd_h_scratch: Vec<f64>,
    hysteresis: Hysteresis,
    homogeneous_weight: f64,
}

impl OperatorResolver {
    /// Workspace for an m×n Jacobian, default pseudoinverse settings (relative tolerance
    /// [`crate::DEFAULT_RELATIVE_TOLERANCE`], no damping).
    pub fn new(m: usize, n: usize) -> Self {
        Self {
            m,
            n,
            jpinv: Pinv::new(m, n),
            weighted: InertiaWeightedPinv::new(m, n),
            damped: DampedWeightedPinv::new(m, n),
            null_space: NullSpaceLeastSquares::new(m, n),
            r: vec![0.0; m],
            rhs_m: vec![0.0; m],
            minv_n: vec![0.0; n],
            qdd_m: vec![0.0; n],
            qdd_h: vec![0.0; n],
            qd_h: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            rhs_n: vec![0.0; n],
            qdd_h_scratch: vec![0.0; n],
            hysteresis: Hysteresis::new(),
            homogeneous_weight: 0.0,
        }
    }

    /// Workspace with explicit settings, as [`crate::Resolver::with_settings`]: the damping λ
    /// applies to J⁺ in `J⁺r` only, the tolerance to every SVD.
    pub fn with_settings(
        m: usize,
        n: usize,
        settings: PinvSettings,
    ) -> Result<Self, ParameterError> {
        settings.validate()?;
        let mut s = Self::new(m, n);
        s.jpinv.set_settings(settings)?;
        s.weighted.pinv.set_settings(PinvSettings {
            damping: 0.0,
            ..settings
        })?;
        Ok(s)
    }

    /// Whether `strategy` has an operator form (resolves here): every strategy. (Kept for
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

    /// Task rows m.
    pub fn task_dim(&self) -> usize {
        self.m
    }

    /// Joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The pseudoinverse workspace of J from the last call.
    pub fn jacobian_pinv(&self) -> &Pinv {
        &self.jpinv
    }

    /// θ̈ (n, rad/s²) of the last successful [`resolve`](Self::resolve).
    pub fn acceleration(&self) -> &[f64] {
        &self.qdd
    }

    /// Minimum-norm part `θ̈_m = J⁺ r` (Eq. 18) of the last call, n.
    pub fn minimum_norm_acceleration(&self) -> &[f64] {
        &self.qdd_m
    }

    /// Homogeneous part `θ̈_h = −(I − J⁺J)M⁻¹N` (Eq. 19) of the last call, n.
    pub fn homogeneous_acceleration(&self) -> &[f64] {
        &self.qdd_h
    }

    /// Homogeneous velocity `θ̇_h = (I − J⁺J)q̇` (Eq. 21) of the last call, n.
    pub fn homogeneous_velocity(&self) -> &[f64] {
        &self.qd_h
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
        if !Self::supports(strategy) {
            return Err(ResolveError::NeedsInertiaMatrix {
                strategy: strategy.name(),
            });
        }
        let (m, n) = (self.m, self.n);
        check_operator(inertia, n)?;
        check_vector("nonlinear", inputs.nonlinear, n)?;
        check_matrix("jacobian", inputs.jacobian, m, n)?;
        check_vector("bias", inputs.bias, m)?;
        check_vector("task_acceleration", inputs.task_acceleration, m)?;
        check_vector("velocity", inputs.velocity, n)?;
        let jac = inputs.jacobian;

        // r = ẍ_cmd − J̇q̇
        for ((r, x), b) in self
            .r
            .iter_mut()
            .zip(inputs.task_acceleration)
            .zip(inputs.bias)
        {
            *r = x - b;
        }
        // J = UΣVᵀ, rank; M⁻¹N by one solve
        let rank = self.jpinv.factor_unchecked(jac, "jacobian")?;
        self.minv_n.copy_from_slice(inputs.nonlinear);
        inertia.solve_in_place(&mut self.minv_n);
        // Eq. 18: θ̈_m = J⁺ r
        self.jpinv.apply(&self.r, &mut self.qdd_m);
        // Eq. 19: θ̈_h = −P M⁻¹N;  Eq. 21: θ̇_h = P q̇;  Eq. 16: θ̇_h·θ̈_h — P applied, never formed
        for (h, x) in self.qdd_h.iter_mut().zip(&self.minv_n) {
            *h = -x;
        }
        self.jpinv.project_null_in_place(&mut self.qdd_h);
        self.qd_h.copy_from_slice(inputs.velocity);
        self.jpinv.project_null_in_place(&mut self.qd_h);
        let stability_index = signed_index(
            dot(&self.qd_h, &self.qdd_h),
            n,
            norm(inputs.velocity) * norm(&self.minv_n),
        );

        if self.jpinv.null_space_is_empty() {
            // no redundancy: J⁺r for every strategy, as in the dense resolver
            self.qdd.copy_from_slice(&self.qdd_m);
            self.homogeneous_weight = 0.0;
            let diagnostics = Diagnostics {
                stability_index,
                homogeneous_applied: false,
                acceleration_norm: norm(&self.qdd),
                rank,
                inner_rank: None,
            };
            return Ok((&self.qdd, diagnostics));
        }

        let mut inner_rank = None;
        let applied = match strategy {
            Strategy::MinimumNorm => {
                self.qdd.copy_from_slice(&self.qdd_m);
                false
            }
            Strategy::UnweightedNullSpace => {
                self.add_homogeneous();
                true
            }
            Strategy::StabilitySwitching
            | Strategy::HysteresisSwitching { .. }
            | Strategy::BlendedSwitching { .. } => {
                let w = switching_weight(
                    strategy,
                    stability_index,
                    &self.qd_h,
                    &self.qdd_h,
                    &mut self.hysteresis,
                )
                .expect("a switching strategy");
                add_weighted(&mut self.qdd, &self.qdd_m, &self.qdd_h, w);
                self.homogeneous_weight = w;
                w > 0.0
            }
            Strategy::InertiaWeighted => {
                inner_rank = Some(self.inertia_weighted(inertia, jac)?);
                true
            }
            Strategy::NormSwitching { alpha, fallback } => {
                inner_rank = Some(self.inertia_weighted(inertia, jac)?);
                if norm(&self.qdd) < alpha {
                    true
                } else {
                    match fallback {
                        // J_B⁺ r = M⁻¹A⁺r: A is still factored
                        NormFallback::WeightedParticular => {
                            self.weighted.apply(inertia, &self.r, &mut self.qdd)
                        }
                        NormFallback::Pseudoinverse => self.qdd.copy_from_slice(&self.qdd_m),
                    }
                    false
                }
            }
            Strategy::HollerbachSuh => {
                inner_rank = Some(self.null_space_correction(inertia, inputs.nonlinear, 1.0)?);
                true
            }
            Strategy::DampedNullSpace { gamma } => {
                inner_rank = Some(self.null_space_correction(inertia, inputs.nonlinear, gamma)?);
                gamma > 0.0
            }
            Strategy::DampedTorque { beta } => {
                inner_rank = Some(self.damped_torque(inertia, jac, beta)?);
                beta > 0.0
            }
        };
        if !matches!(
            strategy,
            Strategy::StabilitySwitching
                | Strategy::HysteresisSwitching { .. }
                | Strategy::BlendedSwitching { .. }
        ) {
            self.homogeneous_weight = if applied { 1.0 } else { 0.0 };
        }
        let diagnostics = Diagnostics {
            stability_index,
            homogeneous_applied: applied,
            acceleration_norm: norm(&self.qdd),
            rank,
            inner_rank,
        };
        Ok((&self.qdd, diagnostics))
    }

    /// The factor on `θ̈_h` of the last call, as [`crate::Resolver::homogeneous_weight`].
    pub fn homogeneous_weight(&self) -> f64 {
        self.homogeneous_weight
    }

    /// The SVD of J and θ̈ of the last call, for the secondary objectives
    /// ([`crate::null_space`]).
    pub(crate) fn null_space_parts(&mut self) -> (&mut Pinv, &mut [f64]) {
        (&mut self.jpinv, &mut self.qdd)
    }

    /// Forgets the memory of `hysteresis-switching`, as [`crate::Resolver::reset_switching`].
    pub fn reset_switching(&mut self) {
        self.hysteresis.reset();
    }

    /// τ = M θ̈ + N (Eq. 3) for the θ̈ of the last [`resolve`](Self::resolve), through one
    /// product with `inertia` (the operator of that call); n, N·m / N.
    pub fn torque(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        nonlinear: &[f64],
    ) -> Result<&[f64], ResolveError> {
        check_operator(inertia, self.n)?;
        check_vector("nonlinear", nonlinear, self.n)?;
        inertia.apply(&self.qdd, &mut self.tau);
        for (t, b) in self.tau.iter_mut().zip(nonlinear) {
            *t += b;
        }
        Ok(&self.tau)
    }

    /// θ̈ = θ̈_m + θ̈_h.
    fn add_homogeneous(&mut self) {
        for ((q, a), b) in self.qdd.iter_mut().zip(&self.qdd_m).zip(&self.qdd_h) {
            *q = a + b;
        }
    }

    /// Eq. 7 / 15: θ̈ = θ̈_m − γ[M(I − J⁺J)]⁺ τ̃, τ̃ = Mθ̈_m + N (Eq. 4), as `Z(MZ)⁺τ̃`; returns
    /// the rank of `M(I − J⁺J)`, n − rank J.
    fn null_space_correction(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        nonlinear: &[f64],
        gamma: f64,
    ) -> Result<usize, ResolveError> {
        let basis = self.jpinv.kept_right_singular_vectors();
        let tau_tilde = &mut self.rhs_n;
        inertia.apply(&self.qdd_m, tau_tilde);
        for (t, b) in tau_tilde.iter_mut().zip(nonlinear) {
            *t += b;
        }
        let correction = &mut self.qdd_h_scratch;
        let k = self
            .null_space
            .solve(inertia, basis, tau_tilde, correction)?;
        for ((q, a), c) in self.qdd.iter_mut().zip(&self.qdd_m).zip(correction.iter()) {
            *q = a - gamma * c;
        }
        Ok(k)
    }

    /// Eq. 12–14: θ̈ = J_W⁺(r + βJM⁻¹N) − βM⁻¹N (= J_W⁺r − β(I − J_W⁺J)M⁻¹N),
    /// `W = (1 − β)I + βMᵀM`; returns the rank of J used.
    fn damped_torque(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        jac: MatRef<'_, f64>,
        beta: f64,
    ) -> Result<usize, ResolveError> {
        inertia.factor_damped_weight(beta)?;
        for (i, out) in self.rhs_m.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (l, h) in self.minv_n.iter().enumerate() {
                acc += jac[(i, l)] * h;
            }
            *out = self.r[i] + beta * acc;
        }
        let rank = self
            .damped
            .apply(inertia, &self.jpinv, &self.rhs_m, &mut self.qdd)?;
        for (q, h) in self.qdd.iter_mut().zip(&self.minv_n) {
            *q -= beta * h;
        }
        Ok(rank)
    }

    /// Eq. 9: θ̈ = J_B⁺(r + J M⁻¹N) − M⁻¹N (= J_B⁺r − (I − J_B⁺J)M⁻¹N), `B = MᵀM`; returns
    /// the rank of `A = J M⁻¹` found.
    fn inertia_weighted(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        jac: MatRef<'_, f64>,
    ) -> Result<usize, ResolveError> {
        let full = self.jpinv.rank() == self.m;
        let rank = self.weighted.factor(inertia, jac, full)?;
        for (i, out) in self.rhs_m.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (l, h) in self.minv_n.iter().enumerate() {
                acc += jac[(i, l)] * h;
            }
            *out = self.r[i] + acc;
        }
        self.weighted.apply(inertia, &self.rhs_m, &mut self.qdd);
        for (q, h) in self.qdd.iter_mut().zip(&self.minv_n) {
            *q -= h;
        }
        Ok(rank)
    }
}

/// `J_B⁺ = B⁻¹Jᵀ(JB⁻¹Jᵀ)⁻¹` with `B = MᵀM` through the operator: `B = FᵀF` with F = M, so
/// `J_B⁺ = M⁻¹A⁺` with `A = J M⁻¹` (as [`crate::WeightedPinv`] with
/// [`crate::Weight::InertiaSquared`], whose Cholesky solves become operator solves).
struct InertiaWeightedPinv {
    /// `Aᵀ = M⁻¹Jᵀ` (M symmetric), n×m: one solve per task row.
    at: Mat<f64>,
    /// Householder QR of `Aᵀ` when J has full row rank: `A⁺ = Q R⁻ᵀ`.
    qr: HouseholderQr,
    /// SVD of A otherwise (or when a QR pivot is exactly zero).
    pinv: Pinv,
    use_qr: bool,
}

impl InertiaWeightedPinv {
    fn new(m: usize, n: usize) -> Self {
        Self {
            at: Mat::zeros(n, m),
            qr: HouseholderQr::new(n, m),
            pinv: Pinv::new(m, n),
            use_qr: false,
        }
    }

    /// Forms `Aᵀ = M⁻¹Jᵀ` and factors it; returns rank(A). `full_rank`: J is known to have
    /// full row rank, so the QR is tried first.
    fn factor(
        &mut self,
        inertia: &mut dyn InertiaOperator,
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
    fn apply(&mut self, inertia: &mut dyn InertiaOperator, b: &[f64], x: &mut [f64]) {
        if self.use_qr {
            self.qr.solve_transpose_min_norm(b, x);
        } else {
            self.pinv.apply(b, x);
        }
        inertia.solve_in_place(x);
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

    /// `x = J_W⁺ b` with J factored in `jpinv` and W factored in `inertia`; returns ρ.
    fn apply(
        &mut self,
        inertia: &mut dyn InertiaOperator,
        jpinv: &Pinv,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<usize, ResolveError> {
        let (u, v) = (
            jpinv.kept_left_singular_vectors(),
            jpinv.kept_right_singular_vectors(),
        );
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
        Ok(rank)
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
    fn solve(
        &mut self,
        inertia: &mut dyn InertiaOperator,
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
