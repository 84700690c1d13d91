//! Scenario JSON → `Scenario` → `Prepared` → a short simulation with each listed method.
//! Parsing must fail with an error, or give a scenario that prepares (or fails to, with an
//! error) and simulates without a panic; a run that completes has finite torques, and one that
//! stops early says when and why. URDF paths resolve against `robots/`, so
//! `"urdf": "planar3.urdf"` reaches the real arms. Runs longer than 200 steps are cut to 200 so
//! that one input stays fast.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use rbd_sim::recorder::Status;
use rbd_sim::scenario::Scenario;
use rbd_sim::simulate::{Prepared, run};

const MAX_STEPS: f64 = 200.0;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let Ok(mut scenario) = Scenario::from_json(text, &robots, "fuzz") else {
        return;
    };
    scenario.duration = scenario.duration.min(MAX_STEPS * scenario.step);
    let methods = scenario.methods.clone();
    let Ok(prepared) = Prepared::new(scenario, "fuzz.json") else {
        return;
    };
    for method in methods {
        if let Ok(result) = run(&prepared, method, None, false) {
            let summary = &result.summary;
            match summary.status {
                Status::Completed => {
                    assert!(summary.peak_torque.is_finite(), "{summary:?}");
                    assert!(summary.diverged_at.is_none(), "{summary:?}");
                }
                Status::Diverged | Status::LimitReached => {
                    assert!(summary.stop_reason.is_some(), "{summary:?}");
                }
            }
            assert_eq!(summary.steps, result.record.len(), "{summary:?}");
        }
    }
});
