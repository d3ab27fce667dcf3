//! `mileage`: the native command line over the Mileage Studio core.
//!
//! - `mileage simulate --design D [--track T] [--strategy S] [--json] [--trace out.csv]`
//! - `mileage track info T [--json]`
//! - `mileage motor map M [--csv] [--json]`
//! - `mileage optimize --design D [--track T] [--sections N] [--seed S] [--generations G]
//!   [--population P] [--json] [--out best.json]`
//! - `mileage bound --design D [--track T] [--json]`
//! - `mileage study NAME --design D [--threads K] [--csv out.csv] [--json] [--points 0,3]`
//!
//! Errors go to stderr with a non-zero exit status.

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use clap::{Parser, Subcommand};
    use mileage_studio::design::{Design, DEFAULT_DESIGN_JSON};
    use mileage_studio::motor::{self, Motor};
    use mileage_studio::optimize::bound::{self, BoundSettings};
    use mileage_studio::optimize::{GaSettings, GearGene, Optimizer};
    use mileage_studio::sim::{LapResult, Simulator};
    use mileage_studio::strategy::Strategy;
    use mileage_studio::study::{self, Study};
    use mileage_studio::track::{Track, TrackOptions, BUILTIN_TRACKS};
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::{Arc, Mutex};

    /// Mileage Studio: lap simulation and powertrain design for Shell Eco-marathon cars.
    #[derive(Parser)]
    #[command(name = "mileage", version, about)]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Subcommand)]
    enum Command {
        /// Simulate one lap of a design and print the result.
        Simulate {
            /// Design file (JSON, schema 2; schema 1 is migrated). Without it: the shipped seed design.
            #[arg(long)]
            design: Option<PathBuf>,
            /// Track file or built-in track name; overrides the design's track.
            #[arg(long)]
            track: Option<String>,
            /// Strategy file (a JSON list of sections); overrides the design's strategy.
            #[arg(long)]
            strategy: Option<PathBuf>,
            /// Print one JSON object instead of the readable summary.
            #[arg(long)]
            json: bool,
            /// Write the per-node trace as CSV to this file.
            #[arg(long)]
            trace: Option<PathBuf>,
        },
        /// Track tools.
        Track {
            #[command(subcommand)]
            command: TrackCommand,
        },
        /// Motor tools.
        Motor {
            #[command(subcommand)]
            command: MotorCommand,
        },
        /// Optimise the strategy (and optionally gear and motor) with the genetic algorithm.
        Optimize {
            #[command(flatten)]
            common: Common,
            #[command(flatten)]
            ga: GaArgs,
            /// Print one JSON object.
            #[arg(long)]
            json: bool,
            /// Write the design with the best strategy (and gear/motor) to this file.
            #[arg(long)]
            out: Option<PathBuf>,
            /// Also search the overall gear ratio in 3:1…16:1.
            #[arg(long)]
            search_gear: bool,
            /// Also search the motor among the whole catalogue.
            #[arg(long)]
            search_motor: bool,
            /// Skip the DP bound (and the gap to it).
            #[arg(long)]
            no_bound: bool,
        },
        /// The dynamic-programming bound: the least hydrogen any strategy could reach.
        Bound {
            #[command(flatten)]
            common: Common,
            /// Print JSON.
            #[arg(long)]
            json: bool,
            /// Speed grid step, m/s.
            #[arg(long, default_value_t = 0.1)]
            speed_step: f64,
            /// Current step, A.
            #[arg(long, default_value_t = 5.0)]
            current_step: f64,
        },
        /// Run a design study; every point re-optimised.
        Study {
            /// sections, gear, regen, sensitivity, breakdown, supercap, traction, time-limit
            name: String,
            #[command(flatten)]
            common: Common,
            #[command(flatten)]
            ga: GaArgs,
            /// Threads (default: all cores).
            #[arg(long)]
            threads: Option<usize>,
            /// Only these points (0-based indices, comma-separated).
            #[arg(long, value_delimiter = ',')]
            points: Option<Vec<usize>>,
            /// Write the table as CSV.
            #[arg(long)]
            csv: Option<PathBuf>,
            /// Print the table as JSON.
            #[arg(long)]
            json: bool,
        },
    }

    #[derive(clap::Args)]
    struct Common {
        /// Design file (JSON, schema 2; schema 1 is migrated). Without it: the shipped seed design.
        #[arg(long)]
        design: Option<PathBuf>,
        /// Track file or built-in track name; overrides the design's track.
        #[arg(long)]
        track: Option<String>,
    }

    #[derive(clap::Args)]
    struct GaArgs {
        /// Active sections, including the braking one.
        #[arg(long)]
        sections: Option<usize>,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Generations.
        #[arg(long)]
        generations: Option<usize>,
        /// Population.
        #[arg(long)]
        population: Option<usize>,
        /// One constant current per section (the seed's form) instead of a linear ramp.
        #[arg(long)]
        constant_current: bool,
    }

    impl GaArgs {
        fn settings(&self) -> GaSettings {
            let d = GaSettings::default();
            GaSettings {
                sections: self.sections.unwrap_or(d.sections),
                seed: self.seed,
                generations: self.generations.unwrap_or(d.generations),
                population: self.population.unwrap_or(d.population),
                ramps: !self.constant_current,
                ..d
            }
        }
    }

    fn load_design(common: &Common) -> Result<(Design, Track), String> {
        let (d, base) = match &common.design {
            Some(p) => (
                Design::from_json(&read(p)?).map_err(|e| format!("{}: {e}", p.display()))?,
                p.parent().map(Path::to_path_buf),
            ),
            None => (
                Design::from_json(DEFAULT_DESIGN_JSON).map_err(|e| e.to_string())?,
                None,
            ),
        };
        let tr = load_track(common.track.as_deref().unwrap_or(&d.track), base.as_deref())?;
        Ok((d, tr))
    }

    #[derive(Subcommand)]
    enum TrackCommand {
        /// Import a track file (or built-in name) and print its summary.
        Info {
            /// Track file or built-in track name.
            track: String,
            /// Print JSON.
            #[arg(long)]
            json: bool,
        },
    }

    #[derive(Subcommand)]
    enum MotorCommand {
        /// The efficiency map of a catalogue motor over (speed, torque).
        Map {
            /// Catalogue id (see `mileage motor list`).
            motor: String,
            /// Print CSV (rows: speed; columns: torque).
            #[arg(long)]
            csv: bool,
            /// Print JSON.
            #[arg(long)]
            json: bool,
            /// Bus voltage, V (default: the motor's rated voltage).
            #[arg(long)]
            bus_voltage: Option<f64>,
        },
        /// List the motor catalogue.
        List,
    }

    fn read(path: &Path) -> Result<String, String> {
        std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    }

    /// A built-in track name, or a file (relative paths from `base`).
    fn load_track(spec: &str, base: Option<&Path>) -> Result<Track, String> {
        if BUILTIN_TRACKS.iter().any(|(n, _)| *n == spec) {
            return Track::builtin(spec).map_err(|e| e.to_string());
        }
        let mut p = PathBuf::from(spec);
        if p.is_relative() && !p.exists() {
            if let Some(b) = base {
                p = b.join(spec);
            }
        }
        let text = read(&p)?;
        let name = p
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(spec)
            .to_string();
        Track::from_text(&name, &text, &TrackOptions::default())
            .map_err(|e| format!("{}: {e}", p.display()))
    }

    fn print_summary(d: &Design, track: &Track, r: &LapResult) {
        println!("design   {}", d.name);
        println!("track    {} ({:.1} m)", track.name, r.lap_length_m);
        println!(
            "lap      {:.1} s (limit {:.1} s), mean {:.1} km/h, max {:.1} km/h",
            r.lap_time_s, r.lap_time_limit_s, r.mean_speed_kmh, r.max_speed_kmh
        );
        println!("feasible {}", if r.feasible { "yes" } else { "NO" });
        for v in &r.violations {
            println!("  ✗ {v}");
        }
        println!(
            "hydrogen {:.3} g/lap = {:.5} m³ → {:.1} km/m³ ({:.1} km/kWh, {:.0} km/L gasoline eq.)",
            r.hydrogen_kg * 1e3,
            r.hydrogen_m3,
            r.km_per_m3,
            r.km_per_kwh,
            r.gasoline_km_per_l
        );
        println!(
            "fuel cell {} power cycle(s), {:.1} W constant / {:.1} W peak",
            r.power_cycles, r.fuel_cell_power_w, r.fuel_cell_peak_w
        );
        println!(
            "supercap  {:+.1} J … {:+.1} J → capacity {:.0} J, {:.2} F",
            r.supercap.min_j,
            r.supercap.max_j,
            r.supercap.required_capacity_j,
            r.supercap.required_capacitance_f
        );
        println!(
            "traction  peak {:.1} N at {:.0} m; available there {:.0} N dry / {:.0} N wet",
            r.traction.peak_tractive_n,
            r.traction.peak_at_m,
            r.traction.available_dry_n,
            r.traction.available_wet_n
        );
        let e = &r.energy_j;
        println!("energy ledger (J per lap)");
        let items = [
            ("hydrogen", e.hydrogen),
            ("fuel-cell loss", e.fuel_cell_loss),
            ("DC-DC loss", e.dcdc_loss),
            ("supercap loss", e.supercap_loss),
            ("supercap stored", e.supercap_stored),
            ("motor input", e.motor_input),
            ("motor loss", e.motor_loss),
            ("transmission loss", e.transmission_loss),
            ("aero", e.aero),
            ("rolling", e.rolling),
            ("cornering", e.cornering),
            ("1-wheel compensation", e.compensation),
            ("grade (net)", e.grade),
            ("mechanical braking", e.mechanical_braking),
            ("rotor freewheel", e.rotor_freewheel),
            ("kinetic change", e.kinetic_change),
            ("residual", e.residual),
        ];
        for (k, v) in items {
            println!("  {k:<22}{v:>11.1}");
        }
        println!(
            "  residual = {:.4} % of motor input",
            e.residual_pct_of_motor_input
        );
        println!("sections");
        for s in &r.sections {
            let current = if s.current_end_a == s.current_a {
                format!("{:>5.1} A      ", s.current_a)
            } else {
                format!("{:>5.1}→{:<5.1} A", s.current_a, s.current_end_a)
            };
            println!(
                "  {} {:<5} {:>7.0}–{:<7.0} m {current}  {:>5.1} → {:>5.1} km/h  at {:>6.1} s",
                s.index,
                s.kind,
                s.start_m,
                s.end_m,
                s.speed_start_kmh.unwrap_or(f64::NAN),
                s.speed_end_kmh.unwrap_or(f64::NAN),
                s.time_start_s.unwrap_or(f64::NAN)
            );
        }
    }

    fn run(cli: Cli) -> Result<(), String> {
        match cli.command {
            Command::Simulate {
                design,
                track,
                strategy,
                json,
                trace,
            } => {
                let (d, base) = match &design {
                    Some(p) => (
                        Design::from_json(&read(p)?)
                            .map_err(|e| format!("{}: {e}", p.display()))?,
                        p.parent().map(Path::to_path_buf),
                    ),
                    None => (
                        Design::from_json(DEFAULT_DESIGN_JSON).map_err(|e| e.to_string())?,
                        None,
                    ),
                };
                let tr = load_track(track.as_deref().unwrap_or(&d.track), base.as_deref())?;
                let strat = match &strategy {
                    Some(p) => Strategy::from_json(&read(p)?)
                        .map_err(|e| format!("{}: strategy: {e}", p.display()))?,
                    None => d.strategy.clone(),
                };
                let mut sim = Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
                sim.check_strategy(&strat)
                    .map_err(|e| format!("strategy: {e}"))?;
                let r = sim.simulate(&strat, true);
                if let Some(p) = &trace {
                    let csv = r.trace.as_ref().map(|t| t.to_csv()).unwrap_or_default();
                    std::fs::write(p, csv)
                        .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                }
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?
                    );
                } else {
                    print_summary(&d, &tr, &r);
                }
                Ok(())
            }
            Command::Optimize {
                common,
                ga,
                json,
                out,
                search_gear,
                search_motor,
                no_bound,
            } => {
                let (mut d, tr) = load_design(&common)?;
                let mut settings = ga.settings();
                if search_gear {
                    settings.gear_ratio = Some(GearGene {
                        min: 3.0,
                        max: 16.0,
                        step: 0.05,
                    });
                }
                if search_motor {
                    settings.motors = motor::catalogue().into_iter().map(|m| m.id).collect();
                }
                let total = settings.generations;
                let mut o = Optimizer::new(&d, &tr, settings).map_err(|e| e.to_string())?;
                let stop = Arc::new(AtomicBool::new(false));
                let s2 = stop.clone();
                // A second Ctrl-C ends at once; if the handler cannot be installed, Ctrl-C
                // simply ends the process as usual.
                let _ = ctrlc::set_handler(move || {
                    if s2.swap(true, Ordering::SeqCst) {
                        std::process::exit(130);
                    }
                });
                let bar = indicatif::ProgressBar::new(total as u64);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(
                        "{bar:40} {pos}/{len} generations  {msg}",
                    )
                    .map_err(|e| e.to_string())?,
                );
                let started = std::time::Instant::now();
                let mut last = o.progress();
                while !last.finished && !stop.load(Ordering::SeqCst) {
                    last = o.step(1);
                    bar.set_position(last.generation as u64);
                    bar.set_message(match last.best_km_per_m3 {
                        Some(k) => format!(
                            "best {k:.1} km/m³, {:.0} % feasible",
                            last.feasible_share * 100.0
                        ),
                        None => "no feasible strategy yet".into(),
                    });
                }
                bar.finish_and_clear();
                let elapsed = started.elapsed().as_secs_f64();
                let stopped_early = !last.finished;
                let Some(best) = o.best() else {
                    return Err(format!("no feasible strategy found in {} generations ({} laps); try more generations or sections", last.generation, last.evaluations));
                };
                let bound = if no_bound {
                    None
                } else {
                    let mut dd = d.clone();
                    dd.motor = mileage_studio::design::Component::Catalogue(best.motor.clone());
                    let mut sim = Simulator::new(&dd, &tr).map_err(|e| e.to_string())?;
                    sim.set_powertrain(None, Some(best.gear_ratio))
                        .map_err(|e| e.to_string())?;
                    Some(
                        bound::solve(&mut sim, &BoundSettings::default())
                            .map_err(|e| e.to_string())?,
                    )
                };
                let gap = bound.as_ref().map(|b| {
                    bound::gap(best.result.energy_j.hydrogen, b.hydrogen_j, b.approximate)
                });
                d.strategy = best.strategy.clone();
                if search_motor {
                    d.motor = mileage_studio::design::Component::Catalogue(best.motor.clone());
                }
                if search_gear {
                    let eta = d
                        .transmission
                        .ratio_and_efficiency()
                        .map(|x| x.1)
                        .unwrap_or(0.873);
                    d.transmission = mileage_studio::transmission::TransmissionSpec::single(
                        best.gear_ratio,
                        eta,
                        d.transmission.inertia_kgm2,
                    );
                }
                if let Some(p) = &out {
                    std::fs::write(p, d.to_json())
                        .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                }
                if json {
                    let v = serde_json::json!({
                        "generations": last.generation,
                        "evaluations": last.evaluations,
                        "seconds": elapsed,
                        "stopped_early": stopped_early,
                        "strategy": best.strategy,
                        "gear_ratio": best.gear_ratio,
                        "motor": best.motor,
                        "result": best.result,
                        "bound": bound.as_ref().map(|b| serde_json::json!({
                            "hydrogen_j": b.hydrogen_j,
                            "km_per_m3": b.result.km_per_m3,
                            "approximate": b.approximate,
                            "objective": b.objective,
                            "lap_time_s": b.result.lap_time_s,
                            "speed_step_mps": b.settings.speed_step_mps,
                            "current_step_a": b.settings.current_step_a,
                        })),
                        "gap_to_bound_pct": gap.as_ref().map(|g| g.gap_pct),
                        "gap_to_bound": gap.as_ref().map(|g| g.text.clone()),
                    });
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
                    );
                } else {
                    println!(
                        "{} generations, {} laps in {elapsed:.2} s{}",
                        last.generation,
                        last.evaluations,
                        if stopped_early {
                            " (stopped early: best so far)"
                        } else {
                            ""
                        }
                    );
                    println!("best: gear {:.2}:1, motor {}", best.gear_ratio, best.motor);
                    if let (Some(b), Some(g)) = (&bound, &gap) {
                        println!(
                            "bound: {:.1} km/m³ ({:.0} J hydrogen{}); the GA's best uses {}",
                            b.result.km_per_m3,
                            b.hydrogen_j,
                            if b.approximate {
                                ", approximate for the hybrid"
                            } else {
                                ""
                            },
                            g.text
                        );
                    }
                    print_summary(&d, &tr, &best.result);
                }
                Ok(())
            }
            Command::Bound {
                common,
                json,
                speed_step,
                current_step,
            } => {
                let (d, tr) = load_design(&common)?;
                let mut sim = Simulator::new(&d, &tr).map_err(|e| e.to_string())?;
                let s = BoundSettings {
                    speed_step_mps: speed_step,
                    current_step_a: current_step,
                    ..Default::default()
                };
                let r = bound::solve_with_refinement(&mut sim, &s).map_err(|e| e.to_string())?;
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?
                    );
                } else {
                    for (name, b) in [("grid", &r.coarse), ("grid ÷ 2", &r.fine)] {
                        println!(
                            "{name:<9} dv {:.3} m/s, dI {:.2} A: {:.0} J hydrogen{} → {:.1} km/m³, lap {:.1} s, λ {:.1} J/s, {} sections",
                            b.settings.speed_step_mps, b.settings.current_step_a, b.hydrogen_j, if b.approximate { " (approximate: hybrid)" } else { "" },
                            b.result.km_per_m3, b.result.lap_time_s, b.lambda_j_per_s, b.strategy.sections.len()
                        );
                    }
                    println!(
                        "discretisation error (change on the finer grid): {:.3} %",
                        r.discretisation_error_pct
                    );
                }
                Ok(())
            }
            Command::Study {
                name,
                common,
                ga,
                threads,
                points,
                csv,
                json,
            } => {
                let kind = Study::from_name(&name).map_err(|e| e.to_string())?;
                let (d, tr) = load_design(&common)?;
                let all = kind.points(&d, &ga.settings());
                let indices: Vec<usize> = points.unwrap_or_else(|| (0..all.len()).collect());
                if let Some(bad) = indices.iter().find(|&&i| i >= all.len()) {
                    return Err(format!(
                        "--points: {bad} is out of range; this study has points 0..{}",
                        all.len()
                    ));
                }
                let k = threads
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
                    .clamp(1, 64);
                let bar = indicatif::ProgressBar::new(indices.len() as u64);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(
                        "{bar:40} {pos}/{len} points  {elapsed}",
                    )
                    .map_err(|e| e.to_string())?,
                );
                let next = AtomicUsize::new(0);
                let results: Mutex<Vec<Option<Result<study::PointResult, String>>>> =
                    Mutex::new(vec![None; indices.len()]);
                let started = std::time::Instant::now();
                std::thread::scope(|scope| {
                    for _ in 0..k {
                        scope.spawn(|| loop {
                            let slot = next.fetch_add(1, Ordering::SeqCst);
                            let Some(&i) = indices.get(slot) else { break };
                            let r = study::run_point(&all[i], &tr).map_err(|e| e.to_string());
                            if let Ok(mut v) = results.lock() {
                                v[slot] = Some(r);
                            }
                            bar.inc(1);
                        });
                    }
                });
                bar.finish_and_clear();
                let elapsed = started.elapsed().as_secs_f64();
                let results = results
                    .into_inner()
                    .map_err(|_| "a study thread panicked".to_string())?;
                let mut done = Vec::with_capacity(results.len());
                for r in results {
                    done.push(r.ok_or("a study point did not run")??);
                }
                let table = kind.table(&done);
                if let Some(p) = &csv {
                    std::fs::write(p, table.to_csv())
                        .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                }
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&table).map_err(|e| e.to_string())?
                    );
                } else {
                    let evals: u64 = done.iter().map(|r| r.evaluations).sum();
                    println!(
                        "study {} ({}): {} points, {evals} laps, {elapsed:.1} s on {k} threads",
                        table.study,
                        table.method,
                        done.len()
                    );
                    print!("{}", table.to_csv());
                    for f in &table.findings {
                        println!("• {f}");
                    }
                }
                Ok(())
            }
            Command::Track {
                command: TrackCommand::Info { track, json },
            } => {
                let t = load_track(&track, None)?;
                let s = t.summary();
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&s).map_err(|e| e.to_string())?
                    );
                } else {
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
                    println!("corners    {}", s.corners.len());
                    for c in &s.corners {
                        println!(
                            "  {:<5} {:>7.1}–{:<7.1} m  min R {:>6.1} m at {:>7.1} m  {:>+7.1}°",
                            c.hand, c.start_m, c.end_m, c.min_radius_m, c.apex_m, c.angle_deg
                        );
                    }
                }
                Ok(())
            }
            Command::Motor {
                command: MotorCommand::List,
            } => {
                for m in motor::catalogue() {
                    println!("{:<26} {}", m.id, m.name);
                }
                Ok(())
            }
            Command::Motor {
                command:
                    MotorCommand::Map {
                        motor: id,
                        csv,
                        json,
                        bus_voltage,
                    },
            } => {
                let spec = motor::find(&id).map_err(|e| e.to_string())?;
                let m = Motor::new(spec).map_err(|e| e.to_string())?;
                let u = bus_voltage.unwrap_or(m.spec.rated_voltage_v);
                if !(u.is_finite() && u > 0.0) {
                    return Err(format!(
                        "--bus-voltage {u}: must be a positive number of volts"
                    ));
                }
                let map = m.efficiency_map(u, 41, 41);
                if json {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&map).map_err(|e| e.to_string())?
                    );
                } else if csv {
                    print!("{}", map.to_csv());
                } else {
                    println!(
                        "{} at {u} V: model no-load {:.0} rpm, rated-torque speed {:.0} rpm",
                        m.spec.name,
                        m.model_no_load_rpm(),
                        m.model_rated_rpm()
                    );
                    let sub = map.efficiency_map_text();
                    print!("{sub}");
                }
                Ok(())
            }
        }
    }

    /// Text rendering of a map (rows of speed, columns of torque, efficiency in %).
    trait MapText {
        fn efficiency_map_text(&self) -> String;
    }
    impl MapText for motor::EfficiencyMap {
        fn efficiency_map_text(&self) -> String {
            use std::fmt::Write;
            let mut s = String::from("  rpm \\ N·m");
            let cols: Vec<usize> = (0..self.torques_nm.len()).step_by(5).collect();
            for &j in &cols {
                let _ = write!(s, "{:>6.2}", self.torques_nm[j]);
            }
            s.push('\n');
            for i in (0..self.speeds_rpm.len()).step_by(4) {
                let _ = write!(s, "  {:>9.0}", self.speeds_rpm[i]);
                for &j in &cols {
                    match self.efficiency[i][j] {
                        Some(e) => {
                            let _ = write!(s, "{:>6.1}", e * 100.0);
                        }
                        None => s.push_str("     ·"),
                    }
                }
                s.push('\n');
            }
            s
        }
    }

    pub fn main() -> std::process::ExitCode {
        let cli = Cli::parse();
        match run(cli) {
            Ok(()) => std::process::ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                std::process::ExitCode::FAILURE
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
