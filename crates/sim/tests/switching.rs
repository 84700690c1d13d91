//! Switching without chatter (docs/methods.md, "Switching without chatter"): on the paper's
//! path the variants of Eq. 20 keep its peak torque and tracking and lose its chatter, and the
//! hysteresis with no band and no dwell is Eq. 20 bit for bit.

use rbd_resolve::Strategy;
use rbd_sim::{Prepared, Scenario, Status, Summary, run};

fn scenario(name: &str) -> Prepared {
    let path = format!("{}/../../scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::from_file(&path).unwrap();
    Prepared::new(scenario, &path).unwrap()
}

fn summary(prepared: &Prepared, method: &str) -> Summary {
    let strategy: Strategy = method.parse().unwrap();
    run(prepared, strategy, None, None).unwrap().summary
}

#[test]
fn no_band_no_dwell_is_the_papers_switch() {
    let paper = scenario("paper");
    let eq20 = summary(&paper, "stability-switching");
    let mut hysteresis = summary(&paper, "hysteresis-switching:band=0,dwell=0");
    assert!(
        eq20.branch_flips.unwrap() > 100,
        "Eq. 20 chatters: {}",
        eq20.branch_flips.unwrap()
    );
    hysteresis.method = eq20.method.clone();
    hysteresis.file_stem = eq20.file_stem.clone();
    assert_eq!(hysteresis, eq20);
}

#[test]
fn chatter_targets_on_the_papers_path() {
    let paper = scenario("paper");
    let eq20 = summary(&paper, "stability-switching");
    // the paper reports about 130 N·m; this repository's reproduction gives 131.3 N·m
    assert!(
        (eq20.peak_torque - 131.0).abs() < 1.0,
        "{}",
        eq20.peak_torque
    );
    for method in ["blended-switching", "hysteresis-switching:band=0,dwell=100"] {
        let s = summary(&paper, method);
        assert_eq!(s.status, Status::Completed, "{method}");
        assert!(
            (s.peak_torque - eq20.peak_torque).abs() <= 0.1 * eq20.peak_torque,
            "{method}: peak {} vs {}",
            s.peak_torque,
            eq20.peak_torque
        );
        assert!(
            s.torque_total_variation <= eq20.torque_total_variation / 10.0,
            "{method}: TV {} vs {}",
            s.torque_total_variation,
            eq20.torque_total_variation
        );
        assert!(
            s.max_position_error.unwrap() <= 1.1 * eq20.max_position_error.unwrap(),
            "{method}: tracking {} vs {}",
            s.max_position_error.unwrap(),
            eq20.max_position_error.unwrap()
        );
        assert!(s.aspect_switches.as_ref().unwrap().len() <= 2, "{method}");
    }
    let blend = summary(&paper, "blended-switching");
    assert!(
        blend.branch_flips.unwrap() <= 10,
        "{}",
        blend.branch_flips.unwrap()
    );
    let dwell = summary(&paper, "hysteresis-switching:band=0,dwell=100");
    // one on-switch per 101 calls at most: 1401 steps allow 28 flips
    assert!(
        dwell.branch_flips.unwrap() <= 28,
        "{}",
        dwell.branch_flips.unwrap()
    );
}

#[test]
fn total_variation_adds_the_torque_steps() {
    // minimum-norm has no switch: its TV is the swing of a smooth profile, far below Eq. 20's
    let paper = scenario("paper");
    let smooth = summary(&paper, "minimum-norm");
    let eq20 = summary(&paper, "stability-switching");
    assert!(smooth.torque_total_variation > 2.0 * smooth.peak_torque);
    assert!(eq20.torque_total_variation > 2.0 * smooth.torque_total_variation);
}
