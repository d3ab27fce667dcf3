//! The `mileage` command line: outputs, files and errors (needs the `cli` feature, which
//! builds the binary).
#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use std::process::Command;

fn mileage(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mileage"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs")
}

#[test]
fn simulate_json_has_every_field() {
    let o = mileage(&[
        "simulate",
        "--design",
        "assets/designs/seed_urban_concept.json",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "lap_length_m",
        "lap_time_s",
        "feasible",
        "violations",
        "hydrogen_kg",
        "hydrogen_m3",
        "km_per_m3",
        "km_per_kwh",
        "gasoline_km_per_l",
        "power_cycles",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    for k in [
        "hydrogen",
        "fuel_cell_loss",
        "dcdc_loss",
        "supercap_loss",
        "motor_input",
        "motor_loss",
        "transmission_loss",
        "aero",
        "rolling",
        "cornering",
        "grade",
        "mechanical_braking",
        "kinetic_change",
        "residual",
    ] {
        assert!(v["energy_j"].get(k).is_some(), "missing energy_j.{k}");
    }
    for k in [
        "max_j",
        "min_j",
        "required_capacity_j",
        "required_capacitance_f",
    ] {
        assert!(v["supercap"].get(k).is_some(), "missing supercap.{k}");
    }
    for k in ["peak_tractive_n", "available_dry_n", "available_wet_n"] {
        assert!(v["traction"].get(k).is_some(), "missing traction.{k}");
    }
    assert_eq!(v["feasible"], true);
}

#[test]
fn simulate_writes_a_trace_with_units() {
    let dir = std::env::temp_dir().join(format!("mileage-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("lap.csv");
    let o = mileage(&["simulate", "--trace", p.to_str().unwrap()]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&p).unwrap();
    let header = text.lines().next().unwrap();
    for c in [
        "position_m",
        "time_s",
        "speed_kmh",
        "accel_mps2",
        "grade_pct",
        "curvature_per_m",
        "aero_n",
        "rolling_n",
        "cornering_n",
        "tractive_n",
        "motor_current_a",
        "motor_voltage_v",
        "motor_torque_nm",
        "motor_speed_rpm",
        "motor_efficiency",
        "motor_power_w",
        "fuel_cell_power_w",
        "supercap_energy_j",
        "hydrogen_cumulative_g",
    ] {
        assert!(header.split(',').any(|h| h == c), "missing column {c}");
    }
    assert!(text.lines().count() > 2000);
    let readable = String::from_utf8(o.stdout).unwrap();
    assert!(readable.contains("km/m³") && readable.contains("residual"));
}

#[test]
fn strategy_option_overrides_the_design() {
    let dir = std::env::temp_dir().join(format!("mileage-cli-s-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("s.json");
    std::fs::write(&p, r#"[{"kind":"motor","start_m":0,"length_m":250,"current_a":25},{"kind":"brake","start_m":2190}]"#).unwrap();
    let o = mileage(&["simulate", "--strategy", p.to_str().unwrap(), "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["feasible"], false);
    assert_eq!(v["violations"][0]["kind"], "stall");
}

#[test]
fn track_info_on_the_organisers_file() {
    let o = mileage(&["track", "info", "tracks/silesia_ring_2025.csv", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["length_m"].as_f64().unwrap() - 1319.6).abs() < 1.0);
    assert_eq!(v["direction"], "clockwise");
    assert_eq!(v["corners"].as_array().unwrap().len(), 7);
    let o = mileage(&["track", "info", "synthetic-london-2016"]);
    assert!(String::from_utf8(o.stdout).unwrap().contains("corners"));
}

#[test]
fn motor_map_csv() {
    let o = mileage(&["motor", "map", "bg95x80-class", "--csv"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("speed_rpm,"));
    assert_eq!(text.lines().count(), 42);
}

#[test]
fn errors_go_to_stderr_with_nonzero_exit() {
    let o = mileage(&["motor", "map", "warp-drive"]);
    assert!(!o.status.success());
    let e = String::from_utf8(o.stderr).unwrap();
    assert!(
        e.contains("warp-drive") && e.contains("bg95x80-class"),
        "{e}"
    );
    let o = mileage(&["track", "info", "Cargo.toml"]);
    assert!(!o.status.success());
    assert!(String::from_utf8(o.stderr)
        .unwrap()
        .contains("unrecognised track file"));
    let dir = std::env::temp_dir().join(format!("mileage-cli-e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("d.json");
    let d = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/designs/seed_urban_concept.json"
    ))
    .unwrap();
    std::fs::write(
        &p,
        d.replace("\"vehicle_mass_kg\": 100.0", "\"vehicle_mass_kg\": -3"),
    )
    .unwrap();
    let o = mileage(&["simulate", "--design", p.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = String::from_utf8(o.stderr).unwrap();
    assert!(
        e.contains("vehicle.vehicle_mass_kg") && e.contains("-3") && e.contains("(0, 2000]"),
        "{e}"
    );
}
