//! Criterion bench of batch RNEA on the 7-DOF Panda arm, per state: a batch of 4096 random
//! states on 1 and 2 threads (rayon's global pool), beside the loop of one-state
//! `rbd_core::rnea` calls on the same states.
//!
//! `cargo bench -p rbd-batch --features parallel --bench batch` (options after `--`). Each
//! result is the time of one batch; criterion's throughput line gives it per state.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rbd_batch::BatchData;
use rbd_core::Data;

#[path = "../tests/common/mod.rs"]
mod common;

const STATES: usize = 4096;

fn batch_rnea(c: &mut Criterion) {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let (nq, nv) = (model.nq(), model.nv());
    let (q, v, a) = common::states(&model, STATES, 20241212);
    let mut tau = vec![0.0; STATES * nv];
    let mut group = c.benchmark_group("batch_rnea_panda");
    group.throughput(Throughput::Elements(STATES as u64));
    let mut data = Data::new(&model);
    group.bench_function("loop", |b| {
        b.iter(|| {
            for (s, out) in tau.chunks_exact_mut(nv).enumerate() {
                let (qs, vs, as_) = (
                    &q[s * nq..(s + 1) * nq],
                    &v[s * nv..(s + 1) * nv],
                    &a[s * nv..(s + 1) * nv],
                );
                out.copy_from_slice(rbd_core::rnea(&model, &mut data, qs, vs, as_));
            }
            black_box(&tau);
        })
    });
    for threads in [1, 2] {
        let mut data = BatchData::new(&model)
            .with_threads(threads)
            .expect("threads ≥ 1");
        group.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| {
                rbd_batch::rnea(&model, &mut data, black_box(&q), &v, &a, &mut tau)
                    .expect("lengths fit");
                black_box(&tau);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, batch_rnea);
criterion_main!(benches);
