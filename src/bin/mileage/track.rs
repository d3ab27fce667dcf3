//! `mileage track info`: what an import produced (the core's track summary: length,
//! closure, elevation, grade, corners), as text or JSON.

use crate::io::{load_track, print_json};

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
}

/// Run a track command.
pub fn run(c: Command) -> Result<(), String> {
    let Command::Info { track, json } = c;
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
