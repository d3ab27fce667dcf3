//! Gear: every catalogue motor × the overall gear ratios 3:1…16:1 (or the range asked
//! for) × both configurations (a battery car: its own), the score of each re-optimised (the seed's Figures 4.3 and
//! 4.4); the findings give each curve's best against its next ratio and the search's
//! spread, and name curves that lie on top of each other.

use super::spread::{coincide, fig, COINCIDE_PCT};
use super::{
    configuration_name, g, h2, km, point, Body, LinesSpec, PlotSpec, PointResult, Rows,
    StudyDef, Sweep,
};
use crate::design::{Component, Design};
use crate::optimize::GaSettings;
use crate::powertrain::Configuration;
use crate::transmission::TransmissionSpec;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "gear",
    title: "motors × gear ratios",
    points,
    table,
    findings,
    search_short: true,
    // One curve per motor and configuration (the label without its ratio), each with its
    // points' bounds.
    plot: PlotSpec::Lines(LinesSpec {
        title: "Score against overall gear ratio (each point re-optimised)",
        x_label: "gear ratio (motor turns per wheel turn)",
        y_label: "score, km/m³",
        x: "gear_ratio",
        y: "km_per_m3",
        name: "",
        grouped: true,
        bound: Some("bound_km_per_m3"),
        whole: (true, false),
    }),
    current,
    sweep: Some(SWEEP),
    choice: true,
    usable: true,
};

/// The overall ratios swept: 3:1 to 16:1 in whole steps; at most 1:1 to 30:1.
const SWEEP: Sweep = Sweep {
    column: "gear_ratio",
    plural: "gear ratios",
    what: "gear ratio",
    words: ratio_words,
    default: [3.0, 16.0],
    step: 1.0,
    limits: [1.0, 30.0],
    extend_by: 4.0,
};

/// A ratio as people write it (`12:1`, `7.5:1`).
pub(crate) fn ratio_words(r: f64) -> String {
    let r = (r * 100.0).round() / 100.0;
    format!("{r}:1")
}

/// The design's own overall ratio, with its motor and configuration.
fn current(d: &Design, _: &GaSettings) -> Option<(f64, String)> {
    let (n, _) = d.transmission.ratio_and_efficiency().ok()?;
    let motor = d.motor_spec().ok()?.id;
    Some((
        n,
        format!(
            "this design: {} ({motor}, {})",
            ratio_words(n),
            configuration_name(d.powertrain.configuration)
        ),
    ))
}

fn points(base: &Design, ga: &GaSettings, range: Option<[f64; 2]>) -> Vec<super::Point> {
    let ratios = SWEEP.values(range.unwrap_or(SWEEP.default));
    let mut v = Vec::new();
    // Every catalogue motor a gear ratio means something for (an in-wheel motor has none).
    // A hydrogen car both its configurations; a battery car its own (its bus is its pack).
    let battery = base.powertrain.configuration == Configuration::BatteryElectric;
    let configurations: &[Configuration] = if battery {
        &[Configuration::BatteryElectric]
    } else {
        &[Configuration::FuelCellActive, Configuration::ParallelHybrid]
    };
    for m in crate::motor::catalogue().into_iter().filter(|m| !m.in_wheel) {
        for &cfg in configurations {
            for &ratio in &ratios {
                let mut d = base.clone();
                d.motor = Component::Catalogue(m.id.clone());
                d.powertrain.configuration = cfg;
                d.transmission = TransmissionSpec::single(
                    ratio,
                    d.transmission
                        .ratio_and_efficiency()
                        .map(|x| x.1)
                        .unwrap_or(0.873),
                    d.transmission.inertia_kgm2,
                );
                if !battery {
                    d.powertrain.bus_voltage_v = m.rated_voltage_v;
                }
                let cfg_code = if cfg == Configuration::ParallelHybrid {
                    1.0
                } else {
                    0.0
                };
                v.push(point(
                    format!(
                        "{} {} {}",
                        m.id,
                        configuration_name(cfg),
                        ratio_words(ratio)
                    ),
                    d,
                    ga.clone(),
                    vec![("gear_ratio", ratio), ("hybrid", cfg_code)],
                ));
            }
        }
    }
    v
}

fn table(results: &[PointResult]) -> Body {
    Body {
        columns: vec![
            "gear_ratio",
            "hybrid",
            "hydrogen_g",
            "km_per_m3",
            "motor_input_j",
        ],
        rows: results
            .iter()
            .map(|r| {
                vec![
                    Some(r.params[0].1),
                    Some(r.params[1].1),
                    h2(r),
                    km(r),
                    g(r, |l| l.energy_j.motor_input),
                ]
            })
            .collect(),
        ..Body::default()
    }
}

/// The rows of each curve (motor and configuration: the label but for its ratio), in
/// the order they first appear.
fn curves(t: &Rows) -> Vec<(String, Vec<usize>)> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for i in 0..t.rows.len() {
        let key = t
            .label(i)
            .rsplit_once(' ')
            .map_or(t.label(i), |(a, _)| a)
            .to_string();
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    groups
}

/// A row's ratio, as its label ends (`12:1`).
fn ratio_of<'a>(t: &'a Rows, i: usize) -> &'a str {
    t.label(i).rsplit_once(' ').map_or("", |(_, r)| r)
}

/// The gear study's findings, which the cells study shares (its curves are its packs):
/// each curve's best ratio against its next, the best curve against the next, and curves
/// that lie on top of each other.
pub(super) fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let km = t.col("km_per_m3");
    // Each curve's best ratio and the next best, the best curve first.
    let mut ranked: Vec<(String, usize, Option<usize>, f64)> = Vec::new();
    for (key, rows) in curves(t) {
        let mut feasible: Vec<(usize, f64)> = rows
            .iter()
            .filter_map(|&i| t.at(i, km).map(|v| (i, v)))
            .collect();
        feasible.sort_by(|a, b| b.1.total_cmp(&a.1));
        if let Some(&(i, v)) = feasible.first() {
            ranked.push((key, i, feasible.get(1).map(|x| x.0), v));
        }
    }
    ranked.sort_by(|a, b| b.3.total_cmp(&a.3));
    if let Some((_, i, _, v)) = ranked.first() {
        let against = ranked.get(1).map_or(String::new(), |(_, j, _, _)| {
            t.against(*i, *j, "km_per_m3", "km/m³", t.label(*j))
        });
        out.push(format!(
            "best: {} with {} km/m³{}{against}",
            t.label(*i),
            fig(*v),
            t.seeds_note(*i, "km_per_m3")
        ));
    }
    for (k, i, next, v) in &ranked {
        let against = next.map_or(String::new(), |j| {
            t.against(*i, j, "km_per_m3", "km/m³", ratio_of(t, j))
        });
        out.push(format!(
            "{k}: best at {}, {} km/m³{}{against}",
            ratio_of(t, *i),
            fig(*v),
            t.seeds_note(*i, "km_per_m3")
        ));
    }
    // Curves on top of each other: the chart cannot tell them apart.
    let ratio = t.col("gear_ratio");
    let all = curves(t);
    let curve = |rows: &[usize]| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|&i| Some((t.at(i, ratio)?, t.at(i, km)?)))
            .collect()
    };
    for (a, (ka, ra)) in all.iter().enumerate() {
        for (kb, rb) in &all[a + 1..] {
            if let Some((close, shared)) = coincide(&curve(ra), &curve(rb)) {
                let at = if close == shared {
                    "every ratio both finish".to_string()
                } else {
                    format!("{close} of the {shared} ratios both finish")
                };
                out.push(format!(
                    "{ka} and {kb} score the same within {COINCIDE_PCT} % at {at}: their curves lie on top of each other"
                ));
            }
        }
    }
    out
}
