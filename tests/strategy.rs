#![cfg(not(target_arch = "wasm32"))]
//! Editing a strategy the way the page does: adding sections without overlap, and the
//! starter strategy for a track the current one does not fit.

mod common;

use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::Simulator;

fn motors(s: &Strategy) -> Vec<(f64, f64, f64)> {
    s.sections
        .iter()
        .filter_map(|x| match *x {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                ..
            } => Some((start_m, length_m, current_a)),
            Section::Brake { .. } => None,
        })
        .collect()
}

#[test]
fn added_sections_are_clipped_to_the_free_gap_and_kept_in_order() {
    let d = common::design();
    let lap = 2204.7;
    let mut s = d.strategy.clone(); // motors 0–250, 560–895, 1485–1830; brake 2190
                                    // Inside a section: moves to its end; cut where the next one starts.
    assert!(s.add_motor_section(200.0, 1000.0, 20.0, lap, &[0.0], 5.0));
    assert_eq!(motors(&s)[1], (250.0, 310.0, 20.0));
    // In a free gap, kept whole.
    assert!(s.add_motor_section(1000.0, 60.0, 30.0, lap, &[0.0], 5.0));
    assert_eq!(motors(&s)[3], (1000.0, 60.0, 30.0));
    // Up to the brake, no further.
    assert!(s.add_motor_section(2100.0, 500.0, 10.0, lap, &[0.0], 5.0));
    assert_eq!(motors(&s).last().copied(), Some((2100.0, 90.0, 10.0)));
    // Nothing left there: refused, unchanged.
    let before = s.clone();
    assert!(!s.add_motor_section(2186.0, 50.0, 10.0, lap, &[0.0], 5.0));
    assert!(!s.add_motor_section(f64::NAN, 50.0, 10.0, lap, &[0.0], 5.0));
    assert_eq!(s, before);
    // The result is a valid strategy on the track.
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    Simulator::new(&d, &t).unwrap().check_strategy(&s).unwrap();
}

#[test]
fn starter_strategy_fits_any_lap() {
    let t = common::silesia();
    let d = common::design();
    let sim = Simulator::new(&d, &t).unwrap();
    assert!(
        sim.check_strategy(&d.strategy).is_err(),
        "the default strategy brakes past Silesia's end"
    );
    let s = Strategy::starter(t.length_m);
    sim.check_strategy(&s).unwrap();
    assert_eq!(s.sections.len(), 2);
}

#[test]
fn a_ramping_section_is_its_current_at_each_step_midpoint() {
    // A ramp from 30 A to 10 A over 200 m equals 200 one-metre sections at the currents
    // of their midpoints, bit for bit.
    let d = common::design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let step = t.step_m;
    let n = 200usize;
    let length = n as f64 * step;
    let brake = Section::Brake { start_m: 2190.0 };
    let ramp = Strategy {
        sections: vec![
            Section::Motor {
                start_m: 0.0,
                length_m: length,
                current_a: 30.0,
                current_end_a: Some(10.0),
            },
            brake,
        ],
    };
    let mut pieces: Vec<Section> = (0..n)
        .map(|j| {
            Section::motor(
                j as f64 * step,
                step,
                30.0 - 20.0 * (j as f64 + 0.5) / n as f64,
            )
        })
        .collect();
    pieces.push(brake);
    let a = sim.simulate(&ramp, false);
    let b = sim.simulate(&Strategy { sections: pieces }, false);
    assert_eq!(a.energy_j.hydrogen, b.energy_j.hydrogen);
    assert_eq!(a.lap_time_s, b.lap_time_s);
    // And it differs from the constant current at either end.
    let flat = sim.simulate(
        &Strategy {
            sections: vec![Section::motor(0.0, length, 30.0), brake],
        },
        false,
    );
    assert!(flat.energy_j.motor_input > a.energy_j.motor_input);
    // The report carries both currents.
    let r = sim.simulate(&ramp, true);
    assert_eq!(
        (r.sections[0].current_a, r.sections[0].current_end_a),
        (30.0, 10.0)
    );
}

#[test]
fn a_file_without_end_currents_reads_as_constant_and_round_trips() {
    let text = r#"[{"kind":"motor","start_m":0,"length_m":100,"current_a":20},{"kind":"brake","start_m":2190}]"#;
    let s = Strategy::from_json(text).unwrap();
    assert_eq!(s.sections[0], Section::motor(0.0, 100.0, 20.0));
    // Written back without the optional field.
    let back = serde_json::to_string(&s).unwrap();
    assert!(!back.contains("current_end_a"), "{back}");
    let ramp = r#"[{"kind":"motor","start_m":0,"length_m":100,"current_a":20,"current_end_a":5}]"#;
    let r = Strategy::from_json(ramp).unwrap();
    assert_eq!(
        Strategy::from_json(&serde_json::to_string(&r).unwrap()).unwrap(),
        r
    );
}

#[test]
fn an_end_current_out_of_range_names_the_field() {
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let sim = Simulator::new(&common::design(), &t).unwrap();
    for bad in [0.0, -3.0, f64::NAN, 1.0e4] {
        let s = Strategy {
            sections: vec![
                Section::Motor {
                    start_m: 0.0,
                    length_m: 100.0,
                    current_a: 20.0,
                    current_end_a: Some(bad),
                },
                Section::Brake { start_m: 2190.0 },
            ],
        };
        let e = sim.check_strategy(&s).unwrap_err().to_string();
        assert!(
            e.contains("section 1: end current") && e.contains("is out of range"),
            "{e}"
        );
    }
}

#[test]
fn dragging_an_edge_or_a_body_stays_between_the_neighbours() {
    use mileage_studio::strategy::Part;
    let d = common::design();
    let lap = 2204.7;
    let s = d.strategy.clone(); // motors 0–250, 560–895, 1485–1830; brake 2190
                                // Hit tests: edges first, within the tolerance, else the body.
    assert_eq!(s.hit(562.0, 5.0, lap, &[0.0]), Some((1, Part::Start)));
    assert_eq!(s.hit(893.0, 5.0, lap, &[0.0]), Some((1, Part::End)));
    assert_eq!(s.hit(700.0, 5.0, lap, &[0.0]), Some((1, Part::Body)));
    assert_eq!(s.hit(1000.0, 5.0, lap, &[0.0]), None);
    assert_eq!(s.hit(2195.0, 10.0, lap, &[0.0]), Some((3, Part::Start)));
    // The end of section 2 dragged far: stops at section 3's start.
    let t = s.dragged(1, Part::End, 895.0, 1700.0, lap, &[0.0], 5.0);
    assert_eq!(motors(&t)[1], (560.0, 925.0, 34.0));
    // Its start dragged back past section 1: stops at section 1's end.
    let t = s.dragged(1, Part::Start, 560.0, 100.0, lap, &[0.0], 5.0);
    assert_eq!(motors(&t)[1], (250.0, 645.0, 34.0));
    // Its start dragged past its own end: keeps 5 m.
    let t = s.dragged(1, Part::Start, 560.0, 2000.0, lap, &[0.0], 5.0);
    assert_eq!(motors(&t)[1], (890.0, 5.0, 34.0));
    // Moved whole by +700 m: stops so its end meets section 3; length kept.
    let t = s.dragged(1, Part::Body, 700.0, 1400.0, lap, &[0.0], 5.0);
    assert_eq!(motors(&t)[1], (1150.0, 335.0, 34.0));
    // Moved by a fraction: whole metres.
    let t = s.dragged(1, Part::Body, 700.0, 712.4, lap, &[0.0], 5.0);
    assert_eq!(motors(&t)[1], (572.0, 335.0, 34.0));
    // The brake: between section 3's end and 5 m before the stop.
    let t = s.dragged(3, Part::Start, 2190.0, 1000.0, lap, &[0.0], 5.0);
    assert_eq!(t.sections[3], Section::Brake { start_m: 1830.0 });
    let t = s.dragged(3, Part::Start, 2190.0, 2204.0, lap, &[0.0], 5.0);
    assert_eq!(t.sections[3], Section::Brake { start_m: 2199.7 });
    // Every result is a valid strategy.
    let t_ = Track::builtin(DEFAULT_TRACK).unwrap();
    let sim = Simulator::new(&d, &t_).unwrap();
    for (k, part, to) in [
        (0, Part::End, 5000.0),
        (2, Part::Body, -800.0),
        (1, Part::Start, f64::NAN),
    ] {
        let t = s.dragged(k, part, 600.0, to, lap, &[0.0], 5.0);
        sim.check_strategy(&t).unwrap();
    }
}
