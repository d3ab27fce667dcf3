//! The studio's charts, drawn by the core with plotters on any backend: the page's canvas
//! in the browser (`plotters-canvas`, main thread: text is measured through the DOM) and
//! SVG for export and for native tests. Each chart takes the core's own numbers (a study
//! table, a lap's energy ledger, a motor efficiency map), so what is drawn is what was
//! computed.
//!
//! - [`study()`]: one chart per study: score against gear ratio per motor and
//!   configuration; hydrogen and power cycles against the number of sections; sensitivity
//!   bars; hydrogen against the lap-time limit; the breakdown as a Sankey diagram; the
//!   wind study as a polar chart (`polar.rs`); bars for the rest.
//! - [`sankey()`]: energy from hydrogen to the road, every loss a band of its width.
//! - [`efficiency_map`]: motor efficiency over speed and torque with operating points.
//! - [`traces_with_baseline`]: the live traces of a lap (speed, power, stored energy).
//! - [`coast_fit`]: the coast-down fit over its coasting samples.
//! - [`robustness_chart`]: how sure a plan is: the attempt's time and score, histograms.
//!
//! This file holds what the charts share (the palette, the font, padded ranges, legend
//! strips, tick text, [`TableView`], the SVG document helper, a message drawn in place of
//! a chart) and re-exports every chart; each family of charts has a file of its own:
//! `study.rs`, `sankey.rs`, `efficiency.rs`, `traces.rs`, `coast.rs` and `histogram.rs`, and `error.rs`
//! holds [`PlotError`], what stops a chart from being drawn.

mod coast;
mod efficiency;
mod error;
mod histogram;
mod polar;
mod sankey;
mod study;
mod traces;

pub use coast::{coast_fit, coast_fit_svg};
pub use efficiency::{efficiency_map, Layers};
pub use error::{PlotError, PlotResult};
pub use histogram::{robustness_chart, robustness_svg};
pub use sankey::{
    band_overlaps, label_width_px, sankey, sankey_font_px, sankey_layout, sankey_svg, PxBox,
    SankeyLayout, SankeyNode,
};
pub use study::{study, study_svg, STUDY_PNG_CSS_PX, STUDY_PNG_SCALE};
pub use traces::{
    trace_header_px, trace_legend_layout, trace_x_at_pixel, trace_x_max, traces, traces_marked,
    traces_with_baseline, traces_with_log, Columns, TraceMark, DEBRIEF_COLOUR, LOGGED_COLOUR,
    TRACE_LEFT_PX, TRACE_RIGHT_PX,
};

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// A study table as the charts read it (the [`crate::study::Table`] a study returns, or
/// the same sent back from the page).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TableView {
    /// Study name (`gear`, `sections`, …).
    pub study: String,
    /// Column names, with units.
    pub columns: Vec<String>,
    /// Rows (null where a point has no feasible optimum).
    pub rows: Vec<Vec<Option<f64>>>,
    /// Row labels.
    pub labels: Vec<String>,
    /// Seeds each point was searched from (the `…_min` and `…_max` columns are the range
    /// over them; 0 when not known).
    #[serde(default)]
    pub seeds: usize,
    /// The design's own value, which the chart marks.
    #[serde(default)]
    pub current: Option<crate::study::CurrentMark>,
}

impl From<&crate::study::Table> for TableView {
    fn from(t: &crate::study::Table) -> Self {
        TableView {
            study: t.study.to_string(),
            columns: t.columns.clone(),
            rows: t.rows.clone(),
            labels: t.labels.clone(),
            seeds: t.seeds,
            current: t.current.clone(),
        }
    }
}

impl TableView {
    /// A column by the name a study's chart gives it: its hydrogen name, or a battery
    /// table's name for the same figure (crate::study::basis).
    fn col(&self, name: &str) -> Option<usize> {
        let at = |n: &str| self.columns.iter().position(|c| c == n);
        at(name).or_else(|| crate::study::basis::battery_alias(name).and_then(|b| at(&b)))
    }

    /// A chart's title or axis label in the table's words: a battery table's in Wh and
    /// km/kWh.
    fn words(&self, text: &str) -> String {
        if crate::study::basis::is_battery_table(&self.columns) {
            crate::study::basis::battery_words(text)
        } else {
            text.to_string()
        }
    }

    /// (x, y) of the rows where both columns have values.
    fn xy(&self, x: usize, y: usize, rows: &[usize]) -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|&r| {
                let row = &self.rows[r];
                match (row.get(x).copied().flatten(), row.get(y).copied().flatten()) {
                    (Some(a), Some(b)) if a.is_finite() && b.is_finite() => Some((a, b)),
                    _ => None,
                }
            })
            .collect()
    }
}

/// Series colours (colour-blind-safe order).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(15, 61, 94),
    RGBColor(255, 140, 0),
    RGBColor(46, 125, 50),
    RGBColor(198, 40, 40),
    RGBColor(106, 27, 154),
    RGBColor(0, 131, 143),
    RGBColor(107, 79, 42),
    RGBColor(120, 120, 120),
];

const FONT: &str = "sans-serif";

/// A padded range around values (a flat series gets ±1).
fn range(v: impl Iterator<Item = f64>, include_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

/// What a legend entry shows before its text.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Swatch {
    /// A line of a dash pattern (0 solid, see [`dash`]) with a marker (see [`marker`]).
    Line(usize, usize),
    /// A thin dashed line (a bound).
    Dashed,
    /// The cross of a point with no feasible strategy.
    Cross,
    /// A vertical bar with caps (the range over the seeds).
    Bar,
    /// A vertical dashed line (the design's own value).
    Mark,
}

/// A legend entry: its text, its colour and what is drawn before it.
type LegendEntry = (String, RGBColor, Swatch);

/// Rough width of `text` at 11 px (for laying out a legend strip; ~6 px a character).
fn text_w(text: &str) -> f64 {
    6.2 * text.chars().count() as f64
}

/// Rows of a legend strip `width_px` wide: entries placed left to right, wrapping.
fn legend_rows(entries: &[LegendEntry], width_px: f64) -> Vec<Vec<(usize, f64)>> {
    let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new()];
    let mut x = 8.0;
    for (i, (name, _, _)) in entries.iter().enumerate() {
        let w = 30.0 + text_w(name) + 14.0;
        if x + w > width_px && rows.last().is_some_and(|r| !r.is_empty()) {
            rows.push(Vec::new());
            x = 8.0;
        }
        if let Some(r) = rows.last_mut() {
            r.push((i, x));
        }
        x += w;
    }
    rows
}

/// The dash pattern of series `k` as (dash, gap) in pixels; (0, 0) is a solid line.
fn dash(k: usize) -> (u32, u32) {
    [(0, 0), (7, 4), (2, 3), (12, 3)][k % 4]
}

/// Draw marker `k` (filled circle, triangle, square, then the same hollow) at pixel
/// `(x, y)` of `area`.
fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    k: usize,
    (x, y): (i32, i32),
    c: RGBColor,
) -> PlotResult {
    let style = if (k / 3) % 2 == 0 {
        c.filled()
    } else {
        c.stroke_width(1)
    };
    match k % 3 {
        0 => area.draw(&Circle::new((x, y), 3, style))?,
        1 => area.draw(&TriangleMarker::new((x, y), 4, style))?,
        _ => area.draw(&Rectangle::new([(x - 3, y - 3), (x + 3, y + 3)], style))?,
    }
    Ok(())
}

/// A legend strip: its own area under the chart, so it never covers data.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> PlotResult {
    let (w, _) = area.dim_in_pixel();
    for (row, items) in legend_rows(entries, w as f64).iter().enumerate() {
        let y = 9 + 16 * row as i32;
        for &(i, x) in items {
            let (name, c, swatch) = &entries[i];
            let x = x as i32;
            match *swatch {
                Swatch::Cross => area.draw(&Cross::new((x + 11, y), 4, c.stroke_width(2)))?,
                Swatch::Line(d, m) => {
                    let (on, off) = dash(d);
                    if on == 0 {
                        area.draw(&PathElement::new(
                            vec![(x, y), (x + 22, y)],
                            c.stroke_width(2),
                        ))?;
                    } else {
                        let mut a = x;
                        while a < x + 22 {
                            let b = (a + on as i32).min(x + 22);
                            area.draw(&PathElement::new(vec![(a, y), (b, y)], c.stroke_width(2)))?;
                            a = b + off as i32;
                        }
                    }
                    marker(area, m, (x + 11, y), *c)?;
                }
                Swatch::Dashed => {
                    for a in [x, x + 8, x + 16] {
                        area.draw(&PathElement::new(
                            vec![(a, y), (a + 5, y)],
                            c.stroke_width(1),
                        ))?;
                    }
                }
                Swatch::Bar => {
                    area.draw(&PathElement::new(
                        vec![(x + 11, y - 6), (x + 11, y + 6)],
                        c.stroke_width(1),
                    ))?;
                    for yy in [y - 6, y + 6] {
                        area.draw(&PathElement::new(
                            vec![(x + 8, yy), (x + 14, yy)],
                            c.stroke_width(1),
                        ))?;
                    }
                }
                Swatch::Mark => {
                    for a in [y - 6, y - 1, y + 4] {
                        area.draw(&PathElement::new(
                            vec![(x + 11, a), (x + 11, a + 2)],
                            c.stroke_width(2),
                        ))?;
                    }
                }
            }
            area.draw(&Text::new(
                name.clone(),
                (x + 28, y - 6),
                (FONT, 11).into_font(),
            ))?;
        }
    }
    Ok(())
}

/// Tick text for a whole-number axis: whole numbers only.
fn whole(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-6 {
        format!("{:.0}", v)
    } else {
        String::new()
    }
}

/// Tick text for any other axis.
fn plain(v: &f64) -> String {
    let s = format!("{v}");
    if s.len() > 7 {
        short(*v)
    } else {
        s
    }
}

/// A number to three or four significant figures.
fn short(v: f64) -> String {
    let a = v.abs();
    if a >= 1000.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.3}")
    }
}

fn message<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, text: &str) -> PlotResult {
    root.draw(&Text::new(
        text.to_string(),
        (10, 20),
        (FONT, 13).into_font(),
    ))
    .map_err(PlotError::from)
}

/// Draw on an SVG document `width × height` and return it.
fn svg(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> PlotResult,
) -> Result<String, PlotError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root)?;
        root.present()?;
    }
    Ok(out)
}
