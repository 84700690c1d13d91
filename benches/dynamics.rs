//! Criterion benches of the dynamics core on planar3 and the 7-DOF arms, over 1000 random
//! states prepared in advance (q within joint limits, v and a in [−2, 2]).
//!
//! `cargo bench --bench dynamics` (options after `--`, e.g. `-- rnea`).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rbd_core::{Data, Model};

const STATES: usize = 1000;

struct States {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    a: Vec<Vec<f64>>,
}

/// The states `rbd-sim bench` times (q within limits, v and a in [−2, 2]).
fn states(model: &Model) -> States {
    let all = rbd_sim::workload::random_states(model, STATES, 20241212);
    let (mut q, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for [qi, vi, ai] in all {
        q.push(qi);
        v.push(vi);
        a.push(ai);
    }
    States { q, v, a }
}

fn robot(file: &str) -> Model {
    let path = format!("{}/robots/{file}", env!("CARGO_MANIFEST_DIR"));
    Model::from_urdf_file(path).expect("shipped robot loads")
}

fn bench_robot(c: &mut Criterion, name: &str, file: &str) {
    let model = robot(file);
    let s = states(&model);
    let mut data = Data::new(&model);
    let mut group = c.benchmark_group(name);
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) % STATES;
        k
    };
    group.bench_function("fk", |b| {
        b.iter(|| {
            let i = next();
            rbd_core::forward_kinematics(&model, &mut data, black_box(&s.q[i]));
            black_box(&data.placements);
        })
    });
    group.bench_function("rnea", |b| {
        b.iter(|| {
            let i = next();
            black_box(rbd_core::rnea(
                &model,
                &mut data,
                black_box(&s.q[i]),
                black_box(&s.v[i]),
                black_box(&s.a[i]),
            ));
        })
    });
    group.bench_function("nle", |b| {
        b.iter(|| {
            let i = next();
            black_box(rbd_core::nonlinear_effects(
                &model,
                &mut data,
                black_box(&s.q[i]),
                black_box(&s.v[i]),
            ));
        })
    });
    group.bench_function("crba", |b| {
        b.iter(|| {
            let i = next();
            black_box(rbd_core::crba(&model, &mut data, black_box(&s.q[i])));
        })
    });
    group.bench_function("aba", |b| {
        b.iter(|| {
            let i = next();
            let _ = black_box(rbd_core::aba(
                &model,
                &mut data,
                black_box(&s.q[i]),
                black_box(&s.v[i]),
                black_box(&s.a[i]),
            ));
        })
    });
    group.bench_function("coriolis", |b| {
        b.iter(|| {
            let i = next();
            black_box(rbd_core::coriolis_matrix(
                &model,
                &mut data,
                black_box(&s.q[i]),
                black_box(&s.v[i]),
            ));
        })
    });
    group.finish();
}

fn dynamics(c: &mut Criterion) {
    bench_robot(c, "planar3", "planar3.urdf");
    bench_robot(c, "panda_arm", "panda_arm.urdf");
    bench_robot(c, "iiwa", "iiwa.urdf");
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
