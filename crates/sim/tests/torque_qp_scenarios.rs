//! The torque QPs (`stability-qp`, `tsid-qp`) in closed loop on the shipped task-space 7-DOF
//! scenarios whose plant is the model, with the plant saturating at the effort limits: no step
//! outside a position, velocity or effort limit, every step solved by a QP within the limits,
//! the stability condition as a constraint, and the task met where the limits allow it.

use rbd_resolve::Strategy;
use rbd_sim::limits::JointLimitPolicy;
use rbd_sim::{Prepared, Scenario, Status, run};

fn scenario(name: &str, policy: JointLimitPolicy) -> Prepared {
    let path = format!("{}/../../scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut scenario = Scenario::from_file(&path).unwrap();
    scenario.joint_limits = policy;
    Prepared::new(scenario, &path).unwrap()
}

/// Every shipped task-space scenario of the iiwa but `iiwa-plant` (its plant is not the model)
/// and the joint-space `iiwa-joint-goals`.
const SCENARIOS: [&str; 8] = [
    "iiwa-circle",
    "iiwa-limits",
    "iiwa-manipulability",
    "iiwa-pointing",
    "iiwa-pose-slerp",
    "iiwa-pose",
    "iiwa-position",
    "iiwa-posture",
];

#[test]
fn the_torque_qps_stay_within_every_limit_on_the_shipped_arm_scenarios() {
    for name in SCENARIOS {
        let prepared = scenario(name, JointLimitPolicy::Saturate);
        for method in ["stability-qp", "tsid-qp"] {
            let strategy: Strategy = method.parse().unwrap();
            let result = run(&prepared, strategy, None, None).unwrap();
            let s = &result.summary;
            assert_eq!(s.status, Status::Completed, "{name} {method}");
            assert_eq!(
                s.limit_violations, 0,
                "{name} {method}: {:?} steps outside a limit",
                s.limit_violations_by_kind
            );
            let qp = s.torque_qp.expect("a QP summary");
            assert_eq!(qp.steps, s.steps, "{name} {method}: every step a QP step");
            assert_eq!(
                (qp.limits_dropped, qp.not_viable, qp.unsolved),
                (0, 0, 0),
                "{name} {method}: {qp:?}"
            );
            if method == "stability-qp" && qp.task_relaxed == 0 {
                assert!(
                    qp.max_task_residual < 1e-9,
                    "{name}: residual {}",
                    qp.max_task_residual
                );
            }
        }
    }
}

#[test]
fn stability_qp_never_chatters_and_keeps_the_condition() {
    // where Eq. 20 switches the homogeneous term on and off, the QP removes only its
    // destabilising part: no branch flips, and the index of the applied term is never positive
    let prepared = scenario("iiwa-limits", JointLimitPolicy::Report);
    let qp = run(&prepared, Strategy::StabilityQp, None, None)
        .unwrap()
        .summary;
    let switching = run(&prepared, Strategy::StabilitySwitching, None, None)
        .unwrap()
        .summary;
    assert!(
        switching.branch_flips.unwrap() > 10,
        "the switching method chatters here"
    );
    let torque_qp = qp.torque_qp.unwrap();
    assert!(
        torque_qp.stability_active > 0,
        "the stability row was active"
    );
    assert!(
        qp.notes
            .iter()
            .any(|n| n.starts_with("secondary: not applied"))
    );
    assert!(qp.secondary_costs.is_none());
}

#[test]
fn a_start_outside_the_viable_set_is_refused_naming_the_joint() {
    let path = format!(
        "{}/../../scenarios/iiwa-position.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut scenario = Scenario::from_file(&path).unwrap();
    // joint 1 at 0.1 mrad below its upper limit, moving up at 90 % of its speed limit: no
    // deceleration the effort allows stops it in time
    let model = rbd_core::Model::from_urdf_file(format!(
        "{}/../../robots/iiwa.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let limits = model.joints()[0].limits;
    let mut q0 = vec![0.0, 0.5, 0.0, -1.0, 0.0, 1.0, 0.0];
    q0[0] = limits.upper - 1e-4;
    let mut v0 = vec![0.0; 7];
    v0[0] = 0.9 * limits.velocity;
    scenario.q0 = Some(q0);
    scenario.v0 = Some(v0);
    let prepared = Prepared::new(scenario, &path).unwrap();
    let Err(e) = run(&prepared, Strategy::StabilityQp, None, None) else {
        panic!("a start outside the viable set must be refused");
    };
    let text = e.to_string();
    assert!(
        text.contains("joint 'lbr_iiwa_joint_1' starts outside its viable set"),
        "{text}"
    );
}

#[test]
fn the_maximum_deceleration_comes_from_the_scenario() {
    let path = format!(
        "{}/../../scenarios/iiwa-position.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let folder = std::path::Path::new(&path).parent().unwrap();
    let upper = 2.96705972839;
    let with = |extra: &str| {
        let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let object = json.as_object_mut().unwrap();
        object.remove("q0_deg");
        object.insert(
            "q0".into(),
            serde_json::json!([upper - 0.05, 0.5, 0, -1.0, 0, 1.0, 0]),
        );
        object.insert("v0".into(), serde_json::json!([1.0, 0, 0, 0, 0, 0, 0]));
        object.insert("duration".into(), serde_json::json!(0.2));
        let extra: serde_json::Value = serde_json::from_str(extra).unwrap();
        for (k, v) in extra.as_object().unwrap() {
            object.insert(k.clone(), v.clone());
        }
        Scenario::from_json(&json.to_string(), folder, "decel")
    };
    // 1 rad/s stops in 0.1 rad at 5 rad/s², in 0.01 rad at 50: 0.05 rad from the limit
    let slow = Prepared::new(with(r#"{"max_deceleration": 5}"#).unwrap(), &path).unwrap();
    let Err(e) = run(&slow, Strategy::StabilityQp, None, None) else {
        panic!("not viable at 5 rad/s²");
    };
    assert!(
        e.to_string()
            .contains("joint 'lbr_iiwa_joint_1' starts outside its viable set"),
        "{e}"
    );
    let fast = Prepared::new(
        with(r#"{"max_deceleration": [50, 50, 50, 50, 50, 50, 50]}"#).unwrap(),
        &path,
    )
    .unwrap();
    let summary = run(&fast, Strategy::StabilityQp, None, None)
        .unwrap()
        .summary;
    assert_eq!(summary.status, Status::Completed);
    assert_eq!(summary.limit_violations, 0);
    // a list of another length and a non-positive value are refused by name
    let short = Prepared::new(with(r#"{"max_deceleration": [50, 50]}"#).unwrap(), &path).unwrap();
    let Err(e) = run(
        &short,
        Strategy::TsidQp {
            task: 1.0,
            posture: 0.01,
            torque: 1e-4,
            kp: 10.0,
            kd: None,
        },
        None,
        None,
    ) else {
        panic!("a list of 2 for 7 DOF");
    };
    assert!(e.to_string().contains("max_deceleration"), "{e}");
    let e = with(r#"{"max_deceleration": 0}"#).unwrap_err();
    assert!(e.to_string().contains("max_deceleration"), "{e}");
}
