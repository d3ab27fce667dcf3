//! Sensitivity: mass, rolling resistance, DC-DC and supercapacitor efficiency and drag
//! coefficient, each point re-optimised, as the % change in hydrogen from the baseline
//! (the seed's Figures 4.8–4.12), beside the same change in the points' bounds.
//!
//! A battery-electric car's points vary its mass by ±10 and ±20 %, its rolling
//! resistance, its cells' internal resistance (half, 1.5 and twice its own) and its motor
//! controller's efficiency in place of the DC-DC and supercapacitor efficiencies, and the
//! changes are in the energy at its joulemeter.
//!
//! `parameter_code` is 1 mass (kg), 2 rolling resistance, 3 DC-DC efficiency, 4
//! supercapacitor efficiency, 5 drag coefficient, 6 cell internal resistance (Ω), 7
//! controller efficiency; `parameter_value` is in that parameter's unit (the row label
//! names it).

use super::spread::Versus;
use super::{h2, km, num, point, BarItems, Body, PlotSpec, PointResult, Rows, StudyDef};
use crate::design::Design;
use crate::optimize::GaSettings;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "sensitivity",
    title: "sensitivity",
    points,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Bars {
        title: "Sensitivity: change in hydrogen from the baseline",
        y_label: "hydrogen change, %",
        items: BarItems::EachRow {
            column: "hydrogen_change_pct",
            skip: Some("baseline"),
        },
    },
    // The baseline is the design itself (the chart's zero).
    current: |_, _| None,
    sweep: None,
    choice: false,
    usable: true,
};

fn points(base: &Design, ga: &GaSettings, _: Option<[f64; 2]>) -> Vec<super::Point> {
    let mut v = vec![point("baseline".into(), base.clone(), ga.clone(), vec![])];
    let mut add = |name: &'static str, values: &[f64], set: &dyn Fn(&mut Design, f64)| {
        for &x in values {
            let mut d = base.clone();
            set(&mut d, x);
            v.push(point(param_label(name, x), d, ga.clone(), vec![(name, x)]));
        }
    };
    if let Some(b) = &base.battery {
        // A battery car: its mass ±10 and ±20 %, then the pack's and the controller's
        // losses, where a fuel-cell car has its DC-DC and supercapacitor.
        let m = base.vehicle.vehicle_mass_kg;
        let masses: Vec<f64> = [0.8, 0.9, 1.1, 1.2].iter().map(|f| round3(m * f)).collect();
        add("vehicle_mass_kg", &masses, &|d, x| d.vehicle.vehicle_mass_kg = x);
        add("rolling_resistance", &[0.0015, 0.003, 0.004], &|d, x| {
            d.tyres.rolling_resistance = x
        });
        let r = b.cell.internal_resistance_ohm;
        let rs: Vec<f64> = [0.5, 1.5, 2.0].iter().map(|f| round3(r * f * 1e3) / 1e3).collect();
        add("cell_resistance_ohm", &rs, &|d, x| {
            if let Some(b) = d.battery.as_mut() {
                b.cell.internal_resistance_ohm = x
            }
        });
        add("controller_efficiency", &[0.90, 0.94, 0.99], &|d, x| {
            d.powertrain.controller_efficiency = x
        });
    } else {
        add("vehicle_mass_kg", &[70.0, 85.0, 115.0, 135.0], &|d, x| {
            d.vehicle.vehicle_mass_kg = x
        });
        add("rolling_resistance", &[0.0015, 0.003, 0.004], &|d, x| {
            d.tyres.rolling_resistance = x
        });
        add("dcdc_efficiency", &[0.84, 0.87, 0.93, 0.96], &|d, x| {
            d.powertrain.dcdc_efficiency = x
        });
        add("supercap_efficiency", &[0.80, 0.90, 0.98], &|d, x| {
            d.powertrain.supercap_efficiency = x
        });
    }
    add("drag_coefficient", &[0.14, 0.22, 0.26, 0.30], &|d, x| {
        d.vehicle.drag_coefficient = x
    });
    v
}

/// A value to three decimals (a mass scaled from the design's, in kg; a resistance in mΩ).
fn round3(x: f64) -> f64 {
    (x * 1e3).round() / 1e3
}

/// A sensitivity point's label in words and the units people use
/// (`vehicle mass 70 kg`, `DC-DC efficiency 84 %`).
pub fn param_label(name: &str, value: f64) -> String {
    let pct = |v: f64| format!("{:.0} %", v * 100.0);
    match name {
        "vehicle_mass_kg" => format!("vehicle mass {value} kg"),
        "rolling_resistance" => format!("rolling resistance {value}"),
        "dcdc_efficiency" => format!("DC-DC efficiency {}", pct(value)),
        "supercap_efficiency" => format!("supercapacitor efficiency {}", pct(value)),
        "drag_coefficient" => format!("drag coefficient {value}"),
        "cell_resistance_ohm" => format!("cell resistance {} mΩ", round3(value * 1e3)),
        "controller_efficiency" => format!("controller efficiency {}", pct(value)),
        other => format!("{} {value}", other.replace('_', " ")),
    }
}

/// Numeric code of a sensitivity parameter (the label column names it).
fn param_code(name: &str) -> f64 {
    match name {
        "vehicle_mass_kg" => 1.0,
        "rolling_resistance" => 2.0,
        "dcdc_efficiency" => 3.0,
        "supercap_efficiency" => 4.0,
        "drag_coefficient" => 5.0,
        "cell_resistance_ohm" => 6.0,
        "controller_efficiency" => 7.0,
        _ => 0.0,
    }
}

fn table(results: &[PointResult]) -> Body {
    let base = results.first().and_then(h2);
    // The same change in the bounds: the least hydrogen any strategy could use, so free
    // of the search's spread (hydrogen goes as 1 / score).
    let base_bound = results.first().and_then(|r| r.bound_km_per_m3);
    let rows: Vec<Vec<Option<f64>>> = results
        .iter()
        .map(|r| {
            let (name_code, value) = r
                .params
                .first()
                .map_or((0.0, f64::NAN), |(n, v)| (param_code(n), *v));
            let change = match (h2(r), base) {
                (Some(x), Some(b)) => Some(100.0 * (x - b) / b),
                _ => None,
            };
            let bound_change = base_bound
                .zip(r.bound_km_per_m3)
                .map(|(b0, b)| 100.0 * (b0 / b - 1.0));
            vec![
                Some(name_code),
                Some(value),
                h2(r),
                km(r),
                change,
                bound_change,
            ]
        })
        .collect();
    Body {
        columns: vec![
            "parameter_code",
            "parameter_value",
            "hydrogen_g",
            "km_per_m3",
            "hydrogen_change_pct",
            "bound_change_pct",
        ],
        rows: rows
            .into_iter()
            .map(|r| r.into_iter().map(|x| x.filter(|v| v.is_finite())).collect())
            .collect(),
        ..Body::default()
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let change = t.col("hydrogen_change_pct");
    let biggest = (0..t.rows.len())
        .filter(|&i| t.label(i) != "baseline")
        .filter_map(|i| t.at(i, change).map(|v| (i, v)))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    if let Some((i, v)) = biggest {
        out.push(format!(
            "largest effect: {} changes hydrogen by {v:+.1} % from the baseline{}",
            t.label(i),
            t.spread_clause(i, 0, "hydrogen_g")
        ));
    }
    if let Some(b) = t.at(0, t.col("hydrogen_g")) {
        out.push(format!(
            "baseline: {} g of hydrogen per lap{}",
            num(b),
            t.seeds_note(0, "hydrogen_g")
        ));
    }
    // The changes the search cannot tell from the baseline.
    let within: Vec<&str> = (1..t.rows.len())
        .filter(|&i| matches!(t.versus(i, 0, "hydrogen_g"), Versus::Within(_)))
        .map(|i| t.label(i))
        .collect();
    if !within.is_empty() {
        out.push(format!(
            "{} of the baseline (the change is no larger than the seeds' range): {}",
            super::WITHIN_SPREAD,
            within.join(", ")
        ));
    }
    out
}
