#![cfg(not(target_arch = "wasm32"))]
//! Logged laps: the importers on small files written for the purpose (CSV, GPX, RaceChrono
//! with and without a track name and in a data-logging session, TrackAddict with its `#`
//! markers, a Shell Eco-marathon car's own log without GPS), the real Silesia Ring logged
//! lap map-matched onto the built-in track, a synthetic two-lap log made by the simulator,
//! logs placed by speed and time, wheel ticks or lap markers, the overlay resampling, the
//! log kept in the studio's saved state, and the bad logs each refused with a clear error.

use mileage_studio::log::{
    match_log, Channel, DistanceSource, GeoFrame, Log, LogError, LogFormat, MarkerKind,
    MatchOptions, OverlayOptions, ReadOptions, SpeedUnit, UnmatchReason,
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

    // Neither position nor distance nor time (a time alone places a log: by its speed).
    let e = Log::from_text("x", "speed_kmh,current_a\n20,1\n").unwrap_err();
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
    // A RaceChrono export with no row of channel names.
    let e = Log::from_text(
        "x",
        "This file is created using RaceChrono v8\nFormat,3\nSession title,x\n\n1,2,3\n",
    )
    .unwrap_err();
    assert!(matches!(e, LogError::RaceChrono { line: 1, .. }), "{e}");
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

// ---------------------------------------------------------------------------------------
// Files a team actually has: RaceChrono without a track name and in a data-logging session,
// TrackAddict with `#` markers inside the data, a Shell Eco-marathon car's own 1 Hz log with
// no GPS. The last two are made here from the simulator's lap of the seed design (their
// generators below; the committed files must be what they make).

const RC_NO_TRACK: &str = include_str!("data/logs/racechrono_no_track_name.csv");
const RC_DATA_LOGGING: &str = include_str!("data/logs/racechrono_data_logging.csv");
const TRACKADDICT: &str = include_str!("data/logs/trackaddict_london.csv");
const SEM_1HZ: &str = include_str!("data/logs/sem_car_1hz_no_gps.csv");

/// The seed design's wheel: 2π × 0.275 m.
const CIRCUMFERENCE_M: f64 = 2.0 * std::f64::consts::PI * 0.275;

/// The committed file `tests/data/logs/NAME` must be `text`, what its generator makes
/// (`MILEAGE_WRITE_TEST_DATA=1 cargo test --test log` writes it).
fn generated(name: &str, committed: &str, text: &str) {
    if std::env::var_os("MILEAGE_WRITE_TEST_DATA").is_some() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/logs")
            .join(name);
        std::fs::write(&p, text).unwrap();
        return;
    }
    assert!(
        committed == text,
        "tests/data/logs/{name} is not what its generator makes; MILEAGE_WRITE_TEST_DATA=1 cargo test --test log rewrites it"
    );
}

/// The seed design's lap on London (its trace: time, position, speed, motor current).
fn london_lap() -> (Design, Track, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let design = Design::default_design();
    let track = Track::builtin(&design.track).unwrap();
    let mut sim = Simulator::new(&design, &track).unwrap();
    let lap = sim.simulate(&design.strategy, true);
    let tr = lap.trace.unwrap();
    let col = |n: &str| tr.column(n).unwrap().to_vec();
    (
        design,
        track,
        col("time_s"),
        col("position_m"),
        col("speed_kmh"),
        col("motor_current_a"),
    )
}

/// Where the car is `tl` seconds into the simulated lap: (position m, speed km/h, current A).
fn at_time(t: &[f64], x: &[f64], v: &[f64], i: &[f64], tl: f64) -> (f64, f64, f64) {
    let j = t.partition_point(|&s| s <= tl).clamp(1, t.len() - 1);
    let f = ((tl - t[j - 1]) / (t[j] - t[j - 1])).clamp(0.0, 1.0);
    (
        x[j - 1] + f * (x[j] - x[j - 1]),
        v[j - 1] + f * (v[j] - v[j - 1]),
        i[j - 1],
    )
}

/// Two laps of the simulated lap with a stand of `stand_s` at the line after each:
/// for a time since the start, (lap index, position m, speed km/h, current A), or `None`
/// after the end.
fn two_laps(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    i: &[f64],
    length_m: f64,
    stand_s: f64,
    time: f64,
) -> Option<(usize, f64, f64, f64)> {
    let lap_time = *t.last().unwrap();
    let period = lap_time + stand_s;
    let k = (time / period).floor();
    if k >= 2.0 {
        return None;
    }
    let tl = time - k * period;
    if tl > lap_time {
        return Some((k as usize, length_m, 0.0, 0.0));
    }
    let (p, s, c) = at_time(t, x, v, i, tl);
    Some((k as usize, p, s, c))
}

/// A Shell Eco-marathon car's own 1 Hz log, no GPS: `Time,State,Ticks,Speed,Target,Duty,
/// Volts,Amps,Temp`, the speed in km/h without a unit in its header (as such loggers
/// write it), ticks a running count of wheel turns (one magnet). Two laps of London from
/// the lap line, 5 s at the line between them; speed noise 0.1 km/h (seeded).
fn sem_log_text() -> String {
    let (_, track, t, x, v, i) = london_lap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(24);
    let mut text = String::from("Time,State,Ticks,Speed,Target,Duty,Volts,Amps,Temp\n");
    let boot_s = 812.0;
    for k in 0.. {
        let time = k as f64;
        let Some((lap, p, s, c)) = two_laps(&t, &x, &v, &i, track.length_m, 5.0, time) else {
            break;
        };
        let travelled = lap as f64 * track.length_m + p;
        let ticks = (travelled / CIRCUMFERENCE_M).floor();
        let speed = (s + 0.1 * gauss(&mut rng)).max(0.0);
        let state = if c > 0.05 {
            "DRIVE"
        } else if s < 0.5 {
            "STOP"
        } else {
            "COAST"
        };
        text.push_str(&format!(
            "{:.1},{state},{ticks:.0},{speed:.1},26.0,{:.0},{:.2},{:.2},{:.1}\n",
            boot_s + time,
            (100.0 * c / 40.0).clamp(0.0, 100.0),
            24.0 - 0.03 * c,
            c,
            31.0 + 0.01 * time
        ));
    }
    text
}

/// TrackAddict's export (RaceRender's data format) of the same two laps from a phone: a
/// `#` preamble, quoted header, rows at 5 Hz of which one a second has a new GPS fix
/// (`GPS_Update` 1; the others repeat it), the `Lap` column, and `#` lines inside the data:
/// `# Lap N: time` where the car crosses the line, `# Pit lane` while it stands after the
/// second lap, `# Session End`. GPS noise 2 m, speed noise 0.3 km/h (seeded).
fn trackaddict_text() -> String {
    let (_, track, t, x, v, i) = london_lap();
    let frame = GeoFrame::for_track(&track);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(42);
    let mut text = String::from(
        "# RaceRender Data: TrackAddict 4.8.2 on Android 14 [hand-made for the tests] (Mode: 0)\n\
         # Vehicle: Urban Concept (synthetic)\n\
         # GPS: Android; Mode: Android\n\
         \"Time\",\"UTC Time\",\"Lap\",\"GPS_Update\",\"GPS_Delay\",\"Latitude\",\"Longitude\",\"Altitude (m)\",\"Speed (Km/h)\",\"Heading\",\"Accuracy (m)\",\"Accel X\",\"Accel Y\"\n",
    );
    let lap_time = *t.last().unwrap();
    let mut fix = (0.0, 0.0, 0.0);
    let mut last_lap = 0;
    let mut pit = false;
    for k in 0.. {
        let time = k as f64 * 0.2;
        let Some((lap, p, s, _)) = two_laps(&t, &x, &v, &i, track.length_m, 6.0, time) else {
            break;
        };
        // The lap counter steps up when the car reaches the line (the stand there is the
        // next lap's).
        let counted = if p >= track.length_m { lap + 1 } else { lap };
        if counted > last_lap {
            let total = lap_time + if last_lap == 0 { 0.0 } else { 6.0 };
            let (m, sec) = ((total / 60.0).floor(), total % 60.0);
            text.push_str(&format!("# Lap {}: 00:{m:02.0}:{sec:06.3}\n", last_lap + 1));
            last_lap = counted;
        }
        if lap == 1 && p >= track.length_m && !pit {
            text.push_str("# Pit lane\n");
            pit = true;
        }
        let update = k % 5 == 0;
        if update {
            let node = track.node_at(p.min(track.length_m));
            let [lon, lat] = frame.to_lon_lat(
                track.east_m[node] + 2.0 * gauss(&mut rng),
                track.north_m[node] + 2.0 * gauss(&mut rng),
            );
            fix = (lat, lon, (s + 0.3 * gauss(&mut rng)).max(0.0));
        }
        text.push_str(&format!(
            "{time:.3},{:.3},{},{},0.000,{:.7},{:.7},12.0,{:.2},90.0,4.0,0.00,0.00\n",
            1_748_081_730.0 + time,
            counted + 1,
            u8::from(update),
            fix.0,
            fix.1,
            fix.2
        ));
    }
    text.push_str("# Session End\n");
    text
}

#[test]
fn the_generated_logs_are_what_their_generators_make() {
    generated("sem_car_1hz_no_gps.csv", SEM_1HZ, &sem_log_text());
    generated("trackaddict_london.csv", TRACKADDICT, &trackaddict_text());
}

#[test]
fn racechrono_without_a_track_name_and_a_data_logging_session_read() {
    let (track, frame) = silesia();
    let opts = MatchOptions::default();
    // A lap timing session with no `Track name` line and a blank line after the first.
    let a = Log::from_text("racechrono_no_track_name.csv", RC_NO_TRACK).unwrap();
    assert_eq!(a.format, LogFormat::Racechrono);
    assert_eq!(a.samples.len(), 20);
    assert!(a.notes.iter().any(|n| n.contains("no track named")));
    assert_eq!(a.summary().logged_laps, Some(1));
    // A data logging session: no laps, a blank line where the track name would be (the
    // reader used to take `Driver name,` for the channel names), the speed three times.
    let b = Log::from_text("racechrono_data_logging.csv", RC_DATA_LOGGING).unwrap();
    eprintln!("data logging notes: {:#?}", b.notes);
    assert_eq!(b.samples.len(), 20);
    assert!(b.samples.iter().all(|s| s.lap.is_none()));
    assert!(b.notes.iter().any(|n| n.contains("Data logging")));
    // The GPS speed (column 15), not the calculated one (column 14, 0.05 m/s low) nor the
    // OBD one: the notes name the others by their sources.
    assert!((b.samples[4].speed_mps - 7.04).abs() < 1e-12);
    let speed = b
        .columns
        .iter()
        .find(|c| c.channel == Channel::Speed)
        .unwrap();
    assert_eq!(speed.source.as_deref(), Some("100: gps"));
    for source in ["calc", "200: obd"] {
        assert!(
            b.notes
                .iter()
                .any(|n| n.contains(&format!("source `{source}`")) && n.contains("ignored")),
            "{source}: {:?}",
            b.notes
        );
    }
    assert_eq!(b.samples[3].current_a, Some(12.5));
    for log in [&a, &b] {
        let m = match_log(log, &track, &frame, &opts).unwrap();
        assert_eq!(m.report.matched, 20, "{}", log.name);
        assert!(m.report.p95_offset_m.unwrap() < 0.5);
    }
    // Another format version is read by its header rows, and says so.
    let c = Log::from_text("v2", &RC_NO_TRACK.replace("Format,3", "Format,2")).unwrap();
    assert!(c.notes.iter().any(|n| n.contains("Format,2")));
}

#[test]
fn a_trackaddict_log_reads_its_markers_and_one_sample_per_gps_fix() {
    let log = Log::from_text("trackaddict_london.csv", TRACKADDICT).unwrap();
    assert_eq!(log.format, LogFormat::Trackaddict);
    let rows = TRACKADDICT
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('"'))
        .count();
    // One sample per fix: a fifth of the 5 Hz rows.
    assert_eq!(log.samples.len(), rows.div_ceil(5));
    assert!(log.notes.iter().any(|n| n.contains("GPS_Update")));
    assert!(log.notes.iter().any(|n| n.contains("TrackAddict 4.8.2")));
    // `# Lap 1: …`, `# Lap 2: …`, `# Pit lane`, `# Session End`: markers, not errors.
    let kinds: Vec<&MarkerKind> = log.markers.iter().map(|m| &m.kind).collect();
    assert_eq!(log.markers.len(), 4, "{:?}", log.markers);
    assert!(matches!(
        kinds[0],
        MarkerKind::Lap {
            lap: Some(1),
            lap_time_s: Some(_)
        }
    ));
    assert_eq!(*kinds[2], MarkerKind::Pit);
    assert_eq!(*kinds[3], MarkerKind::Other);
    assert_eq!(log.summary().logged_laps, Some(3));
    let design = Design::default_design();
    let track = Track::builtin(&design.track).unwrap();
    let frame = GeoFrame::for_track(&track);
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    eprintln!("trackaddict: {:?}", m.report.placement);
    assert_eq!(m.report.complete_laps, 2);
    assert_eq!(m.report.laps_from, "line_crossings");
    assert!(m
        .report
        .placement
        .iter()
        .any(|p| p.contains("numbered 3 laps")));
}

/// The TrackAddict log without its position and lap columns: only the `#` lap lines tell
/// the laps.
fn without_position(text: &str) -> String {
    let drop = [2usize, 5, 6];
    text.lines()
        .map(|l| {
            if l.starts_with('#') {
                return l.to_string();
            }
            l.split(',')
                .enumerate()
                .filter(|(k, _)| !drop.contains(k))
                .map(|(_, c)| c)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_log_without_position_takes_its_laps_from_its_lap_markers() {
    let (design, track, ..) = london_lap();
    let text = without_position(TRACKADDICT);
    let log = Log::from_text("no-position.csv", &text).unwrap();
    assert!(!log.has_position());
    assert_eq!(log.distance_source, Some(DistanceSource::SpeedAndTime));
    let frame = GeoFrame::for_track(&track);
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let r = &m.report;
    eprintln!("laps from markers: {:?} {:?}", r.placement, r.laps);
    assert_eq!(r.placed_by, "speed_and_time");
    assert_eq!(r.laps_from, "lap_markers");
    assert_eq!(r.complete_laps, 2);
    assert!(r.placement.iter().any(|p| p.contains("scaled")));
    // The log starts at the line, and the second lap where the marker says.
    assert_eq!(r.laps[0].start_m, 0.0);
    let second = r.laps.iter().filter(|l| l.complete).nth(1).unwrap();
    assert!(second.start_m < 15.0, "{second:?}");
    let _ = design;
}

#[test]
fn a_sem_car_log_without_gps_is_placed_by_speed_and_time_or_by_wheel_ticks() {
    let (design, track, t, x, v, _) = london_lap();
    // A speed with no unit in its header is refused, naming the units to choose from and
    // where; never guessed.
    let e = Log::from_text("sem.csv", SEM_1HZ).unwrap_err();
    eprintln!("{e}");
    match &e {
        LogError::SpeedUnitMissing {
            line,
            column_number,
            column,
            hint,
        } => {
            assert_eq!((*line, *column_number, column.as_str()), (1, 4, "Speed"));
            assert!(hint.is_empty(), "{hint}");
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    for w in ["km/h", "m/s", "mph", "--speed-unit", "line 1, column 4"] {
        assert!(msg.contains(w), "{w}: {msg}");
    }
    // With the wheel given, the ticks tell which unit the speed is in (still refused).
    let wheel = ReadOptions {
        wheel_circumference_m: Some(CIRCUMFERENCE_M),
        ..ReadOptions::default()
    };
    let e = Log::from_text_with("sem.csv", SEM_1HZ, &wheel).unwrap_err();
    assert!(e.to_string().contains("suggest km/h"), "{e}");

    let frame = GeoFrame::for_track(&track);
    let kmh = ReadOptions {
        speed_unit: Some(SpeedUnit::Kmh),
        ..ReadOptions::default()
    };
    let positions: Vec<f64> = (0..=track.steps()).map(|i| track.x_m(i)).collect();
    for (opts, source, placed_by, tolerance) in [
        (kmh, DistanceSource::SpeedAndTime, "speed_and_time", 0.01),
        (
            ReadOptions {
                wheel_circumference_m: Some(CIRCUMFERENCE_M),
                ..kmh
            },
            DistanceSource::WheelTicks,
            "wheel_ticks",
            0.002,
        ),
    ] {
        let log = Log::from_text_with("sem.csv", SEM_1HZ, &opts).unwrap();
        assert_eq!(log.distance_source, Some(source));
        assert!(log.has_motor_channel(), "the Amps column is the current");
        let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
        let r = &m.report;
        eprintln!(
            "sem {placed_by}: {:?} laps {:?} notes {:?}",
            r.placement, r.laps, log.notes
        );
        assert_eq!(r.placed_by, placed_by);
        assert_eq!(r.laps_from, "track_length");
        assert_eq!(r.time, "logged");
        assert!(mileage_studio::log::match_report_text(r).contains("no lap markers"));
        // Two laps of 2204.7 m: the log's distance at its end within the tolerance.
        let end = m.samples.last().unwrap().distance_m;
        eprintln!(
            "sem {placed_by}: {end:.1} m at the end, {:+.3} % of two laps",
            100.0 * (end / (2.0 * track.length_m) - 1.0)
        );
        assert!(
            (end / (2.0 * track.length_m) - 1.0).abs() < tolerance,
            "{placed_by}: {end} m"
        );
        assert_eq!(r.complete_laps, 2, "{:?}", r.laps);
        // Placed right: the logged lap overlays the simulated one within a km/h or so.
        let o = m.overlay(0, &positions, &OverlayOptions::default());
        let sim: Vec<f64> = positions
            .iter()
            .map(|&p| {
                let j = x.partition_point(|&s| s <= p).clamp(1, x.len() - 1);
                v[j - 1] + (p - x[j - 1]) / (x[j] - x[j - 1]).max(1e-9) * (v[j] - v[j - 1])
            })
            .collect();
        let d = mileage_studio::log::speed_difference(0, &positions, &sim, &o.speed_kmh).unwrap();
        eprintln!(
            "sem {placed_by}: logged − simulated rms {:.2} km/h",
            d.rms_kmh
        );
        assert!(d.rms_kmh < 1.5, "{placed_by}: {}", d.rms_kmh);
    }
    let _ = (design, t);
}

// ---------------------------------------------------------------------------------------
// A log lives in the browser like the design and the track: the studio's saved state
// carries it, and opening from that state reads and matches it again.

#[test]
fn the_log_comes_back_with_the_saved_state() {
    use mileage_studio::studio::{SavedState, Studio};
    let mut s = Studio::default();
    s.use_builtin_track("silesia-ring-2025").unwrap();
    s.set_log_text("silesia_ring_2025_lap6_telemetry.csv", SILESIA_LOG)
        .unwrap();
    let saved = s.saved_state();
    let state: SavedState = serde_json::from_str(&saved).unwrap();
    let log = state.log.as_ref().unwrap();
    assert_eq!(log.name, "silesia_ring_2025_lap6_telemetry.csv");
    assert_eq!(log.text().unwrap(), SILESIA_LOG);
    let back = Studio::open("", Some(&saved));
    assert!(back.notes().is_empty(), "{:?}", back.notes());
    assert_eq!(back.log_report().unwrap().matched, 614);
    assert_eq!(back.log_text(), s.log_text());
    // Without the log (what the page saves when it does not fit): no log after opening.
    let without = Studio::open("", Some(&s.saved_state_without_log()));
    assert!(!without.has_log());
    // A state saved before logs were kept still opens.
    let old = serde_json::json!({"design": state.design, "track": state.track}).to_string();
    let o = Studio::open("", Some(&old));
    assert!(o.notes().is_empty() && !o.has_log(), "{:?}", o.notes());

    // The options travel with it: the SEM log read in km/h with its wheel, back the same.
    let mut s = Studio::default();
    let opts = ReadOptions {
        speed_unit: Some(SpeedUnit::Kmh),
        wheel_circumference_m: Some(CIRCUMFERENCE_M),
        ticks_per_revolution: 1.0,
    };
    // Refused without a unit; nothing loaded.
    assert!(s.set_log_text("sem.csv", SEM_1HZ).is_err());
    assert!(!s.has_log());
    s.set_log_text_with("sem.csv", SEM_1HZ, &opts).unwrap();
    let back = Studio::open("", Some(&s.saved_state()));
    assert_eq!(back.log_options(), opts);
    assert_eq!(back.log_report().unwrap().placed_by, "wheel_ticks");

    // A long log is saved packed, and comes back whole.
    let mut s = Studio::default();
    s.set_log_text("trackaddict_london.csv", TRACKADDICT)
        .unwrap();
    let saved = s.saved_state();
    assert!(saved.len() < TRACKADDICT.len() / 2, "{} chars", saved.len());
    let back = Studio::open("", Some(&saved));
    assert_eq!(
        back.log_summary().unwrap().samples,
        s.log_summary().unwrap().samples
    );
    // A damaged one is dropped with a note; the rest of the state opens.
    let damaged = saved.replace("\"packed\":\"", "\"packed\":\"!");
    let d = Studio::open("", Some(&damaged));
    assert!(!d.has_log());
    assert!(
        d.notes().iter().any(|n| n.contains("not restored")),
        "{:?}",
        d.notes()
    );
}

#[test]
fn a_log_that_does_not_fit_the_storage_says_so_and_options_reread_it() {
    use mileage_studio::studio::Studio;
    let mut s = Studio::default();
    s.set_log_text_with(
        "sem.csv",
        SEM_1HZ,
        &ReadOptions {
            speed_unit: Some(SpeedUnit::Kmh),
            ..ReadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(s.log_report().unwrap().placed_by, "speed_and_time");
    s.mark_log_stored(false, true);
    assert!(
        s.log_text().contains("too large for its storage"),
        "{}",
        s.log_text()
    );
    s.mark_log_stored(false, false);
    assert!(s.log_text().contains("keeps nothing"));
    s.mark_log_stored(true, true);
    assert!(!s.log_text().contains("not kept"));
    // Other options read the log again; bad ones leave it as it was.
    s.set_log_options(&ReadOptions {
        speed_unit: Some(SpeedUnit::Kmh),
        wheel_circumference_m: Some(CIRCUMFERENCE_M),
        ticks_per_revolution: 1.0,
    })
    .unwrap();
    assert_eq!(s.log_report().unwrap().placed_by, "wheel_ticks");
    let e = s
        .set_log_options(&ReadOptions {
            speed_unit: None,
            ..ReadOptions::default()
        })
        .unwrap_err();
    assert!(matches!(e, LogError::SpeedUnitMissing { .. }), "{e}");
    assert_eq!(s.log_report().unwrap().placed_by, "wheel_ticks");
    assert!(ReadOptions::from_fields("", "abc", "").is_err());
    assert!(ReadOptions::from_fields("knots", "", "").is_err());
    assert_eq!(
        ReadOptions::from_fields("mph", "1,73", "2").unwrap(),
        ReadOptions {
            speed_unit: Some(SpeedUnit::Mph),
            wheel_circumference_m: Some(1.73),
            ticks_per_revolution: 2.0
        }
    );
}
