//! Batch centre of mass, centroidal momentum and the joint-torque regressor, each the
//! `rbd-core` function of the same name on every row. Shapes are row-major: q is (B, nq),
//! v and a (B, nv); results world frame (the regressor: rbd's body frames, see
//! [`rbd_core::regressor`]).

use faer::Mat;
use rbd_core::Model;

use crate::BatchData;
use crate::driver::{rows, rows_mut, run};
use crate::error::BatchError;

/// Copies a matrix into a row-major slice of its size.
fn copy_rows(m: &Mat<f64>, out: &mut [f64]) {
    for (r, row) in out.chunks_exact_mut(m.ncols()).enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = m[(r, c)];
        }
    }
}

/// Centre of mass of the moving bodies, world frame, m: q (B, nq) in; (B, 3) out.
pub fn center_of_mass(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        model,
        data,
        [rows("q", q, model.nq())],
        [rows_mut("out", out, 3)],
        |w, [q], [out]| {
            out.copy_from_slice(rbd_core::center_of_mass(model, &mut w.data, q).as_slice());
            Ok(())
        },
    )
}

/// Centre of mass (m), its velocity (m/s) and acceleration (m/s², gravity not included),
/// world frame: q (B, nq), v, a (B, nv) in; three (B, 3) out.
#[allow(clippy::too_many_arguments)]
pub fn center_of_mass_motion(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    com: &mut [f64],
    com_velocity: &mut [f64],
    com_acceleration: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("a", a, nv)],
        [
            rows_mut("com", com, 3),
            rows_mut("com_velocity", com_velocity, 3),
            rows_mut("com_acceleration", com_acceleration, 3),
        ],
        |w, [q, v, a], [c, vc, ac]| {
            let (x, dx, ddx) = rbd_core::center_of_mass_motion(model, &mut w.data, q, v, a);
            c.copy_from_slice(x.as_slice());
            vc.copy_from_slice(dx.as_slice());
            ac.copy_from_slice(ddx.as_slice());
            Ok(())
        },
    )
}

/// CoM Jacobians, 3 × nv, world axes: q (B, nq) in; (B, 3, nv) out, row-major.
pub fn center_of_mass_jacobian(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let nv = model.nv();
    run(
        model,
        data,
        [rows("q", q, model.nq())],
        [rows_mut("out", out, 3 * nv)],
        |w, [q], [out]| {
            copy_rows(
                rbd_core::center_of_mass_jacobian(model, &mut w.data, q),
                out,
            );
            Ok(())
        },
    )
}

/// Centroidal momenta h_g `[linear; angular about the CoM]`, world axes: q (B, nq), v (B, nv)
/// in; (B, 6) out.
pub fn centroidal_momentum(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 6)],
        |w, [q, v], [out]| {
            let h = rbd_core::centroidal_momentum(model, &mut w.data, q, v);
            out.copy_from_slice(h.as_slice());
            Ok(())
        },
    )
}

/// Centroidal momentum matrices A_g (6 × nv, linear rows first): q (B, nq) in; (B, 6, nv)
/// out, row-major.
pub fn centroidal_momentum_matrix(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let nv = model.nv();
    run(
        model,
        data,
        [rows("q", q, model.nq())],
        [rows_mut("out", out, 6 * nv)],
        |w, [q], [out]| {
            copy_rows(
                rbd_core::centroidal_momentum_matrix(model, &mut w.data, q),
                out,
            );
            Ok(())
        },
    )
}

/// Time derivatives Ȧ_g of the centroidal momentum matrix (ḣ_g = A_g a + Ȧ_g v): q (B, nq),
/// v (B, nv) in; (B, 6, nv) out, row-major.
pub fn centroidal_momentum_matrix_dot(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv)],
        [rows_mut("out", out, 6 * nv)],
        |w, [q, v], [out]| {
            copy_rows(
                rbd_core::centroidal_momentum_matrix_dot(model, &mut w.data, q, v),
                out,
            );
            Ok(())
        },
    )
}

/// Joint-torque regressors Y(q, v, a), nv × 10·(nbodies − 1): q (B, nq), v, a (B, nv) in;
/// (B, nv, 10·(nbodies − 1)) out, row-major.
pub fn joint_torque_regressor(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    let columns = rbd_core::regressor::PARAMETERS_PER_BODY * (model.nbodies() - 1);
    run(
        model,
        data,
        [rows("q", q, nq), rows("v", v, nv), rows("a", a, nv)],
        [rows_mut("out", out, nv * columns)],
        |w, [q, v, a], [out]| {
            copy_rows(
                rbd_core::joint_torque_regressor(model, &mut w.data, q, v, a),
                out,
            );
            Ok(())
        },
    )
}
