//! `mileage robustness`: how sure the design's plan is when a person drives it
//! (docs/model.md#driven-by-a-person) — a Monte Carlo over the attempt with the tolerances
//! given, from a fixed seed.

use crate::args::Common;
use crate::io::{load_design, print_json, write};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::robustness::{
    robust_plan, robustness, Robustness, RobustnessSettings, Tolerances,
};
use mileage_studio::{Design, Track};
use std::path::{Path, PathBuf};

/// Arguments of `mileage robustness`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Attempts drawn.
    #[arg(long, default_value_t = 500)]
    samples: usize,
    /// Random seed (the same seed gives the same samples).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where the driver switches the motor on or off, ± m.
    #[arg(long, default_value_t = Tolerances::default().switch_m)]
    switch_m: f64,
    /// The current the driver holds, ± A.
    #[arg(long, default_value_t = Tolerances::default().current_a)]
    current_a: f64,
    /// A late start on the grid, up to this many seconds.
    #[arg(long, default_value_t = Tolerances::default().start_delay_s)]
    start_delay_s: f64,
    /// The car's mass on the day, ± kg.
    #[arg(long, default_value_t = Tolerances::default().mass_kg)]
    mass_kg: f64,
    /// The wind on the day, ± m/s around the design's mean (default: the design's gusts;
    /// needs a track with map coordinates).
    #[arg(long)]
    wind_m_s: Option<f64>,
    /// Every tolerance zero (every sample is then the plan itself: a check).
    #[arg(long)]
    no_tolerance: bool,
    /// Print one JSON object (`p_time_limit_missed`, its `p_time_limit_missed_ci95`,
    /// `score_quantiles`, `time_quantiles`, `samples`, `finding`; with `--robust-plan`,
    /// the robust plan: `margin_s`, `margin_cost_pct`, `candidates`, `robustness`, …).
    #[arg(long)]
    json: bool,
    /// The robust plan: plan the attempt (the GA's default settings) with the least margin
    /// a lap for which the time limit holds in this share of the attempts drawn (0.5 to
    /// 0.999; the same attempts for every margin tried), and say what the margin costs.
    #[arg(long, value_name = "SHARE")]
    robust_plan: Option<f64>,
    /// With `--robust-plan`: write the design with the robust plan's margin and strategies.
    #[arg(long, requires = "robust_plan")]
    out: Option<PathBuf>,
    /// With `--robust-plan`: threads simulating each generation (default: all cores); the
    /// result is the same for any count.
    #[arg(long, requires = "robust_plan")]
    threads: Option<usize>,
}

/// Draw the attempts and print what they say.
pub fn run(a: Args) -> Result<(), String> {
    let (d, t) = load_design(&a.common)?;
    let tolerances = if a.no_tolerance {
        Tolerances::none()
    } else {
        Tolerances {
            switch_m: a.switch_m,
            current_a: a.current_a,
            start_delay_s: a.start_delay_s,
            mass_kg: a.mass_kg,
            wind_m_s: a.wind_m_s.unwrap_or(d.environment.wind.gust_m_s),
        }
    };
    let s = RobustnessSettings {
        samples: a.samples,
        seed: a.seed,
        tolerances,
    };
    if let Some(hold) = a.robust_plan {
        return run_robust_plan(d, &t, &s, hold, a.threads, a.json, a.out.as_deref());
    }
    let r = robustness(&d, &t, &s).map_err(|e| e.to_string())?;
    if a.json {
        return print_json(&r);
    }
    print_report(&r);
    Ok(())
}

/// Find the robust plan, then print (and write) it.
fn run_robust_plan(
    mut d: Design,
    t: &Track,
    s: &RobustnessSettings,
    hold: f64,
    threads: Option<usize>,
    json: bool,
    out: Option<&Path>,
) -> Result<(), String> {
    let threads = crate::pool::thread_count(threads);
    let mut drive = |o: &mut Optimizer| {
        let mut pool = crate::pool::Threads::new(o.evaluator(), threads);
        while !o.step_with(1, &mut pool).finished {}
    };
    let started = std::time::Instant::now();
    let rp = robust_plan(&d, t, &GaSettings::default(), s, hold, &mut drive)
        .map_err(|e| e.to_string())?;
    let elapsed = started.elapsed().as_secs_f64();
    if let (Some(p), false) = (out, rp.met) {
        return Err(format!(
            "{}\n{} not written: no margin planned holds the time limit in that share of the attempts",
            rp.finding,
            p.display()
        ));
    }
    if let Some(p) = out {
        d.event.lap_time_margin_s = rp.margin_s;
        rp.plan.apply_to(&mut d);
        write(p, &d.to_json())?;
    }
    if json {
        return print_json(&serde_json::json!({
            "seconds": elapsed,
            "threads": threads,
            "robust_plan": rp,
        }));
    }
    println!(
        "margins tried ({} attempts drawn for each, seed {}; {elapsed:.1} s on {threads} thread{}):",
        s.samples,
        s.seed,
        if threads == 1 { "" } else { "s" }
    );
    for c in &rp.candidates {
        if c.unplannable {
            println!(
                "  {:>6.1} s a lap: cannot be planned (the car cannot lap faster)",
                c.margin_s
            );
        } else {
            println!(
                "  {:>6.1} s a lap: planned {:.1} s, {:.1} {}, out of time in {:.1} % (95 % confidence {:.1}–{:.1} %)",
                c.margin_s,
                c.time_s,
                c.score,
                rp.robustness.score_unit,
                100.0 * c.p_time_limit_missed,
                100.0 * c.p_time_limit_missed_ci95.0,
                100.0 * c.p_time_limit_missed_ci95.1
            );
        }
    }
    println!("{}", rp.finding);
    Ok(())
}

/// The report: the core's rows (the same the page shows), the histogram, the finding.
fn print_report(r: &Robustness) {
    for [what, figure] in r.rows() {
        println!("{what}: {figure}");
    }
    print_histogram(r);
    println!("{}", r.finding);
}

/// The attempt times as a text histogram (the core's bars), the limit marked.
fn print_histogram(r: &Robustness) {
    let bins = r.chart().time_bins;
    if bins.len() < 2 {
        return;
    }
    let most = bins.iter().map(|b| b.count).max().unwrap_or(1).max(1);
    println!("attempt time");
    for b in &bins {
        let note = if b.from >= r.time_limit_s {
            "  over the limit"
        } else if b.to > r.time_limit_s {
            "  the limit falls in this bar"
        } else {
            ""
        };
        println!(
            "  {:>7.1}–{:<7.1} s {:<40} {}{note}",
            b.from,
            b.to,
            "#".repeat(b.count * 40 / most),
            b.count,
        );
    }
}
