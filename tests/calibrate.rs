#![cfg(not(target_arch = "wasm32"))]
//! Coast-down calibration on synthetic logs made by the simulator itself with known
//! parameters (C_rr 0.0028 and C_D 0.21 where the design says 0.002 and 0.18): a lap with
//! long coasting stretches is simulated, sampled at 1–2 Hz, its positions turned into
//! latitude/longitude through the track's plan (or given as distance), GPS noise of 2.5 m
//! and speed noise of 0.3 km/h added with a seeded generator; the fit must recover both
//! values within 5 % with 95 % intervals that contain them, on two tracks. Then the
//! refusals: no coasting channel, too few samples, coasts that cannot separate the two.

use mileage_studio::calibrate::{
    calibrate, calibrated_design, CalibrationError, CalibrationOptions, CoastModel,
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
        cal.correlation,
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

    // One short coast at nearly one speed: rolling resistance and drag look alike.
    let opts = CalibrationOptions {
        ranges_m: vec![[300.0, 420.0]],
        min_samples: 10,
        ..Default::default()
    };
    let e = calibrate(&design, &track, &m, &opts).unwrap_err();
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
            cal.correlation
        ),
        Err(e) => eprintln!("real silesia lap: {e}"),
    }
}
