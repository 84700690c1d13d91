//! Analytical derivatives of forward dynamics: ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of
//! `q̈ = ABA(q, v, τ)` (with or without external forces), as Pinocchio's
//! `computeABADerivatives` defines them. Allocates nothing.
//!
//! Forward dynamics inverts inverse dynamics: `RNEA(q, v, ABA(q, v, τ)) = τ` for every
//! (q, v, τ). Differentiating that identity at fixed τ gives
//! `∂τ/∂x + M ∂q̈/∂x = 0` for x = q or v, so
//!
//! - `q̈ = ABA(q, v, τ)` (O(n)),
//! - `∂τ/∂q`, `∂τ/∂v` of RNEA at a = q̈ ([`crate::rnea_derivatives()`], O(n · depth)),
//! - `M⁻¹` by its O(n²) recursion ([`crate::minverse()`]),
//! - `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂v = −M⁻¹ ∂τ/∂v` (two nv × nv products), `∂q̈/∂τ = M⁻¹`.
//!
//! Conventions as [`crate::rnea_derivatives`](mod@crate::rnea_derivatives): row r = q̈_r, column c = input c, q in the
//! tangent space (`q ⊕ ε e_c` by [`crate::integrate`]), external forces held in their joint
//! frames, the rotors' armature in M (so in M⁻¹) and nowhere else.

use faer::Mat;

use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::external_force::check_forces;
use crate::model::Model;
use crate::rnea_derivatives::derivatives;
use crate::spatial::Force;
use crate::{aba, aba_with_forces, minverse};

/// The derivatives of [`crate::aba()`] at (`q`, `v`, `tau`) (lengths nq, nv, nv): writes
/// `data.ddq` (q̈, rad/s² or m/s²), `data.ddq_dq` (∂q̈/∂q, 1/s² in the tangent space),
/// `data.ddq_dv` (∂q̈/∂v, 1/s), `data.minv` (∂q̈/∂τ = M⁻¹, full and symmetric), and, on the way,
/// `data.dtau_dq`, `data.dtau_dv`, `data.mass_matrix` at a = q̈ (see
/// [`crate::rnea_derivatives()`]). All nv × nv, row r = q̈_r.
///
/// # Errors
///
/// [`DynamicsError::NoInertia`], naming the joint, when M is singular (as [`crate::aba()`]).
///
/// Panics if `data` or an input does not fit `model` (see [`Data::fits`]).
pub fn aba_derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<(), DynamicsError> {
    check_inputs(
        "aba_derivatives",
        model,
        data,
        Some(q),
        &[("v", v), ("tau", tau)],
    );
    aba(model, data, q, v, tau)?;
    chain(model, data, q, v, None)
}

/// [`aba_derivatives`] with external forces, as [`crate::aba_with_forces`] takes them (one
/// [`Force`] per joint of [`Model::joints`], URDF joint frame, held constant there). Errors as
/// [`aba_derivatives`]; panics if `fext` has not one entry per joint.
pub fn aba_derivatives_with_forces(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> Result<(), DynamicsError> {
    check_inputs(
        "aba_derivatives_with_forces",
        model,
        data,
        Some(q),
        &[("v", v), ("tau", tau)],
    );
    check_forces("aba_derivatives_with_forces", model, fext);
    aba_with_forces(model, data, q, v, tau, fext)?;
    chain(model, data, q, v, Some(fext))
}

/// After ABA wrote `data.ddq`: RNEA's derivatives at a = q̈, M⁻¹, and the two products.
fn chain(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    fext: Option<&[Force]>,
) -> Result<(), DynamicsError> {
    // q̈ leaves `data` while the passes write the rest of it (moving a Vec allocates nothing)
    let ddq = std::mem::take(&mut data.ddq);
    derivatives(model, data, q, Some((v, &ddq)), fext);
    data.ddq = ddq;
    minverse(model, data, q)?;
    // ∂q̈/∂x = −M⁻¹ ∂τ/∂x
    negated_product(&data.minv, &data.dtau_dq, &mut data.ddq_dq);
    negated_product(&data.minv, &data.dtau_dv, &mut data.ddq_dv);
    Ok(())
}

/// `out = −a b` for square nv × nv matrices (column-major: each column of the result is a
/// combination of a's columns).
fn negated_product(a: &Mat<f64>, b: &Mat<f64>, out: &mut Mat<f64>) {
    let n = a.nrows();
    for c in 0..n {
        let column = out.col_as_slice_mut(c);
        column.fill(0.0);
        for k in 0..n {
            let bkc = b[(k, c)];
            if bkc != 0.0 {
                for (o, akr) in column.iter_mut().zip(a.col_as_slice(k)) {
                    *o -= akr * bkc;
                }
            }
        }
    }
}
