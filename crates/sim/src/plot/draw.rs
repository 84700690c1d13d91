//! The drawing every figure shares: the SVG area and chart types, the error message, the
//! point stride, the legend column, a time panel's chart, and curves kept within their axis.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::error::FigureError;
use super::scale::{Axis, tick_label};
use crate::recorder::Record;

pub(super) type Result<T> = std::result::Result<T, FigureError>;
pub(super) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
pub(super) type TimeChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Axis, Axis>>;

/// A drawing error as the figure's error.
pub(super) fn err(e: DrawingAreaErrorKind<std::io::Error>) -> FigureError {
    FigureError::Draw(e)
}

/// Stride through a record so a figure draws at most ~2000 points per line.
pub(super) fn stride(len: usize) -> usize {
    (len / 2000).max(1)
}

/// A cell split into its plot area and, at its right, its legend column.
pub(super) fn split_legend<'b>(cell: &Area<'b>, column: u32) -> (Area<'b>, Area<'b>) {
    let (w, _) = cell.dim_in_pixel();
    cell.split_horizontally(w.saturating_sub(column))
}

/// A time panel on `plot`: 0..`t_end` s against the value axis `y`, its mesh drawn with
/// tick labels from [`tick_label`].
pub(super) fn time_chart<'a, 'b>(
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
    record_time_axis(&chart, t_end);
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

/// Where a time panel's axis lies in its figure, pixels from the figure's top left: t = 0 at
/// `x0`, t = `t_end` at `x1`, the plot area from `y0` (top) to `y1`. A page that inlines the
/// figure draws its time cursor there.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TimeAxis {
    /// Pixel column of t = 0.
    pub x0: i32,
    /// Pixel column of t = `t_end`.
    pub x1: i32,
    /// Top pixel row of the plot area.
    pub y0: i32,
    /// Bottom pixel row of the plot area.
    pub y1: i32,
    /// Time at `x1`, s.
    pub t_end: f64,
}

thread_local! {
    /// The time axes drawn while [`time_axes_of`] runs (`None` otherwise). A thread-local
    /// rather than a parameter: a dozen panel functions build time charts, and only the
    /// report wants to know where they went.
    static TIME_AXES: std::cell::RefCell<Option<Vec<TimeAxis>>> = const { std::cell::RefCell::new(None) };
}

/// Notes where `chart`'s time axis lies, when [`time_axes_of`] asks.
pub(super) fn record_time_axis<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<Axis, Axis>>,
    t_end: f64,
) {
    TIME_AXES.with(|axes| {
        if let Some(axes) = axes.borrow_mut().as_mut() {
            let (x, y) = chart.plotting_area().get_pixel_range();
            axes.push(TimeAxis {
                x0: x.start,
                x1: x.end,
                y0: y.start,
                y1: y.end,
                t_end,
            });
        }
    });
}

/// Runs `draw` (which draws figures on this thread) and returns its value with the time axes
/// of every time panel it drew, in drawing order.
pub fn time_axes_of<T>(draw: impl FnOnce() -> T) -> (T, Vec<TimeAxis>) {
    TIME_AXES.with(|axes| *axes.borrow_mut() = Some(Vec::new()));
    let value = draw();
    let axes = TIME_AXES.with(|axes| axes.borrow_mut().take().unwrap_or_default());
    (value, axes)
}

/// The points of a curve brought within the axis (non-finite values dropped).
pub(super) fn within(y: Axis, points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .filter_map(|(t, v)| Some((t, y.clamp(v)?)))
        .filter(|(t, _)| t.is_finite())
        .collect()
}

/// A panel that does not apply: its note in place of the chart.
pub(super) fn draw_note(cell: &Area, note: &str) -> Result<()> {
    cell.draw(&Text::new(
        note.to_owned(),
        (20, 40),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(err)
}

/// Crosses at the samples `out` (indices into `steps`), at most ~60 per curve.
pub(super) fn draw_crosses(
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
