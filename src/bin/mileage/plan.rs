//! `mileage plan`: the driver plan of a design on a track (docs/model.md#the-driver-plan).

use crate::args::Common;
use crate::io::load_design;
use mileage_studio::plan::{plan, plan_html, plan_text};
use std::path::PathBuf;

/// Arguments of `mileage plan`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Print one JSON object (`laps`, each with its `actions`: `position_m`, `kind`,
    /// `current_a`, `current_end_a`, `landmark`, `expected_speed_kmh`, `expected_time_s`)
    /// instead of the readable plan.
    #[arg(long)]
    json: bool,
    /// Also write the plan as a page to print (one A4 landscape sheet per lap plan) and to
    /// read on a phone mounted on the dashboard.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Print the plan.
pub fn run(a: Args) -> Result<(), String> {
    let (d, t) = load_design(&a.common)?;
    let p = plan(&d, &t).map_err(|e| e.to_string())?;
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
    }
    Ok(())
}
