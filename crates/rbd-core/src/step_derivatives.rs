//! One semi-implicit (symplectic) Euler step of the forward dynamics on the configuration
//! manifold, and its Jacobians with respect to the state and the torque: the linearisation an
//! iLQR / DDP or linear MPC solver asks for at every knot (Crocoddyl's
//! `IntegratedActionModelEuler`, with rbd's analytical ABA derivatives).
//!
//! The step, for a state x = (q, v) and torque u held over the period dt:
//!
//! ```text
//! q̈      = ABA(q, v, u)                     (with the external forces, if any)
//! v_next = v + dt q̈
//! q_next = q ⊕ v_next dt                    (integrate: SE(3), SE(2) on the joint blocks)
//! ```
//!
//! Its Jacobians on the tangent spaces (δx = (δq, δv) ∈ ℝ^{2nv}, q perturbed as `q ⊕ δq`, the
//! next state's q compared by `difference`), from ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂u = M⁻¹
//! ([`crate::aba_derivatives()`]) and the Jacobians of `integrate`
//! ([`crate::integrate_jacobians`], `D_q`, `D_v` at (q, v_next, dt)):
//!
//! ```text
//! ∂v_next/∂q = dt ∂q̈/∂q        ∂v_next/∂v = I + dt ∂q̈/∂v        ∂v_next/∂u = dt M⁻¹
//! ∂q_next/∂q = D_q + D_v ∂v_next/∂q    ∂q_next/∂v = D_v ∂v_next/∂v    ∂q_next/∂u = D_v ∂v_next/∂u
//! ```
//!
//! `A = ∂x_next/∂x` is 2nv × 2nv (rows and columns `[q; v]`), `B = ∂x_next/∂u` is 2nv × nv.
//! Allocation-free after [`EulerStep::new`].

use faer::{Mat, MatRef};

use crate::aba_derivatives::{aba_derivatives, aba_derivatives_with_forces};
use crate::configuration::integrate;
use crate::configuration_derivatives::integrate_jacobians;
use crate::data::Data;
use crate::error::DynamicsError;
use crate::model::Model;
use crate::spatial::Force;

/// The workspace and results of one semi-implicit Euler step and its Jacobians (see the
/// module documentation).
#[derive(Clone, Debug)]
pub struct EulerStep {
    dt: f64,
    q_next: Vec<f64>,
    v_next: Vec<f64>,
    /// `∂x_next/∂x`, 2nv × 2nv.
    state_jacobian: Mat<f64>,
    /// `∂x_next/∂u`, 2nv × nv.
    control_jacobian: Mat<f64>,
    /// `D_q`, `D_v`: the Jacobians of `integrate` at (q, v_next, dt).
    integrate_dq: Mat<f64>,
    integrate_dv: Mat<f64>,
}

impl EulerStep {
    /// A step of `dt` seconds (finite and positive) for `model`.
    ///
    /// # Panics
    ///
    /// If `dt` is not finite and positive.
    pub fn new(model: &Model, dt: f64) -> EulerStep {
        assert!(
            dt.is_finite() && dt > 0.0,
            "EulerStep::new: dt = {dt} s, expected a finite positive period"
        );
        let (nq, nv) = (model.nq(), model.nv());
        EulerStep {
            dt,
            q_next: vec![0.0; nq],
            v_next: vec![0.0; nv],
            state_jacobian: Mat::zeros(2 * nv, 2 * nv),
            control_jacobian: Mat::zeros(2 * nv, nv),
            integrate_dq: Mat::zeros(nv, nv),
            integrate_dv: Mat::zeros(nv, nv),
        }
    }

    /// The period (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The step from (`q`, `v`) under the torque `tau` (lengths nq, nv, nv) and, if given, the
    /// external forces (one per joint, as [`crate::aba_with_forces`]), with its Jacobians:
    /// writes [`q_next`](Self::q_next), [`v_next`](Self::v_next),
    /// [`state_jacobian`](Self::state_jacobian) and
    /// [`control_jacobian`](Self::control_jacobian), and leaves in `data` what
    /// [`crate::aba_derivatives()`] leaves (q̈, ∂q̈/∂q, ∂q̈/∂v, M⁻¹ at (q, v, τ)).
    ///
    /// # Errors
    ///
    /// [`DynamicsError::NoInertia`] as [`crate::aba()`]. Panics if an input does not fit
    /// `model` or the step was built for another model's sizes.
    pub fn linearize(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        fext: Option<&[Force]>,
    ) -> Result<(), DynamicsError> {
        let n = model.nv();
        assert!(
            self.v_next.len() == n && self.q_next.len() == model.nq(),
            "EulerStep::linearize: the step was built for another model than '{}'",
            model.name()
        );
        match fext {
            Some(f) => aba_derivatives_with_forces(model, data, q, v, tau, f)?,
            None => aba_derivatives(model, data, q, v, tau)?,
        }
        let dt = self.dt;
        for (next, (vi, ai)) in self.v_next.iter_mut().zip(v.iter().zip(&data.ddq)) {
            *next = vi + dt * ai;
        }
        integrate(model, q, &self.v_next, dt, &mut self.q_next);
        integrate_jacobians(
            model,
            q,
            &self.v_next,
            dt,
            self.integrate_dq.as_mut(),
            self.integrate_dv.as_mut(),
        );
        // the velocity rows: ∂v_next/∂q = dt ∂q̈/∂q, ∂v_next/∂v = I + dt ∂q̈/∂v, ∂v_next/∂u = dt M⁻¹
        for r in 0..n {
            for c in 0..n {
                let identity = if r == c { 1.0 } else { 0.0 };
                self.state_jacobian[(n + r, c)] = dt * data.ddq_dq[(r, c)];
                self.state_jacobian[(n + r, n + c)] = identity + dt * data.ddq_dv[(r, c)];
                self.control_jacobian[(n + r, c)] = dt * data.minv[(r, c)];
            }
        }
        // the configuration rows: D_q on δq, then D_v times each velocity row
        for r in 0..n {
            for c in 0..n {
                let (mut dq, mut dv, mut du) = (self.integrate_dq[(r, c)], 0.0, 0.0);
                for k in 0..n {
                    let d = self.integrate_dv[(r, k)];
                    if d != 0.0 {
                        dq += d * self.state_jacobian[(n + k, c)];
                        dv += d * self.state_jacobian[(n + k, n + c)];
                        du += d * self.control_jacobian[(n + k, c)];
                    }
                }
                self.state_jacobian[(r, c)] = dq;
                self.state_jacobian[(r, n + c)] = dv;
                self.control_jacobian[(r, c)] = du;
            }
        }
        Ok(())
    }

    /// The configuration after the last [`linearize`](Self::linearize) (length nq).
    pub fn q_next(&self) -> &[f64] {
        &self.q_next
    }

    /// The velocity after the last step (length nv).
    pub fn v_next(&self) -> &[f64] {
        &self.v_next
    }

    /// `A = ∂x_next/∂x` (2nv × 2nv, rows and columns `[q; v]` in the tangent spaces).
    pub fn state_jacobian(&self) -> MatRef<'_, f64> {
        self.state_jacobian.as_ref()
    }

    /// `B = ∂x_next/∂u` (2nv × nv).
    pub fn control_jacobian(&self) -> MatRef<'_, f64> {
        self.control_jacobian.as_ref()
    }
}
