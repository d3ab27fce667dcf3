#![cfg(not(target_arch = "wasm32"))]
//! Planning the whole attempt (docs/model.md#planning-the-attempt) and the DP's estimate over
//! it (docs/model.md#a-bound-on-the-attempt): the attempt summarised for the GA adds up to
//! the attempt the rules run, a plan meets the attempt's target and is valid, no planned
//! attempt goes below the estimate, the estimate's own split adds up to the target, and
//! laps from a stop are the lap's estimate times the laps.

mod common;

use common::{shipped, small_ga};
use mileage_studio::optimize::attempt::{plan_attempt, run_here};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::sim::Violation;
use mileage_studio::Simulator;

#[test]
fn the_attempt_summarised_for_the_search_adds_up_to_the_attempt() {
    let (d, t) = shipped("battery_prototype");
    let mut sim = Simulator::new(&d, &t).unwrap();
    let first = d.first_lap_strategy.clone().unwrap();
    let a = sim.attempt(&first, &d.strategy, None);
    for limit in [a.total_time_s - 10.0, a.total_time_s + 10.0] {
        let r = sim.attempt_as_lap((&first, &d.strategy, None), limit, 1, false);
        assert!((r.scored_energy_j - a.energy_j).abs() < 1e-6);
        assert!((r.lap_time_s - a.total_time_s).abs() < 1e-9);
        assert!((r.distance_m - a.distance_m).abs() < 1e-9);
        let late = r
            .violations
            .iter()
            .any(|v| matches!(v, Violation::LapTime { .. }));
        assert_eq!(late, limit < a.total_time_s, "limit {limit}");
        assert_eq!(r.feasible, !late);
    }
    // The last lap shown: its own lap-line speeds, the attempt's totals.
    let r = sim.attempt_as_lap((&first, &d.strategy, None), 1e9, 11, false);
    assert!((r.lap_end_kmh - a.laps[10].end_kmh).abs() < 1e-9);
    assert!((r.scored_energy_j - a.energy_j).abs() < 1e-6);
}

#[test]
fn a_planned_flying_attempt_meets_its_target_and_stays_above_the_estimate() {
    for id in ["battery_prototype", "hydrogen_prototype"] {
        let (d, t) = shipped(id);
        let plan = plan_attempt(
            &d,
            &t,
            &small_ga(),
            Some(&BoundSettings::default()),
            &mut run_here,
        )
        .unwrap();
        let a = &plan.attempt;
        assert!(a.feasible, "{id}: {:?}", a.reasons);
        assert_eq!(a.laps.len(), d.event.laps as usize);
        assert!(a.total_time_s <= plan.target_s + 1e-6, "{id}");
        assert!(plan.last_lap_strategy.is_some(), "{id}");
        let b = plan.bound.as_ref().unwrap();
        assert!(b.flying);
        // The estimate's own attempt meets the target: its split adds up.
        let split =
            b.first_lap_time_s + f64::from(b.laps - 2) * b.repeated_lap_time_s + b.last_lap_time_s;
        assert!(split <= b.target_s + 1e-6, "{id}: {split}");
        // No planned attempt goes below the estimate; a small search ends within a few
        // per cent of it.
        let g = plan.gap.as_ref().unwrap().gap_pct;
        assert!(
            b.energy_j <= a.energy_j,
            "{id}: {} > {}",
            b.energy_j,
            a.energy_j
        );
        assert!(g < 4.0, "{id}: {g} %");
        // The last lap's speed over the finish is worth nothing: the plan lets it fall.
        let laps = &a.laps;
        assert!(
            laps[laps.len() - 1].end_kmh < laps[laps.len() - 2].end_kmh,
            "{id}"
        );
        // Written into a design, the plan runs as the same attempt.
        let mut planned = d.clone();
        plan.apply_to(&mut planned);
        let mut sim = Simulator::new(&planned, &t).unwrap();
        let again = sim.attempt(
            planned.first_lap_strategy.as_ref().unwrap(),
            &planned.strategy,
            planned.last_lap_strategy.as_ref(),
        );
        assert_eq!(again.energy_j.to_bits(), a.energy_j.to_bits(), "{id}");
        // The driver plan gives the last lap its own sheet, as the attempt drives it.
        let dp = mileage_studio::plan::plan(&planned, &t).unwrap();
        assert_eq!(dp.laps.len(), 3, "{id}");
        let sheet = &dp.laps[2];
        assert!(sheet.lap.contains("the last"), "{id}: {}", sheet.lap);
        let lap_n = &a.laps[a.laps.len() - 1];
        assert!((sheet.lap_time_s - lap_n.time_s).abs() < 1e-9, "{id}");
        assert!((sheet.start_kmh - lap_n.start_kmh).abs() < 1e-9, "{id}");
    }
}

#[test]
fn laps_from_a_stop_are_the_laps_estimate_at_the_mean_lap_time() {
    let (d, t) = shipped("battery_urban_concept");
    assert!(!d.event.flying_laps);
    let sim = Simulator::new(&d, &t).unwrap();
    let s = BoundSettings::default();
    let ab = bound::solve_attempt(&sim, &s).unwrap();
    let n = f64::from(d.event.laps);
    let mut lap = d.clone();
    lap.event.lap_time_limit_s = sim.attempt_target_s() / n + d.event.lap_time_margin_s;
    let b = bound::solve(&mut Simulator::new(&lap, &t).unwrap(), &s).unwrap();
    assert!((ab.energy_j - n * b.energy_j).abs() < 1e-6 * ab.energy_j);
    let plan = plan_attempt(&d, &t, &small_ga(), Some(&s), &mut run_here).unwrap();
    assert_eq!(plan.first_lap_strategy, plan.strategy);
    assert!(plan.last_lap_strategy.is_none());
    assert!(plan.attempt.feasible, "{:?}", plan.attempt.reasons);
    assert!(ab.energy_j <= plan.attempt.energy_j);
}
