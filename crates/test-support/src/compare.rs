//! Maximum-norm comparisons of slices and faer matrices.

use faer::{Mat, MatRef};

/// Largest |a − b| over two equal-length sequences (panics on a length mismatch).
pub fn max_abs_diff(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> f64 {
    let (a, b): (Vec<f64>, Vec<f64>) = (a.into_iter().collect(), b.into_iter().collect());
    assert_eq!(a.len(), b.len(), "length mismatch");
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Asserts `‖got − want‖∞ ≤ rel · max(1, ‖want‖∞)`: relative agreement, scaled by the size of
/// the quantity, absolute for quantities below 1.
#[track_caller]
pub fn assert_close(what: &str, got: &[f64], want: &[f64], rel: f64) {
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = max_abs_diff(got.iter().copied(), want.iter().copied());
    assert!(
        err <= rel * scale,
        "{what}: max error {err:e} exceeds {rel:e} × {scale}\n got  {got:?}\n want {want:?}"
    );
}

/// ‖a − b‖∞ over all entries of two matrices of the same shape.
pub fn mat_max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    assert_eq!(
        (a.nrows(), a.ncols()),
        (b.nrows(), b.ncols()),
        "shape mismatch"
    );
    max_abs_diff(mat_rows(a), mat_rows(b))
}

/// ‖a‖∞ over all entries.
pub fn mat_max_abs(a: MatRef<'_, f64>) -> f64 {
    mat_rows(a).into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Row-major entries of a faer matrix.
pub fn mat_rows(m: MatRef<'_, f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

/// Row-major entries of nested rows.
pub fn nested(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// A faer matrix from row-major nested rows (panics on ragged rows).
pub fn mat_from_rows(rows: &[Vec<f64>]) -> Mat<f64> {
    let ncols = rows.first().map_or(0, |r| r.len());
    assert!(rows.iter().all(|r| r.len() == ncols), "ragged matrix");
    Mat::from_fn(rows.len(), ncols, |r, c| rows[r][c])
}

/// A column vector as an n×1 faer matrix.
pub fn column(x: &[f64]) -> Mat<f64> {
    Mat::from_fn(x.len(), 1, |r, _| x[r])
}
