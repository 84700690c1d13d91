//! No heap allocation after setup in the secondary objectives: the joint-limit and posture
//! gradients, the manipulability gradient, and a full control step with all three objectives
//! on the iiwa, on the dense and on the recursive path (`add_null_space_acceleration` of both
//! resolvers), counted by a global allocator that counts only on the thread under test.

use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_jacobian::{ManipulabilityGradient, Task, TaskRow};
use rbd_resolve::Strategy;
use rbd_resolve::objectives::{joint_limit_barrier, posture};
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::secondary::{
    JointLimitObjective, PostureObjective, RestPosture, SecondaryObjectives, SecondarySpec,
};
use rbd_sim::{QuinticLine, ResolvePath, ResolvedAcceleration};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn the_counter_sees_allocations() {
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1.0_f64; 8]))).0 >= 1);
}

#[test]
fn secondary_objectives_allocate_nothing() {
    let model = Model::from_urdf_str(include_str!("../robots/iiwa.urdf")).unwrap();
    let n = model.nv();
    let q = [0.3, 1.9, -0.4, -2.0, 0.5, 1.2, -0.7];
    let v = [0.5, -1.0, 0.7, 1.2, -0.3, 0.9, 1.5];
    let lower: Vec<f64> = model.joints().iter().map(|j| j.limits.lower).collect();
    let upper: Vec<f64> = model.joints().iter().map(|j| j.limits.upper).collect();
    let mut g = vec![0.0; n];
    let (count, h) = allocations_in(|| joint_limit_barrier(&q, &lower, &upper, 0.1, &mut g));
    assert_eq!(count, 0, "joint_limit_barrier allocated");
    assert!(
        h > 0.0,
        "q is inside the margin of joints 2 and 4: the test must exercise it"
    );
    assert_eq!(
        allocations_in(|| posture(&q, &[0.0; 7], &mut g)).0,
        0,
        "posture"
    );
    let mut grad = ManipulabilityGradient::new(&model, "lbr_iiwa_link_7", &TaskRow::ALL).unwrap();
    let (count, w) = allocations_in(|| grad.compute(&model, &q).unwrap());
    assert_eq!(count, 0, "ManipulabilityGradient::compute allocated");
    assert!(w > 0.0);

    let spec = SecondarySpec {
        joint_limits: Some(JointLimitObjective {
            gain: 100.0,
            margin: 0.1,
        }),
        posture: Some(PostureObjective {
            gain: 4.0,
            rest: RestPosture::MidRange,
        }),
        manipulability: Some(10.0),
        damping: 20.0,
    };
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let start = frame_placement(&model, &data, model.frame_index("lbr_iiwa_link_7").unwrap());
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    for rows in [&TaskRow::ALL[..3], &TaskRow::ALL[..]] {
        for strategy in [
            Strategy::MinimumNorm,
            Strategy::StabilitySwitching,
            Strategy::DampedTorque { beta: 0.5 },
        ] {
            for path in [ResolvePath::Dense, ResolvePath::Recursive] {
                let task = Task::new(&model, "lbr_iiwa_link_7", rows).unwrap();
                let objectives = SecondaryObjectives::new(&model, &task, &spec, &q).unwrap();
                let m = rows.len();
                let mut c = ResolvedAcceleration::new(
                    &model,
                    task,
                    strategy,
                    vec![256.0; m],
                    vec![32.0; m],
                    start,
                );
                c.path = path;
                c.set_secondary(Some(objectives));
                c.torque(&model, &mut data, &trajectory, 0.0, &q, &v)
                    .unwrap();
                let (count, _) = allocations_in(|| {
                    c.torque(&model, &mut data, &trajectory, 0.1, &q, &v)
                        .unwrap();
                });
                assert_eq!(
                    count, 0,
                    "control step with objectives, {strategy}, {path:?}, m = {m}"
                );
                let costs = c.secondary_costs().unwrap();
                assert!(
                    costs.joint_limits.is_some()
                        && costs.posture.is_some()
                        && costs.manipulability.is_some()
                );
            }
        }
    }
}
