//! Determinants of small square matrices (m ≤ [`MAX_SIZE`]) by LU factorisation with partial
//! pivoting on a stack array: no allocation, about m³/3 multiply-adds.

/// Largest m handled (a 6D task's minors and `J Jᵀ`).
pub const MAX_SIZE: usize = 6;

/// A square matrix of size m ≤ [`MAX_SIZE`] held on the stack, row-major; only the top-left
/// m×m block is used.
pub type SmallMatrix = [[f64; MAX_SIZE]; MAX_SIZE];

/// Determinant of the top-left `m`×`m` block of `a` (m ≤ [`MAX_SIZE`]), destroying `a` (it ends
/// up holding the U factor); 1 for m = 0. Gaussian elimination with partial pivoting:
/// det = ± Π pivots, exactly 0 as soon as a column has no nonzero pivot.
pub fn determinant_in_place(a: &mut SmallMatrix, m: usize) -> f64 {
    debug_assert!(m <= MAX_SIZE);
    let mut det = 1.0;
    for k in 0..m {
        // pivot: the largest |entry| of column k at or below the diagonal
        let mut pivot_row = k;
        for r in k + 1..m {
            if a[r][k].abs() > a[pivot_row][k].abs() {
                pivot_row = r;
            }
        }
        let pivot = a[pivot_row][k];
        if pivot == 0.0 {
            return 0.0;
        }
        if pivot_row != k {
            a.swap(pivot_row, k);
            det = -det;
        }
        det *= pivot;
        // eliminate below the pivot: row_r −= (a_rk / pivot) row_k
        let (upper, lower) = a.split_at_mut(k + 1);
        let pivot_row = &upper[k];
        for row in lower.iter_mut().take(m - k - 1) {
            let factor = row[k] / pivot;
            for (x, p) in row[k + 1..m].iter_mut().zip(&pivot_row[k + 1..m]) {
                *x -= factor * p;
            }
        }
    }
    det
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_scaling_and_singular() {
        let mut a: SmallMatrix = [[0.0; MAX_SIZE]; MAX_SIZE];
        (a[0][1], a[1][0], a[2][2]) = (2.0, 3.0, 5.0);
        assert_eq!(determinant_in_place(&mut a, 3), -30.0);
        let mut s: SmallMatrix = [[0.0; MAX_SIZE]; MAX_SIZE];
        for (r, row) in s.iter_mut().enumerate().take(4) {
            for (c, x) in row.iter_mut().enumerate().take(4) {
                *x = (r + c) as f64;
            }
        }
        assert!(determinant_in_place(&mut s, 4).abs() < 1e-12);
        assert_eq!(determinant_in_place(&mut s, 0), 1.0);
    }
}
