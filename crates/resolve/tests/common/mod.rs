//! Shared test helpers: random SPD inertia, random Jacobians and states, and independent dense
//! reference formulas on nalgebra (inverses of full-rank matrices only; no nalgebra SVD).
#![allow(dead_code)]

use faer::{Mat, MatRef};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// One random instant.
#[derive(Clone, Debug)]
pub struct Case {
    pub n: usize,
    pub m: usize,
    pub inertia: Mat<f64>,
    pub nonlinear: Vec<f64>,
    pub jacobian: Mat<f64>,
    pub bias: Vec<f64>,
    pub task: Vec<f64>,
    pub velocity: Vec<f64>,
}

impl Case {
    pub fn inputs(&self) -> rbd_resolve::Inputs<'_> {
        rbd_resolve::Inputs {
            inertia: self.inertia.as_ref(),
            nonlinear: &self.nonlinear,
            jacobian: self.jacobian.as_ref(),
            bias: &self.bias,
            task_acceleration: &self.task,
            velocity: &self.velocity,
        }
    }

    /// r = ẍ_cmd − J̇q̇.
    pub fn r(&self) -> Vec<f64> {
        self.task
            .iter()
            .zip(&self.bias)
            .map(|(x, b)| x - b)
            .collect()
    }
}

/// M = AAᵀ + 0.2 I from n² entries in [-1, 1].
pub fn spd(n: usize, a: &[f64]) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| {
        let mut s: f64 = (0..n).map(|k| a[i * n + k] * a[j * n + k]).sum();
        if i == j {
            s += 0.2;
        }
        s
    })
}

/// Random cases: n = 3…8, m = 1…min(6, n − 1), entries uniform in [-1, 1] (N, J̇q̇, ẍ scaled).
pub fn case() -> impl Strategy<Value = Case> {
    sized_case(3..=8, |n| 1..=(n - 1).min(6))
}

/// Random cases with n in `joints` and m in `rows(n)`, entries as in [`case`].
pub fn sized_case(
    joints: std::ops::RangeInclusive<usize>,
    rows: fn(usize) -> std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Case> {
    joints
        .prop_flat_map(move |n| (Just(n), rows(n)))
        .prop_flat_map(|(n, m)| {
            let u = || -1.0f64..1.0;
            (
                Just(n),
                Just(m),
                prop::collection::vec(u(), n * n),
                prop::collection::vec(u(), n),
                prop::collection::vec(u(), m * n),
                prop::collection::vec(u(), m),
                prop::collection::vec(u(), m),
                prop::collection::vec(u(), n),
            )
        })
        .prop_map(|(n, m, a, nl, j, b, x, v)| Case {
            n,
            m,
            inertia: spd(n, &a),
            nonlinear: nl.iter().map(|v| 5.0 * v).collect(),
            jacobian: Mat::from_fn(m, n, |i, k| j[i * n + k]),
            bias: b,
            task: x.iter().map(|v| 3.0 * v).collect(),
            velocity: v.iter().map(|v| 2.0 * v).collect(),
        })
}

pub fn na(a: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

pub fn nv(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

/// σ_min/σ_max of a full-row-rank J via the eigenvalues of JJᵀ (nalgebra symmetric eigen).
pub fn row_condition_inverse(j: MatRef<'_, f64>) -> f64 {
    let j = na(j);
    let e = (&j * j.transpose()).symmetric_eigenvalues();
    let (lo, hi) = e
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    (lo.max(0.0) / hi).sqrt()
}

/// Weighted inverse W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹ by explicit inverses (Eq. 10, 13).
pub fn weighted_inverse(w: &DMatrix<f64>, j: &DMatrix<f64>) -> DMatrix<f64> {
    let wi = w.clone().try_inverse().expect("W invertible");
    let g = (j * &wi * j.transpose())
        .try_inverse()
        .expect("JW⁻¹Jᵀ invertible");
    wi * j.transpose() * g
}

/// Minimiser of ‖Mθ̈ + N‖ subject to Jθ̈ = r, by the KKT system [MᵀM Jᵀ; J 0].
pub fn min_torque_kkt(c: &Case) -> DVector<f64> {
    let (n, m) = (c.n, c.m);
    let mm = na(c.inertia.as_ref());
    let j = na(c.jacobian.as_ref());
    let mut k = DMatrix::zeros(n + m, n + m);
    k.view_mut((0, 0), (n, n))
        .copy_from(&(mm.transpose() * &mm));
    k.view_mut((0, n), (n, m)).copy_from(&j.transpose());
    k.view_mut((n, 0), (m, n)).copy_from(&j);
    let mut rhs = DVector::zeros(n + m);
    rhs.rows_mut(0, n)
        .copy_from(&(-(mm.transpose() * nv(&c.nonlinear))));
    rhs.rows_mut(n, m).copy_from(&nv(&c.r()));
    let sol = k.lu().solve(&rhs).expect("KKT solvable");
    sol.rows(0, n).into_owned()
}

pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// max |a − b| / (scale) with scale = max(‖b‖∞, floor).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |e, (x, y)| e.max((x - y).abs()))
        / scale
}

/// ‖M θ̈ + N‖.
pub fn torque_norm(c: &Case, qdd: &[f64]) -> f64 {
    let t = na(c.inertia.as_ref()) * nv(qdd) + nv(&c.nonlinear);
    t.norm()
}
