//! Criterion benches of the task-space side on planar3 and the 7-DOF arms: frame Jacobian,
//! J̇q̇, full-row-rank minors, and one full resolution step per strategy (FK with velocities,
//! M, N, task Jacobian, J̇q̇, SVD pseudoinverse, strategy, τ = M θ̈ + N).
//!
//! `cargo bench --bench task_space` (options after `--`, e.g. `-- iiwa/resolve`).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use rbd::core::{
    Data, Model, crba, forward_kinematics, forward_kinematics_velocity, nonlinear_effects,
};
use rbd::jacobian::{
    FullRowRankMinors, ReferenceFrame, Task, frame_bias_acceleration, frame_jacobian,
};
use rbd::resolve::{Inputs, Resolver, Strategy, torque_into};

const STATES: usize = 1000;

/// The states `rbd-sim bench` times: (q, v) with q within limits and v in [−2, 2].
fn states(model: &Model) -> Vec<(Vec<f64>, Vec<f64>)> {
    rbd_sim::workload::random_states(model, STATES, 0x2545_F491)
        .into_iter()
        .map(|[q, v, _]| (q, v))
        .collect()
}

fn bench_robot(c: &mut Criterion, name: &str, file: &str, frame: &str, planar: bool) {
    let model = Model::from_urdf_file(format!("{}/robots/{file}", env!("CARGO_MANIFEST_DIR")))
        .expect("robot loads");
    let n = model.nv();
    let frame_id = model.frame_index(frame).expect("frame exists");
    let s = states(&model);
    let mut data = Data::new(&model);
    let mut task = if planar {
        Task::planar_position(&model, frame)
    } else {
        Task::full_pose(&model, frame)
    }
    .unwrap();
    let m = task.dim();
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) % STATES;
        k
    };
    let mut group = c.benchmark_group(name);

    let mut jacobian = Mat::<f64>::zeros(6, n);
    group.bench_function("jacobian", |b| {
        b.iter(|| {
            let (q, _) = &s[next()];
            forward_kinematics(&model, &mut data, black_box(q));
            frame_jacobian(
                &model,
                &data,
                frame_id,
                ReferenceFrame::LocalWorldAligned,
                jacobian.as_mut(),
            )
            .unwrap();
            black_box(&jacobian);
        })
    });
    group.bench_function("jdot_qdot", |b| {
        b.iter(|| {
            let (q, v) = &s[next()];
            forward_kinematics_velocity(&model, &mut data, black_box(q), black_box(v));
            black_box(frame_bias_acceleration(&model, &data, frame_id).unwrap());
        })
    });
    let mut minors = FullRowRankMinors::lexicographic(m, n).unwrap();
    group.bench_function("minors", |b| {
        b.iter(|| {
            let (q, _) = &s[next()];
            forward_kinematics(&model, &mut data, black_box(q));
            let j = task.jacobian(&model, &data).unwrap();
            black_box(minors.compute(j).unwrap());
        })
    });

    // one control instant per strategy: everything a resolved-acceleration controller computes
    let mut resolver = Resolver::new(m, n);
    let mut j = Mat::<f64>::zeros(m, n);
    let mut bias = vec![0.0; m];
    let mut tau = vec![0.0; n];
    let command = vec![0.5; m];
    for strategy in Strategy::all_default() {
        group.bench_function(format!("resolve/{}", strategy.name()), |b| {
            b.iter(|| {
                let (q, v) = &s[next()];
                forward_kinematics_velocity(&model, &mut data, black_box(q), black_box(v));
                j.copy_from(task.jacobian(&model, &data).unwrap());
                bias.copy_from_slice(task.bias_acceleration(&model, &data).unwrap());
                crba(&model, &mut data, q);
                nonlinear_effects(&model, &mut data, q, v);
                let inputs = Inputs {
                    inertia: data.mass_matrix.as_ref(),
                    nonlinear: &data.nle,
                    jacobian: j.as_ref(),
                    bias: &bias,
                    task_acceleration: &command,
                    velocity: v,
                };
                if let Ok((qdd, _)) = resolver.resolve(strategy, &inputs) {
                    torque_into(data.mass_matrix.as_ref(), qdd, &data.nle, &mut tau);
                }
                black_box(&tau);
            })
        });
    }
    group.finish();
}

fn task_space(c: &mut Criterion) {
    bench_robot(c, "planar3", "planar3.urdf", "tip", true);
    bench_robot(c, "panda_arm", "panda_arm.urdf", "panda_hand_tcp", false);
    bench_robot(c, "iiwa", "iiwa.urdf", "lbr_iiwa_link_7", false);
}

criterion_group!(benches, task_space);
criterion_main!(benches);
