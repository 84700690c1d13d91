//! The time panels of a run's figure: the tracking error, joint positions within their
//! limits, torques against the effort limits, the stability index, the minors and, in a
//! torque-QP run, its task residual and active constraints.

use plotters::prelude::*;

use super::draw::{Area, Result, draw_crosses, draw_note, err, split_legend, time_chart, within};
use super::events::Events;
use super::legend::{self, Entry, Key, palette};
use super::scale::{log_axis, signed_axis};
use crate::prepared::{ASPECT_TOLERANCE, Prepared};
use crate::recorder::{QpSample, Record};
use crate::simulate::RunResult;

/// Most minors drawn: beyond it, the ones that come nearest zero (where the aspect changes).
pub const MAX_MINORS_DRAWN: usize = 6;

/// Most decades a tracking-error axis spans below its largest value.
const ERROR_DECADES: i32 = 10;

/// Colour of a limit that several joints share.
const SHARED: RGBColor = RGBColor(90, 90, 90);

/// Most decades the task-residual axis of the QP panel spans below its largest value.
const RESIDUAL_DECADES: i32 = 12;

/// One count of the QP panel, read from a step's sample.
type CountOf = fn(&QpSample) -> f64;

/// Opacity of the shading beyond a joint's position limits.
pub const BAND_OPACITY: f64 = 0.15;

/// The indices into `steps` of the samples `k` where `outside(k)`.
fn violations(steps: &[usize], outside: impl Fn(usize) -> bool) -> Vec<usize> {
    steps
        .iter()
        .enumerate()
        .filter(|&(_, &k)| outside(k))
        .map(|(i, _)| i)
        .collect()
}

/// What the time panels of one run's figure draw from.
pub(super) struct RunPanels<'r> {
    pub(super) prepared: &'r Prepared,
    pub(super) result: &'r RunResult,
    /// The record's samples drawn (every `stride(len)`-th).
    pub(super) steps: Vec<usize>,
    /// Last recorded time, s.
    pub(super) t_end: f64,
    pub(super) events: Events,
    /// One colour per joint.
    pub(super) colors: Vec<RGBColor>,
    pub(super) names: Vec<String>,
}

impl RunPanels<'_> {
    fn record(&self) -> &Record {
        &self.result.record
    }

    /// The tracking error, log scale: ‖e‖ of the task rows, or ‖q_d − q‖ (rad) of a
    /// joint-space run.
    pub(super) fn error(&self, cell: &Area) -> Result<()> {
        if self.prepared.scenario.is_joint_space() {
            return self.joint_error(cell);
        }
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let scenario = &self.prepared.scenario;
        let plot_key = split_legend(cell, legend::COLUMN);
        let has_orientation = (0..scenario.task_dim()).any(|k| scenario.row_is_orientation(k));
        let values = steps.iter().map(|&k| record.position_error[k]).chain(
            steps
                .iter()
                .filter(|_| has_orientation)
                .map(|&k| record.orientation_error[k]),
        );
        let y = log_axis(values, ERROR_DECADES);
        let mut chart = time_chart(&plot_key.0, "tracking error", "‖e‖ [m, rad]", t_end, y)?;
        let two = palette(2);
        let mut entries = vec![Entry::new(Key::Line(two[0]), "position ‖e‖ [m]")];
        chart
            .draw_series(LineSeries::new(
                within(
                    y,
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.position_error[k])),
                ),
                two[0].stroke_width(2),
            ))
            .map_err(err)?;
        if has_orientation {
            chart
                .draw_series(LineSeries::new(
                    within(
                        y,
                        steps
                            .iter()
                            .map(|&k| (record.time[k], record.orientation_error[k])),
                    ),
                    two[1].stroke_width(2),
                ))
                .map_err(err)?;
            entries.push(Entry::new(Key::Line(two[1]), "orientation ‖e‖ [rad]"));
        }
        events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)?;
        Ok(())
    }

    /// Joint positions, the band beyond each distinct limit pair shaded.
    pub(super) fn positions(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let colors = &self.colors[..];
        let names = &self.names[..];
        let n = self.record().joints;
        let plot_key = split_legend(cell, legend::COLUMN);
        // one line per coordinate with a position of its own (a planar joint's x, y, cos θ,
        // sin θ are not drawn), at its index in q
        let coordinates = &self.prepared.coordinates;
        let joints = coordinates.limits();
        let nq = record.positions;
        let drawn: Vec<(usize, usize)> = (0..n)
            .filter_map(|j| coordinates.position_of(j).map(|i| (j, i)))
            .collect();
        let limits: Vec<f64> = joints
            .iter()
            .flat_map(|j| [j.lower, j.upper])
            .filter(|v| v.is_finite())
            .collect();
        let y = signed_axis(
            (0..record.len()).flat_map(|k| drawn.iter().map(move |&(_, i)| record.q[k * nq + i])),
            &limits,
        );
        let mut chart = time_chart(&plot_key.0, "joint positions", "q [rad or m]", t_end, y)?;
        let mut entries = Vec::new();
        // one band and one pair of dashed lines per distinct limit pair (in the joint's
        // colour, grey when joints share it)
        let pairs: Vec<(f64, f64)> = joints.iter().map(|j| (j.lower, j.upper)).collect();
        let mut any_limit = false;
        let mut any_shared = false;
        for (j, &(lower, upper)) in pairs.iter().enumerate() {
            if pairs[..j].contains(&(lower, upper)) {
                continue;
            }
            let shared = pairs.iter().filter(|p| **p == (lower, upper)).count() > 1;
            let c = if shared { SHARED } else { colors[j] };
            any_shared |= shared && (lower.is_finite() || upper.is_finite());
            for (from, to, edge) in [(y.lo, lower, lower), (upper, y.hi, upper)] {
                if !edge.is_finite() || to <= from {
                    continue;
                }
                any_limit = true;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, from.max(y.lo)), (t_end, to.min(y.hi))],
                        c.mix(BAND_OPACITY).filled(),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(DashedLineSeries::new(
                        [(0.0, edge), (t_end, edge)],
                        6,
                        4,
                        c.stroke_width(1),
                    ))
                    .map_err(err)?;
            }
        }
        let mut any_violation = false;
        for &(j, i) in &drawn {
            let c = colors[j];
            let lim = joints[j];
            chart
                .draw_series(LineSeries::new(
                    within(
                        y,
                        steps
                            .iter()
                            .map(|&k| (record.time[k], record.q[k * nq + i])),
                    ),
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            let out = violations(steps, |k| !lim.contains(record.q[k * nq + i]));
            any_violation |= !out.is_empty();
            draw_crosses(
                &mut chart,
                y,
                record,
                steps,
                &out,
                |k| record.q[k * nq + i],
                c,
            )?;
            entries.push(Entry::new(Key::Line(c), names[j].clone()));
        }
        if any_shared {
            entries.push(Entry::new(Key::Dashed(SHARED), "limit of several joints"));
        }
        if any_limit {
            entries.push(Entry::new(Key::Band(BLACK), "beyond a limit (shaded)"));
        }
        if any_violation {
            entries.push(Entry::new(Key::Cross(BLACK), "q outside its limits"));
        }
        events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)?;
        Ok(())
    }

    /// Joint torques, ± the effort limits dashed.
    pub(super) fn torques(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let colors = &self.colors[..];
        let names = &self.names[..];
        let n = self.record().joints;
        let plot_key = split_legend(cell, legend::COLUMN);
        let joints = self.prepared.coordinates.limits();
        let peak = record
            .tau
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        // limits far above the torques would flatten them: those stay off the axis
        let efforts: Vec<f64> = joints
            .iter()
            .map(|j| j.effort)
            .filter(|e| e.is_finite() && *e <= 10.0 * peak.max(1e-9))
            .flat_map(|e| [-e, e])
            .collect();
        let y = signed_axis(record.tau.iter().copied(), &efforts);
        let mut chart = time_chart(&plot_key.0, "joint torques", "τ [N·m or N]", t_end, y)?;
        let mut entries = Vec::new();
        let all: Vec<f64> = joints.iter().map(|j| j.effort).collect();
        let (mut any_own, mut any_shared) = (false, false);
        for (j, &effort) in all.iter().enumerate() {
            if all[..j].contains(&effort) || !effort.is_finite() || effort > y.hi.max(-y.lo) {
                continue;
            }
            let shared = all.iter().filter(|e| **e == effort).count() > 1;
            any_shared |= shared;
            any_own |= !shared;
            let c = if shared { SHARED } else { colors[j] };
            for v in [-effort, effort] {
                if let Some(v) = y.clamp(v) {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(0.0, v), (t_end, v)],
                            6,
                            4,
                            c.stroke_width(1),
                        ))
                        .map_err(err)?;
                }
            }
        }
        let mut any_violation = false;
        for j in 0..n {
            let c = colors[j];
            let effort = all[j];
            chart
                .draw_series(LineSeries::new(
                    within(
                        y,
                        steps
                            .iter()
                            .map(|&k| (record.time[k], record.tau[k * n + j])),
                    ),
                    c.stroke_width(1),
                ))
                .map_err(err)?;
            let out = violations(steps, |k| record.tau[k * n + j].abs() > effort);
            any_violation |= !out.is_empty();
            draw_crosses(
                &mut chart,
                y,
                record,
                steps,
                &out,
                |k| record.tau[k * n + j],
                c,
            )?;
            entries.push(Entry::new(Key::Line(c), names[j].clone()));
        }
        if any_shared {
            entries.push(Entry::new(
                Key::Dashed(SHARED),
                "± effort of several joints",
            ));
        }
        if any_own {
            entries.push(Entry::new(
                Key::Dashed(BLACK),
                "± effort limit (joint's colour)",
            ));
        }
        if any_violation {
            entries.push(Entry::new(Key::Cross(BLACK), "|τ| above its limit"));
        }
        events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)?;
        Ok(())
    }

    /// ‖q_d − q‖ of a joint-space run, rad, log scale.
    fn joint_error(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let plot_key = split_legend(cell, legend::COLUMN);
        let y = log_axis(steps.iter().map(|&k| record.joint_error[k]), ERROR_DECADES);
        let mut chart = time_chart(
            &plot_key.0,
            "tracking error",
            "‖q_d − q‖ [rad]",
            self.t_end,
            y,
        )?;
        let color = palette(1)[0];
        chart
            .draw_series(LineSeries::new(
                within(
                    y,
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.joint_error[k])),
                ),
                color.stroke_width(2),
            ))
            .map_err(err)?;
        let mut entries = vec![Entry::new(Key::Line(color), "joint ‖q_d − q‖ [rad]")];
        self.events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)
    }

    /// The stability index, with the steps where the homogeneous term was applied marked; a
    /// joint-space run has neither.
    pub(super) fn index(&self, cell: &Area) -> Result<()> {
        if self.prepared.scenario.is_joint_space() {
            return draw_note(
                cell,
                "stability index θ̇h·θ̈h: n/a (joint-space goals: no task, no homogeneous term)",
            );
        }
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let plot_key = split_legend(cell, legend::COLUMN);
        let y = signed_axis(record.stability_index.iter().copied(), &[]);
        let mut chart = time_chart(
            &plot_key.0,
            "stability index θ̇h·θ̈h",
            "θ̇h·θ̈h [rad²/s³]",
            t_end,
            y,
        )?;
        let (line, dot) = (RGBColor(0, 90, 200), RGBColor(40, 170, 60));
        chart
            .draw_series(LineSeries::new(
                within(
                    y,
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.stability_index[k])),
                ),
                line.stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(
                within(
                    y,
                    steps
                        .iter()
                        .filter(|&&k| record.homogeneous_applied[k])
                        .map(|&k| (record.time[k], record.stability_index[k])),
                )
                .into_iter()
                .map(|p| Circle::new(p, 1, dot.filled())),
            )
            .map_err(err)?;
        let mut entries = vec![Entry::new(Key::Line(line), "θ̇h·θ̈h")];
        if record.homogeneous_applied.iter().any(|&h| h) {
            entries.push(Entry::new(Key::Dot(dot), "homogeneous term on"));
        }
        events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)?;
        Ok(())
    }

    /// A torque-QP run's QPs: the task residual ‖Jθ̈ − r‖ (log scale, above; steps whose task
    /// was relaxed or whose limits were dropped crossed) and the number of active rows per
    /// step (below): torque limits, acceleration bounds, the stability row.
    pub(super) fn qp(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        // the QP samples are kept beside the record's, step for step
        let steps: Vec<usize> = self
            .steps
            .iter()
            .copied()
            .filter(|&k| k < record.qp.len())
            .collect();
        let t_end = self.t_end;
        let (top, bottom) = cell.split_vertically(cell.dim_in_pixel().1 / 2);

        let plot_key = split_legend(&top, legend::COLUMN);
        let y = log_axis(
            steps.iter().map(|&k| record.qp[k].task_residual),
            RESIDUAL_DECADES,
        );
        let mut chart = time_chart(
            &plot_key.0,
            "torque QP: task residual ‖Jθ̈ − r‖",
            "[m/s², rad/s²]",
            t_end,
            y,
        )?;
        let (line, relaxed, dropped) = (
            RGBColor(0, 90, 200),
            RGBColor(255, 120, 0),
            RGBColor(200, 0, 0),
        );
        chart
            .draw_series(LineSeries::new(
                within(
                    y,
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.qp[k].task_residual)),
                ),
                line.stroke_width(1),
            ))
            .map_err(err)?;
        let mut entries = vec![Entry::new(Key::Line(line), "‖Jθ̈ − r‖")];
        let residual = |k: usize| record.qp[k].task_residual;
        let out = violations(&steps, |k| record.qp[k].task_relaxed);
        if !out.is_empty() {
            draw_crosses(&mut chart, y, record, &steps, &out, residual, relaxed)?;
            entries.push(Entry::new(Key::Cross(relaxed), "task relaxed"));
        }
        let out = violations(&steps, |k| record.qp[k].limits_dropped);
        if !out.is_empty() {
            draw_crosses(&mut chart, y, record, &steps, &out, residual, dropped)?;
            entries.push(Entry::new(Key::Cross(dropped), "limits dropped"));
        }
        self.events.draw(&mut chart, y, &mut entries)?;
        legend::draw(&plot_key.1, &entries)?;

        let plot_key = split_legend(&bottom, legend::COLUMN);
        let most = steps
            .iter()
            .map(|&k| {
                let q = &record.qp[k];
                q.torque_rows.max(q.acceleration_rows).max(1)
            })
            .max()
            .unwrap_or(1);
        let y = super::scale::Axis::linear(0.0, most as f64 + 0.5);
        let mut chart = time_chart(&plot_key.0, "active constraints", "rows", t_end, y)?;
        let three = palette(3);
        let counts: [(&str, CountOf); 3] = [
            ("torque limits", |q| q.torque_rows as f64),
            ("acceleration bounds", |q| q.acceleration_rows as f64),
            ("stability row", |q| f64::from(u8::from(q.stability_active))),
        ];
        let mut entries = Vec::new();
        for ((label, count), color) in counts.iter().zip(three) {
            chart
                .draw_series(LineSeries::new(
                    within(
                        y,
                        steps
                            .iter()
                            .map(|&k| (record.time[k], count(&record.qp[k]))),
                    ),
                    color.stroke_width(2),
                ))
                .map_err(err)?;
            entries.push(Entry::new(Key::Line(color), *label));
        }
        legend::draw(&plot_key.1, &entries)?;
        Ok(())
    }

    /// The minors: all of them, or the few that switch most or come nearest zero.
    pub(super) fn minors(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let prepared = self.prepared;
        let summary = &self.result.summary;
        if prepared.scenario.is_joint_space() {
            draw_note(
                cell,
                "minors δᵢ and aspects: n/a (joint-space goals: no task Jacobian)",
            )?;
        } else if record.minor_count == 0 {
            draw_note(cell, summary.notes.first().map_or("", String::as_str))?;
        } else {
            let c = record.minor_count;
            let mut switches = vec![0; c];
            for a in summary.aspect_switches.iter().flatten() {
                if let Some(n) = switches.get_mut(a.minor.wrapping_sub(1)) {
                    *n += 1;
                }
            }
            let (shown, zeros) = minors_drawn(record, &switches, MAX_MINORS_DRAWN);
            let plot_key = split_legend(cell, legend::COLUMN);
            let y = signed_axis(
                shown
                    .iter()
                    .flat_map(|&i| steps.iter().map(move |&k| record.minors[k * c + i])),
                &[],
            );
            let caption = if shown.len() + zeros < c {
                format!(
                    "minors δᵢ of J: the {} of {c} that switch most or come nearest zero",
                    shown.len()
                )
            } else {
                "full-row-rank minors δᵢ of J".to_owned()
            };
            let caption = if zeros > 0 {
                format!("{caption}; {zeros} identically 0 not drawn")
            } else {
                caption
            };
            let mut chart = time_chart(&plot_key.0, &caption, "δ", t_end, y)?;
            let minor_names = prepared.minor_names();
            let colors = palette(shown.len());
            let mut entries = Vec::new();
            for (&i, &color) in shown.iter().zip(&colors) {
                chart
                    .draw_series(LineSeries::new(
                        within(
                            y,
                            steps
                                .iter()
                                .map(|&k| (record.time[k], record.minors[k * c + i])),
                        ),
                        color.stroke_width(1),
                    ))
                    .map_err(err)?;
                let name = minor_names.get(i).map_or("", String::as_str);
                entries.push(Entry::new(Key::Line(color), format!("δ{} ({name})", i + 1)));
            }
            events.draw(&mut chart, y, &mut entries)?;
            legend::draw(&plot_key.1, &entries)?;
        }
        Ok(())
    }
}

/// The minors drawn, at most `max`, in their order, and how many were left out for being
/// identically zero (|δ| ≤ [`ASPECT_TOLERANCE`] over the whole run: structural zeros, such as
/// the minors of aligned joint axes, say nothing of the aspect). Among the others, first those
/// with the most aspect switches (`switches[i]`: sign changes the run counted for minor i),
/// then those nearest zero relative to their own size (smallest min|δ| / max|δ|).
fn minors_drawn(record: &Record, switches: &[usize], max: usize) -> (Vec<usize>, usize) {
    let c = record.minor_count;
    let column = |i: usize| {
        (0..record.len())
            .map(move |k| record.minors[k * c + i])
            .filter(|v| v.is_finite())
    };
    let live: Vec<usize> = (0..c)
        .filter(|&i| column(i).any(|v| v.abs() > ASPECT_TOLERANCE))
        .collect();
    let zeros = c - live.len();
    if live.len() <= max {
        return (live, zeros);
    }
    let nearness = |i: usize| {
        let (lo, hi) = column(i).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if lo < 0.0 && hi > 0.0 {
            0.0
        } else {
            lo.abs().min(hi.abs()) / lo.abs().max(hi.abs())
        }
    };
    let count = |i: usize| switches.get(i).copied().unwrap_or(0);
    let mut order = live;
    order.sort_by(|&a, &b| {
        count(b)
            .cmp(&count(a))
            .then(nearness(a).total_cmp(&nearness(b)))
    });
    order.truncate(max);
    order.sort_unstable();
    (order, zeros)
}
