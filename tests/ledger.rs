#![cfg(not(target_arch = "wasm32"))]
//! The energy ledger closes for both configurations, and the two configurations agree
//! where they must.

mod common;

use common::design;
use mileage_studio::fuel_cell::{self, FuelCell};
use mileage_studio::powertrain::{self, Configuration, EnergyManager};
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::Simulator;

fn run(
    configuration: Configuration,
    manager: EnergyManager,
    track: &Track,
) -> mileage_studio::LapResult {
    let mut d = design();
    d.powertrain.configuration = configuration;
    d.powertrain.energy_manager = manager;
    let mut sim = Simulator::new(&d, track).unwrap();
    sim.simulate(&d.strategy.clone(), false)
}

fn check_closes(r: &mileage_studio::LapResult) {
    let e = &r.energy_j;
    assert!(r.completed, "{:?}", r.violations);
    assert!(
        e.residual_pct_of_motor_input < 0.5,
        "residual {} J = {} % of motor input",
        e.residual,
        e.residual_pct_of_motor_input
    );
    // Each item is its own physics: all the losses are positive.
    for (name, v) in [
        ("fuel_cell_loss", e.fuel_cell_loss),
        ("dcdc_loss", e.dcdc_loss),
        ("motor_loss", e.motor_loss),
        ("transmission_loss", e.transmission_loss),
        ("aero", e.aero),
        ("rolling", e.rolling),
        ("cornering", e.cornering),
        ("compensation", e.compensation),
    ] {
        assert!(v > 0.0, "{name} = {v}");
    }
    // Motor input = motor loss + shaft work; the shaft reaches the wheel through the
    // transmission.
    assert!(e.motor_input > e.motor_loss + e.transmission_loss);
}

#[test]
fn ledger_closes_fuel_cell_active() {
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let r = run(
        Configuration::FuelCellActive,
        EnergyManager::ConstantPower,
        &t,
    );
    check_closes(&r);
    assert_eq!(r.energy_j.supercap_loss, 0.0);
    assert_eq!(
        r.power_cycles, 3,
        "three motoring sections, three fuel-cell cycles"
    );
}

#[test]
fn ledger_closes_parallel_hybrid_both_managers() {
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let r = run(
        Configuration::ParallelHybrid,
        EnergyManager::ConstantPower,
        &t,
    );
    check_closes(&r);
    assert!(
        r.energy_j.supercap_stored.abs() < 1e-6,
        "constant power ends at the start charge"
    );
    assert_eq!(r.power_cycles, 1);
    let r2 = run(
        Configuration::ParallelHybrid,
        EnergyManager::OnOff { band_j: 500.0 },
        &t,
    );
    check_closes(&r2);
    assert!(
        r2.energy_j.supercap_stored >= 0.0,
        "on/off ends at or above the start charge"
    );
    assert!(r2.power_cycles >= 1);
}

#[test]
fn ledger_closes_on_silesia() {
    let t = common::silesia();
    let mut d = design();
    d.strategy = mileage_studio::Strategy::from_json(
        r#"[{"kind":"motor","start_m":0,"length_m":150,"current_a":30},{"kind":"motor","start_m":500,"length_m":150,"current_a":25},
           {"kind":"motor","start_m":950,"length_m":120,"current_a":25},{"kind":"brake","start_m":1290}]"#,
    )
    .unwrap();
    for c in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        d.powertrain.configuration = c;
        let mut sim = Simulator::new(&d, &t).unwrap();
        check_closes(&sim.simulate(&d.strategy.clone(), false));
    }
}

#[test]
fn ledger_closes_with_regeneration() {
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut d = design();
    d.powertrain.regeneration = true;
    if let Some(s) = d.strategy.sections.last_mut() {
        *s = mileage_studio::Section::Brake { start_m: 2150.0 };
    }
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy.clone(), false);
    check_closes(&r);
    assert!(r.energy_j.regen_at_wheel > 0.0);
}

/// With a motor demand the fuel cell can follow exactly (constant power), the hybrid's
/// supercapacitor is never used and the hybrid equals fuel cell active.
#[test]
fn hybrid_with_unused_supercap_equals_fuel_cell_active() {
    let fc = FuelCell::new(fuel_cell::find("h1000xp-class").unwrap()).unwrap();
    let dt: Vec<f64> = (0..500).map(|i| 0.1 + 0.001 * (i % 7) as f64).collect();
    let p_motor = 180.0;
    let e_m: Vec<f64> = dt.iter().map(|t| p_motor * t).collect();
    let a = powertrain::fuel_cell_active(&e_m, &dt, 0.9, &fc, None);
    let h = powertrain::hybrid_constant_power(&e_m, &dt, 0.9, 0.95, &fc, None);
    assert!((h.fuel_cell_power_w - p_motor / 0.9).abs() < 1e-9);
    assert!(h.supercap_max_j.abs() < 1e-9 && h.supercap_min_j.abs() < 1e-9);
    assert!(
        (a.hydrogen_j - h.hydrogen_j).abs() < 1e-9 * a.hydrogen_j,
        "{} vs {}",
        a.hydrogen_j,
        h.hydrogen_j
    );
    assert!((a.dcdc_loss_j - h.dcdc_loss_j).abs() < 1e-9 * a.dcdc_loss_j);
}

/// The default design completes the default lap inside 322.5 s, feasibly.
#[test]
fn default_design_completes_the_default_lap() {
    let d = design();
    let t = Track::builtin(&d.track).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy.clone(), true);
    assert!(r.feasible, "{:?}", r.violations);
    assert!(r.lap_time_s <= 322.5, "{}", r.lap_time_s);
    assert_eq!(d.strategy.sections.len(), 4);
    assert!(
        r.km_per_m3 > 100.0 && r.km_per_m3 < 1000.0,
        "{}",
        r.km_per_m3
    );
    // The supercapacitor swings and is sized; traction has a wide margin.
    assert!(
        r.supercap.max_j > 0.0 && r.supercap.min_j < 0.0 && r.supercap.required_capacitance_f > 0.0
    );
    assert!(r.traction.peak_tractive_n < r.traction.available_wet_n);
}

/// Regeneration never costs energy: every regenerating step returns power at its start
/// (the motor brakes at no more than the current that returns the most), so on the same
/// strategy the hybrid with regeneration uses no more hydrogen than with the mechanical
/// brake alone, on the default lap and on Silesia, braking early and late.
#[test]
fn regeneration_never_costs_energy_on_the_same_strategy() {
    use mileage_studio::{Section, Strategy};
    let silesia = |brake: f64| Strategy {
        sections: vec![
            Section::motor(0.0, 220.0, 30.0),
            Section::motor(500.0, 200.0, 20.0),
            Section::motor(950.0, 150.0, 20.0),
            Section::Brake { start_m: brake },
        ],
    };
    let london = |brake: f64| {
        let mut s = design().strategy;
        if let Some(last) = s.sections.last_mut() {
            *last = Section::Brake { start_m: brake };
        }
        s
    };
    let cases = [
        (DEFAULT_TRACK, london(2150.0)),
        (DEFAULT_TRACK, london(2180.0)),
        ("silesia-ring-2025", silesia(1250.0)),
        ("silesia-ring-2025", silesia(1300.0)),
    ];
    for (track, strategy) in cases {
        let t = Track::builtin(track).unwrap();
        let mut d = design();
        let plain = Simulator::new(&d, &t).unwrap().simulate(&strategy, false);
        d.powertrain.regeneration = true;
        let mut sim = Simulator::new(&d, &t).unwrap();
        let (regen, steps) = sim.simulate_recorded(&strategy);
        assert!(
            plain.completed && regen.completed,
            "{track}: {:?}",
            regen.violations
        );
        check_closes(&regen);
        assert!(regen.energy_j.regen_at_wheel > 0.0, "{track}");
        for r in steps.iter().filter(|r| r.step.regen_n > 0.0) {
            assert!(r.step.motor_power_start_w <= 0.0, "{track}: {:?}", r.step);
        }
        assert!(
            regen.energy_j.hydrogen <= plain.energy_j.hydrogen,
            "{track}: {} J with regeneration, {} J without",
            regen.energy_j.hydrogen,
            plain.energy_j.hydrogen
        );
    }
}
