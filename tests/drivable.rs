#![cfg(not(target_arch = "wasm32"))]
//! A plan a person can follow (docs/model.md#a-plan-a-person-can-follow): the drivable
//! version of a strategy has at most the levels asked, no ramps and no section shorter than
//! the least, every switch point on a landmark or with none within reach, meets the lap's
//! target and breaks no rule, and says what it costs; bad settings are refused in words.

mod common;

use common::shipped;
use mileage_studio::optimize::drivable::{make_attempt_drivable, make_drivable, Drivability};
use mileage_studio::studio::plan::DrivableForm;
use mileage_studio::studio::Studio;
use mileage_studio::{Design, Section, Simulator, Strategy, Track};

/// The landmarks a driver sees: the lap line, the stops, each corner's entry, apex and
/// exit, the 100 m boards.
fn landmarks(d: &Design, t: &Track) -> Vec<f64> {
    let mut v = vec![0.0, t.length_m];
    v.extend(d.event.stops_m.iter().copied());
    for c in t.summary().corners {
        v.extend([c.start_m, c.apex_m, c.end_m]);
    }
    let mut b = 100.0;
    while b < t.length_m {
        v.push(b);
        b += 100.0;
    }
    v
}

/// `s` has at most `dr.levels` currents, no ramps, no motoring section shorter than the
/// least, and every switch point on a landmark or with none within reach.
fn assert_drivable(id: &str, d: &Design, t: &Track, s: &Strategy, dr: &Drivability) {
    let marks = landmarks(d, t);
    let mut currents: Vec<f64> = Vec::new();
    for sec in &s.sections {
        if let Section::Motor {
            start_m,
            length_m,
            current_a,
            current_end_a,
        } = *sec
        {
            assert!(current_end_a.is_none(), "{id}: a ramp");
            assert!(length_m >= dr.min_section_m - 1e-9, "{id}: {length_m} m");
            if !currents.iter().any(|c| (c - current_a).abs() < 1e-9) {
                currents.push(current_a);
            }
            for x in [start_m, start_m + length_m] {
                let nearest = marks
                    .iter()
                    .map(|m| (m - x).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 0.5 || nearest > dr.snap_m || x == 0.0,
                    "{id}: a switch at {x} m is {nearest} m from a landmark"
                );
            }
        }
    }
    assert!(currents.len() <= dr.levels, "{id}: {currents:?}");
}

#[test]
fn a_drivable_strategy_has_few_levels_switches_on_landmarks_and_meets_the_time() {
    for id in [
        "seed_urban_concept",
        "battery_prototype",
        "battery_urban_concept",
        "hydrogen_prototype",
    ] {
        let (d, t) = shipped(id);
        for dr in [
            Drivability::default(),
            Drivability {
                levels: 1,
                snap_m: 40.0,
                min_section_m: 50.0,
            },
        ] {
            let p = make_drivable(&d, &t, &d.strategy, &dr).unwrap();
            assert_drivable(id, &d, &t, &p.strategy, &dr);
            // It meets the lap's target and breaks no rule.
            let sim = Simulator::new(&d, &t).unwrap();
            assert!(p.result.feasible, "{id}: {:?}", p.result.violations);
            assert!(p.result.lap_time_s <= sim.target_time_s() + 1e-6, "{id}");
            // Its cost is what its lap says.
            assert_eq!(p.energy_j, p.result.scored_energy_j);
            let cost = 100.0 * (p.energy_j - p.free_energy_j) / p.free_energy_j;
            assert!((cost - p.drivability_cost_pct).abs() < 1e-9, "{id}");
        }
    }
}

#[test]
fn bad_drivability_settings_are_refused_in_words() {
    let (d, t) = shipped("seed_urban_concept");
    let bad = Drivability {
        levels: 0,
        ..Drivability::default()
    };
    let e = make_drivable(&d, &t, &d.strategy, &bad)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("current levels") && e.contains("from 1 to 10"),
        "{e}"
    );
    let bad = Drivability {
        snap_m: -3.0,
        ..Drivability::default()
    };
    let e = make_drivable(&d, &t, &d.strategy, &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("snap distance"), "{e}");
    assert!(!e.contains('_'), "{e}");
}

#[test]
fn every_lap_plan_of_an_attempt_is_made_drivable_and_the_attempt_holds() {
    let dr = Drivability::default();
    for id in [
        "seed_urban_concept",
        "battery_prototype",
        "battery_urban_concept",
        "hydrogen_prototype",
    ] {
        let (d, t) = shipped(id);
        let p = make_attempt_drivable(&d, &t, &dr).unwrap();
        let flying = d.event.flying_laps;
        // A flying design gets its own drivable lap 1 (from the grid, no ramps either).
        assert_eq!(
            p.first_lap_strategy.is_some(),
            flying || d.first_lap_strategy.is_some(),
            "{id}"
        );
        for s in [
            p.first_lap_strategy.as_ref(),
            Some(&p.strategy),
            p.last_lap_strategy.as_ref(),
        ]
        .into_iter()
        .flatten()
        {
            assert_drivable(id, &d, &t, s, &dr);
        }
        // The attempt it drives holds, within its target, and its cost is its energies'.
        let mut sim = Simulator::new(&d, &t).unwrap();
        let first = p.first_lap_strategy.as_ref().unwrap_or(&p.strategy);
        let a = sim.attempt(first, &p.strategy, p.last_lap_strategy.as_ref());
        assert!(a.feasible, "{id}: {:?}", a.reasons);
        // Within the later of the attempt's target and the design's own attempt time, never
        // past the attempt's limit.
        let own = sim.attempt(
            d.first_lap_strategy.as_ref().unwrap_or(&d.strategy),
            &d.strategy,
            d.last_lap_strategy.as_ref(),
        );
        let limit = own.time_limit_s;
        let allowed = sim.attempt_target_s().max(own.total_time_s.min(limit));
        assert!(
            a.total_time_s <= allowed + 1e-6,
            "{id}: {} s",
            a.total_time_s
        );
        assert!(a.total_time_s <= limit, "{id}: {} s", a.total_time_s);
        let cost = 100.0 * (p.energy_j - p.free_energy_j) / p.free_energy_j;
        assert!((cost - p.drivability_cost_pct).abs() < 1e-9, "{id}");
        assert!(
            p.drivability_cost_pct < 5.0,
            "{id}: {} %",
            p.drivability_cost_pct
        );
        if flying {
            assert!((a.energy_j - p.energy_j).abs() < 1e-6, "{id}");
        }
    }
}

#[test]
fn the_page_makes_the_plan_drivable_refuses_a_bad_field_in_words_and_undo_takes_it_back() {
    let d = mileage_studio::designs::builtin_design("battery_prototype").unwrap();
    let mut s = Studio::new(&serde_json::to_string(&d).unwrap()).unwrap();
    let before = s.design_json();
    let bad = DrivableForm {
        levels: "two".into(),
        ..DrivableForm::defaults()
    };
    let e = s.drivable_plan(&bad).unwrap_err().to_string();
    assert!(
        e.contains("number of current levels") && e.contains("“two”"),
        "{e}"
    );
    let bad = DrivableForm {
        snap_m: "600".into(),
        ..DrivableForm::defaults()
    };
    let e = s.drivable_plan(&bad).unwrap_err().to_string();
    assert!(
        e.contains("snap distance") && e.contains("0 to 500 m"),
        "{e}"
    );
    assert!(!e.contains('_'), "{e}");
    let v = s.drivable_plan(&DrivableForm::defaults()).unwrap();
    assert!(v.finding.contains("At most 2 currents"), "{}", v.finding);
    assert!(v.finding.contains("km/kWh"), "{}", v.finding);
    assert!(v.rows.iter().any(|r| r[0] == "lap 1"), "{:?}", v.rows);
    assert!(
        v.rows.iter().any(|r| r[0] == "the repeated laps"),
        "{:?}",
        v.rows
    );
    // Nothing changes until it is used; then one edit that Undo takes back.
    assert_eq!(s.design_json(), before);
    s.apply_drivable_plan(&v.strategies).unwrap();
    assert_eq!(
        s.undo_label().as_deref(),
        Some("undo: make the plan drivable")
    );
    assert_ne!(s.design_json(), before);
    assert!(s.undo());
    assert_eq!(s.design_json(), before);
    assert!(s.apply_drivable_plan("{}").is_err());
}
