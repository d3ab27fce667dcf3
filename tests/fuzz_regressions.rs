#![cfg(not(target_arch = "wasm32"))]
//! Regression tests for what the fuzzers in `fuzz/` found (see `fuzz/README.md`): each
//! feeds the input that crashed a fuzz target, or broke one of its checks, and asserts a
//! clean typed error or a valid result. Plain `cargo test`; no nightly needed.

use mileage_studio::design::Design;
use mileage_studio::error::TrackError;
use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::track::{Track, TrackOptions, MAX_LAP_LENGTH_M};

/// Import a track file's text with the default options, as the studio's `setTrack` does.
fn import(text: &str) -> Result<Track, TrackError> {
    Track::from_text("fuzz", text, &TrackOptions::default())
}

/// A lap that imports must hold only finite numbers (what the track fuzz targets check).
fn assert_finite_lap(t: &Track) {
    assert!(t.length_m.is_finite() && t.length_m > 0.0);
    for xs in [
        &t.elevation_m,
        &t.grade_rad,
        &t.curvature_per_m,
        &t.east_m,
        &t.north_m,
    ] {
        assert!(xs.iter().all(|x| x.is_finite()));
    }
}

/// `track_shell` (out of memory): a stray last row 71.9 million metres from the lap line,
/// back at the first row's coordinates, so the lap "closes". The resampler allocated 72
/// million steps per series; now the lap is refused as too long.
#[test]
fn shell_stray_last_row_is_too_long_not_out_of_memory() {
    let text = "Distance from Lap Line (m),Elevation (m),UTMX,UTMY,LongX,LatY\n\
                0.00,205.3600,435947.9743,296190.8200,18.09601748,50.52927545\n\
                4.011,205.4266,417975.9729,296191.0877,18.09607396,50.52927786\n\
                8.021,205.494,435943.9757,296191.0877,18.0959610,50.522\n\
                71879689.496,205.3600,435947.9743,296190.8200,18.09601748,50.52927545\n";
    match import(text) {
        Err(TrackError::TooLong { length_m, max_m }) => {
            assert!(length_m > 7.0e7);
            assert_eq!(max_m, MAX_LAP_LENGTH_M);
        }
        other => panic!("expected TooLong, got {other:?}"),
    }
    // Far beyond: 10¹² m.
    let text = "Distance from Lap Line (m),Elevation (m),UTMX,UTMY\n\
                0,10,0,0\n1,10,1,0\n2,10,1,1\n1e12,10,0,0\n";
    assert!(matches!(import(text), Err(TrackError::TooLong { .. })));
}

/// A segment table of many 99 999 m segments: refused before it is sampled (two samples
/// a metre would take gigabytes).
#[test]
fn segments_too_long_are_refused_before_sampling() {
    let mut text = String::from("type,length_m,radius_m,elevation_m\nstart,,,0\n");
    for _ in 0..200 {
        text.push_str("straight,99999,,\n");
    }
    assert!(matches!(import(&text), Err(TrackError::TooLong { .. })));
}

/// GPX points a quarter of the Earth apart that come back to the start: a 40 000 km lap.
#[test]
fn gpx_lap_around_the_earth_is_too_long() {
    let mut text = String::from(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"fuzz\"><trk><trkseg>\n",
    );
    // (The gpx crate takes longitudes in [-180, 180).)
    for lon in ["0", "90", "179.9", "-90", "0.00001"] {
        text.push_str(&format!(
            "<trkpt lat=\"0\" lon=\"{lon}\"><ele>10</ele></trkpt>\n"
        ));
    }
    text.push_str("</trkseg></trk></gpx>\n");
    match import(&text) {
        Err(TrackError::TooLong { length_m, .. }) => assert!(length_m > 5.0e7),
        other => panic!("expected TooLong, got {other:?}"),
    }
}

/// `track_shell` check `elevation_m[0] is not finite`: elevations of 1e308 (finite) sum
/// to infinity in the elevation smoothing. Now refused with the row.
#[test]
fn shell_huge_elevation_is_refused_not_infinite() {
    let mut text = String::from("Distance from Lap Line (m),Elevation (m),UTMX,UTMY\n");
    for (d, e, n) in [(0, 0, 0), (1, 1, 0), (2, 1, 1), (3, 0, 1), (4, 0, 0)] {
        text.push_str(&format!("{d},1e308,{e},{n}\n"));
    }
    for d in [5, 6, 7, 8, 9, 10, 20] {
        text.push_str(&format!("{d},1e308,0,0\n"));
    }
    match import(&text) {
        Err(TrackError::SampleOutOfRange { row, column, .. }) => {
            assert_eq!(row, 2);
            assert_eq!(column, "elevation");
        }
        other => panic!("expected SampleOutOfRange, got {other:?}"),
    }
}

/// `track_native` check `east_m[1] is NaN`: curvature 1e308 (finite) overflowed the
/// integrated heading. Now refused with the row.
#[test]
fn native_huge_curvature_is_refused_not_nan() {
    let text = "distance_m,elevation_m,curvature_per_m\n\
                0,0,1e308\n5,0,1e308\n10,0,1e308\n15,0,1e308\n20,0,1e308\n";
    match import(text) {
        Err(TrackError::SampleOutOfRange { column, .. }) => assert_eq!(column, "curvature"),
        other => panic!("expected SampleOutOfRange, got {other:?}"),
    }
}

/// Plan coordinates near `f64::MAX` overflow their differences; refused.
#[test]
fn native_huge_coordinates_are_refused() {
    let text = "distance_m,elevation_m,curvature_per_m,east_m,north_m\n\
                0,0,0,0,0\n5,0,0,1.5e308,0\n10,0,0,-1.5e308,0\n15,0,0,0,0\n20,0,0,0,0\n";
    match import(text) {
        Err(TrackError::SampleOutOfRange { row, column, .. }) => {
            assert_eq!(row, 3);
            assert_eq!(column, "plan coordinate");
        }
        other => panic!("expected SampleOutOfRange, got {other:?}"),
    }
}

/// The limits leave real laps alone: the built-in lap still imports, finite.
#[test]
fn built_in_lap_still_imports() {
    for (name, _) in mileage_studio::track::BUILTIN_TRACKS {
        let t = Track::builtin(name).expect("built-in lap");
        assert_finite_lap(&t);
        assert!(t.length_m < MAX_LAP_LENGTH_M);
    }
}

/// `strategy_json` check "a serialised strategy parses to a different strategy": serde_json's
/// default float parser is not correctly rounded, so `6000…0001069839473981085000.0`
/// parsed to 5.999999999999999e45, serialised as that, and parsed back as 6e45. Needs
/// serde_json's `float_roundtrip` feature in Cargo.toml.
#[test]
fn strategy_serialises_and_parses_back_equal() {
    let text = r#"[{"kind":"motor","start_m":6000000000000000000000000001069839473981085000.0,"length_m":120.5,"current_a":40.0,"current_end_a":18.25},{"kind":"motor","start_m":700,"length_m":80,"current_a":1e1},{"kind":"brake","start_m":995.0},{"kind":"brake","start_m":0}]"#;
    let s = Strategy::from_json(text).expect("parses");
    let again = Strategy::from_json(&serde_json::to_string(&s).unwrap()).expect("parses again");
    assert_eq!(again, s);
    // An ordinary value (a start an optimiser might write) survives a save and a load.
    let s = Strategy {
        sections: vec![Section::motor(122.89576316232849, 250.0, 25.0)],
    };
    let again = Strategy::from_json(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(again, s);
}

/// The same for a design: a value the studio saves must load back bit for bit (the
/// default parser reads `122.89576316232849` as `122.89576316232848`, and
/// `100.00000000000001` as `100`). Needs serde_json's `float_roundtrip` feature.
#[test]
fn design_saves_and_loads_back_bit_for_bit() {
    let mut d = Design::default_design();
    d.vehicle.vehicle_mass_kg = 122.89576316232849;
    d.vehicle.driver_mass_kg = 70.00000000000001;
    let again = Design::from_json(&d.to_json()).expect("a saved design loads");
    assert_eq!(again, d);
    let text = d.to_json().replace(
        "\"vehicle_mass_kg\": 122.89576316232849",
        "\"vehicle_mass_kg\": 100.00000000000001",
    );
    assert_ne!(text, d.to_json());
    let loaded = Design::from_json(&text).unwrap();
    assert_eq!(loaded.vehicle.vehicle_mass_kg, 100.00000000000001);
}

/// `track_from_log` found by the fuzzer: a log whose speeds make a lap of thousands of
/// kilometres ran out of memory writing it at 1 m; it is refused as too long first.
#[test]
fn track_from_log_too_long_is_refused_not_out_of_memory() {
    use mileage_studio::log::Log;
    use mileage_studio::track::from_log::{track_from_log, FromLogOptions};
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/tracks/fuzz_from_log_too_long.csv");
    let text = std::fs::read_to_string(p).unwrap();
    let log = Log::from_text("fuzz", &text).unwrap();
    let points = log.lap_points();
    match track_from_log("fuzz", &points, Some(&text), &FromLogOptions::default()) {
        Err(e) => assert!(
            matches!(e, TrackError::TooLong { .. } | TrackError::FromLog(_)),
            "{e:?}"
        ),
        Ok(made) => assert!(made.track.length_m <= 1.0e5, "{}", made.track.length_m),
    }
}

/// `log_csv` (integer overflow): a car's own 1 Hz log placed by its wheel ticks, with one
/// tick count garbled to 8.9 × 10¹⁰³. Read as a running count it rolled the car 10¹⁰⁴ m
/// in a second, and the lap number made from that distance overflowed when the match
/// report counted it from 1. Now the reader refuses the line, naming it and the column.
#[test]
fn log_csv_garbled_tick_count_is_refused_with_its_line() {
    use mileage_studio::log::{csv, LogError, ReadOptions, SpeedUnit};
    let mut text = String::from("Time,State,Ticks,Speed,Volts,Amps\n");
    let ticks = [0, 0, 0, 1, 1, 2, 3, 3, 4, 5, 7, 8, 9, 11, 12, 14, 15];
    for (k, t) in ticks.iter().enumerate() {
        text.push_str(&format!("{}.0,DRIVE,{t},{}.0,23.25,25.0\n", 812 + k, k));
    }
    let garbled_line = ticks.len() + 2;
    text.push_str(&format!(
        "829.0,DRIVE,{}17,11.5,23.25,25.0\n",
        "8".repeat(102)
    ));
    for (k, t) in [19, 21, 23, 25, 28, 30, 32, 35].iter().enumerate() {
        text.push_str(&format!("{}.0,DRIVE,{t},12.0,23.25,25.0\n", 830 + k));
    }
    let opts = ReadOptions {
        speed_unit: Some(SpeedUnit::Kmh),
        wheel_circumference_m: Some(1.73),
        ticks_per_revolution: 1.0,
    };
    match csv::read_with("fuzz", &text, &opts) {
        Err(e @ LogError::OutOfRange { .. }) => {
            let LogError::OutOfRange {
                line, ref column, ..
            } = e
            else {
                unreachable!()
            };
            assert_eq!(line, garbled_line, "{e}");
            assert_eq!(column, "Ticks", "{e}");
            assert!(e.to_string().contains("glitch"), "{e}");
        }
        other => panic!("expected the garbled line refused, got {other:?}"),
    }
    // The same log without the garbled line reads, and matches with small lap numbers.
    let clean: String = text
        .lines()
        .enumerate()
        .filter(|(k, _)| k + 1 != garbled_line)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let log = csv::read_with("fuzz", &clean, &opts).unwrap();
    let track = Track::builtin("synthetic-london-2016").unwrap();
    let frame = mileage_studio::log::GeoFrame::for_track(&track);
    let m = mileage_studio::log::match_log(&log, &track, &frame, &Default::default()).unwrap();
    assert!(m.report.laps.iter().all(|l| l.lap < 10));
    let _ = mileage_studio::log::match_report_text(&m.report);
}

/// The same overflow reached through time: a position-less log whose clock jumps by
/// 10³⁰⁰ s integrates its speed to a distance no lap number holds: the reader takes it
/// (a long pause is no error), the match refuses it with the line.
#[test]
fn log_whose_distance_runs_to_infinity_is_refused_by_the_match() {
    use mileage_studio::log::{csv, match_log, GeoFrame, ReadOptions, SpeedUnit};
    let mut text = String::from("time_s,speed_kmh\n");
    for k in 0..20 {
        text.push_str(&format!("{k},20\n"));
    }
    text.push_str("1e300,20\n1.0000000001e300,20\n");
    let opts = ReadOptions {
        speed_unit: Some(SpeedUnit::Kmh),
        ..Default::default()
    };
    let log = csv::read_with("fuzz", &text, &opts).unwrap();
    let track = Track::builtin("synthetic-london-2016").unwrap();
    let frame = GeoFrame::for_track(&track);
    match match_log(&log, &track, &frame, &Default::default()) {
        Err(e) => assert!(e.to_string().contains("distance along the lap"), "{e}"),
        Ok(m) => panic!("matched {} laps", m.report.laps.len()),
    }
}
