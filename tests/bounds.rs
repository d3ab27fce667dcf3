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
    let floor = b.hydrogen_j * (1.0 - b.discretisation_error_pct / 100.0);
    let mut checked = 0;
    let mut best_random = f64::INFINITY;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..60 {
        let s = random_strategy(&mut rng, t.length_m);
        let lap = sim.simulate(&s, false);
        if !lap.feasible {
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
        if lap.feasible {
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

/// The λ search prices several multipliers in one backward pass; each lane's solution
/// is the one a pass of its multiplier alone gives, bit for bit (value, lap time and
/// every control), including a short chunk (its spare lanes repeat the last multiplier).
#[test]
fn multipliers_solved_together_match_each_alone() {
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        let t = flat_oval(1200, 40.0);
        let sim = Simulator::new(&d, &t).unwrap();
        let s = BoundSettings {
            speed_step_mps: 0.2,
            current_step_a: 10.0,
            ..Default::default()
        };
        let objective = bound::Objective::of(&sim, 2.0);
        let lambdas: Vec<f64> = (0..11).map(|k| 40.0 * k as f64).collect();
        let together = bound::solve_many(&sim, &s, &lambdas, &objective);
        assert_eq!(together.len(), lambdas.len());
        for (sol, &lambda) in together.iter().zip(&lambdas) {
            let alone = bound::solve_priced(&sim, &s, lambda, &objective);
            assert_eq!(sol.lambda_j_per_s, lambda);
            assert_eq!(
                sol.value_j.to_bits(),
                alone.value_j.to_bits(),
                "{cfg:?} λ={lambda}"
            );
            assert_eq!(sol.lap_time_s.to_bits(), alone.lap_time_s.to_bits());
            assert_eq!(sol.controls, alone.controls);
        }
        // The multipliers differ, and so do their laps: a larger λ never laps slower.
        assert!(together[10].lap_time_s < together[1].lap_time_s);
    }
}

/// The λ search keeps each state's step physics after its first pass and reads them on
/// every later one (at other multipliers and, for the hybrid, other store prices): a
/// cached pass gives what a pass that computes them gives, bit for bit.
#[test]
fn a_pass_on_cached_step_physics_matches_one_that_computes_them() {
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        let t = hilly_loop(900, 6.0);
        let sim = Simulator::new(&d, &t).unwrap();
        let s = BoundSettings {
            speed_step_mps: 0.2,
            current_step_a: 10.0,
            ..Default::default()
        };
        let mut cache = bound::StepCache::new();
        // The first pass fills the cache, at one multiplier and price.
        let first = bound::Objective::of(&sim, 2.0);
        bound::solve_many_cached(&sim, &s, &[100.0], &first, Some(&mut cache));
        assert!(cache.is_filled());
        // Later passes read it, at others.
        let later = bound::Objective::of(&sim, 2.6);
        let lambdas = [0.0, 60.0, 250.0];
        let cached = bound::solve_many_cached(&sim, &s, &lambdas, &later, Some(&mut cache));
        let computed = bound::solve_many(&sim, &s, &lambdas, &later);
        for (a, b) in cached.iter().zip(&computed) {
            assert_eq!(a.value_j.to_bits(), b.value_j.to_bits(), "{cfg:?}");
            assert_eq!(a.lap_time_s.to_bits(), b.lap_time_s.to_bits(), "{cfg:?}");
            assert_eq!(a.controls, b.controls, "{cfg:?}");
        }
        assert!(computed[2].lap_time_s < computed[1].lap_time_s);
    }
}

/// The DP limited to three runs, followed from the start with three, two and one run
/// allowed, gives what a DP limited to each of those gives alone, bit for bit (the GA's
/// seeds from m and m − 1 runs share one table this way).
#[test]
fn one_limited_table_serves_every_smaller_run_budget() {
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        let t = flat_oval(1200, 40.0);
        let sim = Simulator::new(&d, &t).unwrap();
        let s = |runs| BoundSettings {
            speed_step_mps: 0.2,
            current_step_a: 10.0,
            max_runs: Some(runs),
            ..Default::default()
        };
        let objective = bound::Objective::of(&sim, 2.2);
        let lambda = 150.0;
        let shared = bound::solve_run_budgets(&sim, &s(3), lambda, &objective, None, &[3, 2, 1]);
        assert_eq!(shared.len(), 3);
        for (sol, runs) in shared.iter().zip([3, 2, 1]) {
            let alone = bound::solve_priced(&sim, &s(runs), lambda, &objective);
            assert!(alone.complete, "{cfg:?} {runs} runs");
            assert_eq!(
                sol.value_j.to_bits(),
                alone.value_j.to_bits(),
                "{cfg:?} {runs} runs"
            );
            assert_eq!(sol.lap_time_s.to_bits(), alone.lap_time_s.to_bits());
            assert_eq!(sol.controls, alone.controls, "{cfg:?} {runs} runs");
        }
        // Fewer runs allowed never cost less.
        assert!(shared[2].value_j > shared[0].value_j, "{cfg:?}");
    }
}

/// Runs of engaged motoring in a lap: stretches of consecutive steps with the motor
/// engaged.
fn engaged_runs(sim: &mut Simulator, s: &Strategy) -> usize {
    let (_, steps) = sim.simulate_recorded(s);
    let mut runs = 0;
    let mut before = false;
    for r in &steps {
        if r.step.engaged && !before {
            runs += 1;
        }
        before = r.step.engaged;
    }
    runs
}

/// The bound on laps that engage the motor at most twice (docs/model.md#a-bound-per-number-of-sections):
/// at any one multiplier its value rises as the budget falls, its bound is above the
/// unlimited one, and no lap with at most two runs — random ones of two motoring sections,
/// the GA's best of two, and the limited DP's own strategy — uses less beyond its stated
/// discretisation error. On Silesia, both configurations.
#[test]
fn no_lap_with_that_many_runs_beats_the_bound_on_runs() {
    let t = silesia();
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        let mut d = design();
        d.powertrain.configuration = cfg;
        d.event.lap_time_limit_s = 193.0;
        let mut sim = Simulator::new(&d, &t).unwrap();
        let coarse = BoundSettings {
            speed_step_mps: 0.2,
            current_step_a: 10.0,
            ..Default::default()
        };
        let free = bound::solve(&mut sim, &coarse).unwrap();
        // One multiplier: fewer runs allowed, a higher value.
        let objective = bound::Objective::of(&sim, free.store_price.unwrap_or(0.0));
        let value = |runs: Option<usize>| {
            let s = BoundSettings {
                max_runs: runs,
                ..coarse
            };
            bound::solve_many(&sim, &s, &[free.lambda_j_per_s], &objective)[0].value_j
        };
        let values: Vec<f64> = [Some(1), Some(2), Some(4), None].map(value).to_vec();
        assert!(
            values.windows(2).all(|w| w[0] >= w[1]),
            "{cfg:?}: {values:?}"
        );
        assert!(
            values[0] > values[3],
            "{cfg:?}: one run costs more than many"
        );
        let limited_s = BoundSettings {
            max_runs: Some(2),
            ..coarse
        };
        let b = bound::solve_with_refinement(&mut sim, &limited_s).unwrap();
        assert!(b.exact, "{cfg:?}: {}", b.text);
        assert!(
            b.hydrogen_j >= free.hydrogen_j * (1.0 - 1e-3),
            "{cfg:?}: two runs {} J, unlimited {} J",
            b.hydrogen_j,
            free.hydrogen_j
        );
        let floor = b.hydrogen_j * (1.0 - b.discretisation_error_pct / 100.0);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let mut checked = 0;
        for _ in 0..80 {
            let mut s = random_strategy(&mut rng, t.length_m);
            // Two motoring sections and the brake.
            let brake = s.sections.pop().unwrap();
            s.sections.truncate(2);
            s.sections.push(brake);
            let lap = sim.simulate(&s, false);
            if !lap.feasible || engaged_runs(&mut sim, &s) > 2 {
                continue;
            }
            checked += 1;
            assert!(
                lap.energy_j.hydrogen >= floor,
                "{cfg:?}: a lap of two runs uses {} J, under the bound {} J",
                lap.energy_j.hydrogen,
                b.hydrogen_j
            );
        }
        let ga = GaSettings {
            sections: 3,
            population: 40,
            generations: 40,
            polish_evaluations: 300,
            ..Default::default()
        };
        let mut o = Optimizer::new(&d, &t, ga).unwrap();
        o.seed_from_bound(&free);
        o.step(usize::MAX);
        let best = o.best().expect("the GA finds a feasible strategy");
        assert_eq!(engaged_runs(&mut sim, &best.strategy), 2, "{cfg:?}");
        assert!(
            best.result.energy_j.hydrogen >= floor,
            "{cfg:?}: the GA's best of two runs uses {} J, under the bound {} J",
            best.result.energy_j.hydrogen,
            b.hydrogen_j
        );
        for own in [&b.coarse, &b.fine] {
            assert!(engaged_runs(&mut sim, &own.strategy) <= 2, "{cfg:?}");
            assert!(own.result.energy_j.hydrogen >= floor, "{cfg:?}");
        }
        eprintln!(
            "{cfg:?}: unlimited {:.0} J, two runs {:.0} J (±{:.3} %), GA {:.0} J, {checked} random laps of two runs",
            free.hydrogen_j,
            b.hydrogen_j,
            b.discretisation_error_pct,
            best.result.energy_j.hydrogen
        );
    }
}
