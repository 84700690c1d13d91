//! Small products on slices and faer matrices, written out so that they allocate nothing and
//! run without faer's dispatch overhead at n ≤ 40.

use faer::{MatMut, MatRef};

/// `a · b` over two equal-length slices.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean norm `‖a‖₂`.
#[inline]
pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// `y = A x + b`: `a` r×c, `x` length c, `b` and `y` length r.
pub fn mul_add_into(a: MatRef<'_, f64>, x: &[f64], b: &[f64], y: &mut [f64]) {
    debug_assert_eq!((a.nrows(), a.ncols()), (y.len(), x.len()));
    debug_assert_eq!(b.len(), y.len());
    for (i, yi) in y.iter_mut().enumerate() {
        let mut acc = b[i];
        for (k, xk) in x.iter().enumerate() {
            acc += a[(i, k)] * xk;
        }
        *yi = acc;
    }
}

/// The lower triangle of `alpha AᵀA + beta I` into `out` (n×n, `a` r×n); the strict upper
/// triangle of `out` is left untouched.
pub fn gram_lower_into(a: MatRef<'_, f64>, alpha: f64, beta: f64, mut out: MatMut<'_, f64>) {
    let n = a.ncols();
    debug_assert_eq!((out.nrows(), out.ncols()), (n, n));
    for c in 0..n {
        for l in c..n {
            let mut acc = 0.0;
            for k in 0..a.nrows() {
                acc += a[(k, l)] * a[(k, c)];
            }
            out[(l, c)] = alpha * acc + if l == c { beta } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    #[test]
    fn products_against_faer() {
        let a = Mat::from_fn(3, 4, |i, j| (i as f64 + 1.0) * 0.5 - j as f64);
        let x = [1.0, -2.0, 0.5, 3.0];
        let b = [0.1, 0.2, 0.3];
        let mut y = [0.0; 3];
        mul_add_into(a.as_ref(), &x, &b, &mut y);
        let want = &a * Mat::from_fn(4, 1, |i, _| x[i]);
        for i in 0..3 {
            assert!((y[i] - want[(i, 0)] - b[i]).abs() < 1e-14);
        }
        let mut g = Mat::zeros(4, 4);
        gram_lower_into(a.as_ref(), 0.25, 2.0, g.as_mut());
        let want = a.transpose() * &a * 0.25 + Mat::<f64>::identity(4, 4) * 2.0;
        for c in 0..4 {
            for l in c..4 {
                assert!((g[(l, c)] - want[(l, c)]).abs() < 1e-14);
            }
        }
        assert_eq!(dot(&[1.0, 2.0], &[3.0, 4.0]), 11.0);
        assert_eq!(norm(&[3.0, 4.0]), 5.0);
    }
}
