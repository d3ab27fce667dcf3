//! Gear: every catalogue motor × the overall gear ratios 3:1…16:1 × both configurations,
//! the score of each re-optimised (the seed's Figures 4.3 and 4.4).

use super::{configuration_name, g, h2, km, num, point, Body, LinesSpec, PlotSpec, PointResult, Rows, StudyDef};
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
};

fn points(base: &Design, ga: &GaSettings) -> Vec<super::Point> {
    let mut v = Vec::new();
    // Every catalogue motor a gear ratio means something for (an in-wheel motor has none).
    for m in crate::motor::catalogue().into_iter().filter(|m| !m.in_wheel) {
        for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
            for ratio in 3..=16 {
                let mut d = base.clone();
                d.motor = Component::Catalogue(m.id.clone());
                d.powertrain.configuration = cfg;
                d.transmission = TransmissionSpec::single(
                    ratio as f64,
                    d.transmission
                        .ratio_and_efficiency()
                        .map(|x| x.1)
                        .unwrap_or(0.873),
                    d.transmission.inertia_kgm2,
                );
                d.powertrain.bus_voltage_v = m.rated_voltage_v;
                let cfg_code = if cfg == Configuration::FuelCellActive {
                    0.0
                } else {
                    1.0
                };
                v.push(point(
                    format!("{} {} {ratio}:1", m.id, configuration_name(cfg)),
                    d,
                    ga.clone(),
                    vec![("gear_ratio", ratio as f64), ("hybrid", cfg_code)],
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

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let km = t.col("km_per_m3");
    // The best ratio per motor and configuration, best first.
    let mut groups: Vec<(String, usize, f64)> = Vec::new();
    for i in 0..t.rows.len() {
        let Some(v) = t.at(i, km) else { continue };
        let key = t
            .label(i)
            .rsplit_once(' ')
            .map_or(t.label(i), |(a, _)| a)
            .to_string();
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) if v > g.2 => *g = (key, i, v),
            Some(_) => {}
            None => groups.push((key, i, v)),
        }
    }
    groups.sort_by(|a, b| b.2.total_cmp(&a.2));
    if let Some((_, i, v)) = groups.first() {
        out.push(format!("best: {} with {} km/m³", t.label(*i), num(*v)));
    }
    for (k, i, v) in groups.iter().skip(1) {
        let ratio = t.label(*i).rsplit_once(' ').map_or("", |(_, r)| r);
        out.push(format!("{k}: best at {ratio}, {} km/m³", num(*v)));
    }
    out
}
