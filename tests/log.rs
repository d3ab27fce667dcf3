#![cfg(not(target_arch = "wasm32"))]
//! Logged laps: the three importers on small files written for the purpose, the real
//! Silesia Ring logged lap map-matched onto the built-in track, a synthetic two-lap log
//! made by the simulator, the overlay resampling, and the bad logs each refused with a
//! clear error.

use mileage_studio::log::{
    match_log, Channel, GeoFrame, Log, LogError, LogFormat, MatchOptions, OverlayOptions,
    UnmatchReason,
};
use mileage_studio::track::BUILTIN_TRACKS;
use mileage_studio::{Design, Simulator, Track};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const SILESIA_LOG: &str = include_str!("data/silesia_ring_2025_lap6_telemetry.csv");
const SMALL_CSV: &str = include_str!("data/logs/silesia_start.csv");
const SMALL_GPX: &str = include_str!("data/logs/silesia_start.gpx");
const SMALL_RC: &str = include_str!("data/logs/silesia_start_racechrono.csv");

fn silesia() -> (Track, GeoFrame) {
    let track = Track::builtin("silesia-ring-2025").unwrap();
    let text = BUILTIN_TRACKS
        .iter()
        .find(|(n, _)| *n == "silesia-ring-2025")
        .unwrap()
        .1;
    let frame = GeoFrame::from_track_file(&track, text).unwrap();
    (track, frame)
}

#[test]
fn silesia_logged_lap_matches_the_builtin_track() {
    let log = Log::from_text("silesia_ring_2025_lap6_telemetry.csv", SILESIA_LOG).unwrap();
    assert_eq!(log.format, LogFormat::Csv);
    // 858 data rows; the last 244 have no speed (track points appended to the file).
    assert_eq!(log.samples.len(), 614);
    assert_eq!(log.skipped_rows, 244);
    assert!(!log.has_time());
    assert_eq!(log.consumption_column.as_deref(), Some("consumption_live"));

    let (track, frame) = silesia();
    // The organisers' grid is a transverse-Mercator plan (PUWG 1992 by its numbers):
    // rotated about 0.7° from true north at 18.1° E. The fitted frame takes that out.
    let fit_rms = frame.fit_rms_m.unwrap();
    eprintln!(
        "silesia frame: rms {fit_rms:.4} m, rotation {:.3}°, scale {:.6}",
        frame.rotation_deg, frame.scale
    );
    assert!(fit_rms < 0.05, "frame fit rms {fit_rms} m");
    assert!(
        (0.3..1.2).contains(&frame.rotation_deg.abs()),
        "{}",
        frame.rotation_deg
    );

    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let r = &m.report;
    eprintln!(
        "silesia: samples {} matched {} laps {:?} median {:?} p95 {:?} max {:?} unmatched {:?}",
        r.samples,
        r.matched,
        r.laps,
        r.median_offset_m,
        r.p95_offset_m,
        r.max_offset_m,
        r.unmatched_by_reason
    );
    assert_eq!(r.samples, 614);
    // Every sample lies on the track: a real lap driven on it.
    assert_eq!(r.matched, 614);
    assert_eq!(r.time, "reconstructed");
    assert_eq!(r.complete_laps, 1);
    // The car drives its own line on a track about 8 m wide, and phone-grade GPS is good to
    // a few metres: the median offset from the surveyed centre line is a few metres
    // (measured 2.0 m), the 95th percentile well under the half-width plus GPS error
    // (measured 4.5 m; 5.9 m at most).
    let median = r.median_offset_m.unwrap();
    let p95 = r.p95_offset_m.unwrap();
    assert!(median < 3.0, "median offset {median} m");
    assert!(p95 < 8.0, "p95 offset {p95} m");
    // A 1319.6 m lap at a mean 25.7 km/h takes about 185 s; the time rebuilt from
    // distance and speed must agree with that within a few per cent.
    let lap = r.laps.iter().find(|l| l.complete).unwrap();
    eprintln!("silesia lap: {lap:?}");
    assert!(
        (170.0..200.0).contains(&lap.duration_s),
        "{}",
        lap.duration_s
    );
    // Monotone along the lap.
    assert!(m
        .samples
        .windows(2)
        .all(|w| w[1].distance_m >= w[0].distance_m));

    // Without the grid's rotation (plain equirectangular about the origin) the offsets
    // grow by the rotation times the distance from the origin (measured: median 2.7 m,
    // p95 5.7 m).
    let plain = GeoFrame::for_track(&track);
    let mp = match_log(&log, &track, &plain, &MatchOptions::default()).unwrap();
    eprintln!(
        "silesia, equirectangular frame: median {:?} p95 {:?}",
        mp.report.median_offset_m, mp.report.p95_offset_m
    );
    assert!(mp.report.median_offset_m.unwrap() > median);

    // JSON keys of the report are final.
    let v = serde_json::to_value(r).unwrap();
    for key in [
        "samples",
        "matched",
        "laps",
        "complete_laps",
        "median_offset_m",
        "p95_offset_m",
        "unmatched",
        "unmatched_by_reason",
        "time",
        "frame",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
}

#[test]
fn overlay_resamples_the_logged_lap_onto_simulated_positions() {
    let log = Log::from_text("lap6", SILESIA_LOG).unwrap();
    let (track, frame) = silesia();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let lap = m.best_lap().unwrap();
    let positions: Vec<f64> = (0..=track.steps()).map(|i| track.x_m(i)).collect();
    let o = m.overlay(lap, &positions, &OverlayOptions::default());
    assert_eq!(o.speed_kmh.len(), positions.len());
    // The lap is covered nearly everywhere (the lap line through the neighbouring lap's
    // samples, where there are any).
    assert!(
        o.covered as f64 > 0.97 * positions.len() as f64,
        "{}",
        o.covered
    );
    let (lo, hi) = o
        .speed_kmh
        .iter()
        .filter(|v| !v.is_nan())
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo >= 18.0 - 1e-9 && hi <= 33.7 + 1e-9, "{lo} {hi}");
    assert!(o.consumption.is_some() && o.current_a.is_none());
    // Time since the lap line increases along the lap.
    let t: Vec<f64> = o.time_s.iter().copied().filter(|v| !v.is_nan()).collect();
    assert!(t.windows(2).all(|w| w[1] >= w[0] - 1e-9));

    // Half a log covers half a lap: the rest is NaN, written as null in JSON.
    let half: String = SILESIA_LOG.lines().take(300).collect::<Vec<_>>().join("\n");
    let hl = Log::from_text("half", &half).unwrap();
    let hm = match_log(&hl, &track, &frame, &MatchOptions::default()).unwrap();
    let ho = hm.overlay(
        hm.best_lap().unwrap(),
        &positions,
        &OverlayOptions::default(),
    );
    assert!(ho.speed_kmh.last().unwrap().is_nan());
    assert!(ho.covered < positions.len() * 3 / 4);
    let json = serde_json::to_string(&ho).unwrap();
    assert!(json.contains("null"));
}

/// Gaussian noise from a seeded generator (Box–Muller).
fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u = |r: &mut Xoshiro256PlusPlus| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

#[test]
fn a_synthetic_two_lap_log_matches_to_its_own_positions() {
    let design = Design::default_design();
    let track = Track::builtin(&design.track).unwrap();
    let mut sim = Simulator::new(&design, &track).unwrap();
    let lap = sim.simulate(&design.strategy, true);
    let trace = lap.trace.unwrap();
    let (x, t, v) = (
        trace.column("position_m").unwrap(),
        trace.column("time_s").unwrap(),
        trace.column("speed_kmh").unwrap(),
    );
    let frame = GeoFrame::for_track(&track);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let lap_time = *t.last().unwrap();
    let mut text = String::from("time_s,lat,lon,speed_kmh\n");
    let mut truth = Vec::new();
    let dt = 0.5;
    let mut time = 0.25;
    while time < 2.0 * lap_time {
        let (k, tl) = if time < lap_time {
            (0.0, time)
        } else {
            (1.0, time - lap_time)
        };
        let j = t.partition_point(|&v| v <= tl).clamp(1, t.len() - 1);
        let f = (tl - t[j - 1]) / (t[j] - t[j - 1]);
        let pos = x[j - 1] + f * (x[j] - x[j - 1]);
        let speed = v[j - 1] + f * (v[j] - v[j - 1]);
        let node = track.node_at(pos);
        let (e, n) = (
            track.east_m[node] + 2.5 * gauss(&mut rng),
            track.north_m[node] + 2.5 * gauss(&mut rng),
        );
        let [lon, lat] = frame.to_lon_lat(e, n);
        text.push_str(&format!("{time:.2},{lat:.8},{lon:.8},{speed:.2}\n"));
        truth.push(k * track.length_m + pos);
        time += dt;
    }
    let log = Log::from_text("synthetic", &text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let r = &m.report;
    eprintln!(
        "synthetic: samples {} matched {} complete {} median {:?} p95 {:?}",
        r.samples, r.matched, r.complete_laps, r.median_offset_m, r.p95_offset_m
    );
    assert_eq!(r.time, "logged");
    assert_eq!(r.complete_laps, 2);
    // 2.5 m of GPS noise per axis: the lateral part has median |N(0, 2.5)| = 1.7 m.
    let median = r.median_offset_m.unwrap();
    assert!((1.2..2.3).contains(&median), "{median}");
    assert!(r.matched as f64 >= 0.99 * r.samples as f64);
    // Along the lap, each matched sample lands within GPS error of where the car was.
    let mut errs: Vec<f64> = m
        .samples
        .iter()
        .map(|s| (s.distance_m - truth[s.index]).abs())
        .collect();
    errs.sort_by(f64::total_cmp);
    let p95 = errs[errs.len() * 95 / 100];
    assert!(p95 < 6.0, "p95 along-track error {p95} m");
}

#[test]
fn each_format_parses_from_a_small_file() {
    let (track, frame) = silesia();
    let opts = MatchOptions::default();

    let csv = Log::from_text("silesia_start.csv", SMALL_CSV).unwrap();
    assert_eq!(csv.format, LogFormat::Csv);
    assert_eq!(csv.samples.len(), 20);
    assert_eq!(csv.skipped_rows, 1);
    assert!((csv.samples[0].speed_mps - 7.0).abs() < 1e-12);
    assert_eq!(csv.samples[3].current_a, Some(12.5));
    assert_eq!(csv.samples[3].power_w, Some(300.0));
    assert_eq!(csv.samples[5].time_s, Some(5.0));
    // Line numbers count the two comment lines and the header.
    assert_eq!(csv.samples[0].line, 4);

    let gpx = Log::from_text("silesia_start.gpx", SMALL_GPX).unwrap();
    assert_eq!(gpx.format, LogFormat::Gpx);
    assert_eq!(gpx.samples.len(), 20);
    assert!((gpx.samples[10].speed_mps - 7.10).abs() < 1e-12);
    assert_eq!(gpx.samples[10].time_s, Some(10.0));
    assert_eq!(gpx.start_unix_s, Some(1_748_081_730.0));

    let rc = Log::from_text("silesia_start_racechrono.csv", SMALL_RC).unwrap();
    assert_eq!(rc.format, LogFormat::Racechrono);
    // One sample per GPS update; the in-between rows (accelerometer, OBD, CAN) update
    // other channels only.
    assert_eq!(rc.samples.len(), 20);
    // The GPS speed (m/s) is used, not the OBD one (km/h, 0.4 km/h high).
    assert!((rc.samples[4].speed_mps - 7.04).abs() < 1e-12);
    assert!(rc
        .columns
        .iter()
        .any(|c| c.channel == Channel::Speed && c.unit == "m/s"));
    // The current is the last one logged before the GPS row (none before the first).
    assert_eq!(rc.samples[0].current_a, None);
    assert_eq!(rc.samples[3].current_a, Some(12.5));
    assert_eq!(rc.samples[12].current_a, Some(0.0));
    assert_eq!(rc.samples[2].time_s, Some(2.0));
    assert!(rc.notes.iter().any(|n| n.contains("ignored")));

    // All three are the same 140 m of the Silesia Ring: they match where they were made.
    for log in [&csv, &gpx, &rc] {
        let m = match_log(log, &track, &frame, &opts).unwrap();
        assert_eq!(m.report.matched, 20, "{}", log.name);
        let first = &m.samples[0];
        assert!((first.position_m - 5.0).abs() < 1.0, "{}", first.position_m);
        assert!(m.report.p95_offset_m.unwrap() < 0.5);
    }

    // A distance-only CSV is placed by its distance.
    let mut text = String::from("distance_m,speed_kmh\n");
    for k in 0..30 {
        text.push_str(&format!("{},25\n", 100.0 + 10.0 * k as f64));
    }
    let d = Log::from_text("distance", &text).unwrap();
    let m = match_log(&d, &track, &frame, &opts).unwrap();
    assert_eq!(m.report.placed_by, "distance");
    assert_eq!(m.report.median_offset_m, None);
    assert!((m.samples[3].position_m - 130.0).abs() < 1e-9);
    // 10 m at 25 km/h takes 1.44 s.
    assert!((m.samples[1].time_s - 1.44).abs() < 1e-9);
}

#[test]
fn bad_logs_are_refused_with_clear_errors() {
    // No speed column.
    let e = Log::from_text("x", "time_s,lat,lon\n0,50.5,18.1\n").unwrap_err();
    assert!(matches!(e, LogError::NoSpeed { .. }), "{e}");
    assert!(e.to_string().contains("speed_kmh"));

    // Neither position nor distance.
    let e = Log::from_text("x", "time_s,speed_kmh\n0,20\n").unwrap_err();
    assert!(matches!(e, LogError::NoPlace { .. }), "{e}");

    // All speeds zero.
    let mut t = String::from("lat,lon,speed_kmh\n");
    for k in 0..20 {
        t.push_str(&format!("{},18.096,0.0\n", 50.529 + 1e-5 * k as f64));
    }
    let e = Log::from_text("x", &t).unwrap_err();
    assert!(
        matches!(e, LogError::AllSpeedsZero { samples: 20, .. }),
        "{e}"
    );

    // Timestamps going backwards: the line is named.
    let mut t = String::from("time_s,lat,lon,speed_kmh\n");
    for k in 0..20 {
        let time = if k == 12 { 3.0 } else { k as f64 };
        t.push_str(&format!("{time},{},18.096,20\n", 50.529 + 1e-5 * k as f64));
    }
    let e = Log::from_text("x", &t).unwrap_err();
    assert_eq!(
        e,
        LogError::TimeBackwards {
            line: 14,
            time_s: 3.0,
            previous_s: 11.0
        }
    );

    // A log from another place: nothing matches, and the message says how far it is.
    let moved: String = SILESIA_LOG
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.to_string();
            }
            let mut c: Vec<String> = l.split(',').map(String::from).collect();
            if let Ok(lat) = c[1].parse::<f64>() {
                c[1] = format!("{}", lat + 0.5); // 55 km north
            }
            c.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let log = Log::from_text("elsewhere", &moved).unwrap();
    let (track, frame) = silesia();
    let e = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap_err();
    match &e {
        LogError::NothingMatches { nearest_m, .. } => assert!(*nearest_m > 50_000.0),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("another place"));

    // A bad number names line and column; an unknown unit names the valid ones.
    let e = Log::from_text("x", "lat,lon,speed_kmh\n50.5,18.1,fast\n").unwrap_err();
    assert_eq!(
        e,
        LogError::BadNumber {
            line: 2,
            column: "speed_kmh".into(),
            text: "fast".into()
        }
    );
    let e = Log::from_text("x", "lat,lon,speed (furlongs/fortnight)\n").unwrap_err();
    assert!(matches!(e, LogError::UnknownUnit { .. }), "{e}");
    // Not text; empty; a RaceChrono export of another version.
    assert!(matches!(
        Log::from_bytes("x", &[0xff, 0xfe, 0x00]),
        Err(LogError::NotText { .. })
    ));
    assert!(matches!(
        Log::from_text("x", "\n\n"),
        Err(LogError::Empty { .. })
    ));
    let e = Log::from_text("x", &SMALL_RC.replace("Format,3", "Format,2")).unwrap_err();
    assert!(matches!(e, LogError::RaceChrono { line: 2, .. }), "{e}");
}

#[test]
fn a_sample_off_the_track_and_one_going_backwards_are_reported_not_fatal() {
    let (track, frame) = silesia();
    let base = Log::from_text("lap6", SILESIA_LOG).unwrap();
    let mut log = base.clone();
    // Sample 100 jumps 1 km east (a GPS glitch); samples 200–202 go back to where the car
    // was 40 samples before.
    let [lon0, lat0] = frame.to_lon_lat(1000.0, 0.0);
    let [lon1, lat1] = frame.to_lon_lat(0.0, 0.0);
    let s = &mut log.samples[100];
    s.lon_deg = Some(s.lon_deg.unwrap() + (lon0 - lon1));
    s.lat_deg = Some(s.lat_deg.unwrap() + (lat0 - lat1));
    for k in 200..203 {
        log.samples[k].lat_deg = base.samples[k - 40].lat_deg;
        log.samples[k].lon_deg = base.samples[k - 40].lon_deg;
    }
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let r = &m.report;
    assert_eq!(r.matched, 614 - 4);
    let reasons: Vec<(usize, UnmatchReason)> =
        r.unmatched.iter().map(|u| (u.index, u.reason)).collect();
    assert_eq!(
        reasons,
        vec![
            (100, UnmatchReason::TooFar),
            (200, UnmatchReason::GoingBackwards),
            (201, UnmatchReason::GoingBackwards),
            (202, UnmatchReason::GoingBackwards),
        ]
    );
    assert_eq!(r.unmatched_by_reason.get("going_backwards"), Some(&3));
}
