//! `mileage simulate`: one lap of a design, printed as the readable summary or as the
//! core's `LapResult` in JSON, with the per-node trace as CSV on request; with `--log`,
//! a logged lap is matched onto the track and compared with the simulated one, and its
//! speed (and any logged current, power or consumption) is added to the trace.

use crate::args::{Common, LogArgs};
use crate::io::{load_design_source, load_log, print_json, read, write};
use crate::output::{print_attempt, print_summary};
use mileage_studio::log::{difference_text, speed_difference, SpeedDifference};
use mileage_studio::log::{Log, MatchedLog, Overlay, OverlayOptions};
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
    /// A logged lap (CSV, GPX or RaceChrono) on the same track: compared with the
    /// simulated lap (JSON key `log_comparison`), and with `--trace` its lap resampled onto
    /// the trace's positions as extra columns `logged_speed_kmh`, `logged_time_s` and, when
    /// logged, `logged_current_a`, `logged_power_w`, `logged_consumption[_unit]`. A cell the
    /// log does not cover (before its first sample, after its last, across a gap over 40 m)
    /// is left empty.
    #[arg(long)]
    log: Option<PathBuf>,
    /// Run the whole attempt as the rules run it: lap 1 from rest on the grid, then the
    /// event's other laps (flying, or from a stop at the line), each from where the one
    /// before ended, under the attempt's time limit (JSON key `attempt`).
    #[arg(long)]
    attempt: bool,
    /// With `--attempt`: the first lap's own strategy file (else the design's first-lap
    /// strategy, else the same strategy as the other laps).
    #[arg(long, requires = "attempt")]
    first_lap: Option<PathBuf>,
    /// What the log file does not say.
    #[command(flatten)]
    read: LogArgs,
}

/// Simulate the lap and print it.
pub fn run(a: Args) -> Result<(), String> {
    let (d, tr, source) = load_design_source(&a.common)?;
    let strat = match &a.strategy {
        Some(p) => {
            Strategy::from_json(&read(p)?).map_err(|e| format!("{}: strategy: {e}", p.display()))?
        }
        None => d.strategy.clone(),
    };
    let logged = match &a.log {
        Some(p) => Some(load_log(p, &tr, &source, &a.read.read_options()?)?),
        None => None,
    };
    let mut sim = Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
    sim.check_strategy(&strat)
        .map_err(|e| format!("strategy: {e}"))?;
    let r = sim.simulate(&strat, true);
    let attempt = if a.attempt {
        let first = match &a.first_lap {
            Some(p) => Strategy::from_json(&read(p)?)
                .map_err(|e| format!("{}: first-lap strategy: {e}", p.display()))?,
            None => d
                .first_lap_strategy
                .clone()
                .unwrap_or_else(|| strat.clone()),
        };
        sim.check_strategy(&first)
            .map_err(|e| format!("first-lap strategy: {e}"))?;
        Some(sim.attempt(&first, &strat, d.last_lap_strategy.as_ref()))
    } else {
        None
    };
    let overlay = match (&logged, &r.trace) {
        (Some((log, m)), Some(t)) => overlay_of(log, m, t)?,
        _ => None,
    };
    let comparison: Option<SpeedDifference> = match (&overlay, &r.trace) {
        (Some((o, _)), Some(t)) => match (t.column("position_m"), t.column("speed_kmh")) {
            (Some(x), Some(v)) => speed_difference(o.lap, x, v, &o.speed_kmh),
            _ => None,
        },
        _ => None,
    };
    if let Some(p) = &a.trace {
        let csv = r.trace.as_ref().map(|t| t.to_csv()).unwrap_or_default();
        let csv = match &overlay {
            Some((o, consumption)) => with_logged_columns(&csv, o, consumption),
            None => csv,
        };
        write(p, &csv)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&r).map_err(|e| e.to_string())?;
        if let (Some(at), Some(o)) = (&attempt, v.as_object_mut()) {
            o.insert(
                "attempt".into(),
                serde_json::to_value(at).map_err(|e| e.to_string())?,
            );
        }
        if a.log.is_some() {
            if let Some(o) = v.as_object_mut() {
                o.insert(
                    "log_comparison".into(),
                    serde_json::to_value(&comparison).map_err(|e| e.to_string())?,
                );
            }
        }
        print_json(&v)
    } else {
        print_summary(&d, &tr, &r);
        if let Some(at) = &attempt {
            print_attempt(at);
        }
        if let Some((log, _)) = &logged {
            match &comparison {
                Some(c) => println!("logged   {}: {}", log.name, difference_text(c)),
                None => println!(
                    "logged   {}: no lap of the log covers the simulated lap",
                    log.name
                ),
            }
        }
        Ok(())
    }
}

/// The log's best lap on the trace's positions, and the consumption column's name with
/// its unit.
fn overlay_of(
    log: &Log,
    m: &MatchedLog,
    t: &mileage_studio::sim::Trace,
) -> Result<Option<(Overlay, String)>, String> {
    let Some(lap) = m.best_lap() else {
        return Ok(None);
    };
    let x = t
        .column("position_m")
        .ok_or("the trace has no position_m column")?;
    let unit = log
        .columns
        .iter()
        .find(|c| c.channel == mileage_studio::log::Channel::Consumption)
        .map(|c| c.unit.clone())
        .unwrap_or_default();
    let unit: String = unit
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let name = if unit.trim_matches('_').is_empty() {
        "logged_consumption".to_string()
    } else {
        format!(
            "logged_consumption_{}",
            unit.trim_matches('_').to_lowercase()
        )
    };
    Ok(Some((m.overlay(lap, x, &OverlayOptions::default()), name)))
}

/// The trace CSV with the logged columns appended (empty cells where uncovered).
fn with_logged_columns(csv: &str, o: &Overlay, consumption: &str) -> String {
    let mut cols: Vec<(&str, &[f64])> = vec![
        ("logged_speed_kmh", &o.speed_kmh),
        ("logged_time_s", &o.time_s),
    ];
    if let Some(c) = &o.current_a {
        cols.push(("logged_current_a", c));
    }
    if let Some(c) = &o.power_w {
        cols.push(("logged_power_w", c));
    }
    if let Some(c) = &o.consumption {
        cols.push((consumption, c));
    }
    let mut out = String::with_capacity(csv.len() + csv.len() / 3);
    for (k, line) in csv.lines().enumerate() {
        out.push_str(line);
        for (name, values) in &cols {
            out.push(',');
            if k == 0 {
                out.push_str(name);
            } else if let Some(v) = values.get(k - 1).filter(|v| v.is_finite()) {
                out.push_str(&format!("{v:.6}"));
            }
        }
        out.push('\n');
    }
    out
}
