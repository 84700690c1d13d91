//! The URDF flags that `eval`, `info` and `bench` share (`--joint-order`, `--floating-base`)
//! and the model loader they drive.

use std::path::Path;

use clap::Args;
use rbd_core::{JointOrder, LoadOptions, MimicReduction, Model};

/// Whether the robot gets a floating base (`--floating-base`).
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct FloatingBaseArg {
    /// Add a 6-DOF free-flyer root joint (`root_joint`, as Pinocchio's JointModelFreeFlyer):
    /// q then starts with the base position x,y,z (m) and quaternion qx,qy,qz,qw (nq = nv + 1),
    /// v with the base's linear and angular velocity in the base frame.
    #[arg(long = "floating-base")]
    pub enabled: bool,
}

/// The order of sibling joints, and so of every joint-space vector (`--joint-order`).
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct JointOrderArg {
    /// Order of sibling joints in q, v, a and τ: `file` (depth-first, children in file order)
    /// or `pinocchio` (children sorted by joint name, as Pinocchio's URDF parser orders them).
    #[arg(long = "joint-order", value_name = "ORDER", value_enum, default_value_t = JointOrderChoice::File)]
    pub order: JointOrderChoice,
}

/// The values of `--joint-order`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointOrderChoice {
    /// Depth-first over the URDF tree, children in file order (rbd's default).
    #[default]
    File,
    /// Depth-first, children sorted by joint name (Pinocchio's order).
    Pinocchio,
}

/// Loads `urdf` with the joint order asked for; the error is the loader's (one line per error).
pub fn load_model(urdf: &Path, order: JointOrderArg) -> Result<Model, String> {
    load_model_with(urdf, order, FloatingBaseArg::default())
}

/// Loads `urdf` with the joint order and the floating base asked for.
pub fn load_model_with(
    urdf: &Path,
    order: JointOrderArg,
    floating_base: FloatingBaseArg,
) -> Result<Model, String> {
    let order = match order.order {
        JointOrderChoice::File => JointOrder::File,
        JointOrderChoice::Pinocchio => JointOrder::Pinocchio,
    };
    let options = LoadOptions::default()
        .with_joint_order(order)
        .with_floating_base(floating_base.enabled);
    Model::from_urdf_file_with(urdf, options).map_err(|e| e.to_string())
}

/// Whether `<mimic>` tags become constraints (`--mimic`).
#[derive(Args, Clone, Copy, Debug, Default)]
pub struct MimicArg {
    /// Reduced coordinates: a joint with a `<mimic>` tag follows its source
    /// (`q = multiplier · q_source + offset`) and is not a DOF, so q, v, a and τ hold the
    /// independent joints only (without mimic tags, the same as without the flag).
    #[arg(long = "mimic", id = "mimic")]
    pub enabled: bool,
}

/// Whether `--mimic` changes anything on `model`: it does only when a joint has a `<mimic>` tag
/// (without one the reduction is the identity, and the commands run as without the flag).
pub fn reduces(model: &Model, mimic: MimicArg) -> bool {
    mimic.enabled && model.joints().iter().any(|j| j.mimic.is_some())
}

/// The reduction of `model`'s mimic tags; a cycle or a type mismatch is one line naming the
/// joints.
pub fn mimic_reduction(urdf: &Path, model: &Model) -> Result<MimicReduction, String> {
    MimicReduction::new(model).map_err(|e| format!("{}: --mimic: {e}", urdf.display()))
}

/// The joints of `model` that stay degrees of freedom under the reduction (the ones without a
/// `<mimic>` tag), in joint order.
pub fn independent_joints(model: &Model) -> Vec<usize> {
    (0..model.joints().len())
        .filter(|&j| model.joints()[j].mimic.is_none())
        .collect()
}

/// The reduced configuration of a full one: the positions of the independent joints.
pub fn reduced_configuration(model: &Model, q_full: &[f64]) -> Vec<f64> {
    independent_joints(model)
        .into_iter()
        .flat_map(|j| {
            let start = model.idx_q(j + 1);
            q_full[start..start + model.joints()[j].kind.nq()].to_vec()
        })
        .collect()
}

/// The loader's warnings worth showing: under `--mimic` the tags are constraints, so the
/// warning that each mimicking joint stays a DOF is left out.
pub fn model_warnings(model: &Model, mimic: MimicArg) -> impl Iterator<Item = &rbd_core::Warning> {
    model
        .warnings()
        .iter()
        .filter(move |w| !(mimic.enabled && matches!(w, rbd_core::Warning::MimicIgnored { .. })))
}
