//! The studio's charts, drawn by the core with plotters on any backend: the page's canvas
//! in the browser (`plotters-canvas`, main thread: text is measured through the DOM) and
//! SVG for export and for native tests. Each chart takes the core's own numbers (a study
//! table, a lap's energy ledger, a motor efficiency map), so what is drawn is what was
//! computed.
//!
//! - [`study`]: one chart per study: score against gear ratio per motor and
//!   configuration; hydrogen and power cycles against the number of sections; sensitivity
//!   bars; hydrogen against the lap-time limit; the breakdown as a Sankey diagram; bars
//!   for the rest.
//! - [`sankey`]: energy from hydrogen to the road, every loss a band of its width.
//! - [`efficiency_map`]: motor efficiency over speed and torque with operating points.

use crate::motor::EfficiencyMap;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// A study table as the charts read it (the [`crate::study::Table`] a study returns, or
/// the same sent back from the page).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableView {
    /// Study name (`gear`, `sections`, …).
    pub study: String,
    /// Column names, with units.
    pub columns: Vec<String>,
    /// Rows (null where a point has no feasible optimum).
    pub rows: Vec<Vec<Option<f64>>>,
    /// Row labels.
    pub labels: Vec<String>,
}

impl From<&crate::study::Table> for TableView {
    fn from(t: &crate::study::Table) -> Self {
        TableView {
            study: t.study.to_string(),
            columns: t.columns.clone(),
            rows: t.rows.clone(),
            labels: t.labels.clone(),
        }
    }
}

impl TableView {
    fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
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

/// A chart failed to draw (a backend error).
pub type PlotResult = Result<(), String>;

fn e<E: std::fmt::Display>(x: E) -> String {
    x.to_string()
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

/// The colour of a point that found no feasible strategy.
const INFEASIBLE: RGBColor = RGBColor(198, 40, 40);

/// A line of the traces: its column, colour and legend name.
type TraceLine = (&'static str, RGBColor, &'static str);

/// A legend entry: its text, its colour and whether it is the infeasible cross.
type LegendEntry = (String, RGBColor, bool);

/// Rough width of `text` at 11 px (for laying out a legend strip; ~6 px a character).
fn text_w(text: &str) -> f64 {
    6.2 * text.chars().count() as f64
}

/// Rows of a legend strip `width_px` wide: entries placed left to right, wrapping.
fn legend_rows(entries: &[LegendEntry], width_px: f64) -> Vec<Vec<(usize, f64)>> {
    let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new()];
    let mut x = 8.0;
    for (i, (name, _, _)) in entries.iter().enumerate() {
        let w = 24.0 + text_w(name) + 14.0;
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

/// A legend strip: its own area under the chart, so it never covers data.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> PlotResult {
    let (w, _) = area.dim_in_pixel();
    for (row, items) in legend_rows(entries, w as f64).iter().enumerate() {
        let y = 9 + 16 * row as i32;
        for &(i, x) in items {
            let (name, c, cross) = &entries[i];
            let x = x as i32;
            if *cross {
                area.draw(&Cross::new((x + 8, y), 4, c.stroke_width(2)))
                    .map_err(e)?;
            } else {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 16, y)],
                    c.stroke_width(2),
                ))
                .map_err(e)?;
            }
            area.draw(&Text::new(
                name.clone(),
                (x + 22, y - 6),
                (FONT, 11).into_font(),
            ))
            .map_err(e)?;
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

/// How a line chart's axes count: whole numbers (sections, gear ratios, power cycles)
/// get whole-number ticks.
#[derive(Debug, Clone, Copy, Default)]
struct Whole {
    x: bool,
    y: bool,
}

/// Lines with markers, one per named series; points with no feasible strategy drawn as
/// red crosses along the bottom at their x (`infeasible_x`), with a legend strip of its
/// own under the chart when there is more than one series or any infeasible point.
#[allow(clippy::too_many_arguments)]
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    bounds: &[Vec<(f64, f64)>],
    infeasible_x: &[f64],
    whole_axes: Whole,
) -> PlotResult {
    let all = || {
        series
            .iter()
            .flat_map(|(_, p)| p.iter())
            .chain(bounds.iter().flatten())
    };
    if all().next().is_none() && infeasible_x.is_empty() {
        return message(root, &format!("{title}: no points"));
    }
    let mut entries: Vec<LegendEntry> = Vec::new();
    if series.len() > 1 {
        for (k, (name, _)) in series.iter().enumerate() {
            entries.push((name.clone(), PALETTE[k % PALETTE.len()], false));
        }
    }
    if bounds.iter().any(|b| !b.is_empty()) {
        entries.push((
            "dashed: the bound (no strategy scores above it)".into(),
            RGBColor(120, 120, 120),
            false,
        ));
    }
    if !infeasible_x.is_empty() {
        entries.push(("no feasible strategy".into(), INFEASIBLE, true));
    }
    let (w, h) = root.dim_in_pixel();
    let strip = if entries.is_empty() {
        0
    } else {
        4 + 16 * legend_rows(&entries, w as f64).len() as u32
    };
    let (plot, strip_area) = root.split_vertically(h.saturating_sub(strip));
    let xs = all().map(|p| p.0).chain(infeasible_x.iter().copied());
    let (mut x0, mut x1) = range(xs, false);
    if whole_axes.x {
        let (lo, hi) = (
            all()
                .map(|p| p.0)
                .chain(infeasible_x.iter().copied())
                .fold(f64::INFINITY, f64::min),
            all()
                .map(|p| p.0)
                .chain(infeasible_x.iter().copied())
                .fold(f64::NEG_INFINITY, f64::max),
        );
        if lo.is_finite() && hi.is_finite() {
            (x0, x1) = (lo.floor() - 0.5, hi.ceil() + 0.5);
        }
    }
    let (mut y0, mut y1) = range(all().map(|p| p.1), false);
    if whole_axes.y {
        (y0, y1) = (y0.floor().min(y0), y1.ceil().max(y1));
    }
    let x_ticks = if whole_axes.x {
        ((x1 - x0).round() as usize).clamp(2, 16)
    } else {
        8
    };
    let y_ticks = if whole_axes.y {
        ((y1 - y0).round() as usize).clamp(2, 8)
    } else {
        6
    };
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, (FONT, 14))
        .margin(8)
        .x_label_area_size(if x_desc.is_empty() { 22 } else { 34 })
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let xf = if whole_axes.x { whole } else { plain };
    let yf = if whole_axes.y { whole } else { plain };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    for (k, (_, pts)) in series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        // The line breaks where a point between two others found no feasible strategy.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (i, &p) in pts.iter().enumerate() {
            let gap = i > 0
                && infeasible_x
                    .iter()
                    .any(|&x| (x - pts[i - 1].0) * (x - p.0) < 0.0);
            if gap {
                runs.push(Vec::new());
            }
            if let Some(r) = runs.last_mut() {
                r.push(p);
            }
        }
        for run in runs {
            chart
                .draw_series(LineSeries::new(run, c.stroke_width(2)))
                .map_err(e)?;
        }
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
            .map_err(e)?;
        // The series' bound, dashed in its colour: how far above the search a strategy
        // could still score.
        if let Some(b) = bounds.get(k).filter(|b| !b.is_empty()) {
            chart
                .draw_series(DashedLineSeries::new(b.clone(), 5, 4, c.stroke_width(1)))
                .map_err(e)?;
        }
    }
    let y_cross = y0 + 0.05 * (y1 - y0);
    chart
        .draw_series(
            infeasible_x
                .iter()
                .map(|&x| Cross::new((x, y_cross), 4, INFEASIBLE.stroke_width(2))),
        )
        .map_err(e)?;
    if !entries.is_empty() {
        legend(&strip_area, &entries)?;
    }
    Ok(())
}

/// Horizontal bars with their labels and values; an item without a value (no feasible
/// strategy) is named as such, in red, with no bar.
fn bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    items: &[(String, Option<f64>)],
) -> PlotResult {
    let items: Vec<(&String, Option<f64>)> = items
        .iter()
        .map(|(l, v)| (l, v.filter(|v| v.is_finite())))
        .collect();
    if items.is_empty() {
        return message(root, &format!("{title}: nothing to draw"));
    }
    let n = items.len();
    let (x0, x1) = range(items.iter().filter_map(|(_, v)| *v), true);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 14))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(8)
        .build_cartesian_2d(x0..x1, 0f64..n as f64)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_desc(x_desc)
        .x_label_formatter(&plain)
        .label_style((FONT, 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(items.iter().enumerate().filter_map(|(i, (_, v))| {
            let v = (*v)?;
            let top = (n - 1 - i) as f64;
            let c = if v < 0.0 { PALETTE[2] } else { PALETTE[1] };
            Some(Rectangle::new(
                [(0.0, top + 0.18), (v, top + 0.82)],
                c.mix(0.55).filled(),
            ))
        }))
        .map_err(e)?;
    chart
        .draw_series(items.iter().enumerate().map(|(i, (l, v))| {
            let top = (n - 1 - i) as f64;
            let (text, colour) = match v {
                Some(v) => (format!("{l}: {}", short(*v)), BLACK),
                None => (format!("{l}: no feasible strategy"), INFEASIBLE),
            };
            Text::new(
                text,
                (x0 + 0.01 * (x1 - x0), top + 0.72),
                (FONT, 11).into_font().color(&colour),
            )
        }))
        .map_err(e)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (0.0, n as f64)],
            BLACK.stroke_width(1),
        )))
        .map_err(e)?;
    Ok(())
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
    .map_err(e)
}

/// The chart of a study table on `root` (cleared first).
pub fn study<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, t: &TableView) -> PlotResult {
    root.fill(&WHITE).map_err(e)?;
    let all: Vec<usize> = (0..t.rows.len()).collect();
    let col = |n: &str| {
        t.col(n)
            .ok_or_else(|| format!("{} table has no `{n}`", t.study))
    };
    // x of the rows (of `rows`) with no value in column `y`: points with no feasible
    // strategy, drawn as such.
    let infeasible = |x: usize, y: usize, rows: &[usize]| -> Vec<f64> {
        rows.iter()
            .filter_map(|&r| {
                let row = &t.rows[r];
                match (row.get(x).copied().flatten(), row.get(y).copied().flatten()) {
                    (Some(a), None) if a.is_finite() => Some(a),
                    _ => None,
                }
            })
            .collect()
    };
    let value = |r: usize, c: usize| t.rows.get(r).and_then(|row| row.get(c).copied().flatten());
    match t.study.as_str() {
        "gear" => {
            // One curve per motor and configuration (the label without its ratio).
            let (x, y) = (col("gear_ratio")?, col("km_per_m3")?);
            let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
            for (r, l) in t.labels.iter().enumerate() {
                let key = l
                    .rsplit_once(' ')
                    .map_or(l.as_str(), |(a, _)| a)
                    .to_string();
                match groups.iter_mut().find(|(k, _)| *k == key) {
                    Some((_, v)) => v.push(r),
                    None => groups.push((key, vec![r])),
                }
            }
            // Each curve's bounds (a table without the column draws none).
            let bound = col("bound_km_per_m3").ok();
            type Curve = Vec<(f64, f64)>;
            let (series, bounds): (Vec<(String, Curve)>, Vec<Curve>) = groups
                .into_iter()
                .map(|(k, rows)| {
                    let b = bound.map_or_else(Vec::new, |c| t.xy(x, c, &rows));
                    ((k, t.xy(x, y, &rows)), b)
                })
                .filter(|((_, p), _)| !p.is_empty())
                .unzip();
            lines(
                root,
                "Score against overall gear ratio (each point re-optimised)",
                "gear ratio (motor turns per wheel turn)",
                "score, km/m³",
                &series,
                &bounds,
                &infeasible(x, y, &all),
                Whole { x: true, y: false },
            )
        }
        "sections" => {
            let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
            let x = col("sections")?;
            let (h2, cycles) = (col("hydrogen_g")?, col("power_cycles")?);
            lines(
                &upper,
                "Hydrogen against the number of active sections",
                "",
                "hydrogen, g/lap",
                &[("hydrogen".into(), t.xy(x, h2, &all))],
                &[],
                &infeasible(x, h2, &all),
                Whole { x: true, y: false },
            )?;
            lines(
                &lower,
                "",
                "active sections (including the braking one)",
                "fuel-cell power cycles",
                &[("power cycles".into(), t.xy(x, cycles, &all))],
                &[],
                &infeasible(x, cycles, &all),
                Whole { x: true, y: true },
            )
        }
        "sensitivity" => {
            let y = col("hydrogen_change_pct")?;
            let items: Vec<(String, Option<f64>)> = t
                .labels
                .iter()
                .enumerate()
                .filter(|(_, l)| l.as_str() != "baseline")
                .map(|(r, l)| (l.clone(), value(r, y)))
                .collect();
            bars(
                root,
                "Sensitivity: change in hydrogen from the baseline",
                "hydrogen change, %",
                &items,
            )
        }
        "time-limit" => {
            let (x, y) = (col("lap_time_limit_s")?, col("hydrogen_g")?);
            lines(
                root,
                "Hydrogen against the lap-time limit",
                "lap-time limit, s",
                "hydrogen, g/lap",
                &[("hydrogen".into(), t.xy(x, y, &all))],
                &[],
                &infeasible(x, y, &all),
                Whole::default(),
            )
        }
        "breakdown" => {
            let j = col("energy_j")?;
            let links: Vec<(String, String, f64)> = t
                .labels
                .iter()
                .zip(&t.rows)
                .filter_map(|(l, r)| {
                    let (a, b) = l.split_once(" → ")?;
                    Some((a.to_string(), b.to_string(), r.get(j).copied().flatten()?))
                })
                .collect();
            sankey(root, "Energy breakdown of the optimum, J per lap", &links)
        }
        "regen" => {
            let y = col("hydrogen_g")?;
            let items: Vec<(String, Option<f64>)> = t
                .labels
                .iter()
                .enumerate()
                .map(|(r, l)| (l.clone(), value(r, y)))
                .collect();
            bars(
                root,
                "Regeneration: hydrogen per lap",
                "hydrogen, g/lap",
                &items,
            )
        }
        // One unit per chart: the energies in J (the capacitance and the fuel cell's
        // power are in the findings).
        "supercap" => {
            let items = vec![
                (
                    "highest stored energy".to_string(),
                    value(0, col("supercap_max_j")?),
                ),
                (
                    "lowest stored energy".to_string(),
                    value(0, col("supercap_min_j")?),
                ),
                (
                    "usable capacity needed".to_string(),
                    value(0, col("required_capacity_j")?),
                ),
            ];
            bars(
                root,
                "Supercapacitor energy over the lap (relative to the start)",
                "energy, J",
                &items,
            )
        }
        "traction" => {
            let items = vec![
                (
                    "peak tractive force".to_string(),
                    value(0, col("peak_tractive_n")?),
                ),
                (
                    "grip available, dry road".to_string(),
                    value(0, col("available_dry_n")?),
                ),
                (
                    "grip available, wet road".to_string(),
                    value(0, col("available_wet_n")?),
                ),
            ];
            bars(
                root,
                "Traction: force at the driven wheel",
                "force, N",
                &items,
            )
        }
        other => {
            // A study this build does not chart: its first column, in that column's unit.
            let name = t.columns.first().cloned().unwrap_or_default();
            let items: Vec<(String, Option<f64>)> = t
                .labels
                .iter()
                .enumerate()
                .map(|(r, l)| (l.clone(), value(r, 0)))
                .collect();
            bars(
                root,
                &format!("{other} study"),
                &name.replace('_', " "),
                &items,
            )
        }
    }
}

/// A box on a chart, in pixels from the top-left corner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PxBox {
    /// Left edge, px.
    pub x: f64,
    /// Top edge, px.
    pub y: f64,
    /// Width, px.
    pub w: f64,
    /// Height, px.
    pub h: f64,
}

impl PxBox {
    /// Whether the two boxes share any area (touching edges do not count).
    pub fn intersects(&self, o: &PxBox) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }

    /// Whether the box lies inside a `w`×`h` area.
    pub fn inside(&self, w: f64, h: f64) -> bool {
        self.x >= 0.0 && self.y >= 0.0 && self.x + self.w <= w && self.y + self.h <= h
    }
}

/// One node of a laid-out Sankey diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SankeyNode {
    /// Its name (`motor loss`).
    pub name: String,
    /// The energy through it, J.
    pub energy_j: f64,
    /// Its share of the sources' energy, %.
    pub share_pct: f64,
    /// Its column (0: the sources).
    pub column: usize,
    /// Its bar.
    pub bar: PxBox,
    /// Its label's box (every line of it), placed clear of every other label and bar.
    pub label: PxBox,
    /// The label's lines, top to bottom.
    pub lines: Vec<String>,
}

/// A Sankey diagram laid out in pixels: the nodes with their bars and label boxes, and
/// one band per link (a closed outline, px).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SankeyLayout {
    /// The nodes, in order of first appearance in the links.
    pub nodes: Vec<SankeyNode>,
    /// Each positive link's band.
    pub bands: Vec<Vec<(f64, f64)>>,
    /// The labels' font size, px (their line height is 2 px more).
    pub font_px: f64,
}

/// The Sankey labels' font size on an area `width_px` wide: 11 px; 9 px below 440 px and
/// 8 px below 380 px (a phone), where the columns stand closer.
pub fn sankey_font_px(width_px: f64) -> f64 {
    if width_px < 380.0 {
        8.0
    } else if width_px < 440.0 {
        9.0
    } else {
        SANKEY_FONT_PX
    }
}

/// Font size of the Sankey labels on a chart 440 px wide or more, px.
const SANKEY_FONT_PX: f64 = 11.0;

/// A generous estimate of a text's width at [`SANKEY_FONT_PX`] (wider than the common
/// sans-serif faces draw it, so a box holds its text).
pub fn label_width_px(text: &str) -> f64 {
    text.chars()
        .map(|c| match c {
            '0'..='9' => 7.0,
            ' ' | '.' | ',' | '(' | ')' | '-' | 'i' | 'l' | 'j' | 't' | 'f' | 'r' => 4.2,
            'm' | 'w' | 'M' | 'W' | '%' => 10.0,
            c if c.is_uppercase() => 8.0,
            _ => 6.8,
        })
        .sum()
}

/// An energy in words for a label: `96.3 kJ` or `850 J`.
fn energy_words(j: f64) -> String {
    if j.abs() >= 10_000.0 {
        format!("{:.1} kJ", j / 1000.0)
    } else {
        format!("{j:.0} J")
    }
}

/// Words of `name` wrapped to lines no wider than `max_px` (a word wider stays whole).
fn wrap(name: &str, max_px: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in name.split(' ') {
        match lines.last_mut() {
            Some(l) if label_width_px(&format!("{l} {word}")) <= max_px => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Lay out a Sankey diagram of energy links (from, to, J) on a `width_px`×`height_px`
/// area: sources on the left, each node a bar as tall as the energy through it, each
/// link a band of its energy; each node's label (name, energy, share) placed beside its
/// bar where it overlaps no other label and no bar, wrapped to fit between the columns,
/// moved up or down when it must be (a leader line then joins it to its bar).
/// Non-positive links are left out; `None` when nothing is left.
pub fn sankey_layout(
    width_px: f64,
    height_px: f64,
    links: &[(String, String, f64)],
) -> Option<SankeyLayout> {
    let links: Vec<&(String, String, f64)> = links
        .iter()
        .filter(|l| l.2.is_finite() && l.2 > 0.0)
        .collect();
    if links.is_empty() {
        return None;
    }
    let font_px = sankey_font_px(width_px);
    let line_px = font_px + 2.0;
    let scale_f = font_px / SANKEY_FONT_PX;
    let tw = |t: &str| label_width_px(t) * scale_f;
    // Nodes in order of first appearance, with depth = longest path from a source.
    let mut names: Vec<&str> = Vec::new();
    for l in &links {
        for n in [l.0.as_str(), l.1.as_str()] {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    let idx = |n: &str| names.iter().position(|x| *x == n).unwrap_or(0);
    let mut depth = vec![0usize; names.len()];
    for _ in 0..names.len() {
        for l in &links {
            let (a, b) = (idx(&l.0), idx(&l.1));
            depth[b] = depth[b].max(depth[a] + 1);
        }
    }
    let inflow = |k: usize| -> f64 { links.iter().filter(|l| idx(&l.1) == k).map(|l| l.2).sum() };
    let outflow = |k: usize| -> f64 { links.iter().filter(|l| idx(&l.0) == k).map(|l| l.2).sum() };
    let value: Vec<f64> = (0..names.len())
        .map(|k| inflow(k).max(outflow(k)))
        .collect();
    let source_total: f64 = (0..names.len())
        .filter(|&k| depth[k] == 0)
        .map(|k| value[k])
        .sum();
    let share: Vec<f64> = value
        .iter()
        .map(|v| 100.0 * v / source_total.max(1e-9))
        .collect();
    let detail: Vec<String> = (0..names.len())
        .map(|k| format!("{} · {:.1} %", energy_words(value[k]), share[k]))
        .collect();
    let columns = depth.iter().copied().max().unwrap_or(0) + 1;
    let (w, h) = (width_px, height_px);
    let (top, bottom, left, node_w, gap, pad) = (26.0, 6.0, 8.0, 10.0, 6.0, 4.0);
    // The last column's labels sit to its right: room for the widest of them.
    // Two lines each (name over figures) when they stack in the height, else one line.
    let last: Vec<usize> = (0..names.len())
        .filter(|&k| depth[k] == columns - 1)
        .collect();
    let two_lines_fit = 2.0 * line_px * last.len() as f64 <= h - top - bottom - 8.0;
    let last_label_w = last
        .iter()
        .map(|&k| {
            if two_lines_fit {
                tw(names[k]).max(tw(&detail[k]))
            } else {
                tw(&format!("{} {}", names[k], detail[k]))
            }
        })
        .fold(0.0, f64::max)
        + 2.0 * pad
        + 4.0;
    let span = (w - left - node_w - last_label_w).max(node_w);
    let col_x = |d: usize| left + d as f64 * span / (columns - 1).max(1) as f64;
    // Scale: the fullest column fits the height.
    let scale = (0..columns)
        .map(|d| {
            let n = (0..names.len()).filter(|&k| depth[k] == d).count() as f64;
            let total: f64 = (0..names.len())
                .filter(|&k| depth[k] == d)
                .map(|k| value[k])
                .sum();
            (h - top - bottom - gap * (n - 1.0).max(0.0)) / total.max(1e-9)
        })
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    let mut y = vec![0.0; names.len()];
    for d in 0..columns {
        let mut at = top;
        for k in (0..names.len()).filter(|&k| depth[k] == d) {
            y[k] = at;
            at += value[k] * scale + gap;
        }
    }
    let bars: Vec<PxBox> = (0..names.len())
        .map(|k| PxBox {
            x: col_x(depth[k]),
            y: y[k],
            w: node_w,
            h: (value[k] * scale).max(1.0),
        })
        .collect();
    // Bands.
    let mut out_at = y.clone();
    let mut in_at = y.clone();
    let mut bands = Vec::new();
    for l in &links {
        let (a, b) = (idx(&l.0), idx(&l.1));
        let th = l.2 * scale;
        let (x0, x1) = (col_x(depth[a]) + node_w, col_x(depth[b]));
        let (s0, t0) = (out_at[a], in_at[b]);
        out_at[a] += th;
        in_at[b] += th;
        let steps = 24;
        let curve = |ya: f64, yb: f64| -> Vec<(f64, f64)> {
            (0..=steps)
                .map(|s| {
                    let u = s as f64 / steps as f64;
                    let f = u * u * (3.0 - 2.0 * u);
                    (x0 + (x1 - x0) * u, ya + (yb - ya) * f)
                })
                .collect()
        };
        let mut pts = curve(s0, t0);
        let mut lower = curve(s0 + th, t0 + th);
        lower.reverse();
        pts.extend(lower);
        bands.push(pts);
    }
    // Labels: the biggest nodes first; each in the first free place near its bar.
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by(|&a, &b| value[b].total_cmp(&value[a]));
    let mut placed: Vec<PxBox> = bars.clone();
    let mut labels: Vec<(PxBox, Vec<String>)> = vec![
        (
            PxBox {
                x: 0.0,
                y: 0.0,
                w: 0.0,
                h: 0.0
            },
            Vec::new()
        );
        names.len()
    ];
    // The last column's labels first: stacked in the order of their bars to its right
    // (nothing else is there), each as near its bar's middle as the others allow.
    let mut stack: Vec<(usize, Vec<String>, f64)> = last
        .iter()
        .map(|&k| {
            let lines = if two_lines_fit {
                vec![names[k].to_string(), detail[k].clone()]
            } else {
                vec![format!("{} {}", names[k], detail[k])]
            };
            let lh = line_px * lines.len() as f64;
            (k, lines, bars[k].y + 0.5 * bars[k].h - 0.5 * lh)
        })
        .collect();
    stack.sort_by(|a, b| a.2.total_cmp(&b.2));
    let mut floor = top;
    for item in stack.iter_mut() {
        item.2 = item.2.max(floor);
        floor = item.2 + line_px * item.1.len() as f64;
    }
    let mut ceiling = h - 1.0;
    for item in stack.iter_mut().rev() {
        let lh = line_px * item.1.len() as f64;
        item.2 = item.2.min(ceiling - lh).max(top);
        ceiling = item.2;
    }
    for (k, lines, y_top) in stack {
        let lw = lines.iter().map(|l| tw(l)).fold(0.0, f64::max);
        let b = PxBox {
            x: bars[k].x + bars[k].w + pad,
            y: y_top,
            w: lw,
            h: line_px * lines.len() as f64,
        };
        placed.push(b);
        labels[k] = (b, lines);
    }
    for &k in order.iter().filter(|&&k| depth[k] + 1 < columns) {
        let bar = bars[k];
        // Room beside the bar: up to the next column's bars, or the edge.
        let gap_room = if depth[k] + 1 < columns {
            col_x(depth[k] + 1) - (bar.x + bar.w) - 2.0 * pad
        } else {
            w - (bar.x + bar.w) - 2.0 * pad
        }
        .max(40.0);
        // The label's forms, widest first: one line; the name wrapped to the room between
        // the columns over the figures; one word a line over the energy over the share.
        let one = format!("{} {}", names[k], detail[k]);
        let mut wrapped = wrap(names[k], gap_room / scale_f);
        wrapped.push(detail[k].clone());
        let mut narrow: Vec<String> = names[k].split(' ').map(str::to_string).collect();
        narrow.push(energy_words(value[k]));
        narrow.push(format!("{:.1} %", share[k]));
        let forms = [vec![one], wrapped, narrow];
        let mut best: Option<(f64, PxBox, Vec<String>)> = None;
        for right in [true, false] {
            for lines in &forms {
                let lw = lines.iter().map(|l| tw(l)).fold(0.0, f64::max);
                let lh = line_px * lines.len() as f64;
                let x = if right {
                    bar.x + bar.w + pad
                } else {
                    bar.x - pad - lw
                };
                let centre = bar.y + 0.5 * bar.h - 0.5 * lh;
                // Offsets from the bar's middle, nearest first.
                for step in 0..=(h as usize) {
                    let dy = if step % 2 == 0 { 1.0 } else { -1.0 } * step.div_ceil(2) as f64 * 2.0;
                    let b = PxBox {
                        x,
                        y: centre + dy,
                        w: lw,
                        h: lh,
                    };
                    if b.y < top || !b.inside(w, h) || placed.iter().any(|p| p.intersects(&b)) {
                        continue;
                    }
                    // Nearest to the bar's middle, on its right, in fewest lines.
                    let cost = dy.abs() + if right { 0.0 } else { 30.0 } + 6.0 * lines.len() as f64;
                    if best.as_ref().is_none_or(|(c, _, _)| cost < *c) {
                        best = Some((cost, b, lines.clone()));
                    }
                    break;
                }
            }
        }
        let (label, lines) = match best {
            Some((_, b, l)) => (b, l),
            // Nowhere free (a very small chart): beside the bar regardless.
            None => {
                let text = format!("{} {}", names[k], detail[k]);
                (
                    PxBox {
                        x: bar.x + bar.w + pad,
                        y: (bar.y + 0.5 * bar.h - 0.5 * line_px).max(top),
                        w: tw(&text),
                        h: line_px,
                    },
                    vec![text],
                )
            }
        };
        placed.push(label);
        labels[k] = (label, lines);
    }
    let nodes = (0..names.len())
        .map(|k| SankeyNode {
            name: names[k].to_string(),
            energy_j: value[k],
            share_pct: share[k],
            column: depth[k],
            bar: bars[k],
            label: labels[k].0,
            lines: labels[k].1.clone(),
        })
        .collect();
    Some(SankeyLayout {
        nodes,
        bands,
        font_px,
    })
}

/// A Sankey diagram of energy links (from, to, J) on `root`, as [`sankey_layout`] lays it
/// out: sources on the left, each node a bar as tall as the energy through it, each link
/// a band of its energy, every label clear of the others and of the bars.
pub fn sankey<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    links: &[(String, String, f64)],
) -> PlotResult {
    root.fill(&WHITE).map_err(e)?;
    let (w, h) = root.dim_in_pixel();
    let Some(layout) = sankey_layout(w as f64, h as f64, links) else {
        return message(root, "no energy to draw");
    };
    root.draw(&Text::new(
        title.to_string(),
        (8, 6),
        (FONT, 14).into_font(),
    ))
    .map_err(e)?;
    for (i, band) in layout.bands.iter().enumerate() {
        let pts: Vec<(i32, i32)> = band.iter().map(|&(x, y)| (x as i32, y as i32)).collect();
        let c = PALETTE[(i + 1) % PALETTE.len()];
        root.draw(&Polygon::new(pts, c.mix(0.35).filled()))
            .map_err(e)?;
    }
    for n in &layout.nodes {
        let b = n.bar;
        root.draw(&Rectangle::new(
            [
                (b.x as i32, b.y as i32),
                ((b.x + b.w) as i32, (b.y + b.h) as i32),
            ],
            PALETTE[0].filled(),
        ))
        .map_err(e)?;
        let l = n.label;
        // A label moved off its bar's height gets a leader line to it.
        if l.y > b.y + b.h || l.y + l.h < b.y {
            let (bx, lx) = if l.x >= b.x + b.w {
                (b.x + b.w, l.x - 1.0)
            } else {
                (b.x, l.x + l.w + 1.0)
            };
            root.draw(&PathElement::new(
                vec![
                    (bx as i32, (b.y + 0.5 * b.h) as i32),
                    (lx as i32, (l.y + 0.5 * l.h) as i32),
                ],
                RGBColor(150, 150, 150).stroke_width(1),
            ))
            .map_err(e)?;
        }
        for (i, line) in n.lines.iter().enumerate() {
            root.draw(&Text::new(
                line.clone(),
                (
                    l.x as i32,
                    (l.y + 1.0 + (layout.font_px + 2.0) * i as f64) as i32,
                ),
                (FONT, layout.font_px).into_font(),
            ))
            .map_err(e)?;
        }
    }
    Ok(())
}

/// Which layers of the efficiency-map chart to draw: the map changes only with the motor
/// and the bus voltage, the operating points with every lap, so the page draws the points
/// on a transparent canvas over the map and redraws only them while dragging. Both layers
/// use the same layout, so they line up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layers {
    /// The map, its axes and the torque limit.
    Map,
    /// The operating points only (on a cleared, transparent area).
    Points,
    /// Both (for SVG and tests).
    Both,
}

/// The motor's efficiency over speed and torque (colour: 50 % blue … 95 % red; blank out
/// of reach) with operating points (rpm, N·m) on top.
pub fn efficiency_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &EfficiencyMap,
    points: &[(f64, f64)],
    layers: Layers,
) -> PlotResult {
    let ns = map.speeds_rpm.len();
    let nt = map.torques_nm.len();
    let draw_map = layers != Layers::Points;
    if draw_map {
        root.fill(&WHITE).map_err(e)?;
    }
    if ns < 2 || nt < 2 {
        return message(root, "no efficiency map");
    }
    let s_max = map.speeds_rpm[ns - 1];
    let t_max = map.torques_nm[nt - 1];
    let mut chart = ChartBuilder::on(root)
        .margin(6)
        .x_label_area_size(30)
        .y_label_area_size(44)
        .build_cartesian_2d(0f64..s_max, 0f64..t_max)
        .map_err(e)?;
    if draw_map {
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("motor speed, rpm")
            .y_desc("torque, N·m")
            .label_style((FONT, 10))
            .draw()
            .map_err(e)?;
        let ds = s_max / (ns - 1) as f64;
        let dt = t_max / (nt - 1) as f64;
        let cells = (0..ns)
            .flat_map(|i| (0..nt).map(move |j| (i, j)))
            .filter_map(|(i, j)| {
                let eff = map.efficiency.get(i)?.get(j).copied().flatten()?;
                let u = ((eff - 0.5) / 0.45).clamp(0.0, 1.0);
                let c = HSLColor((240.0 - 240.0 * u) / 360.0, 0.65, 0.55 - 0.1 * u);
                let (s, t) = (map.speeds_rpm[i], map.torques_nm[j]);
                Some(Rectangle::new(
                    [(s - 0.5 * ds, t - 0.5 * dt), (s + 0.5 * ds, t + 0.5 * dt)],
                    c.filled(),
                ))
            });
        chart.draw_series(cells).map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                map.speeds_rpm
                    .iter()
                    .zip(&map.max_torque_nm)
                    .map(|(&s, &t)| (s, t.min(t_max))),
                BLACK.stroke_width(1),
            ))
            .map_err(e)?;
    }
    if layers != Layers::Map {
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|(s, t)| s.is_finite() && t.is_finite() && *t > 0.0)
                    .map(|&p| Circle::new(p, 2, BLACK.mix(0.6).filled())),
            )
            .map_err(e)?;
    }
    Ok(())
}

/// Left edge of the traces' plotting area, px (margin + y-label area): the page maps the
/// pointer to the lap with [`trace_x_at_pixel`], which uses the same layout.
pub const TRACE_LEFT_PX: u32 = 6 + 52;
/// Right margin of the traces' plotting area, px.
pub const TRACE_RIGHT_PX: u32 = 10;

/// The x value (distance or time) under a pointer at `px` on a traces chart `width_px`
/// wide whose x axis runs from 0 to `x_max`.
pub fn trace_x_at_pixel(px: f64, width_px: f64, x_max: f64) -> f64 {
    let w = (width_px - (TRACE_LEFT_PX + TRACE_RIGHT_PX) as f64).max(1.0);
    ((px - TRACE_LEFT_PX as f64) / w).clamp(0.0, 1.0) * x_max
}

/// The end of the traces' x axis: the lap's last `x` value, or the overlay's if longer.
pub fn trace_x_max(lap: &dyn Columns, x: &str, overlay: Option<&dyn Columns>) -> f64 {
    let last = |c: Option<&[f64]>| c.and_then(|c| c.last().copied());
    last(lap.get(x))
        .unwrap_or(1.0)
        .max(last(overlay.and_then(|o| o.get(x))).unwrap_or(0.0))
        .max(1e-9)
}

/// Columns of one lap for the traces chart, by name (a lap's trace, or the optimiser's
/// best so far).
pub trait Columns {
    /// A column by name, if present.
    fn get(&self, name: &str) -> Option<&[f64]>;
}

impl Columns for crate::sim::Trace {
    fn get(&self, name: &str) -> Option<&[f64]> {
        self.column(name)
    }
}

impl Columns for std::collections::BTreeMap<String, Vec<f64>> {
    fn get(&self, name: &str) -> Option<&[f64]> {
        std::collections::BTreeMap::get(self, name).map(Vec::as_slice)
    }
}

/// The live traces: speed; motor and fuel-cell power; supercapacitor energy, against
/// `x` (`position_m` or `time_s`), with `overlay` (the optimiser's best so far) dashed.
pub fn traces<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lap: &dyn Columns,
    x: &str,
    overlay: Option<&dyn Columns>,
) -> PlotResult {
    traces_with_log(root, lap, x, overlay, None).map(|_| ())
}

/// Colour of the logged speed on the traces.
pub const LOGGED_COLOUR: RGBColor = PALETTE[3];

/// [`traces`] with a logged speed (km/h, one value per node of `lap`, NaN where the log
/// has none) drawn with the simulated speed: a legend "simulated" / "logged" and the
/// difference between the two shaded. Returns the names of the speed panel's series, as
/// drawn (`["simulated"]`, or `["simulated", "logged"]`).
pub fn traces_with_log<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lap: &dyn Columns,
    x: &str,
    overlay: Option<&dyn Columns>,
    logged_kmh: Option<&[f64]>,
) -> Result<Vec<&'static str>, String> {
    traces_with_baseline(root, lap, x, overlay, logged_kmh, None)
}

/// [`traces_with_log`] with a pinned baseline lap drawn faint beneath the current one in
/// every panel (its own x values, the same colours); `"baseline"` is then added to the
/// names returned.
pub fn traces_with_baseline<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lap: &dyn Columns,
    x: &str,
    overlay: Option<&dyn Columns>,
    logged_kmh: Option<&[f64]>,
    baseline: Option<&dyn Columns>,
) -> Result<Vec<&'static str>, String> {
    let mut drawn = vec!["simulated"];
    root.fill(&WHITE).map_err(e)?;
    // Each panel: its axis (what, unit) and its lines (column, colour, legend name).
    let panels: [(&str, &[TraceLine]); 3] = [
        ("speed, km/h", &[("speed_kmh", PALETTE[0], "speed")]),
        (
            "power, W",
            &[
                ("motor_power_w", PALETTE[1], "motor input"),
                ("fuel_cell_power_w", PALETTE[4], "fuel-cell output"),
            ],
        ),
        (
            "supercapacitor energy, J (0 = at the lap's start)",
            &[("supercap_energy_j", PALETTE[2], "stored energy")],
        ),
    ];
    let xs = lap.get(x).ok_or_else(|| format!("no trace column `{x}`"))?;
    let ox = overlay.and_then(|o| o.get(x));
    let x_max = trace_x_max(lap, x, overlay);
    let (_, h) = root.dim_in_pixel();
    let axis = 32;
    let each = (h.saturating_sub(axis)) / 3;
    let (a, rest) = root.split_vertically(each);
    let (b, c) = rest.split_vertically(each);
    for (k, (area, (label, lines))) in [a, b, c].iter().zip(panels).enumerate() {
        let last = k == 2;
        let ys: Vec<&[f64]> = lines.iter().filter_map(|(n, _, _)| lap.get(n)).collect();
        let os: Vec<&[f64]> = lines
            .iter()
            .filter_map(|(n, _, _)| overlay.and_then(|o| o.get(n)))
            .collect();
        let logged = logged_kmh.filter(|l| k == 0 && l.iter().any(|v| v.is_finite()));
        let bs: Vec<&[f64]> = lines
            .iter()
            .filter_map(|(n, _, _)| baseline.and_then(|b| b.get(n)))
            .collect();
        let (y0, y1) = range(
            ys.iter()
                .chain(&os)
                .chain(&bs)
                .flat_map(|c| c.iter().copied())
                .chain(
                    logged
                        .into_iter()
                        .flatten()
                        .copied()
                        .filter(|v| v.is_finite()),
                ),
            false,
        );
        let mut chart = ChartBuilder::on(area)
            .margin_left(6)
            .margin_right(TRACE_RIGHT_PX)
            .margin_top(4)
            .x_label_area_size(if last { axis } else { 0 })
            .y_label_area_size(TRACE_LEFT_PX - 6)
            .build_cartesian_2d(0.0..x_max, y0..y1)
            .map_err(e)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_labels(4)
            .x_labels(8)
            .label_style((FONT, 10))
            .light_line_style(RGBColor(240, 240, 240));
        if last {
            mesh.x_desc(if x == "time_s" {
                "time, s"
            } else {
                "distance, m"
            });
        } else {
            mesh.x_label_formatter(&|_| String::new());
        }
        mesh.draw().map_err(e)?;
        if let Some(bx) = baseline.and_then(|b| b.get(x)) {
            for (name, colour, _) in lines.iter() {
                if let Some(y) = baseline.and_then(|b| b.get(name)) {
                    chart
                        .draw_series(LineSeries::new(
                            bx.iter()
                                .copied()
                                .zip(y.iter().copied())
                                .filter(|(xv, _)| *xv <= x_max),
                            colour.mix(0.3).stroke_width(3),
                        ))
                        .map_err(e)?;
                }
            }
        }
        if let (Some(logged), Some(sim)) = (logged, ys.first()) {
            // The difference shaded: one polygon per covered run, along the logged speed
            // and back along the simulated one.
            let mut runs: Vec<Vec<usize>> = Vec::new();
            let mut run: Vec<usize> = Vec::new();
            for i in 0..xs.len().min(sim.len()).min(logged.len()) {
                if logged[i].is_finite() && sim[i].is_finite() {
                    run.push(i);
                } else if !run.is_empty() {
                    runs.push(std::mem::take(&mut run));
                }
            }
            if !run.is_empty() {
                runs.push(run);
            }
            chart
                .draw_series(runs.iter().filter(|r| r.len() > 1).map(|r| {
                    let mut pts: Vec<(f64, f64)> = r.iter().map(|&i| (xs[i], logged[i])).collect();
                    pts.extend(r.iter().rev().map(|&i| (xs[i], sim[i])));
                    Polygon::new(pts, LOGGED_COLOUR.mix(0.22).filled())
                }))
                .map_err(e)?;
        }
        for ((_, colour, _), y) in lines.iter().zip(&ys) {
            let series = chart
                .draw_series(LineSeries::new(
                    xs.iter().copied().zip(y.iter().copied()),
                    colour.stroke_width(1),
                ))
                .map_err(e)?;
            if logged.is_some() {
                let c = *colour;
                series.label("simulated").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
            }
        }
        if let Some(logged) = logged {
            // Split at uncovered nodes so no line is drawn across a gap in the log.
            let mut segs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for (&xv, &v) in xs.iter().zip(logged) {
                if v.is_finite() {
                    if let Some(s) = segs.last_mut() {
                        s.push((xv, v));
                    }
                } else if segs.last().is_some_and(|s| !s.is_empty()) {
                    segs.push(Vec::new());
                }
            }
            for (j, seg) in segs.into_iter().filter(|s| !s.is_empty()).enumerate() {
                let series = chart
                    .draw_series(LineSeries::new(seg, LOGGED_COLOUR.stroke_width(1)))
                    .map_err(e)?;
                if j == 0 {
                    series.label("logged").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], LOGGED_COLOUR.stroke_width(2))
                    });
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font((FONT, 10))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(e)?;
            drawn.push("logged");
        }
        if let Some(ox) = ox {
            for ((_, colour, _), y) in lines.iter().zip(&os) {
                chart
                    .draw_series(DashedLineSeries::new(
                        ox.iter().copied().zip(y.iter().copied()).step_by(3),
                        4,
                        3,
                        colour.mix(0.8).stroke_width(1),
                    ))
                    .map_err(e)?;
            }
        }
        let text = match (k == 0 && ox.is_some(), logged.is_some()) {
            (true, _) => format!("{label} (dashed: the optimiser's best so far)"),
            (false, true) => format!("{label} (shaded: logged − simulated)"),
            (false, false) => label.to_string(),
        };
        let text = if k == 0 && baseline.is_some_and(|b| b.get(x).is_some()) {
            format!("{text} (faint: the pinned baseline)")
        } else {
            text
        };
        let x_title = (TRACE_LEFT_PX + 4) as f64;
        area.draw(&Text::new(
            text.clone(),
            (x_title as i32, 6),
            (FONT, 11).into_font(),
        ))
        .map_err(e)?;
        // The legend: a swatch and a name for every line of the panel.
        let names: Vec<&str> = lines.iter().map(|(_, _, n)| *n).collect();
        let width = area.dim_in_pixel().0 as f64;
        for ((_, colour, name), (x, y)) in
            lines.iter().zip(trace_legend_layout(&text, &names, width))
        {
            let (x, y) = (x as i32, y as i32);
            area.draw(&PathElement::new(
                vec![(x, y + 5), (x + 14, y + 5)],
                colour.stroke_width(3),
            ))
            .map_err(e)?;
            area.draw(&Text::new(
                (*name).to_string(),
                (x + 18, y),
                (FONT, 11).into_font(),
            ))
            .map_err(e)?;
        }
    }
    if baseline.is_some_and(|b| b.get(x).is_some()) {
        drawn.push("baseline");
    }
    Ok(drawn)
}

/// Where a trace panel's legend entries go (the top-left of each swatch and name, px):
/// on the title's line after it, and on further lines under it when the panel is too
/// narrow, so that no entry runs past `width_px`.
pub fn trace_legend_layout(title: &str, names: &[&str], width_px: f64) -> Vec<(f64, f64)> {
    let x_title = (TRACE_LEFT_PX + 4) as f64;
    let (mut x, mut y) = (x_title + label_width_px(title) * 0.85 + 10.0, 6.0);
    names
        .iter()
        .map(|name| {
            let w = 18.0 + label_width_px(name) * 0.85;
            if x + w > width_px && x > x_title {
                (x, y) = (x_title, y + 13.0);
            }
            let at = (x, y);
            x += w + 12.0;
            at
        })
        .collect()
}

/// Draw on an SVG document `width × height` and return it.
fn svg(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> PlotResult,
) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root)?;
        root.present().map_err(e)?;
    }
    Ok(out)
}

/// A study's chart as an SVG document.
pub fn study_svg(t: &TableView, width: u32, height: u32) -> Result<String, String> {
    svg(width, height, |root| study(root, t))
}

/// A Sankey diagram as an SVG document.
pub fn sankey_svg(
    title: &str,
    links: &[(String, String, f64)],
    width: u32,
    height: u32,
) -> Result<String, String> {
    svg(width, height, |root| sankey(root, title, links))
}

/// The traces (see [`traces_with_log`]) as an SVG document.
pub fn traces_svg(
    lap: &dyn Columns,
    x: &str,
    overlay: Option<&dyn Columns>,
    logged_kmh: Option<&[f64]>,
    width: u32,
    height: u32,
) -> Result<String, String> {
    svg(width, height, |root| {
        traces_with_log(root, lap, x, overlay, logged_kmh).map(|_| ())
    })
}

/// The coast-down fit: each coasting sample's logged speed (dots) and the fitted model's
/// speed along each segment (a line), against the position along the lap, with the fitted
/// values in the caption.
pub fn coast_fit<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cal: &crate::calibrate::Calibration,
) -> PlotResult {
    root.fill(&WHITE).map_err(e)?;
    let pts = || cal.segments.iter().flat_map(|s| s.points.iter());
    if pts().next().is_none() {
        return message(root, "no coasting samples to draw");
    }
    let (x0, x1) = range(pts().map(|p| p[0]), false);
    let (y0, y1) = range(pts().flat_map(|p| [p[1], p[2]]), false);
    let mut chart = ChartBuilder::on(root)
        .caption(
            format!(
                "Coast-down fit: C_rr {:.5}, C_D·A {:.4} m², rms {:.2} km/h",
                cal.rolling_resistance, cal.cda_m2, cal.residual_rms_kmh
            ),
            (FONT, 12),
        )
        .margin(6)
        .x_label_area_size(30)
        .y_label_area_size(44)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("distance along the lap, m")
        .y_desc("speed, km/h")
        .label_style((FONT, 10))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(pts().map(|p| Circle::new((p[0], p[1]), 2, LOGGED_COLOUR.mix(0.7).filled())))
        .map_err(e)?
        .label("logged (coasting)")
        .legend(|(x, y)| Circle::new((x + 8, y), 3, LOGGED_COLOUR.filled()));
    for (j, s) in cal.segments.iter().enumerate() {
        // A segment that crosses the lap line is drawn in two pieces.
        let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for p in &s.points {
            if pieces
                .last()
                .and_then(|v| v.last())
                .is_some_and(|q| p[0] < q.0)
            {
                pieces.push(Vec::new());
            }
            if let Some(v) = pieces.last_mut() {
                v.push((p[0], p[2]));
            }
        }
        for (k, piece) in pieces.into_iter().enumerate() {
            let series = chart
                .draw_series(LineSeries::new(piece, PALETTE[0].stroke_width(2)))
                .map_err(e)?;
            if j == 0 && k == 0 {
                series.label("model, fitted").legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], PALETTE[0].stroke_width(2))
                });
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .label_font((FONT, 10))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// The coast-down fit (see [`coast_fit`]) as an SVG document.
pub fn coast_fit_svg(
    cal: &crate::calibrate::Calibration,
    width: u32,
    height: u32,
) -> Result<String, String> {
    svg(width, height, |root| coast_fit(root, cal))
}
