//! The events a run's time panels mark with vertical lines: aspect switches, the first limit
//! violation and an early stop.

use plotters::prelude::*;

use super::draw::{Result, TimeChart, err};
use super::legend::{Entry, Key};
use super::scale::Axis;
use crate::recorder::Status;
use crate::simulate::RunResult;

/// Most aspect switches drawn as lines across the time panels; more are ticks along the top.
pub const MAX_ASPECT_LINES: usize = 12;

/// Colours of the event markers.
const ASPECT: RGBColor = RGBColor(120, 60, 200);
const STOP: RGBColor = RGBColor(200, 0, 0);
const LIMIT: RGBColor = RGBColor(255, 120, 0);

/// Events drawn on every time panel as vertical lines.
pub(super) struct Events {
    /// Aspect switches, s.
    aspect: Vec<f64>,
    /// Early stop: time, s, and `diverged` or `limit reached`.
    stop: Option<(f64, &'static str)>,
    /// First step outside a joint limit, s.
    first_limit: Option<f64>,
}

impl Events {
    pub(super) fn of(result: &RunResult) -> Self {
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
    pub(super) fn draw(
        &self,
        chart: &mut TimeChart,
        y: Axis,
        entries: &mut Vec<Entry>,
    ) -> Result<()> {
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
