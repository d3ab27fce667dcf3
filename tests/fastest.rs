#![cfg(not(target_arch = "wasm32"))]
//! The fastest lap there can be (docs/model.md#the-fastest-lap-there-can-be): no lap that
//! keeps to the current and speed limits beats it, it is close to the lap at full current,
//! and a design it rules out is refused by the bound and not searched by a study.

mod common;

use common::{design, flat_oval, hilly_loop, silesia};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::GaSettings;
use mileage_studio::powertrain::Configuration;
use mileage_studio::sim::Violation;
use mileage_studio::{Design, Section, Simulator, Strategy, Track};

/// A lap's time counts against the envelope if it keeps to the limits the envelope
/// assumes: no speed-limit violation, no stall (current held at the motor's limit is the
/// envelope's own assumption).
fn within_the_envelopes_limits(v: &[Violation]) -> bool {
    !v.iter().any(|v| {
        matches!(
            v,
            Violation::SpeedLimit { .. } | Violation::Stall { .. } | Violation::CannotStart { .. }
        )
    })
}

/// One motoring section over the whole lap at `current_a`, braking over the last `brake_m`.
fn flat_out(lap_m: f64, current_a: f64, brake_m: f64) -> Strategy {
    Strategy {
        sections: vec![
            Section::motor(0.0, lap_m - brake_m, current_a),
            Section::Brake {
                start_m: lap_m - brake_m,
            },
        ],
    }
}

fn cases() -> Vec<(&'static str, Design, Track)> {
    let mut out = Vec::new();
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        out.push((
            "default lap",
            d.clone(),
            Track::builtin(mileage_studio::track::DEFAULT_TRACK).unwrap(),
        ));
        out.push(("Silesia", d.clone(), silesia()));
        out.push(("hilly loop", d, hilly_loop(900, 6.0)));
    }
    out
}

#[test]
fn no_lap_within_the_limits_beats_the_fastest_lap_there_can_be() {
    for (name, d, t) in cases() {
        let mut sim = Simulator::new(&d, &t).unwrap();
        let fastest = sim.fastest_lap();
        assert!(fastest.stalls_at_m.is_none(), "{name}");
        assert!(fastest.lap_time_s.is_finite() && fastest.lap_time_s > 0.0);
        let lap_m = t.length_m;
        let peak = sim.motor().i_peak;
        // Constant currents over the whole lap (the higher ones hit the voltage limit:
        // the current the lap then gets is the limit itself, which the envelope allows),
        // the DP bound's strategy, and it with every current scaled by 0.8–1.6.
        let mut strategies: Vec<Strategy> = (1..=24)
            .map(|k| flat_out(lap_m, peak * k as f64 / 24.0, 20.0 + 2.5 * k as f64))
            .collect();
        let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
        for k in 0..=16 {
            let f = 0.8 + 0.05 * k as f64;
            let mut s = b.strategy.clone();
            for sec in &mut s.sections {
                if let Section::Motor {
                    current_a,
                    current_end_a,
                    ..
                } = sec
                {
                    *current_a *= f;
                    if let Some(e) = current_end_a {
                        *e *= f;
                    }
                }
            }
            strategies.push(s);
        }
        let (mut checked, mut valid) = (0, 0);
        for s in &strategies {
            let r = sim.simulate(s, false);
            if !r.completed || !within_the_envelopes_limits(&r.violations) {
                continue;
            }
            checked += 1;
            valid += usize::from(
                r.feasible
                    || r.violations
                        .iter()
                        .all(|v| matches!(v, Violation::LapTime { .. })),
            );
            assert!(
                r.lap_time_s >= fastest.lap_time_s * (1.0 - 1e-12),
                "{name}: a lap of {} s beats the fastest there can be, {} s",
                r.lap_time_s,
                fastest.lap_time_s
            );
        }
        assert!(
            checked >= 10 && valid >= 2,
            "{name}: {checked} laps checked, {valid} valid but for time"
        );
        // Without the speed limit, the lap at full current all the way comes within a few
        // percent of the envelope (which leaves out cornering drag and takes each step's
        // limits at their least), and not under it.
        let mut free = d.clone();
        free.event.speed_limit_kmh = 85.0;
        let mut sim = Simulator::new(&free, &t).unwrap();
        let envelope = sim.fastest_lap().lap_time_s;
        let r = sim.simulate(&flat_out(lap_m, peak, 30.0), false);
        assert!(r.completed, "{name}");
        assert!(
            r.lap_time_s >= envelope && r.lap_time_s <= envelope * 1.04,
            "{name}: full current {} s, envelope {envelope} s",
            r.lap_time_s
        );
    }
}

#[test]
fn a_design_that_cannot_meet_the_limit_is_refused_and_not_searched() {
    let t = Track::builtin(mileage_studio::track::DEFAULT_TRACK).unwrap();
    let mut d = design();
    let sim = Simulator::new(&d, &t).unwrap();
    let fastest = sim.fastest_lap().lap_time_s;
    // Just under the fastest lap there can be: refused, with the figure.
    d.event.lap_time_limit_s = (fastest * 0.99).floor();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let proof = sim.cannot_meet_time_limit().expect("out of reach");
    assert_eq!(proof.lap_time_s, fastest);
    let err = bound::solve(&mut sim, &BoundSettings::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("Lap-time limit: no strategy can meet"),
        "{err}"
    );
    assert!(err.contains(&format!("{fastest:.1} s")), "{err}");
    let point = mileage_studio::study::Point {
        label: "too fast a limit".into(),
        design: d.clone(),
        ga: GaSettings::default(),
        params: vec![],
    };
    assert_eq!(
        mileage_studio::study::search_point(&point, &t).unwrap(),
        mileage_studio::study::PointSearch::default()
    );
    // Just over it, with the margin the optimiser keeps below the limit: not ruled out
    // (whether a strategy makes it is the search's to say).
    d.event.lap_time_limit_s = (fastest * 1.01).ceil() + d.event.lap_time_margin_s;
    let sim = Simulator::new(&d, &t).unwrap();
    assert!(sim.cannot_meet_time_limit().is_none());
    // The default design's own limit is well within reach.
    assert!(Simulator::new(&design(), &t)
        .unwrap()
        .cannot_meet_time_limit()
        .is_none());
}

#[test]
fn a_climb_no_current_can_make_stalls_the_envelope() {
    // The hilly loop made steep enough that the motor cannot hold the car on it.
    let t = hilly_loop(900, 120.0);
    let mut d = design();
    d.event.lap_time_limit_s = 1.0e4;
    let sim = Simulator::new(&d, &t).unwrap();
    let f = sim.fastest_lap();
    assert!(f.lap_time_s.is_infinite(), "{f:?}");
    let at = f.stalls_at_m.expect("where");
    assert!(at > 0.0 && at < 900.0);
    assert!(sim.cannot_meet_time_limit().is_some());
    // A real climb is called one, with its grade.
    assert!(f.stall.expect("why").grade_pct >= 2.0, "{f:?}");
    let why = mileage_studio::optimize::bound::no_lap_meets(1.0e4, &f).to_string();
    assert!(
        why.contains(" % climb, even at the motor's current limit"),
        "{why}"
    );
    // On level road it is no climb (a walk-through read "would make the climb" on a lap
    // of gentle grades): the grade in figures, and what the motor falls short of.
    let flat = flat_oval(900, 60.0);
    d.tyres.rolling_resistance = 0.1;
    let f = Simulator::new(&d, &flat).unwrap().fastest_lap();
    assert!(f.stalls_at_m.is_some(), "{f:?}");
    let why = mileage_studio::optimize::bound::no_lap_meets(1.0e4, &f).to_string();
    assert!(
        !why.contains("climb")
            && why.contains("(on level road), even at the motor's current limit: the motor's force at the wheel there is less than the resistance"),
        "{why}"
    );
}

#[test]
fn a_gear_study_point_no_strategy_can_drive_says_why_and_is_not_searched() {
    use mileage_studio::study::{point_result, search_point, Point, PointSearch, Study};
    let t = Track::builtin(mileage_studio::track::DEFAULT_TRACK).unwrap();
    let mut d = design();
    // The 90 W maxon cannot take the default car over the bridge at any ratio.
    d.motor = mileage_studio::design::Component::Catalogue("maxon-ec90-flat-323772".into());
    let point = Point {
        label: "maxon 3:1".into(),
        design: d,
        ga: GaSettings::default(),
        params: vec![("gear_ratio", 3.0), ("hybrid", 1.0)],
    };
    assert_eq!(search_point(&point, &t).unwrap(), PointSearch::default());
    let r = point_result(&point, &t, &PointSearch::default()).unwrap();
    let why = r.out_of_reach.clone().expect("ruled out");
    assert!(why.contains("no lap can get past"), "{why}");
    // London's bridge is a climb of a few per cent: said so, with its grade.
    assert!(
        why.contains(" % climb, even at the motor's current limit"),
        "{why}"
    );
    let table = Study::from_name("gear").unwrap().table(&[r]);
    assert!(
        table
            .findings
            .iter()
            .any(|f| f.starts_with("1 of them cannot meet the lap-time limit with any strategy")),
        "{:?}",
        table.findings
    );
    // A point the envelope does not rule out carries no such reason.
    let ok = Point {
        label: "default".into(),
        design: design(),
        ga: GaSettings::default(),
        params: vec![("gear_ratio", 7.5), ("hybrid", 1.0)],
    };
    assert!(point_result(&ok, &t, &PointSearch::default())
        .unwrap()
        .out_of_reach
        .is_none());
}
