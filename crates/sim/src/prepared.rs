//! A scenario made ready to run: the robot and the plant loaded, the start state checked
//! against the model, the trajectory built and anchored at the tip's start pose. Every
//! scenario error is found here, before a run starts; the errors name the key.

use nalgebra::Vector3;
use rbd_control::{
    JointComputedTorque, JointGoalError, SecondaryObjectives, Trajectory, joint_path,
};
use rbd_core::{
    ApplicationPoint, Data, JointKind, MimicReduction, Model, Pose, forward_kinematics,
    frame_placement,
};
use rbd_jacobian::{FullRowRankMinors, MinorOrdering};

use crate::coordinates::Coordinates;
use crate::error::{SetupError, SimError};
use crate::plant::{ExternalWrench, Friction, urdf_friction};
use crate::scenario::{
    ExternalForceSpec, FrictionSpec, Gain, PointFrame, Scenario, TrajectorySpec,
};

/// Sign changes of minors smaller than this (in the minors' units, m^m) are not counted.
pub const ASPECT_TOLERANCE: f64 = 1e-9;

/// Most minors recorded per step. Beyond it (a pose task on a 14-DOF arm has C(14, 6) = 3003)
/// the minors cost more than the rest of the step and fill the CSV with columns nobody reads,
/// so the run goes on without them, with a note.
pub const MAX_RECORDED_MINORS: usize = 1000;

/// The label (`method`) and file stem of a joint-space run: joint computed torque, no
/// redundancy-resolution method.
pub const JOINT_COMPUTED_TORQUE: &str = "joint-computed-torque";

/// The note every joint-space run's summary carries: what it does not report and why.
pub const JOINT_SPACE_NOTE: &str = "joint-space goals tracked by joint computed torque: the \
    tracking error is the joint error ‖q_d − q‖ in rad (final_joint_error, max_joint_error); \
    there is no task, so no task error, stability index, branch flips, minors or aspects";

/// Most steps kept in memory for the figures: a longer run keeps every k-th step, k the
/// smallest stride that fits (the summary and the CSV still see every step).
pub const MAX_RECORDED_SAMPLES: usize = 20_000;

/// A scenario made ready to run: robot loaded, start state checked, trajectory anchored at the
/// tip's start position.
pub struct Prepared {
    /// The scenario.
    pub scenario: Scenario,
    /// The robot, with the scenario's gravity.
    pub model: Model,
    /// Start positions, one per position coordinate of the run's state ([`Self::coordinates`]).
    pub q0: Vec<f64>,
    /// Start velocities, one per velocity coordinate of the run's state.
    pub v0: Vec<f64>,
    /// What each entry of the run's q, v and τ is: the model's coordinates, or the reduced
    /// ones with `"mimic": true`.
    pub coordinates: Coordinates,
    /// The reduction of the controller's model with `"mimic": true` (the run's state is then
    /// the reduced one); `None`: every joint is a DOF.
    pub mimic: Option<MimicReduction>,
    /// The reduction of the plant's model with `"mimic": true`.
    pub plant_mimic: Option<MimicReduction>,
    /// World pose of the tip frame at q₀.
    pub start_pose: Pose,
    /// Trajectory over the task's position rows, with the orientation path of `orientation`.
    pub trajectory: Box<dyn Trajectory>,
    /// Control steps of a run (`duration / control_period`; the RK4 steps when the control
    /// period is the step).
    pub steps: usize,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// The simulated arm's model (the controller's unless `plant.urdf` is given).
    pub plant_model: Model,
    /// The simulated arm's joint friction.
    pub friction: Friction,
    /// The wrenches of `external_force` on the plant (frames of `plant_model`).
    pub plant_wrenches: Vec<ExternalWrench>,
    /// The wrenches of `external_force` the controller knows (`known`; frames of `model`).
    pub known_wrenches: Vec<ExternalWrench>,
    /// Warnings met while preparing (q₀ outside limits, model warnings).
    pub warnings: Vec<String>,
    /// Why the minors and aspects are not tracked on this scenario, if they are not.
    pub minors_note: Option<String>,
}

impl Prepared {
    /// Loads the robot and checks the scenario against it.
    pub fn new(scenario: Scenario, scenario_file: &str) -> Result<Prepared, SimError> {
        let setup = |source: SetupError| SimError::Setup {
            file: scenario_file.to_owned(),
            source,
        };
        let steps = scenario
            .control_steps()
            .map_err(|e| setup(SetupError::Scenario(e)))?;
        let steps =
            usize::try_from(steps).map_err(|_| setup(SetupError::TooManySteps { steps }))?;
        let substeps =
            usize::try_from(scenario.substeps()).map_err(|_| setup(SetupError::TooManySubsteps))?;
        let mut model = Model::from_urdf_file(&scenario.urdf)?;
        if let Some(g) = scenario.gravity {
            model.set_gravity(Vector3::from(g));
        }
        if let Some(armature) = &scenario.armature {
            let values = armature
                .values(model.nv(), "armature")
                .map_err(|e| setup(SetupError::Scenario(e)))?;
            model
                .set_armature(&values)
                .map_err(|e| setup(SetupError::Armature(e)))?;
        }
        // a floating base is integrated by Rk4::step_on, but not driven by a scenario's task
        // controller (its base is not actuated); a free flyer below a link neither
        if model.has_floating_base() {
            return Err(SimError::Setup {
                file: scenario.urdf.display().to_string(),
                source: SetupError::FloatingBase,
            });
        }
        if let Some(joint) = model
            .joints()
            .iter()
            .find(|j| j.kind == JointKind::FreeFlyer)
        {
            return Err(SimError::Setup {
                file: scenario.urdf.display().to_string(),
                source: SetupError::JointBlock {
                    joint: joint.name.clone(),
                    kind: joint.kind.urdf_name(),
                    nq: joint.kind.nq(),
                    nv: joint.kind.nv(),
                },
            });
        }
        let planar = model.joints().iter().find(|j| !j.kind.is_unit());
        if let Some(joint) = planar {
            let refuse = |key, why| {
                setup(SetupError::PlanarUnsupported {
                    key,
                    joint: joint.name.clone(),
                    why,
                })
            };
            if scenario.q0_in_degrees {
                return Err(setup(SetupError::DegreesOnJointBlock {
                    joint: joint.name.clone(),
                }));
            }
            if scenario.is_joint_space() {
                return Err(refuse(
                    "trajectory",
                    "a joint path interpolates q linearly, off the unit circle of cos θ, sin θ; \
                     give a task",
                ));
            }
            if scenario.secondary.is_some() {
                return Err(refuse(
                    "secondary",
                    "the objectives act on each joint's position, which a planar joint has not",
                ));
            }
            if scenario.plant.sensor_noise.is_some() {
                return Err(refuse(
                    "plant.sensor_noise",
                    "noise on cos θ and sin θ would leave the unit circle",
                ));
            }
        }
        let mimic = if scenario.mimic {
            Some(mimic_of(&scenario, &model).map_err(setup)?)
        } else {
            None
        };
        let (plant_model, friction) = plant_of(&scenario, &model, scenario_file)?;
        let plant_mimic = match &mimic {
            None => None,
            Some(reduction) => {
                let plant =
                    MimicReduction::new(&plant_model).map_err(|e| setup(SetupError::Mimic(e)))?;
                if plant.independent_coordinates() != reduction.independent_coordinates() {
                    return Err(setup(SetupError::MimicUnsupported {
                        key: "plant.urdf",
                        why: "its mimic joints are not the controller's URDF's".to_owned(),
                    }));
                }
                Some(plant)
            }
        };
        // the plant integrates ABA: a joint whose subtree has no inertia makes it undefined
        model
            .check_forward_dynamics()
            .map_err(|e| SimError::Setup {
                file: scenario.urdf.display().to_string(),
                source: SetupError::Dynamics(e),
            })?;
        let coordinates = Coordinates::new(&model, mimic.as_ref());
        let n = coordinates.nv();
        let m = scenario.task_dim();
        if m > n {
            return Err(setup(SetupError::TaskTooLong { rows: m, dof: n }));
        }
        let (q0, v0) = match &mimic {
            None => {
                let q0 = scenario.q0.clone().unwrap_or_else(|| model.neutral());
                let v0 = scenario.v0.clone().unwrap_or_else(|| vec![0.0; n]);
                model
                    .check_configuration("`q0`", &q0)
                    .and_then(|()| model.check_vector("`v0`", &v0))
                    .map_err(|e| setup(SetupError::State(e)))?;
                // a planar joint's (cos θ, sin θ) starts on the unit circle, which RK4 on SE(2)
                // keeps (the kinematics normalise it where they read it, as Pinocchio)
                let mut q0 = q0;
                for body in model.bodies() {
                    if model.joint_kind(body) == JointKind::Planar {
                        let rotation = &mut q0[model.idx_q(body) + 2..][..2];
                        let norm = rotation[0].hypot(rotation[1]);
                        rotation.iter_mut().for_each(|x| *x /= norm);
                    }
                }
                (q0, v0)
            }
            // the reduced state: one coordinate per independent joint, all of one coordinate
            Some(_) => {
                let q0 = scenario.q0.clone().unwrap_or_else(|| vec![0.0; n]);
                let v0 = scenario.v0.clone().unwrap_or_else(|| vec![0.0; n]);
                for (key, x) in [("q0", &q0), ("v0", &v0)] {
                    if x.len() != n {
                        return Err(setup(SetupError::ReducedLength {
                            key,
                            expected: n,
                            found: x.len(),
                            joints: coordinates.v_names().join(", "),
                        }));
                    }
                }
                (q0, v0)
            }
        };
        // with `"mimic": true` the mimic tags are constraints, not ignored as the loader says
        let mut warnings: Vec<String> = model
            .warnings()
            .iter()
            .filter(|w| !(mimic.is_some() && matches!(w, rbd_core::Warning::MimicIgnored { .. })))
            .map(|w| w.to_string())
            .collect();
        // position limits apply to the one-coordinate joints (q0's index is the coordinate's)
        for (d, (limits, name)) in coordinates
            .limits()
            .iter()
            .zip(coordinates.v_names())
            .enumerate()
        {
            if let Some(j) = coordinates.position_of(d)
                && !limits.contains(q0[j])
            {
                warnings.push(format!(
                    "`q0[{j}]` = {} rad is outside the limits [{}, {}] of joint '{name}'",
                    q0[j], limits.lower, limits.upper
                ));
            }
        }
        // the kinematics of the start: the full configuration of a reduced one
        let q0_full = match &mimic {
            Some(reduction) => {
                let mut full = vec![0.0; model.nq()];
                reduction.expand_configuration(&q0, &mut full);
                full
            }
            None => q0.clone(),
        };
        let (start_pose, trajectory) = if scenario.is_joint_space() {
            if mimic.is_some() {
                return Err(setup(SetupError::MimicUnsupported {
                    key: "trajectory",
                    why: "joint-space goals drive every joint of the full model; give a task"
                        .to_owned(),
                }));
            }
            joint_space_start(&scenario, &model, &q0).map_err(setup)?
        } else {
            let task = scenario
                .build_task(&model)
                .map_err(|e| setup(SetupError::TipFrame(e)))?;
            task.check_pose_error()
                .map_err(|e| setup(SetupError::Task(e)))?;
            if let Some(spec) = &scenario.secondary {
                if mimic.is_some() {
                    return Err(setup(SetupError::MimicUnsupported {
                        key: "secondary",
                        why: "the objectives are written on the full model's joints".to_owned(),
                    }));
                }
                SecondaryObjectives::new(&model, &task, spec, &q0).map_err(|source| {
                    SimError::Secondary {
                        file: scenario_file.to_owned(),
                        source,
                    }
                })?;
            }
            let mut data = Data::new(&model);
            forward_kinematics(&model, &mut data, &q0_full);
            let start_pose = frame_placement(&model, &data, task.frame());
            let start: Vec<f64> = scenario
                .task
                .iter()
                .filter(|r| !r.is_angular())
                .map(|r| start_pose.translation[r.index()])
                .collect();
            let (trajectory, warning) = crate::scenario::from_spec(&scenario.trajectory, start)
                .map_err(|e| setup(SetupError::Scenario(e)))?;
            let trajectory = crate::scenario::with_orientation(
                trajectory,
                scenario.orientation.as_ref(),
                &start_pose.rotation,
                &scenario.task,
            )
            .map_err(|e| setup(SetupError::Scenario(e)))?;
            let trajectory: Box<dyn Trajectory> = trajectory;
            warnings.extend(warning);
            (start_pose, trajectory)
        };
        // a motion beyond f64 (a huge acceleration or end point) is refused, not run
        let dim = trajectory.dim();
        let (mut x, mut xd, mut xdd) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
        let end = trajectory.duration();
        for t in [0.0, 0.5 * end, end] {
            trajectory.sample(t, &mut x, &mut xd, &mut xdd);
            if x.iter().chain(&xd).chain(&xdd).any(|v| !v.is_finite()) {
                return Err(setup(SetupError::NotFinite { t }));
            }
        }
        let minors_note = if scenario.is_joint_space() {
            Some(JOINT_SPACE_NOTE.to_owned())
        } else {
            minor_workspace(m, n).err().map(|e| e.to_string())
        };
        let wrenches = |model: &Model, known_only: bool| {
            scenario
                .external_forces
                .iter()
                .enumerate()
                .filter(|(_, spec)| spec.known || !known_only)
                .map(|(k, spec)| wrench(model, spec, k, scenario.external_forces.len()))
                .collect::<Result<Vec<_>, _>>()
                .map_err(setup)
        };
        if mimic.is_some() && !scenario.external_forces.is_empty() {
            return Err(setup(SetupError::MimicUnsupported {
                key: "external_force",
                why: "the reduced forward dynamics takes no external forces".to_owned(),
            }));
        }
        let plant_wrenches = wrenches(&plant_model, false)?;
        let known_wrenches = wrenches(&model, true)?;
        let prepared = Prepared {
            scenario,
            model,
            q0,
            v0,
            coordinates,
            mimic,
            plant_mimic,
            start_pose,
            trajectory,
            steps,
            substeps,
            plant_model,
            friction,
            plant_wrenches,
            known_wrenches,
            warnings,
            minors_note,
        };
        if prepared.scenario.is_joint_space() {
            prepared
                .joint_controller()
                .map_err(|e| setup(SetupError::JointGoals(e)))?;
        }
        Ok(prepared)
    }

    /// The joint controller of a joint-space scenario, with its gains (one number or one per
    /// joint); the error names `gains.kp` / `gains.kv`.
    pub fn joint_controller(&self) -> Result<JointComputedTorque, JointGoalError> {
        let n = self.model.nv();
        let per_joint = |g: &Gain| match g {
            Gain::Scalar(x) => vec![*x; n],
            Gain::PerRow(v) => v.clone(),
        };
        JointComputedTorque::new(
            &self.model,
            per_joint(&self.scenario.kp),
            per_joint(&self.scenario.kv),
        )
    }

    /// Names of the recorded minors as `1-2`, `2-3`, … (1-based joint columns); empty when
    /// minors are not tracked.
    pub fn minor_names(&self) -> Vec<String> {
        let Some(minors) = self.minors() else {
            return Vec::new();
        };
        minors
            .iter()
            .map(|(cols, _)| {
                cols.iter()
                    .map(|c| (c + 1).to_string())
                    .collect::<Vec<_>>()
                    .join("-")
            })
            .collect()
    }

    /// A workspace for the minors recorded (the paper's cyclic order when n = m + 1, else
    /// lexicographic), or `None` when they are not tracked ([`Self::minors_note`] says why).
    pub fn minors(&self) -> Option<FullRowRankMinors> {
        if self.scenario.is_joint_space() {
            return None;
        }
        minor_workspace(self.scenario.task_dim(), self.coordinates.nv()).ok()
    }
}

/// The reduction of `model`'s mimic joints for `"mimic": true`: refused without mimic joints
/// (the key would be a mistake) and when an independent joint has several coordinates (the
/// reduced state is integrated on a vector space).
fn mimic_of(scenario: &Scenario, model: &Model) -> Result<MimicReduction, SetupError> {
    debug_assert!(scenario.mimic);
    if model.joints().iter().all(|j| j.mimic.is_none()) {
        return Err(SetupError::NoMimicJoints);
    }
    if let Some(joint) = model.joints().iter().find(|j| !j.kind.is_unit()) {
        return Err(SetupError::MimicUnsupported {
            key: "mimic",
            why: format!(
                "joint '{}' is {}; the reduced state takes one-coordinate joints",
                joint.name,
                joint.kind.urdf_name()
            ),
        });
    }
    MimicReduction::new(model).map_err(SetupError::Mimic)
}

/// Entry `k` of `count` of `external_force` on `model`: its frame looked up (the error names
/// the key), its point and window as the plant applies them.
fn wrench(
    model: &Model,
    spec: &ExternalForceSpec,
    k: usize,
    count: usize,
) -> Result<ExternalWrench, SetupError> {
    let frame = model
        .frame_index(&spec.frame)
        .ok_or_else(|| SetupError::ExternalForceFrame {
            key: if count == 1 {
                "external_force.frame".to_owned()
            } else {
                format!("external_force[{k}].frame")
            },
            frame: spec.frame.clone(),
        })?;
    let point = match (spec.point, spec.point_in) {
        (None, _) => ApplicationPoint::FrameOrigin,
        (Some(p), PointFrame::Frame) => ApplicationPoint::InFrame(p.into()),
        (Some(p), PointFrame::World) => ApplicationPoint::InWorld(p.into()),
    };
    Ok(ExternalWrench {
        frame,
        force: spec.force.into(),
        torque: spec.torque.into(),
        point,
        start: spec.start,
        end: spec.end,
    })
}

/// The plant's model (the controller's, or `plant.urdf` with the same joints) and friction.
fn plant_of(
    scenario: &Scenario,
    model: &Model,
    scenario_file: &str,
) -> Result<(Model, Friction), SimError> {
    let setup = |source: SetupError| SimError::Setup {
        file: scenario_file.to_owned(),
        source,
    };
    let (plant, path) = match &scenario.plant.urdf {
        None => (model.clone(), &scenario.urdf),
        Some(path) => {
            let mut plant = Model::from_urdf_file(path)?;
            plant.set_gravity(model.gravity());
            plant
                .check_forward_dynamics()
                .map_err(|e| SimError::Setup {
                    file: path.display().to_string(),
                    source: SetupError::Dynamics(e),
                })?;
            let names: Vec<&str> = model.joint_names().collect();
            let plant_names: Vec<&str> = plant.joint_names().collect();
            if names != plant_names {
                let at = names
                    .iter()
                    .zip(&plant_names)
                    .position(|(a, b)| a != b)
                    .unwrap_or(names.len().min(plant_names.len()));
                return Err(setup(SetupError::PlantJoints {
                    at,
                    plant_joint: plant_names.get(at).unwrap_or(&"none").to_string(),
                    controller_joint: names.get(at).unwrap_or(&"none").to_string(),
                    plant_joints: plant_names.len(),
                    controller_joints: names.len(),
                }));
            }
            // the rotor inertia is the motors', which the plant's URDF does not describe
            plant
                .set_armature(model.armature())
                .map_err(|e| setup(SetupError::PlantArmature(e)))?;
            (plant, path)
        }
    };
    let n = plant.nv();
    let from_urdf = || -> Result<Friction, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Setup {
            file: path.display().to_string(),
            source: SetupError::Read(e),
        })?;
        urdf_friction(&text, &plant).map_err(|e| SimError::Setup {
            file: path.display().to_string(),
            source: SetupError::PlantFriction(e),
        })
    };
    let per_joint = |key: &'static str, gain: &Gain| -> Result<Vec<f64>, SimError> {
        match gain {
            Gain::Scalar(x) => Ok(vec![*x; n]),
            Gain::PerRow(v) if v.len() == n => Ok(v.clone()),
            Gain::PerRow(v) => Err(setup(SetupError::FrictionLength {
                key,
                expected: n,
                found: v.len(),
            })),
        }
    };
    let friction = match &scenario.plant.friction {
        FrictionSpec::None => Friction::none(n),
        FrictionSpec::Urdf => from_urdf()?,
        FrictionSpec::Given {
            viscous,
            coulomb,
            smoothing,
        } => {
            let mut friction = from_urdf()?;
            if let Some(g) = viscous {
                friction.viscous = per_joint("viscous", g)?;
            }
            if let Some(g) = coulomb {
                friction.coulomb = per_joint("coulomb", g)?;
            }
            friction.smoothing = *smoothing;
            friction
        }
    };
    Ok((plant, friction))
}

/// The start pose of the tip frame and the joint path of a joint-space scenario (its goals
/// checked against the joints' count and limits, its gains against the joints' count); the
/// error names the key.
fn joint_space_start(
    scenario: &Scenario,
    model: &Model,
    q0: &[f64],
) -> Result<(Pose, Box<dyn Trajectory>), SetupError> {
    let TrajectorySpec::Joint {
        goals, durations, ..
    } = &scenario.trajectory
    else {
        unreachable!("called on joint-space scenarios only");
    };
    let tip = model
        .frame_index(&scenario.tip_frame)
        .ok_or_else(|| SetupError::NoTipFrame {
            frame: scenario.tip_frame.clone(),
        })?;
    let path = joint_path(model, q0, goals, durations, "trajectory.goals").map_err(|mut e| {
        // the key in backquotes, as every scenario error writes it
        match &mut e {
            JointGoalError::Length { what, .. }
            | JointGoalError::Value { what, .. }
            | JointGoalError::OutsideLimits { what, .. } => *what = format!("`{what}`"),
            JointGoalError::FloatingBase { .. } => {}
        }
        SetupError::JointGoals(e)
    })?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q0);
    Ok((frame_placement(model, &data, tip), Box::new(path)))
}

/// Why the minors and aspects of a run are not tracked (the text of [`Prepared::minors_note`]).
#[derive(Debug, thiserror::Error)]
enum MinorsUntracked {
    /// More minors than [`MAX_RECORDED_MINORS`]; `count` is `None` beyond `usize`.
    #[error(
        "minors and aspects not tracked: a {m}-row task on {n} joints has C({n}, {m}) = {} \
         minors, more than the {MAX_RECORDED_MINORS} recorded",
        count.map_or_else(|| "too many".to_owned(), |c| c.to_string())
    )]
    TooMany {
        /// Task rows.
        m: usize,
        /// Joints.
        n: usize,
        /// C(n, m), if it fits.
        count: Option<usize>,
    },
    /// The minors' workspace refused the sizes.
    #[error("minors and aspects not tracked: {0}")]
    Minors(#[source] rbd_jacobian::JacobianError),
}

/// The minors of an m×n task Jacobian, or why they are not tracked.
fn minor_workspace(m: usize, n: usize) -> Result<FullRowRankMinors, MinorsUntracked> {
    let ordering = if n == m + 1 {
        MinorOrdering::Cyclic
    } else {
        MinorOrdering::Lexicographic
    };
    let count = rbd_jacobian::binomial(n, m);
    if count.is_none_or(|c| c > MAX_RECORDED_MINORS) {
        return Err(MinorsUntracked::TooMany { m, n, count });
    }
    FullRowRankMinors::new(m, n, ordering).map_err(MinorsUntracked::Minors)
}
