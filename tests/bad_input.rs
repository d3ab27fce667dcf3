#![cfg(not(target_arch = "wasm32"))]
//! Bad input: each case gets its own typed error that names the field or row, the value,
//! and what would be valid. Nothing panics.

mod common;

use common::{design, repo_track};
use mileage_studio::design::DEFAULT_DESIGN_JSON;
use mileage_studio::error::{DesignError, Error, StrategyError, TrackError};
use mileage_studio::sim::Violation;
use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::track::{Track, TrackOptions, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};

fn import(text: &str) -> Result<Track, TrackError> {
    Track::from_text("bad", text, &TrackOptions::default())
}

fn silesia_lines() -> Vec<String> {
    repo_track("silesia_ring_2025.csv")
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn empty_file() {
    assert!(matches!(import(""), Err(TrackError::Empty { .. })));
    assert!(matches!(import("   \n\n"), Err(TrackError::Empty { .. })));
    // A header and nothing else.
    let header = &silesia_lines()[0];
    assert!(matches!(import(header), Err(TrackError::Empty { .. })));
}

#[test]
fn truncated_file() {
    let text = repo_track("silesia_ring_2025.csv");
    // Cut in the middle of a row: the last row has too few fields.
    let cut = &text[..text.len() / 2];
    let cut = &cut[..cut.rfind(',').unwrap()];
    let e = import(cut).unwrap_err();
    assert!(matches!(e, TrackError::BadRow { .. }), "{e}");
    assert!(e.to_string().contains("truncated"));
}

#[test]
fn missing_column() {
    let lines = silesia_lines();
    let text: String = lines
        .iter()
        .map(|l| l.splitn(4, ',').take(3).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let e = import(&text).unwrap_err();
    match &e {
        TrackError::MissingColumn { column, .. } => assert_eq!(column, "UTMY"),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("UTMY") && e.to_string().contains("needs"));
}

#[test]
fn text_in_a_number() {
    let mut lines = silesia_lines();
    let mut f: Vec<String> = lines[100].split(',').map(str::to_string).collect();
    f[1] = "two hundred".into();
    lines[100] = f.join(",");
    let e = import(&lines.join("\n")).unwrap_err();
    match &e {
        TrackError::BadNumber { row, column, text } => {
            assert_eq!(*row, 101);
            assert_eq!(column, "Elevation (m)");
            assert_eq!(text, "two hundred");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn nan_and_infinity() {
    for bad in ["NaN", "inf", "-infinity"] {
        let mut lines = silesia_lines();
        let mut f: Vec<String> = lines[50].split(',').map(str::to_string).collect();
        f[2] = bad.into();
        lines[50] = f.join(",");
        let e = import(&lines.join("\n")).unwrap_err();
        assert!(
            matches!(&e, TrackError::NonFinite { row: 51, column, .. } if column == "UTMX"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn lap_that_does_not_close() {
    let lines = silesia_lines();
    let text = lines[..lines.len() - 200].join("\n");
    let e = import(&text).unwrap_err();
    match e {
        TrackError::NotClosed { gap_m, tolerance_m } => {
            assert!(gap_m > 100.0 && tolerance_m == 5.0)
        }
        other => panic!("{other}"),
    }
}

#[test]
fn distances_that_go_backwards() {
    let mut lines = silesia_lines();
    let mut f: Vec<String> = lines[300].split(',').map(str::to_string).collect();
    f[0] = "250.5".into();
    lines[300] = f.join(",");
    let e = import(&lines.join("\n")).unwrap_err();
    match e {
        TrackError::DistanceNotIncreasing {
            row,
            distance_m,
            previous_m,
        } => {
            assert_eq!(row, 301);
            assert_eq!(distance_m, 250.5);
            assert_eq!(previous_m, 298.0);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn elevation_spike() {
    let mut lines = silesia_lines();
    let mut f: Vec<String> = lines[700].split(',').map(str::to_string).collect();
    f[1] = "245.0".into();
    lines[700] = f.join(",");
    let e = import(&lines.join("\n")).unwrap_err();
    match e {
        TrackError::ElevationSpike {
            row, elevation_m, ..
        } => {
            assert_eq!(row, 701);
            assert_eq!(elevation_m, 245.0);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn unknown_track_format() {
    let e = import("speed,time\n1,2\n").unwrap_err();
    assert!(matches!(e, TrackError::UnknownFormat { .. }));
    assert!(e.to_string().contains("Distance from Lap Line"));
    assert!(e.to_string().contains("latitude and longitude"));
    // A header that names a position goes to the header-named table, which counts rows.
    assert!(matches!(
        import("lat,lon\n1,2\n"),
        Err(TrackError::TooFewRows { rows: 1, .. })
    ));
    assert!(matches!(
        import("<gpx><trk></trk></gpx>"),
        Err(TrackError::Gpx(_))
    ));
}

#[test]
fn bad_segment_rows() {
    let e = import("type,length_m,radius_m,elevation_m\nstart,,,0\nstraight,100,,\nleft,30,,\n")
        .unwrap_err();
    assert!(
        matches!(&e, TrackError::BadSegment { row: 4, message } if message.contains("radius_m")),
        "{e}"
    );
    let e = import("type,length_m,radius_m,elevation_m\nstart,,,0\nwiggle,100,,\n").unwrap_err();
    assert!(e.to_string().contains("unknown type `wiggle`"));
}

fn design_with(edit: impl Fn(&mut serde_json::Value)) -> Result<Design, Error> {
    let mut v: serde_json::Value =
        serde_json::from_str(mileage_studio::design::DEFAULT_DESIGN_JSON).unwrap();
    edit(&mut v);
    Design::from_json(&v.to_string())
}

fn out_of_range(r: Result<Design, Error>) -> (String, f64, String) {
    match r {
        Err(Error::Design(DesignError::OutOfRange {
            field,
            value,
            valid,
        })) => (field, value, valid),
        other => panic!("{other:?}"),
    }
}

#[test]
fn negative_or_zero_mass() {
    for m in [-5.0, 0.0] {
        let (field, value, valid) =
            out_of_range(design_with(|v| v["vehicle"]["vehicle_mass_kg"] = m.into()));
        assert_eq!(field, "vehicle.vehicle_mass_kg");
        assert_eq!(value, m);
        assert!(valid.starts_with("(0,"), "{valid}");
    }
    // NaN cannot be written in JSON; a string instead of a number is a parse error naming it.
    let e = design_with(|v| v["vehicle"]["vehicle_mass_kg"] = "heavy".into()).unwrap_err();
    assert!(e.to_string().contains("invalid type"), "{e}");
}

#[test]
fn negative_or_zero_area() {
    let (field, value, _) = out_of_range(design_with(|v| {
        v["vehicle"]["frontal_area_m2"] = 0.0.into()
    }));
    assert_eq!((field.as_str(), value), ("vehicle.frontal_area_m2", 0.0));
}

#[test]
fn negative_or_zero_radius() {
    let (field, value, valid) =
        out_of_range(design_with(|v| v["tyres"]["radius_m"] = (-0.2).into()));
    assert_eq!((field.as_str(), value), ("tyres.radius_m", -0.2));
    assert!(valid.contains("m"));
}

#[test]
fn unknown_motor() {
    let e =
        design_with(|v| v["motor"] = serde_json::json!({"catalogue": "warp-drive"})).unwrap_err();
    match e {
        Error::Design(DesignError::UnknownMotor { id, known }) => {
            assert_eq!(id, "warp-drive");
            assert!(known.contains("bg95x80-class"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn unknown_field_and_wrong_schema() {
    let e = design_with(|v| v["vehicle"]["colour"] = "red".into()).unwrap_err();
    assert!(e.to_string().contains("unknown field `colour`"), "{e}");
    // A newer schema is refused with the reason; one no build wrote, too.
    for (n, why) in [
        (4u64, "newer Mileage Studio"),
        (0, "no Mileage Studio wrote"),
    ] {
        let e = design_with(|v| v["schema"] = n.into()).unwrap_err();
        assert!(
            matches!(&e, Error::Design(DesignError::Schema { found, .. }) if *found == n),
            "{e}"
        );
        assert!(e.to_string().contains(why), "{e}");
    }
    let e = design_with(|v| v["schema"] = "two".into()).unwrap_err();
    assert!(e.to_string().contains("not a whole number"), "{e}");
    let e = design_with(|v| v["strategy"][0]["amps"] = 3.into()).unwrap_err();
    assert!(e.to_string().contains("amps"), "{e}");
}

#[test]
fn a_schema_1_file_migrates_and_says_so() {
    // A schema-1 file as the first release wrote it: no provenance, constant currents.
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["schema"] = 1.into();
    v.as_object_mut().unwrap().remove("provenance");
    let (d, m) = Design::from_json_migrating(&v.to_string()).unwrap();
    let m = m.expect("migrated");
    assert_eq!((m.from, m.to), (1, 3));
    assert!(m.notes[0].contains("schema 1 → 2"), "{:?}", m.notes);
    assert!(m.notes[1].contains("schema 2 → 3"), "{:?}", m.notes);
    assert_eq!(d.schema, 3);
    assert!(d.provenance.is_empty());
    // Everything else reads as before: the same lap.
    let base = Design::default_design();
    assert_eq!(d.vehicle, base.vehicle);
    assert_eq!(d.strategy, base.strategy);
    // Written back, it is a current file that loads without migration.
    let (_, again) = Design::from_json_migrating(&d.to_json()).unwrap();
    assert!(again.is_none());
    // The current schema needs no migration.
    assert!(Design::from_json_migrating(DEFAULT_DESIGN_JSON)
        .unwrap()
        .1
        .is_none());
}

#[test]
fn a_schema_2_file_gets_the_default_margin_and_says_so() {
    // A schema-2 file had no lap-time margin: the optimiser aimed at the limit itself.
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["schema"] = 2.into();
    v["event"]
        .as_object_mut()
        .unwrap()
        .remove("lap_time_margin_s");
    let (d, m) = Design::from_json_migrating(&v.to_string()).unwrap();
    let m = m.expect("migrated");
    assert_eq!((m.from, m.to), (2, 3));
    assert!(
        m.notes[0].contains("schema 2 → 3") && m.notes[0].contains("5.0 s"),
        "{:?}",
        m.notes
    );
    assert_eq!(
        d.event.lap_time_margin_s,
        mileage_studio::design::DEFAULT_LAP_TIME_MARGIN_S
    );
    // A margin that leaves no time to drive is refused with the range.
    let e = design_with(|v| v["event"]["lap_time_margin_s"] = 322.5.into()).unwrap_err();
    match &e {
        Error::Design(DesignError::OutOfRange {
            field,
            value,
            valid,
        }) => {
            assert_eq!(field, "event.lap_time_margin_s");
            assert_eq!(*value, 322.5);
            assert!(valid.contains("322.5)"), "{valid}");
        }
        other => panic!("{other}"),
    }
    assert!(design_with(|v| v["event"]["lap_time_margin_s"] = (-1.0).into()).is_err());
}

#[test]
fn overlapping_sections() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let s = Strategy {
        sections: vec![
            Section::motor(0.0, 300.0, 30.0),
            Section::motor(250.0, 300.0, 30.0),
            Section::Brake { start_m: 2150.0 },
        ],
    };
    match sim.check_strategy(&s) {
        Err(StrategyError::Overlap {
            first: 1,
            second: 2,
            first_end_m,
            second_start_m,
        }) => {
            assert_eq!((first_end_m, second_start_m), (300.0, 250.0));
        }
        other => panic!("{other:?}"),
    }
    // Simulated anyway (an optimiser may ask), it is reported as a violation with where.
    let r = sim.simulate(&s, false);
    assert!(
        r.violations.iter().any(
            |v| matches!(v, Violation::Overlap { first: 1, second: 2, at_m } if *at_m == 250.0)
        ),
        "{:?}",
        r.violations
    );
}

#[test]
fn strategy_that_stalls_on_the_bridge() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    // Only a start: the car coasts into the bridge climb (691.8–891.8 m) and stops on it.
    let s = Strategy {
        sections: vec![
            Section::motor(0.0, 250.0, 25.0),
            Section::Brake { start_m: 2190.0 },
        ],
    };
    sim.check_strategy(&s).unwrap();
    let r = sim.simulate(&s, true);
    assert!(!r.completed && !r.feasible);
    let stall = r
        .violations
        .iter()
        .find_map(|v| match v {
            Violation::Stall { at_m } => Some(*at_m),
            _ => None,
        })
        .expect("a stall");
    assert!((691.0..=892.0).contains(&stall), "stalled at {stall}");
    assert!(r.distance_m < stall + 1.0);
    assert!(r
        .trace
        .unwrap()
        .columns
        .iter()
        .all(|c| c.iter().all(|v| v.is_finite())));
}

#[test]
fn strategy_out_of_range_values() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let sim = Simulator::new(&d, &t).unwrap();
    let s = Strategy {
        sections: vec![Section::motor(0.0, 100.0, 500.0)],
    };
    match sim.check_strategy(&s) {
        Err(StrategyError::OutOfRange {
            index: 1,
            field,
            value,
            valid,
        }) => {
            assert_eq!((field.as_str(), value), ("current_a", 500.0));
            assert!(valid.contains("90"), "{valid}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        sim.check_strategy(&Strategy::default()),
        Err(StrategyError::Empty)
    ));
    assert!(matches!(
        Strategy::from_json("[{\"kind\":\"fly\"}]"),
        Err(StrategyError::Parse(_))
    ));
}

#[test]
fn no_start_section_cannot_start() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let s = Strategy {
        sections: vec![
            Section::motor(10.0, 100.0, 30.0),
            Section::Brake { start_m: 2150.0 },
        ],
    };
    let r = sim.simulate(&s, false);
    assert_eq!(r.violations, vec![Violation::CannotStart { at_m: 0.0 }]);
    assert!(r.hydrogen_kg == 0.0 && r.km_per_m3 == 0.0);
}

// ---------------------------------------------------------------------------------------
// Logs: each reader's broken files name the line and the column; in the studio the
// previous log stays.

mod logs {
    use mileage_studio::log::{Log, LogError, ReadOptions, SpeedUnit};
    use mileage_studio::studio::Studio;

    fn kmh() -> ReadOptions {
        ReadOptions {
            speed_unit: Some(SpeedUnit::Kmh),
            ..ReadOptions::default()
        }
    }

    /// `n` rows of a position-less 1 Hz log, with `bad` put in at row `at` (0-based).
    fn sem(n: usize, at: usize, bad: &str) -> String {
        let mut t = String::from("Time,State,Ticks,Speed,Volts,Amps\n");
        for k in 0..n {
            let row = format!("{k}.0,DRIVE,{},25.0,24.0,12.0", 4 * k);
            t.push_str(&if k == at { bad.to_string() } else { row });
            t.push('\n');
        }
        t
    }

    #[test]
    fn a_speed_without_a_unit_is_refused_naming_the_units() {
        let e = Log::from_text("x", &sem(20, 99, "")).unwrap_err();
        assert_eq!(
            e,
            LogError::SpeedUnitMissing {
                line: 1,
                column_number: 4,
                column: "Speed".into(),
                hint: String::new(),
            }
        );
        let msg = e.to_string();
        assert!(msg.contains("km/h, m/s or mph"), "{msg}");
        // Positions and times say which unit it looks like (but it is still refused).
        let mut t = String::from("time,lat,lon,speed\n");
        for k in 0..30 {
            // 10 m a second north: 36 in km/h.
            t.push_str(&format!(
                "{k},{},18.1,36.0\n",
                50.5 + k as f64 * 10.0 / 111_195.0
            ));
        }
        let e = Log::from_text("x", &t).unwrap_err();
        assert!(e.to_string().contains("suggest km/h"), "{e}");
        let log = Log::from_text_with("x", &t, &kmh()).unwrap();
        assert!((log.samples[0].speed_mps - 10.0).abs() < 1e-9);
        assert!(matches!(
            mileage_studio::log::SpeedUnit::parse("furlongs"),
            Err(LogError::BadSpeedUnit { .. })
        ));
    }

    #[test]
    fn broken_cells_of_a_positionless_log_name_their_line_and_column() {
        let e = Log::from_text_with("x", &sem(20, 5, "5.0,DRIVE,20,fast,24.0,12.0"), &kmh())
            .unwrap_err();
        assert_eq!(
            e,
            LogError::BadNumber {
                line: 7,
                column: "Speed".into(),
                text: "fast".into()
            }
        );
        let wheel = ReadOptions {
            wheel_circumference_m: Some(1.73),
            ..kmh()
        };
        let e = Log::from_text_with("x", &sem(20, 5, "5.0,DRIVE,-3,25.0,24.0,12.0"), &wheel)
            .unwrap_err();
        assert!(
            matches!(&e, LogError::OutOfRange { line: 7, column, .. } if column == "wheel ticks"),
            "{e}"
        );
        // Time going backwards in a log placed by its time.
        let e = Log::from_text_with("x", &sem(20, 8, "2.0,DRIVE,32,25.0,24.0,12.0"), &kmh())
            .unwrap_err();
        assert!(matches!(e, LogError::TimeBackwards { line: 10, .. }), "{e}");
        // Ticks but no wheel and no time: nothing to place it by.
        let e = Log::from_text_with("x", "Ticks,Speed\n1,20\n2,20\n", &kmh()).unwrap_err();
        assert!(matches!(e, LogError::TicksNeedCircumference { .. }), "{e}");
        assert!(e.to_string().contains("--wheel-circumference-m"));
        // A wheel no car has.
        let e = Log::from_text_with(
            "x",
            &sem(20, 99, ""),
            &ReadOptions {
                wheel_circumference_m: Some(40.0),
                ..kmh()
            },
        )
        .unwrap_err();
        assert!(matches!(e, LogError::BadOption { .. }), "{e}");
        // A lap number that is not one.
        let mut t = String::from("time_s,distance_m,speed_kmh,lap\n");
        for k in 0..20 {
            t.push_str(&format!(
                "{k},{},20,{}\n",
                5 * k,
                if k == 3 { "1.5" } else { "1" }
            ));
        }
        let e = Log::from_text("x", &t).unwrap_err();
        assert_eq!(
            e,
            LogError::BadLap {
                line: 5,
                column: "lap".into(),
                text: "1.5".into()
            }
        );
    }

    #[test]
    fn broken_racechrono_and_trackaddict_files_name_their_line() {
        let rc = include_str!("data/logs/racechrono_data_logging.csv");
        // A cell that is not a number in a data row.
        let lines: Vec<&str> = rc.lines().collect();
        let mut broken: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        broken[14] = broken[14].replacen("50.5", "fifty", 1);
        let e = Log::from_text("x", &broken.join("\n")).unwrap_err();
        assert!(
            matches!(&e, LogError::BadNumber { line: 15, column, .. } if column == "latitude"),
            "{e}"
        );
        // A data row with a time stamp that is not a time.
        let mut broken: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        broken[16] = broken[16].replacen("1748081732.000", "soon", 1);
        let e = Log::from_text("x", &broken.join("\n")).unwrap_err();
        assert!(matches!(e, LogError::BadTime { line: 17, .. }), "{e}");
        // TrackAddict with a ragged row between its markers.
        let ta = "# RaceRender Data: TrackAddict 4.8.2 on Android 14\n\
            \"Time\",\"GPS_Update\",\"Latitude\",\"Longitude\",\"Speed (Km/h)\"\n\
            0.0,1,50.5,18.1,20\n# Lap 1: 00:01:00.000\n1.0,1,50.5001\n";
        let e = Log::from_text("x", ta).unwrap_err();
        assert!(matches!(e, LogError::BadRow { line: 5, .. }), "{e}");
    }

    #[test]
    fn in_the_studio_a_refused_log_keeps_the_previous_one() {
        let mut s = Studio::default();
        let good = sem(60, 99, "");
        s.set_log_text_with("good.csv", &good, &kmh()).unwrap();
        let before = s.log_text();
        let saved = s.saved_state();
        for (text, opts) in [
            (sem(20, 99, ""), ReadOptions::default()),
            (sem(20, 5, "5.0,DRIVE,20,fast,24.0,12.0"), kmh()),
            ("Ticks,Speed\n1,20\n".to_string(), kmh()),
        ] {
            assert!(s.set_log_text_with("bad.csv", &text, &opts).is_err());
            assert_eq!(s.log_text(), before);
            assert_eq!(s.saved_state(), saved);
        }
        // Re-reading with options that do not work keeps it too.
        assert!(s.set_log_options(&ReadOptions::default()).is_err());
        assert_eq!(s.log_text(), before);
    }
}
