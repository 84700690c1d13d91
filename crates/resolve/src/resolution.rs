//! The strategies, written once over an [`InertiaOperator`]: one [`Resolution`] per (m, n),
//! every buffer owned, nothing allocated per call. [`crate::Resolver`] is it on the dense path
//! (M from the caller, its Cholesky factor: [`crate::DenseInertia`]), [`crate::OperatorResolver`]
//! on any operator the caller factors (the articulated-body one: O(n)).
//!
//! Every call computes, whatever the strategy (n joints, m task rows):
//!
//! ```text
//! r   = ẍ_cmd − J̇q̇                         J = UΣVᵀ, rank, J⁺    M⁻¹N (one solve)
//! θ̈_m = J⁺ r                    (Eq. 18)
//! θ̈_h = −(I − J⁺J) M⁻¹N          (Eq. 19)   θ̇_h = (I − J⁺J) q̇    (Eq. 21)
//! s   = θ̇_h·θ̈_h                  (Eq. 16)   0 within round-off
//! ```
//!
//! with `I − J⁺J` applied as `x − V(Vᵀx)`, never formed, so runs of different strategies report
//! comparable diagnostics. Then the strategy's θ̈:
//!
//! ```text
//! minimum-norm            θ̈_m
//! hollerbach-suh          θ̈_m − [M(I − J⁺J)]⁺ τ̃,  τ̃ = Mθ̈_m + N          (Eq. 7, 4)
//! damped-null-space       θ̈_m − γ[M(I − J⁺J)]⁺ τ̃                        (Eq. 15)
//! inertia-weighted        J_B⁺(r + JM⁻¹N) − M⁻¹N,  B = MᵀM                (Eq. 9–10)
//! norm-switching          Eq. 9 if ‖θ̈‖ < α, else J_B⁺r (or θ̈_m)          (Eq. 11)
//! damped-torque           J_W⁺(r + βJM⁻¹N) − βM⁻¹N,  W = (1−β)I + βMᵀM   (Eq. 12–14)
//! unweighted-null-space   θ̈_m + θ̈_h                                      (Eq. 17)
//! stability-switching     θ̈_m + w θ̈_h,  w from s (crate::switching)      (Eq. 20)
//! ```
//!
//! Two inverses have a form of their own on each path, the hooks of [`Forms`]:
//! `[M(I − J⁺J)]⁺` (the dense path: an n×n SVD of `M(I − J⁺J)`; the operator path: the
//! least-squares form `Z(MZ)⁺`) and damped torque's `J_W⁺` (dense: the Cholesky of W formed;
//! operator: W⁻¹ solves and the SVD of J). `J_B⁺ = M⁻¹(JM⁻¹)⁺` needs only solves and is shared.
//!
//! **No redundancy.** When J has full column rank (rank J = n: a square task, m = n, or an
//! over-determined one) the null space is empty, `I − J⁺J = 0` exactly, and every strategy
//! returns `θ̈ = J⁺r` (the least-squares solution when m > n) with no homogeneous term and a
//! stability index of 0. Computing the strategies' formulas instead would invert round-off:
//! `M(I − J⁺J)` is then a matrix of ~1e-16, whose pseudoinverse relative to its own largest
//! singular value is of order 1e16.

use faer::MatRef;
use rbd_dense::products::{dot, norm};

use crate::error::{ParameterError, ResolveError, check_matrix, check_vector};
use crate::operator::InertiaOperator;
use crate::pinv::{Pinv, PinvSettings};
use crate::strategy::{NormFallback, Strategy};
use crate::switching::{Hysteresis, add_weighted, switching_weight};
use crate::weighted::{InertiaWeightedPinv, Weight};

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

/// The forms one path computes its own way, given J factored in `jpinv` and M in `inertia`.
pub(crate) trait Forms<I: ?Sized> {
    /// `x = [M(I − J⁺J)]⁺ b` (Eq. 7; b, x length n); returns the rank of `M(I − J⁺J)` found.
    fn null_space_inverse(
        &mut self,
        inertia: &mut I,
        jpinv: &Pinv,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<usize, ResolveError>;

    /// Factors `J_W⁺`, `W = (1 − β)I + βMᵀM` (Eq. 13–14), for
    /// [`apply_damped_torque`](Self::apply_damped_torque); returns its rank.
    fn factor_damped_torque(
        &mut self,
        inertia: &mut I,
        jpinv: &Pinv,
        jacobian: MatRef<'_, f64>,
        beta: f64,
    ) -> Result<usize, ResolveError>;

    /// `x = J_W⁺ b` (b length m, x length n) with the last factored W.
    fn apply_damped_torque(&mut self, inertia: &mut I, jpinv: &Pinv, b: &[f64], x: &mut [f64]);
}

/// A path's own workspace: sized for (m, n), told the pseudoinverse settings.
pub trait Path {
    /// The workspace for an m×n Jacobian.
    fn new(m: usize, n: usize) -> Self;
    /// The settings of the path's own SVDs (never damped).
    fn set_settings(&mut self, undamped: PinvSettings) -> Result<(), ParameterError>;
}

/// Workspace for resolving an m-row task on an n-joint arm; sized once by
/// [`Resolution::new`]. `P` is the path that supplies M: [`crate::Resolver`] (dense) or
/// [`crate::OperatorResolver`] (any [`InertiaOperator`]).
///
/// Allocation contract: `resolve` and `torque` allocate nothing (as far as the operator does
/// not; a counting-allocator test proves it for every strategy on both paths).
pub struct Resolution<P> {
    pub(crate) work: Workspace,
    pub(crate) path: P,
}

impl<P: Path> Resolution<P> {
    /// Workspace for an m×n Jacobian (m task rows, n joints), default pseudoinverse settings
    /// (relative tolerance [`crate::DEFAULT_RELATIVE_TOLERANCE`], no damping).
    pub fn new(m: usize, n: usize) -> Self {
        Self {
            work: Workspace::new(m, n),
            path: P::new(m, n),
        }
    }

    /// Workspace with explicit settings. The relative tolerance applies to every SVD (J,
    /// `M(I − J⁺J)`, the weighted fallbacks); the damping λ only to J⁺ in the particular
    /// solution `J⁺ r` (damped least squares), never to the null-space projector or to the
    /// strategies' second inverses.
    pub fn with_settings(
        m: usize,
        n: usize,
        settings: PinvSettings,
    ) -> Result<Self, ParameterError> {
        settings.validate()?;
        let mut s = Self::new(m, n);
        s.work.jpinv.set_settings(settings)?;
        let undamped = PinvSettings {
            damping: 0.0,
            ..settings
        };
        s.work.weighted.set_settings(undamped)?;
        s.path.set_settings(undamped)?;
        Ok(s)
    }
}

impl<P> Resolution<P> {
    /// Task rows m.
    pub fn task_dim(&self) -> usize {
        self.work.m
    }

    /// Joints n.
    pub fn dof(&self) -> usize {
        self.work.n
    }

    /// The pseudoinverse workspace of J from the last call (rank, singular values, projector).
    pub fn jacobian_pinv(&self) -> &Pinv {
        &self.work.jpinv
    }

    /// θ̈ (n, rad/s²) of the last successful `resolve`.
    pub fn acceleration(&self) -> &[f64] {
        &self.work.qdd
    }

    /// Minimum-norm part `θ̈_m = J⁺ r` (Eq. 18) of the last call, n.
    pub fn minimum_norm_acceleration(&self) -> &[f64] {
        &self.work.qdd_m
    }

    /// Homogeneous part `θ̈_h = −(I − J⁺J)M⁻¹N` (Eq. 19) of the last call, n.
    pub fn homogeneous_acceleration(&self) -> &[f64] {
        &self.work.qdd_h
    }

    /// Homogeneous velocity `θ̇_h = (I − J⁺J)q̇` (Eq. 21) of the last call, n.
    pub fn homogeneous_velocity(&self) -> &[f64] {
        &self.work.qd_h
    }

    /// The factor on `θ̈_h` of the last call for the stability-switching family
    /// (`stability-switching`, `hysteresis-switching`: 0 or 1; `blended-switching`: w in
    /// [0, 1]); for the other strategies 1 when a homogeneous term was applied, else 0.
    pub fn homogeneous_weight(&self) -> f64 {
        self.work.homogeneous_weight
    }

    /// Forgets the memory of `hysteresis-switching` (its branch and dwell counter), as a new
    /// run needs; the next call decides by Eq. 20. The other strategies keep no memory.
    pub fn reset_switching(&mut self) {
        self.work.hysteresis.reset();
    }
}

/// Every buffer of the strategies but the path's own forms.
pub(crate) struct Workspace {
    m: usize,
    n: usize,
    pub(crate) jpinv: Pinv,
    weighted: InertiaWeightedPinv,
    r: Vec<f64>,
    rhs_m: Vec<f64>,
    minv_n: Vec<f64>,
    qdd_m: Vec<f64>,
    qdd_h: Vec<f64>,
    qd_h: Vec<f64>,
    tau_tilde: Vec<f64>,
    correction: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) tau: Vec<f64>,
    hysteresis: Hysteresis,
    homogeneous_weight: f64,
}

impl Workspace {
    fn new(m: usize, n: usize) -> Self {
        Self {
            m,
            n,
            jpinv: Pinv::new(m, n),
            weighted: InertiaWeightedPinv::new(m, n),
            r: vec![0.0; m],
            rhs_m: vec![0.0; m],
            minv_n: vec![0.0; n],
            qdd_m: vec![0.0; n],
            qdd_h: vec![0.0; n],
            qd_h: vec![0.0; n],
            tau_tilde: vec![0.0; n],
            correction: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            hysteresis: Hysteresis::new(),
            homogeneous_weight: 0.0,
        }
    }

    /// Checks the sizes and finiteness of the instant (the path checks the strategy and its
    /// inertia first).
    pub(crate) fn check(&self, inputs: &OperatorInputs<'_>) -> Result<(), ResolveError> {
        let (m, n) = (self.m, self.n);
        check_vector("nonlinear", inputs.nonlinear, n)?;
        check_matrix("jacobian", inputs.jacobian, m, n)?;
        check_vector("bias", inputs.bias, m)?;
        check_vector("task_acceleration", inputs.task_acceleration, m)?;
        check_vector("velocity", inputs.velocity, n)
    }

    /// Resolves one checked instant with M factored in `inertia` and the path's `forms`.
    pub(crate) fn resolve<I, F>(
        &mut self,
        strategy: Strategy,
        inputs: &OperatorInputs<'_>,
        inertia: &mut I,
        forms: &mut F,
    ) -> Result<(&[f64], Diagnostics), ResolveError>
    where
        I: InertiaOperator + ?Sized,
        F: Forms<I>,
    {
        let n = self.n;
        let (nl, jac) = (inputs.nonlinear, inputs.jacobian);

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
        self.minv_n.copy_from_slice(nl);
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
        let mut switching = None;
        let applied = match strategy {
            // the resolvers refuse them before any work (Resolver::resolve)
            Strategy::StabilityQp | Strategy::TsidQp { .. } => {
                return Err(ResolveError::NeedsController {
                    strategy: strategy.name(),
                });
            }
            Strategy::MinimumNorm => {
                self.qdd.copy_from_slice(&self.qdd_m);
                false
            }
            Strategy::HollerbachSuh => {
                inner_rank = Some(self.null_space_correction(inertia, forms, nl, 1.0)?);
                true
            }
            Strategy::DampedNullSpace { gamma } => {
                inner_rank = Some(self.null_space_correction(inertia, forms, nl, gamma)?);
                gamma > 0.0
            }
            Strategy::InertiaWeighted => {
                inner_rank =
                    Some(self.weighted_solution(Weight::InertiaSquared, inertia, forms, jac)?);
                true
            }
            Strategy::DampedTorque { beta } => {
                let weight = Weight::DampedTorque { beta };
                inner_rank = Some(self.weighted_solution(weight, inertia, forms, jac)?);
                beta > 0.0
            }
            Strategy::NormSwitching { alpha, fallback } => {
                inner_rank =
                    Some(self.weighted_solution(Weight::InertiaSquared, inertia, forms, jac)?);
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
            Strategy::UnweightedNullSpace => {
                add_weighted(&mut self.qdd, &self.qdd_m, &self.qdd_h, 1.0);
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
                switching = Some(w);
                w > 0.0
            }
        };
        self.homogeneous_weight = switching.unwrap_or(if applied { 1.0 } else { 0.0 });
        let diagnostics = Diagnostics {
            stability_index,
            homogeneous_applied: applied,
            acceleration_norm: norm(&self.qdd),
            rank,
            inner_rank,
        };
        Ok((&self.qdd, diagnostics))
    }

    /// Eq. 7 / 15: θ̈ = θ̈_m − γ[M(I − J⁺J)]⁺ τ̃ with τ̃ = M θ̈_m + N (Eq. 4); returns the rank of
    /// `M(I − J⁺J)` found.
    fn null_space_correction<I, F>(
        &mut self,
        inertia: &mut I,
        forms: &mut F,
        nl: &[f64],
        gamma: f64,
    ) -> Result<usize, ResolveError>
    where
        I: InertiaOperator + ?Sized,
        F: Forms<I>,
    {
        inertia.apply_add(&self.qdd_m, nl, &mut self.tau_tilde);
        let inner = forms.null_space_inverse(
            inertia,
            &self.jpinv,
            &self.tau_tilde,
            &mut self.correction,
        )?;
        for ((q, a), c) in self.qdd.iter_mut().zip(&self.qdd_m).zip(&self.correction) {
            *q = a - gamma * c;
        }
        Ok(inner)
    }

    /// Eq. 9 / 12: θ̈ = J_W⁺ r − β(I − J_W⁺J)M⁻¹N = −βM⁻¹N + J_W⁺(r + βJM⁻¹N), β = 1 for
    /// `B = MᵀM`; returns the rank of the weighted inverse.
    fn weighted_solution<I, F>(
        &mut self,
        weight: Weight,
        inertia: &mut I,
        forms: &mut F,
        jac: MatRef<'_, f64>,
    ) -> Result<usize, ResolveError>
    where
        I: InertiaOperator + ?Sized,
        F: Forms<I>,
    {
        let (rank, beta) = match weight {
            Weight::InertiaSquared => {
                let full = self.jpinv.rank() == self.m;
                (self.weighted.factor(inertia, jac, full)?, 1.0)
            }
            Weight::DampedTorque { beta } => (
                forms.factor_damped_torque(inertia, &self.jpinv, jac, beta)?,
                beta,
            ),
        };
        // r + β J M⁻¹N
        for (i, out) in self.rhs_m.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (l, h) in self.minv_n.iter().enumerate() {
                acc += jac[(i, l)] * h;
            }
            *out = self.r[i] + beta * acc;
        }
        match weight {
            Weight::InertiaSquared => self.weighted.apply(inertia, &self.rhs_m, &mut self.qdd),
            Weight::DampedTorque { .. } => {
                forms.apply_damped_torque(inertia, &self.jpinv, &self.rhs_m, &mut self.qdd)
            }
        }
        for (q, h) in self.qdd.iter_mut().zip(&self.minv_n) {
            *q -= beta * h;
        }
        Ok(rank)
    }
}

/// Round-off of the stability index relative to `n ‖q̇‖ ‖M⁻¹N‖`: each of the two null-space
/// projections errs by a few `n ε` of its input, so an index within `64 n ε ‖q̇‖ ‖M⁻¹N‖` of zero
/// has no meaningful sign.
const INDEX_ROUND_OFF: f64 = 64.0 * f64::EPSILON;

/// The stability index `raw`, or exactly 0 when it lies within round-off of zero (`scale` =
/// ‖q̇‖‖M⁻¹N‖, n joints): a sign read from round-off would make the switching methods chatter.
fn signed_index(raw: f64, n: usize, scale: f64) -> f64 {
    if raw.abs() <= INDEX_ROUND_OFF * n as f64 * scale {
        0.0
    } else {
        raw
    }
}
