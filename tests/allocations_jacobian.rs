//! No heap allocation after setup: J in three frames, J̇, J̇q̇, the frame velocity and
//! acceleration derivatives, the task methods (with pointing
//! rows too), the minors,
//! the manipulability, the determinant and the aspect tracker (within its capacity), counted by
//! a global allocator that counts only on the thread under test.

use faer::Mat;
use rbd_core::spatial::Pose;
use rbd_core::{Data, Model, forward_kinematics_velocity};
use rbd_jacobian::{
    AspectTracker, FrameDerivatives, FullRowRankMinors, Pointing, ReferenceFrame, Task, TaskRow,
    determinant, frame_bias_acceleration, frame_id, frame_jacobian, frame_jacobian_time_derivative,
    manipulability, orientation_error, planar3_paper_minors,
};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_counter_sees_allocations() {
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1.0_f64; 8]))).0 >= 1);
}

#[test]
fn hot_paths_allocate_nothing() {
    let panda = Model::from_urdf_str(include_str!("fixtures/urdf/panda.urdf")).unwrap();
    let planar = Model::from_urdf_str(include_str!("../robots/planar3.urdf")).unwrap();
    let mut data = Data::new(&panda);
    let mut planar_data = Data::new(&planar);
    let q = [0.3, -0.5, 0.8, -2.0, 0.4, 1.9, -0.7, 0.02, 0.03];
    let v = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5, 0.1, -0.1];
    forward_kinematics_velocity(&panda, &mut data, &q, &v);
    forward_kinematics_velocity(
        &planar,
        &mut planar_data,
        &[3.0, -1.5, 0.2],
        &[1.0, -1.0, 0.5],
    );
    let frame = frame_id(&panda, "panda_hand_tcp").unwrap();
    let mut j = Mat::<f64>::zeros(6, 9);
    let mut dj = Mat::<f64>::zeros(6, 9);
    let mut pose_task = Task::full_pose(&panda, "panda_hand_tcp").unwrap();
    let mut position_task = Task::position_3d(&panda, "panda_hand_tcp").unwrap();
    let mut custom = Task::new(
        &panda,
        "panda_hand_tcp",
        &[TaskRow::AngularZ, TaskRow::LinearY],
    )
    .unwrap();
    let mut planar_task = Task::planar_position(&planar, "tip").unwrap();
    let pointing = Pointing::new("panda_hand_tcp", [0.0, 0.0, 1.0], [0.3, 0.0, -1.0]).unwrap();
    let mut pointing_task =
        Task::with_pointing(&panda, "panda_hand_tcp", &TaskRow::ALL[..3], pointing).unwrap();
    let mut minors6 = FullRowRankMinors::lexicographic(6, 9).unwrap();
    let mut minors3 = FullRowRankMinors::lexicographic(3, 9).unwrap();
    let mut cyclic = FullRowRankMinors::cyclic(2, 3).unwrap();
    let mut tracker = AspectTracker::with_capacity(3, 1e-9, 16).unwrap();
    let target = Pose::IDENTITY;
    let mut sink = 0.0;

    let (count, ()) = allocations_in(|| {
        for step in 0..3 {
            for reference in [
                ReferenceFrame::World,
                ReferenceFrame::LocalWorldAligned,
                ReferenceFrame::Local,
            ] {
                frame_jacobian(&panda, &data, frame, reference, j.as_mut()).unwrap();
                frame_jacobian_time_derivative(&panda, &data, frame, reference, dj.as_mut())
                    .unwrap();
                sink += j[(0, 0)] + dj[(0, 0)];
            }
            sink += frame_bias_acceleration(&panda, &data, frame)
                .unwrap()
                .linear
                .x;
            let jt = pose_task.jacobian(&panda, &data).unwrap();
            sink += minors6.compute(jt).unwrap()[0];
            sink += manipulability(jt).unwrap();
            sink += pose_task.bias_acceleration(&panda, &data).unwrap()[0];
            sink += pose_task.velocity(&panda, &data).unwrap()[0];
            sink += pose_task.pose_error(&panda, &data, &target).unwrap()[5];
            let jp = position_task.jacobian(&panda, &data).unwrap();
            sink += minors3.compute(jp).unwrap()[0];
            sink += minors3.manipulability();
            sink += position_task.position(&panda, &data).unwrap()[2];
            sink += custom.jacobian(&panda, &data).unwrap()[(0, 0)];
            sink += custom.bias_acceleration(&panda, &data).unwrap()[1];
            sink += pointing_task.jacobian(&panda, &data).unwrap()[(4, 0)];
            sink += pointing_task.bias_acceleration(&panda, &data).unwrap()[4];
            sink += pointing_task.velocity(&panda, &data).unwrap()[3];
            sink += pointing_task.pose_error(&panda, &data, &target).unwrap()[4];
            sink += pointing_task.position(&panda, &data).unwrap()[3];
            let jq = planar_task.jacobian(&planar, &planar_data).unwrap();
            sink += planar3_paper_minors(jq).unwrap()[2];
            sink += determinant(jq.subcols(0, 2)).unwrap();
            let d = cyclic.compute(jq).unwrap();
            tracker.record(step as f64 * 0.002, d).unwrap();
            sink += planar_task.position(&planar, &planar_data).unwrap()[0];
            sink += orientation_error(&data.placements[3].rotation, &data.placements[5].rotation).x;
        }
    });
    assert!(sink.is_finite());
    assert_eq!(count, 0, "{count} allocations on the hot path");
}

#[test]
fn frame_derivatives_allocate_nothing() {
    let panda = Model::from_urdf_str(include_str!("fixtures/urdf/panda.urdf")).unwrap();
    let mut data = Data::new(&panda);
    let mut derivatives = FrameDerivatives::new(&panda);
    let frame = frame_id(&panda, "panda_hand_tcp").unwrap();
    let q = [0.3, -0.5, 0.8, -2.0, 0.4, 1.9, -0.7, 0.02, 0.03];
    let v = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5, 0.1, -0.1];
    let a = [0.2, 0.1, -0.4, 0.3, 0.9, -0.2, 0.1, 0.0, 0.5];
    let mut sink = 0.0;
    let (count, ()) = allocations_in(|| {
        derivatives.compute(&panda, &mut data, &q, &v, &a);
        for reference in [
            ReferenceFrame::World,
            ReferenceFrame::LocalWorldAligned,
            ReferenceFrame::Local,
        ] {
            derivatives.frame(&panda, frame, reference).unwrap();
            sink += derivatives.acceleration_dq()[(0, 0)]
                + derivatives.classical_acceleration_dv()[(1, 1)];
        }
    });
    assert!(sink.is_finite());
    assert_eq!(count, 0, "{count} allocations in the frame derivatives");
}
