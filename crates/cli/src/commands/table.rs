//! The comparison table on stdout: one row per run, its legend, and the terminal widths it is
//! padded to.

use rbd_sim::Prepared;
use rbd_sim::recorder::Summary;
use rbd_sim::scenario::JointLimitPolicy;

/// What the columns of a comparison table mean; printed under every table and in `--help`.
pub const TABLE_LEGEND: &str = "\
Table columns:
  method         strategy and its parameters (files: <out>/<scenario>/<stem>.csv|svg|json,
                 stem = method with ':' and ',' replaced by '_')
  status         completed, or div@T / lim@T: diverged / stopped at a joint limit at T s
                 (why: stop_reason in summary.json)
  peak|τ|, at s, joint   largest |τᵢ| over the run (N·m or N), when, at which joint
  rms τ          root mean square of τ over every step and joint
  peak θ̇h·θ̈h     largest |θ̇_h·θ̈_h|, the stability index of the homogeneous term (Eq. 16)
  idx>0          share of steps with θ̇_h·θ̈_h > 0 (where the homogeneous term destabilises)
  flips          steps at which the homogeneous term went on or off (switching chatter)
  aspect         aspect switches: sign changes of the minors δᵢ of J ('-': not tracked)
  max pos m      largest error of the task's position rows, m
  max ori rad    largest error of the task's orientation rows, rad ('-': no such rows)
  limits q/v/τ   steps outside the position / velocity / effort limits ('-': not checked)";

/// The legend's lines for a joint-space run (`trajectory.type` "joint").
pub const JOINT_TABLE_LEGEND: &str = concat!(
    "  max q̃ rad      joint-space run: largest joint error ‖q_d − q‖, rad (in place of max pos m)\n",
    "  n/a            does not apply: a joint-space run has no task, homogeneous term or minors"
);

/// The comparison table, its legend and the runs' notes, on stdout.
pub(super) fn print_table(prepared: &Prepared, summaries: &[Summary]) -> Result<(), String> {
    let sc = &prepared.scenario;
    outln!(
        "{} — {} ({} DOF), frame {}, {}, {} s at {} ms{}, joint limits: {}",
        sc.name,
        prepared.model.name(),
        // the run's DOF: the reduced model's with mimic joints
        prepared.coordinates.nv(),
        sc.tip_frame,
        if sc.is_joint_space() {
            "joint-space goals".to_owned()
        } else {
            format!("{} task rows", sc.task_dim())
        },
        sc.duration,
        rbd_sim::time::tidy_time(sc.step * 1e3),
        match sc.control_period {
            Some(period) => format!(
                " (control every {} ms)",
                rbd_sim::time::tidy_time(period * 1e3)
            ),
            None => String::new(),
        },
        sc.joint_limits.as_str()
    );
    let width = |heading: &str, values: &mut dyn Iterator<Item = &str>| {
        values
            .map(display_width)
            .chain([display_width(heading)])
            .max()
            .unwrap_or(0)
    };
    let method_width = width("method", &mut summaries.iter().map(|s| s.method.as_str()));
    // a joint-space run's tracking error is ‖q_d − q‖ in rad, in its own column
    let joint_space = summaries.iter().any(|s| s.max_joint_error.is_some());
    let joint_width = width(
        "joint",
        &mut summaries.iter().map(|s| s.peak_torque_joint.as_str()),
    );
    // (heading, width, left-aligned)
    let columns = [
        ("method", method_width, true),
        ("status", 9, false),
        ("peak|τ| N·m", 12, false),
        ("at s", 7, false),
        ("joint", joint_width, true),
        ("rms τ", 10, false),
        ("peak θ̇h·θ̈h", 11, false),
        ("idx>0", 7, false),
        ("flips", 6, false),
        ("aspect", 6, false),
        if joint_space {
            ("max q̃ rad", 10, false)
        } else {
            ("max pos m", 10, false)
        },
        ("max ori rad", 11, false),
        ("limits q/v/τ", 12, false),
    ];
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&columns)
            .map(|(text, &(_, width, left))| pad(text, width, left))
            .collect();
        padded.join(" ").trim_end().to_owned()
    };
    let headings: Vec<String> = columns.iter().map(|c| c.0.to_owned()).collect();
    outln!("{}", line(&headings));
    for s in summaries {
        let status = match s.diverged_at {
            Some(t) => format!("{}@{t:.2}", &s.status.as_str()[..3]),
            None => s.status.as_str().to_owned(),
        };
        // n/a: what a joint-space run has no task for
        let na = || "n/a".to_owned();
        let aspect = match &s.aspect_switches {
            Some(a) => a.len().to_string(),
            None if s.max_joint_error.is_some() => na(),
            None => "-".to_owned(),
        };
        let orientation = match s.max_orientation_error {
            Some(e) => format!("{e:.3e}"),
            None if s.max_joint_error.is_some() => na(),
            None => "-".to_owned(),
        };

        let limits = if s.joint_limits == JointLimitPolicy::Ignore {
            "-".to_owned()
        } else {
            let k = &s.limit_violations_by_kind;
            format!("{}/{}/{}", k.position, k.velocity, k.effort)
        };
        let mut cells = [
            s.method.clone(),
            status,
            format!("{:.4e}", s.peak_torque),
            format!("{:.3}", s.peak_torque_time),
            s.peak_torque_joint.clone(),
            format!("{:.4e}", s.rms_torque),
            s.peak_stability_index
                .map_or_else(na, |x| format!("{x:.3e}")),
            s.positive_index_fraction
                .map_or_else(na, |x| format!("{:.1}%", 100.0 * x)),
            s.branch_flips.map_or_else(na, |f| f.to_string()),
            aspect,
            s.max_position_error
                .or(s.max_joint_error)
                .map_or_else(na, |x| format!("{x:.3e}")),
            orientation,
            limits,
        ];
        if s.steps == 0 {
            // nothing was measured: no numbers to show
            for cell in &mut cells[2..] {
                *cell = "-".to_owned();
            }
        }
        outln!("{}", line(&cells));
    }
    // each note once, with the runs it concerns unless it concerns them all
    let mut notes: Vec<&String> = Vec::new();
    for note in summaries.iter().flat_map(|s| &s.notes) {
        if !notes.contains(&note) {
            notes.push(note);
        }
    }
    for note in notes {
        let runs: Vec<&str> = summaries
            .iter()
            .filter(|s| s.notes.contains(note))
            .map(|s| s.method.as_str())
            .collect();
        if runs.len() == summaries.len() {
            outln!("note: {note}");
        } else {
            outln!("note: {}: {note}", runs.join(", "));
        }
    }
    outln!("{TABLE_LEGEND}");
    if joint_space {
        outln!("{JOINT_TABLE_LEGEND}");
    }
    Ok(())
}

/// Width of `text` on a terminal: its characters without the combining marks (the dots of
/// `θ̇`), which take no column.
pub fn display_width(text: &str) -> usize {
    text.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// `text` padded with spaces to `width` terminal columns, on the right (`left`) or the left.
fn pad(text: &str, width: usize, left: bool) -> String {
    let fill = " ".repeat(width.saturating_sub(display_width(text)));
    if left {
        format!("{text}{fill}")
    } else {
        format!("{fill}{text}")
    }
}
