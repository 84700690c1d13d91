//! The comparison figure of several methods: the largest joint torque of each against time.

use std::path::Path;

use plotters::prelude::*;

use super::draw::{Area, Result, err, record_time_axis, split_legend, stride, within};
use super::legend::{self, Entry, Key, palette};
use super::scale::{Axis, log_axis, tick_label};
use crate::prepared::Prepared;
use crate::simulate::RunResult;

/// Most decades the comparison's torque axis spans below its largest value (the paper's
/// 10⁸ N·m divergences still leave the 10⁻¹…10² N·m of the stable methods on the axis).
const COMPARISON_DECADES: i32 = 9;

/// max |τⱼ| over the joints against time for every method, on a log scale; a cross marks the
/// end of a run that stopped early.
pub fn comparison_figure(prepared: &Prepared, results: &[RunResult], path: &Path) -> Result<()> {
    draw_comparison(
        prepared,
        results,
        SVGBackend::new(path, SIZE).into_drawing_area(),
    )
}

/// [`comparison_figure`] as SVG text, for a page that inlines it.
pub fn comparison_figure_svg(prepared: &Prepared, results: &[RunResult]) -> Result<String> {
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
    draw_comparison(prepared, results, root)?;
    Ok(svg)
}

/// The comparison figure's size, pixels.
const SIZE: (u32, u32) = (1400, 700);

fn draw_comparison(prepared: &Prepared, results: &[RunResult], root: Area<'_>) -> Result<()> {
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
    record_time_axis(&chart, t_end);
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
