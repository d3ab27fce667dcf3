//! `mileage log info`: what a logged lap's import and its match onto a track produced (the
//! core's match report: samples, laps, offsets from the line, what did not match), as text
//! or JSON.

use crate::args::LogArgs;
use crate::io::{load_log, load_track_source, print_json};
use mileage_studio::log::match_report_text;
use std::path::PathBuf;

#[derive(clap::Subcommand)]
pub enum Command {
    /// Read a log (CSV, GPX or RaceChrono), match it onto a track and print the report.
    Info {
        /// Log file.
        log: PathBuf,
        /// Track file or built-in track name the log was driven on.
        #[arg(long)]
        track: String,
        /// Print JSON: the match report (`samples`, `matched`, `laps`, `complete_laps`,
        /// `median_offset_m`, `p95_offset_m`, `placed_by`, `laps_from`, `placement`, …)
        /// with the import's `summary`.
        #[arg(long)]
        json: bool,
        /// What the log file does not say.
        #[command(flatten)]
        read: LogArgs,
    },
}

/// Run a log command.
pub fn run(c: Command) -> Result<(), String> {
    let Command::Info {
        log,
        track,
        json,
        read,
    } = c;
    let (t, source) = load_track_source(&track, None)?;
    let (l, m) = load_log(&log, &t, &source, &read.read_options()?)?;
    if json {
        let mut v = serde_json::to_value(&m.report).map_err(|e| e.to_string())?;
        let summary = l.summary();
        if let Some(o) = v.as_object_mut() {
            o.insert(
                "summary".into(),
                serde_json::to_value(summary).map_err(|e| e.to_string())?,
            );
        }
        return print_json(&v);
    }
    println!("{}", match_report_text(&m.report));
    for n in &l.notes {
        println!("note: {n}");
    }
    Ok(())
}
