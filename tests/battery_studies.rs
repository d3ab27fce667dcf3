#![cfg(not(target_arch = "wasm32"))]
//! The design studies of a battery-electric car (docs/model.md#studies-of-a-battery-electric-car):
//! every study but the supercapacitor sizing runs, its figures are the joulemeter's (Wh per
//! lap, km/kWh) under battery names, no column, finding or chart label says hydrogen, the
//! sensitivity varies the pack and the controller, and the cells study sweeps the pack's
//! cells in series against the gear ratio.

use mileage_studio::designs::builtin_design;
use mileage_studio::optimize::GaSettings;
use mileage_studio::plot::{self, TableView};
use mileage_studio::powertrain::Configuration;
use mileage_studio::study::{run_points, Study, STUDY_NAMES};
use mileage_studio::Track;

fn tiny() -> GaSettings {
    GaSettings {
        population: 16,
        generations: 6,
        polish_evaluations: 30,
        ..Default::default()
    }
}

/// No hydrogen word, gram or km/m³ in a battery table's text.
fn assert_battery_words(text: &str) {
    for bad in ["hydrogen", "km/m³", "km_per_m3", " g ", " g)", " g,", " g;"] {
        assert!(!text.contains(bad), "{bad:?} in {text:?}");
    }
}

#[test]
fn every_study_but_the_supercapacitor_applies_to_a_battery_car() {
    for id in ["battery_prototype", "battery_urban_concept"] {
        let d = builtin_design(id).unwrap();
        for name in STUDY_NAMES {
            let s = Study::from_name(name).unwrap();
            match (*name, s.applies_to(&d)) {
                ("supercap", Err(e)) => {
                    assert!(e.to_string().contains("has no supercapacitor"), "{e}")
                }
                ("supercap", Ok(())) => panic!("{id}: the supercapacitor study ran"),
                (_, Err(e)) => panic!("{id}: {name} refused: {e}"),
                (_, Ok(())) => assert!(!s.points(&d, &tiny()).is_empty(), "{id}: {name}"),
            }
        }
    }
}

#[test]
fn a_battery_sections_study_reports_the_joulemeter_in_its_own_names() {
    let d = builtin_design("battery_prototype").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let s = Study::from_name("sections").unwrap();
    let pts = s.points(&d, &tiny());
    let results = run_points(&pts, &[0, 1], &t).unwrap();
    let table = s.table(&results);
    for want in [
        "energy_wh",
        "km_per_kwh",
        "bound_km_per_kwh",
        "floor_km_per_kwh",
    ] {
        assert!(
            table.columns.iter().any(|c| c == want),
            "{want}: {:?}",
            table.columns
        );
    }
    assert_battery_words(&table.columns.join(","));
    assert_battery_words(&table.findings.join("\n"));
    let col = |n: &str| table.columns.iter().position(|c| c == n).unwrap();
    let mut checked = 0;
    for (row, r) in table.rows.iter().zip(&results) {
        let Some(best) = &r.best else { continue };
        checked += 1;
        let wh = row[col("energy_wh")].unwrap();
        let km = row[col("km_per_kwh")].unwrap();
        assert!(
            (wh * 3600.0 - best.result.scored_energy_j).abs() < 1e-6 * best.result.scored_energy_j
        );
        assert_eq!(km, best.result.score);
        assert_eq!(best.result.score_unit, "km/kWh");
        // km/kWh from the lap's length and the joulemeter's Wh.
        let from_wh = (t.length_m / 1000.0) / (wh / 1000.0);
        assert!((from_wh - km).abs() < 1e-6 * km, "{from_wh} against {km}");
        // The proven floor always holds.
        let floor = row[col("floor_km_per_kwh")].unwrap();
        assert!(km <= floor, "{km} above the floor {floor}");
        // The bound is a battery score, not zero.
        assert!(row[col("bound_km_per_kwh")].is_some_and(|b| b > 100.0));
    }
    assert!(checked > 0, "no point found a feasible strategy");
    // The chart finds its columns by their hydrogen names and labels them in kWh.
    let svg = plot::study_svg(&TableView::from(&table), 640, 360).unwrap();
    assert!(svg.contains("Wh"), "the chart's axis names no Wh");
    assert_battery_words(&svg);
}

#[test]
fn a_battery_sensitivity_varies_the_pack_and_the_controller() {
    let d = builtin_design("battery_prototype").unwrap();
    let s = Study::from_name("sensitivity").unwrap();
    let labels: Vec<String> = s.points(&d, &tiny()).into_iter().map(|p| p.label).collect();
    let joined = labels.join("; ");
    assert!(joined.contains("cell resistance 9.3 mΩ"), "{joined}");
    assert!(joined.contains("controller efficiency 90 %"), "{joined}");
    // The Prototype's own mass ±10 and ±20 % (35 kg), not the seed's Urban Concept's.
    assert!(
        joined.contains("vehicle mass 28 kg") && joined.contains("vehicle mass 42 kg"),
        "{joined}"
    );
    assert!(
        !joined.contains("DC-DC") && !joined.contains("supercapacitor"),
        "{joined}"
    );
}

#[test]
fn a_battery_gear_study_keeps_the_pack_as_the_bus() {
    let d = builtin_design("battery_prototype").unwrap();
    let pts = Study::from_name("gear").unwrap().points(&d, &tiny());
    assert!(!pts.is_empty());
    for p in &pts {
        assert_eq!(
            p.design.powertrain.configuration,
            Configuration::BatteryElectric,
            "{}",
            p.label
        );
        assert_eq!(
            p.design.powertrain.bus_voltage_v, d.powertrain.bus_voltage_v,
            "{}",
            p.label
        );
        assert!(p.label.contains("battery electric"), "{}", p.label);
    }
}

#[test]
fn the_cells_study_sweeps_packs_under_the_voltage_limit_against_the_ratio() {
    let d = builtin_design("battery_prototype").unwrap();
    let b = d.battery.as_ref().unwrap();
    let s = Study::from_name("cells").unwrap();
    let pts = s.points(&d, &tiny());
    let limit = d.event.battery_max_voltage_v;
    let cell_v = b.max_voltage_v() / b.cells_series as f64;
    let mut counts: Vec<u32> = pts
        .iter()
        .map(|p| p.design.battery.as_ref().unwrap().cells_series)
        .collect();
    counts.dedup();
    assert!(counts.contains(&b.cells_series), "{counts:?}");
    assert!(counts.len() >= 2, "{counts:?}");
    for &n in &counts {
        assert!(
            n == b.cells_series || limit.is_none_or(|l| n as f64 * cell_v <= l),
            "{n} cells over {limit:?} V"
        );
    }
    // 4:1 to 16:1 in steps of 2 for each pack.
    assert_eq!(pts.len(), counts.len() * 7);
    // Two points run: a table with its pack columns, in battery words.
    let t = Track::builtin(&d.track).unwrap();
    let own = pts
        .iter()
        .position(|p| p.design.battery.as_ref().unwrap().cells_series == b.cells_series)
        .unwrap();
    let results = run_points(&pts, &[own + 2, own + 3], &t).unwrap();
    let table = s.table(&results);
    for want in [
        "cells_series",
        "pack_max_voltage_v",
        "lowest_cell_voltage_v",
        "km_per_kwh",
    ] {
        assert!(
            table.columns.iter().any(|c| c == want),
            "{want}: {:?}",
            table.columns
        );
    }
    assert_battery_words(&table.findings.join("\n"));
    assert!(
        table.findings.iter().any(|f| f.contains("km/kWh")),
        "{:?}",
        table.findings
    );
}
