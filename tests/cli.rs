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
        "wind_along_m_s",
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
        e.contains("Vehicle mass -3 kg is out of range: it must be more than 0 and at most 2000 kg (Mass and geometry)"),
        "{e}"
    );
}

/// A fresh folder under the system's temporary directory for one test.
fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mileage-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const REAL_LOG: &str = "tests/data/silesia_ring_2025_lap6_telemetry.csv";
const SILESIA_STRATEGY: &str = r#"[{"kind":"motor","start_m":0,"length_m":180,"current_a":32},{"kind":"motor","start_m":560,"length_m":140,"current_a":40},{"kind":"brake","start_m":1270}]"#;

#[test]
fn log_info_on_the_real_silesia_lap() {
    let o = mileage(&[
        "log",
        "info",
        REAL_LOG,
        "--track",
        "silesia-ring-2025",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["samples"], 614);
    assert_eq!(v["matched"], 614);
    assert_eq!(v["laps"].as_array().unwrap().len(), 1);
    assert_eq!(v["complete_laps"], 1);
    let median = v["median_offset_m"].as_f64().unwrap();
    assert!((1.0..3.5).contains(&median), "median offset {median} m");
    assert_eq!(v["summary"]["samples"], 614);
    // The readable report says the same.
    let o = mileage(&["log", "info", REAL_LOG, "--track", "silesia-ring-2025"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("614 samples") && text.contains("complete"),
        "{text}"
    );
    // On another track: refused in words, non-zero.
    let o = mileage(&["log", "info", REAL_LOG, "--track", "synthetic-london-2016"]);
    assert!(!o.status.success());
    assert!(String::from_utf8(o.stderr)
        .unwrap()
        .contains("no sample of the log lies on track"));
}

#[test]
fn simulate_with_a_log_adds_the_logged_columns() {
    let dir = temp_dir("log-trace");
    let (s, p) = (dir.join("s.json"), dir.join("lap.csv"));
    std::fs::write(&s, SILESIA_STRATEGY).unwrap();
    let args = [
        "simulate",
        "--track",
        "silesia-ring-2025",
        "--strategy",
        s.to_str().unwrap(),
        "--log",
        REAL_LOG,
    ];
    let o = mileage(&[&args[..], &["--trace", p.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let (speed, logged) = (col("speed_kmh"), col("logged_speed_kmh"));
    col("logged_time_s");
    col("logged_consumption");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // The log covers nearly the whole lap (its lap ends 2.6 m before the line): empty cells
    // only there; where covered the logged speed is a number near the simulated one.
    let empty = rows.iter().filter(|r| r[logged].is_empty()).count();
    assert!(empty <= 10, "{empty} uncovered rows");
    let mid = &rows[rows.len() / 2];
    let (v, l): (f64, f64) = (mid[speed].parse().unwrap(), mid[logged].parse().unwrap());
    assert!(l > 5.0 && (l - v).abs() < 30.0, "simulated {v}, logged {l}");
    let readable = String::from_utf8(o.stdout).unwrap();
    assert!(readable.contains("logged − simulated"), "{readable}");
    // JSON carries the comparison.
    let o = mileage(&[&args[..], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        v["log_comparison"]["covered"].as_u64().unwrap() as usize,
        rows.len() - empty
    );
}

/// A synthetic log of two laps of London driven by a car with C_rr 0.0028 and C_D 0.21
/// (the design says 0.002 and 0.18), at 2 Hz from latitude/longitude with 2.5 m GPS and
/// 0.3 km/h speed noise, the motor current logged (as `tests/calibrate.rs` makes it).
fn synthetic_london_log() -> String {
    use mileage_studio::log::GeoFrame;
    use mileage_studio::{Design, Simulator, Strategy, Track};
    use rand_xoshiro::rand_core::{RngCore, SeedableRng};
    let design = Design::default_design();
    let track = Track::builtin(&design.track).unwrap();
    let frame = GeoFrame::for_track(&track);
    let mut truth = design.clone();
    truth.tyres.rolling_resistance = 0.0028;
    truth.vehicle.drag_coefficient = 0.21;
    let strategy = Strategy::from_json(
        r#"[{"kind":"motor","start_m":0,"length_m":250,"current_a":28},
            {"kind":"motor","start_m":560,"length_m":335,"current_a":38},
            {"kind":"motor","start_m":1485,"length_m":345,"current_a":16},
            {"kind":"brake","start_m":2190}]"#,
    )
    .unwrap();
    let lap = Simulator::new(&truth, &track)
        .unwrap()
        .simulate(&strategy, true);
    let trace = lap.trace.unwrap();
    let (x, t) = (
        trace.column("position_m").unwrap(),
        trace.column("time_s").unwrap(),
    );
    let (v, i) = (
        trace.column("speed_kmh").unwrap(),
        trace.column("motor_current_a").unwrap(),
    );
    let lap_time = *t.last().unwrap();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
    let mut gauss = || {
        let mut u = || ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    };
    let mut text = String::from("time_s,lat,lon,speed_kmh,current_a\n");
    let mut time = 0.15;
    while time < 2.0 * lap_time {
        let tl = time - (time / lap_time).floor() * lap_time;
        let j = t.partition_point(|&v| v <= tl).clamp(1, t.len() - 1);
        let f = (tl - t[j - 1]) / (t[j] - t[j - 1]);
        let pos = x[j - 1] + f * (x[j] - x[j - 1]);
        let speed = (v[j - 1] + f * (v[j] - v[j - 1]) + 0.3 * gauss()).max(0.0);
        let n0 = (pos / track.step_m).floor() as usize;
        let n1 = (n0 + 1).min(track.steps());
        let g = pos / track.step_m - n0 as f64;
        let e = track.east_m[n0] + g * (track.east_m[n1] - track.east_m[n0]);
        let n = track.north_m[n0] + g * (track.north_m[n1] - track.north_m[n0]);
        let [lon, lat] = frame.to_lon_lat(e + 2.5 * gauss(), n + 2.5 * gauss());
        text.push_str(&format!(
            "{time:.3},{lat:.8},{lon:.8},{speed:.3},{:.3}\n",
            i[j - 1]
        ));
        time += 0.5;
    }
    text
}

#[test]
fn calibrate_recovers_a_synthetic_car_and_writes_the_design() {
    let dir = temp_dir("calibrate");
    let (log, out) = (dir.join("synthetic-london.csv"), dir.join("fitted.json"));
    std::fs::write(&log, synthetic_london_log()).unwrap();
    let o = mileage(&[
        "calibrate",
        "--log",
        log.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let crr = v["rolling_resistance"].as_f64().unwrap();
    let cda = v["cda_m2"].as_f64().unwrap();
    eprintln!(
        "cli calibrate: C_rr {crr:.5} {:?}, C_D·A {cda:.4} {:?} m², rms {} km/h, {} samples",
        v["ci95"]["rolling_resistance"], v["ci95"]["cda_m2"], v["residual_rms_kmh"], v["samples"]
    );
    let cda_true = 0.21 * 0.9;
    assert!((crr - 0.0028).abs() / 0.0028 < 0.05, "C_rr {crr}");
    assert!((cda - cda_true).abs() / cda_true < 0.05, "C_D·A {cda}");
    let ci = |k: &str| -> [f64; 2] {
        let a = v["ci95"][k].as_array().unwrap();
        [a[0].as_f64().unwrap(), a[1].as_f64().unwrap()]
    };
    let [lo, hi] = ci("rolling_resistance");
    assert!(lo < crr && crr < hi);
    let [lo, hi] = ci("cda_m2");
    assert!(lo < cda && cda < hi);
    assert!(v["residual_rms_kmh"].as_f64().unwrap() < 0.5);
    assert!(v["samples"].as_u64().unwrap() >= 30);
    // The design written carries the fitted values and where they come from.
    let d = mileage_studio::Design::from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(d.tyres.rolling_resistance, crr);
    let prov = d.provenance.get("tyres.rolling_resistance").unwrap();
    let date = prov
        .strip_prefix("calibrated from synthetic-london.csv on ")
        .unwrap_or_else(|| panic!("{prov}"));
    let b = date.as_bytes();
    assert!(
        b.len() == 10
            && b[4] == b'-'
            && b[7] == b'-'
            && b.iter()
                .enumerate()
                .all(|(k, c)| k == 4 || k == 7 || c.is_ascii_digit()),
        "{prov}"
    );
    assert_eq!(d.provenance.get("vehicle.drag_coefficient"), Some(prov));
    // The readable form names each value with its interval.
    let o = mileage(&["calibrate", "--log", log.to_str().unwrap()]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("C_rr") && text.contains("C_D·A") && text.contains("residual rms"),
        "{text}"
    );
}

#[test]
fn calibrate_refusals_and_bad_logs_exit_nonzero_with_the_reason() {
    let dir = temp_dir("bad-log");
    let bad = dir.join("broken.csv");
    let mut text = String::from("time_s,lat,lon,speed_kmh\n");
    for k in 0..12 {
        text.push_str(&format!(
            "{k},50.5292,18.0960,{}\n",
            if k == 7 { "fast" } else { "30" }
        ));
    }
    std::fs::write(&bad, text).unwrap();
    for args in [
        vec![
            "log",
            "info",
            bad.to_str().unwrap(),
            "--track",
            "silesia-ring-2025",
        ],
        vec![
            "calibrate",
            "--track",
            "silesia-ring-2025",
            "--log",
            bad.to_str().unwrap(),
        ],
    ] {
        let o = mileage(&args);
        assert!(!o.status.success());
        let e = String::from_utf8(o.stderr).unwrap();
        assert!(
            e.contains("line 9") && e.contains("`fast` is not a number"),
            "{e}"
        );
    }
    // The real lap has no current: the fit from its consumption channel is refused in the
    // core's words.
    let o = mileage(&[
        "calibrate",
        "--track",
        "silesia-ring-2025",
        "--log",
        REAL_LOG,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8(o.stderr)
        .unwrap()
        .contains("calibration:"));
    let o = mileage(&["calibrate", "--log", REAL_LOG, "--coast", "nonsense"]);
    assert!(!o.status.success());
}

#[test]
fn optimize_gives_the_same_best_on_one_thread_and_on_two() {
    let run = |threads: &str| {
        let out = mileage(&[
            "optimize",
            "--generations",
            "12",
            "--population",
            "30",
            "--no-bound",
            "--json",
            "--threads",
            threads,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["threads"], threads.parse::<u64>().unwrap());
        let o = v.as_object_mut().unwrap();
        o.remove("seconds");
        o.remove("threads");
        v
    };
    let (one, two) = (run("1"), run("2"));
    assert!(one["evaluations"].as_u64().unwrap() > 300);
    assert_eq!(one, two);
}

#[test]
fn a_design_moved_to_silesia_takes_its_rules_as_in_the_page() {
    let dir = std::env::temp_dir().join(format!("mileage-cli-r-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("s.json");
    std::fs::write(&p, r#"[{"kind":"motor","start_m":0,"length_m":300,"current_a":30},{"kind":"brake","start_m":1300}]"#).unwrap();
    let o = mileage(&[
        "simulate",
        "--track",
        "silesia-ring-2025",
        "--strategy",
        p.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["lap_time_limit_s"], 190.9);
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("rules of silesia-ring-2025: lap-time limit 190.9 s, 11 laps"));
    // On its own track the design keeps its rules, and says nothing.
    let o = mileage(&["simulate", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["lap_time_limit_s"], 322.5);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("rules of"));
}

/// `mileage study` from two seeds per point over a range asked for: the count in the
/// summary, the seeds' range in the table, a best on the edge of a two-point range with the
/// range to run next; seeds and ranges out of bounds refused in words. A tiny GA: the
/// study's figures are tests/studies.rs's.
#[test]
fn study_runs_from_several_seeds_over_a_range_and_offers_a_wider_one() {
    let tiny = ["--generations", "3", "--population", "12", "--threads", "1"];
    let mut args = vec!["study", "sections", "--seeds", "2", "--range", "3,4"];
    args.extend(tiny);
    let o = mileage(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains(": 2 points × 2 seeds,"), "{out}");
    let header = out.lines().nth(1).unwrap_or_default();
    for c in [
        "hydrogen_g_min",
        "hydrogen_g_max",
        "km_per_m3_min",
        "km_per_m3_max",
    ] {
        assert!(header.contains(c), "{header}");
    }
    // Both points are on the edge: the best is, and the wider range is offered.
    assert!(
        out.contains("is at the edge of the swept range (3 sections to 4 sections)"),
        "{out}"
    );
    assert!(
        out.contains("to 4 sections and run again: --range 2,4")
            || out.contains("to 8 sections and run again: --range 3,8"),
        "{out}"
    );

    let mut bad = vec!["study", "sections", "--seeds", "0"];
    bad.extend(tiny);
    let o = mileage(&bad);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("from 1 to 10 seeds, not 0"), "{e}");
    let mut bad = vec!["study", "regen", "--range", "3,20"];
    bad.extend(tiny);
    let o = mileage(&bad);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("sweeps no range that can be changed"), "{e}");
}

const SEM_LOG: &str = "tests/data/logs/sem_car_1hz_no_gps.csv";
const COASTDOWN: &str = "tests/data/logs/coastdown_flat_2hz.csv";
const FLAT_OVAL: &str = "tests/data/logs/flat_oval_track.csv";

#[test]
fn log_info_places_a_log_without_gps_by_speed_and_time_or_wheel_ticks() {
    let info = |extra: &[&str]| {
        let mut args = vec!["log", "info", SEM_LOG, "--track", "synthetic-london-2016"];
        args.extend_from_slice(extra);
        mileage(&args)
    };
    // No unit in the speed's header: refused, naming the units and the option.
    let o = info(&[]);
    assert!(!o.status.success());
    let e = String::from_utf8(o.stderr).unwrap();
    assert!(
        e.contains("km/h, m/s or mph") && e.contains("--speed-unit") && e.contains("column 4"),
        "{e}"
    );
    let o = info(&["--speed-unit", "furlongs"]);
    assert!(!o.status.success());
    let o = info(&["--speed-unit", "km/h", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["placed_by"], "speed_and_time");
    assert_eq!(v["laps_from"], "track_length");
    assert_eq!(v["complete_laps"], 2);
    assert_eq!(v["summary"]["distance_source"], "speed_and_time");
    let o = info(&["--speed-unit", "kmh", "--wheel-circumference-m", "1.7279"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("placed by wheel ticks") && text.contains("wheel ticks give"),
        "{text}"
    );
    // A RaceChrono data-logging session (no laps, no track name) reads.
    let o = mileage(&[
        "log",
        "info",
        "tests/data/logs/racechrono_data_logging.csv",
        "--track",
        "silesia-ring-2025",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["matched"], 20);
}

#[test]
fn calibrate_answers_a_correlated_coast_down_with_the_road_load() {
    let run = |extra: &[&str]| {
        let mut args = vec!["calibrate", "--track", FLAT_OVAL, "--log", COASTDOWN];
        args.extend_from_slice(extra);
        mileage(&args)
    };
    let o = run(&["--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["correlation"].as_f64().unwrap() < -0.95);
    assert!(v["fixed"].is_null());
    assert_eq!(v["split"]["determined"], false);
    let loads = v["road_load_n"].as_array().unwrap();
    assert_eq!(loads.len(), 5);
    for l in loads {
        let [lo, hi] = [
            l["ci95_n"][0].as_f64().unwrap(),
            l["ci95_n"][1].as_f64().unwrap(),
        ];
        let f = l["force_n"].as_f64().unwrap();
        assert!(
            lo < f && f < hi && l["speed_kmh"].as_f64().unwrap() > 15.0,
            "{l}"
        );
    }
    let o = run(&[]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("road load") && text.contains("uncertain") && text.contains("--fix cda"),
        "{text}"
    );
    // One held; several logs at once.
    let o = run(&["--fix", "cda", "--json", "--log", COASTDOWN]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["fixed"], "cda");
    assert!(v["correlation"].is_null());
    assert_eq!(v["logs"].as_array().unwrap().len(), 2);
    assert_eq!(v["segments"].as_array().unwrap().len(), 4);
    let o = run(&["--fix", "mass"]);
    assert!(!o.status.success());
    assert!(String::from_utf8(o.stderr).unwrap().contains("crr"));
}

#[test]
fn track_from_log_writes_a_track_the_log_matches_again() {
    let dir = temp_dir("from-log");
    let out = dir.join("made.csv");
    let out_s = out.to_str().unwrap();
    let log = "tests/data/tracks/synthetic_lap_log.csv";
    let o = mileage(&["track", "from-log", log, "--out", out_s]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("gate crossings") && text.contains("twiced local-linear Gaussian"),
        "{text}"
    );
    let o = mileage(&["track", "info", out_s, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The simulated lap is 657.08 m.
    let length = v["length_m"].as_f64().unwrap();
    assert!((length - 657.08).abs() < 0.01 * 657.08, "length {length}");
    let o = mileage(&["log", "info", log, "--track", out_s, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let median = v["median_offset_m"].as_f64().unwrap();
    assert!(median < 3.0, "median offset {median} m");
    // A lap that is not there: refused in words, non-zero, nothing written.
    let other = dir.join("none.csv");
    let o = mileage(&[
        "track",
        "from-log",
        log,
        "--lap",
        "9",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8(o.stderr).unwrap().contains("no lap 9"));
    assert!(!other.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn robustness_robust_plan_refuses_a_share_in_words_and_out_needs_it() {
    let o = mileage(&["robustness", "--robust-plan", "1.5", "--samples", "10"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("share of attempts on time") && e.contains("from 0.5 to 0.999"),
        "{e}"
    );
    let o = mileage(&["robustness", "--out", "x.json"]);
    assert!(!o.status.success(), "--out belongs to --robust-plan");
}
