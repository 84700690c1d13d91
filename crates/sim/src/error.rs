//! What can go wrong when a scenario is set up or a run is written.

use rbd_control::JointGoalError;
use rbd_core::{DynamicsError, StateError};
use rbd_jacobian::JacobianError;

use crate::plant::PlantError;

/// A scenario that cannot be set up, or a run whose output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The robot did not load.
    #[error(transparent)]
    Urdf(#[from] rbd_core::UrdfError),
    /// The scenario does not fit the robot (sizes, frame, limits).
    #[error("{file}: {source}")]
    Setup {
        /// Scenario (or URDF) file.
        file: String,
        /// What does not fit, naming the key.
        source: SetupError,
    },
    /// The scenario's secondary objectives do not fit the robot or the task.
    #[error("{file}: {source}")]
    Secondary {
        /// Scenario file.
        file: String,
        /// What does not fit, naming the `secondary` key.
        source: rbd_control::SecondaryError,
    },
    /// The task could not be evaluated.
    #[error(transparent)]
    Task(#[from] JacobianError),
    /// Writing the CSV stream failed (the caller knows the file's name).
    #[error("cannot write the CSV: {0}")]
    Csv(#[from] csv::Error),
    /// Flushing the CSV stream failed.
    #[error("cannot write the CSV: {0}")]
    Io(#[from] std::io::Error),
    /// A sink of one's own failed ([`crate::recorder::Sink`]).
    #[error("cannot record the step: {0}")]
    Sink(Box<dyn std::error::Error + Send + Sync>),
}

/// Why a scenario does not fit its robot (the cause inside [`SimError::Setup`]); every variant
/// names the scenario key at fault in backquotes, as the scenario file's errors do.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A value the scenario's own checks refused (step count, per-DOF values, trajectory,
    /// orientation), naming the key.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::KeyError),
    /// The run has more control steps than this machine's `usize` holds.
    #[error("{steps} steps do not fit this machine")]
    TooManySteps {
        /// Control steps of the run.
        steps: u64,
    },
    /// `control_period` holds more RK4 steps than this machine's `usize` holds.
    #[error("`control_period`: too many steps per period")]
    TooManySubsteps,
    /// `armature` does not fit the controller's model.
    #[error("`armature`: {0}")]
    Armature(#[source] StateError),
    /// `armature` does not fit the plant's model.
    #[error("`armature` on the plant: {0}")]
    PlantArmature(#[source] StateError),
    /// The URDF's root joint is floating (the file is the URDF).
    #[error(
        "cannot simulate: the URDF's root joint is floating; scenarios drive                           fixed-base robots (integrate a floating base with rbd_sim::Rk4::step_on)"
    )]
    FloatingBase,
    /// A free flyer below a link (a URDF `floating` joint in the tree): scenarios drive
    /// fixed-base robots whose joints have one coordinate or are planar (the file is the URDF).
    #[error(
        "cannot simulate: joint '{joint}' is {kind} ({nq} position and {nv} velocity coordinates); \
         scenarios drive fixed-base robots whose joints have one coordinate or are planar (the \
         dynamics, rbd-sim eval and Python take it)"
    )]
    JointBlock {
        /// The first such joint.
        joint: String,
        /// Its URDF type word.
        kind: &'static str,
        /// Its position coordinates.
        nq: usize,
        /// Its velocity coordinates.
        nv: usize,
    },
    /// `q0_deg` on a robot with a joint of several position coordinates (a planar joint's
    /// `x, y, cos θ, sin θ` are not angles).
    #[error(
        "`q0_deg`: joint '{joint}' is planar (position coordinates x, y in m, cos θ, sin θ); give \
         the start in `q0` (rad, m and the planar joints' 4 coordinates)"
    )]
    DegreesOnJointBlock {
        /// The first such joint.
        joint: String,
    },
    /// `"mimic": true` could not reduce the model's mimic joints.
    #[error("`mimic`: {0}")]
    Mimic(#[source] rbd_core::MimicError),
    /// `"mimic": true` on a URDF without mimic joints.
    #[error(
        "`mimic`: the URDF has no mimic joints (drop the key, or give a URDF with <mimic> tags)"
    )]
    NoMimicJoints,
    /// `"mimic": true` with a key or a joint the reduced model does not support.
    #[error("`{key}`: not supported with `\"mimic\": true` ({why})")]
    MimicUnsupported {
        /// The key at fault.
        key: &'static str,
        /// Why.
        why: String,
    },
    /// A key the robot's planar joints do not support.
    #[error("`{key}`: not supported on joint '{joint}' (planar) ({why})")]
    PlanarUnsupported {
        /// The key at fault.
        key: &'static str,
        /// The planar joint.
        joint: String,
        /// Why.
        why: &'static str,
    },
    /// A vector of the reduced state (`q0`, `v0` with `"mimic": true`) of the wrong length.
    #[error(
        "`{key}`: {found} values, expected {expected} (with `\"mimic\": true` one per independent joint: {joints})"
    )]
    ReducedLength {
        /// The key.
        key: &'static str,
        /// The reduced coordinates.
        expected: usize,
        /// The values given.
        found: usize,
        /// The independent joints, comma-separated.
        joints: String,
    },
    /// Forward dynamics is undefined on the robot (the file is the URDF).
    #[error("cannot simulate: {0}")]
    Dynamics(#[source] DynamicsError),
    /// The task has more rows than the arm has joints.
    #[error(
        "`task`: the task has {rows} rows and the arm {dof} DOF; a task can have at most as \
         many rows as the arm has joints"
    )]
    TaskTooLong {
        /// Task rows.
        rows: usize,
        /// Degrees of freedom of the arm.
        dof: usize,
    },
    /// `q0` or `v0` does not fit the model (the error names the key).
    #[error(transparent)]
    State(StateError),
    /// The task cannot be built on `tip_frame`.
    #[error("`tip_frame`: {0}")]
    TipFrame(#[source] JacobianError),
    /// The task's pose error cannot be evaluated.
    #[error("`task`: {0}")]
    Task(#[source] JacobianError),
    /// A joint-space scenario's `tip_frame` is not a link or frame of the URDF.
    #[error(
        "`tip_frame`: the URDF has no link or frame '{frame}' (the frame whose path is recorded)"
    )]
    NoTipFrame {
        /// The frame asked for.
        frame: String,
    },
    /// An `external_force` names a frame the robot (or the plant) does not have.
    #[error("`{key}`: the URDF has no link or frame '{frame}'")]
    ExternalForceFrame {
        /// The key (`external_force.frame`, `external_force[1].frame`).
        key: String,
        /// The frame asked for.
        frame: String,
    },
    /// A known `external_force` given to a controller that cannot compensate forces.
    #[error(
        "`external_force.known`: this controller cannot take external forces (Controller::set_external_forces returned false)"
    )]
    ForcesNotTaken,
    /// A joint-space run's `tip_frame` is not a frame of the model.
    #[error("`tip_frame`: no frame '{frame}'")]
    NoFrame {
        /// The frame asked for.
        frame: String,
    },
    /// The joint-space goals or gains do not fit the joints (the error names the key).
    #[error(transparent)]
    JointGoals(JointGoalError),
    /// The desired motion leaves f64 at time `t`.
    #[error(
        "`trajectory`: the desired motion is not finite at t = {t} s (positions, speeds or \
         accelerations beyond f64)"
    )]
    NotFinite {
        /// Time sampled, s.
        t: f64,
    },
    /// A joint-space scenario was given a method.
    #[error(
        "`trajectory`: joint-space goals are run by joint computed torque, not a method \
         (Simulation::joint_space)"
    )]
    JointSpaceMethod,
    /// A torque QP (`stability-qp`, `tsid-qp`) starting where a joint cannot stop before its
    /// position limit at its maximum deceleration (or outside its limits).
    #[error(
        "method `{method}`: joint '{joint}' starts outside its viable set (q = {q}, q̇ = {qd}, limits [{lower}, {upper}], maximum deceleration {max_deceleration}): it is outside its limits or cannot stop before them"
    )]
    NotViable {
        /// The method.
        method: String,
        /// The joint.
        joint: String,
        /// Its start position.
        q: f64,
        /// Its start velocity.
        qd: f64,
        /// Its lower position limit.
        lower: f64,
        /// Its upper position limit.
        upper: f64,
        /// Its maximum deceleration.
        max_deceleration: f64,
    },
    /// A task scenario was run as joint-space.
    #[error("`trajectory`: not joint-space goals; run a task scenario with a method")]
    NotJointSpace,
    /// `plant.urdf`'s joints are not the controller's, in order.
    #[error(
        "`plant.urdf`: the plant's joints must be the controller's, in order; joint {at} is \
         '{plant_joint}' in the plant and '{controller_joint}' in the controller ({plant_joints} \
         and {controller_joints} joints)"
    )]
    PlantJoints {
        /// First joint index that differs.
        at: usize,
        /// The plant's joint there (`none` past its end).
        plant_joint: String,
        /// The controller's joint there (`none` past its end).
        controller_joint: String,
        /// The plant's joint count.
        plant_joints: usize,
        /// The controller's joint count.
        controller_joints: usize,
    },
    /// A URDF could not be read (the file is the URDF).
    #[error("cannot read file: {0}")]
    Read(#[source] std::io::Error),
    /// The plant's URDF friction does not parse (the file is the URDF).
    #[error(transparent)]
    PlantFriction(PlantError),
    /// A `plant.friction` list has not one value per joint.
    #[error("`plant.friction.{key}`: expected one value per joint ({expected}), found {found}")]
    FrictionLength {
        /// `viscous` or `coulomb`.
        key: &'static str,
        /// Joints of the plant.
        expected: usize,
        /// Values given.
        found: usize,
    },
}
