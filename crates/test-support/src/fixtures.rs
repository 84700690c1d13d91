//! The Pinocchio 4.1 reference files under `tests/fixtures/` (see `tests/fixtures/README.md`),
//! read with serde, and the paths of the files the tests load.

use std::path::PathBuf;

use serde::Deserialize;

/// The workspace root (two levels above this crate's manifest).
pub fn workspace_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Path of a file under `tests/fixtures/`.
pub fn fixture_path(name: &str) -> PathBuf {
    workspace_path().join("tests/fixtures").join(name)
}

/// Path of a file under `robots/`.
pub fn robot_path(name: &str) -> PathBuf {
    workspace_path().join("robots").join(name)
}

/// The shipped robot `robots/<name>`, loaded (panics naming the file if it does not load).
pub fn robot(name: &str) -> rbd_core::Model {
    rbd_core::Model::from_urdf_file(robot_path(name))
        .unwrap_or_else(|e| panic!("robots/{name} does not load: {e}"))
}

/// The numbers of a JSON array (a fixture's vector; panics on anything else).
pub fn json_vector(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("a JSON array")
        .iter()
        .map(|x| x.as_f64().expect("a JSON number"))
        .collect()
}

/// Row-major entries of a JSON array of rows (a fixture's matrix).
pub fn json_rows(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("a JSON array of rows")
        .iter()
        .flat_map(json_vector)
        .collect()
}

/// One Pinocchio 4.1 reference file.
#[derive(Deserialize)]
pub struct Reference {
    /// Robot name.
    pub robot: String,
    /// URDF file under `tests/fixtures/urdf/`.
    pub urdf: String,
    /// Pinocchio's joint order (must equal `Model::joint_names`).
    pub joint_names: Vec<String>,
    /// Gravity the values were computed in, m/s².
    pub gravity: [f64; 3],
    /// Total mass, kg.
    pub total_mass: f64,
    /// Frame of the placement, Jacobians and J̇q̇.
    pub ee_frame: String,
    /// Rotor inertia per velocity coordinate set in Pinocchio's `model.armature` (absent:
    /// none).
    #[serde(default)]
    pub armature: Option<Vec<f64>>,
    /// Whether the model has a free-flyer root joint (absent: fixed base).
    #[serde(default)]
    pub floating_base: bool,
    /// The reference states.
    pub samples: Vec<Sample>,
}

/// One reference state with Pinocchio's values (matrices as rows).
#[derive(Deserialize)]
pub struct Sample {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub v: Vec<f64>,
    /// Joint accelerations.
    pub a: Vec<f64>,
    /// `rnea(q, v, a)`.
    pub tau: Vec<f64>,
    /// `crba(q)`.
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    /// `nonLinearEffects(q, v)`.
    pub nle: Vec<f64>,
    /// `computeGeneralizedGravity(q)`.
    pub g: Vec<f64>,
    /// The torques ABA is evaluated at.
    pub tau_test: Vec<f64>,
    /// `aba(q, v, tau_test)`.
    pub ddq_aba: Vec<f64>,
    /// `computeKineticEnergy(q, v)`.
    pub kinetic_energy: f64,
    /// `computePotentialEnergy(q)` (only in the floating-base and armature files).
    #[serde(default)]
    pub potential_energy: Option<f64>,
    /// `integrate(q, 0.01 v)` (only in the floating-base and armature files).
    #[serde(default)]
    pub q_next: Option<Vec<f64>>,
    /// Rotation of `ee_frame` in world.
    pub ee_rotation: Vec<Vec<f64>>,
    /// Origin of `ee_frame` in world, m.
    pub ee_translation: Vec<f64>,
    /// Frame Jacobian, LocalWorldAligned.
    #[serde(rename = "J_lwa")]
    pub j_lwa: Vec<Vec<f64>>,
    /// Frame Jacobian, World.
    #[serde(rename = "J_world")]
    pub j_world: Vec<Vec<f64>>,
    /// Frame Jacobian, Local.
    #[serde(rename = "J_local")]
    pub j_local: Vec<Vec<f64>>,
    /// Jacobian time variation, LocalWorldAligned.
    #[serde(rename = "dJ_lwa")]
    pub dj_lwa: Vec<Vec<f64>>,
    /// J̇q̇ (classical acceleration of the frame origin at q̈ = 0), LocalWorldAligned.
    #[serde(rename = "dJv_lwa")]
    pub djv_lwa: Vec<f64>,
}

/// The reference files the tests read.
pub const REFERENCES: [&str; 9] = [
    "planar3.json",
    "planar3_gravity.json",
    "panda_arm.json",
    "panda.json",
    "ur5.json",
    "panda_arm_armature.json",
    "solo12_floating.json",
    "solo12_floating_armature.json",
    "talos_floating.json",
];

/// Reads `tests/fixtures/<name>` (panics naming the file if it is missing or malformed).
pub fn load_reference(name: &str) -> Reference {
    let path = fixture_path(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The model a reference was computed on, with the reference's gravity, armature and floating
/// base, in Pinocchio's joint order.
pub fn reference_model(reference: &Reference) -> rbd_core::Model {
    let path = fixture_path(&format!("urdf/{}", reference.urdf));
    // Pinocchio's sibling order (the file order of every fixed-base fixture, not of TALOS)
    let options = rbd_core::LoadOptions::default()
        .with_joint_order(rbd_core::JointOrder::Pinocchio)
        .with_floating_base(reference.floating_base);
    let mut model = rbd_core::Model::from_urdf_file_with(&path, options)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    model.set_gravity(reference.gravity.into());
    if let Some(armature) = &reference.armature {
        model
            .set_armature(armature)
            .unwrap_or_else(|e| panic!("{}: {e}", reference.robot));
    }
    model
}
