//! The sweep's SVG figures, drawn from the rows:
//! - `status.svg`: per method, the shares of completed, limit-reached, diverged and failed runs
//!   among the reachable ones (the unreachable count is in the title);
//! - `peak_torque_cdf.svg`: per method, the empirical CDF of the peak |τ| of the simulated runs
//!   on a log axis (decade ticks, `10³`);
//! - `map_status.svg` and `map_peak_torque.svg`, when the grid has two numeric keys or the
//!   start posture varies two joints only: per method a panel over those two, each point
//!   coloured by its share of completed runs, or by the log of its median peak |τ|.

use std::path::Path;

use plotters::prelude::*;

use crate::plot::legend::{self, Entry, Key};
use crate::plot::scale::{Axis, Scale, tick_label};
use crate::plot::{FigureError, palette};
use crate::sweep::error::SweepError;
use crate::sweep::spec::{Q0Draw, Spec};
use crate::sweep::summary::{SweepSummary, quantile, simulated};
use crate::sweep::table::{Table, floats, strings};

type Result<T> = std::result::Result<T, FigureError>;

fn err(e: DrawingAreaErrorKind<std::io::Error>) -> FigureError {
    FigureError::Draw(e)
}

/// Width of the CDF's legend column, px (method labels carry their parameters).
const CDF_LEGEND: u32 = 340;

/// Colours of the statuses: completed, limit-reached, diverged, failed.
const STATUS: [(&str, RGBColor); 4] = [
    ("completed", RGBColor(60, 180, 75)),
    ("limit-reached", RGBColor(255, 180, 0)),
    ("diverged", RGBColor(230, 25, 75)),
    ("failed", RGBColor(128, 128, 128)),
];

/// Writes every figure that applies into `out`.
pub fn figures(
    spec: &Spec,
    table: &Table,
    summary: &SweepSummary,
    out: &Path,
) -> std::result::Result<(), SweepError> {
    let named = |path: &Path| {
        let file = path.to_owned();
        move |source| SweepError::Figure { file, source }
    };
    let path = out.join("status.svg");
    status_figure(summary, &path).map_err(named(&path))?;
    let path = out.join("peak_torque_cdf.svg");
    cdf_figure(spec, table, &path).map_err(named(&path))?;
    if let Some(axes) = map_axes(spec) {
        for (file, by_torque) in [("map_status.svg", false), ("map_peak_torque.svg", true)] {
            let path = out.join(file);
            map_figure(spec, table, &axes, by_torque, &path).map_err(named(&path))?;
        }
    }
    Ok(())
}

fn status_figure(summary: &SweepSummary, path: &Path) -> Result<()> {
    let methods = &summary.by_method;
    let height = 120 + 40 * methods.len() as u32;
    let canvas = SVGBackend::new(path, (900 + legend::COLUMN, height)).into_drawing_area();
    canvas.fill(&WHITE).map_err(err)?;
    // the legend in a column of its own: over the plot it would hide the last method's bar
    let (root, key) = canvas.split_horizontally(900);
    let unreachable: u64 = summary.unreachable_samples;
    let caption = format!(
        "{}: status of the reachable runs ({} runs, {} samples beyond reach not run)",
        summary.name, summary.runs, unreachable
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(260)
        .build_cartesian_2d(0.0..1.0, 0.0..methods.len() as f64)
        .map_err(err)?;
    let labels: Vec<String> = methods.iter().map(|(m, _)| m.clone()).collect();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(methods.len() * 2 + 1)
        .y_label_formatter(&|y| {
            let k = (y - 0.5).round();
            if (y - 0.5 - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < labels.len() {
                labels[labels.len() - 1 - k as usize].clone()
            } else {
                String::new()
            }
        })
        .x_desc("share of reachable runs")
        .draw()
        .map_err(err)?;
    for (i, (_, m)) in methods.iter().enumerate() {
        let y = (methods.len() - 1 - i) as f64;
        let counts = [m.completed, m.limit_reached, m.diverged, m.failed];
        let total: u64 = counts.iter().sum();
        if total == 0 {
            continue;
        }
        let mut x = 0.0;
        for (&c, (_, color)) in counts.iter().zip(STATUS) {
            let w = c as f64 / total as f64;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x, y + 0.15), (x + w, y + 0.85)],
                    color.filled(),
                )))
                .map_err(err)?;
            x += w;
        }
    }
    let entries: Vec<Entry> = STATUS
        .iter()
        .map(|&(name, color)| Entry::new(Key::Fill(color), name))
        .collect();
    legend::draw(&key, &entries)?;
    canvas.present().map_err(err)
}

/// Peak torques of the simulated runs of each method, sorted.
fn peaks_by_method(spec: &Spec, table: &Table) -> Vec<Vec<f64>> {
    let methods = strings(table, "method");
    let status = strings(table, "status");
    let peak = floats(table, "peak_torque");
    spec.methods
        .iter()
        .map(|label| {
            let mut v: Vec<f64> = (0..table.rows())
                .filter(|&i| methods[i] == label && simulated(status[i]))
                .filter_map(|i| peak[i])
                .filter(|p| p.is_finite() && *p > 0.0)
                .collect();
            v.sort_by(f64::total_cmp);
            v
        })
        .collect()
}

fn cdf_figure(spec: &Spec, table: &Table, path: &Path) -> Result<()> {
    let peaks = peaks_by_method(spec, table);
    let all = peaks.iter().flatten();
    let lo = all.clone().copied().fold(f64::INFINITY, f64::min);
    let hi = all.copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo.log10() - 0.1, hi.log10() + 0.1)
    } else if lo.is_finite() {
        (lo.log10() - 1.0, lo.log10() + 1.0)
    } else {
        (0.0, 1.0)
    };
    let canvas = SVGBackend::new(path, (900 + CDF_LEGEND, 560)).into_drawing_area();
    canvas.fill(&WHITE).map_err(err)?;
    let (root, key) = canvas.split_horizontally(900);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{}: CDF of the peak |τ| of the simulated runs", spec.name),
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(
            Axis {
                scale: Scale::Log,
                lo: 10f64.powf(lo),
                hi: 10f64.powf(hi),
            },
            0.0..1.0,
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("peak |τ| [N·m] (log scale)")
        .y_desc("share of runs")
        .x_label_formatter(&|v| tick_label(*v))
        .draw()
        .map_err(err)?;
    let colors = palette(spec.methods.len());
    let mut entries = Vec::new();
    for ((label, v), &color) in spec.methods.iter().zip(&peaks).zip(&colors) {
        if v.is_empty() {
            continue;
        }
        let n = v.len() as f64;
        let points = v
            .iter()
            .enumerate()
            .flat_map(|(i, &p)| [(p, i as f64 / n), (p, (i + 1) as f64 / n)]);
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(err)?;
        entries.push(Entry::new(Key::Line(color), label.as_str()));
    }
    legend::draw(&key, &entries)?;
    canvas.present().map_err(err)
}

/// The two columns a map is drawn over, with their axis labels.
struct Axes {
    columns: [String; 2],
    labels: [String; 2],
    degrees: bool,
}

fn map_axes(spec: &Spec) -> Option<Axes> {
    let numeric: Vec<&String> = spec
        .grid_keys
        .iter()
        .zip(&spec.grid_values)
        .filter(|(_, v)| v.len() > 1 && v.iter().all(serde_json::Value::is_number))
        .map(|(k, _)| k)
        .collect();
    if numeric.len() == 2 {
        let [a, b] = [numeric[0], numeric[1]];
        return Some(Axes {
            columns: [format!("grid.{a}"), format!("grid.{b}")],
            labels: [a.clone(), b.clone()],
            degrees: false,
        });
    }
    if let Q0Draw::Around { spread, .. } = &spec.q0 {
        let varied: Vec<usize> = (0..spread.len()).filter(|&j| spread[j] > 0.0).collect();
        if let [a, b] = varied[..] {
            let name = |j: usize| spec.joint_names[j].clone();
            return Some(Axes {
                columns: [format!("q0.{}", name(a)), format!("q0.{}", name(b))],
                labels: [
                    format!("q0 {} [deg]", name(a)),
                    format!("q0 {} [deg]", name(b)),
                ],
                degrees: true,
            });
        }
    }
    None
}

/// Red (0) to green (1).
fn share_color(s: f64) -> RGBColor {
    let s = s.clamp(0.0, 1.0);
    RGBColor((230.0 * (1.0 - s)) as u8, (60.0 + 120.0 * s) as u8, 60)
}

/// Dark blue (0) to yellow (1).
fn level_color(s: f64) -> RGBColor {
    let s = s.clamp(0.0, 1.0);
    RGBColor(
        (40.0 + 210.0 * s) as u8,
        (30.0 + 200.0 * s) as u8,
        (120.0 - 90.0 * s) as u8,
    )
}

fn map_figure(spec: &Spec, table: &Table, axes: &Axes, by_torque: bool, path: &Path) -> Result<()> {
    let scale = if axes.degrees {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let xs = floats(table, &axes.columns[0]);
    let ys = floats(table, &axes.columns[1]);
    let methods = strings(table, "method");
    let status = strings(table, "status");
    let peak = floats(table, "peak_torque");
    // points: (x, y) → runs of each method there
    let mut cells: std::collections::BTreeMap<(u64, u64), Vec<usize>> = Default::default();
    for i in 0..table.rows() {
        if let (Some(x), Some(y)) = (xs[i], ys[i]) {
            cells
                .entry(((x * scale).to_bits(), (y * scale).to_bits()))
                .or_default()
                .push(i);
        }
    }
    let range = |v: &[Option<f64>]| {
        let (lo, hi) = v
            .iter()
            .flatten()
            .map(|x| x * scale)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            });
        let pad = ((hi - lo) * 0.05).max(1e-9);
        if lo.is_finite() {
            (lo - pad, hi + pad)
        } else {
            (0.0, 1.0)
        }
    };
    let ((x0, x1), (y0, y1)) = (range(&xs), range(&ys));
    let logs: Vec<f64> = peak
        .iter()
        .flatten()
        .filter(|p| **p > 0.0)
        .map(|p| p.log10())
        .collect();
    let (l0, l1) = logs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    let cols = 4.min(spec.methods.len()).max(1);
    let rows = spec.methods.len().div_ceil(cols);
    let root =
        SVGBackend::new(path, (300 * cols as u32, 60 + 280 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let what = if by_torque {
        format!("log10 median peak |τ| (blue {l0:.1} … yellow {l1:.1}; grey: none simulated)")
    } else {
        "share of completed runs among the reachable (red 0 … green 1; grey: unreachable)"
            .to_owned()
    };
    let (title, body) = root.split_vertically(40);
    title
        .titled(&format!("{}: {what}", spec.name), ("sans-serif", 15))
        .map_err(err)?;
    let panels = body.split_evenly((rows, cols));
    let dot = if cells.len() > 400 { 2 } else { 5 };
    for (k, label) in spec.methods.iter().enumerate() {
        let mut chart = ChartBuilder::on(&panels[k])
            .caption(label.as_str(), ("sans-serif", 12))
            .margin(6)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(axes.labels[0].as_str())
            .y_desc(axes.labels[1].as_str())
            .x_labels(4)
            .y_labels(4)
            .draw()
            .map_err(err)?;
        let mut points = Vec::new();
        for ((x, y), runs) in &cells {
            let mine: Vec<usize> = runs
                .iter()
                .copied()
                .filter(|&i| methods[i] == label)
                .collect();
            let reachable: Vec<usize> = mine
                .iter()
                .copied()
                .filter(|&i| simulated(status[i]))
                .collect();
            let color = if reachable.is_empty() {
                RGBColor(190, 190, 190)
            } else if by_torque {
                let mut p: Vec<f64> = reachable
                    .iter()
                    .filter_map(|&i| peak[i])
                    .filter(|p| *p > 0.0)
                    .collect();
                p.sort_by(f64::total_cmp);
                match quantile(&p, 0.5) {
                    Some(m) if l1 > l0 => level_color((m.log10() - l0) / (l1 - l0)),
                    Some(_) => level_color(0.5),
                    None => RGBColor(190, 190, 190),
                }
            } else {
                let done = reachable
                    .iter()
                    .filter(|&&i| status[i] == "completed")
                    .count();
                share_color(done as f64 / reachable.len() as f64)
            };
            points.push(Circle::new(
                (f64::from_bits(*x), f64::from_bits(*y)),
                dot,
                color.filled(),
            ));
        }
        chart.draw_series(points).map_err(err)?;
    }
    root.present().map_err(err)
}
