//! Series colours and the legends of the figures, drawn in a column of their own beside the
//! plot area so that they never cover data.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Result<T> = std::result::Result<T, super::error::FigureError>;

/// Ten colours that stay apart on white (up to ten series get these, in this order).
const BASE: [RGBColor; 10] = [
    RGBColor(230, 25, 75),
    RGBColor(60, 180, 75),
    RGBColor(255, 160, 0),
    RGBColor(0, 130, 200),
    RGBColor(145, 30, 180),
    RGBColor(70, 200, 220),
    RGBColor(240, 50, 230),
    RGBColor(128, 0, 0),
    RGBColor(0, 128, 128),
    RGBColor(110, 110, 110),
];

/// `n` distinct colours, one per series: ten fixed colours, or beyond ten, `n` hues
/// evenly around the colour wheel in two alternating lightnesses (a palette never repeats, so
/// two series never share a colour).
pub fn palette(n: usize) -> Vec<RGBColor> {
    if n <= BASE.len() {
        return BASE[..n].to_vec();
    }
    (0..n)
        .map(|i| {
            let hue = i as f64 / n as f64;
            let lightness = if i % 2 == 0 { 0.38 } else { 0.55 };
            let (r, g, b) = HSLColor(hue, 0.85, lightness).rgb();
            RGBColor(r, g, b)
        })
        .collect()
}

/// How a legend entry is drawn.
#[derive(Clone, Copy, Debug)]
pub enum Key {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line (limits, aspect switches).
    Dashed(RGBColor),
    /// A dot (samples marked on a curve).
    Dot(RGBColor),
    /// A cross (limit violations).
    Cross(RGBColor),
    /// A shaded rectangle (the band beyond a limit).
    Band(RGBColor),
    /// A filled rectangle (a bar's colour).
    Fill(RGBColor),
}

/// One legend line.
pub struct Entry {
    /// What is drawn.
    pub key: Key,
    /// What it means.
    pub label: String,
}

impl Entry {
    /// An entry.
    pub fn new(key: Key, label: impl Into<String>) -> Self {
        Self {
            key,
            label: label.into(),
        }
    }
}

/// Width of the legend column beside a panel, px.
pub const COLUMN: u32 = 190;

/// Draws `entries` from the top of `area` (the legend column), one per row, rows shrunk to
/// fit the column's height.
pub fn draw<DB: DrawingBackend<ErrorType = std::io::Error>>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
) -> Result<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let err = super::error::FigureError::Draw;
    let (w, h) = area.dim_in_pixel();
    let (top, left) = (30i32, 6i32);
    let row = ((h as i32 - top - 10) / entries.len() as i32).clamp(8, 18);
    let size = (row - 4).clamp(8, 13);
    let bottom = top + row * entries.len() as i32;
    area.draw(&Rectangle::new(
        [(left - 4, top - 4), (w as i32 - 4, bottom + 4)],
        BLACK.mix(0.5).stroke_width(1),
    ))
    .map_err(err)?;
    let style = ("sans-serif", size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, entry) in entries.iter().enumerate() {
        let y = top + row * i as i32 + row / 2;
        let (x0, x1) = (left, left + 22);
        match entry.key {
            Key::Line(c) => area
                .draw(&PathElement::new(vec![(x0, y), (x1, y)], c.stroke_width(2)))
                .map_err(err)?,
            Key::Dashed(c) => {
                for s in [x0, x0 + 9, x0 + 18] {
                    area.draw(&PathElement::new(
                        vec![(s, y), ((s + 5).min(x1), y)],
                        c.stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            }
            Key::Dot(c) => area
                .draw(&Circle::new(((x0 + x1) / 2, y), 3, c.filled()))
                .map_err(err)?,
            Key::Cross(c) => area
                .draw(&Cross::new(((x0 + x1) / 2, y), 4, c.stroke_width(2)))
                .map_err(err)?,
            Key::Band(c) => area
                .draw(&Rectangle::new(
                    [(x0, y - row / 3), (x1, y + row / 3)],
                    c.mix(0.25).filled(),
                ))
                .map_err(err)?,
            Key::Fill(c) => area
                .draw(&Rectangle::new(
                    [(x0 + 6, y - row / 3), (x1 - 6, y + row / 3)],
                    c.filled(),
                ))
                .map_err(err)?,
        }
        area.draw(&Text::new(entry.label.clone(), (x1 + 6, y), style.clone()))
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palettes_never_repeat_a_colour() {
        for n in [1, 3, 7, 10, 11, 20, 30, 35] {
            let p = palette(n);
            assert_eq!(p.len(), n);
            for i in 0..n {
                for j in 0..i {
                    assert_ne!(p[i], p[j], "palette({n}): colours {i} and {j}");
                }
            }
        }
    }
}
