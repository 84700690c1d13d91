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
//! `A = U Σ Vᵀ`. Columns are finally sorted by decreasing σ.
//!
//! What makes it cheap (issue 26: this SVD was 55 % of a control step):
//!
//! - **Round-robin order.** A sweep visits the pairs in k − 1 rounds of disjoint pairs (the
//!   "circle" tournament; k rounded up to even, the extra column a dummy) instead of row by
//!   row. In the row order every rotation waits for the one before (they share column p), a
//!   chain of two square roots and three divisions per pair; the rotations of one round are
//!   independent, so the processor overlaps them. The order converges as the cyclic one does
//!   (on random Jacobians of the 7-DOF arms 5.4 sweeps against 5.9, as many rotations).
//! - **Norm bookkeeping** (Hestenes, de Rijk): only the dot product `γ = w_p·w_q` is formed per
//!   pair; the squared norms are updated exactly as the rotation changes them,
//!   `α' = α − tγ`, `β' = β + tγ`, recomputed at the start of every sweep (so every convergence
//!   test of a sweep without rotations, the last one, uses exact norms), and recomputed at once
//!   when an update would cancel (the new value below a quarter of the old). σ is always the
//!   exact norm of the final column.
//! - **Fixed lengths.** Columns are arrays of a length L ∈ {4, 8, 12} fixed at compile time
//!   (zero-padded; the padding stays zero under rotations), so dot products and rotations
//!   unroll and run two lanes at a time without bounds checks; the dot products sum even and
//!   odd entries separately, then add the two.
//! - **A square-root-only rotation.** With `d = β − α`, `h = √(d² + 4γ²)`, `m = |d| + h` and
//!   `g = √(2hm)`: `c = m/g`, `s = ±2γ/g` (the sign of d), `tγ = ±2γ²/m`: the same rotation as
//!   the textbook formula above, without the division that forms ζ. The matrix is first scaled
//!   by an exact power of two so that its largest entry lies in [1, 2): `d²` and `γ²` can
//!   neither overflow nor underflow, and σ is scaled back exactly.
//!
//! Allocates nothing: the scratch (under 3 kB) is on the stack.

use faer::{MatMut, MatRef};

/// Largest number of sweeps before giving up (convergence is quadratic; 5–7 is typical).
pub const MAX_SWEEPS: usize = 40;

/// Matrices whose larger dimension is at most this use the Jacobi SVD.
pub const MAX_JACOBI_DIM: usize = 12;

/// Thin SVD `a = U Σ Vᵀ` of an r×c matrix with max(r, c) ≤ [`MAX_JACOBI_DIM`]: writes `sigma`
/// (k = min(r, c), non-increasing), `u` (r×k) and `v` (c×k). The singular vectors of nonzero σ
/// are orthonormal to rounding; on the side computed as `W Σ⁻¹` (U for a tall matrix, V for a
/// wide one) those of σ = 0 are left zero, which the pseudoinverse never uses. Returns `false`
/// if the sweeps did not converge (a non-finite entry).
///
/// # Panics
///
/// If max(r, c) > [`MAX_JACOBI_DIM`] or the outputs have the wrong sizes.
pub fn svd(a: MatRef<'_, f64>, sigma: &mut [f64], u: MatMut<'_, f64>, v: MatMut<'_, f64>) -> bool {
    let (r, c) = (a.nrows(), a.ncols());
    let k = r.min(c);
    let len = r.max(c);
    assert!(
        len <= MAX_JACOBI_DIM,
        "jacobi::svd: {r}×{c} is larger than {MAX_JACOBI_DIM}"
    );
    assert!(
        sigma.len() == k && (u.nrows(), u.ncols()) == (r, k) && (v.nrows(), v.ncols()) == (c, k)
    );
    // the column lengths fixed at compile time: the hot 6×7 / 7×6 shape has its own, whose
    // accumulated rotations (U of the wide matrix, V of the tall one) have columns of exactly 6
    match (len, k) {
        (0..=4, _) => svd_fixed::<4, 4>(a, sigma, u, v),
        (5..=8, 6) => svd_fixed::<8, 6>(a, sigma, u, v),
        (5..=8, _) => svd_fixed::<8, 8>(a, sigma, u, v),
        _ => svd_fixed::<12, 12>(a, sigma, u, v),
    }
}

/// [`svd`] with the columns of W padded to `L` and those of the accumulated rotations to `LQ`
/// (max(r, c) ≤ L, min(r, c) ≤ LQ).
fn svd_fixed<const L: usize, const LQ: usize>(
    a: MatRef<'_, f64>,
    sigma: &mut [f64],
    u: MatMut<'_, f64>,
    v: MatMut<'_, f64>,
) -> bool {
    let (r, c) = (a.nrows(), a.ncols());
    let k = r.min(c);
    let tall = r >= c;
    let len = r.max(c);
    debug_assert!(len <= L && k <= LQ);

    // exact power-of-two scale bringing the largest entry into [1, 2) (1 for a zero matrix)
    let mut amax = 0.0f64;
    for j in 0..c {
        for i in 0..r {
            amax = amax.max(a[(i, j)].abs());
        }
    }
    let exponent = if amax > 0.0 && amax.is_finite() {
        (((amax.to_bits() >> 52) & 0x7ff) as i32 - 1023).clamp(-1021, 1021)
    } else {
        0
    };
    let scale = power_of_two(-exponent);

    // W (k columns of length len) holds A (tall) or Aᵀ (wide), Q (k × k) accumulates the
    // rotations: W_final = A Q (tall) or Aᵀ Q (wide)
    let mut w = [[0.0f64; L]; MAX_JACOBI_DIM];
    let mut q = [[0.0f64; LQ]; MAX_JACOBI_DIM];
    let mut norms = [0.0f64; MAX_JACOBI_DIM];
    for j in 0..k {
        for i in 0..len {
            w[j][i] = scale * if tall { a[(i, j)] } else { a[(j, i)] };
        }
        q[j][j] = 1.0;
    }
    let (w, q, norms) = (&mut w[..k], &mut q[..k], &mut norms[..k]);
    let schedule = RoundRobin::new(k);

    // a pair counts as orthogonal when |w_p·w_q| ≤ len·ε‖w_p‖‖w_q‖: the rounding error of the
    // dot product itself, so that a column of round-off (a zero singular value) settles too
    let tolerance = len as f64 * f64::EPSILON;
    // a column below ε‖A‖_F is a zero singular value at round-off level: in a rank-deficient
    // matrix it lies in the span of the others and rotating it only shrinks it without end
    let negligible = f64::EPSILON * f64::EPSILON * w.iter().map(|x| dot(x, x)).sum::<f64>();
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        // exact squared norms once per sweep; the rotations update them
        for (n, x) in norms.iter_mut().zip(w.iter()) {
            *n = dot(x, x);
        }
        let mut rotated = false;
        for round in 0..schedule.rounds {
            // the round's pairs are disjoint: first every rotation, then every update, so
            // that the pairs' chains of square roots and divisions overlap
            let pairs = schedule.round(round);
            let mut rotations = [Rotation::IDENTITY; MAX_JACOBI_DIM / 2];
            for (rot, &(p, s)) in rotations.iter_mut().zip(pairs) {
                let (p, s) = (usize::from(p), usize::from(s));
                let gamma = dot(&w[p], &w[s]);
                let (alpha, beta) = (norms[p], norms[s]);
                if gamma == 0.0
                    || alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= tolerance * (alpha * beta).sqrt()
                {
                    continue;
                }
                *rot = Rotation::orthogonalising(alpha, beta, gamma);
                rotated = true;
            }
            for (rot, &(p, s)) in rotations.iter().zip(pairs) {
                let (p, s) = (usize::from(p), usize::from(s));
                if rot.sin == 0.0 {
                    continue;
                }
                let (wp, ws) = two_mut(w, p, s);
                rot.apply(wp, ws);
                let (qp, qs) = two_mut(q, p, s);
                rot.apply(qp, qs);
                // ‖w_p‖² falls by tγ, ‖w_s‖² rises by as much; recomputed where that cancels
                let (alpha, beta) = (norms[p] - rot.t_gamma, norms[s] + rot.t_gamma);
                norms[p] = if alpha < 0.25 * norms[p] {
                    dot(wp, wp)
                } else {
                    alpha
                };
                norms[s] = if beta < 0.25 * norms[s] {
                    dot(ws, ws)
                } else {
                    beta
                };
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }

    // σⱼ = ‖wⱼ‖ in decreasing order (selection sort on k ≤ 12 indices, no allocation)
    for (n, x) in norms.iter_mut().zip(w.iter()) {
        *n = dot(x, x).sqrt();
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
            w.swap(slot, best);
            q.swap(slot, best);
        }
    }
    // tall: U = W Σ⁻¹ (r×k), V = Q (c×k); wide: U = Q, V = W Σ⁻¹ (σ scaled back exactly)
    let unscale = power_of_two(exponent);
    let (mut wn, mut qn) = if tall { (u, v) } else { (v, u) };
    for j in 0..k {
        let sj = norms[j];
        sigma[j] = sj * unscale;
        let inv = if sj > 0.0 { 1.0 / sj } else { 0.0 };
        for i in 0..len {
            wn[(i, j)] = w[j][i] * inv;
        }
        for i in 0..k {
            qn[(i, j)] = q[j][i];
        }
    }
    converged
}

/// 2ᵉ for |e| ≤ 1021, exactly.
fn power_of_two(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// The plane rotation `[w_p w_s] ← [c·w_p − s·w_s, s·w_p + c·w_s]` of one pair, and the
/// change `tγ` it makes to the squared norms.
#[derive(Clone, Copy)]
struct Rotation {
    cos: f64,
    sin: f64,
    t_gamma: f64,
}

impl Rotation {
    const IDENTITY: Rotation = Rotation {
        cos: 1.0,
        sin: 0.0,
        t_gamma: 0.0,
    };

    /// The smaller rotation making two columns with squared norms α, β and dot product γ ≠ 0
    /// orthogonal: `t = tan θ = sign(ζ)/(|ζ| + √(1 + ζ²))`, ζ = (β − α)/(2γ), written with
    /// square roots only (see the module docs). Both terms are ≥ 0 in `m`, `h` and `g`: no
    /// cancellation. The identity if the inputs leave `g` at 0 (not finite inputs).
    #[inline(always)]
    fn orthogonalising(alpha: f64, beta: f64, gamma: f64) -> Rotation {
        let d = beta - alpha;
        let h = (d * d + 4.0 * gamma * gamma).sqrt();
        let m = d.abs() + h;
        let g = (2.0 * h * m).sqrt();
        if g.is_nan() || g == 0.0 {
            return Rotation::IDENTITY;
        }
        let two_gamma = if d < 0.0 { -2.0 * gamma } else { 2.0 * gamma };
        let inv = 1.0 / g;
        Rotation {
            cos: m * inv,
            sin: two_gamma * inv,
            t_gamma: two_gamma * gamma / m,
        }
    }

    #[inline(always)]
    fn apply<const N: usize>(&self, x: &mut [f64; N], y: &mut [f64; N]) {
        for (a, b) in x.iter_mut().zip(y.iter_mut()) {
            let (xa, yb) = (*a, *b);
            *a = self.cos * xa - self.sin * yb;
            *b = self.sin * xa + self.cos * yb;
        }
    }
}

/// `x·y` of two padded columns, even and odd entries summed apart (two SIMD lanes).
#[inline(always)]
fn dot<const N: usize>(x: &[f64; N], y: &[f64; N]) -> f64 {
    let mut acc = [0.0f64; 2];
    for (xs, ys) in x.chunks_exact(2).zip(y.chunks_exact(2)) {
        acc[0] += xs[0] * ys[0];
        acc[1] += xs[1] * ys[1];
    }
    if N % 2 == 1 {
        acc[0] += x[N - 1] * y[N - 1];
    }
    acc[0] + acc[1]
}

/// The round-robin ("circle method") order of the pairs of k columns: k' = k rounded up to
/// even, k' − 1 rounds of k'/2 disjoint pairs, every pair once per sweep; pairs with the
/// dummy column k' − 1 = k of an odd k are left out.
struct RoundRobin {
    rounds: usize,
    half: usize,
    pairs: [[(u8, u8); MAX_JACOBI_DIM / 2]; MAX_JACOBI_DIM],
    count: [usize; MAX_JACOBI_DIM],
}

impl RoundRobin {
    fn new(k: usize) -> Self {
        let even = k + (k & 1);
        let rounds = even.saturating_sub(1);
        let half = even / 2;
        let mut pairs = [[(0, 0); MAX_JACOBI_DIM / 2]; MAX_JACOBI_DIM];
        let mut count = [0; MAX_JACOBI_DIM];
        // round r: (r, k'−1) and ((r + i) mod (k'−1), (r − i) mod (k'−1)) for i = 1 … k'/2 − 1
        let wrap = |x: usize| if x >= rounds { x - rounds } else { x };
        for r in 0..rounds {
            for i in 0..half {
                let (p, s) = if i == 0 {
                    (r, rounds)
                } else {
                    (wrap(r + i), wrap(r + rounds - i))
                };
                if p < k && s < k {
                    pairs[r][count[r]] = (p as u8, s as u8);
                    count[r] += 1;
                }
            }
        }
        Self {
            rounds,
            half,
            pairs,
            count,
        }
    }

    fn round(&self, r: usize) -> &[(u8, u8)] {
        debug_assert!(self.count[r] <= self.half);
        &self.pairs[r][..self.count[r]]
    }
}

/// Two distinct entries `p ≠ s` of a slice, both mutable.
fn two_mut<T>(buf: &mut [T], p: usize, s: usize) -> (&mut T, &mut T) {
    debug_assert!(p != s);
    if p < s {
        let (head, tail) = buf.split_at_mut(s);
        (&mut head[p], &mut tail[0])
    } else {
        let (head, tail) = buf.split_at_mut(p);
        (&mut tail[0], &mut head[s])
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
        assert!(svd(a.as_ref(), &mut sigma, u.as_mut(), v.as_mut()));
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

    /// Deterministic entries in [−1, 1) (a 64-bit LCG).
    fn random(r: usize, c: usize, seed: u64) -> Mat<f64> {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        Mat::from_fn(r, c, |_, _| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
    }

    #[test]
    fn round_robin_visits_every_pair_once_in_disjoint_rounds() {
        for k in 0..=MAX_JACOBI_DIM {
            let schedule = RoundRobin::new(k);
            let mut seen = vec![0; k * k];
            for r in 0..schedule.rounds {
                let mut used = vec![false; k];
                for &(p, s) in schedule.round(r) {
                    let (p, s) = (usize::from(p), usize::from(s));
                    assert!(p != s && !used[p] && !used[s], "k = {k}, round {r}");
                    used[p] = true;
                    used[s] = true;
                    seen[p.min(s) * k + p.max(s)] += 1;
                }
            }
            for p in 0..k {
                for s in p + 1..k {
                    assert_eq!(seen[p * k + s], 1, "k = {k}, pair ({p}, {s})");
                }
            }
        }
    }

    #[test]
    fn every_shape_up_to_the_jacobi_limit() {
        // every kernel (column lengths 4, 8 with 6 or 8, 12) and odd and even k in the
        // round-robin order
        for r in 1..=MAX_JACOBI_DIM {
            for c in 1..=MAX_JACOBI_DIM {
                check(&random(r, c, (r * 31 + c) as u64));
            }
        }
    }

    #[test]
    fn power_of_two_scaling_is_exact() {
        // the matrix is scaled to its largest entry by a power of two first, so A·2ᵏ gives
        // σ·2ᵏ and the same singular vectors, bit for bit, down to 2⁻⁹⁰⁰ and up to 2⁹⁰⁰ (where
        // the squared norms of the unscaled entries would underflow or overflow)
        for (r, c) in [(6, 7), (7, 6), (7, 7), (3, 12)] {
            let a = random(r, c, 7);
            let k = r.min(c);
            let run = |m: &Mat<f64>| {
                let mut sigma = vec![0.0; k];
                let (mut u, mut v) = (Mat::zeros(r, k), Mat::zeros(c, k));
                assert!(svd(m.as_ref(), &mut sigma, u.as_mut(), v.as_mut()));
                (sigma, u, v)
            };
            let (sigma, u, v) = run(&a);
            for e in [-900, -40, -1, 1, 40, 900] {
                let factor = power_of_two(e.clamp(-1000, 1000) / 2) * power_of_two(e - e / 2);
                let scaled = Mat::from_fn(r, c, |i, j| a[(i, j)] * factor);
                let (sigma_s, u_s, v_s) = run(&scaled);
                for (x, y) in sigma.iter().zip(&sigma_s) {
                    assert_eq!((x * factor).to_bits(), y.to_bits(), "2^{e}");
                }
                assert!(u == u_s && v == v_s, "2^{e}");
            }
        }
    }

    #[test]
    fn graded_rows_keep_relative_accuracy() {
        // rows of an 8×8 Sylvester–Hadamard matrix (orthogonal, norm √8) scaled by 1 … 1e-15
        // and turned by the same rotations: each row is perturbed by rounding relative to its
        // own norm only, so one-sided Jacobi owes every σᵢ = sᵢ√8 to a few ε *relative*, the
        // smallest included (a method with normwise accuracy only would get 1e-15 · √8 wrong
        // in its first digit)
        let hadamard = |i: usize, j: usize| {
            if (i & j).count_ones().is_multiple_of(2) {
                1.0
            } else {
                -1.0
            }
        };
        let scales = [1.0, 1e-3, 1e-6, 1e-9, 1e-12, 1e-15];
        let mut a = Mat::from_fn(6, 8, |i, j| scales[i] * hadamard(i + 1, j));
        for (p, q, angle) in [
            (0, 1, 0.3),
            (2, 5, 1.1),
            (1, 7, -0.7),
            (3, 4, 2.0),
            (0, 6, 0.5),
        ] {
            let (sn, cs) = f64::sin_cos(angle);
            for i in 0..6 {
                let (x, y) = (a[(i, p)], a[(i, q)]);
                a[(i, p)] = cs * x - sn * y;
                a[(i, q)] = sn * x + cs * y;
            }
        }
        let mut sigma = vec![0.0; 6];
        let (mut u, mut v) = (Mat::zeros(6, 6), Mat::zeros(8, 6));
        assert!(svd(a.as_ref(), &mut sigma, u.as_mut(), v.as_mut()));
        for (s, scale) in sigma.iter().zip(scales) {
            let exact = scale * 8f64.sqrt();
            assert!(
                ((s - exact) / exact).abs() < 64.0 * f64::EPSILON,
                "σ = {s:e}, exact {exact:e}"
            );
        }
    }
}
