//! Dense Cholesky factorisation `M = L Lᵀ` in place, for small joint-space matrices.
//! Allocates nothing; the upper triangle of the factor is left untouched.

use faer::{Mat, MatRef};

/// The matrix was not symmetric positive definite: pivot `column` was not positive.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("matrix not positive definite (pivot {pivot} at column {column})")]
pub struct NotPositiveDefinite {
    /// Column whose pivot failed.
    pub column: usize,
    /// The pivot value found (≤ 0 or NaN).
    pub pivot: f64,
}

/// Copies the lower triangle of `m` into `l` and factors it: afterwards the lower triangle of
/// `l` holds L with `m = L Lᵀ`.
pub fn factor(m: MatRef<'_, f64>, l: &mut Mat<f64>) -> Result<(), NotPositiveDefinite> {
    let n = m.nrows();
    debug_assert_eq!(m.ncols(), n);
    debug_assert_eq!((l.nrows(), l.ncols()), (n, n));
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

/// Solves `L Lᵀ x = b` in place (`x` holds `b` on entry), with `L` from [`factor`].
pub fn solve_in_place(l: &Mat<f64>, x: &mut [f64]) {
    let n = x.len();
    debug_assert_eq!(l.nrows(), n);
    // forward substitution: L y = b
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    // back substitution: Lᵀ x = y
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
}
