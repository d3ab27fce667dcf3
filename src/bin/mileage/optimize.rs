//! `mileage optimize`: the GA over the design's strategy (and optionally gear ratio and
//! motor) with a progress bar; Ctrl-C stops it between generations and keeps the best so
//! far. Prints the best, its lap and its gap to the DP bound; `--out` writes the design
//! with the best applied (`Best::apply_to`).

use crate::args::{Common, DrivableArgs, GaArgs};
use crate::io::{load_design, print_json, write};
use crate::output::print_summary;
use mileage_studio::motor;
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::drivable::{make_drivable, DrivablePlan};
use mileage_studio::optimize::{GearGene, Optimizer};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    ga: GaArgs,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the design with the best strategy (and gear/motor) to this file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also search the overall gear ratio in 3:1…16:1.
    #[arg(long)]
    search_gear: bool,
    /// Also search the motor among the whole catalogue.
    #[arg(long)]
    search_motor: bool,
    /// Skip the DP bound (and the gap to it).
    #[arg(long)]
    no_bound: bool,
    /// Threads simulating each generation (default: all cores); the result is the same
    /// for any count.
    #[arg(long)]
    threads: Option<usize>,
    /// Plan the whole attempt: the repeated lap under its share of the attempt's time,
    /// then the first lap from rest judged on the whole attempt it starts (the design's
    /// gear and motor kept); `--out` writes both strategies.
    #[arg(long, conflicts_with_all = ["search_gear", "search_motor"])]
    attempt: bool,
    /// Also make the best drivable: switch points on landmarks, a few constant currents,
    /// no section too short, its currents scaled to meet the time again; prints what that
    /// costs, and `--out` writes the drivable strategy.
    #[arg(long, conflicts_with = "attempt")]
    drivable: bool,
    #[command(flatten)]
    drivable_args: DrivableArgs,
}

/// The gear-ratio gene `--search-gear` searches: 3:1 to 16:1 in steps of 0.05.
const SEARCHED_GEAR: GearGene = GearGene {
    min: 3.0,
    max: 16.0,
    step: 0.05,
};

/// Optimise, then print (and write) the best.
pub fn run(a: Args) -> Result<(), String> {
    let (mut d, tr) = load_design(&a.common)?;
    let mut settings = a.ga.settings();
    if a.search_gear {
        settings.gear_ratio = Some(SEARCHED_GEAR);
    }
    if a.search_motor {
        settings.motors = motor::catalogue().into_iter().map(|m| m.id).collect();
    }
    if a.attempt {
        return crate::optimize_attempt::run(
            d,
            &tr,
            &settings,
            !a.no_bound,
            crate::pool::thread_count(a.threads),
            a.json,
            a.out.as_deref(),
        );
    }
    let total = settings.generations;
    let population = settings.population;
    let searches_powertrain = settings.gear_ratio.is_some() || !settings.motors.is_empty();
    let mut o = Optimizer::new(&d, &tr, settings).map_err(|e| e.to_string())?;
    // The DP bound first: its policy, projected onto the sections, seeds the GA, and the
    // gap is measured against it (again on the best's powertrain if that was searched).
    let design_bound = if a.no_bound {
        None
    } else {
        let mut sim = mileage_studio::Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
        let (b, mut physics) = bound::solve_keeping_physics(&mut sim, &BoundSettings::default())
            .map_err(|e| e.to_string())?;
        o.seed_from_bound_with(&b, Some(&mut physics));
        Some(b)
    };
    let stop = Arc::new(AtomicBool::new(false));
    let s2 = stop.clone();
    // A second Ctrl-C ends at once; if the handler cannot be installed, Ctrl-C simply ends
    // the process as usual.
    let _ = ctrlc::set_handler(move || {
        if s2.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} generations  {msg}")
            .map_err(|e| e.to_string())?,
    );
    let threads = crate::pool::thread_count(a.threads);
    let mut pool = crate::pool::Threads::new(o.evaluator(), threads);
    let started = std::time::Instant::now();
    let mut last = o.progress();
    while !last.finished && !stop.load(Ordering::SeqCst) {
        last = o.step_with(1, &mut pool);
        bar.set_position(last.generation as u64);
        // How many of the generation's strategies finish within the rules (and the margin).
        let within = format!(
            "{} of {population} strategies within the rules",
            (last.feasible_share * population as f64).round()
        );
        bar.set_message(match last.best_score {
            Some(k) => format!("best {k:.1} {}; {within}", last.score_unit),
            None => format!("no strategy within the rules yet; {within}"),
        });
    }
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let stopped_early = !last.finished;
    let Some(best) = o.best() else {
        return Err(format!(
            "no feasible strategy found in {} generations ({} laps); try more generations or sections",
            last.generation, last.evaluations
        ));
    };
    let bound = match design_bound {
        Some(_) if searches_powertrain => {
            let mut sim = best.simulator(&d, &tr).map_err(|e| e.to_string())?;
            Some(bound::solve(&mut sim, &BoundSettings::default()).map_err(|e| e.to_string())?)
        }
        other => other,
    };
    // A best below the estimate says the grid was too coarse here: refine it.
    let bound = match bound {
        Some(b) if b.exact && best.result.scored_energy_j < b.energy_j => {
            let mut sim = best.simulator(&d, &tr).map_err(|e| e.to_string())?;
            Some(bound::refine_if_beaten(
                &mut sim,
                b,
                best.result.scored_energy_j,
            ))
        }
        other => other,
    };
    let gap = bound
        .as_ref()
        .map(|b| bound::gap(best.result.scored_energy_j, b.energy_j, b.approximate));
    best.apply_to(&mut d);
    let drivable = if a.drivable {
        let dr = a.drivable_args.drivability();
        Some(make_drivable(&d, &tr, &best.strategy, &dr).map_err(|e| e.to_string())?)
    } else {
        None
    };
    if let Some(p) = &a.out {
        let mut out = d.clone();
        if let Some(dp) = &drivable {
            out.strategy = dp.strategy.clone();
        }
        write(p, &out.to_json())?;
    }
    if a.json {
        return print_json(&serde_json::json!({
            "generations": last.generation,
            "evaluations": last.evaluations,
            "seconds": elapsed,
            "threads": threads,
            "stopped_early": stopped_early,
            "converged_at_generation": last.converged_at,
            "strategy": best.strategy,
            "gear_ratio": best.gear_ratio,
            "motor": best.motor,
            "result": best.result,
            "bound": bound.as_ref().map(|b| serde_json::json!({
                "energy_j": b.energy_j,
                "score": b.score,
                "score_unit": b.score_unit,
                "estimate": true,
                "hydrogen_j": b.hydrogen_j,
                "km_per_m3": b.km_per_m3,
                "exact": b.exact,
                "approximate": b.approximate,
                "objective": b.objective,
                "dp_strategy_km_per_m3": b.result.km_per_m3,
                "lap_time_s": b.result.lap_time_s,
                "speed_step_mps": b.settings.speed_step_mps,
                "current_step_a": b.settings.current_step_a,
                "refined_from_j": b.refined_from_j,
                "floor": b.floor,
            })),
            "gap_to_bound_pct": gap.as_ref().map(|g| g.gap_pct),
            "gap_to_bound": gap.as_ref().map(|g| g.text.clone()),
            "drivable": drivable,
            "drivability_cost_pct": drivable.as_ref().map(|p| p.drivability_cost_pct),
        }));
    }
    println!(
        "{} generations, {} laps in {elapsed:.2} s on {threads} thread{}{}",
        last.generation,
        last.evaluations,
        if threads == 1 { "" } else { "s" },
        match (stopped_early, last.converged_at) {
            (true, _) => " (stopped early: best so far)".to_string(),
            (false, Some(_)) => format!(
                " (converged: no gain in the last {} generations)",
                o.settings().stall_generations
            ),
            (false, None) => String::new(),
        }
    );
    println!("best: gear {:.2}:1, motor {}", best.gear_ratio, best.motor);
    if let (Some(b), Some(g)) = (&bound, &gap) {
        let amount = bound::energy_words(
            b.energy_j,
            b.score_unit == "km/kWh",
            &d.environment.hydrogen,
        );
        println!(
            "bound: {}{} The GA's best uses {}. {}",
            bound::bound_text(&amount, b.score, b.score_unit, b.exact, None),
            bound::refined_text(b, &d.environment.hydrogen),
            g.text,
            bound::floor_text(&b.floor, &d.environment.hydrogen)
        );
    }
    print_summary(&d, &tr, &best.result);
    if let Some(p) = &drivable {
        print_drivable(p, a.drivable_args.drivable_levels);
    }
    Ok(())
}

/// The drivable version: its cost, where its switch points went, its sections.
fn print_drivable(p: &DrivablePlan, levels: usize) {
    println!(
        "drivable (at most {levels} currents, switch points on landmarks): {:.1} {} in {:.1} s, {:+.2} % energy against the free best (currents scaled by {:.3} to meet the time)",
        p.result.score,
        p.result.score_unit,
        p.result.lap_time_s,
        p.drivability_cost_pct,
        p.current_scale
    );
    for s in &p.snapped {
        println!("  moved {s}");
    }
    crate::output::print_sections(&p.strategy);
}
