//! Regeneration: mechanical against regenerative braking, and what an ideal regenerative
//! brake could return (the seed's §4.3.5).

use super::{g, h2, km, num, point, BarItems, Body, PlotSpec, PointResult, Rows, StudyDef};
use crate::design::Design;
use crate::optimize::GaSettings;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "regen",
    title: "regeneration",
    points,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Bars {
        title: "Regeneration: hydrogen per lap",
        y_label: "hydrogen, g/lap",
        items: BarItems::EachRow {
            column: "hydrogen_g",
            skip: None,
        },
    },
    current: |d, _| {
        let on = d.powertrain.regeneration;
        Some((
            if on { 1.0 } else { 0.0 },
            format!(
                "this design: {} braking",
                if on { "regenerative" } else { "mechanical" }
            ),
        ))
    },
    sweep: None,
    choice: true,
    usable: true,
};

fn points(base: &Design, ga: &GaSettings, _: Option<[f64; 2]>) -> Vec<super::Point> {
    let mut d = base.clone();
    d.powertrain.regeneration = true;
    vec![
        point(
            "mechanical braking".into(),
            base.clone(),
            ga.clone(),
            vec![("regeneration", 0.0)],
        ),
        point(
            "regenerative braking".into(),
            d,
            ga.clone(),
            vec![("regeneration", 1.0)],
        ),
    ]
}

fn table(results: &[PointResult]) -> Body {
    let rows: Vec<Vec<Option<f64>>> = results
        .iter()
        .map(|r| {
            let ideal = g(r, |l| {
                100.0 * l.energy_j.mechanical_braking / l.energy_j.motor_input.max(1e-9)
            });
            let regen = g(r, |l| {
                100.0 * l.energy_j.regen_at_wheel / l.energy_j.motor_input.max(1e-9)
            });
            vec![
                Some(r.params[0].1),
                h2(r),
                km(r),
                g(r, |l| l.energy_j.mechanical_braking),
                ideal,
                regen,
            ]
        })
        .collect();
    let mut findings = Vec::new();
    if let Some(s) = rows.first().and_then(|r| r[4]) {
        findings.push(format!("an ideal regenerative brake would return at most {s:.2} % of the motor's input energy (the seed: under 3 %)"));
    }
    Body {
        columns: vec![
            "regeneration",
            "hydrogen_g",
            "km_per_m3",
            "mechanical_braking_j",
            "ideal_regen_share_pct",
            "regen_at_wheel_share_pct",
        ],
        rows,
        findings,
        labels: None,
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let h2 = t.col("hydrogen_g");
    if let Some((i, g)) = t.least(h2) {
        let other = 1 - i.min(1);
        out.push(format!(
            "least hydrogen with {}: {} g per lap{}",
            t.label(i),
            num(g),
            if t.rows.len() > 1 {
                t.spread_clause(i, other, "hydrogen_g")
            } else {
                String::new()
            }
        ));
    }
    if let (Some(a), Some(b)) = (t.at(0, h2), t.at(1, h2)) {
        out.push(format!(
            "regenerative braking changes hydrogen by {:+.2} % (re-optimised){}",
            100.0 * (b - a) / a,
            t.spread_clause(0, 1, "hydrogen_g")
        ));
    }
    out
}
