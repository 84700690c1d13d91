//! Forward dynamics by CRBA + Cholesky: q̈ = M⁻¹ (τ − N). O(n³) but simple; a cross-check
//! of [`crate::aba()`]. Writes `data.mass_matrix`, `data.nle`, `data.mass_cholesky`, `data.ddq`;
//! allocates nothing.

use rbd_dense::cholesky;

use crate::crba::crba;
use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::model::Model;
use crate::model::no_inertia;
use crate::rnea::nonlinear_effects;

/// Joint accelerations produced by torques `tau` at (`q`, `v`), solving `M q̈ = τ − N`.
/// Fails with [`DynamicsError::NoInertia`] when M is not positive definite (the first joint
/// whose Cholesky pivot fails is named: the bodies it moves have no inertia along its motion).
/// Panics if `data` or an input does not fit `model` (see [`Data::fits`]).
pub fn forward_dynamics_cholesky<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'d [f64], DynamicsError> {
    check_inputs(
        "forward_dynamics_cholesky",
        model,
        data,
        Some(q),
        &[("v", v), ("tau", tau)],
    );
    crba(model, data, q);
    nonlinear_effects(model, data, q, v);
    cholesky::factor(data.mass_matrix.as_ref(), &mut data.mass_cholesky)
        .map_err(|e| no_inertia(model, model.dof_body(e.column), e.pivot))?;
    for (ddq, (t, n)) in data.ddq.iter_mut().zip(tau.iter().zip(&data.nle)) {
        *ddq = t - n;
    }
    cholesky::solve_in_place(&data.mass_cholesky, &mut data.ddq);
    Ok(&data.ddq)
}
