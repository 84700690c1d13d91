//! Cauchy–Binet `det(J Jᵀ) = Σ δᵢ²` on random m×n matrices (m = 1…6), the small determinant
//! against faer's, and the cyclic ordering against the lexicographic one.

use faer::Mat;
use proptest::prelude::*;
use rbd_jacobian::{FullRowRankMinors, binomial, determinant, manipulability};
use rbd_test_support::Rng;

fn random_matrix(rng: &mut Rng, m: usize, n: usize) -> Mat<f64> {
    Mat::from_fn(m, n, |_, _| rng.uniform(-2.0, 2.0))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn cauchy_binet(seed in any::<u64>(), m in 1usize..=6, extra in 0usize..=4) {
        let n = m + extra;
        let mut rng = Rng::new(seed);
        let j = random_matrix(&mut rng, m, n);
        let mut minors = FullRowRankMinors::lexicographic(m, n).unwrap();
        let sum: f64 = minors.compute(j.as_ref()).unwrap().iter().map(|d| d * d).sum();
        prop_assert_eq!(minors.len(), binomial(n, m).unwrap());
        let jjt = &j * j.transpose();
        let det = jjt.determinant();
        // rounding scales with Hadamard's bound det(JJᵀ) ≤ Π ‖row_i‖², not with det itself
        let hadamard: f64 = (0..m)
            .map(|r| (0..n).map(|c| j[(r, c)] * j[(r, c)]).sum::<f64>())
            .product();
        let scale = 1.0 + hadamard;
        prop_assert!((det - sum).abs() <= 1e-12 * scale, "det(JJᵀ) = {det}, Σδ² = {sum}");
        let w = manipulability(j.as_ref()).unwrap();
        prop_assert!((w * w - sum).abs() <= 1e-12 * scale, "w² = {}, Σδ² = {sum}", w * w);
        prop_assert!((minors.manipulability().powi(2) - w * w).abs() <= 1e-12 * scale);
        // each minor is the determinant of its columns, as faer computes it
        for (cols, value) in minors.iter() {
            let block = Mat::from_fn(m, m, |r, c| j[(r, cols[c])]);
            let reference = block.determinant();
            let hadamard: f64 = (0..m)
                .map(|c| (0..m).map(|r| block[(r, c)] * block[(r, c)]).sum::<f64>().sqrt())
                .product();
            prop_assert!((value - reference).abs() <= 1e-12 * (1.0 + hadamard));
            prop_assert!((determinant(block.as_ref()).unwrap() - value).abs() == 0.0);
        }
    }

    /// Cyclic minors are the lexicographic ones reordered, with the sign of the rotation that
    /// sorts each column window.
    #[test]
    fn cyclic_minors_are_signed_lexicographic_minors(seed in any::<u64>(), m in 1usize..=6) {
        let n = m + 1;
        let mut rng = Rng::new(seed);
        let j = random_matrix(&mut rng, m, n);
        let mut cyclic = FullRowRankMinors::cyclic(m, n).unwrap();
        let mut lex = FullRowRankMinors::lexicographic(m, n).unwrap();
        cyclic.compute(j.as_ref()).unwrap();
        lex.compute(j.as_ref()).unwrap();
        for (k, (cols, value)) in cyclic.iter().enumerate() {
            prop_assert_eq!(cols[0], k);
            let mut sorted = cols.to_vec();
            sorted.sort_unstable();
            let (_, lex_value) = lex.iter().find(|(c, _)| *c == &sorted[..]).unwrap();
            // a window starting at k wraps n − k − 1 … : rotating r = (n − k) mod m places
            // sorts it; a rotation of m elements by r has sign (−1)^{r (m − r)}
            let wrapped = cols.iter().filter(|&&c| c < k).count();
            let sign = if (wrapped * (m - wrapped)) % 2 == 0 { 1.0 } else { -1.0 };
            prop_assert!((value - sign * lex_value).abs() <= 1e-12 * (1.0 + value.abs()));
        }
        prop_assert!((cyclic.manipulability() - lex.manipulability()).abs() <= 1e-12 * (1.0 + lex.manipulability()));
    }
}

#[test]
fn rank_deficient_matrix_has_zero_minors_and_manipulability() {
    // second row = 3 × first row
    let j = Mat::from_fn(2, 5, |r, c| {
        (1.0 + c as f64) * if r == 0 { 1.0 } else { 3.0 }
    });
    let mut minors = FullRowRankMinors::lexicographic(2, 5).unwrap();
    assert!(
        minors
            .compute(j.as_ref())
            .unwrap()
            .iter()
            .all(|&d| d.abs() <= 1e-12)
    );
    assert!(minors.manipulability() <= 1e-12);
    // 1e-9 off the singularity (J₁₀ + 1e-9): δ₀ⱼ = −1e-9 (1 + j), the rest 0, so w = 1e-9 √54,
    // which the minors route resolves to round-off of the products (ε ‖J‖² ≈ 5e-14 here)
    let near = Mat::from_fn(2, 5, |r, c| {
        j[(r, c)] + if (r, c) == (1, 0) { 1e-9 } else { 0.0 }
    });
    minors.compute(near.as_ref()).unwrap();
    let w = minors.manipulability();
    assert!((w - 1e-9 * 54f64.sqrt()).abs() <= 1e-13, "w = {w:e}");
    // √det(JJᵀ) squares the conditioning: rounding of det(JJᵀ) ≈ ε‖JJᵀ‖² ≈ 5e-11 here, so only
    // w ≲ 1e-5 can be promised; the minors route above is the accurate one near singularities
    assert!(manipulability(j.as_ref()).unwrap() <= 1e-5);
}
