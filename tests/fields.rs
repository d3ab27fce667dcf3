#![cfg(not(target_arch = "wasm32"))]
//! The editor's view of a design: user units, provenance, and setting a field.

use mileage_studio::design::Component;
use mileage_studio::fields::{field_views, set_field};
use mileage_studio::Design;

fn view(d: &Design, key: &str) -> mileage_studio::fields::FieldView {
    field_views(d)
        .into_iter()
        .find(|f| f.key == key)
        .unwrap_or_else(|| panic!("no field {key}"))
}

#[test]
fn fields_are_grouped_in_user_units_with_provenance() {
    let d = Design::default_design();
    let e = view(&d, "powertrain.dcdc_efficiency");
    assert_eq!(
        (e.group, e.unit, e.label.as_str()),
        ("Supercapacitor and converters", "%", "DC-DC efficiency")
    );
    assert!((e.value - 90.0).abs() < 1e-9);
    assert_eq!(e.provenance.as_deref(), Some("seed Table 4.1"));
    let m = view(&d, "vehicle.vehicle_mass_kg");
    assert_eq!(
        (m.group, m.unit, m.value),
        ("Mass and geometry", "kg", 100.0)
    );
    assert_eq!(view(&d, "vehicle.drag_coefficient").group, "Aerodynamics");
    let p = view(&d, "environment.hydrogen.reference_pressure_pa");
    assert_eq!(p.unit, "kPa");
    assert!((p.value - 101.325).abs() < 1e-9);
    let t = view(&d, "transmission.stages.1.driven_teeth");
    assert!(t.integer && t.label.starts_with("stage 2"), "{t:?}");
    // Every numeric leaf of the groups is there, once.
    let all = field_views(&d);
    let mut keys: Vec<&str> = all.iter().map(|f| f.key.as_str()).collect();
    keys.sort_unstable();
    let n = keys.len();
    keys.dedup();
    assert_eq!(keys.len(), n);
    // A customised motor shows its fields, inductance in mH, with the catalogue's sources.
    let mut c = d.clone();
    c.motor = Component::Custom(d.motor_spec().unwrap());
    let l = view(&c, "motor.custom.terminal_inductance_h");
    assert_eq!(l.unit, "mH");
    assert!((l.value - 0.04).abs() < 1e-12);
    assert_eq!(l.provenance.as_deref(), Some("estimated"));
    let fc = Design {
        fuel_cell: Component::Custom(d.fuel_cell_spec().unwrap()),
        ..d.clone()
    };
    let k = view(&fc, "fuel_cell.custom.curve.3.efficiency");
    assert!(k.label.starts_with("curve 4") && k.unit == "%", "{k:?}");
}

#[test]
fn setting_a_field_converts_validates_and_marks_it_edited() {
    let d = Design::default_design();
    let n = set_field(&d, "powertrain.dcdc_efficiency", 85.0).unwrap();
    assert!((n.powertrain.dcdc_efficiency - 0.85).abs() < 1e-15);
    assert_eq!(n.provenance["powertrain.dcdc_efficiency"], "edited");
    let n = set_field(&d, "event.speed_limit_kmh", 40.0).unwrap();
    assert_eq!(n.event.speed_limit_kmh, 40.0);
    // Refused: plain words for the field, in the units it shows.
    let e = set_field(&d, "powertrain.dcdc_efficiency", 120.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with("DC-DC efficiency must be more than 0 and at most 100 %"),
        "{e}"
    );
    let e = set_field(&d, "vehicle.vehicle_mass_kg", -5.0).unwrap_err();
    assert_eq!(
        e.user_message(),
        "Vehicle mass must be more than 0 and at most 2000 kg"
    );
    let e = set_field(&d, "environment.hydrogen.reference_pressure_pa", 0.5).unwrap_err();
    assert_eq!(
        e.user_message(),
        "Reference pressure must be at least 1 and at most 100000 kPa"
    );
    let e = set_field(&d, "vehicle.vehicle_mass_kg", f64::NAN)
        .unwrap_err()
        .user_message();
    assert_eq!(e, "Vehicle mass: not a number; type a number in kg");
    assert!(!e.contains("NaN"), "{e}");
    // A change that leaves another field out of range names that field by its label.
    let e = set_field(&d, "vehicle.wheelbase_m", 0.4)
        .unwrap_err()
        .user_message();
    assert!(
        e.starts_with("Wheelbase 0.4 m is refused: with it, CG to rear axle would have to be"),
        "{e}"
    );
    assert!(!e.contains('`') && !e.contains("_m"), "{e}");
    let e = set_field(&d, "transmission.stages.1.driven_teeth", 15.5)
        .unwrap_err()
        .to_string();
    assert!(e.contains("whole number"), "{e}");
    let e = set_field(&d, "vehicle.colour", 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no such editable field"), "{e}");
}

#[test]
fn every_field_set_to_its_shown_value_gives_the_same_design() {
    let d = Design::default_design();
    for f in field_views(&d) {
        let n = set_field(&d, &f.key, f.value).unwrap_or_else(|e| panic!("{}: {e}", f.key));
        let back = view(&n, &f.key).value;
        assert!(
            (back - f.value).abs() <= 1e-12 * f.value.abs().max(1.0),
            "{}",
            f.key
        );
    }
}

#[test]
fn converted_values_show_as_typed_and_lists_are_named() {
    let d = Design::default_design();
    let h = view(&d, "environment.hydrogen.lower_heating_value_j_per_kg");
    assert_eq!((h.value, h.unit), (119.93, "MJ/kg"));
    let s = view(&d, "event.stops_m.0");
    assert_eq!((s.label.as_str(), s.unit), ("stop 1", "m"));
    let n = set_field(
        &d,
        "environment.hydrogen.lower_heating_value_j_per_kg",
        120.0,
    )
    .unwrap();
    assert!((n.environment.hydrogen.lower_heating_value_j_per_kg - 1.2e8).abs() < 1e-6);
}

#[test]
fn the_lap_time_margin_is_an_event_rule_with_its_source() {
    let d = Design::default_design();
    let m = view(&d, "event.lap_time_margin_s");
    assert_eq!(
        (m.group, m.unit, m.label.as_str(), m.value),
        (
            "Event rules",
            "s",
            "lap-time margin the optimiser keeps",
            5.0
        )
    );
    assert!(m.provenance.unwrap().starts_with("estimated"));
    // Shown right under the limit it is kept below.
    let keys: Vec<String> = field_views(&d).into_iter().map(|f| f.key).collect();
    let at = keys
        .iter()
        .position(|k| k == "event.lap_time_limit_s")
        .unwrap();
    assert_eq!(keys[at + 1], "event.lap_time_margin_s");
    let e = set_field(&d, "event.lap_time_margin_s", 400.0).unwrap_err();
    assert_eq!(
        e.user_message(),
        "Lap-time margin the optimiser keeps must be at least 0 and less than 322.5 s"
    );
    let d2 = set_field(&d, "event.lap_time_margin_s", 2.5).unwrap();
    assert_eq!(d2.event.lap_time_margin_s, 2.5);
    assert_eq!(
        d2.provenance
            .get("event.lap_time_margin_s")
            .map(String::as_str),
        Some("edited")
    );
}
