//! Time limit: hydrogen against the lap-time limit, the design's limit scaled from 0.9 to
//! 1.09: the price of a safety margin.

use super::{g, h2, km, num, point, Body, LinesSpec, PlotSpec, PointResult, Rows, StudyDef};
use crate::design::Design;
use crate::optimize::GaSettings;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "time-limit",
    title: "lap-time limit",
    points,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Lines(LinesSpec {
        title: "Hydrogen against the lap-time limit",
        x_label: "lap-time limit, s",
        y_label: "hydrogen, g/lap",
        x: "lap_time_limit_s",
        y: "hydrogen_g",
        name: "hydrogen",
        grouped: false,
        bound: None,
        whole: (false, false),
    }),
    current: |d, _| {
        let t = d.event.lap_time_limit_s;
        Some((t, format!("this design's limit: {t} s")))
    },
    sweep: None,
    choice: false,
    // The limit is the event's rule, not the design's choice.
    usable: false,
};

// The design's limit scaled: 0.9 to 1.09 (the seed's 310 s against 322.5 s is the 0.96
// point).
fn points(base: &Design, ga: &GaSettings, _: Option<[f64; 2]>) -> Vec<super::Point> {
    [0.90, 0.93, 0.96, 1.0, 1.04, 1.09]
        .iter()
        .map(|&f| (f * base.event.lap_time_limit_s * 10.0).round() / 10.0)
        .map(|t| {
            let mut d = base.clone();
            d.event.lap_time_limit_s = t;
            point(
                format!("limit {t} s"),
                d,
                ga.clone(),
                vec![("lap_time_limit_s", t)],
            )
        })
        .collect()
}

fn table(results: &[PointResult]) -> Body {
    Body {
        columns: vec!["lap_time_limit_s", "hydrogen_g", "km_per_m3", "lap_time_s"],
        rows: results
            .iter()
            .map(|r| vec![Some(r.params[0].1), h2(r), km(r), g(r, |l| l.lap_time_s)])
            .collect(),
        ..Body::default()
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let (limit, h2) = (t.col("lap_time_limit_s"), t.col("hydrogen_g"));
    let feasible: Vec<(usize, f64, f64)> = (0..t.rows.len())
        .filter_map(|i| Some((i, t.at(i, limit)?, t.at(i, h2)?)))
        .collect();
    if let (Some(a), Some(b)) = (feasible.first(), feasible.last()) {
        if feasible.len() > 1 {
            out.push(format!(
                "from a {} s to a {} s limit, hydrogen goes from {} g to {} g per lap ({:+.1} %){}",
                num(a.1),
                num(b.1),
                num(a.2),
                num(b.2),
                100.0 * (b.2 - a.2) / a.2,
                t.spread_clause(a.0, b.0, "hydrogen_g")
            ));
        }
    }
    out
}
