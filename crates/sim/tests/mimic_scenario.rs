//! Scenarios with `"mimic": true` (`scenarios/panda-gripper.json`: the Panda with its hand,
//! `panda_finger_joint2` mimicking `panda_finger_joint1`): the controller and the plant run on
//! the reduced model. Checked here: every method runs and the stable ones track; the plant's
//! reduced q̈ (Cholesky of Gᵀ M G) equals the full model's ABA with the mimic constraint's
//! force eliminated (through M⁻¹, an independent computation); the controller's commanded θ̈ is
//! what the plant then does; the reduced Jacobian maps the reduced velocity to the tip's
//! velocity of the full model; the mimicking finger follows its source exactly along the run;
//! steps allocate nothing; bad combinations are refused naming the key; without the key the
//! URDF runs as today, every joint a DOF.

use std::path::Path;

use faer::Mat;
use rbd_control::Controller;
use rbd_core::{Data, MimicReduction, aba, forward_kinematics, frame_placement, minverse};
use rbd_jacobian::{ReferenceFrame, frame_jacobian};
use rbd_resolve::Strategy;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::{Plant, Prepared, RunResult, Scenario, Simulation, Status};
use serde_json::{Value, json};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gripper() -> Value {
    let text = std::fs::read_to_string(root().join("scenarios/panda-gripper.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let folder = root().join("scenarios");
    let scenario =
        Scenario::from_json(&value.to_string(), &folder, "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "test.json").map_err(|e| e.to_string())
}

fn run(prepared: &Prepared, strategy: Strategy) -> RunResult {
    rbd_sim::run(prepared, strategy, None, None).unwrap()
}

/// A reduced state of the gripper off the start: every coordinate moved, moving.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = vec![0.1, -0.6, 0.2, -2.0, 0.3, 1.4, 0.5, 0.015];
    q.truncate(n);
    let v: Vec<f64> = (0..n).map(|i| 0.4 * ((i as f64) * 1.3).cos()).collect();
    (q, v)
}

#[test]
fn every_method_runs_on_the_reduced_model_and_the_stable_ones_track() {
    let prepared = prepare(&gripper()).unwrap();
    assert_eq!(prepared.model.nv(), 9);
    assert_eq!(prepared.coordinates.nv(), 8);
    assert_eq!(
        prepared.coordinates.v_names().last().unwrap(),
        "panda_finger_joint1"
    );
    assert!(
        prepared.warnings.iter().all(|w| !w.contains("mimic")),
        "{:?}",
        prepared.warnings
    );
    for &strategy in &prepared.scenario.methods {
        let r = run(&prepared, strategy);
        assert_eq!(r.record.q_at(0).len(), 8, "{strategy}");
        let stable = matches!(
            strategy,
            Strategy::MinimumNorm
                | Strategy::StabilitySwitching
                | Strategy::StabilityQp
                | Strategy::TsidQp { .. }
        );
        if stable {
            assert_eq!(r.summary.status, Status::Completed, "{strategy}");
            let e = r.summary.max_position_error.unwrap();
            assert!(e < 5e-3, "{strategy}: max position error {e} m");
            assert_eq!(r.summary.limit_violations, 0, "{strategy}");
        }
    }
}

#[test]
fn the_reduced_dynamics_are_the_constrained_full_dynamics() {
    // M a + N = τ_full + Φᵀ λ with Φ a = 0 (Φ = e_finger2 − e_finger1: the mimic constraint,
    // constant), solved by the full model's ABA and M⁻¹: a = a₀ + M⁻¹Φᵀ λ, λ = −Φ a₀ / Φ M⁻¹ Φᵀ.
    // It must be G q̈ with q̈ the plant's reduced forward dynamics.
    let prepared = prepare(&gripper()).unwrap();
    let model = &prepared.model;
    let mut reduction = MimicReduction::new(model).unwrap();
    let (nr, n) = (reduction.nv(), model.nv());
    let (q, v) = state(nr);
    let tau: Vec<f64> = (0..nr).map(|i| 3.0 * ((i as f64) * 0.7).sin()).collect();
    let mut plant = Plant::new(model.clone(), prepared.friction.clone())
        .with_mimic(prepared.plant_mimic.clone().unwrap());
    let mut qdd = vec![0.0; nr];
    plant.acceleration(&q, &v, &tau, &mut qdd).unwrap();

    let (q_full, v_full) = {
        let (a, b) = reduction.load_state(&q, Some(&v));
        (a.to_vec(), b.to_vec())
    };
    // a full torque whose work on the reduced motion is τ: the source joint takes it all
    let mut tau_full = vec![0.0; n];
    for (r, &dof) in reduction.independent_coordinates().iter().enumerate() {
        tau_full[dof] = tau[r];
    }
    let mut data = Data::new(model);
    let a0 = aba(model, &mut data, &q_full, &v_full, &tau_full)
        .unwrap()
        .to_vec();
    let m_inv = minverse(model, &mut data, &q_full).unwrap().clone();
    let finger = |name: &str| model.idx_v(model.joint_index(name).unwrap() + 1);
    let (f1, f2) = (finger("panda_finger_joint1"), finger("panda_finger_joint2"));
    let phi = |x: &[f64]| x[f2] - x[f1];
    let column: Vec<f64> = (0..n).map(|i| m_inv[(i, f2)] - m_inv[(i, f1)]).collect();
    let lambda = -phi(&a0) / phi(&column);
    let a: Vec<f64> = a0
        .iter()
        .zip(&column)
        .map(|(x, c)| x + lambda * c)
        .collect();
    let mut expected = vec![0.0; n];
    reduction.expand_velocity(&qdd, &mut expected);
    let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(&expected).enumerate() {
        assert!(
            (x - y).abs() < 1e-9 * scale,
            "coordinate {i}: constrained ABA {x}, reduced {y}"
        );
    }
}

#[test]
fn the_controller_reduces_the_task_and_the_plant_follows_its_command() {
    let prepared = prepare(&gripper()).unwrap();
    let model = &prepared.model;
    let reduction = prepared.mimic.clone().unwrap();
    let nr = reduction.nv();
    let (q, v) = state(nr);
    for strategy in [Strategy::MinimumNorm, "inertia-weighted".parse().unwrap()] {
        let task = prepared.scenario.build_task(model).unwrap();
        let m = task.dim();
        let mut controller = rbd_sim::ResolvedAcceleration::new(
            model,
            task,
            strategy,
            vec![256.0; m],
            vec![32.0; m],
            prepared.start_pose,
        )
        .with_mimic(model, reduction.clone());
        let mut data = Data::new(model);
        let tau = Controller::torque(
            &mut controller,
            model,
            &mut data,
            prepared.trajectory.as_ref(),
            0.3,
            &q,
            &v,
        )
        .unwrap()
        .to_vec();
        assert_eq!(tau.len(), nr);
        // computed torque on the exact reduced model: the plant does what was commanded
        let mut plant = Plant::new(model.clone(), prepared.friction.clone())
            .with_mimic(prepared.plant_mimic.clone().unwrap());
        let mut qdd = vec![0.0; nr];
        plant.acceleration(&q, &v, &tau, &mut qdd).unwrap();
        let commanded = Controller::acceleration(&controller);
        let scale = commanded.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in qdd.iter().zip(commanded) {
            assert!(
                (a - b).abs() < 1e-9 * scale,
                "{strategy}: {qdd:?} vs {commanded:?}"
            );
        }
        // J_r v is the tip's velocity of the full model at (expand(q), G v)
        let jr = Controller::task_jacobian(&controller).unwrap().to_owned();
        assert_eq!((jr.nrows(), jr.ncols()), (6, nr));
        let mut full = reduction.clone();
        let (q_full, v_full) = full.load_state(&q, Some(&v));
        forward_kinematics(model, &mut data, q_full);
        let tip = model.frame_index("panda_hand_tcp").unwrap();
        let mut j = Mat::zeros(6, model.nv());
        frame_jacobian(
            model,
            &data,
            tip,
            ReferenceFrame::LocalWorldAligned,
            j.as_mut(),
        )
        .unwrap();
        for row in 0..6 {
            let reduced: f64 = (0..nr).map(|c| jr[(row, c)] * v[c]).sum();
            let whole: f64 = (0..model.nv()).map(|c| j[(row, c)] * v_full[c]).sum();
            assert!(
                (reduced - whole).abs() < 1e-12,
                "row {row}: {reduced} vs {whole}"
            );
        }
    }
}

#[test]
fn the_mimicking_finger_follows_its_source_along_the_run() {
    // the gripper opens while the hand moves: the reduced finger coordinate is driven, and the
    // second finger is at q₁ (multiplier 1, offset 0) at every step, mirrored about the hand
    let mut value = gripper();
    value["v0"] = json!([0, 0, 0, 0, 0, 0, 0, 0.05]);
    let prepared = prepare(&value).unwrap();
    let model = &prepared.model;
    let mut reduction = prepared.mimic.clone().unwrap();
    let r = run(&prepared, Strategy::MinimumNorm);
    assert_eq!(r.summary.status, Status::Completed);
    let mut data = Data::new(model);
    let hand = model.frame_index("panda_hand").unwrap();
    let left = model.frame_index("panda_leftfinger").unwrap();
    let right = model.frame_index("panda_rightfinger").unwrap();
    let (f1, f2) = (
        model.joint_index("panda_finger_joint1").unwrap(),
        model.joint_index("panda_finger_joint2").unwrap(),
    );
    let mut opened = 0.0f64;
    for k in 0..r.record.len() {
        let q = r.record.q_at(k);
        opened = opened.max(q[7] - 0.02);
        let q_full = reduction.load_state(q, None).0;
        assert_eq!(q_full[f2], q_full[f1]);
        forward_kinematics(model, &mut data, q_full);
        let h = frame_placement(model, &data, hand);
        let in_hand = |frame| {
            let p = frame_placement(model, &data, frame).translation;
            h.rotation.transpose() * (p - h.translation)
        };
        let (l, rr) = (in_hand(left), in_hand(right));
        assert!(
            (l.y + rr.y).abs() < 1e-12 && (l.y - q[7]).abs() < 1e-12,
            "step {k}"
        );
    }
    assert!(opened > 1e-3, "the finger opened by {opened} m");
}

#[test]
fn control_and_plant_steps_allocate_nothing() {
    for strategy in [Strategy::MinimumNorm, "stability-qp".parse().unwrap()] {
        for in_stages in [false, true] {
            let mut value = gripper();
            value["controller_in_rk4_stages"] = json!(in_stages);
            value["plant"] = json!({"friction": "urdf"});
            let prepared = prepare(&value).unwrap();
            let mut sim = Simulation::new(&prepared, strategy).unwrap();
            sim.keep_record(false);
            assert!(sim.step(None).unwrap());
            let (count, ()) = allocations_in(|| {
                for _ in 0..100 {
                    sim.step(None).unwrap();
                }
            });
            assert_eq!(count, 0, "{strategy} (in stages: {in_stages}): {count}");
        }
    }
}

#[test]
fn bad_combinations_are_refused_by_key() {
    let with = |key: &str, value: Value| {
        let mut s = gripper();
        s[key] = value;
        prepare(&s).err().unwrap()
    };
    let mut iiwa = gripper();
    iiwa["urdf"] = json!("../robots/iiwa.urdf");
    iiwa["tip_frame"] = json!("lbr_iiwa_link_7");
    iiwa["q0"] = json!([0, 0.5, 0, -1, 0, 1, 0]);
    assert_eq!(
        prepare(&iiwa).err().unwrap(),
        "test.json: `mimic`: the URDF has no mimic joints (drop the key, or give a URDF with \
         <mimic> tags)"
    );
    let e = with("secondary", json!({"joint_limits": {"gain": 1}}));
    assert!(
        e.starts_with("test.json: `secondary`: not supported with `\"mimic\": true`"),
        "{e}"
    );
    let e = with(
        "external_force",
        json!({"frame": "panda_hand", "force": [0, 0, 1]}),
    );
    assert!(
        e.starts_with("test.json: `external_force`: not supported with `\"mimic\": true`"),
        "{e}"
    );
    let e = {
        let mut s = gripper();
        let o = s.as_object_mut().unwrap();
        o.remove("task");
        o.remove("methods");
        s["trajectory"] =
            json!({"type": "joint", "goals": [[0, 0, 0, -1, 0, 1, 0, 0.01]], "durations": [1]});
        prepare(&s).err().unwrap()
    };
    assert!(
        e.starts_with("test.json: `trajectory`: not supported with `\"mimic\": true`"),
        "{e}"
    );
    let e = with(
        "q0",
        json!([0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02]),
    );
    assert_eq!(
        e,
        "test.json: `q0`: 9 values, expected 8 (with `\"mimic\": true` one per independent \
         joint: panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, \
         panda_joint6, panda_joint7, panda_finger_joint1)"
    );
}

#[test]
fn without_the_key_every_joint_is_a_dof_as_before() {
    let mut value = gripper();
    value.as_object_mut().unwrap().remove("mimic");
    value["q0"] = json!([0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02]);
    let prepared = prepare(&value).unwrap();
    assert!(prepared.mimic.is_none());
    assert_eq!(prepared.coordinates.nv(), 9);
    assert!(
        prepared.warnings.iter().any(|w| w.contains("mimic")),
        "{:?}",
        prepared.warnings
    );
    let r = run(&prepared, Strategy::MinimumNorm);
    assert_eq!(r.record.q_at(0).len(), 9);
    assert_eq!(r.summary.status, Status::Completed);
}

/// Numbers of a JSON array.
fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn the_plant_is_pinocchios_constrained_forward_dynamics() {
    // tests/fixtures/scenario_joints.json (gen_scenario_joints.py): Pinocchio 4.1's KKT forward
    // dynamics of the full Panda with the constraint finger 2 = finger 1, against the plant's
    // reduced dynamics expanded (G q̈)
    let text = std::fs::read_to_string(root().join("tests/fixtures/scenario_joints.json")).unwrap();
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let prepared = prepare(&gripper()).unwrap();
    let reduction = prepared.plant_mimic.clone().unwrap();
    let mut plant = Plant::new(prepared.plant_model.clone(), prepared.friction.clone())
        .with_mimic(reduction.clone());
    let samples = fixture["mimic"]["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 8);
    for (k, s) in samples.iter().enumerate() {
        let (q, v, tau, want) = (
            numbers(&s["q"]),
            numbers(&s["v"]),
            numbers(&s["tau"]),
            numbers(&s["ddq_full"]),
        );
        let mut qdd = vec![0.0; 8];
        plant.acceleration(&q, &v, &tau, &mut qdd).unwrap();
        let mut full = vec![0.0; 9];
        reduction.expand_velocity(&qdd, &mut full);
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in full.iter().zip(&want) {
            assert!(
                (a - b).abs() < 1e-10 * scale,
                "sample {k}: {full:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn the_limits_are_the_independent_joints() {
    // the finger starts faster than its 0.2 m/s: the run stops naming the reduced coordinate
    let mut value = gripper();
    value["v0"] = json!([0, 0, 0, 0, 0, 0, 0, 0.3]);
    value["joint_limits"] = json!("stop");
    let prepared = prepare(&value).unwrap();
    let r = run(&prepared, Strategy::MinimumNorm);
    assert_eq!(r.summary.status, Status::LimitReached);
    let stop = r.summary.stop_reason.clone().unwrap();
    assert!(
        stop.starts_with("joint 'panda_finger_joint1' left its velocity limit (q = 0.02, q̇ = 0.3"),
        "{stop}"
    );
}
