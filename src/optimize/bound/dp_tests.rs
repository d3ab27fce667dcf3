//! The DP kernel's tests: several multipliers in one pass match each alone, one table limited
//! in runs serves every smaller budget, and no lap with that many runs beats the bound on
//! runs.
use super::dp::{solve_many, solve_priced, solve_run_budgets};
use super::fixtures::{design, engaged_runs, flat_oval, random_strategy, silesia};
use super::objective::Objective;
use super::{solve, solve_with_refinement, BoundSettings};
use crate::optimize::{GaSettings, Optimizer};
use crate::powertrain::Configuration;
use crate::Simulator;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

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
        let objective = Objective::of(&sim, 2.0);
        let lambdas: Vec<f64> = (0..11).map(|k| 40.0 * k as f64).collect();
        let together = solve_many(&sim, &s, &lambdas, &objective);
        assert_eq!(together.len(), lambdas.len());
        for (sol, &lambda) in together.iter().zip(&lambdas) {
            let alone = solve_priced(&sim, &s, lambda, &objective);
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
        let objective = Objective::of(&sim, 2.2);
        let lambda = 150.0;
        let shared = solve_run_budgets(&sim, &s(3), lambda, &objective, None, &[3, 2, 1]);
        assert_eq!(shared.len(), 3);
        for (sol, runs) in shared.iter().zip([3, 2, 1]) {
            let alone = solve_priced(&sim, &s(runs), lambda, &objective);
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
        let free = solve(&mut sim, &coarse).unwrap();
        // One multiplier: fewer runs allowed, a higher value.
        let objective = Objective::of(&sim, free.store_price.unwrap_or(0.0));
        let value = |runs: Option<usize>| {
            let s = BoundSettings {
                max_runs: runs,
                ..coarse
            };
            solve_many(&sim, &s, &[free.lambda_j_per_s], &objective)[0].value_j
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
        let b = solve_with_refinement(&mut sim, &limited_s).unwrap();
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

/// A flying lap's pass also solves lap 1 of the attempt on the same table: from rest, its
/// value is never below the flying lap's (the flying lap may start at any speed, rest among
/// them, charged nothing there), it reaches the lap line, and a lap from a stop has none.
#[test]
fn a_flying_pass_also_solves_the_first_lap_from_rest() {
    let mut d = crate::designs::builtin_design("battery_prototype").expect("shipped");
    d.event.flying_laps = true;
    let sim = Simulator::new(&d, &silesia()).unwrap();
    let s = BoundSettings {
        speed_step_mps: 0.25,
        current_step_a: 0.5,
        kinetic_credit_j_per_j: Some(1.5),
        ..BoundSettings::default()
    };
    let objective = Objective::of(&sim, 1.0);
    for sol in solve_many(&sim, &s, &[40.0, 80.0], &objective) {
        let rest = sol
            .from_rest
            .as_deref()
            .expect("flying laps solve from rest too");
        assert_eq!(rest.start_mps, 0.0);
        assert!(rest.complete && sol.complete);
        assert!(
            rest.value_j >= sol.value_j,
            "{} < {}",
            rest.value_j,
            sol.value_j
        );
        assert!(rest.lap_time_s > sol.lap_time_s);
    }
    d.event.flying_laps = false;
    let sim = Simulator::new(&d, &silesia()).unwrap();
    let sol = solve_priced(&sim, &s, 40.0, &objective);
    assert!(sol.from_rest.is_none());
}
