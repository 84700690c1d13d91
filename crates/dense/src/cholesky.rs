//! Dense Cholesky factorisation `M = L Lᵀ` of a small SPD matrix and the solves it gives.
//! Allocates nothing; only the lower triangle of the factor is read or written.

use faer::{Mat, MatRef};

/// The matrix was not symmetric positive definite: pivot `column` was not positive.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("matrix not positive definite (pivot {pivot:e} at column {column})")]
pub struct NotPositiveDefinite {
    /// Column whose pivot failed.
    pub column: usize,
    /// The pivot value found (≤ 0 or NaN).
    pub pivot: f64,
}

/// Copies the lower triangle of `m` (n×n) into `l` (n×n, or larger: its leading n×n block) and
/// factors it: afterwards the lower triangle of that block holds L with `m = L Lᵀ`.
/// Left-looking, about n³/6 multiply-adds.
pub fn factor(m: MatRef<'_, f64>, l: &mut Mat<f64>) -> Result<(), NotPositiveDefinite> {
    let n = m.nrows();
    debug_assert_eq!(m.ncols(), n);
    debug_assert!(l.nrows() >= n && l.ncols() >= n);
    for j in 0..n {
        for i in j..n {
            l[(i, j)] = m[(i, j)];
        }
    }
    // left-looking: column j from the columns before it
    for j in 0..n {
        let mut pivot = l[(j, j)];
        for k in 0..j {
            pivot -= l[(j, k)] * l[(j, k)];
        }
        // also refuses NaN
        if pivot.is_nan() || pivot <= 0.0 {
            return Err(NotPositiveDefinite { column: j, pivot });
        }
        let d = pivot.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = l[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place (`x` holds `b` on entry), with `L` from [`factor`] (the leading
/// `x.len()` × `x.len()` block of `l`).
pub fn solve_in_place(l: &Mat<f64>, x: &mut [f64]) {
    solve_lower_in_place(l, x);
    solve_lower_transpose_in_place(l, x);
}

/// Solves `L y = b` in place (forward substitution), reading the lower triangle of `l`.
pub fn solve_lower_in_place(l: &Mat<f64>, x: &mut [f64]) {
    debug_assert!(l.nrows() >= x.len());
    for i in 0..x.len() {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
}

/// Solves `Lᵀ x = y` in place (back substitution), reading the lower triangle of `l`.
pub fn solve_lower_transpose_in_place(l: &Mat<f64>, x: &mut [f64]) {
    debug_assert!(l.nrows() >= x.len());
    for i in (0..x.len()).rev() {
        let mut s = x[i];
        for k in i + 1..x.len() {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// M = A Aᵀ + I for a fixed A with entries in [−1, 1].
    fn spd(n: usize) -> Mat<f64> {
        let a = Mat::from_fn(n, n, |i, j| (((i * 7 + j * 3) % 11) as f64 / 5.0) - 1.0);
        &a * a.transpose() + Mat::<f64>::identity(n, n)
    }

    #[test]
    fn factor_reconstructs_and_solves() {
        for n in [1, 2, 7, 25] {
            let m = spd(n);
            let mut l = Mat::zeros(n, n);
            factor(m.as_ref(), &mut l).unwrap();
            let lower = Mat::from_fn(n, n, |i, j| if i >= j { l[(i, j)] } else { 0.0 });
            let back = &lower * lower.transpose();
            let scale = (0..n).map(|i| m[(i, i)]).fold(1.0, f64::max);
            for i in 0..n {
                for j in 0..n {
                    assert!((back[(i, j)] - m[(i, j)]).abs() <= 1e-13 * scale);
                }
            }
            let b: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
            let mut x = b.clone();
            solve_in_place(&l, &mut x);
            for i in 0..n {
                let r: f64 = (0..n).map(|k| m[(i, k)] * x[k]).sum::<f64>() - b[i];
                assert!(r.abs() <= 1e-12 * scale, "n = {n}: residual {r:e}");
            }
        }
    }

    #[test]
    fn refuses_indefinite_and_nan() {
        let mut l = Mat::zeros(2, 2);
        let indefinite = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 2.0 });
        let e = factor(indefinite.as_ref(), &mut l).unwrap_err();
        assert_eq!(e.column, 1);
        assert!(e.pivot < 0.0);
        let nan = Mat::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
        assert_eq!(factor(nan.as_ref(), &mut l).unwrap_err().column, 0);
    }
}
