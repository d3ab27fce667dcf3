//! Sections: the number of active sections 3…8 (or the range asked for; the last one
//! braking to the stop), with hydrogen and the fuel cell's power cycles (the seed's
//! Figure 4.2); the counts the search cannot tell apart are named as equal.

use super::spread::fig;
use super::{g, h2, km, point, Body, LinesSpec, PlotSpec, PointResult, Rows, StudyDef, Sweep};
use crate::design::Design;
use crate::optimize::GaSettings;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "sections",
    title: "number of sections",
    points,
    table,
    findings,
    // The points differ in the strategy's own form, which the one bound of the design does
    // not: a point far above it is the section count's answer, not a search that fell short.
    search_short: false,
    plot: PlotSpec::Panels(
        LinesSpec {
            title: "Hydrogen against the number of active sections",
            x_label: "",
            y_label: "hydrogen, g/lap",
            x: "sections",
            y: "hydrogen_g",
            name: "hydrogen",
            grouped: false,
            bound: None,
            whole: (true, false),
        },
        LinesSpec {
            title: "",
            x_label: "active sections (including the braking one)",
            y_label: "fuel-cell power cycles",
            x: "sections",
            y: "power_cycles",
            name: "power cycles",
            grouped: false,
            bound: None,
            whole: (true, true),
        },
    ),
    current,
    sweep: Some(SWEEP),
    choice: true,
    usable: true,
};

/// The section counts swept: 3 to 8; at most 2 to 20 (what the GA takes).
const SWEEP: Sweep = Sweep {
    column: "sections",
    plural: "section counts",
    what: "number of sections",
    words: section_words,
    default: [3.0, 8.0],
    step: 1.0,
    limits: [2.0, 20.0],
    extend_by: 4.0,
};

fn section_words(n: f64) -> String {
    format!("{n} sections")
}

/// The optimiser's own number of sections.
fn current(_: &Design, ga: &GaSettings) -> Option<(f64, String)> {
    Some((
        ga.sections as f64,
        format!("the optimiser's setting: {} sections", ga.sections),
    ))
}

/// When a sections study does not know its seeds' spread (one seed), points whose
/// hydrogen is within this many percent of the least are named as equal: about the GA's
/// spread from seed to seed (its gap to the bound over five seeds spans 0.1 % on the
/// default lap and up to 0.6 % on Silesia). With several seeds the measured spread decides.
pub const NEAR_PCT: f64 = 0.5;

fn points(base: &Design, ga: &GaSettings, range: Option<[f64; 2]>) -> Vec<super::Point> {
    SWEEP
        .values(range.unwrap_or(SWEEP.default))
        .into_iter()
        .map(|n| n as usize)
        .map(|n| {
            point(
                format!("{n} sections"),
                base.clone(),
                GaSettings {
                    sections: n,
                    ..ga.clone()
                },
                vec![("sections", n as f64)],
            )
        })
        .collect()
}

fn table(results: &[PointResult]) -> Body {
    Body {
        columns: vec![
            "sections",
            "hydrogen_g",
            "km_per_m3",
            "power_cycles",
            "motor_sections",
            "lap_time_s",
        ],
        rows: results
            .iter()
            .map(|r| {
                vec![
                    Some(r.params[0].1),
                    h2(r),
                    km(r),
                    g(r, |l| l.power_cycles as f64),
                    Some(r.params[0].1 - 1.0),
                    g(r, |l| l.lap_time_s),
                ]
            })
            .collect(),
        ..Body::default()
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let (h2, km, cycles) = (t.col("hydrogen_g"), t.col("km_per_m3"), t.col("power_cycles"));
    let Some((least, g)) = t.least(h2) else {
        return out;
    };
    out.push(format!(
        "least hydrogen with {}: {} g per lap{}{}{}",
        t.label(least),
        fig(g),
        t.seeds_note(least, "hydrogen_g"),
        t.at(least, km).map_or(String::new(), |k| format!(" ({} km/m³)", fig(k))),
        t.at(least, cycles).map_or(String::new(), |c| format!(
            ", {c:.0} fuel-cell power cycles"
        ))
    ));
    // Points this close are equal as far as the search can tell: name them, and which of
    // them switches the fuel cell least (the paper's reason for four sections). The
    // seeds' spread decides where it is known; else NEAR_PCT stands for it.
    let known = t.spread_known("hydrogen_g");
    let near: Vec<usize> = (0..t.rows.len())
        .filter(|&i| match t.at(i, h2) {
            None => false,
            Some(_) if i == least => true,
            Some(v) if !known => v <= g * (1.0 + NEAR_PCT / 100.0),
            Some(_) => matches!(t.versus(least, i, "hydrogen_g"), super::spread::Versus::Within(_)),
        })
        .collect();
    let fewest = near
        .iter()
        .filter_map(|&i| t.at(i, cycles).map(|c| (i, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let names: Vec<&str> = near.iter().map(|&i| t.label(i)).collect();
    let fewest_text = fewest.map_or(String::new(), |(i, c)| {
        format!(
            "; the fewest fuel-cell power cycles among them: {} ({c:.0})",
            t.label(i)
        )
    });
    if near.len() > 1 && !known {
        out.push(format!(
            "within {NEAR_PCT} % of the least, about the search's spread from seed to seed: {}{fewest_text}",
            names.join(", ")
        ));
    } else if near.len() > 1 {
        out.push(format!(
            "{} of the least (its seeds' range or theirs covers the difference): {}{fewest_text}",
            super::WITHIN_SPREAD,
            names.join(", ")
        ));
    } else if known {
        // A clear least: how far the next is, against the spread.
        let next = (0..t.rows.len())
            .filter(|&i| i != least)
            .filter_map(|i| t.at(i, h2).map(|v| (i, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((j, _)) = next {
            out.push(format!(
                "the least is clear of the others: {}",
                t.against(least, j, "hydrogen_g", "g", t.label(j))
                    .trim_start_matches("; ")
            ));
        }
    }
    out
}
