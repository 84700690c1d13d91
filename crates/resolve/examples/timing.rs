//! Rough per-call timings of `Resolver::resolve` for every strategy (7 joints, 6-row task).
//! `cargo run --release -p rbd-resolve --example timing`. Not a benchmark harness: the
//! criterion benches at the workspace root are the reference.

use std::hint::black_box;
use std::time::Instant;

use faer::Mat;
use rbd_resolve::{Inputs, Pinv, Resolver, Strategy};

fn main() {
    let (m, n) = (6, 7);
    let a = Mat::from_fn(n, n, |i, j| ((i * 5 + j * 3) % 7) as f64 * 0.2 - 0.6);
    let inertia = &a * a.transpose() + Mat::<f64>::identity(n, n) * 0.5;
    let jac = Mat::from_fn(m, n, |i, k| {
        ((i * 7 + k * 3) % 5) as f64 * 0.3 - 0.5 + if i == k { 1.0 } else { 0.0 }
    });
    let nl: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 1.0).collect();
    let vel: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64).sin()).collect();
    let (bias, task) = (vec![0.05; m], vec![1.0; m]);
    let inputs = Inputs {
        inertia: inertia.as_ref(),
        nonlinear: &nl,
        jacobian: jac.as_ref(),
        bias: &bias,
        task_acceleration: &task,
        velocity: &vel,
    };
    let iters = 200_000;
    let mut p = Pinv::new(m, n);
    let t = Instant::now();
    for _ in 0..iters {
        black_box(p.factor(black_box(jac.as_ref())).unwrap());
    }
    println!(
        "{:<24} {:>8.2} µs",
        "svd of J (6×7)",
        t.elapsed().as_secs_f64() * 1e6 / iters as f64
    );
    let t = Instant::now();
    for _ in 0..iters {
        black_box(p.compute(black_box(jac.as_ref())).unwrap());
    }
    println!(
        "{:<24} {:>8.2} µs",
        "explicit J⁺ (6×7)",
        t.elapsed().as_secs_f64() * 1e6 / iters as f64
    );
    let mut r = Resolver::new(m, n);
    for s in Strategy::all_default() {
        let t = Instant::now();
        for _ in 0..iters {
            black_box(r.resolve(s, black_box(&inputs)).unwrap());
        }
        println!(
            "{:<24} {:>8.2} µs",
            s.name(),
            t.elapsed().as_secs_f64() * 1e6 / iters as f64
        );
    }
}
