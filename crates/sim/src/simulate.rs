//! Closed-loop runs: the controller computes τ, the plant integrates ABA forward dynamics with
//! RK4 at a fixed step; every step goes to the summary statistics and, as asked, to the CSV and
//! to the in-memory record (decimated on long runs, see [`MAX_RECORDED_SAMPLES`]).
//!
//! By default the torque is computed once per step and held over it (zero-order hold, as a
//! digital controller applies it); `controller_in_rk4_stages` re-evaluates the controller at
//! every RK4 stage instead (a continuous-time controller). A run that produces a non-finite
//! state or torque, or a torque beyond the scenario's threshold, stops with status `diverged`:
//! a result, not an error. Minors and aspects are diagnostics: where they cannot be computed
//! (see [`Prepared::minors_note`]) the run goes on without them and the summary says so.

use std::io::{IsTerminal, Write};

use nalgebra::Vector3;
use rbd_core::{Data, Model, Pose, forward_kinematics, frame_placement};
use rbd_jacobian::{AspectTracker, FullRowRankMinors, JacobianError, MinorOrdering};
use rbd_resolve::Strategy;

use crate::controller::{ControlError, ResolvedAcceleration};
use crate::joint_control::{JointComputedTorque, JointGoalError, joint_path};
use crate::noise::SensorNoise;
use crate::plant::{Friction, Plant, urdf_friction};
use crate::recorder::{
    AspectSwitchSummary, CsvSink, LimitCounts, Record, RunEnd, RunStats, Status, StepValues, Stop,
    Summary, tidy_time,
};
use crate::rk4::Rk4;
use crate::scenario::{FrictionSpec, Gain, JointLimitPolicy, Scenario, TrajectorySpec};
use crate::secondary::{SecondaryObjectives, SecondaryStats};
use crate::trajectory::Trajectory;

/// A scenario that cannot be set up, or a run whose output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The robot did not load.
    #[error(transparent)]
    Urdf(#[from] rbd_core::UrdfError),
    /// The scenario does not fit the robot (sizes, frame, limits).
    #[error("{file}: {message}")]
    Setup {
        /// Scenario (or URDF) file.
        file: String,
        /// What does not fit, naming the key.
        message: String,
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
}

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
    /// Start joint positions.
    pub q0: Vec<f64>,
    /// Start joint velocities.
    pub v0: Vec<f64>,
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
    /// Warnings met while preparing (q₀ outside limits, model warnings).
    pub warnings: Vec<String>,
    /// Why the minors and aspects are not tracked on this scenario, if they are not.
    pub minors_note: Option<String>,
}

impl Prepared {
    /// Loads the robot and checks the scenario against it.
    pub fn new(scenario: Scenario, scenario_file: &str) -> Result<Prepared, SimError> {
        let setup = |message: String| SimError::Setup {
            file: scenario_file.to_owned(),
            message,
        };
        let steps = scenario.control_steps().map_err(setup)?;
        let steps = usize::try_from(steps)
            .map_err(|_| setup(format!("{steps} steps do not fit this machine")))?;
        let substeps = usize::try_from(scenario.substeps())
            .map_err(|_| setup("`control_period`: too many steps per period".into()))?;
        let mut model = Model::from_urdf_file(&scenario.urdf)?;
        if let Some(g) = scenario.gravity {
            model.set_gravity(Vector3::from(g));
        }
        if let Some(armature) = &scenario.armature {
            let values = armature.values(model.nv(), "armature").map_err(setup)?;
            model
                .set_armature(&values)
                .map_err(|e| setup(format!("`armature`: {e}")))?;
        }
        // the controller and the limit checks index q by joint: a floating base (nq ≠ nv) is
        // integrated by Rk4::step_on, but not driven by a scenario's task controller
        if model.has_floating_base() {
            return Err(SimError::Setup {
                file: scenario.urdf.display().to_string(),
                message: "cannot simulate: the URDF's root joint is floating; scenarios drive                           fixed-base robots (integrate a floating base with rbd_sim::Rk4::step_on)"
                    .to_owned(),
            });
        }
        let (plant_model, friction) = plant_of(&scenario, &model, scenario_file)?;
        // the plant integrates ABA: a joint whose subtree has no inertia makes it undefined
        model
            .check_forward_dynamics()
            .map_err(|e| SimError::Setup {
                file: scenario.urdf.display().to_string(),
                message: format!("cannot simulate: {e}"),
            })?;
        let n = model.nv();
        let m = scenario.task_dim();
        if m > n {
            return Err(setup(format!(
                "`task`: the task has {m} rows and the arm {n} DOF; a task can have at most \
                 as many rows as the arm has joints"
            )));
        }
        let q0 = scenario.q0.clone().unwrap_or_else(|| vec![0.0; n]);
        let v0 = scenario.v0.clone().unwrap_or_else(|| vec![0.0; n]);
        model
            .check_configuration("`q0`", &q0)
            .and_then(|()| model.check_vector("`v0`", &v0))
            .map_err(|e| setup(e.to_string()))?;
        let mut warnings: Vec<String> = model.warnings().iter().map(|w| w.to_string()).collect();
        for (j, (joint, q)) in model.joints().iter().zip(&q0).enumerate() {
            if !joint.limits.contains(*q) {
                warnings.push(format!(
                    "`q0[{j}]` = {q} rad is outside the limits [{}, {}] of joint '{}'",
                    joint.limits.lower, joint.limits.upper, joint.name
                ));
            }
        }
        let (start_pose, trajectory) = if scenario.is_joint_space() {
            joint_space_start(&scenario, &model, &q0).map_err(setup)?
        } else {
            let task = scenario
                .build_task(&model)
                .map_err(|e| setup(format!("`tip_frame`: {e}")))?;
            task.check_pose_error()
                .map_err(|e| setup(format!("`task`: {e}")))?;
            if let Some(spec) = &scenario.secondary {
                SecondaryObjectives::new(&model, &task, spec, &q0).map_err(setup)?;
            }
            let mut data = Data::new(&model);
            forward_kinematics(&model, &mut data, &q0);
            let start_pose = frame_placement(&model, &data, task.frame());
            let start: Vec<f64> = scenario
                .task
                .iter()
                .filter(|r| !r.is_angular())
                .map(|r| start_pose.translation[r.index()])
                .collect();
            let (trajectory, warning) =
                crate::trajectory::from_spec(&scenario.trajectory, start).map_err(setup)?;
            let trajectory = crate::trajectory::with_orientation(
                trajectory,
                scenario.orientation.as_ref(),
                &start_pose.rotation,
                &scenario.task,
            )
            .map_err(setup)?;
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
                return Err(setup(format!(
                    "`trajectory`: the desired motion is not finite at t = {t} s (positions, \
                     speeds or accelerations beyond f64)"
                )));
            }
        }
        let minors_note = if scenario.is_joint_space() {
            Some(JOINT_SPACE_NOTE.to_owned())
        } else {
            minor_workspace(m, n).err()
        };
        let prepared = Prepared {
            scenario,
            model,
            q0,
            v0,
            start_pose,
            trajectory,
            steps,
            substeps,
            plant_model,
            friction,
            warnings,
            minors_note,
        };
        if prepared.scenario.is_joint_space() {
            prepared.joint_controller().map_err(setup)?;
        }
        Ok(prepared)
    }

    /// The joint controller of a joint-space scenario, with its gains (one number or one per
    /// joint); the error names `gains.kp` / `gains.kv`.
    pub fn joint_controller(&self) -> Result<JointComputedTorque, String> {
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
        .map_err(|e| e.to_string())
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
        minor_workspace(self.scenario.task_dim(), self.model.nv()).ok()
    }
}

/// The plant's model (the controller's, or `plant.urdf` with the same joints) and friction.
fn plant_of(
    scenario: &Scenario,
    model: &Model,
    scenario_file: &str,
) -> Result<(Model, Friction), SimError> {
    let setup = |message: String| SimError::Setup {
        file: scenario_file.to_owned(),
        message,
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
                    message: format!("cannot simulate: {e}"),
                })?;
            let names: Vec<&str> = model.joint_names().collect();
            let plant_names: Vec<&str> = plant.joint_names().collect();
            if names != plant_names {
                let at = names
                    .iter()
                    .zip(&plant_names)
                    .position(|(a, b)| a != b)
                    .unwrap_or(names.len().min(plant_names.len()));
                return Err(setup(format!(
                    "`plant.urdf`: the plant's joints must be the controller's, in order; \
                     joint {at} is '{}' in the plant and '{}' in the controller ({} and {} \
                     joints)",
                    plant_names.get(at).unwrap_or(&"none"),
                    names.get(at).unwrap_or(&"none"),
                    plant_names.len(),
                    names.len()
                )));
            }
            // the rotor inertia is the motors', which the plant's URDF does not describe
            plant
                .set_armature(model.armature())
                .map_err(|e| setup(format!("`armature` on the plant: {e}")))?;
            (plant, path)
        }
    };
    let n = plant.nv();
    let from_urdf = || -> Result<Friction, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Setup {
            file: path.display().to_string(),
            message: format!("cannot read file: {e}"),
        })?;
        urdf_friction(&text, &plant).map_err(|message| SimError::Setup {
            file: path.display().to_string(),
            message,
        })
    };
    let per_joint = |key: &str, gain: &Gain| -> Result<Vec<f64>, SimError> {
        match gain {
            Gain::Scalar(x) => Ok(vec![*x; n]),
            Gain::PerRow(v) if v.len() == n => Ok(v.clone()),
            Gain::PerRow(v) => Err(setup(format!(
                "`plant.friction.{key}`: expected one value per joint ({n}), found {}",
                v.len()
            ))),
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
) -> Result<(Pose, Box<dyn Trajectory>), String> {
    let TrajectorySpec::Joint {
        goals, durations, ..
    } = &scenario.trajectory
    else {
        unreachable!("called on joint-space scenarios only");
    };
    let tip = model.frame_index(&scenario.tip_frame).ok_or_else(|| {
        format!(
            "`tip_frame`: the URDF has no link or frame '{}' (the frame whose path is recorded)",
            scenario.tip_frame
        )
    })?;
    let path = joint_path(model, q0, goals, durations, "trajectory.goals").map_err(|mut e| {
        // the key in backquotes, as every scenario error writes it
        match &mut e {
            JointGoalError::Length { what, .. }
            | JointGoalError::Value { what, .. }
            | JointGoalError::OutsideLimits { what, .. } => *what = format!("`{what}`"),
            JointGoalError::FloatingBase { .. } => {}
        }
        e.to_string()
    })?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q0);
    Ok((frame_placement(model, &data, tip), Box::new(path)))
}

/// The minors of an m×n task Jacobian, or why they are not tracked.
fn minor_workspace(m: usize, n: usize) -> Result<FullRowRankMinors, String> {
    let ordering = if n == m + 1 {
        MinorOrdering::Cyclic
    } else {
        MinorOrdering::Lexicographic
    };
    let not_tracked = |why: String| format!("minors and aspects not tracked: {why}");
    let count = rbd_jacobian::binomial(n, m).unwrap_or(usize::MAX);
    if count > MAX_RECORDED_MINORS {
        return Err(not_tracked(format!(
            "a {m}-row task on {n} joints has C({n}, {m}) = {} minors, more than the {MAX_RECORDED_MINORS} recorded",
            if count == usize::MAX {
                "too many".to_owned()
            } else {
                count.to_string()
            }
        )));
    }
    FullRowRankMinors::new(m, n, ordering).map_err(|e| not_tracked(e.to_string()))
}

/// A finished run: its summary and the steps kept for the figures.
pub struct RunResult {
    /// The comparison numbers, over every step.
    pub summary: Summary,
    /// Every `record.stride`-th step.
    pub record: Record,
}

/// Steps outside the joint limits, counted as the run goes.
#[derive(Default)]
struct LimitLog {
    any: usize,
    by_kind: LimitCounts,
    first: Option<f64>,
}

/// Runs `strategy` on a prepared scenario. `csv` receives every `record_every`-th step as it is
/// computed (and the last scheduled one); a write error ends the run as an error.
/// `progress` shows a progress bar on stderr when stderr is a terminal.
pub fn run(
    prepared: &Prepared,
    strategy: Strategy,
    csv: Option<&mut CsvSink<Box<dyn Write>>>,
    progress: bool,
) -> Result<RunResult, SimError> {
    run_steps(prepared, Law::Task(strategy), csv, progress, true)
}

/// Runs a joint-space scenario ([`Scenario::is_joint_space`]): every joint tracks the joint
/// path by [`JointComputedTorque`], on the same plant, limits, noise, control period and
/// recorder as [`run`]. Its summary's method is [`JOINT_COMPUTED_TORQUE`]; the CSV sink should
/// be [`CsvSink::joint_space`]. A task scenario is refused.
pub fn run_joint_space(
    prepared: &Prepared,
    csv: Option<&mut CsvSink<Box<dyn Write>>>,
    progress: bool,
) -> Result<RunResult, SimError> {
    if !prepared.scenario.is_joint_space() {
        return Err(SimError::Setup {
            file: prepared.scenario.name.clone(),
            message: "`trajectory`: not joint-space goals; run a task scenario with a method"
                .into(),
        });
    }
    run_steps(prepared, Law::Joint, csv, progress, true)
}

/// What computes the torque of a run.
#[derive(Clone, Copy)]
enum Law {
    /// A task tracked by resolved acceleration with a redundancy-resolution strategy.
    Task(Strategy),
    /// Every joint tracking the joint path by computed torque.
    Joint,
}

/// The controller of a run: the two laws behind one call for τ, the error and the
/// diagnostics the recorder reads.
enum Control {
    Task(Box<ResolvedAcceleration>),
    Joint(JointComputedTorque),
}

impl Control {
    fn torque<'d>(
        &'d mut self,
        model: &Model,
        data: &'d mut Data,
        trajectory: &dyn Trajectory,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<&'d [f64], ControlError> {
        match self {
            Control::Task(c) => c.torque(model, data, trajectory, t, q, v),
            Control::Joint(c) => Ok(c.torque(model, data, trajectory, t, q, v)),
        }
    }

    /// x_d − x of the task rows, or q_d − q of the joints.
    fn error(&self) -> &[f64] {
        match self {
            Control::Task(c) => c.error(),
            Control::Joint(c) => c.error(),
        }
    }
}

/// Runs `strategy` on a prepared scenario for its summary alone: the same run and the same
/// summary as [`run`], without the in-memory record and the tip position that only the record
/// and the CSV read (what a sweep row needs, at less cost per step).
pub fn run_summary(prepared: &Prepared, strategy: Strategy) -> Result<Summary, SimError> {
    run_steps(prepared, Law::Task(strategy), None, false, false).map(|r| r.summary)
}

/// The run loop of [`run`]; `keep_record`: whether the steps go to the returned record (else it
/// is empty).
fn run_steps(
    prepared: &Prepared,
    law: Law,
    mut csv: Option<&mut CsvSink<Box<dyn Write>>>,
    progress: bool,
    keep_record: bool,
) -> Result<RunResult, SimError> {
    let model = &prepared.model;
    let scenario = &prepared.scenario;
    let (m, n) = (scenario.task_dim(), model.nv());
    let mut data = Data::new(model);
    let angular: Vec<bool> = (0..m).map(|k| scenario.row_is_orientation(k)).collect();
    let setup = |message: String| SimError::Setup {
        file: scenario.name.clone(),
        message,
    };
    let (mut controller, tip_frame) = match law {
        Law::Task(strategy) => {
            let task = scenario.build_task(model)?;
            let tip_frame = task.frame();
            let kp: Vec<f64> = (0..m).map(|k| scenario.kp.row(k)).collect();
            let kv: Vec<f64> = (0..m).map(|k| scenario.kv.row(k)).collect();
            let secondary = match &scenario.secondary {
                Some(spec) => Some(
                    SecondaryObjectives::new(model, &task, spec, &prepared.q0).map_err(setup)?,
                ),
                None => None,
            };
            let mut controller =
                ResolvedAcceleration::new(model, task, strategy, kp, kv, prepared.start_pose);
            controller.set_secondary(secondary);
            (Control::Task(Box::new(controller)), tip_frame)
        }
        Law::Joint => {
            let tip_frame = model
                .frame_index(&scenario.tip_frame)
                .ok_or_else(|| setup(format!("`tip_frame`: no frame '{}'", scenario.tip_frame)))?;
            (
                Control::Joint(prepared.joint_controller().map_err(setup)?),
                tip_frame,
            )
        }
    };
    let (label, file_stem) = match law {
        Law::Task(strategy) => (strategy.to_string(), crate::cli::file_stem(strategy)),
        Law::Joint => (
            JOINT_COMPUTED_TORQUE.to_owned(),
            JOINT_COMPUTED_TORQUE.to_owned(),
        ),
    };
    let mut secondary_stats = SecondaryStats::default();
    let mut minors = prepared.minors();
    let minor_count = minors.as_ref().map_or(0, FullRowRankMinors::len);
    let mut aspects = AspectTracker::new(minor_count, ASPECT_TOLERANCE)?;
    let steps = prepared.steps;
    let record_stride = (steps + 1).div_ceil(MAX_RECORDED_SAMPLES).max(1);
    let error_rows = if matches!(law, Law::Joint) { n } else { m };
    let mut record = Record::new(n, error_rows, minor_count, record_stride);
    let mut stats = match law {
        Law::Task(_) => RunStats::new(angular.contains(&true), n),
        Law::Joint => RunStats::joint_space(n),
    };
    let mut rk4 = Rk4::for_model(model);
    let trajectory = prepared.trajectory.as_ref();
    let policy = scenario.joint_limits;
    let csv_every = usize::try_from(scenario.record_every).unwrap_or(usize::MAX);
    let joint_name = |j: usize| model.joints()[j].name.as_str();

    // the controller runs every control period dt; the plant integrates `substeps` RK4 steps
    // of h = step in between, the torque held
    let dt = scenario.control_period();
    let (substeps, h) = (prepared.substeps, scenario.step);
    let mut plant = Plant::new(prepared.plant_model.clone(), prepared.friction.clone());
    let mut noise = scenario.plant.sensor_noise.map(SensorNoise::new);
    let (mut q_measured, mut v_measured) = (vec![0.0; n], vec![0.0; n]);
    let bar = (progress && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(steps as u64);
        bar.set_message(label.clone());
        bar
    });
    let mut q = prepared.q0.clone();
    let mut v = prepared.v0.clone();
    let mut held = vec![0.0; n];
    let mut stop: Option<Stop> = None;
    let mut limits = LimitLog::default();

    for k in 0..=steps {
        let t = k as f64 * dt;
        let stop_here = |status, reason: String| {
            Some(Stop {
                status,
                time: t,
                reason,
            })
        };
        // controller: τ for this step, from the state as the sensors read it
        let (q_read, v_read) = match noise.as_mut() {
            Some(noise) => {
                noise.measure(&q, &v, &mut q_measured, &mut v_measured);
                (&q_measured[..], &v_measured[..])
            }
            None => (&q[..], &v[..]),
        };
        match controller.torque(model, &mut data, trajectory, t, q_read, v_read) {
            Ok(tau) => held.copy_from_slice(tau),
            Err(e) => {
                stop = stop_here(Status::Diverged, format!("controller failed: {e}"));
                break;
            }
        }
        if let Some(i) = held.iter().position(|x| !x.is_finite()) {
            stop = stop_here(
                Status::Diverged,
                format!("non-finite torque at joint {}", joint_name(i)),
            );
            break;
        }
        if let Some(i) = held
            .iter()
            .position(|x| x.abs() > scenario.divergence_torque)
        {
            stop = stop_here(
                Status::Diverged,
                format!(
                    "|τ| = {:.3e} at joint {} exceeds {:e}",
                    held[i].abs(),
                    joint_name(i),
                    scenario.divergence_torque
                ),
            );
            break;
        }

        // joint limits: positions, speeds and the commanded effort (clamped under `saturate`)
        let mut outside: Option<(usize, &str)> = None;
        if policy != JointLimitPolicy::Ignore {
            let joints = model.joints();
            let position = (0..n).find(|&j| !joints[j].limits.contains(q[j]));
            let velocity = (0..n).find(|&j| v[j].abs() > joints[j].limits.velocity);
            let effort = if policy == JointLimitPolicy::Saturate {
                plant.saturate(&mut held)
            } else {
                (0..n).find(|&j| held[j].abs() > joints[j].limits.effort)
            };
            limits.by_kind.position += usize::from(position.is_some());
            limits.by_kind.velocity += usize::from(velocity.is_some());
            limits.by_kind.effort += usize::from(effort.is_some());
            outside = position
                .map(|j| (j, "position"))
                .or(velocity.map(|j| (j, "velocity")))
                .or(effort.map(|j| (j, "effort")));
            if outside.is_some() {
                limits.any += 1;
                limits.first.get_or_insert(t);
            }
        }

        // recorder: this step's state, torque and diagnostics; a joint-space run has no task,
        // so no index, branch, rank or minors (StepValues::joint_error)
        // (θ̇h·θ̈h, homogeneous term on, ‖θ̈‖, rank J, ‖q_d − q‖)
        let (stability_index, homogeneous_applied, acceleration_norm, rank, joint_error) =
            match &controller {
                Control::Task(c) => {
                    if let Some(costs) = c.secondary_costs() {
                        secondary_stats.add(costs);
                    }
                    let diag = c.diagnostics().expect("set by torque()");
                    (
                        diag.stability_index,
                        diag.homogeneous_applied,
                        diag.acceleration_norm,
                        diag.rank,
                        None,
                    )
                }
                Control::Joint(c) => (
                    0.0,
                    false,
                    crate::recorder::norm(c.acceleration()),
                    0,
                    Some(crate::recorder::norm(c.error())),
                ),
            };
        // ‖e‖ of the position rows (m) and of the orientation rows (rad), never added together
        let (mut position_sq, mut orientation_sq) = (0.0, 0.0);
        for (e, is_angular) in controller.error().iter().zip(&angular) {
            if *is_angular {
                orientation_sq += e * e;
            } else {
                position_sq += e * e;
            }
        }
        let (minor_values, manipulability) = match (minors.as_mut(), &controller) {
            (Some(minors), Control::Task(c)) => {
                let deltas = minors.compute(c.jacobian())?;
                aspects.record(t, deltas)?;
                (minors.values(), minors.manipulability())
            }
            _ => (&[][..], 0.0),
        };
        // the tip position is for the record and the CSV only, not the summary
        let tip = if keep_record || csv.is_some() {
            // the task controller leaves the kinematics of the measured state in `data`; the
            // joint controller's RNEA no frame placements
            if noise.is_some() || matches!(controller, Control::Joint(_)) {
                // the controller's kinematics are those of the measured state; record the
                // true tip
                forward_kinematics(model, &mut data, &q);
            }
            frame_placement(model, &data, tip_frame).translation
        } else {
            Vector3::zeros()
        };
        let step = StepValues {
            time: t,
            q: &q,
            v: &v,
            tau: &held,
            tip: [tip.x, tip.y, tip.z],
            error: controller.error(),
            position_error: position_sq.sqrt(),
            orientation_error: orientation_sq.sqrt(),
            joint_error,
            stability_index,
            homogeneous_applied,
            acceleration_norm,
            rank,
            minors: minor_values,
            manipulability,
        };
        stats.add(&step);
        if keep_record {
            record.offer(k, &step);
        }
        if let Some(sink) = csv.as_deref_mut()
            && (k.is_multiple_of(csv_every) || k == steps)
        {
            sink.write(&step)?;
        }
        if policy == JointLimitPolicy::Stop
            && let Some((j, kind)) = outside
        {
            stop = stop_here(
                Status::LimitReached,
                format!(
                    "joint '{}' left its {kind} limit (q = {}, q̇ = {}, τ = {})",
                    joint_name(j),
                    q[j],
                    v[j],
                    held[j]
                ),
            );
            break;
        }
        if k == steps {
            break;
        }

        // plant: RK4 steps of its forward dynamics over the control period (a singular stage
        // stops the run)
        let mut stage_failure = None;
        let mut plant_error = None;
        let mut forward_dynamics =
            |plant: &mut Plant, qs: &[f64], vs: &[f64], tau: &[f64], out: &mut [f64]| {
                if let Err(e) = plant.acceleration(qs, vs, tau, out) {
                    out.fill(f64::NAN);
                    plant_error.get_or_insert(e);
                }
            };
        if scenario.controller_in_rk4_stages {
            rk4.step_on(model, t, dt, &mut q, &mut v, |ts, qs, vs, out| {
                // the first stage is the step's own state, whose torque is already in `held`
                if ts != t {
                    match controller.torque(model, &mut data, trajectory, ts, qs, vs) {
                        Ok(tau) => held.copy_from_slice(tau),
                        Err(e) => {
                            // the state goes non-finite below; keep the cause for the stop reason
                            held.fill(f64::NAN);
                            stage_failure.get_or_insert_with(|| format!("{e} (at t = {ts} s)"));
                        }
                    }
                    if policy == JointLimitPolicy::Saturate {
                        plant.saturate(&mut held);
                    }
                }
                forward_dynamics(&mut plant, qs, vs, &held, out);
            });
        } else {
            for sub in 0..substeps {
                let ts = if sub == 0 { t } else { t + sub as f64 * h };
                rk4.step_on(model, ts, h, &mut q, &mut v, |_, qs, vs, out| {
                    forward_dynamics(&mut plant, qs, vs, &held, out);
                });
            }
        }
        let failure = match (stage_failure, plant_error) {
            (Some(e), _) => Some(format!("controller failed in an RK4 stage: {e}")),
            (None, Some(e)) => Some(format!("plant: {e}")),
            (None, None) => None,
        };
        if let Some(reason) = failure {
            stop = Some(Stop {
                status: Status::Diverged,
                time: t,
                reason,
            });
            break;
        }
        if q.iter().chain(&v).any(|x| !x.is_finite()) {
            stop = Some(Stop {
                status: Status::Diverged,
                time: t + dt,
                reason: "non-finite joint state".into(),
            });
            break;
        }
        if let Some(bar) = &bar {
            bar.inc(1);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Some(sink) = csv {
        sink.flush()?;
    }

    let aspect_switches = minors.as_ref().map(|minors| {
        aspects
            .switches()
            .iter()
            .map(|s| AspectSwitchSummary {
                minor: s.minor + 1,
                columns: minors
                    .columns(s.minor)
                    .unwrap_or(&[])
                    .iter()
                    .map(|c| c + 1)
                    .collect(),
                time: tidy_time(s.time),
            })
            .collect()
    });
    let joint_names: Vec<String> = model.joint_names().map(str::to_owned).collect();
    let end = RunEnd {
        method: label,
        file_stem,
        stop,
        aspect_switches,
        joint_limits: policy,
        limit_violations: limits.any,
        limits_by_kind: limits.by_kind,
        first_limit_violation: limits.first,
        notes: prepared.minors_note.iter().cloned().collect(),
    };
    let mut summary = stats.finish(dt, &joint_names, end);
    if scenario.secondary.is_some() {
        summary.secondary_costs = Some(secondary_stats.finish());
    }
    Ok(RunResult { summary, record })
}
