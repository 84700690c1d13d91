//! Closed-loop runs: the controller computes τ, the plant integrates ABA forward dynamics with
//! RK4 at a fixed step, the recorder keeps every step.
//!
//! By default the torque is computed once per step and held over it (zero-order hold, as a
//! digital controller applies it); `controller_in_rk4_stages` re-evaluates the controller at
//! every RK4 stage instead (a continuous-time controller). A run that produces a non-finite
//! state or torque, or a torque beyond the scenario's threshold, stops with status `diverged`:
//! a result, not an error.

use std::io::{IsTerminal, Write};

use nalgebra::Vector3;
use rbd_core::{Data, Model, Pose, aba, forward_kinematics, frame_placement};
use rbd_jacobian::{AspectTracker, FullRowRankMinors, JacobianError, MinorOrdering, Task};
use rbd_resolve::Strategy;

use crate::controller::ResolvedAcceleration;
use crate::recorder::{AspectSwitchSummary, CsvSink, Record, Status, StepValues, Summary};
use crate::rk4::Rk4;
use crate::scenario::{JointLimitPolicy, Scenario, TrajectorySpec};
use crate::trajectory::{BangBangLine, QuinticLine, Trajectory};

/// A scenario that cannot be set up.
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
    /// Writing an output file failed.
    #[error("{path}: {message}")]
    Output {
        /// The file.
        path: String,
        /// The failure.
        message: String,
    },
}

/// Sign changes of minors smaller than this (in the minors' units, m^m) are not counted.
pub const ASPECT_TOLERANCE: f64 = 1e-9;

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
    /// Trajectory over the task's position rows.
    pub trajectory: Box<dyn Trajectory>,
    /// Warnings met while preparing (q₀ outside limits, model warnings).
    pub warnings: Vec<String>,
}

impl Prepared {
    /// Loads the robot and checks the scenario against it.
    pub fn new(scenario: Scenario, scenario_file: &str) -> Result<Prepared, SimError> {
        let mut model = Model::from_urdf_file(&scenario.urdf)?;
        if let Some(g) = scenario.gravity {
            model.set_gravity(Vector3::from(g));
        }
        let setup = |message: String| SimError::Setup {
            file: scenario_file.to_owned(),
            message,
        };
        // the plant integrates ABA: a joint whose subtree has no inertia makes it undefined
        model
            .check_forward_dynamics()
            .map_err(|e| SimError::Setup {
                file: scenario.urdf.display().to_string(),
                message: format!("cannot simulate: {e}"),
            })?;
        let n = model.nv();
        let q0 = scenario.q0.clone().unwrap_or_else(|| vec![0.0; n]);
        let v0 = scenario.v0.clone().unwrap_or_else(|| vec![0.0; n]);
        for (key, x) in [("q0", &q0), ("v0", &v0)] {
            model
                .check_vector(key, x)
                .map_err(|e| setup(format!("`{key}`: {e}")))?;
        }
        let mut warnings: Vec<String> = model.warnings().iter().map(|w| w.to_string()).collect();
        for (j, (joint, q)) in model.joints().iter().zip(&q0).enumerate() {
            if !joint.limits.contains(*q) {
                warnings.push(format!(
                    "`q0[{j}]` = {q} rad is outside the limits [{}, {}] of joint '{}'",
                    joint.limits.lower, joint.limits.upper, joint.name
                ));
            }
        }
        let task = Task::new(&model, &scenario.tip_frame, &scenario.task)
            .map_err(|e| setup(format!("`tip_frame`/`task`: {e}")))?;
        task.check_pose_error()
            .map_err(|e| setup(format!("`task`: {e}")))?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q0);
        let start_pose = frame_placement(&model, &data, task.frame());
        let start: Vec<f64> = scenario
            .task
            .iter()
            .filter(|r| !r.is_angular())
            .map(|r| start_pose.translation[r.index()])
            .collect();
        let trajectory: Box<dyn Trajectory> = match &scenario.trajectory {
            TrajectorySpec::BangBangLine {
                acceleration: Some(a),
                duration,
                ..
            } => Box::new(BangBangLine::from_acceleration(start, a.clone(), *duration)),
            TrajectorySpec::BangBangLine {
                end: Some(e),
                duration,
                ..
            } => Box::new(BangBangLine::from_end(start, e, *duration)),
            TrajectorySpec::BangBangLine { .. } => {
                return Err(setup("`trajectory`: needs `acceleration` or `end`".into()));
            }
            TrajectorySpec::QuinticLine { end, duration } => {
                Box::new(QuinticLine::new(start, end.clone(), *duration))
            }
        };
        Ok(Prepared {
            scenario,
            model,
            q0,
            v0,
            start_pose,
            trajectory,
            warnings,
        })
    }

    /// Names of the minors as `1-2`, `2-3`, … (1-based joint columns).
    pub fn minor_names(&self) -> Vec<String> {
        let minors = self.minors();
        (0..minors.len())
            .map(|k| {
                let cols = minors.columns(k).unwrap_or(&[]);
                cols.iter()
                    .map(|c| (c + 1).to_string())
                    .collect::<Vec<_>>()
                    .join("-")
            })
            .collect()
    }

    /// The minors recorded: the paper's cyclic order when n = m + 1, else lexicographic.
    fn minors(&self) -> FullRowRankMinors {
        let (m, n) = (self.scenario.task.len(), self.model.nv());
        let ordering = if n == m + 1 {
            MinorOrdering::Cyclic
        } else {
            MinorOrdering::Lexicographic
        };
        FullRowRankMinors::new(m, n.max(m), ordering)
            .or_else(|_| FullRowRankMinors::new(m, n.max(m), MinorOrdering::Lexicographic))
            .unwrap_or_else(|_| FullRowRankMinors::lexicographic(1, 1).expect("1×1 minors"))
    }
}

/// A finished run: its summary and every step.
pub struct RunResult {
    /// The comparison numbers.
    pub summary: Summary,
    /// Every step.
    pub record: Record,
}

/// Runs `strategy` on a prepared scenario. `csv` receives each step as it is computed.
/// `progress` shows a progress bar on stderr when stderr is a terminal.
pub fn run(
    prepared: &Prepared,
    strategy: Strategy,
    mut csv: Option<&mut CsvSink<Box<dyn Write>>>,
    progress: bool,
) -> Result<RunResult, JacobianError> {
    let model = &prepared.model;
    let scenario = &prepared.scenario;
    let (m, n) = (scenario.task.len(), model.nv());
    let mut data = Data::new(model);
    let task = Task::new(model, &scenario.tip_frame, &scenario.task)?;
    let tip_frame = task.frame();
    let kp: Vec<f64> = (0..m).map(|k| scenario.kp.row(k)).collect();
    let kv: Vec<f64> = (0..m).map(|k| scenario.kv.row(k)).collect();
    let mut controller =
        ResolvedAcceleration::new(model, task, strategy, kp, kv, prepared.start_pose);
    let mut minors = prepared.minors();
    let mut aspects = AspectTracker::new(minors.len(), ASPECT_TOLERANCE)?;
    let mut record = Record::new(n, m, minors.len());
    let mut rk4 = Rk4::new(n);
    let trajectory = prepared.trajectory.as_ref();

    let dt = scenario.step;
    let steps = (scenario.duration / dt).round() as usize;
    let bar = (progress && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(steps as u64);
        bar.set_message(strategy.name());
        bar
    });
    let mut q = prepared.q0.clone();
    let mut v = prepared.v0.clone();
    let mut held = vec![0.0; n];
    let mut stop: Option<(Status, f64, String)> = None;
    let mut limit_violations = 0;
    let mut first_limit_violation = None;

    for k in 0..=steps {
        let t = k as f64 * dt;
        // controller: τ for this step
        match controller.torque(model, &mut data, trajectory, t, &q, &v) {
            Ok(tau) => held.copy_from_slice(tau),
            Err(e) => {
                stop = Some((Status::Diverged, t, format!("controller failed: {e}")));
                break;
            }
        }
        if let Some(i) = held.iter().position(|x| !x.is_finite()) {
            stop = Some((
                Status::Diverged,
                t,
                format!("non-finite torque at joint {}", model.joints()[i].name),
            ));
            break;
        }
        if let Some(i) = held
            .iter()
            .position(|x| x.abs() > scenario.divergence_torque)
        {
            stop = Some((
                Status::Diverged,
                t,
                format!(
                    "|τ| = {:.3e} at joint {} exceeds {:e}",
                    held[i].abs(),
                    model.joints()[i].name,
                    scenario.divergence_torque
                ),
            ));
            break;
        }

        // recorder: this step's state, torque and diagnostics
        let diag = controller.diagnostics().expect("set by torque()");
        let deltas = minors.compute(controller.jacobian())?;
        aspects.record(t, deltas)?;
        let manipulability = minors.manipulability();
        let tip = frame_placement(model, &data, tip_frame).translation;
        let step = StepValues {
            time: t,
            q: &q,
            v: &v,
            tau: &held,
            tip: [tip.x, tip.y, tip.z],
            error: controller.error(),
            stability_index: diag.stability_index,
            homogeneous_applied: diag.homogeneous_applied,
            acceleration_norm: diag.acceleration_norm,
            rank: diag.rank,
            minors: minors.values(),
            manipulability,
        };
        record.push(&step);
        if let Some(sink) = csv.as_deref_mut() {
            let _ = sink.write(&step);
        }

        // joint limits: positions and speeds
        if scenario.joint_limits != JointLimitPolicy::Ignore {
            let outside = model.joints().iter().enumerate().find(|(j, joint)| {
                !joint.limits.contains(q[*j]) || v[*j].abs() > joint.limits.velocity
            });
            if let Some((j, joint)) = outside {
                limit_violations += 1;
                first_limit_violation.get_or_insert(t);
                if scenario.joint_limits == JointLimitPolicy::Stop {
                    stop = Some((
                        Status::LimitReached,
                        t,
                        format!(
                            "joint '{}' left its limits (q = {}, q̇ = {})",
                            joint.name, q[j], v[j]
                        ),
                    ));
                    break;
                }
            }
        }
        if k == steps {
            break;
        }

        // plant: one RK4 step of ABA forward dynamics (a singular stage stops the run)
        let mut plant_error = None;
        let mut forward_dynamics =
            |data: &mut Data, qs: &[f64], vs: &[f64], tau: &[f64], out: &mut [f64]| match aba(
                model, data, qs, vs, tau,
            ) {
                Ok(ddq) => out.copy_from_slice(ddq),
                Err(e) => {
                    out.fill(f64::NAN);
                    plant_error.get_or_insert(e);
                }
            };
        if scenario.controller_in_rk4_stages {
            rk4.step(t, dt, &mut q, &mut v, |ts, qs, vs, out| {
                // the first stage is the step's own state, whose torque is already in `held`
                if ts != t {
                    match controller.torque(model, &mut data, trajectory, ts, qs, vs) {
                        Ok(tau) => held.copy_from_slice(tau),
                        Err(_) => held.fill(f64::NAN),
                    }
                }
                forward_dynamics(&mut data, qs, vs, &held, out);
            });
        } else {
            rk4.step(t, dt, &mut q, &mut v, |_, qs, vs, out| {
                forward_dynamics(&mut data, qs, vs, &held, out);
            });
        }
        if let Some(e) = plant_error {
            stop = Some((Status::Diverged, t, format!("plant: {e}")));
            break;
        }
        if q.iter().chain(&v).any(|x| !x.is_finite()) {
            stop = Some((Status::Diverged, t + dt, "non-finite joint state".into()));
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
        let _ = sink.flush();
    }

    let switches = aspects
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
            time: s.time,
        })
        .collect();
    let summary = summarise(
        model,
        strategy,
        &record,
        dt,
        stop,
        switches,
        limit_violations,
        first_limit_violation,
    );
    Ok(RunResult { summary, record })
}

#[allow(clippy::too_many_arguments)]
fn summarise(
    model: &Model,
    strategy: Strategy,
    record: &Record,
    dt: f64,
    stop: Option<(Status, f64, String)>,
    aspect_switches: Vec<AspectSwitchSummary>,
    limit_violations: usize,
    first_limit_violation: Option<f64>,
) -> Summary {
    let n = record.joints;
    let steps = record.len();
    let (mut peak, mut peak_k, mut peak_j) = (0.0f64, 0, 0);
    let mut sum_sq = 0.0;
    for k in 0..steps {
        for (j, tau) in record.tau_at(k).iter().enumerate() {
            if tau.abs() > peak {
                (peak, peak_k, peak_j) = (tau.abs(), k, j);
            }
            sum_sq += tau * tau;
        }
    }
    let positive = record.stability_index.iter().filter(|x| **x > 0.0).count();
    let flips = record
        .homogeneous_applied
        .windows(2)
        .filter(|w| w[0] != w[1])
        .count();
    let (status, diverged_at, stop_reason) = match stop {
        None => (Status::Completed, None, None),
        Some((status, t, why)) => (status, Some(t), Some(why)),
    };
    Summary {
        method: strategy.to_string(),
        status,
        peak_torque: peak,
        peak_torque_time: record.time.get(peak_k).copied().unwrap_or(0.0),
        peak_torque_joint: model
            .joints()
            .get(peak_j)
            .map(|j| j.name.clone())
            .unwrap_or_default(),
        rms_torque: if steps > 0 {
            (sum_sq / (steps * n) as f64).sqrt()
        } else {
            0.0
        },
        torque_squared_integral: sum_sq * dt,
        peak_stability_index: record
            .stability_index
            .iter()
            .fold(0.0, |m, x| m.max(x.abs())),
        positive_index_fraction: if steps > 0 {
            positive as f64 / steps as f64
        } else {
            0.0
        },
        branch_flips: flips,
        aspect_switches,
        final_error: record.error_norm.last().copied().unwrap_or(0.0),
        max_error: record.error_norm.iter().fold(0.0, |m, x| m.max(*x)),
        diverged_at,
        stop_reason,
        limit_violations,
        first_limit_violation,
        steps,
        simulated_time: record.time.last().copied().unwrap_or(0.0),
    }
}
