//! The analytical derivatives of the dynamics, Pinocchio's `computeRNEADerivatives` and
//! `computeABADerivatives` in snake case: one state (1-D inputs) or a batch (2-D inputs, one
//! state per row), the `rbd_batch` functions of the same name through [`batched`].

use pyo3::prelude::*;

use crate::batch::{Arg, batched};
use crate::model::{Data, Model};

/// Registers the functions of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(aba_derivatives, m)?)?;
    Ok(())
}

/// The `fext=` argument: (nj, 6) for one state, (B, nj, 6) for a batch.
fn forces<'a, 'py>(model: &Bound<'py, Model>, fext: &'a Bound<'py, PyAny>) -> Arg<'a, 'py> {
    Arg::matrix("fext", fext, model.get().inner.joints().len(), 6)
}

type Pair<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);
type Triple<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>);

/// Analytical derivatives of inverse dynamics (Carpentier & Mansard's recursion) at (q, v, a):
/// returns `(dtau_dq, dtau_dv)`, each (nv, nv) or (B, nv, nv), row i = τ_i, column j = input
/// j; ∂τ/∂a is `crba` (M, armature included). q's columns are its tangent space: column j is
/// d τ(integrate(q, ε e_j)) / dε (for a free flyer, a twist of the base in its own frame, as
/// Pinocchio). `fext` (optional) as in `rnea`: forces held constant in their joint frames.
/// Pinocchio: `pin.computeRNEADerivatives(model, data, q, v, a[, fext])` (which also returns
/// M).
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, *, fext=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn rnea_derivatives<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Pair<'py>> {
    let (nq, nv) = (model.get().nq(), model.get().nv());
    model.get().full_only("rnea_derivatives")?;
    let (q, v, a) = (
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("a", a, nv),
    );
    let returns = [(&[nv, nv][..], None), (&[nv, nv][..], None)];
    let [dq, dv] = match fext {
        None => batched(
            model,
            data,
            threads,
            [q, v, a],
            returns,
            |m, d, [q, v, a], [dq, dv]| rbd_batch::rnea_derivatives(m, d, q, v, a, None, dq, dv),
        )?,
        Some(fext) => batched(
            model,
            data,
            threads,
            [q, v, a, forces(model, fext)],
            returns,
            |m, d, [q, v, a, f], [dq, dv]| {
                rbd_batch::rnea_derivatives(m, d, q, v, a, Some(f), dq, dv)
            },
        )?,
    };
    Ok((dq, dv))
}

/// Analytical derivatives of forward dynamics at (q, v, τ): returns `(ddq_dq, ddq_dv, minv)`,
/// each (nv, nv) or (B, nv, nv), row i = q̈_i: ∂q̈/∂q (tangent space, as `rnea_derivatives`),
/// ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ (full and symmetric, armature included), with q̈ = `aba(q, v, τ)`.
/// `fext` (optional) as in `aba`. Raises `rbd.DynamicsError` naming the joint when M is
/// singular. Pinocchio: `pin.computeABADerivatives(model, data, q, v, tau[, fext])`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, *, fext=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn aba_derivatives<'py>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    fext: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Triple<'py>> {
    let (nq, nv) = (model.get().nq(), model.get().nv());
    model.get().full_only("aba_derivatives")?;
    let (q, v, tau) = (
        Arg::new("q", q, nq),
        Arg::new("v", v, nv),
        Arg::new("tau", tau, nv),
    );
    let returns = [
        (&[nv, nv][..], None),
        (&[nv, nv][..], None),
        (&[nv, nv][..], None),
    ];
    let [dq, dv, minv] = match fext {
        None => batched(
            model,
            data,
            threads,
            [q, v, tau],
            returns,
            |m, d, [q, v, t], [dq, dv, mi]| {
                rbd_batch::aba_derivatives(m, d, q, v, t, None, dq, dv, mi)
            },
        )?,
        Some(fext) => batched(
            model,
            data,
            threads,
            [q, v, tau, forces(model, fext)],
            returns,
            |m, d, [q, v, t, f], [dq, dv, mi]| {
                rbd_batch::aba_derivatives(m, d, q, v, t, Some(f), dq, dv, mi)
            },
        )?,
    };
    Ok((dq, dv, minv))
}
