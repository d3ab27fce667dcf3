//! `mileage track info`: what an import produced (the core's track summary: length,
//! closure, elevation, grade, corners, the columns used and what was assumed), as text or
//! JSON; `mileage track from-log`: a track made from a logged lap, written as the native CSV.

use crate::io::{file_name, load_track, print_json, write};
use mileage_studio::log::Log;
use mileage_studio::track::from_log::{report_text, track_from_log, FromLogOptions};
use std::path::PathBuf;

#[derive(clap::Subcommand)]
pub enum Command {
    /// Import a track file (or built-in name) and print its summary.
    Info {
        /// Track file or built-in track name.
        track: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Make a track from one lap of a log with positions (for a circuit with no track
    /// file), write it as the native CSV, and print what was done.
    FromLog {
        /// Log file (CSV or GPX) with latitude and longitude.
        log: PathBuf,
        /// The lap to use: the log's lap number, or 1, 2, … for the laps between crossings
        /// of the start/finish line (default: the most completely logged whole lap).
        #[arg(long)]
        lap: Option<i64>,
        /// Where to write the track (native CSV).
        #[arg(long)]
        out: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
}

/// `track from-log`: the log's positions to [`track_from_log`], the track written.
fn from_log(log: PathBuf, lap: Option<i64>, out: PathBuf, json: bool) -> Result<(), String> {
    let bytes = std::fs::read(&log).map_err(|e| format!("cannot read {}: {e}", log.display()))?;
    let name = log
        .file_stem()
        .and_then(|s| s.to_str())
        .map_or_else(|| file_name(&log), str::to_string);
    let read = Log::from_bytes(&name, &bytes).map_err(|e| format!("{}: {e}", log.display()))?;
    let points = read.lap_points();
    let text = String::from_utf8_lossy(&bytes);
    let opts = FromLogOptions {
        lap,
        ..FromLogOptions::default()
    };
    let made = track_from_log(&name, &points, Some(&text), &opts)
        .map_err(|e| format!("{}: {e}", log.display()))?;
    write(&out, &made.text)?;
    if json {
        return print_json(&made.report);
    }
    println!("{}", report_text(&made.report));
    println!("written    {}", out.display());
    Ok(())
}

/// Run a track command.
pub fn run(c: Command) -> Result<(), String> {
    let (track, json) = match c {
        Command::Info { track, json } => (track, json),
        Command::FromLog {
            log,
            lap,
            out,
            json,
        } => return from_log(log, lap, out, json),
    };
    let t = load_track(&track, None)?;
    let s = t.summary();
    if json {
        return print_json(&s);
    }
    println!("track      {} ({})", s.name, s.format);
    println!(
        "length     {:.2} m in {} steps of {:.4} m",
        s.length_m, s.steps, s.step_m
    );
    println!(
        "closure    {:.3} m; {:?}, heading change {:.1}°",
        s.closure_gap_m, s.direction, s.heading_change_deg
    );
    println!(
        "elevation  {:.2} … {:.2} m (total climb {:.1} m)",
        s.elevation_min_m, s.elevation_max_m, s.total_climb_m
    );
    println!(
        "grade      {:.2} % … {:.2} %",
        s.grade_min_pct, s.grade_max_pct
    );
    if !s.columns.is_empty() {
        println!("columns");
        for c in &s.columns {
            let unit = if c.unit.is_empty() {
                String::new()
            } else {
                format!(", {}", c.unit)
            };
            println!("  {:<24} {}{unit}", c.column, c.used_for);
        }
    }
    for n in &s.notes {
        println!("note       {n}");
    }
    println!("corners    {}", s.corners.len());
    for c in &s.corners {
        println!(
            "  {:<5} {:>7.1}–{:<7.1} m  min R {:>6.1} m at {:>7.1} m  {:>+7.1}°",
            c.hand, c.start_m, c.end_m, c.min_radius_m, c.apex_m, c.angle_deg
        );
    }
    Ok(())
}
