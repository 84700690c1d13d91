//! The RNEA and ABA derivatives of a mimic-reduced model ([`MimicReduction`]), through the
//! reduction.
//!
//! With the constant nv × nr matrix G of the reduction (`v_full = G v`, `a_full = G a`, and
//! `q_full = e(q)` affine in the one-DOF coordinates a mimic couples, so `∂q_full/∂q = G` on
//! the tangent space), the reduced inverse dynamics is `τ_r(q, v, a) = Gᵀ τ(e(q), G v, G a)`,
//! hence
//!
//! - `∂τ_r/∂q = Gᵀ (∂τ/∂q) G`, `∂τ_r/∂v = Gᵀ (∂τ/∂v) G`, `∂τ_r/∂a = Gᵀ M G = M_r`, all at the
//!   full state (e(q), G v, G a).
//!
//! Forward dynamics solves `τ_r(q, v, q̈) = u` for q̈: differentiating that identity at fixed u,
//! `∂τ_r/∂x + M_r ∂q̈/∂x = 0`, so
//!
//! - `∂q̈/∂q = −M_r⁻¹ Gᵀ (∂τ/∂q) G`, `∂q̈/∂v = −M_r⁻¹ Gᵀ (∂τ/∂v) G`, `∂q̈/∂u = M_r⁻¹`, with ∂τ
//!   taken at `a = G q̈` (the coupled acceleration).
//!
//! It is **not** `Gᵀ (∂q̈_full/∂q) G`: the full model's ABA accelerates the joints independently
//! (its M⁻¹ has no coupling), and the constraint force that keeps the mimic joints coupled
//! changes with the state too; only the reduced system's own M_r⁻¹ accounts for it.
//! `tests/mimic.rs` checks both formulas against central differences of the reduced
//! algorithms. Allocation-free after [`MimicDerivatives::new`].

use faer::{Mat, MatRef};

use crate::data::Data;
use crate::error::DynamicsError;
use crate::mimic::MimicReduction;
use crate::model::Model;
use crate::rnea_derivatives::rnea_derivatives;

/// The buffers and results of the reduced derivatives (all nr × nr, row r = output r).
#[derive(Clone, Debug)]
pub struct MimicDerivatives {
    a_full: Vec<f64>,
    ddq: Vec<f64>,
    dtau_dq: Mat<f64>,
    dtau_dv: Mat<f64>,
    mass: Mat<f64>,
    cholesky: Mat<f64>,
    minv: Mat<f64>,
    ddq_dq: Mat<f64>,
    ddq_dv: Mat<f64>,
    column: Vec<f64>,
}

impl MimicDerivatives {
    /// Buffers for `reduction` of `model`.
    pub fn new(model: &Model, reduction: &MimicReduction) -> MimicDerivatives {
        let nr = reduction.nv();
        let square = || Mat::zeros(nr, nr);
        MimicDerivatives {
            a_full: vec![0.0; model.nv()],
            ddq: vec![0.0; nr],
            dtau_dq: square(),
            dtau_dv: square(),
            mass: square(),
            cholesky: square(),
            minv: square(),
            ddq_dq: square(),
            ddq_dv: square(),
            column: vec![0.0; nr],
        }
    }

    /// ∂τ_r/∂q, ∂τ_r/∂v and M_r of the reduced inverse dynamics at the reduced (`q`, `v`, `a`)
    /// (lengths `reduction.nq()`, nr, nr). Panics if a length does not fit.
    pub fn rnea_derivatives(
        &mut self,
        model: &Model,
        reduction: &mut MimicReduction,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) {
        reduction.expand_velocity(a, &mut self.a_full);
        let (q_full, v_full) = reduction.load_state(q, Some(v));
        rnea_derivatives(model, data, q_full, v_full, &self.a_full);
        reduction.reduce_matrix(data.dtau_dq.as_ref(), self.dtau_dq.as_mut());
        reduction.reduce_matrix(data.dtau_dv.as_ref(), self.dtau_dv.as_mut());
        reduction.reduce_matrix(data.mass_matrix.as_ref(), self.mass.as_mut());
    }

    /// q̈ = the reduced forward dynamics at (`q`, `v`, `tau`) and ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ = M_r⁻¹
    /// (see the module documentation); also leaves the reduced RNEA derivatives at a = q̈.
    ///
    /// # Errors
    ///
    /// [`DynamicsError::NoInertia`] when M_r is singular, as
    /// [`MimicReduction::forward_dynamics`].
    pub fn aba_derivatives(
        &mut self,
        model: &Model,
        reduction: &mut MimicReduction,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
    ) -> Result<(), DynamicsError> {
        let ddq = reduction.forward_dynamics(model, data, q, v, tau)?;
        self.ddq.copy_from_slice(ddq);
        let ddq = std::mem::take(&mut self.ddq);
        self.rnea_derivatives(model, reduction, data, q, v, &ddq);
        self.ddq = ddq;
        crate::cholesky::factor(self.mass.as_ref(), &mut self.cholesky).map_err(|e| {
            let dof = reduction.independent_coordinates()[e.column];
            crate::model::no_inertia(model, model.dof_body(dof), e.pivot)
        })?;
        // M_r⁻¹ column by column, then ∂q̈/∂x = −M_r⁻¹ ∂τ_r/∂x the same way
        let nr = self.ddq.len();
        for c in 0..nr {
            for (r, x) in self.column.iter_mut().enumerate() {
                *x = if r == c { 1.0 } else { 0.0 };
            }
            crate::cholesky::solve_in_place(&self.cholesky, &mut self.column);
            self.minv.col_as_slice_mut(c).copy_from_slice(&self.column);
            for (source, out) in [
                (&self.dtau_dq, &mut self.ddq_dq),
                (&self.dtau_dv, &mut self.ddq_dv),
            ] {
                for (r, x) in self.column.iter_mut().enumerate() {
                    *x = -source[(r, c)];
                }
                crate::cholesky::solve_in_place(&self.cholesky, &mut self.column);
                out.col_as_slice_mut(c).copy_from_slice(&self.column);
            }
        }
        Ok(())
    }

    /// ∂τ_r/∂q of the last call (at a = q̈ after [`aba_derivatives`](Self::aba_derivatives)).
    pub fn dtau_dq(&self) -> MatRef<'_, f64> {
        self.dtau_dq.as_ref()
    }

    /// ∂τ_r/∂v of the last call.
    pub fn dtau_dv(&self) -> MatRef<'_, f64> {
        self.dtau_dv.as_ref()
    }

    /// M_r = Gᵀ M G of the last call.
    pub fn mass_matrix(&self) -> MatRef<'_, f64> {
        self.mass.as_ref()
    }

    /// q̈ of the last [`aba_derivatives`](Self::aba_derivatives).
    pub fn ddq(&self) -> &[f64] {
        &self.ddq
    }

    /// ∂q̈/∂q of the last [`aba_derivatives`](Self::aba_derivatives).
    pub fn ddq_dq(&self) -> MatRef<'_, f64> {
        self.ddq_dq.as_ref()
    }

    /// ∂q̈/∂v of the last [`aba_derivatives`](Self::aba_derivatives).
    pub fn ddq_dv(&self) -> MatRef<'_, f64> {
        self.ddq_dv.as_ref()
    }

    /// ∂q̈/∂τ = M_r⁻¹ of the last [`aba_derivatives`](Self::aba_derivatives).
    pub fn minv(&self) -> MatRef<'_, f64> {
        self.minv.as_ref()
    }
}
