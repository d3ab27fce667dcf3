//! Checks shared by the fuzz targets: what a parsed track, a loaded design and a parsed
//! strategy must satisfy beyond "no panic". Each check panics with a message naming the
//! broken property, which libFuzzer reports as a crash (with the input saved under
//! `fuzz/artifacts/<target>/`).

use mileage_studio::design::{Design, SCHEMA};
use mileage_studio::strategy::Strategy;
use mileage_studio::track::{Plan, RawTrack, Track, TrackOptions};
use mileage_studio::Simulator;
use std::sync::OnceLock;

/// The input as text, or `None` when it is not UTF-8 (the studio's entry points take
/// `&str`, so such inputs cannot reach them).
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Split an input into (name, text) at its first NUL byte; without one the name is
/// `fuzz` and all of the input is the text (so plain track files seed the corpus).
pub fn name_and_text(data: &[u8]) -> Option<(&str, &str)> {
    match data.iter().position(|&b| b == 0) {
        Some(i) => Some((text(&data[..i])?, text(&data[i + 1..])?)),
        None => Some(("fuzz", text(data)?)),
    }
}

/// Assert that `x` is finite, naming the quantity.
fn finite(what: &str, x: f64) {
    assert!(x.is_finite(), "{what} = {x} is not finite");
}

/// Assert that every value of a series is finite, naming the series and the index.
fn all_finite(what: &str, xs: &[f64]) {
    for (i, x) in xs.iter().enumerate() {
        assert!(x.is_finite(), "{what}[{i}] = {x} is not finite");
    }
}

/// The invariants of a parsed lap: a finite positive length split into a whole number of
/// equal finite steps, node series of `steps + 1` finite values (elevation, curvature,
/// east, north), `steps` finite grades strictly inside ±90°, a lap closed in height,
/// finite stops, closure gap and corners, and a summary with finite numbers.
pub fn check_track(t: &Track) {
    finite("length_m", t.length_m);
    assert!(
        t.length_m > 0.0,
        "length_m = {} is not positive",
        t.length_m
    );
    finite("step_m", t.step_m);
    assert!(t.step_m > 0.0, "step_m = {} is not positive", t.step_m);
    let n = t.steps();
    assert!(n >= 4, "only {n} steps");
    let span = n as f64 * t.step_m;
    assert!(
        (span - t.length_m).abs() <= 1e-6 * t.length_m,
        "{n} steps of {} m span {span} m, not the length {} m",
        t.step_m,
        t.length_m
    );
    for (what, xs) in [
        ("elevation_m", &t.elevation_m),
        ("curvature_per_m", &t.curvature_per_m),
        ("east_m", &t.east_m),
        ("north_m", &t.north_m),
    ] {
        assert_eq!(
            xs.len(),
            n + 1,
            "{what} has {} values for {n} steps",
            xs.len()
        );
        all_finite(what, xs);
    }
    all_finite("grade_rad", &t.grade_rad);
    for (i, g) in t.grade_rad.iter().enumerate() {
        assert!(
            g.abs() < std::f64::consts::FRAC_PI_2,
            "grade_rad[{i}] = {g} is not inside ±90°"
        );
    }
    assert_eq!(
        t.elevation_m[n].to_bits(),
        t.elevation_m[0].to_bits(),
        "the lap does not close in height"
    );
    finite("closure_gap_m", t.closure_gap_m);
    assert!(t.closure_gap_m >= 0.0, "negative closure gap");
    all_finite("stops_m", &t.stops_m);
    for (i, c) in t.corners.iter().enumerate() {
        for (what, x) in [
            ("start_m", c.start_m),
            ("end_m", c.end_m),
            ("min_radius_m", c.min_radius_m),
            ("apex_m", c.apex_m),
            ("angle_deg", c.angle_deg),
        ] {
            finite(&format!("corners[{i}].{what}"), x);
        }
    }
    let s = t.summary();
    for (what, x) in [
        ("summary.length_m", s.length_m),
        ("summary.step_m", s.step_m),
        ("summary.heading_change_deg", s.heading_change_deg),
        ("summary.elevation_min_m", s.elevation_min_m),
        ("summary.elevation_max_m", s.elevation_max_m),
        ("summary.grade_min_pct", s.grade_min_pct),
        ("summary.grade_max_pct", s.grade_max_pct),
        ("summary.total_climb_m", s.total_climb_m),
    ] {
        finite(what, x);
    }
    assert_eq!(s.steps, n);
}

/// Resample raw samples from an importer with the default options and, when that
/// succeeds, check the lap ([`check_track`]). Returns the lap.
pub fn check_raw(raw: RawTrack) -> Option<Track> {
    // The importer's contract: one distance, elevation, row and plan value per sample.
    let n = raw.distance_m.len();
    assert_eq!(raw.elevation_m.len(), n, "elevations per sample");
    assert_eq!(raw.rows.len(), n, "rows per sample");
    match &raw.plan {
        Plan::Coordinates(c) => assert_eq!(c.len(), n, "coordinates per sample"),
        Plan::Curvature {
            curvature_per_m,
            coordinates,
            ..
        } => {
            assert_eq!(curvature_per_m.len(), n, "curvatures per sample");
            if let Some(c) = coordinates {
                assert_eq!(c.len(), n, "coordinates per sample");
            }
        }
    }
    let t = Track::from_raw(raw, &TrackOptions::default()).ok()?;
    check_track(&t);
    Some(t)
}

/// The invariants of a loaded design: it validates, it is of the current schema, and its
/// JSON (`Design::to_json`, what the studio saves) loads back, without migration, to an
/// equal design.
pub fn check_design(d: &Design) {
    assert_eq!(d.schema, SCHEMA);
    d.validate().expect("a loaded design validates");
    let json = d.to_json();
    let (again, migration) = Design::from_json_migrating(&json)
        .unwrap_or_else(|e| panic!("a saved design does not load again: {e}\n{json}"));
    assert!(migration.is_none(), "a saved design needed migration");
    assert_eq!(&again, d, "a saved design loads to a different design");
}

/// The invariants of a parsed strategy: its JSON (a plain list of sections) parses back
/// to an equal strategy.
pub fn check_strategy_roundtrip(s: &Strategy) {
    let json = serde_json::to_string(s).expect("a strategy serialises");
    let again = Strategy::from_json(&json)
        .unwrap_or_else(|e| panic!("a serialised strategy does not parse again: {e}\n{json}"));
    assert_eq!(
        &again, s,
        "a serialised strategy parses to a different strategy"
    );
}

/// The built-in default lap, imported once.
pub fn default_track() -> &'static Track {
    static T: OnceLock<Track> = OnceLock::new();
    T.get_or_init(|| {
        Track::builtin(mileage_studio::track::DEFAULT_TRACK).expect("the built-in track loads")
    })
}

/// What the studio's `rebuild` does after `setDesign`, `setField` or `setTrack`: build a
/// simulator for the design on the track, and replace a strategy that does not fit the
/// track by the starter strategy. Returns whether the simulator could be built.
pub fn studio_rebuild(design: &Design, track: &Track) -> bool {
    let Ok(sim) = Simulator::new(design, track) else {
        return false;
    };
    if sim.check_strategy(&design.strategy).is_err() {
        let starter = Strategy::starter(track.length_m);
        // The studio uses the starter as it is; shape-check it for panics only (a motor
        // whose peak current is below the starter's 30 A refuses it, which the page
        // reports when the lap is simulated).
        let _ = sim.check_strategy(&starter);
    }
    true
}

/// What the log targets are told beside the file, from a leading control byte
/// (`0x01`–`0x1f`, stripped; any other first byte: the defaults, so plain log files seed the
/// corpus): bits 0–1 the speed unit (none, km/h, m/s, mph), bit 2 a 1.73 m wheel, bit 3
/// four ticks per turn.
pub fn log_options(data: &[u8]) -> (mileage_studio::log::ReadOptions, &[u8]) {
    use mileage_studio::log::{ReadOptions, SpeedUnit};
    match data.first() {
        Some(&b) if (1..0x20).contains(&b) && b != b'\n' && b != b'\r' && b != b'\t' => (
            ReadOptions {
                speed_unit: [
                    None,
                    Some(SpeedUnit::Kmh),
                    Some(SpeedUnit::Mps),
                    Some(SpeedUnit::Mph),
                ][usize::from(b & 3)],
                wheel_circumference_m: (b & 4 != 0).then_some(1.73),
                ticks_per_revolution: if b & 8 != 0 { 4.0 } else { 1.0 },
            },
            &data[1..],
        ),
        _ => (ReadOptions::default(), data),
    }
}

/// The invariants of a parsed log: enough samples, finite values, speeds ≥ 0, latitude and
/// longitude in range, time never backwards, a worked-out distance never backwards,
/// markers in order and pointing at samples, and a summary of finite numbers.
pub fn check_log(log: &mileage_studio::log::Log) {
    use mileage_studio::log::{DistanceSource, MIN_SAMPLES};
    assert!(
        log.samples.len() >= MIN_SAMPLES,
        "{} samples",
        log.samples.len()
    );
    let mut t_prev = f64::NEG_INFINITY;
    let mut d_prev = f64::NEG_INFINITY;
    let worked_out = matches!(
        log.distance_source,
        Some(DistanceSource::SpeedAndTime | DistanceSource::WheelTicks)
    );
    for s in &log.samples {
        finite("speed_mps", s.speed_mps);
        assert!(
            s.speed_mps >= 0.0,
            "speed {} at line {}",
            s.speed_mps,
            s.line
        );
        for (what, v) in [
            ("time_s", s.time_s),
            ("lat_deg", s.lat_deg),
            ("lon_deg", s.lon_deg),
            ("distance_m", s.distance_m),
            ("current_a", s.current_a),
            ("power_w", s.power_w),
            ("consumption", s.consumption),
            ("ticks", s.ticks),
        ] {
            if let Some(v) = v {
                finite(what, v);
            }
        }
        assert!(s.lat_deg.is_none_or(|v| v.abs() <= 90.0));
        assert!(s.lon_deg.is_none_or(|v| v.abs() <= 180.0));
        if let Some(t) = s.time_s {
            assert!(t >= t_prev, "time {t} after {t_prev} at line {}", s.line);
            t_prev = t;
        }
        if worked_out {
            let d = s.distance_m.expect("a worked-out distance on every sample");
            assert!(d >= d_prev, "worked-out distance {d} after {d_prev}");
            d_prev = d;
        }
    }
    assert!(
        log.has_position() || log.has_distance(),
        "a log with no place"
    );
    let mut last = 0;
    for m in &log.markers {
        assert!(m.before_sample <= log.samples.len());
        assert!(m.before_sample >= last, "markers out of order");
        last = m.before_sample;
    }
    let s = log.summary();
    all_finite("speed_range_kmh", &s.speed_range_kmh);
    for v in [s.duration_s, s.rate_hz].into_iter().flatten() {
        finite("summary", v);
    }
}

/// A parsed log matched onto the default lap: when it matches, positions within the lap,
/// cumulative distances never backwards, laps in order, every number finite; the report in
/// words does not panic.
pub fn check_match(log: &mileage_studio::log::Log) {
    use mileage_studio::log::{match_log, match_report_text, GeoFrame, MatchOptions};
    let track = default_track();
    let frame = GeoFrame::for_track(track);
    let Ok(m) = match_log(log, track, &frame, &MatchOptions::default()) else {
        return;
    };
    let mut prev = f64::NEG_INFINITY;
    for s in &m.samples {
        finite("distance_m", s.distance_m);
        finite("time_s", s.time_s);
        assert!(
            s.distance_m >= prev,
            "matched distance {} after {prev}",
            s.distance_m
        );
        prev = s.distance_m;
        assert!(
            (0.0..=track.length_m).contains(&s.position_m),
            "position {} off the lap",
            s.position_m
        );
    }
    assert!(m.report.laps.windows(2).all(|w| w[0].lap < w[1].lap));
    let _ = match_report_text(&m.report);
}
