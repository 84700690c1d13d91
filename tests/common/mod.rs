//! Helpers shared by the integration tests: fixture loading and comparisons.
#![allow(dead_code)]

pub mod identities;
pub mod oracle;
pub mod random_robot;

use std::path::PathBuf;

use serde::Deserialize;

/// Path of a file under `tests/fixtures/`.
pub fn fixture_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// Path of a file under `robots/`.
pub fn robot_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("robots")
        .join(name)
}

/// One Pinocchio 4.1 reference file (see tests/fixtures/README.md).
#[derive(Deserialize)]
pub struct Reference {
    pub robot: String,
    pub urdf: String,
    pub joint_names: Vec<String>,
    pub gravity: [f64; 3],
    pub total_mass: f64,
    pub ee_frame: String,
    pub samples: Vec<Sample>,
}

/// One reference state with Pinocchio's values.
#[derive(Deserialize)]
pub struct Sample {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub tau: Vec<f64>,
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    pub nle: Vec<f64>,
    pub g: Vec<f64>,
    pub tau_test: Vec<f64>,
    pub ddq_aba: Vec<f64>,
    pub kinetic_energy: f64,
    pub ee_rotation: Vec<Vec<f64>>,
    pub ee_translation: Vec<f64>,
    #[serde(rename = "J_lwa")]
    pub j_lwa: Vec<Vec<f64>>,
    #[serde(rename = "J_world")]
    pub j_world: Vec<Vec<f64>>,
    #[serde(rename = "J_local")]
    pub j_local: Vec<Vec<f64>>,
    #[serde(rename = "dJ_lwa")]
    pub dj_lwa: Vec<Vec<f64>>,
    #[serde(rename = "dJv_lwa")]
    pub djv_lwa: Vec<f64>,
}

/// The fixtures the tests read: (fixture file, robot).
pub const REFERENCES: [&str; 5] = [
    "planar3.json",
    "planar3_gravity.json",
    "panda_arm.json",
    "panda.json",
    "ur5.json",
];

/// Reads `tests/fixtures/<name>`.
pub fn load_reference(name: &str) -> Reference {
    let text = std::fs::read_to_string(fixture_path(name)).expect("fixture readable");
    serde_json::from_str(&text).expect("fixture parses")
}

/// The model a reference was computed on, with the reference's gravity.
pub fn reference_model(reference: &Reference) -> rbd_core::Model {
    let mut model =
        rbd_core::Model::from_urdf_file(fixture_path(&format!("urdf/{}", reference.urdf)))
            .expect("reference URDF loads");
    model.set_gravity(reference.gravity.into());
    model
}

/// Largest |a − b| over two equal-length sequences.
pub fn max_abs_diff(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> f64 {
    let (a, b): (Vec<f64>, Vec<f64>) = (a.into_iter().collect(), b.into_iter().collect());
    assert_eq!(a.len(), b.len(), "length mismatch");
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Asserts `‖got − want‖∞ ≤ rel · max(1, ‖want‖∞)`: relative agreement, scaled by the size of
/// the quantity, absolute for quantities below 1.
#[track_caller]
pub fn assert_close(what: &str, got: &[f64], want: &[f64], rel: f64) {
    let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = max_abs_diff(got.iter().copied(), want.iter().copied());
    assert!(
        err <= rel * scale,
        "{what}: max error {err:e} exceeds {rel:e} × {scale}\n got  {got:?}\n want {want:?}"
    );
}

/// Row-major entries of a faer matrix.
pub fn mat_rows(m: faer::MatRef<'_, f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

/// Row-major entries of nested rows.
pub fn nested(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}
