//! Runs the controller's resolution step many times on prepared states, for instruction counts
//! under `valgrind --tool=callgrind` (repeatable whatever else the machine is doing): the
//! per-call count is the difference of two runs with different CALLS.
//!
//! `cargo build --release -p rbd-sim --example resolve_profile`
//! `valgrind --tool=callgrind target/release/examples/resolve_profile auto stability-switching robots/panda_arm.urdf 2000`
//!
//! ROBOT is a URDF file or a number n of joints (the generated chain of `rbd-sim bench
//! --scaling`); PATH is `auto`, `dense` or `recursive`. A fifth argument `secondary` adds the
//! three secondary objectives (joint limits, posture, manipulability; `rbd_sim::secondary`),
//! `limits` the first two.

use std::hint::black_box;

use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use rbd_jacobian::Task;
use rbd_resolve::Strategy;
use rbd_sim::workload::random_states;
use rbd_sim::{QuinticLine, ResolvePath, ResolvedAcceleration};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let usage =
        "usage: resolve_profile auto|dense|recursive STRATEGY URDF|N [CALLS [secondary|limits]]";
    let (Some(path), Some(strategy), Some(robot)) = (args.get(1), args.get(2), args.get(3)) else {
        return Err(usage.to_owned());
    };
    let calls: usize = args.get(4).and_then(|c| c.parse().ok()).unwrap_or(2000);
    let path = match path.as_str() {
        "auto" => ResolvePath::Auto,
        "dense" => ResolvePath::Dense,
        "recursive" => ResolvePath::Recursive,
        other => return Err(format!("unknown path `{other}`; {usage}")),
    };
    let strategy: Strategy = strategy.parse().map_err(|e| format!("{e}"))?;
    let model = match robot.parse::<usize>() {
        Ok(n) => rbd_sim::workload::scaling_chain(n).map_err(|e| e.to_string())?,
        Err(_) => Model::from_urdf_file(robot).map_err(|e| format!("{robot}: {e}"))?,
    };
    let frame = model.frames().len() - 1;
    let frame_name = model.frames()[frame].name.clone();
    let states = random_states(&model, 64, 0x5EED);
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &states[0][0]);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    let task = Task::full_pose(&model, &frame_name).map_err(|e| e.to_string())?;
    let mut controller =
        ResolvedAcceleration::new(&model, task, strategy, vec![256.0; 6], vec![32.0; 6], start);
    controller.path = path;
    let mode = args.get(5).map(String::as_str);
    if matches!(mode, Some("secondary" | "limits")) {
        use rbd_sim::secondary::{
            JointLimitObjective, PostureObjective, RestPosture, SecondaryObjectives, SecondarySpec,
        };
        let spec = SecondarySpec {
            joint_limits: Some(JointLimitObjective {
                gain: 400.0,
                margin: 0.1,
            }),
            posture: Some(PostureObjective {
                gain: 16.0,
                rest: RestPosture::MidRange,
            }),
            manipulability: (mode == Some("secondary")).then_some(200.0),
            damping: 40.0,
        };
        let objectives = SecondaryObjectives::new(&model, controller.task(), &spec, &states[0][0])
            .map_err(|e| e.to_string())?;
        controller.set_secondary(Some(objectives));
    }
    for c in 0..calls {
        let [q, v, _] = &states[c % states.len()];
        let t = 0.5 * (c % states.len()) as f64 / states.len() as f64;
        let tau = controller
            .torque(
                &model,
                &mut data,
                &trajectory,
                t,
                black_box(q),
                black_box(v),
            )
            .map_err(|e| e.to_string())?;
        black_box(tau);
    }
    Ok(())
}
