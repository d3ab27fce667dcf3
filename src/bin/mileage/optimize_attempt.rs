//! `mileage optimize --attempt`: plan the whole attempt (the repeated lap, then the first lap
//! on the attempt it starts) with the GA on the command line's threads, and print the
//! attempt, its two strategies and its gap to the DP's estimate over the attempt.

use crate::io::{print_json, write};
use crate::output::print_attempt;
use mileage_studio::optimize::attempt::{plan_attempt, AttemptPlan};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::{Design, Track};
use std::path::Path;

/// Plan the attempt, then print (and write) it.
pub fn run(
    mut d: Design,
    tr: &Track,
    settings: &GaSettings,
    with_bound: bool,
    threads: usize,
    json: bool,
    out: Option<&Path>,
) -> Result<(), String> {
    let started = std::time::Instant::now();
    let mut drive = |o: &mut Optimizer| {
        let mut pool = crate::pool::Threads::new(o.evaluator(), threads);
        while !o.step_with(1, &mut pool).finished {}
    };
    let bs = BoundSettings::default();
    let plan = plan_attempt(&d, tr, settings, with_bound.then_some(&bs), &mut drive)
        .map_err(|e| e.to_string())?;
    let elapsed = started.elapsed().as_secs_f64();
    plan.apply_to(&mut d);
    if let Some(p) = out {
        write(p, &d.to_json())?;
    }
    if json {
        return print_json(&serde_json::json!({
            "seconds": elapsed,
            "threads": threads,
            "plan": plan,
            "gap_to_bound_pct": plan.gap.as_ref().map(|g| g.gap_pct),
        }));
    }
    print_plan(&plan, &d, elapsed, threads);
    Ok(())
}

fn print_plan(plan: &AttemptPlan, d: &Design, elapsed: f64, threads: usize) {
    let searches = if plan.generations.1 > 0 {
        format!(
            "{} generations for the repeated lap, {} for the first, {} for the last",
            plan.generations.0, plan.generations.1, plan.generations.2
        )
    } else {
        format!(
            "{} generations for the lap every lap drives",
            plan.generations.0
        )
    };
    println!(
        "attempt planned: {} laps simulated in {elapsed:.2} s on {threads} thread{} ({searches})",
        plan.laps_simulated,
        if threads == 1 { "" } else { "s" },
    );
    println!(
        "aimed at {:.1} s (the attempt's limit of {:.1} s less {:.1} s on each lap); the repeated lap at {:.1} s",
        plan.target_s,
        plan.attempt.time_limit_s,
        d.event.lap_time_margin_s,
        plan.repeated_lap_target_s
    );
    if let (Some(b), Some(g)) = (&plan.bound, &plan.gap) {
        let amount = bound::energy_words(
            b.energy_j,
            b.score_unit == "km/kWh",
            &d.environment.hydrogen,
        );
        println!(
            "bound: the DP estimates the least any attempt of {} laps in {:.1} s can use at about {amount} ({:.1} {} at best; its first lap {:.1} s, its repeated laps {:.1} s each, its last {:.1} s). This is an estimate on the DP's grid, not a proven bound. The plan uses {}.",
            b.laps, b.target_s, b.score, b.score_unit, b.first_lap_time_s, b.repeated_lap_time_s, b.last_lap_time_s, g.text
        );
    }
    print_attempt(&plan.attempt);
    println!("first lap");
    crate::output::print_sections(&plan.first_lap_strategy);
    println!("repeated laps");
    crate::output::print_sections(&plan.strategy);
    if let Some(last) = &plan.last_lap_strategy {
        println!("last lap");
        crate::output::print_sections(last);
    }
}
