//! The scenario key `external_force` in closed loop (the iiwa's position task): a wrench the
//! controller knows is rejected exactly (the run tracks as without it: the same joint path to
//! round-off when the controller runs in every RK4 stage, and nearly so with the torque held
//! over each step), one it does not know leaves a tracking error the known one does not; the
//! controllers' compensation itself (τ with forces, then the plant's ABA with the same forces
//! gives the commanded θ̈); and the setup errors that name the key.

use std::path::Path;

use rbd_control::{Controller, JointComputedTorque, ResolvedAcceleration, Waypoints};
use rbd_core::{
    ApplicationPoint, Data, Force, Model, aba_with_forces, add_world_wrench, forward_kinematics,
    frame_placement,
};
use rbd_jacobian::Task;
use rbd_resolve::Strategy;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::{Prepared, RunResult, Scenario, Simulation, Status, Trajectory};
use serde_json::{Value, json};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenarios/iiwa-position.json` over its first 0.6 s, with `external_force` (if any) and
/// `controller_in_rk4_stages`.
fn scenario(force: Option<Value>, in_stages: bool) -> Value {
    let text = std::fs::read_to_string(root().join("scenarios/iiwa-position.json")).unwrap();
    let mut value: Value = serde_json::from_str(&text).unwrap();
    value["duration"] = json!(0.6);
    value["controller_in_rk4_stages"] = json!(in_stages);
    if let Some(force) = force {
        value["external_force"] = force;
    }
    value
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let folder = root().join("scenarios");
    let scenario =
        Scenario::from_json(&value.to_string(), &folder, "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "test.json").map_err(|e| e.to_string())
}

fn run(value: &Value) -> RunResult {
    let prepared = prepare(value).unwrap();
    let result = rbd_sim::run(&prepared, Strategy::MinimumNorm, None, None).unwrap();
    assert_eq!(result.summary.status, Status::Completed);
    result
}

/// A push on the fifth link, at a point off its origin, with a moment, over [0.1, 0.4) s.
fn push(known: bool) -> Value {
    json!({"frame": "lbr_iiwa_link_5", "force": [30, -20, 40], "torque": [0, 2, -1],
           "point": [0.02, 0.0, 0.05], "start": 0.1, "end": 0.4, "known": known})
}

/// Largest |q_a − q_b| over every recorded step.
fn path_difference(a: &RunResult, b: &RunResult) -> f64 {
    assert_eq!(a.record.len(), b.record.len());
    (0..a.record.len())
        .flat_map(|k| {
            let (qa, qb) = (a.record.q_at(k), b.record.q_at(k));
            qa.iter()
                .zip(qb)
                .map(|(x, y)| (x - y).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

fn max_error(r: &RunResult) -> f64 {
    r.summary.max_position_error.unwrap()
}

#[test]
fn a_known_force_is_rejected_exactly_when_the_controller_runs_in_every_stage() {
    let free = run(&scenario(None, true));
    let known = run(&scenario(Some(push(true)), true));
    let unknown = run(&scenario(Some(push(false)), true));
    // the compensated plant moves as the unforced one, to round-off
    let known_gap = path_difference(&free, &known);
    assert!(
        known_gap < 1e-10,
        "known force: the joint path moved by {known_gap:e} rad"
    );
    assert!((max_error(&known) - max_error(&free)).abs() < 1e-10);
    // the unknown push deflects the arm by far more than the tracking error without it
    let unknown_gap = path_difference(&free, &unknown);
    assert!(
        unknown_gap > 1e-4,
        "unknown force: the joint path moved by {unknown_gap:e} rad"
    );
    assert!(
        max_error(&unknown) > 100.0 * max_error(&free).max(1e-6),
        "unknown force: tracking error {:e} against {:e} without it",
        max_error(&unknown),
        max_error(&free)
    );
}

#[test]
fn a_known_force_is_rejected_with_the_torque_held_over_each_step() {
    let free = run(&scenario(None, false));
    let known = run(&scenario(Some(push(true)), false));
    let unknown = run(&scenario(Some(push(false)), false));
    // the held compensation is the force's at the step's start: what is left is what the
    // arm's motion within a 2 ms step changes, and the window's edges, which the plant's RK4
    // stages see before the controller does (iiwa: 3.3e-5 m of extra error against 2.1e-2 m
    // unknown, a joint path 8.8e-3 rad off the free one against 3.0 rad: the push drives the
    // minimum-norm null space, which nothing holds)
    let (known_gap, unknown_gap) = (
        path_difference(&free, &known),
        path_difference(&free, &unknown),
    );
    let excess = |r: &RunResult| max_error(r) - max_error(&free);
    assert!(
        known_gap < 1e-2 * unknown_gap,
        "known {known_gap:e} vs unknown {unknown_gap:e} rad"
    );
    assert!(excess(&known).abs() < 1e-2 * excess(&unknown));
}

#[test]
fn forces_outside_their_window_change_nothing() {
    let free = run(&scenario(None, false));
    let late = json!({"frame": "lbr_iiwa_link_5", "force": [30, -20, 40], "start": 0.7});
    let late = run(&scenario(Some(late), false));
    assert_eq!(path_difference(&free, &late), 0.0);
}

#[test]
fn two_halves_act_as_the_whole() {
    // a constant force at the frame origin, and the same as a list of two halves, one of them
    // at the origin given explicitly in frame coordinates
    let origin = json!({"frame": "lbr_iiwa_link_7", "force": [0, 0, -10]});
    let halves = json!([
        {"frame": "lbr_iiwa_link_7", "force": [0, 0, -5]},
        {"frame": "lbr_iiwa_link_7", "force": [0, 0, -5], "point": [0, 0, 0]}
    ]);
    let a = run(&scenario(Some(origin), false));
    let b = run(&scenario(Some(halves), false));
    assert!(path_difference(&a, &b) < 1e-12);
}

#[test]
fn a_step_with_forces_allocates_nothing() {
    for in_stages in [false, true] {
        let forces = json!([push(true), push(false)]);
        let prepared = prepare(&scenario(Some(forces), in_stages)).unwrap();
        let mut sim = Simulation::new(&prepared, Strategy::MinimumNorm).unwrap();
        sim.keep_record(false);
        assert!(sim.step(None).unwrap());
        let (count, ()) = allocations_in(|| {
            for _ in 0..200 {
                sim.step(None).unwrap();
            }
        });
        assert_eq!(
            count, 0,
            "allocations in 200 control periods (in stages: {in_stages})"
        );
    }
}

#[test]
fn setup_errors_name_the_key() {
    let bad = json!({"frame": "hand", "force": [0, 0, 1]});
    assert_eq!(
        prepare(&scenario(Some(bad), false)).err().unwrap(),
        "test.json: `external_force.frame`: the URDF has no link or frame 'hand'"
    );
    let bad = json!([{"frame": "lbr_iiwa_link_7", "force": [0, 0, 1]}, {"frame": "hand", "force": [0, 0, 1]}]);
    assert_eq!(
        prepare(&scenario(Some(bad), false)).err().unwrap(),
        "test.json: `external_force[1].frame`: the URDF has no link or frame 'hand'"
    );
    let bad = json!({"frame": "lbr_iiwa_link_7", "force": [0, 0, "x"]});
    assert_eq!(
        prepare(&scenario(Some(bad), false)).err().unwrap(),
        "`external_force.force`: expected three numbers [x, y, z], found [0,0,\"x\"]"
    );
}

/// A law that cannot take forces (the trait's default).
struct Deaf(ResolvedAcceleration);

impl Controller for Deaf {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&[f64], rbd_control::ControlError> {
        self.0.torque(model, data, trajectory, t, q, v)
    }
    fn error(&self) -> &[f64] {
        self.0.error()
    }
    fn acceleration(&self) -> &[f64] {
        self.0.acceleration()
    }
}

#[test]
fn a_known_force_needs_a_controller_that_takes_it() {
    let prepared = prepare(&scenario(Some(push(true)), false)).unwrap();
    let model = &prepared.model;
    let task = prepared.scenario.build_task(model).unwrap();
    let frame = task.frame();
    let law = ResolvedAcceleration::new(
        model,
        task,
        Strategy::MinimumNorm,
        vec![256.0; 3],
        vec![32.0; 3],
        prepared.start_pose,
    );
    let refused =
        Simulation::with_controller(&prepared, Box::new(Deaf(law)), "deaf", "deaf", frame);
    assert_eq!(
        refused.err().unwrap().to_string(),
        "iiwa-position: `external_force.known`: this controller cannot take external forces (Controller::set_external_forces returned false)"
    );
}

/// The iiwa at a bent posture, moving, with two world forces on two links.
fn iiwa_state() -> (Model, Vec<f64>, Vec<f64>, Vec<Force>) {
    let model = Model::from_urdf_file(root().join("robots/iiwa.urdf")).unwrap();
    let q: Vec<f64> = (0..7).map(|i| 0.4 - 0.15 * i as f64).collect();
    let v: Vec<f64> = (0..7).map(|i| 0.3 * (i as f64).sin()).collect();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let mut fext = vec![Force::ZERO; 7];
    for (frame, force, at) in [
        (
            "lbr_iiwa_link_4",
            [10.0, 0.0, -5.0],
            ApplicationPoint::InFrame([0.0, 0.05, 0.1].into()),
        ),
        (
            "lbr_iiwa_link_7",
            [0.0, 20.0, 0.0],
            ApplicationPoint::FrameOrigin,
        ),
    ] {
        let f = model.frame_index(frame).unwrap();
        add_world_wrench(
            &model,
            &data,
            &mut fext,
            f,
            &force.into(),
            &[0.0, 1.0, 0.0].into(),
            at,
        );
    }
    (model, q, v, fext)
}

#[test]
fn the_controllers_compensate_the_forces_they_are_told_of() {
    let (model, q, v, fext) = iiwa_state();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let tip = model.frame_index("lbr_iiwa_link_7").unwrap();
    let start = frame_placement(&model, &data, tip);
    let line = rbd_control::QuinticLine::new(
        start.translation.iter().copied().collect(),
        start.translation.iter().map(|x| x + 0.1).collect(),
        1.0,
    );
    for strategy in [Strategy::MinimumNorm, Strategy::DampedTorque { beta: 0.5 }] {
        for path in [
            rbd_control::ResolvePath::Dense,
            rbd_control::ResolvePath::Recursive,
        ] {
            let task = Task::position_3d(&model, "lbr_iiwa_link_7").unwrap();
            let mut law = ResolvedAcceleration::new(
                &model,
                task,
                strategy,
                vec![256.0; 3],
                vec![32.0; 3],
                start,
            );
            law.path = path;
            assert!(Controller::set_external_forces(&mut law, Some(&fext)));
            let tau = law
                .torque(&model, &mut data, &line, 0.3, &q, &v)
                .unwrap()
                .to_vec();
            // the plant under the same forces accelerates exactly as commanded
            let ddq = aba_with_forces(&model, &mut data, &q, &v, &tau, &fext)
                .unwrap()
                .to_vec();
            for (a, b) in ddq.iter().zip(law.acceleration()) {
                assert!(
                    (a - b).abs() < 1e-9 * b.abs().max(1.0),
                    "{strategy:?} {path:?}: {a} vs {b}"
                );
            }
        }
    }
    // joint computed torque likewise
    let goal: Vec<f64> = q.iter().map(|x| x + 0.2).collect();
    let path = Waypoints::new(q.clone(), vec![goal], &[1.0]);
    let mut law = JointComputedTorque::new(&model, vec![100.0; 7], vec![20.0; 7]).unwrap();
    law.set_external_forces(Some(&fext));
    let tau = law.torque(&model, &mut data, &path, 0.4, &q, &v).to_vec();
    let ddq = aba_with_forces(&model, &mut data, &q, &v, &tau, &fext)
        .unwrap()
        .to_vec();
    for (a, b) in ddq.iter().zip(law.acceleration()) {
        assert!(
            (a - b).abs() < 1e-9 * b.abs().max(1.0),
            "joint control: {a} vs {b}"
        );
    }
    // forgotten, they are not compensated
    law.set_external_forces(None);
    let plain = law.torque(&model, &mut data, &path, 0.4, &q, &v).to_vec();
    assert!(plain.iter().zip(&tau).any(|(a, b)| (a - b).abs() > 1e-3));
}
