//! The arm-motion panels of a run's figure: the arm drawn every ~0.1 s over one or two world
//! views, with the tip's path and the desired path.

use plotters::prelude::*;
use rbd_core::{Data, forward_kinematics, frame_placement};

use super::draw::{Area, Result, err, split_legend};
use super::legend::{self, Entry, Key};
use super::scale::{Axis, tick_label};
use crate::prepared::Prepared;

/// The axes of the arm views: (x, y) and (x, z) for a spatial motion, the two that vary for
/// a planar one (a coordinate spanning less than 10⁻⁶ of the largest span is constant).
pub(super) fn views(points: &[[f64; 3]]) -> Vec<(usize, usize)> {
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

/// The desired tip path at the recorded times, world axes; NaN on the axes the task leaves
/// free.
pub(crate) fn desired_path(prepared: &Prepared, axes_of_rows: &[usize]) -> Vec<(f64, [f64; 3])> {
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
pub(super) fn arm_view(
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
