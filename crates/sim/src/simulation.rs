//! A closed-loop run one can step: the controller computes τ from the state the sensors read,
//! the limits are checked, the step goes to the statistics, the in-memory record and a
//! [`Sink`], and the plant integrates ABA forward dynamics with RK4 over the control period.
//!
//! ```text
//! let mut sim = Simulation::new(&prepared, strategy)?;
//! while sim.step(Some(&mut csv))? {          // one control period
//!     if sim.q()[0] > 1.0 { sim.stop("joint 1 past 1 rad"); }
//! }
//! let result = sim.finish();                 // summary and record
//! ```
//!
//! By default the torque is computed once per control period and held over it (zero-order
//! hold, as a digital controller applies it); `controller_in_rk4_stages` re-evaluates the
//! controller at every RK4 stage instead (a continuous-time controller). A run that produces a
//! non-finite state or torque, or a torque beyond the scenario's threshold, stops with status
//! `diverged`: a result, not an error. Minors and aspects are diagnostics: where they cannot be
//! computed (see [`Prepared::minors_note`]) the run goes on without them and the summary says
//! so. Every buffer is sized by the constructor.

use nalgebra::Vector3;
use rbd_control::{Controller, ResolvedAcceleration, SecondaryObjectives, Trajectory};
use rbd_core::{Data, Force, Model, forward_kinematics, frame_placement};
use rbd_jacobian::{AspectTracker, FullRowRankMinors};
use rbd_resolve::Strategy;

use crate::error::{SetupError, SimError};
use crate::limits::{JointLimitPolicy, LimitLog};
use crate::noise::SensorNoise;
use crate::plant::{ExternalWrench, Plant, external_forces_at};
use crate::prepared::{ASPECT_TOLERANCE, JOINT_COMPUTED_TORQUE, MAX_RECORDED_SAMPLES, Prepared};
use crate::qp_limits::torque_qp_limits_on;
use crate::qp_stats::QpStats;
use crate::recorder::{
    AspectSwitchSummary, Record, RunEnd, RunStats, SecondaryStats, Sink, Status, StepValues, Stop,
    Summary, file_stem, norm,
};
use crate::rk4::Rk4;
use crate::time::tidy_time;

/// A finished run: its summary and the steps kept for the figures.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The comparison numbers, over every step.
    pub summary: Summary,
    /// Every `record.stride`-th step.
    pub record: Record,
}

/// The prepared scenario a [`Simulation`] runs: borrowed, or shared (so that a simulation can
/// live on its own, as the Python `rbd.Simulation` does). Cloning it copies the reference.
#[derive(Clone)]
pub enum PreparedRef<'p> {
    /// Borrowed for the simulation's life.
    Borrowed(&'p Prepared),
    /// Shared ownership.
    Shared(std::rc::Rc<Prepared>),
}

impl std::ops::Deref for PreparedRef<'_> {
    type Target = Prepared;

    fn deref(&self) -> &Prepared {
        match self {
            PreparedRef::Borrowed(p) => p,
            PreparedRef::Shared(p) => p,
        }
    }
}

impl<'p> From<&'p Prepared> for PreparedRef<'p> {
    fn from(prepared: &'p Prepared) -> Self {
        PreparedRef::Borrowed(prepared)
    }
}

impl From<std::rc::Rc<Prepared>> for PreparedRef<'_> {
    fn from(prepared: std::rc::Rc<Prepared>) -> Self {
        PreparedRef::Shared(prepared)
    }
}

/// A run of a prepared scenario, advanced one control period at a time by [`Self::step`].
pub struct Simulation<'p> {
    prepared: PreparedRef<'p>,
    controller: Box<dyn Controller + 'p>,
    /// Whether the controller is a task controller (else every joint tracks a joint path).
    task_space: bool,
    label: String,
    file_stem: String,
    data: Data,
    /// Which task rows are orientation rows (their error is in rad).
    angular: Vec<bool>,
    tip_frame: usize,
    minors: Option<FullRowRankMinors>,
    aspects: AspectTracker,
    keep_record: bool,
    record: Record,
    stats: RunStats,
    secondary_stats: SecondaryStats,
    qp_stats: QpStats,
    /// Notes of this run beyond the prepared scenario's (the summary's `notes`).
    notes: Vec<String>,
    /// Whether the scenario's secondary objectives were left out (a torque QP).
    secondary_ignored: bool,
    limits: LimitLog,
    rk4: Rk4,
    /// The mimic reduction of a `"mimic": true` run (its full configuration for the tip's
    /// kinematics); the state is then the reduced one, integrated on a vector space.
    mimic: Option<rbd_core::MimicReduction>,
    plant: Plant,
    noise: Option<SensorNoise>,
    q_measured: Vec<f64>,
    v_measured: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    /// The torque applied over the last control period (as the plant applied it).
    held: Vec<f64>,
    /// The known external forces at the state the controller reads (joint frames).
    known_fext: Vec<Force>,
    /// The control step evaluated next.
    k: usize,
    stop: Option<Stop>,
    finished: bool,
}

impl<'p> Simulation<'p> {
    /// A run of a task scenario with `strategy` (the scenario's task, gains, start pose and
    /// secondary objectives). A joint-space scenario is refused.
    pub fn new(prepared: impl Into<PreparedRef<'p>>, strategy: Strategy) -> Result<Self, SimError> {
        let prepared = prepared.into();
        let scenario = &prepared.scenario;
        if scenario.is_joint_space() {
            return Err(SimError::Setup {
                file: scenario.name.clone(),
                source: SetupError::JointSpaceMethod,
            });
        }
        let model = &prepared.model;
        let m = scenario.task_dim();
        let task = scenario.build_task(model)?;
        let kp: Vec<f64> = (0..m).map(|k| scenario.kp.row(k)).collect();
        let kv: Vec<f64> = (0..m).map(|k| scenario.kv.row(k)).collect();
        // the torque QPs keep the limits by constraints; the scenario's secondary objectives
        // (a limit barrier, a posture, manipulability) are not theirs (the run's notes say so)
        let secondary = match &scenario.secondary {
            Some(_) if strategy.is_torque_qp() => None,
            Some(spec) => Some(
                SecondaryObjectives::new(model, &task, spec, &prepared.q0).map_err(|source| {
                    SimError::Secondary {
                        file: prepared.scenario.name.clone(),
                        source,
                    }
                })?,
            ),
            None => None,
        };
        let ignores_secondary = strategy.is_torque_qp() && scenario.secondary.is_some();
        let tip_frame = task.frame();
        let mut controller =
            ResolvedAcceleration::new(model, task, strategy, kp, kv, prepared.start_pose);
        if let Some(reduction) = &prepared.mimic {
            controller = controller.with_mimic(model, reduction.clone());
        }
        controller.set_secondary(secondary);
        if strategy.is_torque_qp() {
            let max_deceleration = scenario
                .max_deceleration
                .as_ref()
                .map(|d| d.values(prepared.coordinates.nv(), "max_deceleration"))
                .transpose()
                .map_err(|source| setup(&prepared, SetupError::Scenario(source)))?;
            let limits = torque_qp_limits_on(
                model,
                prepared.mimic.as_ref(),
                &prepared.q0,
                &prepared.v0,
                max_deceleration.as_deref(),
                strategy,
            )
            .map_err(|source| setup(&prepared, source))?;
            let period = scenario.control_period();
            controller = controller.with_torque_qp(limits, period, &prepared.q0);
        }
        let mut simulation = Self::with_controller_in(
            prepared,
            Box::new(controller),
            &strategy.to_string(),
            &file_stem(strategy),
            tip_frame,
        )?;
        if ignores_secondary {
            simulation.secondary_ignored = true;
            simulation.notes.push(
                "secondary: not applied; a torque QP keeps the joint limits as constraints"
                    .to_owned(),
            );
        }
        Ok(simulation)
    }

    /// A run of a joint-space scenario ([`crate::Scenario::is_joint_space`]): every joint
    /// tracks the joint path by [`rbd_control::JointComputedTorque`], labelled
    /// [`JOINT_COMPUTED_TORQUE`]. A task scenario is refused.
    pub fn joint_space(prepared: impl Into<PreparedRef<'p>>) -> Result<Self, SimError> {
        let prepared = prepared.into();
        let scenario = &prepared.scenario;
        if !scenario.is_joint_space() {
            return Err(SimError::Setup {
                file: scenario.name.clone(),
                source: SetupError::NotJointSpace,
            });
        }
        let tip_frame = prepared
            .model
            .frame_index(&scenario.tip_frame)
            .ok_or_else(|| {
                setup(
                    &prepared,
                    SetupError::NoFrame {
                        frame: scenario.tip_frame.clone(),
                    },
                )
            })?;
        let controller = prepared
            .joint_controller()
            .map_err(|e| setup(&prepared, SetupError::JointGoals(e)))?;
        Self::with_controller_in(
            prepared,
            Box::new(controller),
            JOINT_COMPUTED_TORQUE,
            JOINT_COMPUTED_TORQUE,
            tip_frame,
        )
    }

    /// A run of `prepared` with a controller of one's own, labelled `label` (the summary's
    /// `method`) and `file_stem`; `tip_frame` is the frame whose path is recorded. The
    /// controller must drive the scenario's kind of trajectory: one coordinate per position row
    /// of the task for a task scenario (its error one value per task row), one per joint for
    /// a joint-space one (its error one value per joint).
    pub fn with_controller(
        prepared: impl Into<PreparedRef<'p>>,
        controller: Box<dyn Controller + 'p>,
        label: &str,
        file_stem: &str,
        tip_frame: usize,
    ) -> Result<Self, SimError> {
        Self::with_controller_in(prepared.into(), controller, label, file_stem, tip_frame)
    }

    fn with_controller_in(
        prepared: PreparedRef<'p>,
        mut controller: Box<dyn Controller + 'p>,
        label: &str,
        file_stem: &str,
        tip_frame: usize,
    ) -> Result<Self, SimError> {
        let model = &prepared.model;
        let scenario = &prepared.scenario;
        // a known external force needs a controller that compensates it
        if !prepared.known_wrenches.is_empty() && !controller.set_external_forces(None) {
            return Err(setup(&prepared, SetupError::ForcesNotTaken));
        }
        let mut plant = Plant::new(prepared.plant_model.clone(), prepared.friction.clone());
        if let Some(reduction) = &prepared.plant_mimic {
            plant = plant.with_mimic(reduction.clone());
        }
        plant.set_external_forces(prepared.plant_wrenches.clone());
        let task_space = !scenario.is_joint_space();
        let coordinates = &prepared.coordinates;
        let (m, n) = (scenario.task_dim(), coordinates.nv());
        let angular: Vec<bool> = (0..m).map(|k| scenario.row_is_orientation(k)).collect();
        let minors = prepared.minors();
        let minor_count = minors.as_ref().map_or(0, FullRowRankMinors::len);
        let aspects = AspectTracker::new(minor_count, ASPECT_TOLERANCE)?;
        let steps = prepared.steps;
        let record_stride = (steps + 1).div_ceil(MAX_RECORDED_SAMPLES).max(1);
        let error_rows = if task_space { m } else { n };
        let stats = if task_space {
            RunStats::new(angular.contains(&true), n)
        } else {
            RunStats::joint_space(n)
        };
        Ok(Self {
            prepared: prepared.clone(),
            controller,
            task_space,
            label: label.to_owned(),
            file_stem: file_stem.to_owned(),
            data: Data::new(model),
            angular,
            tip_frame,
            minors,
            aspects,
            keep_record: true,
            record: Record::new(n, error_rows, minor_count, record_stride)
                .with_positions(coordinates.nq()),
            stats,
            secondary_stats: SecondaryStats::default(),
            qp_stats: QpStats::default(),
            notes: Vec::new(),
            secondary_ignored: false,
            limits: LimitLog::default(),
            rk4: match &prepared.mimic {
                Some(_) => Rk4::new(n),
                None => Rk4::for_model(model),
            },
            mimic: prepared.mimic.clone(),
            plant,
            noise: scenario.plant.sensor_noise.map(SensorNoise::new),
            q_measured: vec![0.0; coordinates.nq()],
            v_measured: vec![0.0; n],
            q: prepared.q0.clone(),
            v: prepared.v0.clone(),
            held: vec![0.0; n],
            known_fext: vec![Force::ZERO; model.joints().len()],
            k: 0,
            stop: None,
            finished: false,
        })
    }

    /// Whether the steps go to the in-memory record of [`Self::finish`] (default `true`);
    /// without it the record is empty and the tip position, which only records read, is not
    /// computed unless a sink is given.
    pub fn keep_record(&mut self, keep: bool) {
        self.keep_record = keep;
    }

    /// Control steps of the whole run: step k evaluates the controller at t = k · dt, for
    /// k = 0 ..= `steps()` (the last one is recorded, not integrated).
    pub fn steps(&self) -> usize {
        self.prepared.steps
    }

    /// The control step [`Self::step`] evaluates next.
    pub fn step_index(&self) -> usize {
        self.k
    }

    /// Time of the state [`Self::q`], [`Self::v`], s.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.prepared.scenario.control_period()
    }

    /// Joint positions of the simulated arm now (true, not as the sensors read them), one per
    /// position coordinate of [`Prepared::coordinates`] (a planar joint's 4; the independent
    /// joints' with `"mimic": true`).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Joint velocities of the simulated arm now, one per velocity coordinate of
    /// [`Prepared::coordinates`].
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// The torque applied over the last control period (N·m or N; clamped under
    /// `joint_limits: "saturate"`); zeros before the first step.
    pub fn tau(&self) -> &[f64] {
        &self.held
    }

    /// The controller, for its own diagnostics.
    pub fn controller(&self) -> &dyn Controller {
        self.controller.as_ref()
    }

    /// Whether the run has ended (its last step, a stop, or [`Self::stop`]).
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Why the run stopped early, if it did.
    pub fn stopped(&self) -> Option<&Stop> {
        self.stop.as_ref()
    }

    /// Ends the run now, before its duration, with status `stopped` and `reason`; the next
    /// [`Self::step`] does nothing. A finished run is left as it ended.
    pub fn stop(&mut self, reason: &str) {
        if !self.finished {
            self.stop = Some(Stop {
                status: Status::Stopped,
                time: self.time(),
                reason: reason.to_owned(),
            });
            self.finished = true;
        }
    }

    /// One control period: τ from the measured state at [`Self::time`], the limits, the
    /// records (to `sink` every `record_every`-th step and the last), and, unless this was the
    /// last step or the run stopped, the plant's RK4 steps to the next control instant.
    /// Returns whether the run goes on. Errors: the minors could not be computed, or `sink`
    /// failed.
    pub fn step(&mut self, sink: Option<&mut dyn Sink>) -> Result<bool, SimError> {
        if self.finished {
            return Ok(false);
        }
        let prepared = self.prepared.clone();
        let (model, scenario) = (&prepared.model, &prepared.scenario);
        let trajectory: &dyn Trajectory = prepared.trajectory.as_ref();
        let (k, steps) = (self.k, prepared.steps);
        let dt = scenario.control_period();
        let t = k as f64 * dt;
        let policy = scenario.joint_limits;
        let coordinates = &prepared.coordinates;
        let joint_name = |j: usize| coordinates.v_names()[j].as_str();

        // controller: τ for this step, from the state as the sensors read it
        let (q_read, v_read) = match self.noise.as_mut() {
            Some(noise) => {
                noise.measure(&self.q, &self.v, &mut self.q_measured, &mut self.v_measured);
                (&self.q_measured[..], &self.v_measured[..])
            }
            None => (&self.q[..], &self.v[..]),
        };
        tell_known_forces(
            model,
            &mut self.data,
            self.controller.as_mut(),
            &prepared.known_wrenches,
            t,
            q_read,
            &mut self.known_fext,
        );
        match self
            .controller
            .torque(model, &mut self.data, trajectory, t, q_read, v_read)
        {
            Ok(tau) => self.held.copy_from_slice(tau),
            Err(e) => return Ok(self.end(t, Status::Diverged, format!("controller failed: {e}"))),
        }
        if let Some(i) = self.held.iter().position(|x| !x.is_finite()) {
            let reason = format!("non-finite torque at joint {}", joint_name(i));
            return Ok(self.end(t, Status::Diverged, reason));
        }
        if let Some(i) = self
            .held
            .iter()
            .position(|x| x.abs() > scenario.divergence_torque)
        {
            let reason = format!(
                "|τ| = {:.3e} at joint {} exceeds {:e}",
                self.held[i].abs(),
                joint_name(i),
                scenario.divergence_torque
            );
            return Ok(self.end(t, Status::Diverged, reason));
        }

        // joint limits: positions, speeds and the commanded effort (clamped under `saturate`)
        let outside = self.limits.check(
            coordinates,
            policy,
            &mut self.plant,
            t,
            &self.q,
            &self.v,
            &mut self.held,
        );

        // recorder: this step's state, torque and diagnostics; a joint-space run has no task,
        // so no index, branch, rank or minors (StepValues::joint_error)
        let controller = self.controller.as_ref();
        if let Some(costs) = controller.secondary_costs() {
            self.secondary_stats.add(costs);
        }
        let qp_outcome = controller.torque_qp_outcome();
        if let Some(outcome) = &qp_outcome {
            self.qp_stats.add(outcome);
        }
        let (stability_index, homogeneous_applied, acceleration_norm, rank, joint_error) =
            match controller.diagnostics() {
                Some(diag) if self.task_space => (
                    diag.stability_index,
                    diag.homogeneous_applied,
                    diag.acceleration_norm,
                    diag.rank,
                    None,
                ),
                _ if self.task_space => (0.0, false, norm(controller.acceleration()), 0, None),
                _ => (
                    0.0,
                    false,
                    norm(controller.acceleration()),
                    0,
                    Some(norm(controller.error())),
                ),
            };
        // ‖e‖ of the position rows (m) and of the orientation rows (rad), never added together
        let (mut position_sq, mut orientation_sq) = (0.0, 0.0);
        for (e, is_angular) in controller.error().iter().zip(&self.angular) {
            if *is_angular {
                orientation_sq += e * e;
            } else {
                position_sq += e * e;
            }
        }
        let (minor_values, manipulability) =
            match (self.minors.as_mut(), controller.task_jacobian()) {
                (Some(minors), Some(jacobian)) => {
                    let deltas = minors.compute(jacobian)?;
                    self.aspects.record(t, deltas)?;
                    (minors.values(), minors.manipulability())
                }
                _ => (&[][..], 0.0),
            };
        // the tip position is for the record and the sinks only, not the summary
        let tip = if self.keep_record || sink.is_some() {
            // the task controller leaves the kinematics of the measured state in `data`; the
            // joint controller's RNEA no frame placements
            if self.noise.is_some() || !self.task_space {
                // the controller's kinematics are those of the measured state; record the
                // true tip (of the full configuration of a reduced state)
                let q = match self.mimic.as_mut() {
                    Some(mimic) => mimic.load_state(&self.q, None).0,
                    None => &self.q[..],
                };
                forward_kinematics(model, &mut self.data, q);
            }
            frame_placement(model, &self.data, self.tip_frame).translation
        } else {
            Vector3::zeros()
        };
        let values = StepValues {
            time: t,
            q: &self.q,
            v: &self.v,
            tau: &self.held,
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
        self.stats.add(&values);
        if self.keep_record {
            self.record.offer(k, &values);
            // QP runs only: every other record stays as it was
            if let Some(outcome) = &qp_outcome {
                self.record.offer_qp(k, outcome.into());
            }
        }
        let every = usize::try_from(scenario.record_every).unwrap_or(usize::MAX);
        if let Some(sink) = sink
            && (k.is_multiple_of(every) || k == steps)
        {
            sink.record(&values)?;
        }
        if policy == JointLimitPolicy::Stop
            && let Some((j, kind)) = outside
        {
            // a planar joint's coordinate has no position of its own
            let q = coordinates
                .position_of(j)
                .map_or_else(|| "–".to_owned(), |i| self.q[i].to_string());
            let reason = format!(
                "joint '{}' left its {kind} limit (q = {q}, q̇ = {}, τ = {})",
                joint_name(j),
                self.v[j],
                self.held[j]
            );
            return Ok(self.end(t, Status::LimitReached, reason));
        }
        if k == steps {
            self.finished = true;
            return Ok(false);
        }
        self.integrate(t, dt);
        Ok(!self.finished)
    }

    /// The plant's RK4 steps over the control period from `t` (a singular stage or a
    /// non-finite state stops the run).
    fn integrate(&mut self, t: f64, dt: f64) {
        let prepared = self.prepared.clone();
        let (model, scenario) = (&prepared.model, &prepared.scenario);
        let trajectory: &dyn Trajectory = prepared.trajectory.as_ref();
        let policy = scenario.joint_limits;
        let (substeps, h) = (prepared.substeps, scenario.step);
        let (controller, data, held) = (&mut self.controller, &mut self.data, &mut self.held);
        let known_fext = &mut self.known_fext;
        let plant = &mut self.plant;
        // the reduced state of mimic joints lives on a vector space
        let space = self.mimic.is_none().then_some(model);
        let mut stage_failure = None;
        let mut plant_error = None;
        let mut forward_dynamics =
            |plant: &mut Plant, ts: f64, qs: &[f64], vs: &[f64], tau: &[f64], out: &mut [f64]| {
                if let Err(e) = plant.acceleration_at(ts, qs, vs, tau, out) {
                    out.fill(f64::NAN);
                    plant_error.get_or_insert(e);
                }
            };
        if scenario.controller_in_rk4_stages {
            self.rk4
                .step_in(space, t, dt, &mut self.q, &mut self.v, |ts, qs, vs, out| {
                    // the first stage is the step's own state, whose torque is already held
                    if ts != t {
                        let wrenches = &prepared.known_wrenches;
                        let law = controller.as_mut();
                        tell_known_forces(model, data, law, wrenches, ts, qs, known_fext);
                        match controller.torque(model, data, trajectory, ts, qs, vs) {
                            Ok(tau) => held.copy_from_slice(tau),
                            Err(e) => {
                                // the state goes non-finite below; keep the cause for the stop
                                held.fill(f64::NAN);
                                stage_failure.get_or_insert_with(|| format!("{e} (at t = {ts} s)"));
                            }
                        }
                        if policy == JointLimitPolicy::Saturate {
                            plant.saturate(held);
                        }
                    }
                    forward_dynamics(plant, ts, qs, vs, held, out);
                });
        } else {
            for sub in 0..substeps {
                let ts = if sub == 0 { t } else { t + sub as f64 * h };
                self.rk4.step_in(
                    space,
                    ts,
                    h,
                    &mut self.q,
                    &mut self.v,
                    |stage, qs, vs, out| {
                        forward_dynamics(plant, stage, qs, vs, held, out);
                    },
                );
            }
        }
        let failure = match (stage_failure, plant_error) {
            (Some(e), _) => Some(format!("controller failed in an RK4 stage: {e}")),
            (None, Some(e)) => Some(format!("plant: {e}")),
            (None, None) => None,
        };
        if let Some(reason) = failure {
            self.end(t, Status::Diverged, reason);
        } else if self.q.iter().chain(&self.v).any(|x| !x.is_finite()) {
            self.end(t + dt, Status::Diverged, "non-finite joint state".into());
        } else {
            self.k += 1;
        }
    }

    /// Ends the run at `time` with `status`; returns `false` (the run does not go on).
    fn end(&mut self, time: f64, status: Status, reason: String) -> bool {
        self.stop = Some(Stop {
            status,
            time,
            reason,
        });
        self.finished = true;
        false
    }

    /// The summary over every step taken and the in-memory record. A run not yet finished is
    /// summarised as it stands (its status `completed` unless it was stopped).
    pub fn finish(self) -> RunResult {
        let prepared = self.prepared.clone();
        let aspect_switches = self.minors.as_ref().map(|minors| {
            self.aspects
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
        let joint_names = prepared.coordinates.v_names().to_vec();
        let end = RunEnd {
            method: self.label,
            file_stem: self.file_stem,
            stop: self.stop,
            aspect_switches,
            joint_limits: prepared.scenario.joint_limits,
            limit_violations: self.limits.any,
            limits_by_kind: self.limits.by_kind,
            first_limit_violation: self.limits.first,
            notes: prepared
                .minors_note
                .iter()
                .cloned()
                .chain(self.notes.iter().cloned())
                .collect(),
        };
        let dt = prepared.scenario.control_period();
        let mut summary = self.stats.finish(dt, &joint_names, end);
        if prepared.scenario.secondary.is_some() && !self.secondary_ignored {
            summary.secondary_costs = Some(self.secondary_stats.finish());
        }
        summary.torque_qp = self.qp_stats.finish();
        RunResult {
            summary,
            record: self.record,
        }
    }
}

fn setup(prepared: &Prepared, source: SetupError) -> SimError {
    SimError::Setup {
        file: prepared.scenario.name.clone(),
        source,
    }
}

/// Tells `controller` the known external forces at time `t` and the state it reads (`q`):
/// `wrenches` (the scenario's `known` ones) turned into joint-frame forces in `fext` (after
/// forward kinematics into `data`), or none when none acts. Does nothing without known
/// wrenches; allocates nothing.
fn tell_known_forces(
    model: &Model,
    data: &mut Data,
    controller: &mut dyn Controller,
    wrenches: &[ExternalWrench],
    t: f64,
    q: &[f64],
    fext: &mut [Force],
) {
    if wrenches.is_empty() {
        return;
    }
    let active = external_forces_at(model, data, wrenches, t, q, fext);
    controller.set_external_forces(active.then_some(&*fext));
}
