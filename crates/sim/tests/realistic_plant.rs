//! A plant that is not the model (docs/scenarios.md, "The plant"): torque saturation, friction,
//! a plant URDF of its own, seeded sensor noise and a control period of several RK4 steps. The
//! paper's scenario is unchanged by default, bit for bit.

use std::path::Path;

use rbd_core::{Data, Model, kinetic_energy};
use rbd_resolve::Strategy;
use rbd_sim::plant::{Friction, Plant, urdf_friction};
use rbd_sim::{Prepared, RunResult, Scenario, run};
use serde_json::{Value, json};

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario_json(name: &str) -> Value {
    let text = std::fs::read_to_string(root().join(format!("scenarios/{name}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn prepare(value: &Value) -> Result<Prepared, String> {
    let folder = root().join("scenarios");
    let scenario =
        Scenario::from_json(&value.to_string(), &folder, "test").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "test.json").map_err(|e| e.to_string())
}

fn run_with(value: &Value, method: &str) -> RunResult {
    let prepared = prepare(value).unwrap();
    run(&prepared, method.parse::<Strategy>().unwrap(), None, None).unwrap()
}

#[test]
fn defaults_leave_the_papers_run_unchanged() {
    let paper = scenario_json("paper");
    let mut explicit = paper.clone();
    explicit["control_period"] = json!(0.002);
    explicit["plant"] = json!({ "friction": "none" });
    for method in ["stability-switching", "minimum-norm"] {
        let a = run_with(&paper, method).summary;
        let b = run_with(&explicit, method).summary;
        assert_eq!(a, b, "{method}");
    }
}

#[test]
fn saturation_never_exceeds_the_plants_effort_limit() {
    let plant = scenario_json("paper-plant");
    let result = run_with(&plant, "minimum-norm");
    let s = &result.summary;
    assert!(
        s.limit_violations_by_kind.effort > 0,
        "the 100 N·m actuators clamp"
    );
    assert!(s.peak_torque <= 100.0, "{}", s.peak_torque);
    for k in 0..result.record.len() {
        assert!(result.record.tau_at(k).iter().all(|t| t.abs() <= 100.0));
    }
    // the controller's model (planar3.urdf) has no effort limit: the plant's limit is used
    let mut report = plant.clone();
    report["joint_limits"] = json!("report");
    let r = run_with(&report, "minimum-norm").summary;
    assert_eq!(r.limit_violations_by_kind.effort, 0);
    assert!(r.peak_torque > 100.0);
}

/// d/dt (kinetic energy) = q̇ᵀ τ_f in free motion without gravity: the friction's power,
/// checked by central differences along an RK4 run of the plant.
#[test]
fn friction_dissipates_at_its_power() {
    let path = root().join("robots/planar3-actuated.urdf");
    let mut model = Model::from_urdf_file(&path).unwrap();
    model.set_gravity([0.0, 0.0, 0.0].into());
    let friction = urdf_friction(&std::fs::read_to_string(&path).unwrap(), &model).unwrap();
    assert_eq!(friction.viscous, vec![1.0; 3]);
    assert_eq!(friction.coulomb, vec![2.0; 3]);
    let mut plant = Plant::new(model.clone(), friction.clone());
    let mut data = Data::new(&model);
    let mut rk4 = rbd_sim::Rk4::new(3);
    let (mut q, mut v) = (vec![0.3, -0.8, 1.1], vec![2.0, -1.5, 3.0]);
    let tau = [0.0; 3];
    let h = 1e-4;
    let mut energies = Vec::new();
    let mut powers = Vec::new();
    for k in 0..3000 {
        energies.push(kinetic_energy(&model, &mut data, &q, &v));
        let mut tf = [0.0; 3];
        friction.torque_into(&v, &mut tf);
        powers.push(v.iter().zip(&tf).map(|(a, b)| a * b).sum::<f64>());
        rk4.step(k as f64 * h, h, &mut q, &mut v, |_, qs, vs, out| {
            plant.acceleration(qs, vs, &tau, out).unwrap()
        });
    }
    assert!(
        energies.windows(2).all(|w| w[1] < w[0]),
        "friction slows the arm"
    );
    for k in 1..energies.len() - 1 {
        let rate = (energies[k + 1] - energies[k - 1]) / (2.0 * h);
        assert!(powers[k] < 0.0);
        assert!(
            (rate - powers[k]).abs() < 1e-4 * powers[k].abs().max(1.0),
            "step {k}: dE/dt {rate} vs power {}",
            powers[k]
        );
    }
    // without friction the plant is ABA itself
    let mut frictionless = Plant::new(model.clone(), Friction::none(3));
    let mut out = [0.0; 3];
    frictionless.acceleration(&q, &v, &tau, &mut out).unwrap();
    let aba = rbd_core::aba(&model, &mut data, &q, &v, &tau).unwrap();
    assert_eq!(&out[..], aba);
}

#[test]
fn friction_values_override_the_urdf() {
    let mut s = scenario_json("paper-plant");
    s["plant"]["friction"] = json!({ "coulomb": [0.5, 0.0, 1.5], "smoothing": 0.05 });
    let prepared = prepare(&s).unwrap();
    assert_eq!(prepared.friction.viscous, vec![1.0; 3], "from the URDF");
    assert_eq!(prepared.friction.coulomb, vec![0.5, 0.0, 1.5]);
    assert_eq!(prepared.friction.smoothing, 0.05);
    s["plant"]["friction"] = json!({ "coulomb": [0.5] });
    let e = prepare(&s).err().unwrap();
    assert!(
        e.contains("`plant.friction.coulomb`: expected one value per joint (3)"),
        "{e}"
    );
    s["plant"]["friction"] = json!({ "stiction": 1 });
    let e = prepare(&s).err().unwrap();
    assert!(e.contains("unknown key `stiction`"), "{e}");
    s["plant"]["friction"] = json!({ "viscous": -1 });
    let e = prepare(&s).err().unwrap();
    assert!(e.contains("finite and ≥ 0"), "{e}");
}

#[test]
fn noise_is_deterministic_with_its_seed() {
    let mut s = scenario_json("paper");
    s["plant"] = json!({ "sensor_noise": { "q": 1e-5, "v": 1e-4, "seed": 3 } });
    let a = run_with(&s, "stability-switching").summary;
    let b = run_with(&s, "stability-switching").summary;
    assert_eq!(a, b, "same seed, same run");
    s["plant"]["sensor_noise"]["seed"] = json!(4);
    let c = run_with(&s, "stability-switching").summary;
    assert_ne!(a.torque_total_variation, c.torque_total_variation);
    // zero noise is the exact measurement
    s["plant"]["sensor_noise"] = json!({ "q": 0.0, "v": 0.0, "seed": 4 });
    let exact = run_with(&scenario_json("paper"), "stability-switching").summary;
    assert_eq!(run_with(&s, "stability-switching").summary, exact);
}

#[test]
fn control_period_holds_the_torque_over_several_steps() {
    let mut s = scenario_json("paper");
    s["step"] = json!(0.0005);
    s["control_period"] = json!(0.002);
    let held = run_with(&s, "stability-switching");
    assert_eq!(held.summary.steps, 1401, "one row per control period");
    // the same control rate integrated 4× finer: the same run to integration accuracy
    let coarse = run_with(&scenario_json("paper"), "stability-switching");
    assert!(
        (held.summary.peak_torque - coarse.summary.peak_torque).abs()
            < 0.05 * coarse.summary.peak_torque
    );
    assert!(held.summary.max_position_error.unwrap() < 1e-4);
    s["control_period"] = json!(0.0011);
    let e = prepare(&s).err().unwrap();
    assert!(e.contains("whole multiple of `step`"), "{e}");
    s["control_period"] = json!(0.002);
    s["controller_in_rk4_stages"] = json!(true);
    let e = prepare(&s).err().unwrap();
    assert!(e.contains("controller_in_rk4_stages"), "{e}");
}

#[test]
fn a_plant_urdf_must_have_the_controllers_joints() {
    let mut s = scenario_json("paper");
    s["plant"] = json!({ "urdf": "../robots/ur5.urdf" });
    let e = prepare(&s).err().unwrap();
    assert!(e.contains("`plant.urdf`") && e.contains("joint 0"), "{e}");
    // a heavier plant than the model: the tracking error grows
    let model = run_with(&scenario_json("iiwa-pose"), "minimum-norm").summary;
    let mut heavy = scenario_json("iiwa-pose");
    heavy["plant"] = json!({ "urdf": "../robots/iiwa-heavy.urdf" });
    let plant = run_with(&heavy, "minimum-norm").summary;
    assert!(
        plant.max_position_error.unwrap() > 10.0 * model.max_position_error.unwrap(),
        "{} vs {}",
        plant.max_position_error.unwrap(),
        model.max_position_error.unwrap()
    );
}
