//! Per-step records of a run and the summary computed from them.
//!
//! Three consumers see each step, each as it is computed:
//! - [`RunStats`] folds every step into the summary numbers (peaks, RMS, errors, flips), so the
//!   summary never depends on what was kept in memory;
//! - [`CsvSink`] streams every `record_every`-th step to a CSV writer, so the file is complete
//!   up to the last step whatever happens after it, and a long run needs no memory for it;
//! - [`Record`] keeps every `stride`-th step in flat vectors (stride = joints, task rows or
//!   minors) for the figures; the simulator picks the stride so that a record stays small
//!   ([`crate::prepared::MAX_RECORDED_SAMPLES`]).

use std::io::Write;

use rbd_control::SecondaryCosts;
use rbd_resolve::Strategy;
use serde::Serialize;

use crate::coordinates::Coordinates;
use crate::error::SimError;
use crate::limits::JointLimitPolicy;
pub use crate::limits::LimitCounts;
use crate::time::tidy_time;

/// One step's values, borrowed from the simulator.
pub struct StepValues<'a> {
    /// Time, s.
    pub time: f64,
    /// Joint positions, rad or m.
    pub q: &'a [f64],
    /// Joint velocities.
    pub v: &'a [f64],
    /// Joint torques applied over the step, N·m or N (under `joint_limits: "saturate"` the
    /// clamped torque the plant applies).
    pub tau: &'a [f64],
    /// Tip frame origin, world, m.
    pub tip: [f64; 3],
    /// Task error x_d − x (m or rad per row); in a joint-space run the joint error q_d − q
    /// (rad or m per joint).
    pub error: &'a [f64],
    /// ‖e‖ over the position rows of the task, m (0 in a joint-space run, which has no task).
    pub position_error: f64,
    /// ‖e‖ over the orientation rows of the task, rad (0 when the task has none).
    pub orientation_error: f64,
    /// ‖q_d − q‖ over every joint, rad (m for prismatic joints), in a joint-space run; `None`
    /// in a task run. In a joint-space run the stability index, homogeneous flag, rank and
    /// minors below do not apply (0, false, 0, empty) and nothing reports them.
    pub joint_error: Option<f64>,
    /// θ̇_h·θ̈_h (Eq. 16).
    pub stability_index: f64,
    /// Whether the strategy applied a homogeneous term.
    pub homogeneous_applied: bool,
    /// ‖θ̈‖, rad/s².
    pub acceleration_norm: f64,
    /// Rank of J found.
    pub rank: usize,
    /// Full-row-rank minors δᵢ of the task Jacobian (empty when minors are not tracked).
    pub minors: &'a [f64],
    /// Manipulability √(Σ δᵢ²) (0 when minors are not tracked).
    pub manipulability: f64,
}

/// The steps a run kept in memory, every `stride`-th one, for the figures.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Joints n: the velocity coordinates (the stride of `v` and `tau`).
    pub joints: usize,
    /// Position coordinates (the stride of `q`: `joints` but for a planar joint's 4).
    pub positions: usize,
    /// Task rows m: the stride of `error` (the joints n in a joint-space run, whose error is
    /// one value per joint).
    pub task_rows: usize,
    /// Number of minors (0 when minors are not tracked).
    pub minor_count: usize,
    /// Steps between two kept samples (1: every step).
    pub stride: usize,
    /// Time of each kept step, s.
    pub time: Vec<f64>,
    /// q, stride `positions`.
    pub q: Vec<f64>,
    /// q̇, stride `joints`.
    pub v: Vec<f64>,
    /// τ, stride `joints`.
    pub tau: Vec<f64>,
    /// Tip position, stride 3.
    pub tip: Vec<f64>,
    /// Task error (joint error in a joint-space run), stride `task_rows`.
    pub error: Vec<f64>,
    /// Position error ‖e_lin‖ per kept step, m.
    pub position_error: Vec<f64>,
    /// Orientation error ‖e_ang‖ per kept step, rad.
    pub orientation_error: Vec<f64>,
    /// Joint error ‖q_d − q‖ per kept step, rad (joint-space runs; empty otherwise).
    pub joint_error: Vec<f64>,
    /// θ̇_h·θ̈_h per kept step.
    pub stability_index: Vec<f64>,
    /// Homogeneous term applied, per kept step.
    pub homogeneous_applied: Vec<bool>,
    /// ‖θ̈‖ per kept step.
    pub acceleration_norm: Vec<f64>,
    /// Minors, stride `minor_count`.
    pub minors: Vec<f64>,
    /// Manipulability per kept step.
    pub manipulability: Vec<f64>,
    /// The torque QP of each kept step (`stability-qp`, `tsid-qp`; empty for every other
    /// strategy, whose records, CSVs and figures it leaves as they were).
    pub qp: Vec<QpSample>,
}

/// One control step's torque QP, as the figure's QP panel draws it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QpSample {
    /// Task residual ‖Jθ̈ − r‖, m/s² (rad/s² for orientation rows): zero to rounding when
    /// the task is met exactly, the weighted or relaxed task's shortfall otherwise.
    pub task_residual: f64,
    /// Whether the stability row θ̇_hᵀθ̈ ≤ 0 was active (stability-qp).
    pub stability_active: bool,
    /// Active torque-limit rows (±τ_max).
    pub torque_rows: usize,
    /// Active acceleration-bound rows (position, velocity and viability bounds).
    pub acceleration_rows: usize,
    /// Whether the task was relaxed to a least-squares term (the limits could not allow it).
    pub task_relaxed: bool,
    /// Whether the limits were dropped (they could not hold even without the task).
    pub limits_dropped: bool,
}

impl From<&rbd_control::torque_qp::QpOutcome> for QpSample {
    fn from(outcome: &rbd_control::torque_qp::QpOutcome) -> Self {
        Self {
            task_residual: outcome.task_residual,
            stability_active: outcome.active_stability,
            torque_rows: outcome.active_torque,
            acceleration_rows: outcome.active_acceleration,
            task_relaxed: outcome.task_relaxed,
            limits_dropped: outcome.limits_dropped,
        }
    }
}

impl Record {
    /// An empty record for n joints, m task rows and `minor_count` minors, keeping every
    /// `stride`-th step (`stride` ≥ 1).
    pub fn new(joints: usize, task_rows: usize, minor_count: usize, stride: usize) -> Self {
        Self {
            joints,
            positions: joints,
            task_rows,
            minor_count,
            stride: stride.max(1),
            ..Self::default()
        }
    }

    /// The same record with `positions` position coordinates per step (a robot with planar
    /// joints has more than velocity coordinates).
    pub fn with_positions(mut self, positions: usize) -> Self {
        self.positions = positions;
        self
    }

    /// Steps kept.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether nothing was kept.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// τ of kept step `k`.
    pub fn tau_at(&self, k: usize) -> &[f64] {
        &self.tau[k * self.joints..(k + 1) * self.joints]
    }

    /// q of kept step `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.positions..(k + 1) * self.positions]
    }

    /// Minors of kept step `k`.
    pub fn minors_at(&self, k: usize) -> &[f64] {
        &self.minors[k * self.minor_count..(k + 1) * self.minor_count]
    }

    /// Keeps step number `step` (0-based) if it falls on the stride.
    pub fn offer(&mut self, step: usize, s: &StepValues<'_>) {
        if step.is_multiple_of(self.stride) {
            self.push(s);
        }
    }

    /// Keeps step number `step`'s torque QP if the step falls on the stride (call it beside
    /// [`offer`](Self::offer), for the same steps).
    pub fn offer_qp(&mut self, step: usize, qp: QpSample) {
        if step.is_multiple_of(self.stride) {
            self.qp.push(qp);
        }
    }

    /// Appends one step.
    pub fn push(&mut self, s: &StepValues<'_>) {
        self.time.push(s.time);
        self.q.extend_from_slice(s.q);
        self.v.extend_from_slice(s.v);
        self.tau.extend_from_slice(s.tau);
        self.tip.extend_from_slice(&s.tip);
        self.error.extend_from_slice(s.error);
        self.position_error.push(s.position_error);
        self.orientation_error.push(s.orientation_error);
        if let Some(e) = s.joint_error {
            self.joint_error.push(e);
        }
        self.stability_index.push(s.stability_index);
        self.homogeneous_applied.push(s.homogeneous_applied);
        self.acceleration_norm.push(s.acceleration_norm);
        self.minors.extend_from_slice(s.minors);
        self.manipulability.push(s.manipulability);
    }
}

/// Where a simulation sends its steps as they are computed: every `record_every`-th step of
/// the scenario and the last one ([`crate::Simulation::step`]). [`CsvSink`] writes CSV rows,
/// [`Record`] keeps them in memory; a sink of one's own can do anything else (an error from it
/// ends the run as an error, [`SimError::Sink`]).
pub trait Sink {
    /// Receives one step's values (borrowed: copy what must outlive the call).
    fn record(&mut self, step: &StepValues<'_>) -> Result<(), SimError>;

    /// Called once when the run is over (flush buffered output). Default: nothing.
    fn flush(&mut self) -> Result<(), SimError> {
        Ok(())
    }
}

impl Sink for Record {
    /// Keeps every step it is given (the stride applies to [`Record::offer`] only).
    fn record(&mut self, step: &StepValues<'_>) -> Result<(), SimError> {
        self.push(step);
        Ok(())
    }
}

impl<W: Write> Sink for CsvSink<W> {
    fn record(&mut self, step: &StepValues<'_>) -> Result<(), SimError> {
        Ok(self.write(step)?)
    }

    fn flush(&mut self) -> Result<(), SimError> {
        Ok(CsvSink::flush(self)?)
    }
}

/// Euclidean norm.
pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Streams steps as CSV rows: `t, q_<joint>…, v_<joint>…, tau_<joint>…, tip_x, tip_y, tip_z,
/// e_<row>…, position_error, [orientation_error,] stability_index, homogeneous_applied,
/// acceleration_norm, rank, minor_<columns>…, manipulability` (SI units; columns 1-based in
/// minor names; `orientation_error` only when the task has orientation rows, the minors and
/// `manipulability` only when minors are tracked). A joint-space run has `t, q_…, v_…, tau_…,
/// tip_x, tip_y, tip_z, e_<joint>…, joint_error, acceleration_norm` instead
/// ([`CsvSink::joint_space`]): the joint errors q_d − q and their norm, rad.
pub struct CsvSink<W: Write> {
    writer: csv::Writer<W>,
    layout: Layout,
    row: Vec<String>,
}

impl<W: Write> CsvSink<W> {
    /// Writes the header now. `task_rows` are the row names (`x`, …, `rz`); an `orientation_error`
    /// column is written when one of them is an orientation row (`r…`) or a pointing row
    /// (`point_…`).
    pub fn new(
        out: W,
        joint_names: &[String],
        task_rows: &[String],
        minor_names: &[String],
    ) -> csv::Result<Self> {
        Self::with_layout(out, Layout::task(joint_names, task_rows, minor_names))
    }

    /// [`CsvSink::new`] with the columns of the run's coordinates ([`Layout::task_on`]).
    pub fn on(
        out: W,
        coordinates: &Coordinates,
        task_rows: &[String],
        minor_names: &[String],
    ) -> csv::Result<Self> {
        Self::with_layout(out, Layout::task_on(coordinates, task_rows, minor_names))
    }

    /// The CSV of a joint-space run: writes the header now. Its errors are per joint
    /// (`e_<joint>`, rad or m) and their norm (`joint_error`); there is no task, so no task
    /// error, stability index, homogeneous flag, rank or minors.
    pub fn joint_space(out: W, joint_names: &[String]) -> csv::Result<Self> {
        Self::with_layout(out, Layout::joint_space(joint_names))
    }

    /// The CSV of the columns `layout` names: writes the header now.
    pub fn with_layout(out: W, layout: Layout) -> csv::Result<Self> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(layout.names())?;
        Ok(Self {
            writer,
            row: Vec::with_capacity(layout.names().len()),
            layout,
        })
    }

    /// Writes one step.
    pub fn write(&mut self, s: &StepValues<'_>) -> csv::Result<()> {
        self.row.clear();
        let row = &mut self.row;
        self.layout.cells(s, |cell| {
            row.push(match cell {
                Cell::Number(x) => format!("{x:e}"),
                Cell::Flag(b) => u8::from(b).to_string(),
                Cell::Count(k) => k.to_string(),
            })
        });
        self.writer.write_record(&self.row)
    }

    /// Flushes what was written, and the writer under it.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

/// The columns of a run's steps, as the CSV ([`CsvSink`]) and [`Columns`] name and fill them:
/// `t, q_<joint>…, v_<joint>…, tau_<joint>…, tip_x, tip_y, tip_z, e_<row>…, position_error,
/// [orientation_error,] stability_index, homogeneous_applied, acceleration_norm, rank,
/// minor_<columns>…, manipulability` for a task run, `t, q_…, v_…, tau_…, tip_…, e_<joint>…,
/// joint_error, acceleration_norm` for a joint-space run.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    names: Vec<String>,
    orientation: bool,
    minors: bool,
    joint_space: bool,
}

/// One value of a row: a number, the homogeneous flag (0/1) or the rank.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// A number in SI units.
    Number(f64),
    /// A flag, written 0 or 1.
    Flag(bool),
    /// A count, written as an integer.
    Count(usize),
}

impl Layout {
    /// The columns of a task run; `task_rows` are the row names (`x`, …, `rz`, `point_…`),
    /// `minor_names` the recorded minors (`1-2`, …; none when minors are not tracked).
    pub fn task(joint_names: &[String], task_rows: &[String], minor_names: &[String]) -> Self {
        let orientation = task_rows
            .iter()
            .any(|r| r.starts_with('r') || r.starts_with("point"));
        let mut names = Self::state_names(joint_names);
        names.extend(task_rows.iter().map(|r| format!("e_{r}")));
        names.push("position_error".to_owned());
        if orientation {
            names.push("orientation_error".to_owned());
        }
        names.extend(
            [
                "stability_index",
                "homogeneous_applied",
                "acceleration_norm",
                "rank",
            ]
            .map(String::from),
        );
        names.extend(minor_names.iter().map(|m| format!("minor_{m}")));
        // without minors (not tracked) there is no manipulability from them either
        let minors = !minor_names.is_empty();
        if minors {
            names.push("manipulability".to_owned());
        }
        Self {
            names,
            orientation,
            minors,
            joint_space: false,
        }
    }

    /// [`Layout::task`] on the coordinates of a run's state: `q_<coordinate>…` per position
    /// coordinate and `v_…`, `tau_…` per velocity coordinate (a planar joint `base` gives
    /// `q_base_x, q_base_y, q_base_cos, q_base_sin` and `v_base_x, v_base_y, v_base_theta`;
    /// a robot of one-coordinate joints the columns of [`Layout::task`] on its joint names).
    pub fn task_on(
        coordinates: &Coordinates,
        task_rows: &[String],
        minor_names: &[String],
    ) -> Self {
        let mut layout = Self::task(coordinates.v_names(), task_rows, minor_names);
        layout.rename_state(coordinates);
        layout
    }

    /// [`Layout::joint_space`] on the coordinates of a run's state (see [`Layout::task_on`]).
    pub fn joint_space_on(coordinates: &Coordinates) -> Self {
        let mut layout = Self::joint_space(coordinates.v_names());
        layout.rename_state(coordinates);
        layout
    }

    /// Replaces the state columns (`t`, q, v, τ, tip) by those of `coordinates`.
    fn rename_state(&mut self, coordinates: &Coordinates) {
        let nv = coordinates.nv();
        let mut names = vec!["t".to_owned()];
        names.extend(coordinates.q_names().iter().map(|c| format!("q_{c}")));
        for prefix in ["v", "tau"] {
            names.extend(
                coordinates
                    .v_names()
                    .iter()
                    .map(|c| format!("{prefix}_{c}")),
            );
        }
        names.extend(self.names.drain(..).skip(1 + 3 * nv));
        self.names = names;
    }

    /// The columns of a joint-space run.
    pub fn joint_space(joint_names: &[String]) -> Self {
        let mut names = Self::state_names(joint_names);
        names.extend(joint_names.iter().map(|j| format!("e_{j}")));
        names.extend(["joint_error", "acceleration_norm"].map(String::from));
        Self {
            names,
            orientation: false,
            minors: false,
            joint_space: true,
        }
    }

    /// `t, q_<joint>…, v_<joint>…, tau_<joint>…, tip_x, tip_y, tip_z`.
    fn state_names(joint_names: &[String]) -> Vec<String> {
        let mut names = vec!["t".to_owned()];
        for prefix in ["q", "v", "tau"] {
            names.extend(joint_names.iter().map(|j| format!("{prefix}_{j}")));
        }
        names.extend(["tip_x", "tip_y", "tip_z"].map(String::from));
        names
    }

    /// The column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Calls `cell` with each value of step `s`, in column order (the time tidied,
    /// [`tidy_time`]).
    pub fn cells(&self, s: &StepValues<'_>, mut cell: impl FnMut(Cell)) {
        cell(Cell::Number(tidy_time(s.time)));
        for x in
            s.q.iter()
                .chain(s.v)
                .chain(s.tau)
                .chain(&s.tip)
                .chain(s.error)
        {
            cell(Cell::Number(*x));
        }
        if self.joint_space {
            cell(Cell::Number(s.joint_error.unwrap_or(f64::NAN)));
            cell(Cell::Number(s.acceleration_norm));
            return;
        }
        cell(Cell::Number(s.position_error));
        if self.orientation {
            cell(Cell::Number(s.orientation_error));
        }
        cell(Cell::Number(s.stability_index));
        cell(Cell::Flag(s.homogeneous_applied));
        cell(Cell::Number(s.acceleration_norm));
        cell(Cell::Count(s.rank));
        for x in s.minors {
            cell(Cell::Number(*x));
        }
        if self.minors {
            cell(Cell::Number(s.manipulability));
        }
    }
}

/// The steps a sink received as one column of numbers per [`Layout`] column (the flag as
/// 0/1, the rank as a number): the CSV's content without the text, for numpy or a dataframe.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    layout: Layout,
    values: Vec<Vec<f64>>,
}

impl Columns {
    /// Empty columns of `layout`.
    pub fn new(layout: Layout) -> Self {
        let values = vec![Vec::new(); layout.names().len()];
        Self { layout, values }
    }

    /// The column names, in order.
    pub fn names(&self) -> &[String] {
        self.layout.names()
    }

    /// Each column's values, in the order of [`Self::names`].
    pub fn values(&self) -> &[Vec<f64>] {
        &self.values
    }

    /// The names and the columns.
    pub fn into_parts(self) -> (Vec<String>, Vec<Vec<f64>>) {
        (self.layout.names, self.values)
    }
}

impl Sink for Columns {
    fn record(&mut self, step: &StepValues<'_>) -> Result<(), SimError> {
        let mut column = self.values.iter_mut();
        self.layout.cells(step, |cell| {
            if let Some(column) = column.next() {
                column.push(match cell {
                    Cell::Number(x) => x,
                    Cell::Flag(b) => f64::from(u8::from(b)),
                    Cell::Count(k) => k as f64,
                });
            }
        });
        Ok(())
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Ran its full duration.
    Completed,
    /// Stopped: a non-finite state or torque, or |τ| beyond the threshold.
    Diverged,
    /// Stopped at a joint limit, as the scenario asked.
    LimitReached,
    /// Stopped by the caller before its end ([`crate::Simulation::stop`]).
    Stopped,
}

impl Status {
    /// `completed`, `diverged`, `limit-reached` or `stopped` (the JSON and CSV spelling).
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Diverged => "diverged",
            Status::LimitReached => "limit-reached",
            Status::Stopped => "stopped",
        }
    }
}

/// Why and when a run stopped before its end.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// `Diverged`, `LimitReached` or `Stopped`.
    pub status: Status,
    /// Simulated time of the stop, s.
    pub time: f64,
    /// What happened, naming the joint where one is at fault.
    pub reason: String,
}

/// A sign change of one minor (an aspect switch).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AspectSwitchSummary {
    /// Minor number, 1-based (δ₁, δ₂, …, in the order of the recorded minors).
    pub minor: usize,
    /// Joint columns of the minor, 1-based.
    pub columns: Vec<usize>,
    /// Time of the first sample of the new sign, s.
    pub time: f64,
}

/// The numbers that compare methods. JSON keys are a stable contract; SI units; `null` where
/// a value does not apply.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Strategy with every parameter, as `rbd-sim` accepts it back
    /// (`norm-switching:alpha=20,fallback=weighted`): the run's label in tables and legends.
    pub method: String,
    /// File stem of the run's CSV, SVG and JSON files ([`file_stem`]).
    pub file_stem: String,
    /// `completed`, `diverged` or `limit-reached`.
    pub status: Status,
    /// Largest |τᵢ| over the run, N·m (or N).
    pub peak_torque: f64,
    /// When it happened, s.
    pub peak_torque_time: f64,
    /// At which joint.
    pub peak_torque_joint: String,
    /// Root mean square of τ over all steps and joints, N·m.
    pub rms_torque: f64,
    /// ∫ ‖τ‖² dt, N²·m²·s.
    pub torque_squared_integral: f64,
    /// Total variation of the torque, `Σₖ Σᵢ |τᵢ(k+1) − τᵢ(k)|` over consecutive steps and
    /// joints, N·m: the torque steps an actuator has to follow (a chattering switch adds
    /// twice its jump per on/off cycle; a smooth profile adds its swing).
    pub torque_total_variation: f64,
    /// Largest |θ̇_h·θ̈_h| over the run; `null` in a joint-space run (no task, no homogeneous
    /// term).
    pub peak_stability_index: Option<f64>,
    /// Fraction of steps with θ̇_h·θ̈_h > 0 (the homogeneous term would destabilise); `null` in
    /// a joint-space run.
    pub positive_index_fraction: Option<f64>,
    /// Steps at which the homogeneous term went on or off (chattering of a switching method);
    /// `null` in a joint-space run.
    pub branch_flips: Option<usize>,
    /// Aspect switches; `null` when the minors are not tracked (see `notes`).
    pub aspect_switches: Option<Vec<AspectSwitchSummary>>,
    /// ‖e‖ over the task's position rows at the last step, m; `null` in a joint-space run.
    pub final_position_error: Option<f64>,
    /// Largest ‖e‖ over the position rows, m; `null` in a joint-space run.
    pub max_position_error: Option<f64>,
    /// ‖e‖ over the task's orientation rows at the last step, rad; `null` without such rows.
    pub final_orientation_error: Option<f64>,
    /// Largest ‖e‖ over the orientation rows, rad; `null` without such rows.
    pub max_orientation_error: Option<f64>,
    /// ‖q_d − q‖ over every joint at the last step, rad (m for prismatic joints): the
    /// tracking error of a joint-space run; absent from the JSON in a task run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_joint_error: Option<f64>,
    /// Largest ‖q_d − q‖, rad; absent from the JSON in a task run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_joint_error: Option<f64>,
    /// Time the run stopped early, s.
    pub diverged_at: Option<f64>,
    /// Why it stopped early.
    pub stop_reason: Option<String>,
    /// How joint limits were handled (`ignore`, `report`, `stop`, `saturate`).
    pub joint_limits: JointLimitPolicy,
    /// Steps at which some joint was outside a position, velocity or effort limit.
    pub limit_violations: usize,
    /// The same steps by kind.
    pub limit_violations_by_kind: LimitCounts,
    /// First such step's time, s.
    pub first_limit_violation: Option<f64>,
    /// Steps simulated (controller evaluations), the last one included.
    pub steps: usize,
    /// Simulated time, s.
    pub simulated_time: f64,
    /// What this run could not report and why (e.g. minors not tracked).
    pub notes: Vec<String>,
    /// The secondary objectives' costs (mean over the steps, last step); absent from the JSON
    /// when the scenario has no `secondary` key.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub secondary_costs: Option<SecondarySummary>,
    /// The torque QPs' outcomes (`stability-qp`, `tsid-qp`); absent from the JSON for the
    /// other methods.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_qp: Option<crate::qp_stats::QpSummary>,
}

/// Folds every step of a run into the summary numbers, as the run goes.
#[derive(Clone, Debug)]
pub struct RunStats {
    has_orientation: bool,
    joint_space: bool,
    final_joint_error: f64,
    max_joint_error: f64,
    steps: usize,
    last_time: f64,
    peak_torque: f64,
    peak_torque_time: f64,
    peak_torque_joint: usize,
    sum_sq: f64,
    total_variation: f64,
    last_tau: Vec<f64>,
    torque_values: usize,
    peak_stability_index: f64,
    positive_index: usize,
    flips: usize,
    last_homogeneous: Option<bool>,
    final_position_error: f64,
    max_position_error: f64,
    final_orientation_error: f64,
    max_orientation_error: f64,
}

impl RunStats {
    /// Empty statistics; `has_orientation`: whether the task has orientation rows; `joints`:
    /// the length of τ.
    pub fn new(has_orientation: bool, joints: usize) -> Self {
        Self {
            has_orientation,
            joint_space: false,
            final_joint_error: 0.0,
            max_joint_error: 0.0,
            steps: 0,
            last_time: 0.0,
            peak_torque: 0.0,
            peak_torque_time: 0.0,
            peak_torque_joint: 0,
            sum_sq: 0.0,
            total_variation: 0.0,
            last_tau: vec![0.0; joints],
            torque_values: 0,
            peak_stability_index: 0.0,
            positive_index: 0,
            flips: 0,
            last_homogeneous: None,
            final_position_error: 0.0,
            max_position_error: 0.0,
            final_orientation_error: 0.0,
            max_orientation_error: 0.0,
        }
    }

    /// Empty statistics of a joint-space run on `joints` joints: the tracking error is the
    /// joint error ([`StepValues::joint_error`]); the task's numbers are not reported.
    pub fn joint_space(joints: usize) -> Self {
        Self {
            joint_space: true,
            ..Self::new(false, joints)
        }
    }

    /// Adds one step.
    pub fn add(&mut self, s: &StepValues<'_>) {
        if let Some(e) = s.joint_error {
            self.final_joint_error = e;
            self.max_joint_error = self.max_joint_error.max(e);
        }
        if self.steps > 0 {
            for (now, before) in s.tau.iter().zip(&self.last_tau) {
                self.total_variation += (now - before).abs();
            }
        }
        self.last_tau.copy_from_slice(s.tau);
        self.steps += 1;
        self.last_time = s.time;
        for (j, tau) in s.tau.iter().enumerate() {
            if tau.abs() > self.peak_torque {
                self.peak_torque = tau.abs();
                self.peak_torque_time = s.time;
                self.peak_torque_joint = j;
            }
            self.sum_sq += tau * tau;
        }
        self.torque_values += s.tau.len();
        self.peak_stability_index = self.peak_stability_index.max(s.stability_index.abs());
        self.positive_index += usize::from(s.stability_index > 0.0);
        if self
            .last_homogeneous
            .is_some_and(|h| h != s.homogeneous_applied)
        {
            self.flips += 1;
        }
        self.last_homogeneous = Some(s.homogeneous_applied);
        self.final_position_error = s.position_error;
        self.max_position_error = self.max_position_error.max(s.position_error);
        self.final_orientation_error = s.orientation_error;
        self.max_orientation_error = self.max_orientation_error.max(s.orientation_error);
    }

    /// Steps added so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The summary: `dt` is the step (s), `joint_names` names the peak's joint.
    pub fn finish(self, dt: f64, joint_names: &[String], end: RunEnd) -> Summary {
        let per_step = |count: usize| {
            if self.steps > 0 {
                count as f64 / self.steps as f64
            } else {
                0.0
            }
        };
        let orientation = |x: f64| self.has_orientation.then_some(x);
        // a task run's numbers, `None` in a joint-space run; and the reverse
        let task = |x: f64| (!self.joint_space).then_some(x);
        let joint = |x: f64| self.joint_space.then_some(x);
        let mut notes = end.notes;
        if self.steps == 0 {
            notes.push(
                "the run stopped before its first step: no step was measured, so its peaks, \
                 RMS and errors are 0 only for want of data"
                    .to_owned(),
            );
        }
        let (status, diverged_at, stop_reason) = match end.stop {
            None => (Status::Completed, None, None),
            Some(stop) => (stop.status, Some(tidy_time(stop.time)), Some(stop.reason)),
        };
        Summary {
            method: end.method,
            file_stem: end.file_stem,
            status,
            peak_torque: self.peak_torque,
            peak_torque_time: tidy_time(self.peak_torque_time),
            peak_torque_joint: joint_names
                .get(self.peak_torque_joint)
                .cloned()
                .unwrap_or_default(),
            rms_torque: if self.torque_values > 0 {
                (self.sum_sq / self.torque_values as f64).sqrt()
            } else {
                0.0
            },
            torque_squared_integral: self.sum_sq * dt,
            torque_total_variation: self.total_variation,
            peak_stability_index: task(self.peak_stability_index),
            positive_index_fraction: task(per_step(self.positive_index)),
            branch_flips: (!self.joint_space).then_some(self.flips),
            aspect_switches: end.aspect_switches,
            final_position_error: task(self.final_position_error),
            max_position_error: task(self.max_position_error),
            final_orientation_error: orientation(self.final_orientation_error),
            max_orientation_error: orientation(self.max_orientation_error),
            final_joint_error: joint(self.final_joint_error),
            max_joint_error: joint(self.max_joint_error),
            diverged_at,
            stop_reason,
            joint_limits: end.joint_limits,
            limit_violations: end.limit_violations,
            limit_violations_by_kind: end.limits_by_kind,
            first_limit_violation: end.first_limit_violation.map(tidy_time),
            steps: self.steps,
            simulated_time: tidy_time(self.last_time),
            notes,
            secondary_costs: None,
            torque_qp: None,
        }
    }
}

/// What the simulation loop knows at its end, beyond the per-step numbers.
#[derive(Clone, Debug)]
pub struct RunEnd {
    /// The run's label ([`Summary::method`]).
    pub method: String,
    /// The run's file stem ([`Summary::file_stem`]).
    pub file_stem: String,
    /// Why the run stopped early, if it did.
    pub stop: Option<Stop>,
    /// Aspect switches, `None` when minors are not tracked.
    pub aspect_switches: Option<Vec<AspectSwitchSummary>>,
    /// The joint-limit policy of the run.
    pub joint_limits: JointLimitPolicy,
    /// Steps with any limit violation.
    pub limit_violations: usize,
    /// Steps with a violation, by kind.
    pub limits_by_kind: LimitCounts,
    /// Time of the first violation, s.
    pub first_limit_violation: Option<f64>,
    /// Notes for the summary.
    pub notes: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_lose_their_float_noise() {
        assert_eq!(tidy_time(206.0 * 0.002), 0.412);
        assert_eq!(tidy_time(1400.0 * 0.002), 2.8);
        assert_eq!(tidy_time(0.0), 0.0);
        assert_eq!(tidy_time(1e-9 * 3.0), 3e-9);
    }

    #[test]
    fn status_names_match_their_json() {
        for s in [Status::Completed, Status::Diverged, Status::LimitReached] {
            assert_eq!(
                serde_json::to_value(s).unwrap(),
                serde_json::Value::from(s.as_str())
            );
        }
    }
}

/// Mean of each cost over the control steps of a run (the summary's `secondary_costs`).
#[derive(Clone, Debug, Default)]
pub struct SecondaryStats {
    sums: [f64; 3],
    last: SecondaryCosts,
    steps: usize,
}

/// What a run reports of its objectives: each cost's mean over the control steps and its value
/// at the last step (`null` for an objective not asked).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SecondarySummary {
    /// Means over the steps.
    pub mean: SecondaryCosts,
    /// At the last step.
    pub last: SecondaryCosts,
}

impl SecondaryStats {
    /// Adds one step's costs.
    pub fn add(&mut self, c: SecondaryCosts) {
        for (s, x) in self
            .sums
            .iter_mut()
            .zip([c.joint_limits, c.posture, c.manipulability])
        {
            *s += x.unwrap_or(0.0);
        }
        self.last = c;
        self.steps += 1;
    }

    /// The summary of the steps added.
    pub fn finish(&self) -> SecondarySummary {
        let mean = |s: f64, present: Option<f64>| present.map(|_| s / self.steps.max(1) as f64);
        SecondarySummary {
            mean: SecondaryCosts {
                joint_limits: mean(self.sums[0], self.last.joint_limits),
                posture: mean(self.sums[1], self.last.posture),
                manipulability: mean(self.sums[2], self.last.manipulability),
            },
            last: self.last,
        }
    }
}

/// The file stem of a run's CSV, SVG and JSON files: the method as [`Strategy`]'s `Display`
/// writes it (every parameter, so that two parameter sets never share a file), with `:` and
/// `,` replaced by `_`: `minimum-norm`, `damped-torque_beta=0.1`,
/// `norm-switching_alpha=20_fallback=weighted`.
pub fn file_stem(strategy: Strategy) -> String {
    strategy.to_string().replace([':', ','], "_")
}
