//! SVG figures of runs, with plotters: one figure per run (the arm's motion with the desired
//! path, joint positions within their limits, torques against the effort limits, the tracking
//! error, the stability index θ̇_h·θ̈_h and the minors) and a torque comparison of several
//! methods. docs/scenarios.md ("Figures") describes each panel and the scale rules.
//!
//! Every legend sits in a column beside its plot area; torques, indices and
//! minors that span more than three decades get a symlog axis and errors a log axis
//! ([`scale`]); the limits drawn are the model's (URDF) limits, the same ones the run checked.

pub(crate) mod legend;
pub mod scale;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use rbd_core::{Data, forward_kinematics, frame_placement};

pub use legend::palette;
use legend::{Entry, Key};
use scale::{Axis, log_axis, signed_axis, tick_label};

use crate::prepared::{ASPECT_TOLERANCE, Prepared};
use crate::recorder::{Record, Status};
use crate::simulate::RunResult;

type Result<T> = std::result::Result<T, String>;
type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
type TimeChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Axis, Axis>>;

/// Most aspect switches drawn as lines across the time panels; more are ticks along the top.
pub const MAX_ASPECT_LINES: usize = 12;

/// Most minors drawn: beyond it, the ones that come nearest zero (where the aspect changes).
pub const MAX_MINORS_DRAWN: usize = 6;

/// Most decades the comparison's torque axis spans below its largest value (the paper's
/// 10⁸ N·m divergences still leave the 10⁻¹…10² N·m of the stable methods on the axis).
const COMPARISON_DECADES: i32 = 9;

/// Most decades a tracking-error axis spans below its largest value.
const ERROR_DECADES: i32 = 10;

/// Colours of the event markers.
const ASPECT: RGBColor = RGBColor(120, 60, 200);
const STOP: RGBColor = RGBColor(200, 0, 0);
const LIMIT: RGBColor = RGBColor(255, 120, 0);
/// Colour of a limit that several joints share.
const SHARED: RGBColor = RGBColor(90, 90, 90);

/// Opacity of the shading beyond a joint's position limits.
pub const BAND_OPACITY: f64 = 0.15;

fn err(e: impl std::fmt::Display) -> String {
    format!("cannot draw figure: {e}")
}

/// Stride through a record so a figure draws at most ~2000 points per line.
fn stride(len: usize) -> usize {
    (len / 2000).max(1)
}

/// Events drawn on every time panel as vertical lines.
struct Events {
    /// Aspect switches, s.
    aspect: Vec<f64>,
    /// Early stop: time, s, and `diverged` or `limit reached`.
    stop: Option<(f64, &'static str)>,
    /// First step outside a joint limit, s.
    first_limit: Option<f64>,
}

impl Events {
    fn of(result: &RunResult) -> Self {
        let s = &result.summary;
        let stop = s.diverged_at.map(|t| {
            let what = if s.status == Status::LimitReached {
                "stopped at a limit"
            } else {
                "diverged"
            };
            (t, what)
        });
        Self {
            aspect: s.aspect_switches.iter().flatten().map(|a| a.time).collect(),
            stop,
            first_limit: s.first_limit_violation,
        }
    }

    /// Draws the events on `chart` and adds their legend entries.
    fn draw(&self, chart: &mut TimeChart, y: Axis, entries: &mut Vec<Entry>) -> Result<()> {
        let vertical = |t: f64| [(t, y.lo), (t, y.hi)];
        if self.aspect.len() <= MAX_ASPECT_LINES {
            for &t in &self.aspect {
                chart
                    .draw_series(DashedLineSeries::new(
                        vertical(t),
                        5,
                        4,
                        ASPECT.stroke_width(1),
                    ))
                    .map_err(err)?;
            }
            if !self.aspect.is_empty() {
                entries.push(Entry::new(Key::Dashed(ASPECT), "aspect switch"));
            }
        } else {
            // many switches: ticks along the top edge, so the curves stay visible
            let below = y.at_fraction(0.94);
            chart
                .draw_series(self.aspect.iter().map(|&t| {
                    PathElement::new(vec![(t, below), (t, y.hi)], ASPECT.stroke_width(1))
                }))
                .map_err(err)?;
            entries.push(Entry::new(
                Key::Line(ASPECT),
                format!("aspect switch ×{} (ticks)", self.aspect.len()),
            ));
        }
        if let Some(t) = self.first_limit {
            chart
                .draw_series(DashedLineSeries::new(
                    vertical(t),
                    2,
                    3,
                    LIMIT.stroke_width(2),
                ))
                .map_err(err)?;
            entries.push(Entry::new(Key::Dashed(LIMIT), "first limit violation"));
        }
        if let Some((t, what)) = self.stop {
            chart
                .draw_series(LineSeries::new(vertical(t), STOP.stroke_width(2)))
                .map_err(err)?;
            entries.push(Entry::new(Key::Line(STOP), what));
        }
        Ok(())
    }
}

/// A cell split into its plot area and, at its right, its legend column.
fn split_legend<'b>(cell: &Area<'b>, column: u32) -> (Area<'b>, Area<'b>) {
    let (w, _) = cell.dim_in_pixel();
    cell.split_horizontally(w.saturating_sub(column))
}

/// A time panel on `plot`: 0..`t_end` s against the value axis `y`, its mesh drawn with
/// tick labels from [`tick_label`].
fn time_chart<'a, 'b>(
    plot: &'a Area<'b>,
    caption: &str,
    y_desc: &str,
    t_end: f64,
    y: Axis,
) -> Result<TimeChart<'a, 'b>> {
    let mut chart = ChartBuilder::on(plot)
        .caption(format!("{caption}{}", y.describe()), ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(Axis::linear(0.0, t_end), y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_desc)
        .y_label_formatter(&|v| tick_label(*v))
        .x_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The points of a curve brought within the axis (non-finite values dropped).
fn within(y: Axis, points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .filter_map(|(t, v)| Some((t, y.clamp(v)?)))
        .filter(|(t, _)| t.is_finite())
        .collect()
}

/// The indices into `steps` of the samples `k` where `outside(k)`.
fn violations(steps: &[usize], outside: impl Fn(usize) -> bool) -> Vec<usize> {
    steps
        .iter()
        .enumerate()
        .filter(|&(_, &k)| outside(k))
        .map(|(i, _)| i)
        .collect()
}

/// The axes of the arm views: (x, y) and (x, z) for a spatial motion, the two that vary for
/// a planar one (a coordinate spanning less than 10⁻⁶ of the largest span is constant).
fn views(points: &[[f64; 3]]) -> Vec<(usize, usize)> {
    let span = |a: usize| {
        let (lo, hi) = points
            .iter()
            .map(|p| p[a])
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo.is_finite() { hi - lo } else { 0.0 }
    };
    let s = [span(0), span(1), span(2)];
    let big = s[0].max(s[1]).max(s[2]);
    let flat = |a: usize| s[a] <= 1e-6 * big;
    if flat(2) {
        vec![(0, 1)]
    } else if flat(1) {
        vec![(0, 2)]
    } else if flat(0) {
        vec![(1, 2)]
    } else {
        vec![(0, 1), (0, 2)]
    }
}

/// The figure of one run. Panels: the arm's motion (one view for a planar motion, x–y and x–z
/// for a spatial one) with the desired path; the tracking error (log scale); joint positions
/// with their limits; joint torques with their effort limits; the stability index with the
/// steps where the homogeneous term was applied; the minors. Aspect switches, the first limit
/// violation and an early stop are vertical lines on every time panel.
pub fn run_figure(prepared: &Prepared, result: &RunResult, path: &Path) -> Result<()> {
    let record = &result.record;
    let summary = &result.summary;
    let model = &prepared.model;
    let scenario = &prepared.scenario;
    let n = record.joints;

    // the arm: the chain of joint origins to the tip, every ~0.1 s
    let tip = model.frame_index(&scenario.tip_frame).unwrap_or(0);
    let mut chain = vec![model.frames()[tip].body];
    while let Some(&b) = chain.last() {
        if b == 0 {
            break;
        }
        chain.push(model.parent(b));
    }
    chain.reverse();
    let mut data = Data::new(model);
    let dt = scenario.control_period() * record.stride as f64;
    let sketch_every = ((0.1 / dt).round() as usize).max(1);
    let mut sticks: Vec<(f64, Vec<[f64; 3]>)> = Vec::new();
    for k in (0..record.len()).step_by(sketch_every) {
        let q = record.q_at(k);
        if q.iter().any(|x| !x.is_finite()) {
            continue;
        }
        forward_kinematics(model, &mut data, q);
        let mut points: Vec<[f64; 3]> = chain
            .iter()
            .map(|&i| data.placements[i].translation.into())
            .collect();
        points.push(frame_placement(model, &data, tip).translation.into());
        sticks.push((record.time[k], points));
    }
    let every = stride(record.len());
    let steps: Vec<usize> = (0..record.len()).step_by(every).collect();
    let tip_path: Vec<[f64; 3]> = steps
        .iter()
        .map(|&k| {
            [
                record.tip[3 * k],
                record.tip[3 * k + 1],
                record.tip[3 * k + 2],
            ]
        })
        .collect();
    // desired path: the trajectory's rows are the task's position rows, in order
    let axes_of_rows: Vec<usize> = scenario
        .task
        .iter()
        .filter(|r| !r.is_angular())
        .map(|r| r.index())
        .collect();
    let desired = desired_path(prepared, &axes_of_rows);
    let mut all: Vec<[f64; 3]> = sticks.iter().flat_map(|(_, p)| p.iter().copied()).collect();
    all.extend(tip_path.iter().copied());
    let views = views(&all);

    // layout: two columns of panels
    let arm_panels = views.len();
    let panels = arm_panels + 5;
    let rows = panels.div_ceil(2);
    let (width, row_height, head) = (1700u32, 380u32, 64u32);
    let root = SVGBackend::new(path, (width, head + row_height * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (title, body) = root.split_vertically(head);
    title
        .draw(&Text::new(
            format!(
                "{} — {} ({})",
                scenario.name,
                summary.method,
                summary.status.as_str()
            ),
            (16, 8),
            ("sans-serif", 22).into_font(),
        ))
        .map_err(err)?;
    title
        .draw(&Text::new(
            subtitle(result),
            (16, 38),
            ("sans-serif", 14).into_font(),
        ))
        .map_err(err)?;
    let cells = body.split_evenly((rows, 2));
    if record.is_empty() {
        return root.present().map_err(err);
    }
    let t_end = record.time.last().copied().unwrap_or(1.0).max(1e-9);
    let events = Events::of(result);
    let colors = palette(n);
    let names: Vec<String> = model.joint_names().map(str::to_owned).collect();

    for (cell, &(a, b)) in cells.iter().zip(&views) {
        arm_view(cell, (a, b), &sticks, &tip_path, &desired, t_end)?;
    }
    let panels = RunPanels {
        prepared,
        result,
        steps,
        t_end,
        events,
        colors,
        names,
    };
    let mut cell = cells.iter().skip(arm_panels);
    for draw in [
        RunPanels::error,
        RunPanels::positions,
        RunPanels::torques,
        RunPanels::index,
        RunPanels::minors,
    ] {
        draw(&panels, cell.next().expect("laid out: five time panels"))?;
    }
    root.present().map_err(err)
}

/// What the time panels of one run's figure draw from.
struct RunPanels<'r> {
    prepared: &'r Prepared,
    result: &'r RunResult,
    /// The record's samples drawn (every `stride(len)`-th).
    steps: Vec<usize>,
    /// Last recorded time, s.
    t_end: f64,
    events: Events,
    /// One colour per joint.
    colors: Vec<RGBColor>,
    names: Vec<String>,
}

impl RunPanels<'_> {
    fn record(&self) -> &Record {
        &self.result.record
    }

    /// The tracking error, log scale: ‖e‖ of the task rows, or ‖q_d − q‖ (rad) of a
    /// joint-space run.
    fn error(&self, cell: &Area) -> Result<()> {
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
    fn positions(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let model = &self.prepared.model;
        let colors = &self.colors[..];
        let names = &self.names[..];
        let n = self.record().joints;
        let plot_key = split_legend(cell, legend::COLUMN);
        let joints = model.joints();
        let limits: Vec<f64> = joints
            .iter()
            .flat_map(|j| [j.limits.lower, j.limits.upper])
            .filter(|v| v.is_finite())
            .collect();
        let y = signed_axis(record.q.iter().copied(), &limits);
        let mut chart = time_chart(&plot_key.0, "joint positions", "q [rad or m]", t_end, y)?;
        let mut entries = Vec::new();
        // one band and one pair of dashed lines per distinct limit pair (in the joint's
        // colour, grey when joints share it)
        let pairs: Vec<(f64, f64)> = joints
            .iter()
            .map(|j| (j.limits.lower, j.limits.upper))
            .collect();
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
        for j in 0..n {
            let c = colors[j];
            let lim = joints[j].limits;
            chart
                .draw_series(LineSeries::new(
                    within(
                        y,
                        steps.iter().map(|&k| (record.time[k], record.q[k * n + j])),
                    ),
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            let out = violations(steps, |k| !lim.contains(record.q[k * n + j]));
            any_violation |= !out.is_empty();
            draw_crosses(
                &mut chart,
                y,
                record,
                steps,
                &out,
                |k| record.q[k * n + j],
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
    fn torques(&self, cell: &Area) -> Result<()> {
        let record = self.record();
        let steps = &self.steps[..];
        let t_end = self.t_end;
        let events = &self.events;
        let model = &self.prepared.model;
        let colors = &self.colors[..];
        let names = &self.names[..];
        let n = self.record().joints;
        let plot_key = split_legend(cell, legend::COLUMN);
        let joints = model.joints();
        let peak = record
            .tau
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        // limits far above the torques would flatten them: those stay off the axis
        let efforts: Vec<f64> = joints
            .iter()
            .map(|j| j.limits.effort)
            .filter(|e| e.is_finite() && *e <= 10.0 * peak.max(1e-9))
            .flat_map(|e| [-e, e])
            .collect();
        let y = signed_axis(record.tau.iter().copied(), &efforts);
        let mut chart = time_chart(&plot_key.0, "joint torques", "τ [N·m or N]", t_end, y)?;
        let mut entries = Vec::new();
        let all: Vec<f64> = joints.iter().map(|j| j.limits.effort).collect();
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
    fn index(&self, cell: &Area) -> Result<()> {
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

    /// The minors: all of them, or the few that switch most or come nearest zero.
    fn minors(&self, cell: &Area) -> Result<()> {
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

/// A panel that does not apply: its note in place of the chart.
fn draw_note(cell: &Area, note: &str) -> Result<()> {
    cell.draw(&Text::new(
        note.to_owned(),
        (20, 40),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(err)
}

/// The second title line: peak torque, errors, how the run ended, events.
fn subtitle(result: &RunResult) -> String {
    let s = &result.summary;
    let mut parts = vec![format!(
        "peak |τ| {} N·m ({}, t = {} s)",
        tick_label(s.peak_torque),
        s.peak_torque_joint,
        tick_label(s.peak_torque_time)
    )];
    if let Some(e) = s.max_position_error {
        parts.push(format!("max position error {} m", tick_label(e)));
    }
    if let Some(e) = s.max_joint_error {
        parts.push(format!("max joint error ‖q_d − q‖ {} rad", tick_label(e)));
    }
    if let Some(e) = s.max_orientation_error {
        parts.push(format!("max orientation error {} rad", tick_label(e)));
    }
    if let Some(switches) = &s.aspect_switches {
        parts.push(format!("{} aspect switches", switches.len()));
    }
    if s.limit_violations > 0 {
        let k = s.limit_violations_by_kind;
        parts.push(format!(
            "steps outside limits q/q̇/τ {}/{}/{}",
            k.position, k.velocity, k.effort
        ));
    }
    if let (Some(t), Some(reason)) = (s.diverged_at, &s.stop_reason) {
        let reason: String = reason.chars().take(90).collect();
        parts.push(format!("stopped at {} s: {reason}", tick_label(t)));
    }
    parts.join(" · ")
}

/// Crosses at the samples `out` (indices into `steps`), at most ~60 per curve.
fn draw_crosses(
    chart: &mut TimeChart,
    y: Axis,
    record: &Record,
    steps: &[usize],
    out: &[usize],
    value: impl Fn(usize) -> f64,
    color: RGBColor,
) -> Result<()> {
    let every = out.len().div_ceil(60).max(1);
    let points = within(
        y,
        out.iter()
            .step_by(every)
            .map(|&i| (record.time[steps[i]], value(steps[i]))),
    );
    chart
        .draw_series(
            points
                .into_iter()
                .map(|p| Cross::new(p, 4, color.stroke_width(2))),
        )
        .map_err(err)?;
    Ok(())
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

/// The desired tip path at the recorded times, world axes; NaN on the axes the task leaves
/// free.
fn desired_path(prepared: &Prepared, axes_of_rows: &[usize]) -> Vec<(f64, [f64; 3])> {
    let trajectory = prepared.trajectory.as_ref();
    if prepared.scenario.is_joint_space() {
        return desired_tip_of_joint_path(prepared);
    }
    let dim = trajectory.dim();
    if dim != axes_of_rows.len() {
        return Vec::new();
    }
    let (mut x, mut xd, mut xdd) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let end = trajectory.duration().min(prepared.scenario.duration);
    let samples = 400;
    (0..=samples)
        .map(|i| {
            let t = end * i as f64 / samples as f64;
            trajectory.sample(t, &mut x, &mut xd, &mut xdd);
            let mut p = [f64::NAN; 3];
            for (&a, v) in axes_of_rows.iter().zip(&x) {
                p[a] = *v;
            }
            (t, p)
        })
        .collect()
}

/// The tip path a joint path q_d(t) makes: the tip frame's origin at q_d, world axes.
fn desired_tip_of_joint_path(prepared: &Prepared) -> Vec<(f64, [f64; 3])> {
    let (model, trajectory) = (&prepared.model, prepared.trajectory.as_ref());
    let Some(tip) = model.frame_index(&prepared.scenario.tip_frame) else {
        return Vec::new();
    };
    let n = trajectory.dim();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut data = Data::new(model);
    let end = trajectory.duration().min(prepared.scenario.duration);
    let samples = 400;
    (0..=samples)
        .map(|i| {
            let t = end * i as f64 / samples as f64;
            trajectory.sample(t, &mut q, &mut qd, &mut qdd);
            forward_kinematics(model, &mut data, &q);
            (t, frame_placement(model, &data, tip).translation.into())
        })
        .collect()
}

/// One view of the arm over world axes (a, b), equal scales: the arm every ~0.1 s (light to
/// dark blue with time), the tip's path and, dashed over it, the desired path.
fn arm_view(
    cell: &Area,
    (a, b): (usize, usize),
    sticks: &[(f64, Vec<[f64; 3]>)],
    tip_path: &[[f64; 3]],
    desired: &[(f64, [f64; 3])],
    t_end: f64,
) -> Result<()> {
    let names = ["x", "y", "z"];
    let (plot, key) = split_legend(cell, legend::COLUMN);
    let finite = |p: &[f64; 3]| p[a].is_finite() && p[b].is_finite();
    let points = sticks
        .iter()
        .flat_map(|(_, p)| p.iter())
        .chain(tip_path)
        .chain(desired.iter().map(|(_, p)| p))
        .filter(|p| finite(p));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        (x0, x1) = (x0.min(p[a]), x1.max(p[a]));
        (y0, y1) = (y0.min(p[b]), y1.max(p[b]));
    }
    if !x0.is_finite() || !y0.is_finite() {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    // equal scales: the spans in proportion to the plot area's pixels
    let (w, h) = plot.dim_in_pixel();
    let (pw, ph) = (
        f64::from(w.saturating_sub(80).max(1)),
        f64::from(h.saturating_sub(80).max(1)),
    );
    let span_x = (x1 - x0).max((y1 - y0) * pw / ph).max(1e-6) * 1.1;
    let span_y = span_x * ph / pw;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut chart = ChartBuilder::on(&plot)
        .caption(
            format!("arm motion, {}–{} view", names[a], names[b]),
            ("sans-serif", 15),
        )
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(
            Axis::linear(cx - 0.5 * span_x, cx + 0.5 * span_x),
            Axis::linear(cy - 0.5 * span_y, cy + 0.5 * span_y),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(format!("{} [m]", names[a]))
        .y_desc(format!("{} [m]", names[b]))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(err)?;
    for (t, points) in sticks {
        let shade = (200.0 * (1.0 - t / t_end)).clamp(0.0, 200.0) as u8;
        let color = RGBColor(shade, shade, 255u8.saturating_sub(shade / 3));
        chart
            .draw_series(LineSeries::new(
                points.iter().filter(|p| finite(p)).map(|p| (p[a], p[b])),
                color.stroke_width(1),
            ))
            .map_err(err)?;
    }
    let tip = RGBColor(240, 90, 90);
    chart
        .draw_series(LineSeries::new(
            tip_path.iter().filter(|p| finite(p)).map(|p| (p[a], p[b])),
            tip.stroke_width(4),
        ))
        .map_err(err)?;
    let mut entries = vec![
        Entry::new(Key::Line(RGBColor(60, 60, 255)), "arm every 0.1 s"),
        Entry::new(Key::Line(tip), "tip path (actual)"),
    ];
    let wanted: Vec<(f64, f64)> = desired
        .iter()
        .filter(|(_, p)| finite(p))
        .map(|(_, p)| (p[a], p[b]))
        .collect();
    if !wanted.is_empty() {
        chart
            .draw_series(DashedLineSeries::new(wanted, 6, 4, BLACK.stroke_width(2)))
            .map_err(err)?;
        entries.push(Entry::new(Key::Dashed(BLACK), "desired path"));
    }
    legend::draw(&key, &entries)
}

/// max |τⱼ| over the joints against time for every method, on a log scale; a cross marks the
/// end of a run that stopped early.
pub fn comparison_figure(prepared: &Prepared, results: &[RunResult], path: &Path) -> Result<()> {
    let root = SVGBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let t_end = prepared.scenario.duration;
    let peak = |r: &RunResult, k: usize| {
        r.record
            .tau_at(k)
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    let y = log_axis(
        results
            .iter()
            .flat_map(|r| (0..r.record.len()).map(move |k| peak(r, k))),
        COMPARISON_DECADES,
    );
    let (plot, key) = split_legend(&root, 400);
    let mut chart = ChartBuilder::on(&plot)
        .caption(
            format!(
                "{}: largest joint torque of each method (log scale)",
                prepared.scenario.name
            ),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(Axis::linear(0.0, t_end), y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc("max_j |τ_j| [N·m]")
        .y_label_formatter(&|v| tick_label(*v))
        .x_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(err)?;
    let colors = palette(results.len());
    let mut entries = Vec::new();
    let mut stopped = false;
    for (r, &color) in results.iter().zip(&colors) {
        let every = stride(r.record.len());
        let points = within(
            y,
            (0..r.record.len())
                .step_by(every)
                .map(|k| (r.record.time[k], peak(r, k))),
        );
        let last = points.last().copied();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(err)?;
        if let (Some(p), Some(_)) = (last, r.summary.diverged_at) {
            stopped = true;
            chart
                .draw_series(std::iter::once(Cross::new(p, 6, color.stroke_width(3))))
                .map_err(err)?;
        }
        entries.push(Entry::new(Key::Line(color), r.summary.method.clone()));
    }
    if stopped {
        entries.push(Entry::new(Key::Cross(BLACK), "run stopped early"));
    }
    legend::draw(&key, &entries)?;
    root.present().map_err(err)
}
