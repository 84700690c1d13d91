//! Thin SVD of small matrices by one-sided Jacobi (Hestenes) rotations.
//!
//! For the shapes redundancy resolution meets (a 6×7 Jacobian, a 7×7 `M(I − J⁺J)`), faer's
//! general SVD spends most of its time in set-up; plane rotations on the columns are several
//! times faster there and at least as accurate: one-sided Jacobi computes small singular values
//! to high *relative* accuracy, so the exact zeros of a rank-deficient matrix come out at
//! round-off level (≈ ε·σ₁), which is what the rank tolerance of [`crate::Pinv`] relies on.
//!
//! Algorithm, for a tall `W` (r ≥ c; a wide matrix is handled through its transpose): start
//! from `W = A`, `V = I`; sweep over column pairs (p, q), and rotate them so that they become
//! orthogonal (`c = 1/√(1+t²)`, `t` the smaller root of `t² + 2ζt − 1 = 0`,
//! `ζ = (‖w_q‖² − ‖w_p‖²) / (2 w_p·w_q)`), applying the same rotation to V; stop when a sweep
//! finds every pair orthogonal to working precision. Then `σⱼ = ‖wⱼ‖`, `uⱼ = wⱼ / σⱼ`, and
//! `A = U Σ Vᵀ`. Columns are finally sorted by decreasing σ. Allocates nothing: the caller
//! owns every buffer.

use faer::{MatMut, MatRef};

/// Largest number of sweeps before giving up (convergence is quadratic; 6–10 is typical).
pub const MAX_SWEEPS: usize = 40;

/// Matrices whose larger dimension is at most this use the Jacobi SVD.
pub const MAX_JACOBI_DIM: usize = 12;

/// Thin SVD `a = U Σ Vᵀ` of an r×c matrix: writes `sigma` (k = min(r, c), non-increasing),
/// `u` (r×k) and `v` (c×k). The singular vectors of nonzero σ are orthonormal to rounding; on
/// the side computed as `W Σ⁻¹` (U for a tall matrix, V for a wide one) those of σ = 0 are left
/// zero, which the pseudoinverse never uses. `work` must hold max(r, c)·k + k·k + k values.
/// Returns `false` if the sweeps did not converge.
pub fn svd(
    a: MatRef<'_, f64>,
    sigma: &mut [f64],
    u: MatMut<'_, f64>,
    v: MatMut<'_, f64>,
    work: &mut [f64],
) -> bool {
    let (r, c) = (a.nrows(), a.ncols());
    let k = r.min(c);
    let tall = r >= c;
    // W (len × k, column-major in work) holds A (tall) or Aᵀ (wide), Q (k × k) accumulates the
    // rotations: W_final = A Q (tall) or Aᵀ Q (wide)
    let len = r.max(c);
    let (w, rest) = work.split_at_mut(len * k);
    let (q, norms) = rest.split_at_mut(k * k);
    let norms = &mut norms[..k];
    for j in 0..k {
        for i in 0..len {
            w[j * len + i] = if tall { a[(i, j)] } else { a[(j, i)] };
        }
        for i in 0..k {
            q[j * k + i] = if i == j { 1.0 } else { 0.0 };
        }
    }

    // a pair counts as orthogonal when |w_p·w_q| ≤ len·ε‖w_p‖‖w_q‖: the rounding error of the
    // dot product itself, so that a column of round-off (a zero singular value) settles too
    let tolerance = len as f64 * f64::EPSILON;
    // a column below ε‖A‖_F is a zero singular value at round-off level: in a rank-deficient
    // matrix it lies in the span of the others and rotating it only shrinks it without end
    let negligible = f64::EPSILON * f64::EPSILON * w.iter().map(|x| x * x).sum::<f64>();
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..k {
            for s in p + 1..k {
                let (wp, ws) = column_pair(w, len, p, s);
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..len {
                    alpha += wp[i] * wp[i];
                    beta += ws[i] * ws[i];
                    gamma += wp[i] * ws[i];
                }
                if gamma == 0.0
                    || alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= tolerance * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                for i in 0..len {
                    let (x, y) = (wp[i], ws[i]);
                    wp[i] = cs * x - sn * y;
                    ws[i] = sn * x + cs * y;
                }
                let (qp, qs) = column_pair(q, k, p, s);
                for i in 0..k {
                    let (x, y) = (qp[i], qs[i]);
                    qp[i] = cs * x - sn * y;
                    qs[i] = sn * x + cs * y;
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }

    // σⱼ = ‖wⱼ‖ in decreasing order (selection sort on k ≤ 12 indices, no allocation)
    for (j, norm) in norms.iter_mut().enumerate() {
        *norm = w[j * len..(j + 1) * len]
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
    }
    for slot in 0..k {
        let mut best = slot;
        for j in slot + 1..k {
            if norms[j] > norms[best] {
                best = j;
            }
        }
        if best != slot {
            norms.swap(slot, best);
            swap_columns(w, len, slot, best);
            swap_columns(q, k, slot, best);
        }
    }
    // tall: U = W Σ⁻¹ (r×k), V = Q (c×k); wide: U = Q, V = W Σ⁻¹
    let (mut wn, mut qn) = if tall { (u, v) } else { (v, u) };
    for j in 0..k {
        let sj = norms[j];
        sigma[j] = sj;
        let scale = if sj > 0.0 { 1.0 / sj } else { 0.0 };
        for i in 0..len {
            wn[(i, j)] = w[j * len + i] * scale;
        }
        for i in 0..k {
            qn[(i, j)] = q[j * k + i];
        }
    }
    converged
}

/// Two distinct columns `p < s` of a column-major buffer with `len` rows, both mutable.
fn column_pair(buf: &mut [f64], len: usize, p: usize, s: usize) -> (&mut [f64], &mut [f64]) {
    debug_assert!(p < s);
    let (head, tail) = buf.split_at_mut(s * len);
    (&mut head[p * len..(p + 1) * len], &mut tail[..len])
}

fn swap_columns(buf: &mut [f64], len: usize, a: usize, b: usize) {
    for i in 0..len {
        buf.swap(a * len + i, b * len + i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn check(a: &Mat<f64>) {
        let (r, c) = (a.nrows(), a.ncols());
        let k = r.min(c);
        let mut sigma = vec![0.0; k];
        let mut u = Mat::zeros(r, k);
        let mut v = Mat::zeros(c, k);
        let mut work = vec![0.0; r.max(c) * k + k * k + k];
        assert!(svd(
            a.as_ref(),
            &mut sigma,
            u.as_mut(),
            v.as_mut(),
            &mut work
        ));
        // A = U Σ Vᵀ, Vᵀ V = I, σ non-increasing, and σ matches faer's
        let scale = sigma[0].max(1.0);
        for i in 0..r {
            for j in 0..c {
                let x: f64 = (0..k).map(|l| u[(i, l)] * sigma[l] * v[(j, l)]).sum();
                assert!((x - a[(i, j)]).abs() < 1e-14 * scale, "reconstruction");
            }
        }
        // the singular vectors of nonzero σ are orthonormal (on the W Σ⁻¹ side those of σ = 0
        // are left zero; the pseudoinverse never uses them)
        let kept = sigma.iter().filter(|s| **s > 1e-12 * scale).count();
        for (m, mat) in [(c, &v), (r, &u)] {
            for p in 0..kept {
                for q in 0..kept {
                    let d: f64 = (0..m).map(|i| mat[(i, p)] * mat[(i, q)]).sum();
                    assert!(
                        (d - if p == q { 1.0 } else { 0.0 }).abs() < 1e-14,
                        "orthonormal"
                    );
                }
            }
        }
        assert!(sigma.windows(2).all(|w| w[0] >= w[1]));
        let reference = a.singular_values().unwrap();
        for (s, t) in sigma.iter().zip(&reference) {
            assert!((s - t).abs() < 1e-13 * scale, "{s} vs {t}");
        }
    }

    #[test]
    fn tall_wide_square_and_rank_deficient() {
        let f = |r: usize, c: usize, seed: usize| {
            Mat::from_fn(r, c, |i, j| {
                (((i * 7 + j * 13 + seed * 5) % 11) as f64 - 5.0) / 3.0
            })
        };
        check(&f(6, 7, 1));
        check(&f(7, 6, 2));
        check(&f(7, 7, 3));
        check(&f(2, 3, 4));
        check(&f(1, 5, 5));
        let mut deficient = f(6, 7, 6);
        for j in 0..7 {
            deficient[(5, j)] = deficient[(0, j)] * 2.0;
        }
        check(&deficient);
        check(&Mat::zeros(3, 4));
    }
}
