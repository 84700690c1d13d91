//! SVG figures of runs, with plotters: the paper's four panels for one run (arm motion as a
//! stick figure, joint torques, the stability index θ̇_h·θ̈_h, the minors) and a torque
//! comparison of several methods.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use rbd_core::{Data, forward_kinematics, frame_placement};

use crate::simulate::{Prepared, RunResult};

type Result<T> = std::result::Result<T, String>;

/// Eight colours that stay apart on white (one per method of the paper's comparison).
pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(230, 25, 75),
    RGBColor(60, 180, 75),
    RGBColor(255, 180, 0),
    RGBColor(0, 130, 200),
    RGBColor(245, 130, 48),
    RGBColor(145, 30, 180),
    RGBColor(70, 200, 220),
    RGBColor(240, 50, 230),
];

fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

fn err(e: impl std::fmt::Display) -> String {
    format!("cannot draw figure: {e}")
}

/// Range of finite values, widened when flat.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// Stride through a record so a figure draws at most ~2000 points per line.
fn stride(len: usize) -> usize {
    (len / 2000).max(1)
}

/// A panel plotting against time `0..t_end` s, with the y range `y` and its mesh drawn.
fn time_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    y_desc: &str,
    t_end: f64,
    y: (f64, f64),
) -> Result<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, y.0..y.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_desc)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The four panels of one run: stick figure, joint torques, stability index, minors.
pub fn run_figure(prepared: &Prepared, result: &RunResult, path: &Path) -> Result<()> {
    let record = &result.record;
    let root = SVGBackend::new(path, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "{} — {} ({})",
        prepared.scenario.name,
        result.summary.method,
        result.summary.status.as_str()
    );
    let root = root.titled(&title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((2, 2));
    if record.is_empty() {
        root.present().map_err(err)?;
        return Ok(());
    }
    let t_end = record.time.last().copied().unwrap_or(1.0).max(1e-9);
    let every = stride(record.len());
    let steps: Vec<usize> = (0..record.len()).step_by(every).collect();

    // arm motion: the chain of joint origins to the tip, every ~0.1 s, in the plane of motion
    {
        let model = &prepared.model;
        let mut data = Data::new(model);
        let tip = model.frame_index(&prepared.scenario.tip_frame).unwrap_or(0);
        let tip_body = model.frames()[tip].body;
        let mut chain = vec![tip_body];
        while let Some(&b) = chain.last() {
            if b == 0 {
                break;
            }
            chain.push(model.parent(b));
        }
        chain.reverse();
        // plane: x–y unless the tip moves mostly out of it
        let (zlo, zhi) = range((0..record.len()).map(|k| record.tip[3 * k + 2]));
        let (ylo, yhi) = range((0..record.len()).map(|k| record.tip[3 * k + 1]));
        let (a, b) = if zhi - zlo > yhi - ylo {
            (0, 2)
        } else {
            (0, 1)
        };
        // the record keeps every `stride`-th step
        let dt = prepared.scenario.step * record.stride as f64;
        let sketch_every = ((0.1 / dt).round() as usize).max(1);
        let mut sticks = Vec::new();
        for k in (0..record.len()).step_by(sketch_every) {
            forward_kinematics(model, &mut data, record.q_at(k));
            let mut points: Vec<(f64, f64)> = chain
                .iter()
                .map(|&i| {
                    let p = data.placements[i].translation;
                    (p[a], p[b])
                })
                .collect();
            let p = frame_placement(model, &data, tip).translation;
            points.push((p[a], p[b]));
            sticks.push((record.time[k], points));
        }
        let all = sticks.iter().flat_map(|(_, p)| p.iter().copied());
        let (xs, ys): (Vec<f64>, Vec<f64>) = all.unzip();
        let (x0, x1) = range(xs.into_iter());
        let (y0, y1) = range(ys.into_iter());
        // equal scales on both axes
        let span = (x1 - x0).max(y1 - y0);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let axes = ["x", "y", "z"];
        let mut chart = ChartBuilder::on(&panels[0])
            .caption(
                "arm motion (every 0.1 s; red: tip path)",
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(
                cx - 0.55 * span..cx + 0.55 * span,
                cy - 0.55 * span..cy + 0.55 * span,
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(format!("{} [m]", axes[a]))
            .y_desc(format!("{} [m]", axes[b]))
            .draw()
            .map_err(err)?;
        for (t, points) in &sticks {
            let shade = (200.0 * (1.0 - t / t_end)) as u8;
            let color = RGBColor(shade, shade, 255u8.saturating_sub(shade / 3));
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    color.stroke_width(1),
                ))
                .map_err(err)?;
        }
        chart
            .draw_series(LineSeries::new(
                steps
                    .iter()
                    .map(|&k| (record.tip[3 * k + a], record.tip[3 * k + b])),
                RED.stroke_width(2),
            ))
            .map_err(err)?;
    }

    // joint torques
    {
        let n = record.joints;
        let (y0, y1) = range(record.tau.iter().copied());
        let mut chart = time_chart(&panels[1], "joint torques", "τ [N·m]", t_end, (y0, y1))?;
        for (j, name) in prepared.model.joint_names().enumerate() {
            let color = color(j);
            chart
                .draw_series(LineSeries::new(
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.tau[k * n + j])),
                    color.stroke_width(1),
                ))
                .map_err(err)?
                .label(name.to_owned())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }

    // stability index, with the homogeneous branch marked
    {
        let (y0, y1) = range(record.stability_index.iter().copied());
        let mut chart = time_chart(
            &panels[2],
            "stability index θ̇h·θ̈h (dots: homogeneous term applied)",
            "θ̇h·θ̈h [rad²/s³]",
            t_end,
            (y0, y1),
        )?;
        chart
            .draw_series(LineSeries::new(
                steps
                    .iter()
                    .map(|&k| (record.time[k], record.stability_index[k])),
                BLUE.stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(
                steps
                    .iter()
                    .filter(|&&k| record.homogeneous_applied[k])
                    .map(|&k| {
                        Circle::new(
                            (record.time[k], record.stability_index[k]),
                            1,
                            GREEN.filled(),
                        )
                    }),
            )
            .map_err(err)?;
    }

    // minors (absent when they are not tracked: the panel says why)
    if record.minor_count == 0 {
        let note = result.summary.notes.first().map_or("", String::as_str);
        panels[3]
            .draw(&Text::new(
                note.to_owned(),
                (20, 40),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(err)?;
    } else {
        let c = record.minor_count;
        let (y0, y1) = range(record.minors.iter().copied());
        let mut chart = time_chart(
            &panels[3],
            "full-row-rank minors δᵢ of J",
            "δ",
            t_end,
            (y0, y1),
        )?;
        let names = prepared.minor_names();
        for (i, name) in names.iter().enumerate().take(c) {
            let color = color(i);
            let series = chart
                .draw_series(LineSeries::new(
                    steps
                        .iter()
                        .map(|&k| (record.time[k], record.minors[k * c + i])),
                    color.stroke_width(1),
                ))
                .map_err(err)?;
            if c <= 10 {
                series
                    .label(format!("δ{} ({name})", i + 1))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
            }
        }
        if c <= 10 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// max |τⱼ| over the joints against time for every method, on a log scale.
pub fn comparison_figure(prepared: &Prepared, results: &[RunResult], path: &Path) -> Result<()> {
    let root = SVGBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let t_end = prepared.scenario.duration;
    let peak = |r: &RunResult, k: usize| {
        r.record
            .tau_at(k)
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(1e-3)
    };
    let (_, hi) = range(
        results
            .iter()
            .flat_map(|r| (0..r.record.len()).map(move |k| peak(r, k))),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: largest joint torque of each method",
                prepared.scenario.name
            ),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..t_end, (1e-1..hi.max(1.0) * 2.0).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc("max_j |τ_j| [N·m]")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(err)?;
    for (i, r) in results.iter().enumerate() {
        let color = color(i);
        let every = stride(r.record.len());
        let label = r.summary.method.clone();
        chart
            .draw_series(LineSeries::new(
                (0..r.record.len())
                    .step_by(every)
                    .map(|k| (r.record.time[k], peak(r, k))),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
