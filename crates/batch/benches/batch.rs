//! Criterion bench of batch RNEA and ABA on the 7-DOF Panda arm, per state: a batch of 4096
//! random states at each SIMD level this machine runs on one thread, and at the default level
//! on 2 threads (rayon's global pool), beside the loop of one-state `rbd_core` calls on the
//! same states; and of batch CRBA, the last frame's world placement and its Jacobian
//! (`LocalWorldAligned`), at the default level on one thread beside their one-state loops.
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

fn batch_crba_kinematics(c: &mut Criterion) {
    let model = rbd_test_support::fixtures::robot("panda_arm.urdf");
    let (nq, nv) = (model.nq(), model.nv());
    let (q, _, _) = common::states(&model, STATES, 20241212);
    let frame = model.frames().len() - 1;
    let lwa = rbd_batch::ReferenceFrame::LocalWorldAligned;
    let mut out = vec![0.0; STATES * nv * nv.max(6)];
    let (mut t, mut r) = (vec![0.0; STATES * 3], vec![0.0; STATES * 9]);
    for algorithm in ["crba", "placement", "jacobian"] {
        let mut group = c.benchmark_group(format!("batch_{algorithm}_panda"));
        group.throughput(Throughput::Elements(STATES as u64));
        let mut one = Data::new(&model);
        group.bench_function("loop", |b| {
            b.iter(|| {
                for s in 0..STATES {
                    let qs = &q[s * nq..(s + 1) * nq];
                    match algorithm {
                        "crba" => {
                            let mass = rbd_core::crba(&model, &mut one, qs);
                            let rows = &mut out[s * nv * nv..(s + 1) * nv * nv];
                            for (c, row) in rows.chunks_exact_mut(nv).enumerate() {
                                row.copy_from_slice(mass.col_as_slice(c));
                            }
                        }
                        "placement" => {
                            rbd_core::forward_kinematics(&model, &mut one, qs);
                            let pose = rbd_core::frame_placement(&model, &one, frame);
                            t[s * 3..(s + 1) * 3].copy_from_slice(pose.translation.as_slice());
                            for k in 0..9 {
                                r[s * 9 + k] = pose.rotation[(k / 3, k % 3)];
                            }
                        }
                        _ => {
                            rbd_core::forward_kinematics(&model, &mut one, qs);
                            let j = &mut out[s * 6 * nv..(s + 1) * 6 * nv];
                            let j = faer::MatMut::from_row_major_slice_mut(j, 6, nv);
                            rbd_jacobian::frame_jacobian(&model, &one, frame, lwa, j)
                                .expect("the frame exists");
                        }
                    }
                }
                black_box((&out, &t, &r));
            })
        });
        let level = SimdLevel::detect();
        let mut data = BatchData::new(&model);
        group.bench_function(format!("{}_threads_1", level.name()), |b| {
            b.iter(|| {
                let q = black_box(&q);
                match algorithm {
                    "crba" => rbd_batch::crba(&model, &mut data, q, &mut out[..STATES * nv * nv]),
                    "placement" => {
                        rbd_batch::frame_placement(&model, &mut data, q, frame, &mut t, &mut r)
                    }
                    _ => rbd_batch::frame_jacobian(
                        &model,
                        &mut data,
                        q,
                        frame,
                        lwa,
                        &mut out[..STATES * 6 * nv],
                    ),
                }
                .expect("lengths fit");
                black_box((&out, &t, &r));
            })
        });
        group.finish();
    }
}

criterion_group!(benches, batch_rnea_aba, batch_crba_kinematics);
criterion_main!(benches);
