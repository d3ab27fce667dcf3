#![cfg(not(target_arch = "wasm32"))]
//! A plan a person can follow (docs/model.md#a-plan-a-person-can-follow): the drivable
//! version of a strategy has at most the levels asked, no ramps and no section shorter than
//! the least, every switch point on a landmark or with none within reach, meets the lap's
//! target and breaks no rule, and says what it costs; bad settings are refused in words.

use mileage_studio::designs::builtin_design;
use mileage_studio::optimize::drivable::{make_drivable, Drivability};
use mileage_studio::{Design, Section, Simulator, Track};

fn shipped(id: &str) -> (Design, Track) {
    let d = builtin_design(id).unwrap();
    let t = Track::builtin(&d.track).unwrap();
    (d, t)
}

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
            let mut currents: Vec<f64> = Vec::new();
            let marks = landmarks(&d, &t);
            for s in &p.strategy.sections {
                if let Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } = *s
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
