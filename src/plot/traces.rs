//! The live traces of a lap (speed; motor and fuel-cell power; supercapacitor energy)
//! against distance or time, with the optimiser's overlay, a logged speed and a pinned
//! baseline, and their layout in pixels (the pointer's mapping, the legends).

use super::sankey::label_width_px;
use super::{message, range, PlotError, PlotResult, FONT, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// A line of the traces: its column, colour and legend name.
type TraceLine = (&'static str, RGBColor, &'static str);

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
) -> Result<Vec<&'static str>, PlotError> {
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
) -> Result<Vec<&'static str>, PlotError> {
    traces_marked(root, lap, x, overlay, logged_kmh, baseline, &[])
}

/// Something the driver did against the plan, for the speed trace: where the log has it,
/// m from the lap line, where the plan has it (none for a current held off the plan's),
/// and a few words (the debrief's, `crate::plan::debrief`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceMark {
    /// Where the log has it, m.
    pub position_m: f64,
    /// Where the plan has it, m.
    #[serde(default)]
    pub plan_m: Option<f64>,
    /// What it is, in words.
    pub label: String,
}

/// Colour of what the driver did against the plan (as on the map).
pub const DEBRIEF_COLOUR: RGBColor = RGBColor(106, 27, 154);

/// `position_m` on the x axis `x` of `lap` (the time there for `time_s`, interpolated
/// between nodes).
fn x_of(lap: &dyn Columns, x: &str, position_m: f64) -> Option<f64> {
    if x == "position_m" {
        return Some(position_m);
    }
    let (ps, xs) = (lap.get("position_m")?, lap.get(x)?);
    // A place past the end of the trace (a lap that stalled) is not on it.
    if ps.last().is_none_or(|last| position_m > *last) {
        return None;
    }
    let k = ps.partition_point(|p| *p < position_m);
    match k {
        0 => xs.first().copied(),
        k if k >= ps.len() => xs.last().copied(),
        k => {
            let (p0, p1) = (ps[k - 1], ps[k]);
            let f = if p1 > p0 {
                (position_m - p0) / (p1 - p0)
            } else {
                0.0
            };
            Some(xs[k - 1] + f * (xs[k] - xs[k - 1]))
        }
    }
}

/// [`traces_with_baseline`] with what the driver did against the plan marked on the speed
/// panel: a line where the log has each thing, a dashed one where the plan has it, and its
/// words at the top.
pub fn traces_marked<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lap: &dyn Columns,
    x: &str,
    overlay: Option<&dyn Columns>,
    logged_kmh: Option<&[f64]>,
    baseline: Option<&dyn Columns>,
    marks: &[TraceMark],
) -> Result<Vec<&'static str>, PlotError> {
    let mut drawn = vec!["simulated"];
    root.fill(&WHITE)?;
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
    let xs = lap.get(x).ok_or_else(|| PlotError::MissingTraceColumn {
        column: x.to_string(),
    })?;
    // A lap that never leaves the line has nothing to draw against: say so, rather than
    // draw axes from 0 to 0.
    if xs.len() < 2 || xs.last().is_none_or(|&v| v < 1e-6) {
        message(
            root,
            "No lap to draw: the car does not leave the line. Start a motoring section at 0 m.",
        )?;
        return Ok(Vec::new());
    }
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
        // The panel's title and its legend sit in a header above the plotting area, so
        // that neither covers a line (a legend in the corner hid the last 150 m).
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
        let text = if k == 0 && !marks.is_empty() {
            format!("{text} (purple: what the driver did; dashed: the plan)")
        } else {
            text
        };
        // With a log, the speed panel's entries are the simulated and the logged speed.
        let entries: Vec<(RGBColor, &str)> = if logged.is_some() {
            vec![(lines[0].1, "simulated"), (LOGGED_COLOUR, "logged")]
        } else {
            lines.iter().map(|(_, c, n)| (*c, *n)).collect()
        };
        let names: Vec<&str> = entries.iter().map(|(_, n)| *n).collect();
        let width = area.dim_in_pixel().0 as f64;
        let legend = trace_legend_layout(&text, &names, width);
        let header = trace_header_px(&legend);
        let mut chart = ChartBuilder::on(area)
            .margin_left(6)
            .margin_right(TRACE_RIGHT_PX)
            .margin_top(header as u32)
            .x_label_area_size(if last { axis } else { 0 })
            .y_label_area_size(TRACE_LEFT_PX - 6)
            .build_cartesian_2d(0.0..x_max, y0..y1)?;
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
        mesh.draw()?;
        if let Some(bx) = baseline.and_then(|b| b.get(x)) {
            for (name, colour, _) in lines.iter() {
                if let Some(y) = baseline.and_then(|b| b.get(name)) {
                    chart.draw_series(LineSeries::new(
                        bx.iter()
                            .copied()
                            .zip(y.iter().copied())
                            .filter(|(xv, _)| *xv <= x_max),
                        colour.mix(0.3).stroke_width(3),
                    ))?;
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
            chart.draw_series(runs.iter().filter(|r| r.len() > 1).map(|r| {
                let mut pts: Vec<(f64, f64)> = r.iter().map(|&i| (xs[i], logged[i])).collect();
                pts.extend(r.iter().rev().map(|&i| (xs[i], sim[i])));
                Polygon::new(pts, LOGGED_COLOUR.mix(0.22).filled())
            }))?;
        }
        for ((_, colour, _), y) in lines.iter().zip(&ys) {
            chart.draw_series(LineSeries::new(
                xs.iter().copied().zip(y.iter().copied()),
                colour.stroke_width(1),
            ))?;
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
            for seg in segs.into_iter().filter(|s| !s.is_empty()) {
                chart.draw_series(LineSeries::new(seg, LOGGED_COLOUR.stroke_width(1)))?;
            }
            drawn.push("logged");
        }
        if let Some(ox) = ox {
            for ((_, colour, _), y) in lines.iter().zip(&os) {
                chart.draw_series(DashedLineSeries::new(
                    ox.iter().copied().zip(y.iter().copied()).step_by(3),
                    4,
                    3,
                    colour.mix(0.8).stroke_width(1),
                ))?;
            }
        }
        if k == 0 {
            for (j, m) in marks.iter().enumerate() {
                let Some(xm) = x_of(lap, x, m.position_m).filter(|v| *v <= x_max) else {
                    continue;
                };
                if let Some(xp) = m
                    .plan_m
                    .and_then(|p| x_of(lap, x, p))
                    .filter(|v| *v <= x_max)
                {
                    chart.draw_series(DashedLineSeries::new(
                        [(xp, y0), (xp, y1)],
                        3,
                        3,
                        DEBRIEF_COLOUR.mix(0.7).stroke_width(1),
                    ))?;
                }
                chart.draw_series(LineSeries::new(
                    [(xm, y0), (xm, y1)],
                    DEBRIEF_COLOUR.stroke_width(1),
                ))?;
                // Words at the top, staggered over three rows so neighbours do not overlap;
                // a mark in the right half has its words to its left.
                let width = 6 * m.label.chars().count() as i32;
                let dx = if xm > 0.5 * x_max { -width - 3 } else { 3 };
                chart.plotting_area().draw(
                    &(EmptyElement::at((xm, y1))
                        + Text::new(
                            m.label.clone(),
                            (dx, 2 + 11 * (j as i32 % 3)),
                            (FONT, 10).into_font().color(&DEBRIEF_COLOUR),
                        )),
                )?;
            }
        }
        let x_title = (TRACE_LEFT_PX + 4) as f64;
        area.draw(&Text::new(
            text.clone(),
            (x_title as i32, 6),
            (FONT, 11).into_font(),
        ))?;
        // The legend: a swatch and a name for every line of the panel.
        for ((colour, name), (x, y)) in entries.iter().zip(legend) {
            let (x, y) = (x as i32, y as i32);
            area.draw(&PathElement::new(
                vec![(x, y + 5), (x + 14, y + 5)],
                colour.stroke_width(3),
            ))?;
            area.draw(&Text::new(
                (*name).to_string(),
                (x + 18, y),
                (FONT, 11).into_font(),
            ))?;
        }
    }
    if baseline.is_some_and(|b| b.get(x).is_some()) {
        drawn.push("baseline");
    }
    Ok(drawn)
}

/// The height of a trace panel's header (its title and legend lines, above the plotting
/// area) for legend entries placed by [`trace_legend_layout`], px.
pub fn trace_header_px(legend: &[(f64, f64)]) -> f64 {
    legend.iter().map(|&(_, y)| y).fold(6.0, f64::max) + 15.0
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
