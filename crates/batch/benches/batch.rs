//! Criterion bench of batch RNEA and ABA on the 7-DOF Panda arm, per state: a batch of 4096
//! random states at each SIMD level this machine runs on one thread, and at the default level
//! on 2 threads (rayon's global pool), beside the loop of one-state `rbd_core` calls on the
//! same states.
//!
//! `cargo bench --workspace --bench batch` (options after `--`). Each result is the time of
//! one batch; criterion's throughput line gives it per state.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rbd_batch::{BatchData, SimdLevel};
use rbd_core::Data;

#[path = "../tests/common/mod.rs"]
mod common;

const STATES: usize = 4096;

fn batch_rnea_aba(c: &mut Criterion) {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let (nq, nv) = (model.nq(), model.nv());
    let (q, v, a) = common::states(&model, STATES, 20241212);
    let mut out = vec![0.0; STATES * nv];
    for algorithm in ["rnea", "aba"] {
        let mut group = c.benchmark_group(format!("batch_{algorithm}_panda"));
        group.throughput(Throughput::Elements(STATES as u64));
        let mut data = Data::new(&model);
        group.bench_function("loop", |b| {
            b.iter(|| {
                for (s, out) in out.chunks_exact_mut(nv).enumerate() {
                    let (qs, vs, as_) = (
                        &q[s * nq..(s + 1) * nq],
                        &v[s * nv..(s + 1) * nv],
                        &a[s * nv..(s + 1) * nv],
                    );
                    if algorithm == "rnea" {
                        out.copy_from_slice(rbd_core::rnea(&model, &mut data, qs, vs, as_));
                    } else {
                        let ddq = rbd_core::aba(&model, &mut data, qs, vs, as_).expect("regular");
                        out.copy_from_slice(ddq);
                    }
                }
                black_box(&out);
            })
        });
        let runs = SimdLevel::ALL
            .into_iter()
            .filter(|l| l.is_available())
            .map(|l| (l, 1))
            .chain([(SimdLevel::detect(), 2)]);
        for (level, threads) in runs {
            let mut data = BatchData::new(&model)
                .with_threads(threads)
                .and_then(|d| d.with_simd(level))
                .expect("an available level");
            group.bench_function(format!("{}_threads_{threads}", level.name()), |b| {
                b.iter(|| {
                    if algorithm == "rnea" {
                        rbd_batch::rnea(&model, &mut data, black_box(&q), &v, &a, &mut out)
                    } else {
                        rbd_batch::aba(&model, &mut data, black_box(&q), &v, &a, &mut out)
                    }
                    .expect("lengths fit");
                    black_box(&out);
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, batch_rnea_aba);
criterion_main!(benches);
