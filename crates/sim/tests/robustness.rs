//! Robustness of the closed loop: singular configurations give finite torques or report the
//! rank lost, a controller step allocates nothing, and out-of-limit starts are reported.

use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_jacobian::Task;
use rbd_resolve::Strategy;
use rbd_sim::alloc_count::{CountingAllocator, allocations, allocations_in};
use rbd_sim::{QuinticLine, ResolvedAcceleration};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn robot(file: &str) -> Model {
    Model::from_urdf_file(format!(
        "{}/../../robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// A controller for `task` at `q`, asked to move the tip 5 cm along x over 1 s.
fn controller(
    model: &Model,
    task: Task,
    strategy: Strategy,
    q: &[f64],
) -> (ResolvedAcceleration, QuinticLine) {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let start = frame_placement(model, &data, task.frame());
    let rows: Vec<usize> = task
        .rows()
        .iter()
        .filter(|r| !r.is_angular())
        .map(|r| r.index())
        .collect();
    let from: Vec<f64> = rows.iter().map(|&i| start.translation[i]).collect();
    let mut to = from.clone();
    to[0] += 0.05;
    let m = task.dim();
    let trajectory = QuinticLine::new(from, to, 1.0);
    (
        ResolvedAcceleration::new(model, task, strategy, vec![256.0; m], vec![32.0; m], start),
        trajectory,
    )
}

/// At a singular posture every strategy returns finite torques, and the rank J⁺ found is below
/// the task dimension. None may refuse: the pseudoinverses truncate the lost rank (relative
/// tolerance), the weighted inverses fall back from their QR to the SVD at a zero pivot, and M
/// stays positive definite, so an error here (a `ControlError` of any variant) is a failure.
fn check_singular(
    model: &Model,
    make_task: &dyn Fn() -> Task,
    q: &[f64],
    v: &[f64],
    expected_rank_below: usize,
) {
    for strategy in Strategy::all_default() {
        let (mut ctl, trajectory) = controller(model, make_task(), strategy, q);
        let mut data = Data::new(model);
        let tau = ctl
            .torque(model, &mut data, &trajectory, 0.3, q, v)
            .unwrap_or_else(|e| panic!("{}: refused a singular instant: {e:?}", strategy.name()));
        assert!(
            tau.iter().all(|t| t.is_finite()),
            "{}: τ = {tau:?}",
            strategy.name()
        );
        let d = ctl.diagnostics().unwrap();
        assert!(
            d.rank < expected_rank_below,
            "{}: rank {} not reported lost",
            strategy.name(),
            d.rank
        );
        assert!(d.stability_index.is_finite());
    }
}

#[test]
fn outstretched_planar_arm_is_finite_for_every_strategy() {
    let model = robot("planar3.urdf");
    // straight along x: J = [[0, 0, 0], [3, 2, 1]], rank 1 of 2
    check_singular(
        &model,
        &|| Task::planar_position(&model, "tip").unwrap(),
        &[0.0, 0.0, 0.0],
        &[0.2, -0.1, 0.3],
        2,
    );
}

#[test]
fn iiwa_at_shoulder_and_wrist_singularity_is_finite_for_every_strategy() {
    let model = robot("iiwa.urdf");
    // q2 = 0 aligns joints 1 and 3, q6 = 0 aligns joints 5 and 7 (and q4 = 0 stretches the arm):
    // the 6×7 pose Jacobian loses rank
    let q = [0.3, 0.0, -0.2, 0.0, 0.4, 0.0, 0.1];
    check_singular(
        &model,
        &|| Task::full_pose(&model, "lbr_iiwa_link_7").unwrap(),
        &q,
        &[0.1; 7],
        6,
    );
}

#[test]
fn a_controller_step_allocates_nothing() {
    let model = robot("iiwa.urdf");
    let q = [0.1, 0.5, -0.2, -1.0, 0.3, 0.8, 0.1];
    let v = [0.2, -0.1, 0.3, 0.1, -0.2, 0.1, 0.05];
    for strategy in Strategy::all_default() {
        for task in [
            Task::position_3d(&model, "lbr_iiwa_link_7"),
            Task::full_pose(&model, "lbr_iiwa_link_7"),
        ] {
            let (mut ctl, trajectory) = controller(&model, task.unwrap(), strategy, &q);
            let mut data = Data::new(&model);
            ctl.torque(&model, &mut data, &trajectory, 0.1, &q, &v)
                .unwrap();
            let (count, _) = allocations_in(|| {
                ctl.torque(&model, &mut data, &trajectory, 0.2, &q, &v)
                    .unwrap()
            });
            assert_eq!(count, 0, "{}: {count} allocations", strategy.name());
        }
    }
    assert!(allocations() > 0, "the counter counts");
}

/// The same with an orientation path on the pose task: R_d, ω_d, α_d are sampled and fed
/// forward without allocating.
#[test]
fn a_controller_step_with_an_orientation_path_allocates_nothing() {
    use nalgebra::Rotation3;
    use rbd_sim::trajectory::{OrientationPath, OrientationSample, Oriented};
    let model = robot("iiwa.urdf");
    let q = [0.1, 0.5, -0.2, -1.0, 0.3, 0.8, 0.1];
    let v = [0.2, -0.1, 0.3, 0.1, -0.2, 0.1, 0.05];
    for strategy in Strategy::all_default() {
        let task = Task::full_pose(&model, "lbr_iiwa_link_7").unwrap();
        let (mut ctl, line) = controller(&model, task, strategy, &q);
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let start = frame_placement(&model, &data, ctl.task().frame()).rotation;
        let goals = [
            Rotation3::from_euler_angles(0.3, 0.0, 0.2).matrix() * start,
            Rotation3::from_euler_angles(0.0, -0.4, 0.1).matrix() * start,
        ];
        let trajectory = Oriented {
            position: Box::new(line),
            orientation: OrientationPath::new(start, &goals, &[0.5, 0.5]).unwrap(),
        };
        let mut sample = OrientationSample::default();
        assert!(rbd_sim::Trajectory::sample_orientation(
            &trajectory,
            0.2,
            &mut sample
        ));
        assert!(
            sample.angular_velocity.norm() > 0.1,
            "the path moves at t = 0.2 s"
        );
        ctl.torque(&model, &mut data, &trajectory, 0.1, &q, &v)
            .unwrap();
        let (count, _) = allocations_in(|| {
            ctl.torque(&model, &mut data, &trajectory, 0.2, &q, &v)
                .unwrap()
        });
        assert_eq!(count, 0, "{}: {count} allocations", strategy.name());
        // and it is used: the torque differs from the held orientation's
        let (mut held, line) = controller(
            &model,
            Task::full_pose(&model, "lbr_iiwa_link_7").unwrap(),
            strategy,
            &q,
        );
        let tau_held = held
            .torque(&model, &mut data, &line, 0.2, &q, &v)
            .unwrap()
            .to_vec();
        let tau = ctl
            .torque(&model, &mut data, &trajectory, 0.2, &q, &v)
            .unwrap();
        assert!(tau.iter().zip(&tau_held).any(|(a, b)| (a - b).abs() > 1e-3));
    }
}
