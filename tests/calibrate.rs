#![cfg(not(target_arch = "wasm32"))]
//! Coast-down calibration on synthetic logs made by the simulator itself with known
//! parameters (C_rr 0.0028 and C_D 0.21 where the design says 0.002 and 0.18): a lap with
//! long coasting stretches is simulated, sampled at 1–2 Hz, its positions turned into
//! latitude/longitude through the track's plan (or given as distance), GPS noise of 2.5 m
//! and speed noise of 0.3 km/h added with a seeded generator; the fit must recover both
//! values within 5 % with 95 % intervals that contain them, on two tracks. An ordinary
//! coast-down of a flat track (two coasts from 36 to 20 km/h, `tests/data/logs/
//! coastdown_flat_2hz.csv`, made here by the studio's own coasting model) whose two
//! coefficients are strongly correlated: answered with wide intervals and a narrow road-load
//! band that holds the truth, one coefficient held, several logs at once. Then the
//! refusals: no coasting channel, too few samples, coasts that cannot separate the two
//! when asked to refuse them.

use mileage_studio::calibrate::{
    calibrate, calibrate_logs, calibrated_design, CalibrationError, CalibrationOptions, CoastModel,
    Fixed,
};
use mileage_studio::log::{match_log, GeoFrame, Log, MatchOptions};
use mileage_studio::sim::StepControl;
use mileage_studio::track::BUILTIN_TRACKS;
use mileage_studio::{Design, Simulator, Strategy, Track};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const TRUE_CRR: f64 = 0.0028;
const TRUE_CD: f64 = 0.21;

fn truth(design: &Design) -> Design {
    let mut d = design.clone();
    d.tyres.rolling_resistance = TRUE_CRR;
    d.vehicle.drag_coefficient = TRUE_CD;
    d
}

fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u = |r: &mut Xoshiro256PlusPlus| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

/// How the synthetic log places the car.
#[derive(Clone, Copy, PartialEq)]
enum Place {
    LatLon,
    Distance,
}

/// A synthetic log (CSV text) of `laps` laps of `strategy` driven by the true car:
/// `time_s`, the place, `speed_kmh`, `current_a`, sampled at `rate_hz`.
fn synthetic_log(
    design: &Design,
    track: &Track,
    frame: &GeoFrame,
    strategy: &Strategy,
    laps: usize,
    rate_hz: f64,
    place: Place,
    seed: u64,
) -> String {
    let mut sim = Simulator::new(&truth(design), track).unwrap();
    let lap = sim.simulate(strategy, true);
    assert!(
        lap.distance_m >= track.length_m - 1e-6,
        "the true car stalled"
    );
    let trace = lap.trace.unwrap();
    let x = trace.column("position_m").unwrap();
    let t = trace.column("time_s").unwrap();
    let v = trace.column("speed_kmh").unwrap();
    let i = trace.column("motor_current_a").unwrap();
    let lap_time = *t.last().unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut text = match place {
        Place::LatLon => String::from("time_s,lat,lon,speed_kmh,current_a\n"),
        Place::Distance => String::from("time_s,distance_m,speed_kmh,current_a\n"),
    };
    let dt = 1.0 / rate_hz;
    let mut time = 0.3 * dt;
    while time < laps as f64 * lap_time {
        let k = (time / lap_time).floor();
        let tl = time - k * lap_time;
        let j = t.partition_point(|&v| v <= tl).clamp(1, t.len() - 1);
        let f = (tl - t[j - 1]) / (t[j] - t[j - 1]);
        let pos = x[j - 1] + f * (x[j] - x[j - 1]);
        // The current held over the step that starts at node j − 1.
        let current = i[j - 1];
        let speed = (v[j - 1] + f * (v[j] - v[j - 1]) + 0.3 * gauss(&mut rng)).max(0.0);
        match place {
            Place::LatLon => {
                let n0 = (pos / track.step_m).floor() as usize;
                let n1 = (n0 + 1).min(track.steps());
                let g = pos / track.step_m - n0 as f64;
                let e = track.east_m[n0] + g * (track.east_m[n1] - track.east_m[n0]);
                let n = track.north_m[n0] + g * (track.north_m[n1] - track.north_m[n0]);
                let [lon, lat] =
                    frame.to_lon_lat(e + 2.5 * gauss(&mut rng), n + 2.5 * gauss(&mut rng));
                text.push_str(&format!(
                    "{time:.3},{lat:.8},{lon:.8},{speed:.3},{current:.3}\n"
                ));
            }
            Place::Distance => {
                let d = k * track.length_m + pos;
                text.push_str(&format!("{time:.3},{d:.2},{speed:.3},{current:.3}\n"));
            }
        }
        time += dt;
    }
    text
}

fn london() -> (Design, Track, GeoFrame, Strategy) {
    let design = Design::default_design();
    let track = Track::builtin(&design.track).unwrap();
    let frame = GeoFrame::for_track(&track);
    // The seed's strategy coasts 310 m, 590 m (over the bridge) and 360 m of the lap; a
    // little more current keeps the slower true car within reach of the bridge.
    let strategy = Strategy::from_json(
        r#"[{"kind":"motor","start_m":0,"length_m":250,"current_a":28},
            {"kind":"motor","start_m":560,"length_m":335,"current_a":38},
            {"kind":"motor","start_m":1485,"length_m":345,"current_a":16},
            {"kind":"brake","start_m":2190}]"#,
    )
    .unwrap();
    (design, track, frame, strategy)
}

fn silesia() -> (Design, Track, GeoFrame, Strategy) {
    let mut design = Design::default_design();
    design.track = "silesia-ring-2025".into();
    let track = Track::builtin(&design.track).unwrap();
    let text = BUILTIN_TRACKS
        .iter()
        .find(|(n, _)| *n == "silesia-ring-2025")
        .unwrap()
        .1;
    let frame = GeoFrame::from_track_file(&track, text).unwrap();
    let strategy = Strategy::from_json(
        r#"[{"kind":"motor","start_m":0,"length_m":180,"current_a":32},
            {"kind":"motor","start_m":560,"length_m":140,"current_a":40},
            {"kind":"brake","start_m":1270}]"#,
    )
    .unwrap();
    (design, track, frame, strategy)
}

fn check(cal: &mileage_studio::calibrate::Calibration, what: &str) {
    let cda_true = TRUE_CD * 0.9;
    eprintln!(
        "{what}: C_rr {:.5} [{:.5}, {:.5}]  C_D·A {:.4} [{:.4}, {:.4}] m²  rms {:.3} km/h  samples {}  segments {}  corr {:.3}  iter {}",
        cal.rolling_resistance,
        cal.ci95.rolling_resistance[0],
        cal.ci95.rolling_resistance[1],
        cal.cda_m2,
        cal.ci95.cda_m2[0],
        cal.ci95.cda_m2[1],
        cal.residual_rms_kmh,
        cal.samples,
        cal.segments.len(),
        cal.correlation.unwrap_or(f64::NAN),
        cal.iterations
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(cal.rolling_resistance, TRUE_CRR) < 0.05,
        "{what}: C_rr {} vs {TRUE_CRR}",
        cal.rolling_resistance
    );
    assert!(
        rel(cal.cda_m2, cda_true) < 0.05,
        "{what}: C_D·A {} vs {cda_true}",
        cal.cda_m2
    );
    let [lo, hi] = cal.ci95.rolling_resistance;
    assert!(lo < TRUE_CRR && TRUE_CRR < hi, "{what}: C_rr interval");
    let [lo, hi] = cal.ci95.cda_m2;
    assert!(lo < cda_true && cda_true < hi, "{what}: C_D·A interval");
    // The residual is the 0.3 km/h speed noise, plus a little from the 2.5 m position noise.
    assert!(
        (0.25..0.45).contains(&cal.residual_rms_kmh),
        "{what}: rms {}",
        cal.residual_rms_kmh
    );
    assert!((cal.drag_coefficient - TRUE_CD).abs() / TRUE_CD < 0.05);
}

#[test]
fn the_coast_model_is_the_simulators_coasting_step_for_step() {
    let (design, track, _, _) = london();
    let sim = Simulator::new(&design, &track).unwrap();
    let model = CoastModel::new(&design, &track).unwrap();
    let p = model.design_params();
    // From node 1000 (on the bridge: its deck curve, then the descent) at 30 km/h, node by
    // node for 400 m.
    let (i0, v0) = (1000usize, 30.0 / 3.6);
    let at: Vec<f64> = (1..=400).map(|k| track.x_m(i0 + k)).collect();
    let ours = model.speeds(&p, track.x_m(i0), v0, &at);
    let (mut v, mut vv) = (v0, v0 * v0);
    for (k, o) in ours.iter().enumerate() {
        let s = sim.step(i0 + k, v, vv, StepControl::Coast);
        (v, vv) = (s.v_next_mps, s.vv_next);
        assert!((o - v).abs() < 1e-9, "node {}: {o} vs {v}", i0 + k + 1);
    }
    assert!(v > 5.0, "{v}");
    // Between nodes the model follows v² = v²_i + 2 a_i (x − x_i).
    let mid = model.speeds(&p, track.x_m(i0), v0, &[track.x_m(i0) + 0.5 * track.step_m]);
    let s = sim.step(i0, v0, v0 * v0, StepControl::Coast);
    let expect = (v0 * v0 + s.accel_mps2 * track.step_m).sqrt();
    assert!((mid[0] - expect).abs() < 1e-12);
}

#[test]
fn fit_recovers_the_truth_on_london_from_a_lat_lon_log() {
    let (design, track, frame, strategy) = london();
    let text = synthetic_log(
        &design,
        &track,
        &frame,
        &strategy,
        2,
        2.0,
        Place::LatLon,
        11,
    );
    let log = Log::from_text("synthetic-london.csv", &text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    assert_eq!(m.report.complete_laps, 2);
    let cal = calibrate(&design, &track, &m, &CalibrationOptions::default()).unwrap();
    check(&cal, "london lat/lon 2 Hz, coasting from the current");
    // Three coasts per lap, two laps.
    assert_eq!(cal.segments.len(), 6);

    // JSON keys are final.
    let v = serde_json::to_value(&cal).unwrap();
    for key in [
        "rolling_resistance",
        "cda_m2",
        "residual_rms_kmh",
        "samples",
        "segments",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert_eq!(v["ci95"]["rolling_resistance"].as_array().unwrap().len(), 2);
    assert_eq!(v["ci95"]["cda_m2"].as_array().unwrap().len(), 2);
    assert!(v["ci95"].get("coast_mass_kg").is_none());

    // The calibrated design carries the values and says where they come from.
    let d = calibrated_design(&design, &cal, "synthetic-london.csv", "2025-05-24").unwrap();
    assert_eq!(d.tyres.rolling_resistance, cal.rolling_resistance);
    assert!((d.vehicle.drag_coefficient * d.vehicle.frontal_area_m2 - cal.cda_m2).abs() < 1e-12);
    assert_eq!(
        d.provenance
            .get("tyres.rolling_resistance")
            .map(String::as_str),
        Some("calibrated from synthetic-london.csv on 2025-05-24")
    );
    assert_eq!(
        d.provenance
            .get("vehicle.drag_coefficient")
            .map(String::as_str),
        Some("calibrated from synthetic-london.csv on 2025-05-24")
    );
    Simulator::new(&d, &track).unwrap();
}

#[test]
fn fit_recovers_the_truth_on_london_from_a_distance_log_at_1_hz() {
    let (design, track, frame, strategy) = london();
    let text = synthetic_log(
        &design,
        &track,
        &frame,
        &strategy,
        2,
        1.0,
        Place::Distance,
        12,
    );
    let log = Log::from_text("synthetic-london-distance.csv", &text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    assert_eq!(m.report.placed_by, "distance");
    let cal = calibrate(&design, &track, &m, &CalibrationOptions::default()).unwrap();
    check(&cal, "london distance 1 Hz");
}

#[test]
fn fit_recovers_the_truth_on_silesia_from_given_ranges() {
    let (design, track, frame, strategy) = silesia();
    let text = synthetic_log(
        &design,
        &track,
        &frame,
        &strategy,
        2,
        2.0,
        Place::LatLon,
        13,
    );
    // The team's own log has no current here: the coasting ranges are given instead.
    let text: String = text
        .lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string() + "\n")
        .collect();
    let log = Log::from_text("synthetic-silesia.csv", &text).unwrap();
    assert!(!log.has_motor_channel());
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    assert_eq!(m.report.complete_laps, 2);
    let e = calibrate(&design, &track, &m, &CalibrationOptions::default()).unwrap_err();
    assert_eq!(e, CalibrationError::NoCoastChannel);
    let opts = CalibrationOptions {
        ranges_m: vec![[190.0, 550.0], [710.0, 1160.0]],
        ..Default::default()
    };
    let cal = calibrate(&design, &track, &m, &opts).unwrap();
    check(&cal, "silesia lat/lon 2 Hz, given ranges");
    assert_eq!(cal.segments.len(), 4);
}

#[test]
fn fitting_the_coast_mass_too_keeps_the_two_within_reach() {
    // On London's bridge (±3.9 %) the grade separates mass from the resistances, weakly.
    let (design, track, frame, strategy) = london();
    let text = synthetic_log(
        &design,
        &track,
        &frame,
        &strategy,
        2,
        2.0,
        Place::LatLon,
        14,
    );
    let log = Log::from_text("synthetic-london.csv", &text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let opts = CalibrationOptions {
        fit_coast_mass: true,
        ..Default::default()
    };
    let model = CoastModel::new(&design, &track).unwrap();
    match calibrate(&design, &track, &m, &opts) {
        Ok(cal) => {
            let m_true = model.design_params().coast_mass_kg;
            let [lo, hi] = cal.ci95.coast_mass_kg.unwrap();
            eprintln!(
                "with mass: C_rr {:.5} C_D·A {:.4} m_coast {:.1} [{lo:.1}, {hi:.1}] (true {m_true:.1})",
                cal.rolling_resistance, cal.cda_m2, cal.coast_mass_kg
            );
            assert!(lo < m_true && m_true < hi);
            let [lo, hi] = cal.ci95.rolling_resistance;
            assert!(lo < TRUE_CRR && TRUE_CRR < hi);
        }
        // Refusing in words is an acceptable answer when the grades are too gentle.
        Err(e @ CalibrationError::CannotSeparate { .. }) => eprintln!("with mass: {e}"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn what_cannot_be_fitted_is_refused_in_words() {
    let (design, track, frame, strategy) = london();
    let text = synthetic_log(
        &design,
        &track,
        &frame,
        &strategy,
        1,
        2.0,
        Place::LatLon,
        21,
    );
    let log = Log::from_text("synthetic-london.csv", &text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();

    // One short coast at nearly one speed: rolling resistance and drag look alike. The
    // answer says the split is uncertain and what would fix it (or, if noise pushed one to
    // zero, says to hold one); asked to refuse such coasts, the fit refuses.
    let opts = CalibrationOptions {
        ranges_m: vec![[300.0, 420.0]],
        min_samples: 10,
        ..Default::default()
    };
    match calibrate(&design, &track, &m, &opts) {
        Ok(cal) => {
            eprintln!("{}", mileage_studio::calibrate::calibration_text(&cal));
            assert!(!cal.split.determined);
            assert!(cal.split.words.contains("wider speed range"));
        }
        Err(e @ CalibrationError::AtBound { .. }) => {
            eprintln!("{e}");
            assert!(e.to_string().contains("--fix cda"), "{e}");
        }
        Err(e) => panic!("{e:?}"),
    }
    let strict = CalibrationOptions {
        max_correlation: 0.99,
        ..opts.clone()
    };
    let e = calibrate(&design, &track, &m, &strict).unwrap_err();
    eprintln!("{e}");
    assert!(
        matches!(e, CalibrationError::CannotSeparate { .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("wider speed range"));

    // Too few samples.
    let opts = CalibrationOptions {
        ranges_m: vec![[300.0, 420.0]],
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &opts).unwrap_err();
    assert!(matches!(e, CalibrationError::TooFewSamples { .. }), "{e:?}");

    // Coasts shorter than the shortest segment allowed.
    let opts = CalibrationOptions {
        min_segment_m: 1000.0,
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &opts).unwrap_err();
    assert!(matches!(e, CalibrationError::NoSegments { .. }), "{e:?}");

    // A range off the lap.
    let opts = CalibrationOptions {
        ranges_m: vec![[100.0, 5000.0]],
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &opts).unwrap_err();
    assert!(
        matches!(e, CalibrationError::BadRange { index: 1, .. }),
        "{e:?}"
    );

    // Motoring taken for coasting (a range over a motor section): the car speeds up where
    // the model can only slow it, and the fit says so rather than return nonsense.
    let opts = CalibrationOptions {
        ranges_m: vec![[20.0, 240.0], [600.0, 880.0]],
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &opts).unwrap_err();
    eprintln!("{e}");
    assert!(
        matches!(
            e,
            CalibrationError::AtBound { .. } | CalibrationError::CannotSeparate { .. }
        ),
        "{e:?}"
    );
}

#[test]
fn the_real_silesia_lap_goes_through_the_whole_chain() {
    // The team's lap 6 (no time, a `consumption_live` channel that is zero while the motor
    // is off) against the seed's car: not that car, so the values are not asserted, only
    // that the chain runs and answers with a fit or a refusal in words.
    let (design, track, frame, _) = silesia();
    let text = include_str!("data/silesia_ring_2025_lap6_telemetry.csv");
    let log = Log::from_text("silesia_ring_2025_lap6_telemetry.csv", text).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    match calibrate(&design, &track, &m, &CalibrationOptions::default()) {
        Ok(cal) => eprintln!(
            "real silesia lap: C_rr {:.5} [{:.5}, {:.5}] C_D·A {:.4} [{:.4}, {:.4}] rms {:.2} km/h, {} samples in {} segments, corr {:.3}",
            cal.rolling_resistance,
            cal.ci95.rolling_resistance[0],
            cal.ci95.rolling_resistance[1],
            cal.cda_m2,
            cal.ci95.cda_m2[0],
            cal.ci95.cda_m2[1],
            cal.residual_rms_kmh,
            cal.samples,
            cal.segments.len(),
            cal.correlation.unwrap_or(f64::NAN)
        ),
        Err(e) => eprintln!("real silesia lap: {e}"),
    }
}

// ---------------------------------------------------------------------------------------
// An ordinary coast-down of a flat track: two coasts from 36 down to 20 km/h, 2 Hz, 2.5 m
// GPS noise. Over so narrow a range rolling resistance and drag look alike; the fit must
// answer (both values with honest intervals, their correlation, the road load with its
// band), not refuse.

const COASTDOWN: &str = include_str!("data/logs/coastdown_flat_2hz.csv");
const FLAT_OVAL: &str = include_str!("data/logs/flat_oval_track.csv");

fn flat_oval() -> (Track, GeoFrame) {
    let track = Track::from_text(
        "flat_oval_track",
        FLAT_OVAL,
        &mileage_studio::track::TrackOptions::default(),
    )
    .unwrap();
    let frame = GeoFrame::from_track_file(&track, FLAT_OVAL).unwrap();
    (track, frame)
}

/// A coast-down on the flat oval by the true car, integrated with the studio's own coasting
/// model (`CoastModel`, the simulator's coasting step): from 20 km/h at 20 m the motor
/// (30 A logged) takes it to 36 km/h over 150 m, it coasts down to 20 km/h, the motor
/// takes it up again, a second coast, 100 m of motor. Sampled at 2 Hz with 2.5 m of GPS
/// noise per axis and 0.3 km/h of speed noise (seeded): `time_s,lat,lon,speed_kmh,current_a`.
fn coastdown_text(seed: u64) -> String {
    let design = Design::default_design();
    let (track, frame) = flat_oval();
    let model = CoastModel::new(&truth(&design), &track).unwrap();
    let p = model.design_params();
    let (v_lo, v_hi) = (20.0 / 3.6, 36.0 / 3.6);
    let dx = 0.25;
    let (mut xs, mut vs, mut amps) = (vec![20.0], vec![v_lo], vec![30.0]);
    let motor =
        |xs: &mut Vec<f64>, vs: &mut Vec<f64>, amps: &mut Vec<f64>, metres: f64, to: f64| {
            let (x0, v0) = (*xs.last().unwrap(), *vs.last().unwrap());
            let a = (to * to - v0 * v0) / (2.0 * metres);
            let steps = (metres / dx).round() as usize;
            for k in 1..=steps {
                xs.push(x0 + k as f64 * dx);
                vs.push((v0 * v0 + 2.0 * a * k as f64 * dx).sqrt());
                amps.push(30.0);
            }
        };
    let coast = |xs: &mut Vec<f64>, vs: &mut Vec<f64>, amps: &mut Vec<f64>| {
        let (x0, v0) = (*xs.last().unwrap(), *vs.last().unwrap());
        let at: Vec<f64> = (1..=8000).map(|k| x0 + k as f64 * dx).collect();
        for (x, v) in at.iter().zip(model.speeds(&p, x0, v0, &at)) {
            xs.push(*x);
            vs.push(v);
            amps.push(0.0);
            if v <= v_lo {
                break;
            }
        }
    };
    motor(&mut xs, &mut vs, &mut amps, 150.0, v_hi);
    coast(&mut xs, &mut vs, &mut amps);
    motor(&mut xs, &mut vs, &mut amps, 150.0, v_hi);
    coast(&mut xs, &mut vs, &mut amps);
    motor(&mut xs, &mut vs, &mut amps, 100.0, 25.0 / 3.6);
    // Time along the path (trapezoid on 1/v).
    let mut ts = vec![0.0];
    for k in 1..xs.len() {
        ts.push(ts[k - 1] + (xs[k] - xs[k - 1]) * 0.5 * (1.0 / vs[k - 1] + 1.0 / vs[k]));
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut text = String::from("time_s,lat,lon,speed_kmh,current_a\n");
    let mut time = 0.25;
    while time < *ts.last().unwrap() {
        let j = ts.partition_point(|&t| t <= time).clamp(1, ts.len() - 1);
        let f = (time - ts[j - 1]) / (ts[j] - ts[j - 1]);
        let pos = xs[j - 1] + f * (xs[j] - xs[j - 1]);
        let speed = (vs[j - 1] + f * (vs[j] - vs[j - 1])) * 3.6 + 0.3 * gauss(&mut rng);
        let n0 = (pos / track.step_m).floor() as usize;
        let n1 = (n0 + 1).min(track.steps());
        let g = pos / track.step_m - n0 as f64;
        let e = track.east_m[n0] + g * (track.east_m[n1] - track.east_m[n0]);
        let n = track.north_m[n0] + g * (track.north_m[n1] - track.north_m[n0]);
        let [lon, lat] = frame.to_lon_lat(e + 2.5 * gauss(&mut rng), n + 2.5 * gauss(&mut rng));
        text.push_str(&format!(
            "{time:.2},{lat:.8},{lon:.8},{:.2},{:.1}\n",
            speed.max(0.0),
            amps[j - 1]
        ));
        time += 0.5;
    }
    text
}

#[test]
fn the_coast_down_file_is_what_its_generator_makes() {
    let text = coastdown_text(2024);
    if std::env::var_os("MILEAGE_WRITE_TEST_DATA").is_some() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/logs/coastdown_flat_2hz.csv");
        std::fs::write(p, &text).unwrap();
        return;
    }
    assert!(
        COASTDOWN == text,
        "tests/data/logs/coastdown_flat_2hz.csv is not what its generator makes; MILEAGE_WRITE_TEST_DATA=1 cargo test --test calibrate rewrites it"
    );
}

#[test]
fn a_correlated_coast_down_answers_with_the_road_load_and_its_band() {
    let design = Design::default_design();
    let (track, frame) = flat_oval();
    let log = Log::from_text("coastdown_flat_2hz.csv", COASTDOWN).unwrap();
    let m = match_log(&log, &track, &frame, &MatchOptions::default()).unwrap();
    let model = CoastModel::new(&design, &track).unwrap();
    let cda_true = TRUE_CD * design.vehicle.frontal_area_m2;
    let true_load = |v_kmh: f64| {
        model.weight_n() * TRUE_CRR + model.half_rho() * cda_true * (v_kmh / 3.6).powi(2)
    };

    // Asked to refuse strongly correlated estimates, it still does.
    let strict = CalibrationOptions {
        max_correlation: 0.95,
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &strict).unwrap_err();
    eprintln!("strict: {e}");
    assert!(
        matches!(e, CalibrationError::CannotSeparate { .. }),
        "{e:?}"
    );

    let cal = calibrate(&design, &track, &m, &CalibrationOptions::default()).unwrap();
    eprintln!("{}", mileage_studio::calibrate::calibration_text(&cal));
    check_loose(&cal, "flat coast-down", cda_true);
    let r = cal.correlation.unwrap();
    assert!(r < -0.95, "correlation {r}");
    assert_eq!(cal.segments.len(), 2);
    assert!(!cal.split.determined);
    assert!(
        cal.split.words.contains("wider speed range"),
        "{}",
        cal.split.words
    );
    assert!(cal.split.words.contains("road load"));
    // The road load is well determined where the split is not: its band holds the truth
    // at every speed across the coasted range and is a few per cent wide.
    let [lo, hi] = cal.speed_range_kmh;
    assert!(
        lo > 17.0 && lo < 23.0 && hi > 33.0 && hi < 39.0,
        "{lo}–{hi}"
    );
    assert_eq!(cal.road_load_n.len(), 5);
    for p in &cal.road_load_n {
        let truth = true_load(p.speed_kmh);
        eprintln!(
            "  road load at {:.1} km/h: {:.3} N [{:.3}, {:.3}] (true {truth:.3} N)",
            p.speed_kmh, p.force_n, p.ci95_n[0], p.ci95_n[1]
        );
        assert!(
            p.ci95_n[0] < truth && truth < p.ci95_n[1],
            "{p:?} vs {truth}"
        );
        assert!((p.ci95_n[1] - p.ci95_n[0]) / p.force_n < 0.10, "{p:?}");
    }
    // Each coefficient alone is far less sure than their sum.
    let rel = |c: [f64; 2], v: f64| (c[1] - c[0]) / v;
    let mid = &cal.road_load_n[2];
    assert!(
        rel(cal.ci95.rolling_resistance, cal.rolling_resistance)
            > 3.0 * rel(mid.ci95_n, mid.force_n)
    );
    // JSON keys are final.
    let v = serde_json::to_value(&cal).unwrap();
    assert!(v["correlation"].is_number());
    assert!(v["fixed"].is_null());
    assert_eq!(v["road_load_n"].as_array().unwrap().len(), 5);
    for key in ["speed_kmh", "force_n", "ci95_n"] {
        assert!(v["road_load_n"][0].get(key).is_some(), "{key}");
    }

    // Holding C_D·A at a design that has it right gives C_rr within its interval of the
    // truth, and a narrow one.
    let mut known_drag = design.clone();
    known_drag.vehicle.drag_coefficient = TRUE_CD;
    let opts = CalibrationOptions {
        fix: Some(Fixed::Cda),
        ..Default::default()
    };
    let held = calibrate(&known_drag, &track, &m, &opts).unwrap();
    eprintln!("{}", mileage_studio::calibrate::calibration_text(&held));
    let [lo, hi] = held.ci95.rolling_resistance;
    assert!(
        lo < TRUE_CRR && TRUE_CRR < hi,
        "C_rr {} [{lo}, {hi}]",
        held.rolling_resistance
    );
    assert!(hi - lo < 0.5 * (cal.ci95.rolling_resistance[1] - cal.ci95.rolling_resistance[0]));
    assert_eq!(held.fixed, Some(Fixed::Cda));
    assert_eq!(held.correlation, None);
    assert!((held.cda_m2 - cda_true).abs() < 1e-12);
    assert_eq!(held.ci95.cda_m2, [held.cda_m2, held.cda_m2]);
    assert!(held.split.determined && held.split.words.contains("held"));
    let v = serde_json::to_value(&held).unwrap();
    assert_eq!(v["fixed"], "cda");
    assert!(v["correlation"].is_null());
    // The calibrated design takes only the fitted one, with its provenance.
    let d = calibrated_design(&known_drag, &held, "coastdown_flat_2hz.csv", "2026-05-24").unwrap();
    assert_eq!(d.tyres.rolling_resistance, held.rolling_resistance);
    assert_eq!(d.vehicle.drag_coefficient, TRUE_CD);
    assert_ne!(
        d.provenance
            .get("vehicle.drag_coefficient")
            .map(String::as_str),
        Some("calibrated from coastdown_flat_2hz.csv on 2026-05-24")
    );
    // And held C_rr, the other way round.
    let mut known_tyre = design.clone();
    known_tyre.tyres.rolling_resistance = TRUE_CRR;
    let h2 = calibrate(
        &known_tyre,
        &track,
        &m,
        &CalibrationOptions {
            fix: Some(Fixed::Crr),
            ..Default::default()
        },
    )
    .unwrap();
    let [lo, hi] = h2.ci95.cda_m2;
    assert!(
        lo < cda_true && cda_true < hi,
        "C_D·A {} [{lo}, {hi}]",
        h2.cda_m2
    );
}

#[test]
fn several_logs_of_one_car_are_fitted_at_once() {
    let design = Design::default_design();
    let (track, frame) = flat_oval();
    let logs: Vec<_> = [2024u64, 7]
        .iter()
        .map(|&seed| {
            let text = if seed == 2024 {
                COASTDOWN.to_string()
            } else {
                coastdown_text(seed)
            };
            let log = Log::from_text(&format!("coastdown-{seed}.csv"), &text).unwrap();
            match_log(&log, &track, &frame, &MatchOptions::default()).unwrap()
        })
        .collect();
    let one = calibrate(&design, &track, &logs[0], &CalibrationOptions::default()).unwrap();
    let refs: Vec<&_> = logs.iter().collect();
    let both = calibrate_logs(&design, &track, &refs, &CalibrationOptions::default()).unwrap();
    eprintln!("{}", mileage_studio::calibrate::calibration_text(&both));
    assert_eq!(both.logs, ["coastdown-2024.csv", "coastdown-7.csv"]);
    assert_eq!(both.log, "coastdown-2024.csv, coastdown-7.csv");
    assert_eq!(both.segments.len(), 4);
    assert_eq!(both.segments[3].log, "coastdown-7.csv");
    let w = |c: &mileage_studio::calibrate::Calibration| {
        c.road_load_n[2].ci95_n[1] - c.road_load_n[2].ci95_n[0]
    };
    assert!(w(&both) < w(&one), "{} vs {}", w(&both), w(&one));
    let cda_true = TRUE_CD * design.vehicle.frontal_area_m2;
    check_loose(&both, "two coast-downs", cda_true);
    assert_eq!(
        calibrate_logs(&design, &track, &[], &CalibrationOptions::default()).unwrap_err(),
        CalibrationError::NoLogs
    );
}

/// Both intervals hold the truth, and the residual is the speed noise.
fn check_loose(cal: &mileage_studio::calibrate::Calibration, what: &str, cda_true: f64) {
    let [lo, hi] = cal.ci95.rolling_resistance;
    assert!(
        lo < TRUE_CRR && TRUE_CRR < hi,
        "{what}: C_rr {} [{lo}, {hi}]",
        cal.rolling_resistance
    );
    let [lo, hi] = cal.ci95.cda_m2;
    assert!(
        lo < cda_true && cda_true < hi,
        "{what}: C_D·A {} [{lo}, {hi}]",
        cal.cda_m2
    );
    assert!(
        (0.2..0.45).contains(&cal.residual_rms_kmh),
        "{what}: rms {}",
        cal.residual_rms_kmh
    );
}
