//! The paper's comparison on hyper-redundant arms (docs/paper-reproduction.md): the planar arm
//! scaled to 20 links (redundancy 18) and a spatial 30-joint snake with a full pose task
//! (redundancy 24). What is asserted is what the discussion relies on and what does not hang
//! on round-off: the stability-switching method completes and tracks, with less peak torque
//! than the pseudoinverse on the planar arm; the torque-optimal Hollerbach–Suh diverges, much
//! earlier than on the three-link arm (after 2.2 s there, within 1 s here).

mod common;

use common::{by_method, num, out_dir, rbd_sim, stdout_json};

fn compare(scenario: &str) -> serde_json::Value {
    let out = out_dir(scenario);
    stdout_json(&rbd_sim(&[
        "compare",
        "--scenario",
        &format!("scenarios/{scenario}.json"),
        "--out",
        &out,
        "--no-csv",
        "--json",
    ]))
}

#[test]
fn planar20_keeps_the_papers_ranking() {
    let summaries = compare("planar20");
    let switching = by_method(&summaries, "stability-switching");
    let pinv = by_method(&summaries, "minimum-norm");
    for s in [switching, pinv] {
        assert_eq!(s["status"], "completed", "{s}");
        assert!(num(s, "max_position_error") < 1e-2, "{s}");
    }
    assert!(
        num(switching, "peak_torque") < 0.5 * num(pinv, "peak_torque"),
        "{switching} {pinv}"
    );
    let hs = by_method(&summaries, "hollerbach-suh");
    assert_eq!(hs["status"], "diverged");
    assert!(num(hs, "diverged_at") < 1.0, "{hs}");
}

#[test]
fn snake30_tracks_a_pose_with_the_switching_method() {
    let summaries = compare("snake30");
    let switching = by_method(&summaries, "stability-switching");
    assert_eq!(switching["status"], "completed");
    assert!(num(switching, "max_position_error") < 1e-4, "{switching}");
    assert!(
        num(switching, "max_orientation_error") < 1e-6,
        "{switching}"
    );
    assert_eq!(by_method(&summaries, "minimum-norm")["status"], "completed");
    let hs = by_method(&summaries, "hollerbach-suh");
    assert_eq!(hs["status"], "diverged");
    assert!(num(hs, "diverged_at") < 1.0, "{hs}");
}
