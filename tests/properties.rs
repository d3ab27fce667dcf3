#![cfg(not(target_arch = "wasm32"))]
//! Property tests: random input to the importers and the simulator never panics, and no
//! output is NaN or infinite.

mod common;

use mileage_studio::strategy::{Section, Strategy as Plan};
use mileage_studio::track::{Track, TrackOptions, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};
use proptest::prelude::*;
use std::sync::OnceLock;

fn sim() -> Simulator {
    static SIM: OnceLock<Simulator> = OnceLock::new();
    SIM.get_or_init(|| {
        Simulator::new(
            &Design::default_design(),
            &Track::builtin(DEFAULT_TRACK).unwrap(),
        )
        .unwrap()
    })
    .clone()
}

fn finite_json(v: &serde_json::Value, path: &str) -> Result<(), String> {
    match v {
        serde_json::Value::Null => Err(format!("{path} is null (NaN or infinite)")),
        serde_json::Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => {
            Err(format!("{path} = {n}"))
        }
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, x)| finite_json(x, &format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            // Section speeds and times are optional (absent past a stall).
            .filter(|(k, _)| {
                !(path.contains("sections")
                    && matches!(
                        k.as_str(),
                        "speed_start_kmh" | "speed_end_kmh" | "time_start_s"
                    ))
            })
            .try_for_each(|(k, x)| finite_json(x, &format!("{path}.{k}"))),
        _ => Ok(()),
    }
}

fn section() -> impl Strategy<Value = Section> {
    prop_oneof![
        (
            -100.0f64..2400.0,
            -50.0f64..800.0,
            -20.0f64..200.0,
            proptest::option::of(-20.0f64..200.0)
        )
            .prop_map(|(s, l, c, e)| Section::Motor {
                start_m: s,
                length_m: l,
                current_a: c,
                current_end_a: e,
            }),
        (-100.0f64..2400.0).prop_map(|s| Section::Brake { start_m: s }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn simulator_never_panics_or_returns_nan(mut secs in prop::collection::vec(section(), 0..9), sorted in any::<bool>()) {
        if sorted {
            secs.sort_by(|a, b| a.start_m().total_cmp(&b.start_m()));
        }
        let s = Plan { sections: secs };
        let mut sim = sim();
        let _ = sim.check_strategy(&s);
        let r = sim.simulate(&s, true);
        let v = serde_json::to_value(&r).unwrap();
        finite_json(&v, "result").map_err(TestCaseError::fail)?;
        for c in &r.trace.unwrap().columns {
            prop_assert!(c.iter().all(|x| x.is_finite()));
        }
    }

    #[test]
    fn importers_never_panic_on_random_text(text in "\\PC{0,400}") {
        let _ = Track::from_text("p", &text, &TrackOptions::default());
    }

    #[test]
    fn importers_never_panic_on_random_numeric_rows(
        header in prop_oneof![
            Just("Distance from Lap Line (m),Elevation (m),UTMX,UTMY,LongX,LatY"),
            Just("distance_m,elevation_m,curvature_per_m"),
            Just("distance_m,elevation_m,curvature_per_m,east_m,north_m"),
            Just("type,length_m,radius_m,elevation_m"),
        ],
        rows in prop::collection::vec(prop::collection::vec(prop_oneof![
            (-1.0e4f64..1.0e4).prop_map(|x| format!("{x}")),
            Just(String::new()), Just("NaN".into()), Just("straight".into()), Just("left".into()), Just("start".into()),
        ], 4..7), 0..60),
    ) {
        let n = header.split(',').count();
        let mut text = format!("{header}\n");
        for r in rows {
            text.push_str(&r.into_iter().take(n).collect::<Vec<_>>().join(","));
            text.push('\n');
        }
        if let Ok(t) = Track::from_text("p", &text, &TrackOptions::default()) {
            let s = t.summary();
            prop_assert!(s.length_m.is_finite() && s.elevation_min_m.is_finite());
            prop_assert!(t.curvature_per_m.iter().chain(&t.grade_rad).chain(&t.east_m).all(|x| x.is_finite()));
        }
    }

    #[test]
    fn random_lap_from_segments_simulates_finitely(lens in prop::collection::vec((1.0f64..300.0, 0usize..3, 5.0f64..200.0), 4..20), current in 1.0f64..90.0) {
        let mut text = String::from("type,length_m,radius_m,elevation_m\nstart,,,0\n");
        for (l, kind, r) in &lens {
            match kind { 0 => text.push_str(&format!("straight,{l},,\n")), 1 => text.push_str(&format!("left,{l},{r},\n")), _ => text.push_str(&format!("right,{l},{r},\n")) }
        }
        let opts = TrackOptions { closure_tolerance_m: 1.0e9, ..TrackOptions::default() };
        if let Ok(t) = Track::from_text("p", &text, &opts) {
            let mut sim = Simulator::new(&Design::default_design(), &t).unwrap();
            let s = Plan { sections: vec![Section::motor(0.0, t.length_m * 0.5, current), Section::Brake { start_m: t.length_m * 0.9 }] };
            let r = sim.simulate(&s, false);
            finite_json(&serde_json::to_value(&r).unwrap(), "result").map_err(TestCaseError::fail)?;
        }
    }
}
