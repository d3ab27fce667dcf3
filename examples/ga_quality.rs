//! The GA's distance to the exact DP bound over seeds, with and without seeding from the
//! bound's policy: `cargo run --release --example ga_quality -- [CASES]`, where CASES
//! picks from `london-hybrid-4`, `london-fca-5`, `silesia-hybrid-4`, … (all by default).
//! Prints each run's gap and the median per case. Environment: SEEDED_ONLY, POLISH,
//! GENERATIONS, STALL (generations without gain before stopping), SECTIONS, RUNS
//! (seed from the bound limited to as many runs of motoring as the case has sections),
//! DESIGN (a design file, as shipped: its own configuration and limits, case `own`).
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::powertrain::Configuration;
use mileage_studio::{Design, Simulator, Track};

fn main() {
    let wanted: Vec<String> = std::env::args().skip(1).collect();
    let seeded_only = std::env::var_os("SEEDED_ONLY").is_some();
    for (track_name, limit) in [
        ("synthetic-london-2016", None),
        ("silesia-ring-2025", Some(193.0)),
    ] {
        let t = Track::builtin(track_name).expect("built in");
        // DESIGN=path.json: that design as shipped (its own configuration and limits).
        let shipped = std::env::var("DESIGN").ok().map(|p| {
            Design::from_json(&std::fs::read_to_string(&p).expect("design file")).expect("design")
        });
        let configurations: Vec<(&str, Option<Configuration>)> = if shipped.is_some() {
            vec![("own", None)]
        } else {
            vec![
                ("hybrid", Some(Configuration::ParallelHybrid)),
                ("fca", Some(Configuration::FuelCellActive)),
            ]
        };
        for (cfg_name, cfg) in configurations {
            let mut d = shipped.clone().unwrap_or_else(Design::default_design);
            if let Some(cfg) = cfg {
                d.powertrain.configuration = cfg;
                if let Some(l) = limit {
                    d.event.lap_time_limit_s = l;
                }
            } else if let Some(l) = std::env::var(if track_name.starts_with("synthetic") {
                "LIMIT_LONDON"
            } else {
                "LIMIT_SILESIA"
            })
            .ok()
            .and_then(|v| v.parse().ok())
            {
                // LIMIT_LONDON=240 (say): a shipped design's lap-time limit on that track.
                d.event.lap_time_limit_s = l;
            }
            let short = if track_name.starts_with("synthetic") {
                "london"
            } else {
                "silesia"
            };
            // SECTIONS=8 (say) adds that number of sections to the cases.
            let extra: Option<usize> = std::env::var("SECTIONS").ok().and_then(|v| v.parse().ok());
            let cases: Vec<usize> = [4usize, 5]
                .into_iter()
                .chain(extra)
                .filter(|n| {
                    wanted.is_empty()
                        || wanted
                            .iter()
                            .any(|w| w == &format!("{short}-{cfg_name}-{n}"))
                })
                .collect();
            if cases.is_empty() {
                continue;
            }
            let mut sim = Simulator::new(&d, &t).expect("sim");
            let b = bound::solve(&mut sim, &BoundSettings::default()).expect("bound");
            for n in cases {
                // RUNS=1: seed from the bound limited to the case's number of runs of
                // motoring instead of the unlimited one (the gap stays the unlimited's).
                let limited = std::env::var_os("RUNS").map(|_| {
                    let s = BoundSettings {
                        max_runs: Some(n),
                        ..Default::default()
                    };
                    let lb = bound::solve(&mut sim, &s).expect("bound");
                    println!(
                        "{short}-{cfg_name}-{n}: bound {:.1} J, at most {n} runs {:.1} J (+{:.2} %)",
                        b.hydrogen_j,
                        lb.hydrogen_j,
                        100.0 * (lb.hydrogen_j / b.hydrogen_j - 1.0)
                    );
                    lb
                });
                let seed_bound = limited.as_ref().unwrap_or(&b);
                for seeded in [false, true] {
                    if seeded_only && !seeded {
                        continue;
                    }
                    let mut gaps = Vec::new();
                    for seed in 1..=5u64 {
                        let polish = std::env::var("POLISH")
                            .ok()
                            .and_then(|v| v.parse().ok())
                            .unwrap_or(GaSettings::default().polish_evaluations);
                        let generations = std::env::var("GENERATIONS")
                            .ok()
                            .and_then(|v| v.parse().ok())
                            .unwrap_or(GaSettings::default().generations);
                        let stall = std::env::var("STALL")
                            .ok()
                            .and_then(|v| v.parse().ok())
                            .unwrap_or(GaSettings::default().stall_generations);
                        let s = GaSettings {
                            sections: n,
                            seed,
                            stall_generations: stall,
                            polish_evaluations: polish,
                            generations,
                            ..Default::default()
                        };
                        let mut o = Optimizer::new(&d, &t, s).expect("optimizer");
                        if seeded {
                            o.seed_from_bound(seed_bound);
                        }
                        o.step(usize::MAX);
                        let best = o.best().expect("feasible").result;
                        gaps.push(
                            bound::gap(best.scored_energy_j, b.hydrogen_j, b.approximate).gap_pct,
                        );
                    }
                    let mut sorted = gaps.clone();
                    sorted.sort_by(f64::total_cmp);
                    println!(
                        "{short}-{cfg_name}-{n} seeded {seeded}: gaps {:?} %, median {:.2} %",
                        gaps.iter()
                            .map(|g| (g * 100.0).round() / 100.0)
                            .collect::<Vec<_>>(),
                        sorted[2]
                    );
                }
            }
        }
    }
}
