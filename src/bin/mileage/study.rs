//! `mileage study NAME`: a design study, every point re-optimised by the core from
//! `--seeds` random seeds (`study::StudyRun`: a point's bound, then each seed's search,
//! as jobs), the jobs spread over `--threads` (the core spawns no threads), and the
//! core's table printed as CSV or JSON with its findings; `--robust` then checks its three
//! best points with mass, rolling resistance and drag area ±20 %. With `--shard K/N` it
//! runs one shard of the points and writes its file, which `mileage study merge` (in
//! `shard.rs`) puts together with the others'.

use crate::args::{Common, GaArgs};
use crate::io::{load_design_source, print_json, write};
use mileage_studio::study::{self, Shard, Study, StudyOptions, StudyRun, Table};
use std::path::PathBuf;
use std::sync::{Condvar, Mutex};

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<crate::shard::Command>,
    /// The study to run.
    #[arg(required = true, value_parser = clap::builder::PossibleValuesParser::new(study::STUDY_NAMES))]
    name: Option<String>,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    ga: GaArgs,
    /// Threads (default: all cores); the table is the same for any count.
    #[arg(long)]
    threads: Option<usize>,
    /// Searches per point, each from its own random seed (--seed, then the next ones):
    /// the table gives the best, and the least and most over the seeds.
    #[arg(long, default_value_t = study::DEFAULT_SEEDS)]
    seeds: usize,
    /// The swept range FROM,TO of the gear study (ratios, e.g. 3,20) or the sections
    /// study (section counts, e.g. 3,12).
    #[arg(long, value_delimiter = ',')]
    range: Option<Vec<f64>>,
    /// Only these points (0-based indices, comma-separated).
    #[arg(long, value_delimiter = ',')]
    points: Option<Vec<usize>>,
    /// Run only shard K of N (K counted from 0: points K, K+N, K+2N, …) and write what it
    /// found to --out, for `mileage study merge` to put together with the other shards'.
    #[arg(long, value_name = "K/N", requires = "out", conflicts_with_all = ["points", "robust", "csv", "json"])]
    shard: Option<String>,
    /// The shard's file (JSON), with --shard.
    #[arg(long, value_name = "FILE", requires = "shard")]
    out: Option<PathBuf>,
    /// Then check the three best points: each re-run with mass, rolling resistance and
    /// drag area each 20 % lower and higher, and say whether the best one moves.
    #[arg(long)]
    robust: bool,
    /// Write the table as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Print the table as JSON (with `--robust`: `{table, robustness}`).
    #[arg(long)]
    json: bool,
}

/// A table as the command prints it: its CSV, then its findings and any wider range to
/// sweep.
pub fn print_table(table: &Table) {
    print!("{}", table.to_csv());
    for f in &table.findings {
        println!("• {f}");
    }
    if let Some(e) = &table.extension {
        println!("• {}: --range {},{}", e.text, e.range[0], e.range[1]);
    }
}

/// Run every job of `run` on `threads` threads, a progress bar counting its points.
fn run_on_threads(run: &mut StudyRun, threads: usize) -> Result<(), String> {
    let bar = indicatif::ProgressBar::new(run.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points  {elapsed}")
            .map_err(|e| e.to_string())?,
    );
    let points = run.points().to_vec();
    let track = run.track().clone();
    let state = Mutex::new((run, None::<String>));
    let changed = Condvar::new();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                // The next job, once one is ready (a search waits for its point's bound).
                let (job, start) = {
                    let Ok(mut g) = state.lock() else { return };
                    loop {
                        if g.1.is_some() {
                            return;
                        }
                        if let Some(j) = g.0.next_job() {
                            break (j, g.0.start(j.point()).cloned());
                        }
                        if g.0.finished() || g.0.running().is_empty() {
                            return;
                        }
                        let Ok(next) = changed.wait(g) else { return };
                        g = next;
                    }
                };
                let answer = study::run_job(job, &points[job.point()], start.as_ref(), &track);
                let Ok(mut g) = state.lock() else { return };
                match answer.and_then(|a| g.0.answer(job, a)) {
                    Ok(()) => bar.set_position(g.0.done() as u64),
                    Err(e) => g.1 = Some(e.to_string()),
                }
                changed.notify_all();
            });
        }
    });
    bar.finish_and_clear();
    let (run, error) = state
        .into_inner()
        .map_err(|_| "a study thread panicked".to_string())?;
    if let Some(e) = error {
        return Err(e);
    }
    if !run.finished() {
        return Err("a study point did not run".into());
    }
    Ok(())
}

/// Run the study's jobs on `--threads` threads, then print its table (and the
/// robustness check).
pub fn run(a: Args) -> Result<(), String> {
    if let Some(c) = a.command {
        return crate::shard::run(c);
    }
    let name = a.name.as_deref().unwrap_or_default();
    let kind = Study::from_name(name).map_err(|e| e.to_string())?;
    let shard = match &a.shard {
        Some(s) => Some(Shard::parse(s).map_err(|e| format!("--shard: {}", e.user_message()))?),
        None => None,
    };
    let (d, tr, source) = load_design_source(&a.common)?;
    let ga = a.ga.settings();
    let options = StudyOptions {
        seeds: a.seeds,
        range: match a.range.as_deref() {
            None => None,
            Some(&[from, to]) => Some([from, to]),
            Some(_) => return Err(
                "--range takes two numbers, the first and the last of the range (FROM,TO: 3,20)"
                    .into(),
            ),
        },
        robust: Vec::new(),
    };
    let mut run =
        StudyRun::new(kind, &d, &tr, &ga, options.clone()).map_err(|e| e.user_message())?;
    if let Some(p) = &a.points {
        if let Some(bad) = p.iter().find(|&&i| i >= run.points().len()) {
            return Err(format!(
                "--points: {bad} is out of range; this study has points 0..{}",
                run.points().len()
            ));
        }
        run.only(p).map_err(|e| e.to_string())?;
    }
    if let Some(s) = shard {
        run.only(&s.points(run.points().len()))
            .map_err(|e| e.to_string())?;
    }
    let k = crate::pool::thread_count(a.threads);
    let started = std::time::Instant::now();
    run_on_threads(&mut run, k)?;
    let elapsed = started.elapsed().as_secs_f64();
    if let (Some(s), Some(out)) = (shard, &a.out) {
        return crate::shard::write_shard(&run, s, &source, out, elapsed, k);
    }
    let table = run.table();
    if let Some(p) = &a.csv {
        write(p, &table.to_csv())?;
    }
    let robustness = if a.robust {
        if table.best_points.is_empty() {
            return Err(format!(
                "--robust: the {} study picks no best point to check (it is for the gear, sections and regen studies), or none found a feasible strategy",
                kind.name()
            ));
        }
        let mut check = StudyRun::new(
            kind,
            &d,
            &tr,
            &ga,
            StudyOptions {
                robust: table.best_points.clone(),
                ..options
            },
        )
        .map_err(|e| e.to_string())?;
        run_on_threads(&mut check, k)?;
        check.robustness()
    } else {
        None
    };
    if a.json {
        return match robustness {
            Some(r) => print_json(&serde_json::json!({ "table": table, "robustness": r })),
            None => print_json(&table),
        };
    }
    let evals: u64 = run.results().iter().map(|r| r.evaluations).sum();
    println!(
        "study {} ({}): {} points × {} seeds, {evals} laps, {elapsed:.1} s on {k} threads",
        table.study,
        table.method,
        run.len(),
        a.seeds
    );
    print_table(&table);
    if let Some(r) = robustness {
        println!("\nIs the choice robust? (each point re-optimised)");
        print!("{}", r.to_csv());
        for f in &r.findings {
            println!("• {f}");
        }
    }
    Ok(())
}
