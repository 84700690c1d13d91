//! Determinants of small square matrices (m ≤ [`MAX_MINOR_SIZE`]) by LU factorisation with
//! partial pivoting on a stack array (`rbd_dense::determinant`): no allocation, about m³/3
//! multiply-adds.

use faer::MatRef;
pub(crate) use rbd_dense::determinant::{SmallMatrix, determinant_in_place};

use crate::error::JacobianError;

/// Largest m for which minors, determinants and the manipulability are computed (a 6D task).
pub const MAX_MINOR_SIZE: usize = rbd_dense::determinant::MAX_SIZE;

/// Determinant of the square matrix `a` (m × m, m ≤ [`MAX_MINOR_SIZE`]); 1 for a 0×0 matrix.
/// Allocates nothing.
pub fn determinant(a: MatRef<'_, f64>) -> Result<f64, JacobianError> {
    let m = a.nrows();
    if a.ncols() != m {
        return Err(JacobianError::Shape {
            what: "determinant",
            expected_rows: m,
            expected_cols: m,
            found_rows: m,
            found_cols: a.ncols(),
        });
    }
    if m > MAX_MINOR_SIZE {
        return Err(JacobianError::TooManyRows {
            rows: m,
            max: MAX_MINOR_SIZE,
        });
    }
    let mut s: SmallMatrix = [[0.0; MAX_MINOR_SIZE]; MAX_MINOR_SIZE];
    for (r, row) in s.iter_mut().enumerate().take(m) {
        for (c, x) in row.iter_mut().enumerate().take(m) {
            *x = a[(r, c)];
        }
    }
    Ok(determinant_in_place(&mut s, m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    #[test]
    fn known_determinants() {
        // a permutation with one swap and a scaled diagonal
        let a = Mat::from_fn(3, 3, |r, c| match (r, c) {
            (0, 1) => 2.0,
            (1, 0) => 3.0,
            (2, 2) => 5.0,
            _ => 0.0,
        });
        assert_eq!(determinant(a.as_ref()).unwrap(), -30.0);
        let b = Mat::from_fn(2, 2, |r, c| [[1.0, 2.0], [3.0, 4.0]][r][c]);
        assert!((determinant(b.as_ref()).unwrap() + 2.0).abs() < 1e-15);
        let singular = Mat::from_fn(4, 4, |r, c| (r + c) as f64);
        assert!(determinant(singular.as_ref()).unwrap().abs() < 1e-12);
        assert_eq!(determinant(Mat::<f64>::zeros(0, 0).as_ref()).unwrap(), 1.0);
    }

    #[test]
    fn refuses_non_square_and_large() {
        assert!(matches!(
            determinant(Mat::<f64>::zeros(2, 3).as_ref()),
            Err(JacobianError::Shape { .. })
        ));
        assert!(matches!(
            determinant(Mat::<f64>::identity(7, 7).as_ref()),
            Err(JacobianError::TooManyRows { rows: 7, max: 6 })
        ));
    }

    #[test]
    fn six_by_six_matches_product_of_triangular_factors() {
        // det(L U) = Π diag(L) Π diag(U) for triangular L, U
        let l = Mat::from_fn(6, 6, |r, c| {
            if r == c {
                1.0 + r as f64
            } else if r > c {
                0.3 * (r + 2 * c) as f64 - 1.0
            } else {
                0.0
            }
        });
        let u = Mat::from_fn(6, 6, |r, c| {
            if r == c {
                -0.5 - 0.25 * r as f64
            } else if r < c {
                0.7 - 0.2 * (c * r) as f64
            } else {
                0.0
            }
        });
        let expected: f64 = (0..6).map(|k| l[(k, k)] * u[(k, k)]).product();
        let a = &l * &u;
        let d = determinant(a.as_ref()).unwrap();
        assert!(
            (d - expected).abs() <= 1e-12 * expected.abs(),
            "{d} vs {expected}"
        );
    }
}
