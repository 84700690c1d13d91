//! Householder QR `T = Q R` of a tall n×m matrix (n ≥ m), and the minimum-norm solution of the
//! wide system `Tᵀ x = b` it gives: `x = Q R⁻ᵀ b` (`Tᵀ⁺ = Q R⁻ᵀ` when T has full column rank),
//! the least-squares solution of the tall system `T x ≈ b` (`x = R⁻¹ (Qᵀb)[..m]`), and products
//! with Q (whose last n − m columns are an orthonormal basis of the complement of range T).
//! About 2nm² flops, without the squared conditioning of a Cholesky of `TᵀT`. A workspace
//! sized for m columns also factors matrices with fewer. Allocates nothing after
//! [`HouseholderQr::new`].

use faer::{Mat, MatRef};

/// Workspace and factors of a Householder QR of an n×m matrix, n ≥ m.
#[derive(Clone, Debug)]
pub struct HouseholderQr {
    /// R in the upper triangle, the reflector vectors vₖ below it (vₖ[k] = 1 implied).
    qr: Mat<f64>,
    /// βₖ = 2 / ‖vₖ‖².
    beta: Vec<f64>,
    /// Columns of the last factored matrix (≤ the capacity).
    cols: usize,
}

impl HouseholderQr {
    /// Workspace for n×m matrices, or n×k with k < m (a wide one, n < m, never factors: see
    /// [`factor`](Self::factor)).
    pub fn new(nrows: usize, ncols: usize) -> Self {
        HouseholderQr {
            qr: Mat::zeros(nrows, ncols),
            beta: vec![0.0; ncols],
            cols: ncols,
        }
    }

    /// Factors `t` (n×k, k ≤ the m of [`new`](Self::new)). Returns false if some column is
    /// exactly dependent on the ones before it (a zero or non-finite pivot of R), or if t is
    /// wide (n < k, so it cannot have full column rank): the factors are then unusable.
    pub fn factor(&mut self, t: MatRef<'_, f64>) -> bool {
        let n = self.qr.nrows();
        let m = t.ncols();
        debug_assert!(t.nrows() == n && m <= self.qr.ncols());
        self.cols = m;
        if n < m {
            return false;
        }
        if m == self.qr.ncols() {
            self.qr.copy_from(t);
        } else {
            self.qr.as_mut().subcols_mut(0, m).copy_from(t);
        }
        let qr = &mut self.qr;
        for k in 0..m {
            // reflector taking column k (rows k..n) to −sign(a_kk)‖·‖ e_k
            let norm = (k..n).map(|i| qr[(i, k)] * qr[(i, k)]).sum::<f64>().sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                return false;
            }
            let akk = qr[(k, k)];
            let alpha = if akk > 0.0 { -norm } else { norm };
            let v0 = akk - alpha;
            // v = (1, a_{k+1,k}/v0, …): βₖ = 2/‖v‖² = −v0/alpha
            for i in k + 1..n {
                qr[(i, k)] /= v0;
            }
            self.beta[k] = -v0 / alpha;
            qr[(k, k)] = alpha;
            // apply H = I − βvvᵀ to the remaining columns
            for j in k + 1..m {
                let mut s = qr[(k, j)];
                for i in k + 1..n {
                    s += qr[(i, k)] * qr[(i, j)];
                }
                s *= self.beta[k];
                qr[(k, j)] -= s;
                for i in k + 1..n {
                    let vik = qr[(i, k)];
                    qr[(i, j)] -= s * vik;
                }
            }
        }
        true
    }

    /// `x = Q R⁻ᵀ b` (b length m, x length n) from the last successful [`factor`](Self::factor)
    /// of T: the minimum-norm solution of `Tᵀ x = b`. O(nm).
    pub fn solve_transpose_min_norm(&self, b: &[f64], x: &mut [f64]) {
        let (n, m) = (self.qr.nrows(), self.cols);
        debug_assert_eq!((b.len(), x.len()), (m, n));
        // Rᵀ y = b (forward substitution) into x[..m], then x = Q [y; 0]
        for i in 0..m {
            let mut acc = b[i];
            for (k, xk) in x[..i].iter().enumerate() {
                acc -= self.qr[(k, i)] * xk;
            }
            x[i] = acc / self.qr[(i, i)];
        }
        x[m..].iter_mut().for_each(|v| *v = 0.0);
        for k in (0..m).rev() {
            self.reflect(k, x);
        }
    }

    /// `x = R⁻¹ (Qᵀb)[..m]` (b length n, x length m) from the last successful
    /// [`factor`](Self::factor) of T: the least-squares solution of `T x ≈ b`. `b` is
    /// overwritten with `Qᵀb` (its last n − m entries are the residual in the complement of range T).
    /// O(nm).
    pub fn solve_least_squares(&self, b: &mut [f64], x: &mut [f64]) {
        let (n, m) = (self.qr.nrows(), self.cols);
        debug_assert_eq!((b.len(), x.len()), (n, m));
        // Qᵀ = H_{m−1} ⋯ H₀, then back substitution R x = (Qᵀb)[..m]
        for k in 0..m {
            self.reflect(k, b);
        }
        for i in (0..m).rev() {
            let mut acc = b[i];
            for (k, xk) in x.iter().enumerate().take(m).skip(i + 1) {
                acc -= self.qr[(i, k)] * xk;
            }
            x[i] = acc / self.qr[(i, i)];
        }
    }

    /// `z ← Q z` (z length n) with `Q = H₀ ⋯ H_{m−1}` of the last [`factor`](Self::factor):
    /// `Q eⱼ` for j ≥ m is a unit vector orthogonal to range T. O(nm).
    pub fn apply_q(&self, z: &mut [f64]) {
        debug_assert_eq!(z.len(), self.qr.nrows());
        for k in (0..self.cols).rev() {
            self.reflect(k, z);
        }
    }

    /// z ← Hₖ z with Hₖ = I − βₖvₖvₖᵀ. Inlined into every caller: with four callers the
    /// compiler stopped inlining it, which cost a 7-joint inertia-weighted step ≈ 0.2 %.
    #[inline(always)]
    fn reflect(&self, k: usize, z: &mut [f64]) {
        let mut s = z[k];
        for (i, zi) in z.iter().enumerate().skip(k + 1) {
            s += self.qr[(i, k)] * zi;
        }
        s *= self.beta[k];
        z[k] -= s;
        for (i, zi) in z.iter_mut().enumerate().skip(k + 1) {
            *zi -= s * self.qr[(i, k)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_norm_solution_of_the_wide_system() {
        let (n, m) = (7, 4);
        let t = Mat::from_fn(n, m, |i, j| {
            ((i * 5 + j * 3) % 7) as f64 - 3.0 + (i == j) as u8 as f64
        });
        let mut qr = HouseholderQr::new(n, m);
        assert!(qr.factor(t.as_ref()));
        let b = [1.0, -0.5, 2.0, 0.25];
        let mut x = [0.0; 7];
        qr.solve_transpose_min_norm(&b, &mut x);
        // Tᵀ x = b, and x lies in the range of T (minimum norm): x = T (TᵀT)⁻¹ b
        for j in 0..m {
            let r: f64 = (0..n).map(|i| t[(i, j)] * x[i]).sum::<f64>() - b[j];
            assert!(r.abs() < 1e-12, "residual {r:e}");
        }
        let g = t.transpose() * &t;
        let mut l = Mat::zeros(m, m);
        crate::cholesky::factor(g.as_ref(), &mut l).unwrap();
        let mut y = b;
        crate::cholesky::solve_in_place(&l, &mut y);
        let want = &t * Mat::from_fn(m, 1, |i, _| y[i]);
        for i in 0..n {
            assert!((x[i] - want[(i, 0)]).abs() < 1e-12);
        }
        let dependent = Mat::from_fn(n, 2, |i, j| if j == 0 { i as f64 } else { 0.0 });
        assert!(!HouseholderQr::new(n, 2).factor(dependent.as_ref()));
        let wide = Mat::from_fn(2, 3, |i, j| (i + 2 * j) as f64 + 1.0);
        assert!(!HouseholderQr::new(2, 3).factor(wide.as_ref()));
    }

    #[test]
    fn least_squares_and_the_orthogonal_complement() {
        let (n, m) = (7, 3);
        let t = Mat::from_fn(n, m, |i, j| {
            ((i * 3 + j * 5) % 7) as f64 - 2.5 + 2.0 * (i == j) as u8 as f64
        });
        // a workspace for more columns factors fewer
        let mut qr = HouseholderQr::new(n, 5);
        assert!(qr.factor(t.as_ref()));
        let b0 = [1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 2.0];
        let mut b = b0;
        let mut x = [0.0; 3];
        qr.solve_least_squares(&mut b, &mut x);
        // normal equations: Tᵀ(Tx − b) = 0
        for j in 0..m {
            let g: f64 = (0..n)
                .map(|i| t[(i, j)] * ((0..m).map(|k| t[(i, k)] * x[k]).sum::<f64>() - b0[i]))
                .sum();
            assert!(g.abs() < 1e-12, "normal equation {j}: {g:e}");
        }
        // Q e_j, j ≥ m: orthonormal and orthogonal to every column of T
        let basis: Vec<Vec<f64>> = (m..n)
            .map(|j| {
                let mut z = vec![0.0; n];
                z[j] = 1.0;
                qr.apply_q(&mut z);
                z
            })
            .collect();
        for (a, za) in basis.iter().enumerate() {
            for (c, zc) in basis.iter().enumerate() {
                let d: f64 = za.iter().zip(zc).map(|(p, q)| p * q).sum();
                assert!((d - (a == c) as u8 as f64).abs() < 1e-14);
            }
            for j in 0..m {
                let d: f64 = (0..n).map(|i| t[(i, j)] * za[i]).sum();
                assert!(d.abs() < 1e-13, "{d:e}");
            }
        }
    }
}
