//! A study over several machines: writing one shard's file (`mileage study NAME --shard
//! K/N --out FILE`) and `mileage study merge PARTS… [--out table.csv] [--json]`, which
//! reads every shard's file, has the core check and merge them (`study::merge`) and
//! prints the table as the unsharded run prints it.

use crate::io::{file_name, print_json, read, write};
use mileage_studio::study::{self, Shard, ShardFile, StudyRun};
use mileage_studio::track::TrackSource;
use std::path::{Path, PathBuf};

/// `mileage study`'s subcommands.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Put the shards of a study run on several machines (--shard K/N) together into the
    /// study's table: the same, bit for bit, as running it on one.
    Merge(MergeArgs),
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// Every shard's file (0/N to N−1/N, in any order).
    #[arg(required = true, value_name = "PARTS")]
    parts: Vec<PathBuf>,
    /// Write the table as CSV (what the unsharded run's --csv writes; --csv is the same).
    #[arg(long, visible_alias = "csv", value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print the table as JSON (what the unsharded run's --json prints).
    #[arg(long)]
    json: bool,
}

/// Write a finished shard's file: to a file beside it first, then renamed, so a task
/// stopped while writing leaves no half file under the shard's name.
pub fn write_shard(
    run: &StudyRun,
    shard: Shard,
    source: &TrackSource,
    out: &Path,
    elapsed: f64,
    threads: usize,
) -> Result<(), String> {
    let file = ShardFile::of(run, shard, source).map_err(|e| e.user_message())?;
    let text = file.to_json().map_err(|e| e.user_message())?;
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    write(&partial, &text)?;
    std::fs::rename(&partial, out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let n = run.points().len();
    let points: Vec<usize> = file.points.iter().map(|p| p.point).collect();
    let evals: u64 = run.results().iter().map(|r| r.evaluations).sum();
    if points.is_empty() {
        eprintln!(
            "{shard} has no points: the study has {n}, fewer than its shards; its file is written empty, for the merge"
        );
    }
    println!(
        "study {} {shard}: {} of {n} points × {} seeds, {evals} laps, {elapsed:.1} s on {threads} threads; written to {}",
        file.study,
        points.len(),
        file.seeds,
        out.display()
    );
    Ok(())
}

/// Run a subcommand of `mileage study`.
pub fn run(c: Command) -> Result<(), String> {
    match c {
        Command::Merge(a) => merge(a),
    }
}

/// Read the parts, merge them in the core and print (and write) the table.
fn merge(a: MergeArgs) -> Result<(), String> {
    let parts = a
        .parts
        .iter()
        .map(|p| Ok((file_name(p), read(p)?)))
        .collect::<Result<Vec<_>, String>>()?;
    // Two paths to files of the same name would read alike in the messages.
    let names: Vec<String> = parts
        .iter()
        .zip(&a.parts)
        .map(|((n, _), p)| {
            if parts.iter().filter(|(m, _)| m == n).count() > 1 {
                p.display().to_string()
            } else {
                n.clone()
            }
        })
        .collect();
    let parts: Vec<(String, String)> = names
        .into_iter()
        .zip(parts.into_iter().map(|p| p.1))
        .collect();
    let run = study::merge(&parts).map_err(|e| e.user_message())?;
    let table = run.table();
    if let Some(p) = &a.out {
        write(p, &table.to_csv())?;
    }
    if a.json {
        return print_json(&table);
    }
    let evals: u64 = run.results().iter().map(|r| r.evaluations).sum();
    println!(
        "study {} ({}): {} points × {} seeds, {evals} laps, merged from {} shard files",
        table.study,
        table.method,
        run.len(),
        run.options().seeds,
        parts.len()
    );
    crate::study::print_table(&table);
    Ok(())
}
