#![cfg(not(target_arch = "wasm32"))]
//! The seed's figures that do not depend on the track (docs/model.md#traction, #cornering-drag, #bldc-motor, #supercapacitor-sizing, #hydrogen-and-score).

mod common;

use common::design;
use mileage_studio::cornering::{
    calibrate_cornering_stiffness, cornering_drag_direct, BicycleParams,
};
use mileage_studio::hydrogen::HydrogenSettings;
use mileage_studio::motor::{self, Motor};
use mileage_studio::powertrain::size_supercap;
use mileage_studio::traction::{available_traction_n, rear_axle_load_n};
use mileage_studio::units::kmh_to_mps;

fn bicycle() -> BicycleParams {
    let d = design();
    BicycleParams {
        mass_kg: d.vehicle.mass_kg(),
        cg_to_front_m: d.vehicle.cg_to_front_axle_m(),
        cg_to_rear_m: d.vehicle.cg_to_rear_axle_m,
        cornering_stiffness_n_per_rad: d.tyres.cornering_stiffness_n_per_rad,
        rear_tyres: 2,
    }
}

/// docs/model.md#traction: ≈426 N dry and ≈266 N wet available at the start, for one driven wheel, where the
/// tractive force is about 100 N (the seed's §4.3.7), with the corrected formula.
#[test]
fn traction_at_the_start_426_dry_266_wet() {
    let d = design();
    let m = d.vehicle.mass_kg();
    let g = d.environment.gravity_m_s2;
    let rolling = d.tyres.rolling_resistance * m * g;
    let a = (100.0 - rolling) / m; // at rest: no aero, flat
    let w_r = rear_axle_load_n(
        m * g,
        0.0,
        d.vehicle.cg_to_front_axle_m(),
        d.vehicle.wheelbase_m,
        d.vehicle.cg_height_m,
        0.0,
        m,
        a,
    );
    let dry = available_traction_n(d.tyres.friction_dry, w_r, 1);
    let wet = available_traction_n(d.tyres.friction_wet, w_r, 1);
    assert!((dry - 426.0).abs() < 3.0, "dry {dry} N");
    assert!((wet - 266.0).abs() < 2.0, "wet {wet} N");
}

/// docs/model.md#cornering-stiffness-calibration: at 35 km/h a 50 m radius doubles tyre drag for the 170 kg car; the default
/// cornering stiffness is calibrated from that and comes out near 8 kN/rad.
#[test]
fn tyre_drag_doubles_at_35_kmh_on_50_m() {
    let d = design();
    let p = bicycle();
    let straight = d.tyres.rolling_resistance * p.mass_kg * d.environment.gravity_m_s2;
    let corner = cornering_drag_direct(&p, kmh_to_mps(35.0), 1.0 / 50.0);
    assert!(
        ((straight + corner) / straight - 2.0).abs() < 0.005,
        "factor {}",
        (straight + corner) / straight
    );
    let c = calibrate_cornering_stiffness(
        &p,
        d.tyres.rolling_resistance,
        d.environment.gravity_m_s2,
        kmh_to_mps(35.0),
        50.0,
        2.0,
    );
    assert!(
        (c - d.tyres.cornering_stiffness_n_per_rad).abs() < 1.0,
        "calibrated {c} N/rad"
    );
    assert!((7500.0..9000.0).contains(&c));
}

/// docs/model.md#motor-catalogue: the BG 95x80-class entry gives the seed's model figures, 4116 rpm at no load and
/// 3806 rpm at rated torque.
#[test]
fn bg95x80_class_gives_4116_and_3806_rpm() {
    let m = Motor::new(motor::find("bg95x80-class").unwrap()).unwrap();
    assert!(
        (m.model_no_load_rpm() - 4116.0).abs() < 2.0,
        "{}",
        m.model_no_load_rpm()
    );
    assert!(
        (m.model_rated_rpm() - 3806.0).abs() < 2.0,
        "{}",
        m.model_rated_rpm()
    );
}

/// Every catalogue motor validates and has its provenance stated for every field.
#[test]
fn motor_catalogue_is_valid_with_provenance() {
    let cat = motor::catalogue();
    assert!(cat.len() >= 3);
    for m in &cat {
        m.validate().unwrap();
        for f in [
            "rated_voltage_v",
            "no_load_speed_rpm",
            "no_load_current_a",
            "torque_constant_nm_per_a",
            "terminal_resistance_ohm",
            "terminal_inductance_h",
            "pole_pairs",
            "rotor_inertia_kgm2",
            "rated_torque_nm",
            "rated_speed_rpm",
            "peak_current_a",
        ] {
            assert!(
                m.field_sources.contains_key(f),
                "{}: no provenance for {f}",
                m.id
            );
        }
        assert!(!m.provenance.is_empty());
    }
    let bg = motor::find("bg95x80-class").unwrap();
    assert!(bg.name.to_lowercase().contains("estimated"));
}

/// The efficiency map is high over the working region and poor only at very low torque
/// or speed (the seed's Figure 2.3 remark).
#[test]
fn efficiency_map_shape() {
    let m = Motor::new(motor::find("bg95x80-class").unwrap()).unwrap();
    let w = |rpm: f64| rpm * std::f64::consts::PI / 30.0;
    let rated = m.efficiency(w(3806.0), 1.2, 24.0).unwrap();
    assert!(rated > 0.8, "rated-point efficiency {rated}");
    // High over the region the car works in…
    for rpm in [2000.0, 2800.0, 3600.0] {
        for t in [0.4, 0.8, 1.2] {
            let e = m.efficiency(w(rpm), t, 24.0).unwrap();
            assert!(e > 0.8, "{rpm} rpm, {t} N·m: {e}");
        }
    }
    // …and poor only near the axes: very low torque (damping dominates) or very low
    // speed (copper loss dominates).
    let low_torque = m.efficiency(w(2500.0), 0.01, 24.0).unwrap();
    assert!(low_torque < 0.5, "very low torque: {low_torque}");
    let low_speed = m.efficiency(w(30.0), 1.2, 24.0).unwrap();
    assert!(low_speed < 0.5, "very low speed: {low_speed}");
    let map = m.efficiency_map(24.0, 21, 21);
    assert_eq!(map.efficiency.len(), 21);
    assert!(
        map.efficiency[0][5].is_none(),
        "zero speed has no efficiency"
    );
    let csv = map.to_csv();
    assert!(csv.starts_with("speed_rpm,"));
}

/// (3.10): extremes +1200.5 J / −1046.5 J with 75 % usable give ≈ 3000 J.
#[test]
fn supercap_sizing_matches_seed() {
    let s = size_supercap(1200.5, -1046.5, 0.75, 16.2);
    assert!(
        (s.required_capacity_j - 3000.0).abs() < 5.0,
        "{}",
        s.required_capacity_j
    );
    let c = 2.0 * s.required_capacity_j / (16.2 * 16.2);
    assert!((s.required_capacitance_f - c).abs() < 1e-9);
}

/// docs/model.md#hydrogen-and-score: ≈0.0852 kg/m³ at 15 °C and 1 atm, so 1 m³ ≈ 10.22 MJ; 370.2 km/m³ ↔ 1208 km/L.
#[test]
fn hydrogen_conversion_constants() {
    let h = HydrogenSettings::default();
    assert!(
        (h.density_kg_per_m3() - 0.0852).abs() < 0.0002,
        "{}",
        h.density_kg_per_m3()
    );
    assert!(
        (h.energy_per_m3_j() / 1e6 - 10.22).abs() < 0.02,
        "{}",
        h.energy_per_m3_j()
    );
    // A lap of 2200 m on the energy that gives 370.2 km/m³:
    let e = 2.2 / 370.2 * h.energy_per_m3_j();
    let s = h.scores(2200.0, e);
    assert!((s.km_per_m3 - 370.2).abs() < 1e-9);
    assert!(
        (s.gasoline_km_per_l - 1208.0).abs() < 1.0,
        "{}",
        s.gasoline_km_per_l
    );
    // Constants are settings.
    let h2 = HydrogenSettings {
        reference_temperature_c: 0.0,
        ..h
    };
    assert!(h2.density_kg_per_m3() > h.density_kg_per_m3());
}
