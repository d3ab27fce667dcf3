//! The study charts: one per study table (lines with markers for the gear, sections and
//! time-limit studies, horizontal bars for the others, the breakdown as a Sankey
//! diagram), and the lines and bars they are drawn with: each point's range over its
//! seeds as an error bar (a whisker on a bar), the design's own value marked, every
//! series in the legend with its own colour, marker and dash pattern.

use super::sankey::sankey;
use super::{
    dash, legend, legend_rows, message, plain, range, short, svg, whole, LegendEntry, PlotError,
    PlotResult, Swatch, TableView, FONT, PALETTE,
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

/// One line of a chart: its name, its points, each point's range over the seeds, its
/// bound, and the x of its points with no feasible strategy.
#[derive(Debug, Clone, Default)]
struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    ranges: Vec<Option<(f64, f64)>>,
    bound: Vec<(f64, f64)>,
    infeasible_x: Vec<f64>,
}

/// What a chart marks besides its series: the design's own x, and whether its bars are
/// ranges over seeds (how many).
#[derive(Debug, Clone, Default)]
struct Marks {
    current: Option<(f64, String)>,
    seeds: usize,
    /// Whether the chart has its legend strip.
    legend: bool,
}

/// Lines with markers, one per series, each with its own colour, marker and dash
/// pattern; each point's range over the seeds as a vertical bar; each series' bound
/// dashed thin in its colour; its points with no feasible strategy as crosses along the
/// bottom at their x (red for a lone line, else in its colour); the design's own x as a
/// dashed vertical line. A legend strip of its own under the chart names every series
/// (one with no feasible point too, with its cross), the bars, the bound and the mark,
/// and says which series coincide.
#[allow(clippy::too_many_arguments)]
fn lines<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    marks: &Marks,
    whole_axes: Whole,
) -> PlotResult {
    let all = || {
        series.iter().flat_map(|s| {
            s.points
                .iter()
                .copied()
                .chain(s.bound.iter().copied())
                .chain(s.ranges.iter().zip(&s.points).flat_map(|(r, p)| {
                    r.map(|(lo, hi)| [(p.0, lo), (p.0, hi)])
                        .into_iter()
                        .flatten()
                }))
        })
    };
    let infeasible = || series.iter().flat_map(|s| s.infeasible_x.iter().copied());
    if all().next().is_none() && infeasible().next().is_none() {
        return message(root, &format!("{title}: no points"));
    }
    let lone = series.len() == 1;
    let colour = |k: usize| PALETTE[k % PALETTE.len()];
    let mut entries: Vec<LegendEntry> = Vec::new();
    if !lone {
        for (k, s) in series.iter().enumerate() {
            // A curve lying on an earlier one says so: the chart cannot show it apart.
            let same = series[..k]
                .iter()
                .find_map(|o| {
                    let (close, shared) = crate::study::coincide(&o.points, &s.points)?;
                    Some(format!(
                        " ({})",
                        crate::study::coincide_words(close, shared, &o.name)
                    ))
                })
                .unwrap_or_default();
            if s.points.is_empty() {
                entries.push((
                    format!("{}: no feasible strategy", s.name),
                    colour(k),
                    Swatch::Cross,
                ));
            } else {
                entries.push((format!("{}{same}", s.name), colour(k), Swatch::Line(k, k)));
            }
        }
    }
    let ranged = series
        .iter()
        .flat_map(|s| s.ranges.iter().flatten())
        .any(|(lo, hi)| hi > lo);
    if marks.seeds > 1 {
        entries.push((
            format!(
                "bars: the range over {} seeds{}",
                marks.seeds,
                if ranged { "" } else { " (they agree)" }
            ),
            RGBColor(60, 60, 60),
            Swatch::Bar,
        ));
    }
    if series.iter().any(|s| !s.bound.is_empty()) {
        entries.push((
            "dashed: the DP estimate of the best any strategy can score".into(),
            RGBColor(120, 120, 120),
            Swatch::Dashed,
        ));
    }
    if infeasible().next().is_some() && (lone || series.iter().any(|s| !s.points.is_empty())) {
        entries.push((
            if lone {
                "no feasible strategy".to_string()
            } else {
                "×: no feasible strategy (in its line's colour)".to_string()
            },
            if lone {
                INFEASIBLE
            } else {
                RGBColor(60, 60, 60)
            },
            Swatch::Cross,
        ));
    }
    if let Some((_, text)) = &marks.current {
        entries.push((text.clone(), BLACK, Swatch::Mark));
    }
    if !marks.legend {
        entries.clear();
    }
    let (w, h) = root.dim_in_pixel();
    let strip = if entries.is_empty() {
        0
    } else {
        4 + 16 * legend_rows(&entries, w as f64).len() as u32
    };
    let (plot, strip_area) = root.split_vertically(h.saturating_sub(strip));
    let current_x = marks
        .current
        .as_ref()
        .map(|c| c.0)
        .filter(|x| x.is_finite());
    let xs = || all().map(|p| p.0).chain(infeasible()).chain(current_x);
    let (mut x0, mut x1) = range(xs(), false);
    if whole_axes.x {
        let lo = xs().fold(f64::INFINITY, f64::min);
        let hi = xs().fold(f64::NEG_INFINITY, f64::max);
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
    // The design's own value, under the data.
    if let Some(x) = current_x {
        chart.draw_series(DashedLineSeries::new(
            [(x, y0), (x, y1)],
            5,
            4,
            BLACK.mix(0.7).stroke_width(1),
        ))?;
    }
    // Each series' crosses a little above the last one's, so that two series with no
    // strategy at the same x both show.
    let mut crossed = 0;
    for (k, s) in series.iter().enumerate() {
        let y_cross = y0 + (0.04 + 0.035 * crossed as f64) * (y1 - y0);
        if !s.infeasible_x.is_empty() {
            crossed += 1;
        }
        let c = colour(k);
        // The line breaks where a point between two others found no feasible strategy.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (i, &p) in s.points.iter().enumerate() {
            let gap = i > 0
                && s.infeasible_x
                    .iter()
                    .any(|&x| (x - s.points[i - 1].0) * (x - p.0) < 0.0);
            if gap {
                runs.push(Vec::new());
            }
            if let Some(r) = runs.last_mut() {
                r.push(p);
            }
        }
        let (on, off) = dash(k);
        for run in runs {
            if on == 0 || lone {
                chart.draw_series(LineSeries::new(run, c.stroke_width(2)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(run, on, off, c.stroke_width(2)))?;
            }
        }
        // Each point's range over the seeds: a bar with caps.
        for (p, r) in s.points.iter().zip(&s.ranges) {
            if let Some((lo, hi)) = *r {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(p.0, lo), (p.0, hi)],
                    c.stroke_width(1),
                )))?;
                for y in [lo, hi] {
                    chart.draw_series(std::iter::once(
                        EmptyElement::at((p.0, y))
                            + PathElement::new(vec![(-3, 0), (3, 0)], c.stroke_width(1)),
                    ))?;
                }
            }
        }
        let m = if lone { 0 } else { k };
        let style = if (m / 3) % 2 == 0 {
            c.filled()
        } else {
            c.stroke_width(1)
        };
        match m % 3 {
            0 => {
                chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 3, style)))?;
            }
            1 => {
                chart.draw_series(s.points.iter().map(|&p| TriangleMarker::new(p, 4, style)))?;
            }
            _ => {
                chart.draw_series(
                    s.points
                        .iter()
                        .map(|&p| EmptyElement::at(p) + Rectangle::new([(-3, -3), (3, 3)], style)),
                )?;
            }
        }
        // The series' bound, dashed in its colour: how far above the search a strategy
        // could still score.
        if !s.bound.is_empty() {
            chart.draw_series(DashedLineSeries::new(
                s.bound.clone(),
                5,
                4,
                c.mix(0.8).stroke_width(1),
            ))?;
        }
        let cross = if lone { INFEASIBLE } else { c };
        chart.draw_series(
            s.infeasible_x
                .iter()
                .map(|&x| Cross::new((x, y_cross), 4, cross.stroke_width(2))),
        )?;
    }
    if !entries.is_empty() {
        legend(&strip_area, &entries)?;
    }
    Ok(())
}

/// Horizontal bars with their labels and values, each with its range over the seeds as
/// a whisker; an item without a value (no feasible strategy) is named as such, in red,
/// with no bar. With `zero_note`, the zero line says what it is (the baseline).
fn bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    items: &[Bar],
    zero_note: Option<&str>,
) -> PlotResult {
    let items: Vec<Bar> = items
        .iter()
        .map(|b| Bar {
            value: b.value.filter(|v| v.is_finite()),
            ..b.clone()
        })
        .collect();
    if items.is_empty() {
        return message(root, &format!("{title}: nothing to draw"));
    }
    let n = items.len();
    let extents = items.iter().flat_map(|b| {
        b.value
            .into_iter()
            .chain(b.range.into_iter().flat_map(|(lo, hi)| [lo, hi]))
    });
    let (x0, x1) = range(extents, true);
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
    chart.draw_series(items.iter().enumerate().filter_map(|(i, b)| {
        let v = b.value?;
        let top = (n - 1 - i) as f64;
        let c = if v < 0.0 { PALETTE[2] } else { PALETTE[1] };
        Some(Rectangle::new(
            [(0.0, top + 0.18), (v, top + 0.82)],
            c.mix(0.55).filled(),
        ))
    }))?;
    // Each bar's range over the seeds: a whisker across its middle.
    for (i, b) in items.iter().enumerate() {
        let Some((lo, hi)) = b.range.filter(|_| b.value.is_some()) else {
            continue;
        };
        let y = (n - 1 - i) as f64 + 0.5;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(lo, y), (hi, y)],
            BLACK.stroke_width(1),
        )))?;
        for x in [lo, hi] {
            chart.draw_series(std::iter::once(
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, -4), (0, 4)], BLACK.stroke_width(1)),
            ))?;
        }
    }
    chart.draw_series(items.iter().enumerate().map(|(i, b)| {
        let top = (n - 1 - i) as f64;
        let (text, colour) = match b.value {
            Some(v) => (format!("{}: {}", b.label, short(v)), BLACK),
            None => (format!("{}: no feasible strategy", b.label), INFEASIBLE),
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
    if let Some(note) = zero_note {
        chart.draw_series(std::iter::once(Text::new(
            note.to_string(),
            (0.0, 0.02),
            (FONT, 10).into_font().color(&RGBColor(90, 90, 90)),
        )))?;
    }
    Ok(())
}

/// One bar: its label, its value and its range over the seeds.
#[derive(Debug, Clone)]
struct Bar {
    label: String,
    value: Option<f64>,
    range: Option<(f64, f64)>,
}

/// The chart of a study table on `root` (cleared first), as its study's
/// [`PlotSpec`] says; a table of a study this build does not know is drawn as bars of its
/// first column.
pub fn study<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, t: &TableView) -> PlotResult {
    root.fill(&WHITE)?;
    match Study::from_name(&t.study) {
        Ok(s) => match s.plot() {
            PlotSpec::Lines(l) => line_chart(root, t, &l, true),
            PlotSpec::Panels(upper_spec, lower_spec) => {
                // One legend, the upper panel's: the lower shares its x and its marks.
                let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
                line_chart(&upper, t, &upper_spec, true)?;
                line_chart(&lower, t, &lower_spec, false)
            }
            PlotSpec::Bars {
                title,
                y_label,
                items,
            } => {
                // Bars of changes from a baseline left out: their zero is the baseline.
                let zero = match items {
                    BarItems::EachRow { skip: Some(b), .. } => {
                        Some(format!("0: the {b}, this design"))
                    }
                    _ => None,
                };
                bars(
                    root,
                    &t.words(title),
                    &t.words(y_label),
                    &bar_items(t, &items)?,
                    zero.as_deref(),
                )
            }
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
                sankey(root, &t.words(title), &links)
            }
            PlotSpec::Polar(p) => super::polar::polar(root, t, &p),
        },
        Err(_) => {
            // A study this build does not chart: its first column, in that column's unit.
            let name = t.columns.first().cloned().unwrap_or_default();
            let items: Vec<Bar> = t
                .labels
                .iter()
                .enumerate()
                .map(|(r, l)| Bar {
                    label: l.clone(),
                    value: value(t, r, 0),
                    range: None,
                })
                .collect();
            bars(
                root,
                &format!("{} study", t.study),
                &name.replace('_', " "),
                &items,
                None,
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

/// Row `r`'s range over the seeds of column `c` (its `…_min` and `…_max`), if the table
/// has it.
fn seed_range(t: &TableView, r: usize, c: &str) -> Option<(f64, f64)> {
    let lo = value(t, r, t.col(&format!("{c}_min"))?)?;
    let hi = value(t, r, t.col(&format!("{c}_max"))?)?;
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// One chart of lines as a [`LinesSpec`] says: one line, or one per group of rows whose
/// labels agree but for their last word, each with its seeds' ranges and its bounds when
/// the spec names them; with its legend strip when `legend`.
fn line_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &TableView,
    spec: &LinesSpec,
    legend: bool,
) -> PlotResult {
    let (x, y) = (col(t, spec.x)?, col(t, spec.y)?);
    let whole = Whole {
        x: spec.whole.0,
        y: spec.whole.1,
    };
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    if spec.grouped {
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
    } else {
        groups.push((spec.name.into(), (0..t.rows.len()).collect()));
    }
    // Each curve's bounds (a table without the column draws none).
    let bound = spec.bound.and_then(|b| t.col(b));
    let series: Vec<Series> = groups
        .into_iter()
        .map(|(name, rows)| {
            let with_point: Vec<usize> = rows
                .iter()
                .copied()
                .filter(|&r| !t.xy(x, y, &[r]).is_empty())
                .collect();
            Series {
                name,
                points: t.xy(x, y, &rows),
                ranges: with_point
                    .iter()
                    .map(|&r| seed_range(t, r, spec.y))
                    .collect(),
                bound: bound.map_or_else(Vec::new, |c| t.xy(x, c, &rows)),
                infeasible_x: infeasible(t, x, y, &rows),
            }
        })
        .collect();
    let marks = Marks {
        current: t.current.as_ref().map(|c| (c.x, c.text.clone())),
        seeds: t.seeds,
        legend,
    };
    lines(
        root,
        &t.words(spec.title),
        &t.words(spec.x_label),
        &t.words(spec.y_label),
        &series,
        &marks,
        whole,
    )
}

/// The bars a [`BarItems`] names: one per row of a column, or the first row's columns,
/// each with its range over the seeds; the design's own row says so.
fn bar_items(t: &TableView, items: &BarItems) -> Result<Vec<Bar>, PlotError> {
    let own = t.current.as_ref().and_then(|c| c.row);
    Ok(match *items {
        BarItems::EachRow { column, skip } => {
            let y = col(t, column)?;
            t.labels
                .iter()
                .enumerate()
                .filter(|(_, l)| Some(l.as_str()) != skip)
                .map(|(r, l)| Bar {
                    label: if own == Some(r) {
                        format!("{l} (this design)")
                    } else {
                        l.clone()
                    },
                    value: value(t, r, y),
                    range: seed_range(t, r, column),
                })
                .collect()
        }
        BarItems::FirstRow(list) => list
            .iter()
            .map(|(label, column)| {
                Ok(Bar {
                    label: label.to_string(),
                    value: value(t, 0, col(t, column)?),
                    range: seed_range(t, 0, column),
                })
            })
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
