//! `mileage bound`: the DP bound on the least hydrogen any strategy could reach, solved
//! on the given grid and on one twice as fine to state its discretisation error.

use crate::args::Common;
use crate::io::{load_design, print_json};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::sim::Simulator;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Speed grid step, m/s.
    #[arg(long, default_value_t = 0.1)]
    speed_step: f64,
    /// Current step, A.
    #[arg(long, default_value_t = 5.0)]
    current_step: f64,
    /// Bound only laps that engage the motor at most this many times (a strategy of
    /// that many motoring sections); without it, every lap.
    #[arg(long)]
    runs: Option<usize>,
}

/// Solve the bound on both grids and print them.
pub fn run(a: Args) -> Result<(), String> {
    let (d, tr) = load_design(&a.common)?;
    let mut sim = Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
    let s = BoundSettings {
        speed_step_mps: a.speed_step,
        current_step_a: a.current_step,
        max_runs: a.runs,
        ..Default::default()
    };
    let r = bound::solve_with_refinement(&mut sim, &s).map_err(|e| e.to_string())?;
    if a.json {
        return print_json(&r);
    }
    for (name, b) in [("grid", &r.coarse), ("grid ÷ 2", &r.fine)] {
        println!(
            "{name:<9} dv {:.3} m/s, dI {:.2} A: {:.0} J {}{} → {:.1} {}, lap {:.1} s, λ {:.1} J/s, {} sections",
            b.settings.speed_step_mps,
            bound::current_step_used(&sim, &b.settings),
            b.energy_j,
            if sim.scored_at_joulemeter() { "at the joulemeter" } else { "hydrogen" },
            if b.exact { "" } else { " (not exact: regeneration or mid-lap stops)" },
            b.score,
            b.score_unit,
            b.result.lap_time_s,
            b.lambda_j_per_s,
            b.strategy.sections.len()
        );
    }
    println!(
        "discretisation error (change on the finer grid): {:.3} %",
        r.discretisation_error_pct
    );
    let f = &r.coarse.floor;
    println!(
        "proven floor: {:.0} J → {:.1} {} (wheel {:.0} J: rolling and grade {:.0} J, aero {:.0} J; copper {:.0} J; motor {:.0} J; source efficiency {:.3})",
        f.energy_j, f.score, f.score_unit, f.wheel_j, f.rolling_grade_j, f.aero_j, f.copper_j, f.motor_j, f.source_efficiency
    );
    println!("{}", r.text);
    Ok(())
}
