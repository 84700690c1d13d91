//! The resolution workspace: one [`Resolver`] per (m, n), every buffer owned, nothing allocated
//! per call.
//!
//! Every call computes, whatever the strategy: the SVD of J (rank, J⁺, the null-space projector
//! `P = I − J⁺J`), the Cholesky factor of M, `M⁻¹N`, `θ̈_m = J⁺ r` (Eq. 18),
//! `θ̈_h = −P M⁻¹N` (Eq. 19), `θ̇_h = P q̇` (Eq. 21) and the stability index `θ̇_h·θ̈_h` (Eq. 16),
//! so runs of different strategies report comparable diagnostics. Hollerbach–Suh and the damped
//! null-space method add the SVD of the n×n `M P`; the weighted methods add one Cholesky of the
//! weight and a Householder QR of the n×m `F⁻ᵀJᵀ` (or an m×n SVD when J is rank-deficient).
//!
//! **No redundancy.** When J has full column rank (rank J = n: a square task, m = n, or an
//! over-determined one) the null space is empty, `P = 0` exactly, and every strategy returns
//! `θ̈ = J⁺r` (the least-squares solution when m > n) with no homogeneous term and a stability
//! index of 0. Computing the strategies' formulas instead would invert round-off: `M(I − J⁺J)`
//! is then a matrix of ~1e-16, whose pseudoinverse relative to its own largest singular value
//! is of order 1e16.

use faer::{Mat, MatRef};
use rbd_dense::cholesky;
use rbd_dense::products::{dot, mul_add_into, norm};

use crate::error::{ParameterError, ResolveError, check_matrix, check_vector};
use crate::pinv::{Pinv, PinvSettings};
use crate::strategy::{NormFallback, Strategy};
use crate::switching::{Hysteresis, add_weighted, switching_weight};
use crate::weighted::{Weight, WeightedPinv};

/// The quantities of one instant (sizes n joints, m task rows). Borrowed, never copied.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    /// M, n×n joint-space inertia, symmetric positive definite (kg·m² / kg).
    pub inertia: MatRef<'a, f64>,
    /// N = C(q, q̇)q̇ + g(q), length n (N·m / N).
    pub nonlinear: &'a [f64],
    /// J, m×n task Jacobian.
    pub jacobian: MatRef<'a, f64>,
    /// Task bias J̇q̇, length m (m/s², rad/s²).
    pub bias: &'a [f64],
    /// Commanded task acceleration ẍ_cmd (ẍ_d + K_v ė + K_p e), length m.
    pub task_acceleration: &'a [f64],
    /// Joint velocities q̇ = θ̇, length n (rad/s, m/s).
    pub velocity: &'a [f64],
}

/// What a strategy did at one instant, comparable across strategies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnostics {
    /// Stability index `θ̇_h·θ̈_h` (Eq. 16) with `θ̇_h = P q̇` (Eq. 21) and the unweighted
    /// `θ̈_h = −P M⁻¹N` (Eq. 19), whatever the strategy; rad²/s³. Exactly 0 when it lies within
    /// round-off of zero (`64 n ε ‖q̇‖ ‖M⁻¹N‖`) and when the null space is empty.
    pub stability_index: f64,
    /// Whether a homogeneous (null-space) term is in the returned θ̈: always for
    /// Hollerbach–Suh, inertia-weighted and unweighted null-space; never for minimum-norm;
    /// per branch for the switching methods; β > 0 / γ > 0 for the damped ones — and never
    /// when the null space of J is empty (rank J = n), where every strategy returns `J⁺r`.
    pub homogeneous_applied: bool,
    /// Euclidean norm of the returned θ̈, rad/s².
    pub acceleration_norm: f64,
    /// Rank of J found by its SVD pseudoinverse (≤ m).
    pub rank: usize,
    /// Rank found by the strategy's second inverse, if it has one: `[M(I − J⁺J)]⁺` for
    /// Hollerbach–Suh and damped null-space (n − rank expected), `J_W⁺`/`J_B⁺` for the weighted
    /// methods (rank expected); `None` when the null space is empty and no second inverse is
    /// needed.
    pub inner_rank: Option<usize>,
}

/// Workspace for resolving an m-row task on an n-joint arm; sized once by [`Resolver::new`].
///
/// Allocation contract: [`resolve`](Self::resolve) and [`torque`](Self::torque) allocate
/// nothing (a counting-allocator test proves it for every strategy).
pub struct Resolver {
    m: usize,
    n: usize,
    jpinv: Pinv,
    mp_pinv: Pinv,
    weighted: WeightedPinv,
    chol: Mat<f64>,
    projector: Mat<f64>,
    mp: Mat<f64>,
    r: Vec<f64>,
    rhs_m: Vec<f64>,
    minv_n: Vec<f64>,
    qdd_m: Vec<f64>,
    qdd_h: Vec<f64>,
    qd_h: Vec<f64>,
    tau_tilde: Vec<f64>,
    tmp_n: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    hysteresis: Hysteresis,
    homogeneous_weight: f64,
}

impl Resolver {
    /// Workspace for an m×n Jacobian (m task rows, n joints), default pseudoinverse settings
    /// (relative tolerance [`crate::DEFAULT_RELATIVE_TOLERANCE`], no damping).
    pub fn new(m: usize, n: usize) -> Self {
        Self {
            m,
            n,
            jpinv: Pinv::new(m, n),
            mp_pinv: Pinv::new(n, n),
            weighted: WeightedPinv::new(m, n),
            chol: Mat::zeros(n, n),
            projector: Mat::zeros(n, n),
            mp: Mat::zeros(n, n),
            r: vec![0.0; m],
            rhs_m: vec![0.0; m],
            minv_n: vec![0.0; n],
            qdd_m: vec![0.0; n],
            qdd_h: vec![0.0; n],
            qd_h: vec![0.0; n],
            tau_tilde: vec![0.0; n],
            tmp_n: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            hysteresis: Hysteresis::new(),
            homogeneous_weight: 0.0,
        }
    }

    /// Workspace with explicit settings. The relative tolerance applies to every SVD (J,
    /// `M(I − J⁺J)`, the weighted fallback); the damping λ only to J⁺ in the particular
    /// solution `J⁺ r` (damped least squares), never to the null-space projector or to
    /// `[M(I − J⁺J)]⁺`.
    pub fn with_settings(
        m: usize,
        n: usize,
        settings: PinvSettings,
    ) -> Result<Self, ParameterError> {
        settings.validate()?;
        let mut s = Self::new(m, n);
        s.jpinv.set_settings(settings)?;
        let undamped = PinvSettings {
            damping: 0.0,
            ..settings
        };
        s.mp_pinv.set_settings(undamped)?;
        s.weighted.set_settings(undamped)?;
        Ok(s)
    }

    /// Task rows m.
    pub fn task_dim(&self) -> usize {
        self.m
    }

    /// Joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The pseudoinverse workspace of J from the last call (rank, singular values, projector).
    pub fn jacobian_pinv(&self) -> &Pinv {
        &self.jpinv
    }

    /// The workspace of `[M(I − J⁺J)]⁺` from the last Hollerbach–Suh / damped null-space call.
    pub fn null_space_pinv(&self) -> &Pinv {
        &self.mp_pinv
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

    /// The factor on `θ̈_h` of the last call for the stability-switching family
    /// (`stability-switching`, `hysteresis-switching`: 0 or 1; `blended-switching`: w in
    /// [0, 1]); for the other strategies 1 when a homogeneous term was applied, else 0.
    pub fn homogeneous_weight(&self) -> f64 {
        self.homogeneous_weight
    }

    /// The SVD of J and θ̈ of the last call, for the secondary objectives
    /// ([`crate::null_space`]).
    pub(crate) fn null_space_parts(&mut self) -> (&mut Pinv, &mut [f64]) {
        (&mut self.jpinv, &mut self.qdd)
    }

    /// Forgets the memory of `hysteresis-switching` (its branch and dwell counter), as a new
    /// run needs; the next call decides by Eq. 20. The other strategies keep no memory.
    pub fn reset_switching(&mut self) {
        self.hysteresis.reset();
    }

    /// Resolves one instant: returns θ̈ (n, rad/s²) and the diagnostics. Checks sizes, finiteness
    /// and the strategy's parameters first; allocates nothing.
    pub fn resolve(
        &mut self,
        strategy: Strategy,
        inputs: &Inputs<'_>,
    ) -> Result<(&[f64], Diagnostics), ResolveError> {
        strategy.validate()?;
        let (m, n) = (self.m, self.n);
        check_matrix("inertia", inputs.inertia, n, n)?;
        check_vector("nonlinear", inputs.nonlinear, n)?;
        check_matrix("jacobian", inputs.jacobian, m, n)?;
        check_vector("bias", inputs.bias, m)?;
        check_vector("task_acceleration", inputs.task_acceleration, m)?;
        check_vector("velocity", inputs.velocity, n)?;
        let (mm, nl, jac) = (inputs.inertia, inputs.nonlinear, inputs.jacobian);

        // r = ẍ_cmd − J̇q̇
        for ((r, x), b) in self
            .r
            .iter_mut()
            .zip(inputs.task_acceleration)
            .zip(inputs.bias)
        {
            *r = x - b;
        }
        // J = UΣVᵀ, rank; M = LLᵀ; M⁻¹N
        let rank = self.jpinv.factor_unchecked(jac, "jacobian")?;
        cholesky::factor(mm, &mut self.chol).map_err(|e| ResolveError::NotPositiveDefinite {
            matrix: "inertia",
            column: e.column,
            pivot: e.pivot,
        })?;
        self.minv_n.copy_from_slice(nl);
        cholesky::solve_in_place(&self.chol, &mut self.minv_n);
        // Eq. 18: θ̈_m = J⁺ r
        self.jpinv.apply(&self.r, &mut self.qdd_m);
        // Eq. 19: θ̈_h = −P M⁻¹N;  Eq. 21: θ̇_h = P q̇;  Eq. 16: θ̇_h·θ̈_h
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
            // No redundancy (rank J = n, so m ≥ n): J⁺r is the only solution (the least-squares
            // one when m > n) and every strategy reduces to it exactly, with no homogeneous term.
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
            Strategy::HollerbachSuh => {
                inner_rank = Some(self.null_space_correction(mm, nl, 1.0)?);
                true
            }
            Strategy::DampedNullSpace { gamma } => {
                inner_rank = Some(self.null_space_correction(mm, nl, gamma)?);
                gamma > 0.0
            }
            Strategy::InertiaWeighted => {
                inner_rank = Some(self.weighted_solution(Weight::InertiaSquared, 1.0, mm, jac)?);
                true
            }
            Strategy::DampedTorque { beta } => {
                inner_rank =
                    Some(self.weighted_solution(Weight::DampedTorque { beta }, beta, mm, jac)?);
                beta > 0.0
            }
            Strategy::NormSwitching { alpha, fallback } => {
                inner_rank = Some(self.weighted_solution(Weight::InertiaSquared, 1.0, mm, jac)?);
                if norm(&self.qdd) < alpha {
                    true
                } else {
                    match fallback {
                        // J_B⁺ r: the weighted inverse is still factored
                        NormFallback::WeightedParticular => {
                            self.weighted.apply(&self.r, &mut self.qdd)
                        }
                        NormFallback::Pseudoinverse => self.qdd.copy_from_slice(&self.qdd_m),
                    }
                    false
                }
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

    /// τ = M θ̈ + N (Eq. 3) for the θ̈ of the last [`resolve`](Self::resolve); n, N·m / N.
    /// `inertia` n×n and `nonlinear` n must be those of that call.
    pub fn torque(
        &mut self,
        inertia: MatRef<'_, f64>,
        nonlinear: &[f64],
    ) -> Result<&[f64], ResolveError> {
        check_matrix("inertia", inertia, self.n, self.n)?;
        check_vector("nonlinear", nonlinear, self.n)?;
        torque_into(inertia, &self.qdd, nonlinear, &mut self.tau);
        Ok(&self.tau)
    }

    /// θ̈ = θ̈_m + θ̈_h.
    fn add_homogeneous(&mut self) {
        for ((q, a), b) in self.qdd.iter_mut().zip(&self.qdd_m).zip(&self.qdd_h) {
            *q = a + b;
        }
    }

    /// Eq. 7 / 15: θ̈ = θ̈_m − γ[M(I − J⁺J)]⁺ τ̃ with τ̃ = M θ̈_m + N (Eq. 4); returns the rank of
    /// `M(I − J⁺J)` found.
    fn null_space_correction(
        &mut self,
        mm: MatRef<'_, f64>,
        nl: &[f64],
        gamma: f64,
    ) -> Result<usize, ResolveError> {
        let n = self.n;
        torque_into(mm, &self.qdd_m, nl, &mut self.tau_tilde);
        self.jpinv.null_projector_into(self.projector.as_mut());
        // M P
        for c in 0..n {
            for l in 0..n {
                let mut acc = 0.0;
                for k in 0..n {
                    acc += mm[(l, k)] * self.projector[(k, c)];
                }
                self.mp[(l, c)] = acc;
            }
        }
        let inner = self
            .mp_pinv
            .factor_unchecked(self.mp.as_ref(), "M(I - J+J)")?;
        self.mp_pinv.apply(&self.tau_tilde, &mut self.tmp_n);
        for ((q, a), c) in self.qdd.iter_mut().zip(&self.qdd_m).zip(&self.tmp_n) {
            *q = a - gamma * c;
        }
        Ok(inner)
    }

    /// Eq. 9 / 12: θ̈ = J_W⁺ r − β(I − J_W⁺J)M⁻¹N = −βM⁻¹N + J_W⁺(r + βJM⁻¹N); returns the rank
    /// of the weighted inverse.
    fn weighted_solution(
        &mut self,
        weight: Weight,
        beta: f64,
        mm: MatRef<'_, f64>,
        jac: MatRef<'_, f64>,
    ) -> Result<usize, ResolveError> {
        let full = self.jpinv.rank() == self.m;
        let rank = self.weighted.compute_unchecked(weight, mm, jac, full)?;
        // r + β J M⁻¹N
        for (i, out) in self.rhs_m.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (l, h) in self.minv_n.iter().enumerate() {
                acc += jac[(i, l)] * h;
            }
            *out = self.r[i] + beta * acc;
        }
        self.weighted.apply(&self.rhs_m, &mut self.qdd);
        for (q, h) in self.qdd.iter_mut().zip(&self.minv_n) {
            *q -= beta * h;
        }
        Ok(rank)
    }
}

/// Writes τ = M θ̈ + N (Eq. 3) into `tau`: `inertia` n×n, `qdd` (rad/s²), `nonlinear` and `tau`
/// length n.
pub fn torque_into(inertia: MatRef<'_, f64>, qdd: &[f64], nonlinear: &[f64], tau: &mut [f64]) {
    mul_add_into(inertia, qdd, nonlinear, tau);
}

/// Round-off of the stability index relative to `n ‖q̇‖ ‖M⁻¹N‖`: each of the two null-space
/// projections errs by a few `n ε` of its input, so an index within `64 n ε ‖q̇‖ ‖M⁻¹N‖` of zero
/// has no meaningful sign.
const INDEX_ROUND_OFF: f64 = 64.0 * f64::EPSILON;

/// The stability index `raw`, or exactly 0 when it lies within round-off of zero (`scale` =
/// ‖q̇‖‖M⁻¹N‖, n joints): a sign read from round-off would make the switching methods chatter.
pub(crate) fn signed_index(raw: f64, n: usize, scale: f64) -> f64 {
    if raw.abs() <= INDEX_ROUND_OFF * n as f64 * scale {
        0.0
    } else {
        raw
    }
}
