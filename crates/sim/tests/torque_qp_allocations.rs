//! A counting global allocator proves that a torque-QP control step (`rbd_control::torque_qp`)
//! allocates nothing once built, on the iiwa's M, N and J, with limits active and without.

use faer::Mat;
use rbd_control::torque_qp::{QpInputs, QpLimits, QpMethod, TorqueQp, TsidWeights};
use rbd_control::viability::JointBounds;
use rbd_core::{Data, Model, crba, forward_kinematics, nonlinear_effects};
use rbd_jacobian::{ReferenceFrame, frame_jacobian};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn a_qp_step_allocates_nothing() {
    let path = format!("{}/../../robots/iiwa.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = Model::from_urdf_file(path).unwrap();
    let n = model.nv();
    let mut data = Data::new(&model);
    let q: Vec<f64> = (0..n).map(|k| 0.3 * (k as f64 + 1.0).sin()).collect();
    let v: Vec<f64> = (0..n).map(|k| 0.5 * (k as f64 * 0.7).cos()).collect();
    let mass = crba(&model, &mut data, &q).clone();
    let nle = nonlinear_effects(&model, &mut data, &q, &v).to_vec();
    forward_kinematics(&model, &mut data, &q);
    let mut jacobian = Mat::zeros(6, n);
    let tip = model.frames().len() - 1;
    frame_jacobian(
        &model,
        &data,
        tip,
        ReferenceFrame::LocalWorldAligned,
        jacobian.as_mut(),
    )
    .unwrap();
    let r = vec![2.0, -1.0, 0.5, 0.3, 0.2, -0.4];
    let joints = model
        .joints()
        .iter()
        .map(|j| JointBounds {
            lower: j.limits.lower,
            upper: j.limits.upper,
            velocity: j.limits.velocity,
            max_deceleration: 20.0,
        })
        .collect();
    for effort in [f64::INFINITY, 30.0] {
        let limits = QpLimits {
            effort: vec![effort; n],
            joints: Vec::clone(&joints),
        };
        let mut qp = TorqueQp::new(n, 6, limits, 0.002);
        let inputs = QpInputs {
            inertia: mass.as_ref(),
            nonlinear: &nle,
            jacobian: jacobian.as_ref(),
            task_acceleration: &r,
            position: &q,
            velocity: &v,
            posture_reference: &q,
        };
        for method in [QpMethod::Stability, QpMethod::Tsid(TsidWeights::default())] {
            qp.solve(method, &inputs).unwrap();
            let (count, _) = allocations_in(|| {
                qp.solve(method, &inputs).unwrap();
            });
            assert_eq!(count, 0, "{method:?}, effort {effort}: {count} allocations");
        }
    }
}
