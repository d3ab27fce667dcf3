//! `mileage simulate`: one lap of a design, printed as the readable summary or as the
//! core's `LapResult` in JSON, with the per-node trace as CSV on request.

use crate::args::Common;
use crate::io::{load_design, print_json, read, write};
use crate::output::print_summary;
use mileage_studio::sim::Simulator;
use mileage_studio::strategy::Strategy;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Strategy file (a JSON list of sections); overrides the design's strategy.
    #[arg(long)]
    strategy: Option<PathBuf>,
    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    json: bool,
    /// Write the per-node trace as CSV to this file.
    #[arg(long)]
    trace: Option<PathBuf>,
}

/// Simulate the lap and print it.
pub fn run(a: Args) -> Result<(), String> {
    let (d, tr) = load_design(&a.common)?;
    let strat = match &a.strategy {
        Some(p) => {
            Strategy::from_json(&read(p)?).map_err(|e| format!("{}: strategy: {e}", p.display()))?
        }
        None => d.strategy.clone(),
    };
    let mut sim = Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
    sim.check_strategy(&strat)
        .map_err(|e| format!("strategy: {e}"))?;
    let r = sim.simulate(&strat, true);
    if let Some(p) = &a.trace {
        let csv = r.trace.as_ref().map(|t| t.to_csv()).unwrap_or_default();
        write(p, &csv)?;
    }
    if a.json {
        print_json(&r)
    } else {
        print_summary(&d, &tr, &r);
        Ok(())
    }
}
