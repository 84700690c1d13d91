//! `rbd-sim bench`: median time per call of every hot path on 1000 random states prepared in
//! advance, and the heap allocations counted inside the timed loops.
//!
//! Each algorithm runs in batches of [`BATCH`] calls, cycling through the states; the reported
//! figure is the median over [`REPEATS`] batches of (batch time / calls), after one warm-up
//! batch. Inputs and outputs go through `black_box`.

use std::hint::black_box;
use std::time::Instant;

use faer::Mat;
use rbd_core::{
    Data, Force, Model, aba, aba_derivatives, aba_with_forces, center_of_mass_jacobian,
    centroidal_momentum_matrix, crba, forward_kinematics, forward_kinematics_velocity,
    joint_torque_regressor, minverse, nonlinear_effects, rnea, rnea_derivatives, rnea_with_forces,
};
use rbd_jacobian::{ReferenceFrame, Task, frame_bias_acceleration, frame_jacobian};
use rbd_resolve::{Pinv, Strategy};
use serde::Serialize;

use rbd_control::{QuinticLine, ResolvedAcceleration};
use rbd_sim::qp_limits::torque_qp_limits;
use rbd_sim::workload::random_states;

/// States prepared in advance.
pub const STATES: usize = 1000;
/// Calls per timed batch.
pub const BATCH: usize = 2000;
/// Timed batches; the median is reported.
pub const REPEATS: usize = 21;

/// The algorithms timed, in report order (the keys of `results`).
pub const KEYS: [&str; 18] = [
    "fk",
    "rnea",
    "crba",
    "aba",
    "minv",
    "nle",
    "rnea_fext",
    "aba_fext",
    "jacobian",
    "jdot_qdot",
    "pinv",
    "resolve_step",
    "qp_step",
    "com_jacobian",
    "ccrba",
    "regressor",
    "rnea_derivatives",
    "aba_derivatives",
];

/// One robot's timings.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// Robot name.
    pub robot: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// Frame of the Jacobian, J̇q̇ and task.
    pub frame: String,
    /// Task rows of `pinv` and `resolve_step` (6, or 2 for a planar arm whose tip moves in a plane).
    pub task_rows: usize,
    /// Median ns per call, by key.
    pub results: std::collections::BTreeMap<String, f64>,
    /// Heap allocations counted inside each timed loop (must be 0).
    pub allocations: std::collections::BTreeMap<String, usize>,
    /// The instruction set of the recursions during the run (`Avx2` or `Baseline`, see
    /// `rbd_core::instruction_set`; `RBD_INSTRUCTION_SET=baseline` forces the baseline).
    pub instruction_set: String,
}

/// Times `f(state index)`; returns (median ns per call, allocations during the timed batches).
fn time(allocations: &dyn Fn() -> usize, f: impl FnMut(usize)) -> (f64, usize) {
    time_batches(allocations, BATCH, REPEATS, STATES, f)
}

/// Times `f(state index)` in `repeats` batches of `calls` calls cycling through `states`
/// indices, after one warm-up batch; returns (median ns per call, allocations during the timed
/// batches). The sample vector is allocated before the count starts.
pub(crate) fn time_batches(
    allocations: &dyn Fn() -> usize,
    calls: usize,
    repeats: usize,
    states: usize,
    mut f: impl FnMut(usize),
) -> (f64, usize) {
    let mut k = 0;
    let mut batch = |f: &mut dyn FnMut(usize)| {
        let start = Instant::now();
        for _ in 0..calls {
            f(k);
            k = (k + 1) % states;
        }
        start.elapsed().as_secs_f64() * 1e9 / calls as f64
    };
    batch(&mut f);
    let mut samples: Vec<f64> = Vec::with_capacity(repeats);
    let before = allocations();
    for _ in 0..repeats {
        samples.push(batch(&mut f));
    }
    let allocated = allocations() - before;
    samples.sort_by(|a, b| a.total_cmp(b));
    (samples[repeats / 2], allocated)
}

/// Runs every bench on `model` with `frame`, on the calling thread. `allocations` reads an
/// allocation counter (the binary's: `crate::alloc_count::allocations`); the sample vector
/// is allocated before the count starts. Every call timed is first made once outside the
/// timing: one that fails is an error, not a time (a failing call is faster than a real one).
pub fn bench(
    model: &Model,
    frame: usize,
    allocations: &dyn Fn() -> usize,
) -> Result<BenchReport, String> {
    let n = model.nv();
    let states = random_states(model, STATES, 0x5EED);
    let mut data = Data::new(model);
    let frame_name = model.frames()[frame].name.clone();
    let mut results = std::collections::BTreeMap::new();
    let mut counts = std::collections::BTreeMap::new();
    let mut record = |key: &str, (ns, allocs): (f64, usize)| {
        results.insert(key.to_owned(), ns);
        counts.insert(key.to_owned(), allocs);
    };

    record(
        "fk",
        time(allocations, |k| {
            forward_kinematics(model, &mut data, black_box(&states[k][0]));
            black_box(&data.placements);
        }),
    );
    record(
        "rnea",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            black_box(rnea(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(a),
            ));
        }),
    );
    record(
        "crba",
        time(allocations, |k| {
            black_box(crba(model, &mut data, black_box(&states[k][0])));
        }),
    );
    record(
        "aba",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            let _ = black_box(aba(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(a),
            ));
        }),
    );
    record(
        "minv",
        time(allocations, |k| {
            let _ = black_box(minverse(model, &mut data, black_box(&states[k][0])));
        }),
    );
    record(
        "nle",
        time(allocations, |k| {
            let [q, v, _] = &states[k];
            black_box(nonlinear_effects(
                model,
                &mut data,
                black_box(q),
                black_box(v),
            ));
        }),
    );
    // one external force per joint on every state (RNEA and ABA with forces against their
    // cost without: the target is ≤ 1.15×)
    let forces: Vec<Vec<Force>> = (0..STATES)
        .map(|k| {
            let s = &states[k][2];
            (0..model.joints().len())
                .map(|j| {
                    let x = 10.0 * s[j % n];
                    Force::new([x, -0.5 * x, 2.0].into(), [0.1 * x, 1.0, -0.2 * x].into())
                })
                .collect()
        })
        .collect();
    record(
        "rnea_fext",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            black_box(rnea_with_forces(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(a),
                black_box(&forces[k]),
            ));
        }),
    );
    record(
        "aba_fext",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            let _ = black_box(aba_with_forces(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(a),
                black_box(&forces[k]),
            ));
        }),
    );
    // what Pinocchio's computeRNEADerivatives / computeABADerivatives compute: ∂τ/∂q, ∂τ/∂v
    // and M; ∂q̈/∂q, ∂q̈/∂v, q̈ and M⁻¹ (the states' third vector taken as τ)
    record(
        "rnea_derivatives",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            rnea_derivatives(model, &mut data, black_box(q), black_box(v), black_box(a));
            black_box(&data.dtau_dq);
        }),
    );
    aba_derivatives(
        model,
        &mut data,
        &states[0][0],
        &states[0][1],
        &states[0][2],
    )
    .map_err(|e| format!("aba_derivatives: {e}"))?;
    record(
        "aba_derivatives",
        time(allocations, |k| {
            let [q, v, tau] = &states[k];
            let _ = black_box(aba_derivatives(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(tau),
            ));
            black_box(&data.ddq_dq);
        }),
    );
    let mut jacobian = Mat::<f64>::zeros(6, n);
    forward_kinematics_velocity(model, &mut data, &states[0][0], &states[0][1]);
    frame_jacobian(
        model,
        &data,
        frame,
        ReferenceFrame::LocalWorldAligned,
        jacobian.as_mut(),
    )
    .map_err(|e| format!("jacobian: {e}"))?;
    frame_bias_acceleration(model, &data, frame).map_err(|e| format!("jdot_qdot: {e}"))?;
    record(
        "jacobian",
        time(allocations, |k| {
            forward_kinematics(model, &mut data, black_box(&states[k][0]));
            let _ = frame_jacobian(
                model,
                &data,
                frame,
                ReferenceFrame::LocalWorldAligned,
                jacobian.as_mut(),
            );
            black_box(&jacobian);
        }),
    );
    record(
        "jdot_qdot",
        time(allocations, |k| {
            let [q, v, _] = &states[k];
            forward_kinematics_velocity(model, &mut data, black_box(q), black_box(v));
            let _ = black_box(frame_bias_acceleration(model, &data, frame));
        }),
    );

    // the centre of mass and its Jacobian (Pinocchio's jacobianCenterOfMass), A_g (ccrba),
    // the joint-torque regressor (computeJointTorqueRegressor)
    record(
        "com_jacobian",
        time(allocations, |k| {
            black_box(center_of_mass_jacobian(
                model,
                &mut data,
                black_box(&states[k][0]),
            ));
            black_box(&data.com);
        }),
    );
    record(
        "ccrba",
        time(allocations, |k| {
            black_box(centroidal_momentum_matrix(
                model,
                &mut data,
                black_box(&states[k][0]),
            ));
        }),
    );
    record(
        "regressor",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            black_box(joint_torque_regressor(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(a),
            ));
        }),
    );

    // the task: full pose, or planar position when every joint turns about world z (planar3)
    let planar = n == 3 && model.name() == "planar3";
    let make_task = || {
        if planar {
            Task::planar_position(model, &frame_name)
        } else {
            Task::full_pose(model, &frame_name)
        }
    };
    let rows = if planar { 2 } else { 6 };
    // J of every state, computed beforehand so that `pinv` times the pseudoinverse alone
    let mut task = make_task().map_err(|e| format!("task: {e}"))?;
    let jacobians: Vec<Mat<f64>> = states
        .iter()
        .map(|[q, _, _]| {
            forward_kinematics(model, &mut data, q);
            task.jacobian(model, &data).map(|j| j.to_owned())
        })
        .collect::<Result<_, _>>()
        .map_err(|e| format!("task jacobian: {e}"))?;
    let mut pinv = Pinv::new(rows, n);
    pinv.compute(jacobians[0].as_ref())
        .map_err(|e| format!("pinv: {e}"))?;
    record(
        "pinv",
        time(allocations, |k| {
            let _ = black_box(pinv.compute(black_box(jacobians[k].as_ref())));
        }),
    );

    {
        forward_kinematics(model, &mut data, &states[0][0]);
        let start = rbd_core::frame_placement(model, &data, frame);
        let lin: Vec<f64> = (0..rows.min(3)).map(|i| start.translation[i]).collect();
        let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
        let trajectory = QuinticLine::new(lin, end, 1.0);
        let mut controller = ResolvedAcceleration::new(
            model,
            task,
            Strategy::StabilitySwitching,
            vec![256.0; rows],
            vec![32.0; rows],
            start,
        );
        let [q, v, _] = &states[0];
        controller
            .torque(model, &mut data, &trajectory, 0.0, q, v)
            .map_err(|e| format!("resolve_step: {e}"))?;
        record(
            "resolve_step",
            time(allocations, |k| {
                let [q, v, _] = &states[k];
                let t = 0.5 * k as f64 / STATES as f64;
                let _ = black_box(controller.torque(
                    model,
                    &mut data,
                    &trajectory,
                    t,
                    black_box(q),
                    black_box(v),
                ));
            }),
        );

        // the same step as a torque QP (stability-qp) with the URDF's limits
        let task = make_task().map_err(|e| format!("task: {e}"))?;
        let zeros = vec![0.0; n];
        let limits = torque_qp_limits(model, q, &zeros, None, Strategy::StabilityQp)
            .map_err(|e| format!("qp_step: {e}"))?;
        let mut controller = ResolvedAcceleration::new(
            model,
            task,
            Strategy::StabilityQp,
            vec![256.0; rows],
            vec![32.0; rows],
            start,
        )
        .with_torque_qp(limits, 0.002, q);
        controller
            .torque(model, &mut data, &trajectory, 0.0, q, v)
            .map_err(|e| format!("qp_step: {e}"))?;
        record(
            "qp_step",
            time(allocations, |k| {
                let [q, v, _] = &states[k];
                let t = 0.5 * k as f64 / STATES as f64;
                let _ = black_box(controller.torque(
                    model,
                    &mut data,
                    &trajectory,
                    t,
                    black_box(q),
                    black_box(v),
                ));
            }),
        );
    }

    Ok(BenchReport {
        robot: model.name().to_owned(),
        dof: n,
        frame: frame_name,
        task_rows: rows,
        results,
        allocations: counts,
        instruction_set: format!("{:?}", rbd_core::instruction_set()),
    })
}

/// The keys `bench --mimic` times, in report order: the reduced algorithms of
/// [`rbd_core::MimicReduction`] (`aba` is its forward dynamics by Cholesky of the reduced M;
/// `jacobian` is J_full G; `jdot_qdot` is the full model's at (q_full, G v)).
pub const MIMIC_KEYS: [&str; 6] = ["rnea", "crba", "aba", "nle", "jacobian", "jdot_qdot"];

/// [`bench()`] in the reduced coordinates of `model`'s mimic tags (the keys [`MIMIC_KEYS`]);
/// `reduce` turns a full configuration into the reduced one.
pub fn bench_mimic(
    model: &Model,
    reduction: &mut rbd_core::MimicReduction,
    reduce: &dyn Fn(&[f64]) -> Vec<f64>,
    frame: usize,
    allocations: &dyn Fn() -> usize,
) -> Result<BenchReport, String> {
    let nr = reduction.nv();
    let pick = |x: &[f64]| -> Vec<f64> {
        reduction
            .independent_coordinates()
            .iter()
            .map(|&k| x[k])
            .collect()
    };
    let states: Vec<[Vec<f64>; 3]> = random_states(model, STATES, 0x5EED)
        .iter()
        .map(|[q, v, a]| [reduce(q), pick(v), pick(a)])
        .collect();
    let mut data = Data::new(model);
    let mut results = std::collections::BTreeMap::new();
    let mut counts = std::collections::BTreeMap::new();
    let mut record = |key: &str, (ns, allocs): (f64, usize)| {
        results.insert(key.to_owned(), ns);
        counts.insert(key.to_owned(), allocs);
    };
    // every timed call made once first: one that fails is an error, not a time
    let taus: Vec<Vec<f64>> = states
        .iter()
        .map(|[q, v, a]| reduction.rnea(model, &mut data, q, v, a).to_vec())
        .collect();
    for ([q, v, _], tau) in states.iter().zip(&taus) {
        reduction
            .forward_dynamics(model, &mut data, q, v, tau)
            .map_err(|e| e.to_string())?;
    }
    let mut full_jacobian = Mat::<f64>::zeros(6, model.nv());
    let mut jacobian = Mat::<f64>::zeros(6, nr);
    {
        let (q, v) = reduction.load_state(&states[0][0], Some(&states[0][1]));
        let (q, v) = (q.to_vec(), v.to_vec());
        forward_kinematics_velocity(model, &mut data, &q, &v);
        frame_jacobian(
            model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            full_jacobian.as_mut(),
        )
        .map_err(|e| e.to_string())?;
        frame_bias_acceleration(model, &data, frame).map_err(|e| e.to_string())?;
    }
    record(
        "rnea",
        time(allocations, |k| {
            let [q, v, a] = &states[k];
            black_box(reduction.rnea(model, &mut data, black_box(q), black_box(v), black_box(a)));
        }),
    );
    record(
        "crba",
        time(allocations, |k| {
            black_box(reduction.crba(model, &mut data, black_box(&states[k][0])));
        }),
    );
    record(
        "aba",
        time(allocations, |k| {
            let [q, v, _] = &states[k];
            let _ = black_box(reduction.forward_dynamics(
                model,
                &mut data,
                black_box(q),
                black_box(v),
                black_box(&taus[k]),
            ));
        }),
    );
    record(
        "nle",
        time(allocations, |k| {
            let [q, v, _] = &states[k];
            black_box(reduction.nonlinear_effects(model, &mut data, black_box(q), black_box(v)));
        }),
    );
    record(
        "jacobian",
        time(allocations, |k| {
            reduction.load_state(black_box(&states[k][0]), None);
            let (q, _) = reduction.full_state();
            rbd_core::forward_kinematics(model, &mut data, q);
            let _ = frame_jacobian(
                model,
                &data,
                frame,
                ReferenceFrame::LocalWorldAligned,
                full_jacobian.as_mut(),
            );
            reduction.reduce_columns(full_jacobian.as_ref(), jacobian.as_mut());
            black_box(&jacobian);
        }),
    );
    record(
        "jdot_qdot",
        time(allocations, |k| {
            let [q, v, _] = &states[k];
            reduction.load_state(black_box(q), Some(black_box(v)));
            let (q, v) = reduction.full_state();
            forward_kinematics_velocity(model, &mut data, q, v);
            let _ = black_box(frame_bias_acceleration(model, &data, frame));
        }),
    );
    Ok(BenchReport {
        robot: model.name().to_owned(),
        dof: nr,
        frame: model.frames()[frame].name.clone(),
        task_rows: 6,
        results,
        allocations: counts,
        instruction_set: format!("{:?}", rbd_core::instruction_set()),
    })
}
