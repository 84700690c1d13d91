//! The `armature` scenario key: rotor inertia set on the model the plant and the controller
//! use, one value for every DOF or one per DOF, refused with a message naming the key.

use std::path::{Path, PathBuf};

use rbd_resolve::Strategy;
use rbd_sim::{Prepared, Scenario, run};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn paper_with(extra: &str) -> Result<Prepared, String> {
    let text = std::fs::read_to_string(scenarios().join("paper.json")).unwrap();
    let text = text.replacen('{', &format!("{{ {extra}"), 1);
    let scenario = Scenario::from_json(&text, &scenarios(), "paper").map_err(|e| e.to_string())?;
    Prepared::new(scenario, "paper.json").map_err(|e| e.to_string())
}

#[test]
fn armature_reaches_the_model_and_changes_the_torques() {
    let scalar = paper_with(r#""armature": 0.5,"#).unwrap();
    assert_eq!(scalar.model.armature(), [0.5; 3]);
    let list = paper_with(r#""armature": [0.1, 0.2, 0.3],"#).unwrap();
    assert_eq!(list.model.armature(), [0.1, 0.2, 0.3]);
    let bare = paper_with("").unwrap();
    assert_eq!(bare.model.armature(), [0.0; 3]);

    // the same task motion needs more torque with rotors to accelerate (τ gains armature q̈)
    let with = run(&scalar, Strategy::MinimumNorm, None, None).unwrap();
    let without = run(&bare, Strategy::MinimumNorm, None, None).unwrap();
    let n = with.record.tau.len().min(without.record.tau.len());
    let largest = (0..n)
        .map(|k| (with.record.tau[k] - without.record.tau[k]).abs())
        .fold(0.0, f64::max);
    assert!(largest > 1e-3, "armature changed τ by at most {largest}");
}

#[test]
fn bad_armature_is_refused_naming_the_key() {
    for (extra, expected) in [
        (
            r#""armature": [0.1, 0.2],"#,
            "one value per DOF (3), found 2",
        ),
        (r#""armature": -1,"#, "finite and ≥ 0"),
        (r#""armature": [0.1, -0.2, 0.3],"#, "finite and ≥ 0"),
        (r#""armature": "x","#, "invalid scenario"),
    ] {
        let Err(err) = paper_with(extra) else {
            panic!("{extra}: accepted")
        };
        assert!(err.contains(expected), "{extra}: {err}");
        if !expected.starts_with("invalid") {
            assert!(err.contains("`armature`"), "{extra}: {err}");
        }
    }
}
