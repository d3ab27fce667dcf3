//! Traction: the optimum's peak tractive force against the grip on a dry and a wet road,
//! and what the one driven wheel's compensation drag costs (the seed's §4.3.7).

use super::breakdown::optimum;
use super::{g, num, BarItems, Body, PlotSpec, PointResult, Rows, StudyDef};

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "traction",
    title: "traction check",
    points: optimum,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Bars {
        title: "Traction: force at the driven wheel",
        y_label: "force, N",
        items: BarItems::FirstRow(&[
            ("peak tractive force", "peak_tractive_n"),
            ("grip available, dry road", "available_dry_n"),
            ("grip available, wet road", "available_wet_n"),
        ]),
    },
    current: |_, _| None,
    sweep: None,
    choice: false,
    usable: false,
};

fn table(results: &[PointResult]) -> Body {
    let rows: Vec<Vec<Option<f64>>> = results
        .iter()
        .map(|r| {
            vec![
                g(r, |l| l.traction.peak_tractive_n),
                g(r, |l| l.traction.peak_at_m),
                g(r, |l| l.traction.available_dry_n),
                g(r, |l| l.traction.available_wet_n),
                g(r, |l| 100.0 * l.energy_j.compensation / l.energy_j.motor_input),
            ]
        })
        .collect();
    let mut findings = Vec::new();
    if let Some(c) = rows.first().and_then(|r| r[4]) {
        findings.push(format!("one-driven-wheel compensation drag costs {c:.3} % of motor energy (the seed: below 0.06 %)"));
    }
    Body {
        columns: vec![
            "peak_tractive_n",
            "peak_at_m",
            "available_dry_n",
            "available_wet_n",
            "compensation_share_of_motor_pct",
        ],
        rows,
        findings,
        labels: None,
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let c = |n: &str| t.at(0, t.col(n));
    if let (Some(peak), Some(wet)) = (c("peak_tractive_n"), c("available_wet_n")) {
        out.push(format!(
            "peak tractive force {} N against {} N available on a wet road: {}",
            num(peak),
            num(wet),
            if peak <= wet {
                "no wheel spin"
            } else {
                "the wheel would spin"
            }
        ));
    }
    out
}
