#![cfg(not(target_arch = "wasm32"))]
//! Bounds that hold (docs/model.md#bounds-that-hold): no strategy the simulator accepts —
//! the GA's best or random feasible ones — uses less hydrogen than the DP bound beyond
//! its stated discretisation error, on the default lap, Silesia and two tracks generated
//! here (a flat oval and a hilly loop), for both configurations.

mod common;

use common::{design, flat_oval, hilly_loop, silesia};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::powertrain::Configuration;
use mileage_studio::{Design, Section, Simulator, Strategy, Track};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// A random strategy of motoring sections (some ramping) and the final brake.
fn random_strategy(rng: &mut Xoshiro256PlusPlus, lap_m: f64) -> Strategy {
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let k = 2 + (u() * 4.0) as usize;
    let mut sections = vec![Section::motor(0.0, 120.0 + 200.0 * u(), 20.0 + 30.0 * u())];
    let mut x = sections[0].start_m() + 300.0;
    for _ in 1..k {
        let start = x + 150.0 * u();
        let len = 50.0 + 250.0 * u();
        if start + len > lap_m - 60.0 {
            break;
        }
        sections.push(Section::Motor {
            start_m: start,
            length_m: len,
            current_a: 5.0 + 45.0 * u(),
            current_end_a: Some(5.0 + 45.0 * u()),
        });
        x = start + len + 40.0;
    }
    sections.push(Section::Brake {
        start_m: lap_m - 25.0,
    });
    Strategy { sections }
}

fn check(name: &str, mut d: Design, t: &Track, limit_s: f64) {
    d.event.lap_time_limit_s = limit_s;
    let mut sim = Simulator::new(&d, t).unwrap();
    let coarse = BoundSettings {
        speed_step_mps: 0.2,
        current_step_a: 10.0,
        ..Default::default()
    };
    let b = bound::solve_with_refinement(&mut sim, &coarse).unwrap();
    assert!(b.exact, "{name}: {}", b.text);
    // The bound is solved for the target (the limit less the margin the optimiser keeps):
    // it holds for the laps that keep the margin.
    let target = sim.target_time_s();
    let floor = b.hydrogen_j * (1.0 - b.discretisation_error_pct / 100.0);
    let mut checked = 0;
    let mut best_random = f64::INFINITY;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..60 {
        let s = random_strategy(&mut rng, t.length_m);
        let lap = sim.simulate(&s, false);
        if !(lap.feasible && lap.lap_time_s <= target) {
            continue;
        }
        checked += 1;
        best_random = best_random.min(lap.energy_j.hydrogen);
        assert!(
            lap.energy_j.hydrogen >= floor,
            "{name}: a random strategy uses {} J, under the bound {} J (−{:.3} % allowed)",
            lap.energy_j.hydrogen,
            b.hydrogen_j,
            b.discretisation_error_pct
        );
    }
    // Neighbours of the GA's best (found below) are the strongest challengers: feasible and
    // close to the optimum.
    let ga = GaSettings {
        population: 40,
        generations: 40,
        polish_evaluations: 300,
        ..Default::default()
    };
    let mut o = Optimizer::new(&d, t, ga).unwrap();
    o.step(usize::MAX);
    let best = o.best().expect("the GA finds a feasible strategy").result;
    assert!(best.feasible);
    assert!(
        best.energy_j.hydrogen >= floor,
        "{name}: the GA's best uses {} J, under the bound {} J",
        best.energy_j.hydrogen,
        b.hydrogen_j
    );
    let mut near = 0;
    for _ in 0..40 {
        let mut s = best
            .sections
            .iter()
            .map(|r| (r.kind, r.start_m, r.end_m, r.current_a, r.current_end_a))
            .collect::<Vec<_>>();
        for sec in s.iter_mut() {
            let f = 0.9 + 0.3 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64);
            let shift = 30.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 15.0;
            if sec.0 == "motor" {
                sec.1 = (sec.1 + shift).max(0.0);
                sec.3 *= f;
                sec.4 *= f;
            }
        }
        let strategy = Strategy {
            sections: s
                .iter()
                .map(|&(kind, start, end, a, b)| {
                    if kind == "motor" {
                        Section::Motor {
                            start_m: start,
                            length_m: (end - start).max(1.0),
                            current_a: a,
                            current_end_a: Some(b),
                        }
                    } else {
                        Section::Brake { start_m: start }
                    }
                })
                .collect(),
        };
        let lap = sim.simulate(&strategy, false);
        if lap.feasible && lap.lap_time_s <= target {
            near += 1;
            assert!(
                lap.energy_j.hydrogen >= floor,
                "{name}: a neighbour of the GA's best uses {} J, under the bound {} J",
                lap.energy_j.hydrogen,
                b.hydrogen_j
            );
        }
    }
    assert!(
        checked + near >= 10,
        "{name}: only {checked} random and {near} near strategies were feasible"
    );
    // The DP's own strategy, re-simulated, is a strategy too.
    assert!(
        b.fine.result.energy_j.hydrogen >= floor,
        "{name}: {:?}",
        b.fine.result.energy_j
    );
    eprintln!(
        "{name}: bound {:.0} J (±{:.3} %), DP strategy {:.0} J, GA {:.0} J, best of {checked} random {:.0} J, {near} feasible neighbours of the GA's best",
        b.hydrogen_j,
        b.discretisation_error_pct,
        b.fine.result.energy_j.hydrogen,
        best.energy_j.hydrogen,
        best_random
    );
}

fn both(name: &str, t: &Track, limit_s: f64) {
    for c in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = c;
        check(&format!("{name}, {c:?}"), d, t, limit_s);
    }
}

#[test]
fn no_strategy_beats_the_bound_on_the_default_lap() {
    let d = design();
    both(
        "default lap",
        &Track::builtin(&d.track).unwrap(),
        d.event.lap_time_limit_s,
    );
}

#[test]
fn no_strategy_beats_the_bound_on_silesia() {
    // 193 s: the default event's 24.6 km/h average on Silesia's 1319.6 m.
    both("Silesia", &silesia(), 193.0);
}

#[test]
fn no_strategy_beats_the_bound_on_a_flat_oval() {
    both("flat oval", &flat_oval(1200, 40.0), 1200.0 / (24.0 / 3.6));
}

#[test]
fn no_strategy_beats_the_bound_on_a_hilly_loop() {
    both("hilly loop", &hilly_loop(1500, 6.0), 1500.0 / (22.0 / 3.6));
}

/// A search that beats the estimate gets it refined (`bound::refine_if_beaten`): the
/// battery Prototype on the default lap at 300 s, whose first grid is too coarse for it
/// (its GA's best of five sections used 1.41 % less than the first estimate). The refined
/// figure is the finer grid's, below the first; a result above the estimate leaves it as
/// it was; the words say what happened.
#[test]
fn an_estimate_a_search_beats_is_solved_again_on_a_finer_grid() {
    let (mut d, _) = common::shipped("battery_prototype");
    d.event.lap_time_limit_s = 300.0;
    let t = Track::builtin("synthetic-london-2016").unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
    assert!(b.exact && b.refined_from_j.is_none());
    let first = b.energy_j;
    let kept = bound::refine_if_beaten(&mut sim, b.clone(), first * 1.001);
    assert_eq!(kept, b, "a result above the estimate leaves it as it was");
    let fine = bound::refine_if_beaten(&mut sim, b, first * 0.99);
    assert_eq!(fine.refined_from_j, Some(first));
    assert!(
        fine.energy_j < first,
        "{} J against {first} J",
        fine.energy_j
    );
    // Half the steps the DP used: the speed's, and the current's of this 6 A motor (its
    // first grid steps a tenth of the peak current, 0.6 A, not the settings' 5 A).
    assert_eq!(fine.settings.speed_step_mps, 0.05);
    assert!(
        (fine.settings.current_step_a - 0.3).abs() < 1e-12,
        "{}",
        fine.settings.current_step_a
    );
    let words = bound::refined_text(&fine, &d.environment.hydrogen);
    assert!(
        words.contains("half its speed and current steps"),
        "{words}"
    );
    eprintln!("first {first:.1} J, refined {:.1} J", fine.energy_j);
}
