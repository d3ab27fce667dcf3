//! The study charts: one per study table (lines with markers for the gear, sections and
//! time-limit studies, horizontal bars for the others, the breakdown as a Sankey
//! diagram), and the lines and bars they are drawn with.

use super::sankey::sankey;
use super::{
    legend, legend_rows, message, plain, range, short, svg, whole, LegendEntry, PlotError,
    PlotResult, TableView, FONT, PALETTE,
};
use crate::study::{BarItems, LinesSpec, PlotSpec, Study};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The colour of a point that found no feasible strategy.
const INFEASIBLE: RGBColor = RGBColor(198, 40, 40);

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
        .build_cartesian_2d(x0..x1, y0..y1)?;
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
        .draw()?;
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
            chart.draw_series(LineSeries::new(run, c.stroke_width(2)))?;
        }
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        // The series' bound, dashed in its colour: how far above the search a strategy
        // could still score.
        if let Some(b) = bounds.get(k).filter(|b| !b.is_empty()) {
            chart.draw_series(DashedLineSeries::new(b.clone(), 5, 4, c.stroke_width(1)))?;
        }
    }
    let y_cross = y0 + 0.05 * (y1 - y0);
    chart.draw_series(
        infeasible_x
            .iter()
            .map(|&x| Cross::new((x, y_cross), 4, INFEASIBLE.stroke_width(2))),
    )?;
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
        .build_cartesian_2d(x0..x1, 0f64..n as f64)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_desc(x_desc)
        .x_label_formatter(&plain)
        .label_style((FONT, 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(items.iter().enumerate().filter_map(|(i, (_, v))| {
        let v = (*v)?;
        let top = (n - 1 - i) as f64;
        let c = if v < 0.0 { PALETTE[2] } else { PALETTE[1] };
        Some(Rectangle::new(
            [(0.0, top + 0.18), (v, top + 0.82)],
            c.mix(0.55).filled(),
        ))
    }))?;
    chart.draw_series(items.iter().enumerate().map(|(i, (l, v))| {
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
    }))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (0.0, n as f64)],
        BLACK.stroke_width(1),
    )))?;
    Ok(())
}

/// The chart of a study table on `root` (cleared first), as its study's
/// [`PlotSpec`] says; a table of a study this build does not know is drawn as bars of its
/// first column.
pub fn study<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, t: &TableView) -> PlotResult {
    root.fill(&WHITE)?;
    match Study::from_name(&t.study) {
        Ok(s) => match s.plot() {
            PlotSpec::Lines(l) => line_chart(root, t, &l),
            PlotSpec::Panels(upper_spec, lower_spec) => {
                let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
                line_chart(&upper, t, &upper_spec)?;
                line_chart(&lower, t, &lower_spec)
            }
            PlotSpec::Bars {
                title,
                y_label,
                items,
            } => bars(root, title, y_label, &bar_items(t, &items)?),
            PlotSpec::Sankey { title, column } => {
                let j = col(t, column)?;
                let links: Vec<(String, String, f64)> = t
                    .labels
                    .iter()
                    .zip(&t.rows)
                    .filter_map(|(l, r)| {
                        let (a, b) = l.split_once(" → ")?;
                        Some((a.to_string(), b.to_string(), r.get(j).copied().flatten()?))
                    })
                    .collect();
                sankey(root, title, &links)
            }
        },
        Err(_) => {
            // A study this build does not chart: its first column, in that column's unit.
            let name = t.columns.first().cloned().unwrap_or_default();
            let items: Vec<(String, Option<f64>)> = t
                .labels
                .iter()
                .enumerate()
                .map(|(r, l)| (l.clone(), value(t, r, 0)))
                .collect();
            bars(
                root,
                &format!("{} study", t.study),
                &name.replace('_', " "),
                &items,
            )
        }
    }
}

/// A column of the table, or the error naming it.
fn col(t: &TableView, n: &str) -> Result<usize, PlotError> {
    t.col(n).ok_or_else(|| PlotError::MissingColumn {
        study: t.study.clone(),
        column: n.to_string(),
    })
}

/// Row `r`'s value in column `c`, if it has one.
fn value(t: &TableView, r: usize, c: usize) -> Option<f64> {
    t.rows.get(r).and_then(|row| row.get(c).copied().flatten())
}

/// x of the rows (of `rows`) with no value in column `y`: points with no feasible
/// strategy, drawn as such.
fn infeasible(t: &TableView, x: usize, y: usize, rows: &[usize]) -> Vec<f64> {
    rows.iter()
        .filter_map(|&r| {
            let row = &t.rows[r];
            match (row.get(x).copied().flatten(), row.get(y).copied().flatten()) {
                (Some(a), None) if a.is_finite() => Some(a),
                _ => None,
            }
        })
        .collect()
}

/// One chart of lines as a [`LinesSpec`] says: one line, or one per group of rows whose
/// labels agree but for their last word, each with its bounds when the spec names them.
fn line_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &TableView,
    spec: &LinesSpec,
) -> PlotResult {
    let all: Vec<usize> = (0..t.rows.len()).collect();
    let (x, y) = (col(t, spec.x)?, col(t, spec.y)?);
    let whole = Whole {
        x: spec.whole.0,
        y: spec.whole.1,
    };
    if !spec.grouped {
        return lines(
            root,
            spec.title,
            spec.x_label,
            spec.y_label,
            &[(spec.name.into(), t.xy(x, y, &all))],
            &[],
            &infeasible(t, x, y, &all),
            whole,
        );
    }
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
    let bound = spec.bound.and_then(|b| t.col(b));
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
        spec.title,
        spec.x_label,
        spec.y_label,
        &series,
        &bounds,
        &infeasible(t, x, y, &all),
        whole,
    )
}

/// The bars a [`BarItems`] names: one per row of a column, or the first row's columns.
fn bar_items(t: &TableView, items: &BarItems) -> Result<Vec<(String, Option<f64>)>, PlotError> {
    Ok(match *items {
        BarItems::EachRow { column, skip } => {
            let y = col(t, column)?;
            t.labels
                .iter()
                .enumerate()
                .filter(|(_, l)| Some(l.as_str()) != skip)
                .map(|(r, l)| (l.clone(), value(t, r, y)))
                .collect()
        }
        BarItems::FirstRow(list) => list
            .iter()
            .map(|(label, column)| Ok((label.to_string(), value(t, 0, col(t, column)?))))
            .collect::<Result<_, PlotError>>()?,
    })
}

/// The size a study chart is saved at as PNG: drawn as SVG at this size, px (the labels
/// as large against the chart as on the page's canvas), then rasterised at
/// [`STUDY_PNG_SCALE`] times it: 1600 × 900 px (the canvas itself is as small as the
/// page's column, 459 × 258 px on a laptop).
pub const STUDY_PNG_CSS_PX: (u32, u32) = (800, 450);

/// How many PNG pixels a study chart's SVG pixel becomes.
pub const STUDY_PNG_SCALE: u32 = 2;

/// A study's chart as an SVG document.
pub fn study_svg(t: &TableView, width: u32, height: u32) -> Result<String, PlotError> {
    svg(width, height, |root| study(root, t))
}
