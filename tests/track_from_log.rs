#![cfg(not(target_arch = "wasm32"))]
//! A track made from a logged lap: a lap simulated on a test track with two 20 m radius
//! corners, its positions turned into latitude/longitude through the track's frame, GPS
//! noise added with a fixed seed, written as a log (`tests/data/tracks/synthetic_lap_log.csv`
//! is that log, kept in step by a test here), and the track rebuilt from it: length within
//! 1 %, the 20 m corners' curvature within 10 %, the log matched onto it with a median
//! offset under 3 m, the elevation taken from the altitude when it is good and flat when
//! it is not.

use mileage_studio::design::Design;
use mileage_studio::log::{match_onto, GeoFrame, Log};
use mileage_studio::studio::nearest_position_m;
use mileage_studio::studio::trust::finishing_starter;
use mileage_studio::track::from_log::{track_from_log, FromLog, FromLogOptions, LapPoint};
use mileage_studio::track::{Track, TrackOptions, TrackSource};
use mileage_studio::Simulator;
use std::fmt::Write;
use std::path::PathBuf;

/// The test track: a 657.1 m lap, counter-clockwise, with two 90° corners of R 30 m and
/// two of R 20 m (the last two), and a 2 m hill on the back straight.
const TRACK: &str = "\
type,length_m,radius_m,elevation_m
start,,,10.0
straight,200,,10.0
left,47.12388980384690,30,10.0
straight,40,,10.0
left,47.12388980384690,30,10.0
straight,100,,12.0
straight,100,,10.0
left,31.41592653589793,20,10.0
straight,60,,10.0
left,31.41592653589793,20,10.0
";

fn test_track() -> Track {
    Track::from_text("test_lap", TRACK, &TrackOptions::default()).expect("the test track reads")
}

/// A small deterministic normal deviate stream (xorshift and Box–Muller).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// A log of `laps` laps of the simulated lap at `rate_hz`, with `gps_m` of noise on each
/// plan axis and `alt_m` on the altitude: `time (s),latitude,longitude,altitude (m),speed
/// (km/h)`, and `lap` when `lap_column`.
fn synthetic_log(
    laps: f64,
    rate_hz: f64,
    gps_m: f64,
    alt_m: f64,
    seed: u64,
    lap_column: bool,
) -> String {
    let track = test_track();
    let mut sim = Simulator::new(&Design::default_design(), &track).expect("the design runs");
    let (strategy, finishes) = finishing_starter(&mut sim);
    assert!(finishes, "the starter finishes the test lap");
    let r = sim.simulate(&strategy, true);
    let t = r.trace.expect("a trace");
    let (x, time, v) = (
        t.column("position_m").unwrap().to_vec(),
        t.column("time_s").unwrap().to_vec(),
        t.column("speed_kmh").unwrap().to_vec(),
    );
    let lap_time = *time.last().unwrap();
    let frame = GeoFrame::for_track(&track);
    let nodes: Vec<f64> = (0..=track.steps()).map(|i| track.x_m(i)).collect();
    let mut noise = Noise(seed);
    let mut s = String::from("# A lap simulated by Mileage Studio on a test track (tests/track_from_log.rs), GPS noise added.\n");
    s.push_str(if lap_column {
        "time (s),lap,latitude,longitude,altitude (m),speed (km/h)\n"
    } else {
        "time (s),latitude,longitude,altitude (m),speed (km/h)\n"
    });
    let n = (laps * lap_time * rate_hz).floor() as usize;
    for k in 0..=n {
        let tk = k as f64 / rate_hz;
        let lap = (tk / lap_time).floor();
        let tl = tk - lap * lap_time;
        let j = time.partition_point(|&u| u <= tl).clamp(1, time.len() - 1);
        let f = if time[j] > time[j - 1] {
            (tl - time[j - 1]) / (time[j] - time[j - 1])
        } else {
            0.0
        };
        let pos = x[j - 1] + f * (x[j] - x[j - 1]);
        let speed = v[j - 1] + f * (v[j] - v[j - 1]);
        let e = lerp(&nodes, &track.east_m, pos) + gps_m * noise.normal();
        let nn = lerp(&nodes, &track.north_m, pos) + gps_m * noise.normal();
        let z = lerp(&nodes, &track.elevation_m, pos) + 200.0 + alt_m * noise.normal();
        let [lon, lat] = frame.to_lon_lat(e, nn);
        let _ = write!(s, "{tk:.2},");
        if lap_column {
            let _ = write!(s, "{},", lap as i64 + 1);
        }
        let _ = writeln!(s, "{lat:.8},{lon:.8},{z:.2},{speed:.2}");
    }
    s
}

fn lerp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let j = xs.partition_point(|&u| u <= x).clamp(1, xs.len() - 1);
    let f = ((x - xs[j - 1]) / (xs[j] - xs[j - 1])).clamp(0.0, 1.0);
    ys[j - 1] + f * (ys[j] - ys[j - 1])
}

fn rebuild(name: &str, text: &str, opts: &FromLogOptions) -> (Log, FromLog) {
    let log = Log::from_text(name, text).expect("the log reads");
    let points = log.lap_points();
    let made = track_from_log(name, &points, Some(text), opts).expect("a track is made");
    (log, made)
}

/// The rebuilt track's 20 m corners against the true ones: for each true corner of radius
/// under 25 m, at the point of the rebuilt lap nearest its arc's middle (through the two
/// tracks' geographic frames), the rebuilt curvature's
/// peak within ±15 m of the arc's middle and its mean over the middle ±5 m, as multiples
/// of 1/20 m, and the rebuilt heading change over the arc ±25 m, degrees.
fn corner_figures(t: &Track, truth: &Track) -> Vec<(f64, f64, f64)> {
    let (from, to) = (GeoFrame::for_track(truth), GeoFrame::for_track(t));
    truth
        .corners
        .iter()
        .filter(|c| c.min_radius_m < 25.0)
        .map(|c| {
            let end = if c.end_m < c.start_m {
                c.end_m + truth.length_m
            } else {
                c.end_m
            };
            let i = truth.node_at((0.5 * (c.start_m + end)) % truth.length_m);
            let [lon, lat] = from.to_lon_lat(truth.east_m[i], truth.north_m[i]);
            let [e, n] = to.to_plan(lon, lat);
            let mid = nearest_position_m(t, e, n);
            let n = t.steps() as isize;
            let at = |x: f64| {
                t.curvature_per_m[(t.node_at(mid) as isize + (x / t.step_m).round() as isize)
                    .rem_euclid(n) as usize]
            };
            let over = |h: f64| {
                (-(h / t.step_m) as isize..=(h / t.step_m) as isize)
                    .map(move |d| d as f64 * t.step_m)
            };
            let peak = over(15.0).map(|x| at(x).abs()).fold(0.0, f64::max) * 20.0;
            let m: Vec<f64> = over(5.0).map(|x| at(x).abs()).collect();
            let mean = m.iter().sum::<f64>() / m.len() as f64 * 20.0;
            let turn: f64 = over(0.5 * (end - c.start_m) + 25.0).map(at).sum::<f64>() * t.step_m;
            (peak, mean, turn.to_degrees())
        })
        .collect()
}

/// The committed log: 2.2 laps at 5 Hz, 1 m of white GPS noise on each axis, 0.3 m on the
/// altitude, seed 24.
fn committed_log() -> String {
    synthetic_log(2.2, 5.0, 1.0, 0.3, 24, false)
}

fn data_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/tracks/synthetic_lap_log.csv")
}

#[test]
fn the_committed_synthetic_log_is_what_the_simulator_makes() {
    let made = committed_log();
    if std::env::var_os("UPDATE_TEST_DATA").is_some() {
        std::fs::write(data_path(), &made).expect("writes the log");
    }
    let file = std::fs::read_to_string(data_path()).expect("the committed log");
    assert!(
        file == made,
        "tests/data/tracks/synthetic_lap_log.csv is not what this test makes (run it with UPDATE_TEST_DATA=1 after a change to the simulator or the test track)"
    );
}

/// The figures of a rebuilt track against the test track: (length error, each 20 m
/// corner's (peak, mean over its middle ±5 m, turn)).
fn figures(made: &FromLog) -> (f64, Vec<(f64, f64, f64)>) {
    let truth = test_track();
    let t = &made.track;
    (
        (t.length_m - truth.length_m) / truth.length_m,
        corner_figures(t, &truth),
    )
}

#[test]
fn the_track_is_rebuilt_from_a_noisy_5_hz_log() {
    let text = std::fs::read_to_string(data_path()).expect("the committed log");
    let (log, made) = rebuild("synthetic_lap_log", &text, &FromLogOptions::default());
    let t = &made.track;
    let r = &made.report;
    let (length_err, corners) = figures(&made);
    eprintln!("{}", mileage_studio::track::from_log::report_text(r));
    eprintln!(
        "length {:.2} m vs {:.2} m ({:+.2} %); 20 m corners (peak, mean over the middle ±5 m, in units of 1/20 m; turn, °): {corners:.3?}",
        t.length_m,
        test_track().length_m,
        100.0 * length_err
    );
    assert!(
        length_err.abs() < 0.01,
        "length off by {:.2} %",
        100.0 * length_err
    );
    assert_eq!(corners.len(), 2);
    for (peak, mean, turn) in &corners {
        assert!(
            (mean - 1.0).abs() < 0.10,
            "curvature over the corner off by more than 10 %: {corners:?}"
        );
        assert!((turn - 90.0).abs() < 5.0, "{corners:?}");
        // The peak is a maximum of a scattered curve: it reads tight, by less than 25 %.
        assert!((peak - 1.0).abs() < 0.25, "{corners:?}");
    }
    // The summary finds the four corners, the tight two at R 20 m give or take 25 %.
    let tight: Vec<f64> = t
        .corners
        .iter()
        .map(|c| c.min_radius_m)
        .filter(|r| *r < 25.0)
        .collect();
    assert_eq!(tight.len(), 2, "{:#?}", t.corners);
    assert!(tight.iter().all(|r| (15.0..=25.0).contains(r)), "{tight:?}");
    assert_eq!(t.name, "synthetic_lap_log");
    assert_eq!(t.format, "native");
    assert_eq!(r.laps_from, "gate crossings");
    assert_eq!(
        r.laps.iter().filter(|l| l.complete).count(),
        2,
        "{:#?}",
        r.laps
    );
    assert!(
        t.notes
            .iter()
            .any(|n| n.contains("made by Mileage Studio from the log synthetic_lap_log")),
        "{:?}",
        t.notes
    );
    // Elevation from the altitude (0.3 m of noise): the 2 m hill is there.
    assert!(r.elevation.from_altitude, "{:?}", r.elevation);
    let s = t.summary();
    assert!(
        (s.elevation_max_m - s.elevation_min_m - 2.0).abs() < 0.4,
        "{s:?}"
    );
    // The same log matches the track it made.
    let source = TrackSource {
        name: t.name.clone(),
        text: made.text.clone(),
    };
    let m = match_onto(&log, t, &source).expect("the log matches");
    let median = m.report.median_offset_m.unwrap();
    eprintln!(
        "match: median offset {median:.2} m, p95 {:.2} m, {} of {} samples matched",
        m.report.p95_offset_m.unwrap(),
        m.report.matched,
        m.report.samples
    );
    assert!(median < 3.0, "median offset {median}");
    assert!(m.report.matched as f64 >= 0.95 * m.report.samples as f64);
    // What is written reads back as the same track.
    let again = Track::from_text(&t.name, &made.text, &TrackOptions::default()).unwrap();
    assert_eq!(&again, t);
}

#[test]
fn other_seeds_and_rates_rebuild_as_well() {
    let cases: [(f64, f64, u64); 7] = [
        (5.0, 1.0, 3),
        (5.0, 1.0, 7),
        (5.0, 1.0, 99),
        (10.0, 0.5, 24),
        (10.0, 0.5, 5),
        (10.0, 1.0, 7),
        (10.0, 0.2, 4),
    ];
    for (rate, gps, seed) in cases {
        let text = synthetic_log(2.2, rate, gps, 0.3, seed, false);
        let (_, made) = rebuild("log", &text, &FromLogOptions::default());
        let (length_err, corners) = figures(&made);
        eprintln!(
            "{rate} Hz, {gps} m, seed {seed}: σ {:.1} m, length {:+.2} %, corners {corners:.3?}",
            made.report.smoothing_m,
            100.0 * length_err
        );
        assert!(
            length_err.abs() < 0.01,
            "{rate} Hz seed {seed}: length {length_err}"
        );
        for (_, mean, turn) in &corners {
            assert!(
                (mean - 1.0).abs() < 0.10 && (turn - 90.0).abs() < 5.0,
                "{rate} Hz seed {seed}: {corners:?}"
            );
        }
    }
}

#[test]
fn the_log_lap_numbers_are_used_and_a_lap_can_be_picked() {
    let text = synthetic_log(2.2, 5.0, 1.0, 0.3, 5, true);
    let (_, made) = rebuild("laps", &text, &FromLogOptions::default());
    let r = &made.report;
    assert_eq!(r.laps_from, "lap numbers");
    assert_eq!(r.laps.iter().map(|l| l.lap).collect::<Vec<_>>(), [1, 2, 3]);
    assert!(
        r.laps[0].complete && r.laps[1].complete && !r.laps[2].complete,
        "{:#?}",
        r.laps
    );
    let opts = FromLogOptions {
        lap: Some(2),
        ..FromLogOptions::default()
    };
    let (_, two) = rebuild("laps", &text, &opts);
    assert_eq!(two.report.lap, 2);
    assert!(figures(&two).0.abs() < 0.01);
    // A partial lap or one that is not there is refused, naming the laps there are.
    let log = Log::from_text("laps", &text).unwrap();
    let points: Vec<LapPoint> = log
        .samples
        .iter()
        .map(|s| LapPoint {
            line: s.line,
            lat_deg: s.lat_deg.unwrap(),
            lon_deg: s.lon_deg.unwrap(),
            time_s: s.time_s,
            speed_mps: Some(s.speed_mps),
        })
        .collect();
    for (lap, words) in [(3, "not a whole lap"), (9, "no lap 9")] {
        let opts = FromLogOptions {
            lap: Some(lap),
            ..FromLogOptions::default()
        };
        let e = track_from_log("laps", &points, Some(&text), &opts)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(words) && e.contains("1 (") && e.contains("whole"),
            "{e}"
        );
    }
}

#[test]
fn a_wandering_altitude_gives_a_flat_track_and_says_why() {
    let text = synthetic_log(2.2, 5.0, 1.0, 4.0, 11, false);
    let (_, made) = rebuild("noisy", &text, &FromLogOptions::default());
    let e = &made.report.elevation;
    assert!(!e.from_altitude, "{e:?}");
    assert!(
        e.noise_m.unwrap() > 3.0 && e.words.contains("scatters"),
        "{e:?}"
    );
    let s = made.track.summary();
    assert_eq!(s.elevation_max_m, s.elevation_min_m);
    assert!(
        (s.elevation_min_m - 211.0).abs() < 2.0,
        "flat at the altitude's median: {s:?}"
    );
    // Without an altitude column: flat, and said so.
    let no_alt: String = text
        .lines()
        .map(|l| {
            let mut c: Vec<&str> = l.split(',').collect();
            if c.len() == 5 {
                c.remove(3);
            }
            c.join(",") + "\n"
        })
        .collect();
    let (_, made) = rebuild("noalt", &no_alt, &FromLogOptions::default());
    assert!(
        made.report.elevation.words.contains("no altitude"),
        "{:?}",
        made.report.elevation
    );
}

#[test]
fn a_log_that_never_closes_a_lap_is_refused() {
    let text = synthetic_log(0.6, 5.0, 1.0, 0.3, 2, false);
    let log = Log::from_text("part", &text).unwrap();
    let points: Vec<LapPoint> = log
        .samples
        .iter()
        .map(|s| LapPoint {
            line: s.line,
            lat_deg: s.lat_deg.unwrap(),
            lon_deg: s.lon_deg.unwrap(),
            time_s: s.time_s,
            speed_mps: Some(s.speed_mps),
        })
        .collect();
    let e = track_from_log("part", &points, Some(&text), &FromLogOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no whole lap"), "{e}");
}
