//! Householder QR `T = Q R` of a tall n×m matrix (n ≥ m), and the minimum-norm solution of the
//! wide system `Tᵀ x = b` it gives: `x = Q R⁻ᵀ b` (`Tᵀ⁺ = Q R⁻ᵀ` when T has full column rank).
//! About 2nm² flops, without the squared conditioning of a Cholesky of `TᵀT`. Allocates
//! nothing after [`HouseholderQr::new`].

use faer::{Mat, MatRef};

/// Workspace and factors of a Householder QR of an n×m matrix, n ≥ m.
#[derive(Clone, Debug)]
pub struct HouseholderQr {
    /// R in the upper triangle, the reflector vectors vₖ below it (vₖ[k] = 1 implied).
    qr: Mat<f64>,
    /// βₖ = 2 / ‖vₖ‖².
    beta: Vec<f64>,
}

impl HouseholderQr {
    /// Workspace for an n×m matrix (a wide one, n < m, never factors: see
    /// [`factor`](Self::factor)).
    pub fn new(nrows: usize, ncols: usize) -> Self {
        HouseholderQr {
            qr: Mat::zeros(nrows, ncols),
            beta: vec![0.0; ncols],
        }
    }

    /// Factors `t` (n×m). Returns false if some column is exactly dependent on the ones before
    /// it (a zero or non-finite pivot of R), or if t is wide (n < m, so it cannot have full
    /// column rank): the factors are then unusable.
    pub fn factor(&mut self, t: MatRef<'_, f64>) -> bool {
        let (n, m) = (self.qr.nrows(), self.qr.ncols());
        debug_assert_eq!((t.nrows(), t.ncols()), (n, m));
        if n < m {
            return false;
        }
        self.qr.copy_from(t);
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
        let (n, m) = (self.qr.nrows(), self.qr.ncols());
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

    /// z ← Hₖ z with Hₖ = I − βₖvₖvₖᵀ.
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
}
