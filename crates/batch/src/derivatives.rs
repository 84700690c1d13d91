//! Batch analytical derivatives of the dynamics: [`rbd_core::rnea_derivatives()`] and
//! [`rbd_core::aba_derivatives()`] (with external forces when `fext` is given) on every row.
//!
//! Shapes are row-major: q (B, nq), v, a, τ (B, nv), fext (B, nj, 6) as in
//! [`crate::rnea_with_forces`]; each output (B, nv, nv), row i of a state's matrix = output i,
//! column j = input j, q in the tangent space (`q ⊕ δq` as [`rbd_core::integrate`]).

use faer::Mat;
use rbd_core::Model;

use crate::BatchData;
use crate::driver::{rows, rows_mut, run};
use crate::dynamics::read_forces;
use crate::error::BatchError;

/// A state's nv × nv matrix into its row-major slot.
fn write_rows(m: &Mat<f64>, out: &mut [f64]) {
    let nv = m.ncols();
    for (r, row) in out.chunks_exact_mut(nv).enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = m[(r, c)];
        }
    }
}

/// ∂τ/∂q and ∂τ/∂v of RNEA at every state ([`rbd_core::rnea_derivatives()`], or
/// [`rbd_core::rnea_derivatives_with_forces`] with `fext`): q (B, nq), v and a (B, nv), fext
/// (B, nj, 6) or `None` in; `dtau_dq`, `dtau_dv` (B, nv, nv) out, N·m per rad and N·m·s per rad.
#[allow(clippy::too_many_arguments)]
pub fn rnea_derivatives(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[f64]>,
    dtau_dq: &mut [f64],
    dtau_dv: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv, nj) = (model.nq(), model.nv(), model.joints().len());
    let outputs = [
        rows_mut("dtau_dq", dtau_dq, nv * nv),
        rows_mut("dtau_dv", dtau_dv, nv * nv),
    ];
    let inputs = [rows("q", q, nq), rows("v", v, nv), rows("a", a, nv)];
    let write = |w: &mut crate::Workspace, [dq, dv]: [&mut [f64]; 2]| {
        write_rows(&w.data.dtau_dq, dq);
        write_rows(&w.data.dtau_dv, dv);
    };
    match fext {
        None => run(model, data, inputs, outputs, |w, [q, v, a], out| {
            rbd_core::rnea_derivatives(model, &mut w.data, q, v, a);
            write(w, out);
            Ok(())
        }),
        Some(fext) => {
            let [q, v, a] = inputs;
            run(
                model,
                data,
                [q, v, a, rows("fext", fext, 6 * nj)],
                outputs,
                |w, [q, v, a, f], out| {
                    let f = read_forces(&mut w.forces, f);
                    rbd_core::rnea_derivatives_with_forces(model, &mut w.data, q, v, a, f);
                    write(w, out);
                    Ok(())
                },
            )
        }
    }
}

/// ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of ABA at every state ([`rbd_core::aba_derivatives()`], or
/// [`rbd_core::aba_derivatives_with_forces`] with `fext`): q (B, nq), v and τ (B, nv), fext
/// (B, nj, 6) or `None` in; `ddq_dq`, `ddq_dv`, `minv` (B, nv, nv) out.
///
/// [`BatchError::Dynamics`] names the first state (row) whose mass matrix is singular.
#[allow(clippy::too_many_arguments)]
pub fn aba_derivatives(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[f64]>,
    ddq_dq: &mut [f64],
    ddq_dv: &mut [f64],
    minv: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv, nj) = (model.nq(), model.nv(), model.joints().len());
    let outputs = [
        rows_mut("ddq_dq", ddq_dq, nv * nv),
        rows_mut("ddq_dv", ddq_dv, nv * nv),
        rows_mut("minv", minv, nv * nv),
    ];
    let inputs = [rows("q", q, nq), rows("v", v, nv), rows("tau", tau, nv)];
    let write = |w: &mut crate::Workspace, [dq, dv, mi]: [&mut [f64]; 3]| {
        write_rows(&w.data.ddq_dq, dq);
        write_rows(&w.data.ddq_dv, dv);
        write_rows(&w.data.minv, mi);
    };
    match fext {
        None => run(model, data, inputs, outputs, |w, [q, v, t], out| {
            rbd_core::aba_derivatives(model, &mut w.data, q, v, t)?;
            write(w, out);
            Ok(())
        }),
        Some(fext) => {
            let [q, v, t] = inputs;
            run(
                model,
                data,
                [q, v, t, rows("fext", fext, 6 * nj)],
                outputs,
                |w, [q, v, t, f], out| {
                    let f = read_forces(&mut w.forces, f);
                    rbd_core::aba_derivatives_with_forces(model, &mut w.data, q, v, t, f)?;
                    write(w, out);
                    Ok(())
                },
            )
        }
    }
}
