//! Analytical derivatives of forward dynamics: ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of
//! `q̈ = ABA(q, v, τ)` (with or without external forces), as Pinocchio's
//! `computeABADerivatives` defines them. Allocates nothing.
//!
//! Forward dynamics inverts inverse dynamics: `RNEA(q, v, ABA(q, v, τ)) = τ` for every
//! (q, v, τ). Differentiating that identity at fixed τ gives
//! `∂τ/∂x + M ∂q̈/∂x = 0` for x = q or v, so
//!
//! - `M⁻¹` by its O(n²) recursion ([`crate::minverse()`]), which ∂q̈/∂τ is anyway,
//! - `q̈ = M⁻¹ (τ − N)` with N the nonlinear effects (and forces) by RNEA at q̈ = 0: the same
//!   q̈ as ABA's up to round-off, for an RNEA (a third of ABA's instructions) and one nv × nv
//!   product, since M⁻¹ is at hand,
//! - `∂τ/∂q`, `∂τ/∂v` of RNEA at a = q̈ ([`crate::rnea_derivatives()`], O(n · depth)),
//! - `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂v = −M⁻¹ ∂τ/∂v` (two nv × nv products), `∂q̈/∂τ = M⁻¹`.
//!
//! Conventions as [`crate::rnea_derivatives`](mod@crate::rnea_derivatives): row r = q̈_r, column c = input c, q in the
//! tangent space (`q ⊕ ε e_c` by [`crate::integrate`]), external forces held in their joint
//! frames, the rotors' armature in M (so in M⁻¹) and nowhere else.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

use crate::data::{Data, check_inputs};
use crate::error::DynamicsError;
use crate::external_force::check_forces;
use crate::minverse;
use crate::model::Model;
use crate::rnea::newton_euler;
use crate::rnea_derivatives::{Options, derivatives};
use crate::spatial::Force;

/// The derivatives of [`crate::aba()`] at (`q`, `v`, `tau`) (lengths nq, nv, nv): writes
/// `data.ddq` (q̈, rad/s² or m/s², equal to ABA's up to round-off), `data.nle`, `data.ddq_dq` (∂q̈/∂q, 1/s² in the tangent space),
/// `data.ddq_dv` (∂q̈/∂v, 1/s), `data.minv` (∂q̈/∂τ = M⁻¹, full and symmetric), and, on the way,
/// `data.dtau_dq`, `data.dtau_dv` at a = q̈ (see [`crate::rnea_derivatives()`]; not
/// `data.mass_matrix`). All nv × nv, row r = q̈_r.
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
    chain(model, data, q, v, tau, None)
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
    chain(model, data, q, v, tau, Some(fext))
}

/// M⁻¹, q̈ = M⁻¹ (τ − N), RNEA's derivatives at a = q̈, and the two products.
fn chain(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) -> Result<(), DynamicsError> {
    minverse(model, data, q)?;
    // N = RNEA at q̈ = 0 on the joint poses minverse just computed at q
    newton_euler(model, data, None, Some(v), None, fext);
    data.nle.copy_from_slice(&data.tau);
    // q̈ = M⁻¹ (τ − N), M⁻¹ symmetric: column by column
    let nv = model.nv();
    let (minv, nle, ddq) = (&data.minv, &data.nle[..nv], &mut data.ddq[..nv]);
    ddq.fill(0.0);
    for (k, (t, n)) in tau[..nv].iter().zip(nle).enumerate() {
        let x = t - n;
        for (d, m) in ddq.iter_mut().zip(minv.col_as_slice(k)) {
            *d += m * x;
        }
    }
    // q̈ leaves `data` while the passes write the rest of it (moving a Vec allocates nothing)
    let ddq = std::mem::take(&mut data.ddq);
    // the poses, subtree table and world inertias at q are minverse's; M is not needed
    let options = Options {
        mass_matrix: false,
        after_minverse: true,
    };
    derivatives(model, data, q, Some((v, &ddq)), fext, options);
    data.ddq = ddq;
    // ∂q̈/∂x = −M⁻¹ ∂τ/∂x
    negated_product(&data.minv, &data.dtau_dq, &mut data.ddq_dq);
    negated_product(&data.minv, &data.dtau_dv, &mut data.ddq_dv);
    Ok(())
}

/// Blocks of at most this size: faer multiplies them with its small-product kernels
/// (nano-gemm, m·n·k ≤ 16³), which allocate nothing; a larger product goes to its general
/// kernel, which allocates a packing buffer on each thread's first call.
const BLOCK: usize = 16;

/// `out = −a b` for square nv × nv matrices, by faer's matrix product (runtime-selected SIMD
/// kernels) on blocks of [`BLOCK`]: at nv = 7 one product, a fifth of the instructions of a
/// dot product per entry; at nv = 38 (TALOS) 27 block products.
fn negated_product(a: &Mat<f64>, b: &Mat<f64>, out: &mut Mat<f64>) {
    let n = a.nrows();
    for c in (0..n).step_by(BLOCK) {
        let cols = BLOCK.min(n - c);
        for r in (0..n).step_by(BLOCK) {
            let rows = BLOCK.min(n - r);
            for k in (0..n).step_by(BLOCK) {
                let depth = BLOCK.min(n - k);
                let accumulate = if k == 0 { Accum::Replace } else { Accum::Add };
                matmul(
                    out.as_mut().submatrix_mut(r, c, rows, cols),
                    accumulate,
                    a.as_ref().submatrix(r, k, rows, depth),
                    b.as_ref().submatrix(k, c, depth, cols),
                    -1.0,
                    Par::Seq,
                );
            }
        }
    }
}
