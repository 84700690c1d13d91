//! The dense path: [`Resolver`] takes M itself (from the CRBA), factors it once per call
//! ([`DenseInertia`]: the Cholesky factor `M = LLᵀ`, `M⁻¹x` and `Mx` in O(n²)) and runs the
//! strategies of `resolution.rs` on it, with the two forms only an explicit M allows:
//!
//! - Hollerbach–Suh and damped null-space: the projector `P = I − J⁺J` formed, the n×n `M P`
//!   and its SVD pseudoinverse `[M P]⁺` (with the relative rank tolerance, which cuts its m
//!   round-off singular values; `crate::pinv`);
//! - damped torque: `W = (1 − β)I + βMᵀM` formed, its Cholesky `W = LLᵀ`, and
//!   `J_W⁺ = L⁻ᵀ(JL⁻ᵀ)⁺` by a Householder QR of `L⁻¹Jᵀ` ([`WeightedPinv`]).

use faer::{Mat, MatRef};
use rbd_dense::products::mul_add_into;

use crate::error::{ParameterError, ResolveError, check_matrix, check_vector};
use crate::operator::DenseInertia;
use crate::pinv::{Pinv, PinvSettings};
use crate::resolution::{Diagnostics, Forms, OperatorInputs, Path, Resolution};
use crate::strategy::Strategy;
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

/// Resolution from an explicit M: the strategies on its Cholesky factor, with the dense forms
/// of `[M(I − J⁺J)]⁺` and damped torque's `J_W⁺`. Sized once by [`Resolution::new`].
pub type Resolver = Resolution<DensePath>;

/// The dense path's workspace: M and its Cholesky factor, and the dense forms.
pub struct DensePath {
    inertia: DenseInertia,
    forms: DenseForms,
}

/// `[M P]⁺` by the SVD of the n×n `M P`, and `J_W⁺` from the Cholesky of W formed.
struct DenseForms {
    mp_pinv: Pinv,
    projector: Mat<f64>,
    mp: Mat<f64>,
    damped: WeightedPinv,
}

impl Path for DensePath {
    fn new(m: usize, n: usize) -> Self {
        Self {
            inertia: DenseInertia::new(n),
            forms: DenseForms {
                mp_pinv: Pinv::new(n, n),
                projector: Mat::zeros(n, n),
                mp: Mat::zeros(n, n),
                damped: WeightedPinv::new(m, n),
            },
        }
    }

    fn set_settings(&mut self, undamped: PinvSettings) -> Result<(), ParameterError> {
        self.forms.mp_pinv.set_settings(undamped)?;
        self.forms.damped.set_settings(undamped)
    }
}

impl Forms<DenseInertia> for DenseForms {
    /// `x = [M P]⁺ b`, P formed, `M P` (n³) and its SVD.
    fn null_space_inverse(
        &mut self,
        inertia: &mut DenseInertia,
        jpinv: &Pinv,
        b: &[f64],
        x: &mut [f64],
    ) -> Result<usize, ResolveError> {
        let (mm, n) = (inertia.matrix(), b.len());
        jpinv.null_projector_into(self.projector.as_mut());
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
        let rank = self
            .mp_pinv
            .factor_unchecked(self.mp.as_ref(), "M(I - J+J)")?;
        self.mp_pinv.apply(b, x);
        Ok(rank)
    }

    fn factor_damped_torque(
        &mut self,
        inertia: &mut DenseInertia,
        jpinv: &Pinv,
        jacobian: MatRef<'_, f64>,
        beta: f64,
    ) -> Result<usize, ResolveError> {
        let full = jpinv.rank() == jacobian.nrows();
        self.damped.compute_unchecked(
            Weight::DampedTorque { beta },
            inertia.matrix(),
            jacobian,
            full,
        )
    }

    fn apply_damped_torque(&mut self, _: &mut DenseInertia, _: &Pinv, b: &[f64], x: &mut [f64]) {
        self.damped.apply(b, x);
    }
}

impl Resolver {
    /// Resolves one instant: returns θ̈ (n, rad/s²) and the diagnostics. Checks the strategy's
    /// parameters, sizes and finiteness first; factors M (Cholesky); allocates nothing.
    pub fn resolve(
        &mut self,
        strategy: Strategy,
        inputs: &Inputs<'_>,
    ) -> Result<(&[f64], Diagnostics), ResolveError> {
        strategy.validate()?;
        if strategy.is_torque_qp() {
            return Err(ResolveError::NeedsController {
                strategy: strategy.name(),
            });
        }
        let n = self.dof();
        check_matrix("inertia", inputs.inertia, n, n)?;
        let instant = OperatorInputs {
            nonlinear: inputs.nonlinear,
            jacobian: inputs.jacobian,
            bias: inputs.bias,
            task_acceleration: inputs.task_acceleration,
            velocity: inputs.velocity,
        };
        self.work.check(&instant)?;
        let DensePath { inertia, forms } = &mut self.path;
        inertia.factor_unchecked(inputs.inertia)?;
        self.work.resolve(strategy, &instant, inertia, forms)
    }

    /// τ = M θ̈ + N (Eq. 3) for the θ̈ of the last [`resolve`](Self::resolve); n, N·m / N.
    /// `inertia` n×n and `nonlinear` n must be those of that call.
    pub fn torque(
        &mut self,
        inertia: MatRef<'_, f64>,
        nonlinear: &[f64],
    ) -> Result<&[f64], ResolveError> {
        let n = self.dof();
        check_matrix("inertia", inertia, n, n)?;
        check_vector("nonlinear", nonlinear, n)?;
        torque_into(inertia, &self.work.qdd, nonlinear, &mut self.work.tau);
        Ok(&self.work.tau)
    }

    /// The workspace of `[M(I − J⁺J)]⁺` from the last Hollerbach–Suh / damped null-space call.
    pub fn null_space_pinv(&self) -> &Pinv {
        &self.path.forms.mp_pinv
    }
}

/// Writes τ = M θ̈ + N (Eq. 3) into `tau`: `inertia` n×n, `qdd` (rad/s²), `nonlinear` and `tau`
/// length n.
pub fn torque_into(inertia: MatRef<'_, f64>, qdd: &[f64], nonlinear: &[f64], tau: &mut [f64]) {
    mul_add_into(inertia, qdd, nonlinear, tau);
}
