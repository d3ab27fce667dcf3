//! The wind study's polar chart: the score in each wind as a share of the calm score,
//! against the direction the wind blows from (north up, east right, as a compass), one
//! closed line per wind speed re-optimised (solid) and one per speed with the calm plan
//! kept (dashed), a cross where the kept plan misses the lap-time limit; the calm score is
//! the 100 % ring.

use super::{dash, legend, legend_rows, message, LegendEntry, PlotResult, Swatch, TableView};
use super::{FONT, PALETTE};
use crate::study::PolarSpec;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Compass names of the eight directions a wind study sweeps, from north clockwise.
const COMPASS: [&str; 8] = ["N", "NE", "E", "SE", "S", "SW", "W", "NW"];

/// One closed line of the chart: its name, whether dashed, its colour, its (direction in
/// degrees, % of calm) points and whether each meets the rules.
struct Ring {
    name: String,
    dashed: bool,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
    valid: Vec<bool>,
}

/// The colour of a kept plan that misses the lap-time limit.
const MISSES: RGBColor = RGBColor(198, 40, 40);

/// The polar chart of a wind study's table on `root`.
pub(super) fn polar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &TableView,
    spec: &PolarSpec,
) -> PlotResult {
    let title = t.words(spec.title);
    let (Some(cs), Some(cd), Some(co), Some(ck)) = (
        t.col(spec.speed),
        t.col(spec.direction),
        t.col(spec.optimised),
        t.col(spec.kept),
    ) else {
        return message(root, &format!("{title}: the table lacks its wind columns"));
    };
    let at = |r: usize, c: usize| t.rows.get(r).and_then(|row| row.get(c).copied().flatten());
    let Some(calm) = (0..t.rows.len())
        .find(|&r| at(r, cs) == Some(0.0))
        .and_then(|r| at(r, co))
        .filter(|v| *v > 0.0)
    else {
        return message(root, &format!("{title}: no calm score to compare with"));
    };
    let mut speeds: Vec<f64> = (0..t.rows.len())
        .filter_map(|r| at(r, cs))
        .filter(|s| *s > 0.0)
        .collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let cv = t.col(spec.kept_valid);
    let mut rings = Vec::new();
    for (k, &s) in speeds.iter().enumerate() {
        for (dashed, c, what) in [(false, co, "re-optimised"), (true, ck, "calm plan kept")] {
            let mut points: Vec<(f64, f64, bool)> = (0..t.rows.len())
                .filter(|&r| at(r, cs) == Some(s))
                .filter_map(|r| {
                    let ok = !dashed || cv.and_then(|v| at(r, v)) != Some(0.0);
                    Some((at(r, cd)?, 100.0 * at(r, c)? / calm, ok))
                })
                .filter(|(d, p, _)| d.is_finite() && p.is_finite())
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            rings.push(Ring {
                name: format!("{s} m/s, {what}"),
                dashed,
                colour: PALETTE[k % PALETTE.len()],
                valid: points.iter().map(|p| p.2).collect(),
                points: points.iter().map(|p| (p.0, p.1)).collect(),
            });
        }
    }
    let any_miss = rings.iter().any(|r| r.valid.contains(&false));
    let values = || rings.iter().flat_map(|r| r.points.iter().map(|p| p.1));
    let lo = values().fold(100.0f64, f64::min);
    let hi = values().fold(100.0f64, f64::max);
    // Rings every 2, 5 or 10 % from a round number below the least value.
    let step = [1.0, 2.0, 5.0, 10.0, 20.0]
        .into_iter()
        .find(|s| (hi - lo) / s <= 5.0)
        .unwrap_or(50.0);
    let r_lo = (lo / step).floor() * step - step;
    let r_hi = (hi / step).ceil() * step;

    let entries: Vec<LegendEntry> = std::iter::once((
        "calm (100 %)".to_string(),
        RGBColor(90, 90, 90),
        Swatch::Dashed,
    ))
    .chain(rings.iter().map(|r| {
        (
            r.name.clone(),
            r.colour,
            Swatch::Line(usize::from(r.dashed), 0),
        )
    }))
    .chain(any_miss.then(|| {
        (
            "calm plan misses the lap-time limit".to_string(),
            MISSES,
            Swatch::Cross,
        )
    }))
    .collect();
    let (w, h) = root.dim_in_pixel();
    let legend_h = 18 * legend_rows(&entries, w as f64).len() as u32 + 6;
    let (chart, strip) = root.split_vertically(h.saturating_sub(legend_h));
    legend(&strip, &entries)?;
    chart.draw(&Text::new(title, (10, 6), (FONT, 14).into_font()))?;
    let (cw, ch) = chart.dim_in_pixel();
    let cx = cw as f64 / 2.0;
    let cy = 24.0 + (ch as f64 - 24.0) / 2.0;
    let radius = ((cw as f64).min(ch as f64 - 24.0) / 2.0 - 26.0).max(10.0);
    let px = |deg: f64, pct: f64| -> (i32, i32) {
        let r = radius * ((pct - r_lo) / (r_hi - r_lo)).clamp(0.0, 1.0);
        let a = deg.to_radians();
        (
            (cx + r * crate::math::sin(a)).round() as i32,
            (cy - r * crate::math::cos(a)).round() as i32,
        )
    };
    let grid = RGBColor(215, 215, 215);
    let mut ring_value = r_lo + step;
    while ring_value <= r_hi + 1e-9 {
        let pts: Vec<(i32, i32)> = (0..=72).map(|k| px(5.0 * k as f64, ring_value)).collect();
        let style = if (ring_value - 100.0).abs() < 1e-9 {
            RGBColor(90, 90, 90).stroke_width(1)
        } else {
            grid.stroke_width(1)
        };
        chart.draw(&PathElement::new(pts, style))?;
        let (x, y) = px(0.0, ring_value);
        chart.draw(&Text::new(
            format!("{ring_value:.0} %"),
            (x + 3, y + 1),
            (FONT, 10).into_font().color(&RGBColor(110, 110, 110)),
        ))?;
        ring_value += step;
    }
    for (k, name) in COMPASS.iter().enumerate() {
        let deg = 45.0 * k as f64;
        chart.draw(&PathElement::new(
            vec![px(deg, r_lo), px(deg, r_hi)],
            grid.stroke_width(1),
        ))?;
        let a = deg.to_radians();
        let (x, y) = (
            cx + (radius + 14.0) * crate::math::sin(a),
            cy - (radius + 14.0) * crate::math::cos(a),
        );
        chart.draw(&Text::new(
            (*name).to_string(),
            (x.round() as i32 - 6, y.round() as i32 - 6),
            (FONT, 11).into_font(),
        ))?;
    }
    for ring in &rings {
        if ring.points.is_empty() {
            continue;
        }
        let mut pts: Vec<(i32, i32)> = ring.points.iter().map(|&(d, p)| px(d, p)).collect();
        pts.push(pts[0]);
        let style = ring.colour.stroke_width(2);
        if ring.dashed {
            let (on, off) = dash(1);
            for seg in pts.windows(2) {
                dashed_segment(&chart, seg[0], seg[1], on, off, style)?;
            }
        } else {
            chart.draw(&PathElement::new(pts.clone(), style))?;
        }
        for (p, ok) in pts.iter().zip(&ring.valid) {
            if *ok {
                chart.draw(&Circle::new(*p, 2, ring.colour.filled()))?;
            } else {
                chart.draw(&Cross::new(*p, 4, MISSES.stroke_width(2)))?;
            }
        }
    }
    Ok(())
}

/// A dashed segment from `a` to `b` in pixels: `on` px drawn, `off` px left out.
fn dashed_segment<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    on: u32,
    off: u32,
    style: ShapeStyle,
) -> PlotResult {
    let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1.0 || on == 0 {
        area.draw(&PathElement::new(vec![a, b], style))?;
        return Ok(());
    }
    let period = f64::from(on + off.max(1));
    let mut s = 0.0;
    while s < len {
        let e = (s + f64::from(on)).min(len);
        let p = |u: f64| {
            (
                (a.0 as f64 + dx * u / len).round() as i32,
                (a.1 as f64 + dy * u / len).round() as i32,
            )
        };
        area.draw(&PathElement::new(vec![p(s), p(e)], style))?;
        s += period;
    }
    Ok(())
}
