//! Full-row-rank minors of an m×n task Jacobian (m ≤ n) and the manipulability measure,
//! paper Eq. 22: `w = √det(J Jᵀ) = (Σ_i δ_i²)^½` (Cauchy–Binet), with `δ_i` the C(n, m)
//! determinants of the m×m matrices made of m of J's columns.
//!
//! The zero sets of the minors separate the *aspects* of the arm (see [`crate::aspect`]).
//!
//! **Sign convention.** A minor is the determinant of the chosen columns *in the order listed*
//! in its column set, so its sign depends on that order:
//! - [`MinorOrdering::Lexicographic`]: the C(n, m) increasing column sets in lexicographic
//!   order — for a 2×3 Jacobian `{0,1}, {0,2}, {1,2}`, i.e. `det[J¹ J²], det[J¹ J³], det[J² J³]`.
//! - [`MinorOrdering::Cyclic`] (n = m + 1, one redundant joint — the paper's case): minor `k`
//!   takes the m columns starting at column `k` and wrapping around — for 2×3
//!   `[0,1], [1,2], [2,0]`, i.e. the paper's `δ₁ = det[J¹ J²]`, `δ₂ = det[J² J³]`,
//!   `δ₃ = det[J³ J¹] = −det[J¹ J³]` (Eqs. 24–26).
//!
//! Every minor's column set is stored with its value ([`FullRowRankMinors::columns`]).
//! Computing the minors allocates nothing; the workspace is sized once by its constructor.

use faer::MatRef;

use crate::determinant::{MAX_MINOR_SIZE, SmallMatrix, determinant_in_place};
use crate::error::JacobianError;

/// Most minors a [`FullRowRankMinors`] agrees to enumerate (C(n, m) grows fast).
pub const MAX_MINOR_COUNT: usize = 1_000_000;

/// Binomial coefficient C(n, k) (`None` on overflow of `usize`).
pub fn binomial(n: usize, k: usize) -> Option<usize> {
    if k > n {
        return Some(0);
    }
    let k = k.min(n - k);
    let mut c: usize = 1;
    for i in 0..k {
        // c · (n − i) / (i + 1) stays an integer at every step
        c = c.checked_mul(n - i)? / (i + 1);
    }
    Some(c)
}

/// The order (and hence the signs) in which [`FullRowRankMinors`] lists the minors; see the
/// [module documentation](self).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MinorOrdering {
    /// All C(n, m) increasing column sets, lexicographic order.
    Lexicographic,
    /// n = m + 1 only: minor `k` = det of columns `k, k+1, …, k+m−1` (mod n), `k = 0…n−1`.
    Cyclic,
}

/// Workspace and result for the full-row-rank minors `δ_i` of an m×n matrix: each minor tagged
/// with its column set (0-based joint indices). Minors of a Jacobian whose rows are m/s or
/// rad/s per joint speed carry the product of the rows' units.
#[derive(Clone, Debug)]
pub struct FullRowRankMinors {
    rows: usize,
    cols: usize,
    ordering: MinorOrdering,
    /// Column set of minor `k` at `columns[k*rows .. (k+1)*rows]`.
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl FullRowRankMinors {
    /// Workspace for the C(n, m) minors of an m×n matrix (1 ≤ m ≤ min(n, 6)), lexicographic
    /// column sets.
    pub fn lexicographic(m: usize, n: usize) -> Result<Self, JacobianError> {
        let count = check_size(m, n)?;
        let mut columns = Vec::with_capacity(count * m);
        let mut set: Vec<usize> = (0..m).collect();
        loop {
            columns.extend_from_slice(&set);
            // next combination: bump the rightmost entry that can move, reset those after it
            let Some(k) = (0..m).rev().find(|&k| set[k] < n - m + k) else {
                break;
            };
            set[k] += 1;
            for j in k + 1..m {
                set[j] = set[j - 1] + 1;
            }
        }
        debug_assert_eq!(columns.len(), count * m);
        Ok(Self {
            rows: m,
            cols: n,
            ordering: MinorOrdering::Lexicographic,
            columns,
            values: vec![0.0; count],
        })
    }

    /// Workspace for the n minors of an m×(m+1) matrix in cyclic order (the paper's
    /// `δ₁ = det[J¹ J²], δ₂ = det[J² J³], δ₃ = det[J³ J¹]` for m = 2, n = 3).
    pub fn cyclic(m: usize, n: usize) -> Result<Self, JacobianError> {
        check_size(m, n)?;
        if n != m + 1 {
            return Err(JacobianError::CyclicNeedsOneRedundantColumn { rows: m, cols: n });
        }
        let columns = (0..n)
            .flat_map(|k| (0..m).map(move |j| (k + j) % n))
            .collect();
        Ok(Self {
            rows: m,
            cols: n,
            ordering: MinorOrdering::Cyclic,
            columns,
            values: vec![0.0; n],
        })
    }

    /// Workspace for `ordering`; see [`Self::lexicographic`] and [`Self::cyclic`].
    pub fn new(m: usize, n: usize, ordering: MinorOrdering) -> Result<Self, JacobianError> {
        match ordering {
            MinorOrdering::Lexicographic => Self::lexicographic(m, n),
            MinorOrdering::Cyclic => Self::cyclic(m, n),
        }
    }

    /// Computes every minor of `jacobian` (m×n as given to the constructor) and returns them
    /// in this workspace's order. Allocates nothing.
    pub fn compute(&mut self, jacobian: MatRef<'_, f64>) -> Result<&[f64], JacobianError> {
        let (m, n) = (self.rows, self.cols);
        crate::jacobian::check_shape(
            "jacobian for minors",
            jacobian.nrows(),
            jacobian.ncols(),
            m,
            n,
        )?;
        let mut block: SmallMatrix = [[0.0; MAX_MINOR_SIZE]; MAX_MINOR_SIZE];
        for (set, value) in self.columns.chunks_exact(m).zip(self.values.iter_mut()) {
            // gather the chosen columns, in the set's order, then factorise
            for (c, &col) in set.iter().enumerate() {
                for (r, row) in block.iter_mut().enumerate().take(m) {
                    row[c] = jacobian[(r, col)];
                }
            }
            *value = determinant_in_place(&mut block, m);
        }
        Ok(&self.values)
    }

    /// The minors from the last [`Self::compute`] (zeros before the first).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Column set (0-based joint indices, in determinant order) of minor `k`; `None` if
    /// `k >= self.len()`.
    pub fn columns(&self, k: usize) -> Option<&[usize]> {
        self.columns.get(k * self.rows..(k + 1) * self.rows)
    }

    /// `(column set, value)` of every minor, in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = (&[usize], f64)> + '_ {
        self.columns
            .chunks_exact(self.rows)
            .zip(self.values.iter().copied())
    }

    /// Number of minors: C(n, m) lexicographic, n cyclic.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Never true (m ≥ 1 and n ≥ m); present for API completeness.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// m, the rows of the matrix (task dimension).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// n, the columns of the matrix (joints).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The ordering chosen at construction.
    pub fn ordering(&self) -> MinorOrdering {
        self.ordering
    }

    /// `(Σ δ_i²)^½` over the stored minors. Lexicographic: all minors, so this is the
    /// manipulability `w` of Eq. 22. Cyclic: also all C(m+1, m) = n minors (each set once, up to
    /// sign), so again `w`.
    pub fn manipulability(&self) -> f64 {
        self.values.iter().map(|d| d * d).sum::<f64>().sqrt()
    }
}

fn check_size(m: usize, n: usize) -> Result<usize, JacobianError> {
    if m == 0 || m > n {
        return Err(JacobianError::NotWide { rows: m, cols: n });
    }
    if m > MAX_MINOR_SIZE {
        return Err(JacobianError::TooManyRows {
            rows: m,
            max: MAX_MINOR_SIZE,
        });
    }
    match binomial(n, m) {
        Some(c) if c <= MAX_MINOR_COUNT => Ok(c),
        _ => Err(JacobianError::TooManyMinors {
            rows: m,
            cols: n,
            limit: MAX_MINOR_COUNT,
        }),
    }
}

/// Manipulability `w = √det(J Jᵀ)` of an m×n matrix (m ≤ [`MAX_MINOR_SIZE`], any n), paper
/// Eq. 22 (Yoshikawa). Zero at a singularity; a rounding-negative determinant is read as 0.
/// Units: the product of the rows' units. Allocates nothing.
///
/// Forming J Jᵀ squares the condition number: near a singularity `w` is only accurate to
/// about `√(ε) ‖J‖^m`. [`FullRowRankMinors::manipulability`] (Σ δᵢ² from the minors) does not
/// have that loss and is the one to use close to aspect boundaries.
pub fn manipulability(jacobian: MatRef<'_, f64>) -> Result<f64, JacobianError> {
    let m = jacobian.nrows();
    if m > MAX_MINOR_SIZE {
        return Err(JacobianError::TooManyRows {
            rows: m,
            max: MAX_MINOR_SIZE,
        });
    }
    // J Jᵀ on the stack (symmetric: fill both triangles from one product)
    let mut jjt: SmallMatrix = [[0.0; MAX_MINOR_SIZE]; MAX_MINOR_SIZE];
    for r in 0..m {
        for c in r..m {
            let mut s = 0.0;
            for k in 0..jacobian.ncols() {
                s += jacobian[(r, k)] * jacobian[(c, k)];
            }
            jjt[r][c] = s;
            jjt[c][r] = s;
        }
    }
    Ok(determinant_in_place(&mut jjt, m).max(0.0).sqrt())
}

/// The paper's three minors (Eqs. 24–26) of a 2×3 planar position Jacobian:
/// `[δ₁, δ₂, δ₃] = [det[J¹ J²], det[J² J³], det[J³ J¹]]`, m² per rad² for the 3-link arm.
/// Same values as [`FullRowRankMinors::cyclic`]`(2, 3)`; allocates nothing.
pub fn planar3_paper_minors(jacobian: MatRef<'_, f64>) -> Result<[f64; 3], JacobianError> {
    crate::jacobian::check_shape(
        "planar 2×3 jacobian",
        jacobian.nrows(),
        jacobian.ncols(),
        2,
        3,
    )?;
    let det = |a: usize, b: usize| {
        jacobian[(0, a)] * jacobian[(1, b)] - jacobian[(1, a)] * jacobian[(0, b)]
    };
    Ok([det(0, 1), det(1, 2), det(2, 0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binomials() {
        assert_eq!(binomial(3, 2), Some(3));
        assert_eq!(binomial(7, 6), Some(7));
        assert_eq!(binomial(9, 3), Some(84));
        assert_eq!(binomial(2, 3), Some(0));
        assert_eq!(binomial(60, 30), Some(118_264_581_564_861_424));
    }

    #[test]
    fn lexicographic_column_sets() {
        let m = FullRowRankMinors::lexicographic(2, 4).unwrap();
        let sets: Vec<Vec<usize>> = m.iter().map(|(c, _)| c.to_vec()).collect();
        assert_eq!(
            sets,
            vec![
                vec![0, 1],
                vec![0, 2],
                vec![0, 3],
                vec![1, 2],
                vec![1, 3],
                vec![2, 3]
            ]
        );
        let full = FullRowRankMinors::lexicographic(3, 3).unwrap();
        assert_eq!(full.len(), 1);
        assert_eq!(full.columns(0), Some(&[0, 1, 2][..]));
    }

    #[test]
    fn cyclic_column_sets() {
        let m = FullRowRankMinors::cyclic(2, 3).unwrap();
        assert_eq!(m.columns(0), Some(&[0, 1][..]));
        assert_eq!(m.columns(1), Some(&[1, 2][..]));
        assert_eq!(m.columns(2), Some(&[2, 0][..]));
        assert_eq!(m.columns(3), None);
        assert!(matches!(
            FullRowRankMinors::cyclic(2, 4),
            Err(JacobianError::CyclicNeedsOneRedundantColumn { rows: 2, cols: 4 })
        ));
    }

    #[test]
    fn refuses_bad_sizes() {
        assert!(matches!(
            FullRowRankMinors::lexicographic(3, 2),
            Err(JacobianError::NotWide { .. })
        ));
        assert!(matches!(
            FullRowRankMinors::lexicographic(0, 2),
            Err(JacobianError::NotWide { .. })
        ));
        assert!(matches!(
            FullRowRankMinors::lexicographic(7, 9),
            Err(JacobianError::TooManyRows { .. })
        ));
        assert!(matches!(
            FullRowRankMinors::lexicographic(6, 200),
            Err(JacobianError::TooManyMinors { .. })
        ));
        let mut m = FullRowRankMinors::lexicographic(2, 3).unwrap();
        assert!(matches!(
            m.compute(faer::Mat::<f64>::zeros(2, 4).as_ref()),
            Err(JacobianError::Shape { .. })
        ));
    }
}
