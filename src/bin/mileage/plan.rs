//! `mileage plan`: the driver plan of a design on a track (docs/model.md#the-driver-plan).

use crate::args::{Common, DrivableArgs, LogArgs};
use crate::io::{load_design_source, load_log};
use mileage_studio::optimize::drivable::make_attempt_drivable;
use mileage_studio::plan::recover::{default_positions, DEFAULT_OFFSETS_S};
use mileage_studio::plan::{debrief, debrief_text, plan, plan_html, plan_text, with_checkpoints};
use std::path::PathBuf;

/// Arguments of `mileage plan`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Print one JSON object (`laps`, each with its `actions`: `position_m`, `kind`,
    /// `current_a`, `current_end_a`, `landmark`, `expected_speed_kmh`, `expected_time_s`;
    /// `checkpoints`, each with its re-plans in `cases`; `drivability_cost_pct`) instead of
    /// the readable plan.
    #[arg(long)]
    json: bool,
    /// Also write the plan as a page to print (one A4 landscape sheet per lap plan) and to
    /// read on a phone mounted on the dashboard.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Ahead or behind: the checkpoints (m from the lap line, comma-separated) from which
    /// the rest of the repeated lap is re-planned for a car off the plan's time; `auto`: a
    /// quarter, half and three quarters of the way round; `none`: no table.
    #[arg(long, default_value = "auto")]
    checkpoints: String,
    /// The seconds behind the plan at each checkpoint (negative: ahead), comma-separated.
    #[arg(long, default_value = "-5,5,10", allow_hyphen_values = true)]
    behind_s: String,
    /// Plan the drivable version of the design's strategy (switch points on landmarks, a
    /// few constant currents, no section too short) and say what following it costs.
    #[arg(long)]
    drivable: bool,
    #[command(flatten)]
    drivable_args: DrivableArgs,
    /// What the driver did: a logged attempt (with the motor current) read against the
    /// plan, lap by lap (`--json`: `debrief`).
    #[arg(long, value_name = "LOG")]
    log: Option<PathBuf>,
    #[command(flatten)]
    read: LogArgs,
}

/// A comma-separated list of numbers, or the option's error in words.
fn numbers(what: &str, text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|x| {
            x.trim().parse::<f64>().map_err(|_| {
                format!(
                    "{what}: “{}” is not a number; give numbers separated by commas",
                    x.trim()
                )
            })
        })
        .collect()
}

/// Print the plan.
pub fn run(a: Args) -> Result<(), String> {
    let (mut d, t, source) = load_design_source(&a.common)?;
    let mut cost = None;
    if a.drivable {
        let dr = a.drivable_args.drivability();
        let dp = make_attempt_drivable(&d, &t, &dr).map_err(|e| e.to_string())?;
        d.strategy = dp.strategy;
        if dp.first_lap_strategy.is_some() {
            d.first_lap_strategy = dp.first_lap_strategy;
        }
        if dp.last_lap_strategy.is_some() {
            d.last_lap_strategy = dp.last_lap_strategy;
        }
        cost = Some(dp.drivability_cost_pct);
    }
    let mut p = plan(&d, &t).map_err(|e| e.to_string())?;
    p.drivability_cost_pct = cost;
    let positions = match a.checkpoints.trim() {
        "none" => Vec::new(),
        "auto" => default_positions(t.length_m),
        list => numbers("--checkpoints", list)?,
    };
    if !positions.is_empty() {
        let offsets = if a.behind_s.trim().is_empty() {
            DEFAULT_OFFSETS_S.to_vec()
        } else {
            numbers("--behind-s", &a.behind_s)?
        };
        p = with_checkpoints(p, &d, &t, &positions, &offsets).map_err(|e| e.to_string())?;
    }
    if let Some(path) = &a.log {
        let (_, m) = load_log(path, &t, &source, &a.read.read_options()?)?;
        p.debrief = Some(debrief(&d, &t, &m).map_err(|e| format!("{}: {e}", path.display()))?);
    }
    if let Some(out) = &a.out {
        std::fs::write(out, plan_html(&p))
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&p).map_err(|e| e.to_string())?
        );
    } else {
        print!("{}", plan_text(&p));
        if let Some(db) = &p.debrief {
            print!("{}", debrief_text(db));
        }
    }
    Ok(())
}
