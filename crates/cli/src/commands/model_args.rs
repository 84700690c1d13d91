//! The URDF flags that `eval`, `info` and `bench` share (`--joint-order`, `--floating-base`)
//! and the model loader they drive.

use std::path::Path;

use clap::Args;
use rbd_core::{JointOrder, LoadOptions, Model};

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
