//! Forward dynamics by CRBA + Cholesky: q̈ = M⁻¹ (τ − N). O(n³) but simple; a cross-check
//! of [`crate::aba()`]. Writes `data.mass_matrix`, `data.nle`, `data.mass_cholesky`, `data.ddq`;
//! allocates nothing.

use rbd_dense::cholesky::{self, NotPositiveDefinite};
use crate::crba::crba;
use crate::data::Data;
use crate::model::Model;
use crate::rnea::nonlinear_effects;

/// Joint accelerations produced by torques `tau` at (`q`, `v`), solving `M q̈ = τ − N`.
/// Fails when M is not positive definite (a massless subtree).
pub fn forward_dynamics_cholesky<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'d [f64], NotPositiveDefinite> {
    crba(model, data, q);
    nonlinear_effects(model, data, q, v);
    cholesky::factor(data.mass_matrix.as_ref(), &mut data.mass_cholesky)?;
    for (ddq, (t, n)) in data.ddq.iter_mut().zip(tau.iter().zip(&data.nle)) {
        *ddq = t - n;
    }
    cholesky::solve_in_place(&data.mass_cholesky, &mut data.ddq);
    Ok(&data.ddq)
}
