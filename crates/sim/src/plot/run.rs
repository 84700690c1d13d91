//! The figure of one run: its title, the layout of the arm views and the time panels.

use std::path::Path;

use plotters::prelude::*;
use rbd_core::{Data, forward_kinematics, frame_placement};

use super::arm::{arm_view, desired_path, views};
use super::draw::{Area, Result, err, stride};
use super::events::Events;
use super::legend::palette;
use super::panels::RunPanels;
use super::scale::tick_label;
use crate::prepared::Prepared;
use crate::simulate::RunResult;

/// The figure of one run. Panels: the arm's motion (one view for a planar motion, x–y and x–z
/// for a spatial one) with the desired path; the tracking error (log scale); joint positions
/// with their limits; joint torques with their effort limits; the stability index with the
/// steps where the homogeneous term was applied; the minors; in a torque-QP run (its record
/// has QP samples), the task residual and the active constraints. Aspect switches, the first
/// limit violation and an early stop are vertical lines on every time panel.
pub fn run_figure(prepared: &Prepared, result: &RunResult, path: &Path) -> Result<()> {
    draw_run(prepared, result, |size| {
        SVGBackend::new(path, size).into_drawing_area()
    })
}

/// [`run_figure`] as SVG text, for a page that inlines it.
pub fn run_figure_svg(prepared: &Prepared, result: &RunResult) -> Result<String> {
    let mut svg = String::new();
    draw_run(prepared, result, |size| {
        SVGBackend::with_string(&mut svg, size).into_drawing_area()
    })?;
    Ok(svg)
}

/// Draws the figure of one run on the SVG area `canvas` makes for its size in pixels.
fn draw_run<'b>(
    prepared: &Prepared,
    result: &RunResult,
    canvas: impl FnOnce((u32, u32)) -> Area<'b>,
) -> Result<()> {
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
    // a reduced state (mimic joints) is drawn at its full configuration
    let mut mimic = prepared.mimic.clone();
    for k in (0..record.len()).step_by(sketch_every) {
        let q = record.q_at(k);
        if q.iter().any(|x| !x.is_finite()) {
            continue;
        }
        let q = match mimic.as_mut() {
            Some(reduction) => reduction.load_state(q, None).0,
            None => q,
        };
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
    let qp_panel = !record.qp.is_empty();
    let panels = arm_panels + 5 + usize::from(qp_panel);
    let rows = panels.div_ceil(2);
    let (width, row_height, head) = (1700u32, 380u32, 64u32);
    let root = canvas((width, head + row_height * rows as u32));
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
    let names: Vec<String> = prepared.coordinates.v_names().to_vec();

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
    if qp_panel {
        panels.qp(cell.next().expect("laid out: the QP panel"))?;
    }
    root.present().map_err(err)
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
