//! How sure the plan is, drawn: the attempt's time and the score over the attempts drawn
//! (`crate::robustness`), each a histogram; the time's bars past the limit in red with the
//! limit a line, the plan as planned a dashed line on both.

use super::{message, svg, PlotError, PlotResult, FONT, PALETTE};
use crate::robustness::{Bin, RobustnessChart};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The colour of the attempts that run out of time.
const OVER: RGBColor = RGBColor(198, 40, 40);

/// One histogram on `area`: `bins` against `x_desc`, a bar red where `red(bin)`, solid
/// lines at `limits`, dashed at `planned`.
fn bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    bins: &[Bin],
    red: &dyn Fn(&Bin) -> bool,
    limit: Option<f64>,
    planned: f64,
) -> PlotResult {
    let Some(first) = bins.first() else {
        return message(area, &format!("{title}: no attempts drawn"));
    };
    let last = bins.last().copied().unwrap_or(*first);
    let planned = Some(planned).filter(|p| p.is_finite());
    let mut x0 = planned.map_or(first.from, |p| first.from.min(p));
    let mut x1 = planned.map_or(last.to, |p| last.to.max(p));
    if let Some(l) = limit.filter(|l| l.is_finite()) {
        x0 = x0.min(l);
        x1 = x1.max(l);
    }
    if x1 - x0 <= 1e-9 {
        x0 -= 1.0;
        x1 += 1.0;
    }
    let pad = 0.04 * (x1 - x0);
    let most = bins.iter().map(|b| b.count).max().unwrap_or(1).max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 12))
        .margin(6)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), 0.0..most * 1.1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("attempts")
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, 10))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    chart.draw_series(bins.iter().map(|b| {
        let colour = if red(b) { OVER } else { PALETTE[0] };
        // A single bar of equal values gets a visible width.
        let (from, to) = if b.to > b.from {
            (b.from, b.to)
        } else {
            (b.from - pad / 2.0, b.from + pad / 2.0)
        };
        Rectangle::new(
            [(from, 0.0), (to, b.count as f64)],
            colour.mix(0.8).filled(),
        )
    }))?;
    if let Some(l) = limit.filter(|l| l.is_finite()) {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(l, 0.0), (l, most * 1.1)],
                OVER.stroke_width(2),
            )))?
            .label("the time limit")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], OVER.stroke_width(2)));
    }
    if let Some(planned) = planned {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(planned, 0.0), (planned, most * 1.1)],
                5,
                4,
                PALETTE[1].stroke_width(2),
            ))?
            .label("as planned")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], PALETTE[1].stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .label_font((FONT, 10))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// The two histograms side by side on `root`: the attempt's time, then the score.
pub fn robustness_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &RobustnessChart,
) -> PlotResult {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w / 2);
    let limit = c.time_limit_s;
    bars(
        &left,
        &format!("The attempt's time over {} attempts drawn", c.samples),
        "attempt time, s",
        &c.time_bins,
        &|b| b.to > limit && b.from >= limit,
        Some(limit),
        c.nominal_time_s,
    )?;
    bars(
        &right,
        "The score over the same attempts",
        &format!("score, {}", c.score_unit),
        &c.score_bins,
        &|_| false,
        None,
        c.nominal_score,
    )
}

/// The histograms (see [`robustness_chart`]) as an SVG document.
pub fn robustness_svg(c: &RobustnessChart, width: u32, height: u32) -> Result<String, PlotError> {
    svg(width, height, |root| robustness_chart(root, c))
}
