//! Per-step records of a run and the summary computed from them.
//!
//! The recorder keeps every step in flat vectors (stride = joints, task rows or minors) for the
//! figures, and can stream the same rows to a CSV writer as the run goes, so the file is
//! complete up to the last step whatever happens after it.

use std::io::Write;

use serde::Serialize;

/// One step's values, borrowed from the simulator.
pub struct StepValues<'a> {
    /// Time, s.
    pub time: f64,
    /// Joint positions, rad or m.
    pub q: &'a [f64],
    /// Joint velocities.
    pub v: &'a [f64],
    /// Joint torques applied over the step, N·m or N.
    pub tau: &'a [f64],
    /// Tip frame origin, world, m.
    pub tip: [f64; 3],
    /// Task error x_d − x (m or rad per row).
    pub error: &'a [f64],
    /// θ̇_h·θ̈_h (Eq. 16).
    pub stability_index: f64,
    /// Whether the strategy applied a homogeneous term.
    pub homogeneous_applied: bool,
    /// ‖θ̈‖, rad/s².
    pub acceleration_norm: f64,
    /// Rank of J found.
    pub rank: usize,
    /// Full-row-rank minors δᵢ of the task Jacobian.
    pub minors: &'a [f64],
    /// Manipulability √(Σ δᵢ²).
    pub manipulability: f64,
}

/// Everything recorded along a run, step by step.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Joints n.
    pub joints: usize,
    /// Task rows m.
    pub task_rows: usize,
    /// Number of minors.
    pub minor_count: usize,
    /// Time of each step, s.
    pub time: Vec<f64>,
    /// q, stride `joints`.
    pub q: Vec<f64>,
    /// q̇, stride `joints`.
    pub v: Vec<f64>,
    /// τ, stride `joints`.
    pub tau: Vec<f64>,
    /// Tip position, stride 3.
    pub tip: Vec<f64>,
    /// Task error, stride `task_rows`.
    pub error: Vec<f64>,
    /// ‖x_d − x‖ per step.
    pub error_norm: Vec<f64>,
    /// θ̇_h·θ̈_h per step.
    pub stability_index: Vec<f64>,
    /// Homogeneous term applied, per step.
    pub homogeneous_applied: Vec<bool>,
    /// ‖θ̈‖ per step.
    pub acceleration_norm: Vec<f64>,
    /// Minors, stride `minor_count`.
    pub minors: Vec<f64>,
    /// Manipulability per step.
    pub manipulability: Vec<f64>,
}

impl Record {
    /// An empty record for n joints, m task rows and `minor_count` minors.
    pub fn new(joints: usize, task_rows: usize, minor_count: usize) -> Self {
        Self {
            joints,
            task_rows,
            minor_count,
            ..Self::default()
        }
    }

    /// Steps recorded.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// τ of step `k`.
    pub fn tau_at(&self, k: usize) -> &[f64] {
        &self.tau[k * self.joints..(k + 1) * self.joints]
    }

    /// q of step `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.joints..(k + 1) * self.joints]
    }

    /// Minors of step `k`.
    pub fn minors_at(&self, k: usize) -> &[f64] {
        &self.minors[k * self.minor_count..(k + 1) * self.minor_count]
    }

    /// Appends one step.
    pub fn push(&mut self, s: &StepValues<'_>) {
        self.time.push(s.time);
        self.q.extend_from_slice(s.q);
        self.v.extend_from_slice(s.v);
        self.tau.extend_from_slice(s.tau);
        self.tip.extend_from_slice(&s.tip);
        self.error.extend_from_slice(s.error);
        self.error_norm.push(norm(s.error));
        self.stability_index.push(s.stability_index);
        self.homogeneous_applied.push(s.homogeneous_applied);
        self.acceleration_norm.push(s.acceleration_norm);
        self.minors.extend_from_slice(s.minors);
        self.manipulability.push(s.manipulability);
    }
}

/// Euclidean norm.
pub fn norm(x: &[f64]) -> f64 {
    x.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Streams steps as CSV rows: `t, q_<joint>…, v_<joint>…, tau_<joint>…, tip_x, tip_y, tip_z,
/// e_<row>…, error_norm, stability_index, homogeneous_applied, acceleration_norm, rank,
/// minor_<columns>…, manipulability` (SI units; columns 1-based in minor names).
pub struct CsvSink<W: Write> {
    writer: csv::Writer<W>,
    row: Vec<String>,
}

impl<W: Write> CsvSink<W> {
    /// Writes the header now.
    pub fn new(
        out: W,
        joint_names: &[String],
        task_rows: &[String],
        minor_names: &[String],
    ) -> csv::Result<Self> {
        let mut writer = csv::Writer::from_writer(out);
        let mut header = vec!["t".to_owned()];
        for prefix in ["q", "v", "tau"] {
            header.extend(joint_names.iter().map(|j| format!("{prefix}_{j}")));
        }
        header.extend(["tip_x", "tip_y", "tip_z"].map(String::from));
        header.extend(task_rows.iter().map(|r| format!("e_{r}")));
        header.extend(
            [
                "error_norm",
                "stability_index",
                "homogeneous_applied",
                "acceleration_norm",
                "rank",
            ]
            .map(String::from),
        );
        header.extend(minor_names.iter().map(|m| format!("minor_{m}")));
        header.push("manipulability".to_owned());
        writer.write_record(&header)?;
        Ok(Self {
            writer,
            row: Vec::with_capacity(header.len()),
        })
    }

    /// Writes one step.
    pub fn write(&mut self, s: &StepValues<'_>) -> csv::Result<()> {
        self.row.clear();
        let num = |x: f64| format!("{x:e}");
        self.row.push(num(s.time));
        for x in
            s.q.iter()
                .chain(s.v)
                .chain(s.tau)
                .chain(&s.tip)
                .chain(s.error)
        {
            self.row.push(num(*x));
        }
        self.row.push(num(norm(s.error)));
        self.row.push(num(s.stability_index));
        self.row.push(u8::from(s.homogeneous_applied).to_string());
        self.row.push(num(s.acceleration_norm));
        self.row.push(s.rank.to_string());
        for x in s.minors {
            self.row.push(num(*x));
        }
        self.row.push(num(s.manipulability));
        self.writer.write_record(&self.row)
    }

    /// Flushes what was written.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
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
    /// Strategy name with parameters (`norm-switching:alpha=20,fallback=weighted`).
    pub method: String,
    /// `completed`, `diverged` or `limit-reached`.
    pub status: Status,
    /// Largest |τᵢ| over the run, N·m.
    pub peak_torque: f64,
    /// When it happened, s.
    pub peak_torque_time: f64,
    /// At which joint.
    pub peak_torque_joint: String,
    /// Root mean square of τ over all steps and joints, N·m.
    pub rms_torque: f64,
    /// ∫ ‖τ‖² dt, N²·m²·s.
    pub torque_squared_integral: f64,
    /// Largest |θ̇_h·θ̈_h| over the run.
    pub peak_stability_index: f64,
    /// Fraction of steps with θ̇_h·θ̈_h > 0 (the homogeneous term would destabilise).
    pub positive_index_fraction: f64,
    /// Steps at which the homogeneous term went on or off (chattering of a switching method).
    pub branch_flips: usize,
    /// Aspect switches.
    pub aspect_switches: Vec<AspectSwitchSummary>,
    /// ‖x_d − x‖ at the last step (m, rad).
    pub final_error: f64,
    /// Largest ‖x_d − x‖.
    pub max_error: f64,
    /// Time the run stopped early, s.
    pub diverged_at: Option<f64>,
    /// Why it stopped early.
    pub stop_reason: Option<String>,
    /// Steps at which a joint was outside its position or velocity limits.
    pub limit_violations: usize,
    /// First such step's time, s.
    pub first_limit_violation: Option<f64>,
    /// Steps recorded.
    pub steps: usize,
    /// Simulated time, s.
    pub simulated_time: f64,
}
