//! Hand-written kernels of `rbd-dense` against faer's in-place decompositions (with a reused
//! `MemStack`) at the sizes the workspace meets: n = 7 (an arm) and n = 25 (a humanoid), with
//! an m = 6 task. Run with `cargo run --release -p rbd-dense --example kernels`; prints the
//! median ns per call of each variant over 51 batches.

use std::hint::black_box;
use std::time::Instant;

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{
    LltParams, cholesky_in_place, cholesky_in_place_scratch,
};
use faer::linalg::cholesky::llt::solve::solve_in_place as llt_solve_in_place;
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_left_in_place_scratch,
    apply_block_householder_sequence_on_the_left_in_place_with_conj,
};
use faer::linalg::qr::no_pivoting::factor::{
    QrParams, qr_in_place, qr_in_place_scratch, recommended_block_size,
};
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Conj, Mat, Par, Spec};
use rbd_dense::{cholesky, qr::HouseholderQr};

/// Median ns per call of `f` over 51 batches of `calls` calls, after one warm-up batch.
fn time(calls: usize, mut f: impl FnMut()) -> f64 {
    let mut samples = Vec::with_capacity(51);
    for batch in 0..52 {
        let start = Instant::now();
        for _ in 0..calls {
            f();
        }
        if batch > 0 {
            samples.push(start.elapsed().as_nanos() as f64 / calls as f64);
        }
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn spd(n: usize) -> Mat<f64> {
    let a = Mat::from_fn(n, n, |i, j| (((i * 7 + j * 3) % 11) as f64 / 5.0) - 1.0);
    &a * a.transpose() + Mat::<f64>::identity(n, n)
}

fn main() {
    println!("{:<44} {:>10} {:>10}", "kernel", "hand (ns)", "faer (ns)");
    for n in [7usize, 25] {
        // Cholesky factor + one solve, as forward dynamics and the resolver use it
        let m = spd(n);
        let b: Vec<f64> = (0..n).map(|i| 1.0 - 0.1 * i as f64).collect();
        let mut l = Mat::zeros(n, n);
        let mut x = b.clone();
        let hand = time(20_000, || {
            cholesky::factor(black_box(m.as_ref()), &mut l).unwrap();
            x.copy_from_slice(&b);
            cholesky::solve_in_place(&l, &mut x);
            black_box(&x);
        });
        let params: Spec<LltParams, f64> = Default::default();
        let mut buffer = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, Par::Seq, params));
        let mut xm = Mat::<f64>::zeros(n, 1);
        let faer = time(20_000, || {
            l.copy_from_triangular_lower(black_box(m.as_ref()));
            let stack = MemStack::new(&mut buffer);
            cholesky_in_place(l.as_mut(), Default::default(), Par::Seq, stack, params).unwrap();
            for i in 0..n {
                xm[(i, 0)] = b[i];
            }
            llt_solve_in_place(
                l.as_ref(),
                xm.as_mut(),
                Par::Seq,
                MemStack::new(&mut buffer),
            );
            black_box(&xm);
        });
        println!(
            "{:<44} {hand:>10.0} {faer:>10.0}",
            format!("cholesky factor + solve, n = {n}")
        );

        // Householder QR of an n×6 matrix + the minimum-norm solve of the wide system
        let k = 6;
        let t = Mat::from_fn(n, k, |i, j| {
            ((i * 5 + j * 3) % 7) as f64 - 3.0 + (i == j) as u8 as f64
        });
        let rhs: Vec<f64> = (0..k).map(|i| 0.5 - 0.2 * i as f64).collect();
        let mut qr = HouseholderQr::new(n, k);
        let mut y = vec![0.0; n];
        let hand = time(20_000, || {
            assert!(qr.factor(black_box(t.as_ref())));
            qr.solve_transpose_min_norm(&rhs, &mut y);
            black_box(&y);
        });
        let block = recommended_block_size::<f64>(n, k);
        let qr_params: Spec<QrParams, f64> = Default::default();
        let req = StackReq::any_of(&[
            qr_in_place_scratch::<f64>(n, k, block, Par::Seq, qr_params),
            apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(n, block, 1),
        ]);
        let mut buffer = MemBuffer::new(req);
        let mut a = Mat::<f64>::zeros(n, k);
        let mut coeff = Mat::<f64>::zeros(block, k);
        let mut ym = Mat::<f64>::zeros(n, 1);
        let faer = time(20_000, || {
            a.copy_from(black_box(t.as_ref()));
            qr_in_place(
                a.as_mut(),
                coeff.as_mut(),
                Par::Seq,
                MemStack::new(&mut buffer),
                qr_params,
            );
            ym.fill(0.0);
            for i in 0..k {
                ym[(i, 0)] = rhs[i];
            }
            // Rᵀ z = rhs, then y = Q [z; 0]
            solve_lower_triangular_in_place(
                a.as_ref().get(..k, ..k).transpose(),
                ym.as_mut().get_mut(..k, ..),
                Par::Seq,
            );
            apply_block_householder_sequence_on_the_left_in_place_with_conj(
                a.as_ref(),
                coeff.as_ref(),
                Conj::No,
                ym.as_mut(),
                Par::Seq,
                MemStack::new(&mut buffer),
            );
            black_box(&ym);
        });
        // the two agree (R's signs may differ, the minimum-norm solution does not)
        let diff = (0..n)
            .map(|i| (y[i] - ym[(i, 0)]).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-10, "QR solutions differ by {diff:e}");
        println!(
            "{:<44} {hand:>10.0} {faer:>10.0}",
            format!("householder QR {n}×{k} + min-norm solve")
        );
    }
}
