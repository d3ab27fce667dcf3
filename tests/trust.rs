#![cfg(not(target_arch = "wasm32"))]
//! Results a student can trust, natively (`mileage_studio::studio` and its `trust`
//! module): an invalid lap shows what is wrong instead of a score, a stale optimiser
//! result is refused, each track keeps its own rules and strategy (through a reload), a
//! pinned baseline is compared with the lap, and the lap's traces come out as CSV.

use mileage_studio::design::DEFAULT_DESIGN_JSON;
use mileage_studio::strategy::Strategy;
use mileage_studio::studio::{lap_verdict, OptimiserResult, Studio, TrackSource};
use mileage_studio::track::DEFAULT_TRACK;

const SILESIA: &str = "silesia-ring-2025";

fn silesia_text() -> String {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/silesia_ring_2025.csv");
    std::fs::read_to_string(p).expect("tracks/silesia_ring_2025.csv is in the repository")
}

fn score_row(s: &Studio) -> (String, bool) {
    let rows = s.result_rows().unwrap();
    let r = rows.iter().find(|r| r.key == "score").unwrap();
    (r.text.clone(), r.invalid)
}

#[test]
fn a_valid_lap_shows_its_score() {
    let mut s = Studio::default();
    s.simulate();
    let v = s.verdict().unwrap();
    assert!(v.valid, "{}", v.text);
    let (text, invalid) = score_row(&s);
    assert!(!invalid);
    assert!(text.ends_with(" km/m³"), "{text}");
}

#[test]
fn a_lap_over_the_time_limit_shows_by_how_much_instead_of_a_score() {
    let mut s = Studio::default();
    s.set_field("vehicle.drag_coefficient", 0.35).unwrap();
    let r = s.simulate().clone();
    assert!(r.completed && !r.feasible);
    let (text, invalid) = score_row(&s);
    eprintln!("drag 0.35: {text}");
    assert!(invalid);
    assert!(!text.contains("km/m³"), "{text}");
    let over = format!("{:.0} s over the 322.5 s limit", r.lap_time_s - 322.5);
    assert!(text.starts_with("No valid lap: lap "), "{text}");
    assert!(text.contains(&over), "{text} lacks {over}");
    // The figures derived from the score are not given either.
    let rows = s.result_rows().unwrap();
    assert!(rows.iter().all(|r| !r.text.contains("km/kWh")), "{rows:?}");
}

#[test]
fn a_lap_that_stops_says_where_and_what_to_do() {
    let mut s = Studio::default();
    s.set_track_text("silesia_ring_2025.csv", &silesia_text())
        .unwrap();
    // The one-section starter on Silesia: the car stops on the way.
    s.set_strategy(Strategy::starter(s.track().length_m))
        .unwrap();
    let r = s.simulate().clone();
    assert!(!r.completed);
    let (text, invalid) = score_row(&s);
    eprintln!("silesia import: {text}");
    assert!(invalid);
    let at = format!("the car stops at {:.0} m", r.distance_m);
    assert!(text.starts_with("No valid lap: "), "{text}");
    assert!(text.contains(&at), "{text} lacks {at}");
    assert!(text.contains("add a motoring section before it"), "{text}");
    let rows = s.result_rows().unwrap();
    let lap = rows.iter().find(|r| r.key == "lap time").unwrap();
    assert!(lap.text.starts_with("none: stopped at"), "{}", lap.text);
    assert!(!lap_verdict(&r).valid);
}

#[test]
fn an_optimiser_result_for_a_changed_design_is_refused_with_what_changed() {
    let mut s = Studio::default();
    s.begin_run();
    let result = OptimiserResult {
        strategy: s.design().strategy.clone(),
        gear_ratio: s.design().transmission.ratio_and_efficiency().unwrap().0,
        motor: s.design().motor_spec().unwrap().id,
    };
    // The strategy is what the optimiser searches: changing it does not make the run stale.
    assert!(s.add_section(1000.0, 100.0, 20.0).unwrap());
    assert_eq!(s.stale_text(), None);
    s.set_field("vehicle.drag_coefficient", 0.35).unwrap();
    let t = s.stale_text().expect("the design changed");
    eprintln!("{t}");
    assert!(
        t.contains("drag coefficient 0.") && t.contains("→ 0.35"),
        "{t}"
    );
    assert!(t.contains("Re-run the optimiser"), "{t}");
    let before = s.design_json();
    let e = s.apply_result(&result).unwrap_err().to_string();
    assert!(
        e.contains("changed since this optimiser run started"),
        "{e}"
    );
    assert_eq!(s.design_json(), before);
    // Back to the design the run started from: the result applies.
    s.undo();
    assert_eq!(s.stale_text(), None);
    s.apply_result(&result).unwrap();
    // Another track is a change too.
    s.begin_run();
    s.use_builtin_track(SILESIA).unwrap();
    assert!(s
        .stale_text()
        .unwrap()
        .contains("track synthetic-london-2016 → silesia-ring-2025"));
    // A new run from the current design is current again.
    s.begin_run();
    assert_eq!(s.stale_text(), None);
}

#[test]
fn the_verdict_on_an_optimiser_result_is_that_of_the_current_design() {
    let mut s = Studio::default();
    let r = OptimiserResult {
        strategy: s.design().strategy.clone(),
        gear_ratio: s.design().transmission.ratio_and_efficiency().unwrap().0,
        motor: s.design().motor_spec().unwrap().id,
    };
    assert!(s.result_verdict(&r).unwrap().valid);
    s.set_field("vehicle.drag_coefficient", 0.35).unwrap();
    let v = s.result_verdict(&r).unwrap();
    assert!(
        !v.valid && v.text.contains("over the 322.5 s limit"),
        "{}",
        v.text
    );
}

#[test]
fn each_track_brings_its_own_rules_and_edits_stay_with_the_track() {
    let mut s = Studio::default();
    assert_eq!(s.design().event.lap_time_limit_s, 322.5);
    s.use_builtin_track(SILESIA).unwrap();
    assert_eq!(s.design().event.lap_time_limit_s, 190.9);
    assert_eq!(s.design().event.laps, 11);
    let t = s.rules_text();
    assert!(
        t.contains("190.9 s, 11 laps") && t.contains("schto173"),
        "{t}"
    );
    // The imported file of the same track is the same track.
    s.use_builtin_track(DEFAULT_TRACK).unwrap();
    assert_eq!(s.design().event.lap_time_limit_s, 322.5);
    s.set_track_text("silesia_ring_2025.csv", &silesia_text())
        .unwrap();
    assert_eq!(s.design().event.lap_time_limit_s, 190.9);
    // An edit of the rules stays with its track.
    s.set_field("event.lap_time_limit_s", 200.0).unwrap();
    assert!(
        s.rules_text().contains("edited on this page"),
        "{}",
        s.rules_text()
    );
    s.use_builtin_track(DEFAULT_TRACK).unwrap();
    assert_eq!(s.design().event.lap_time_limit_s, 322.5);
    s.use_builtin_track(SILESIA).unwrap();
    assert_eq!(s.design().event.lap_time_limit_s, 200.0);
    // A track with no known rules keeps the design's and says so.
    let oval = "distance_m,elevation_m,curvature_per_m\n0,0,0.01\n300,0,0.01\n628.3,0,0.01\n";
    if s.set_track_text("oval.csv", oval).is_ok() {
        assert!(s.rules_text().contains("none known"), "{}", s.rules_text());
    }
}

#[test]
fn each_track_keeps_its_own_strategy_through_a_reload() {
    let mut s = Studio::default();
    let london = s.design().strategy.clone();
    assert_eq!(s.strategy_note(), None);
    s.set_track_text("silesia_ring_2025.csv", &silesia_text())
        .unwrap();
    let note = s
        .strategy_note()
        .expect("London's strategy does not fit Silesia");
    eprintln!("{note}");
    assert!(note.contains("does not fit this track") && note.contains("Run the optimiser"));
    // The starter in its place finishes the lap (it is not optimised).
    let lap = s.simulate().clone();
    eprintln!(
        "starter on Silesia: {:?} → {}",
        s.design().strategy,
        s.verdict().unwrap().text
    );
    assert!(lap.completed, "{:?}", lap.violations);
    // It finishes, but over Silesia's own limit: the note says both, in words.
    assert!(
        note.contains("it finishes the lap, but not within the rules (lap ")
            && note.contains("over the 190.9 s limit"),
        "{note}"
    );
    assert!(
        note.contains(
            "section 3: start 1485 m is out of range: it must be at least 0 and less than 1319.6 m"
        ),
        "{note}"
    );
    for code in ["`", "start_m", "[0,", "valid range"] {
        assert!(!note.contains(code), "{code} in {note}");
    }
    // The same track imported from its file: the note stays (the starter is still there).
    s.set_track_text("silesia_ring_2025.csv", &silesia_text())
        .unwrap();
    assert_eq!(s.strategy_note().as_deref(), Some(note.as_str()));
    s.use_builtin_track(SILESIA).unwrap();
    assert_eq!(s.strategy_note().as_deref(), Some(note.as_str()));
    // Back to London: its own strategy, not the starter.
    s.use_builtin_track(DEFAULT_TRACK).unwrap();
    assert_eq!(s.design().strategy, london);
    assert_eq!(s.strategy_note(), None);
    // A strategy made for Silesia comes back there, also after a reload.
    s.use_builtin_track(SILESIA).unwrap();
    let mut own = Strategy::starter(s.track().length_m);
    own.sections[0] = mileage_studio::strategy::Section::motor(0.0, 300.0, 28.0);
    s.set_strategy(own.clone()).unwrap();
    assert_eq!(s.strategy_note(), None);
    s.use_builtin_track(DEFAULT_TRACK).unwrap();
    let saved = s.saved_state();
    let mut r = Studio::open("", Some(&saved));
    assert_eq!(r.design().strategy, london);
    r.use_builtin_track(SILESIA).unwrap();
    assert_eq!(r.design().strategy, own);
    // Undo goes back to London with its strategy.
    assert!(r.undo());
    assert_eq!(r.track_source(), &TrackSource::default_track());
    assert_eq!(r.design().strategy, london);
}

#[test]
fn a_pinned_baseline_is_compared_with_the_lap_and_drawn_beneath_it() {
    let mut s = Studio::default();
    assert!(s.pin_baseline().is_err(), "no lap yet");
    let base = s.simulate().clone();
    let plain = s.traces_svg("position_m", 600, 400).unwrap();
    s.pin_baseline().unwrap();
    s.set_field("vehicle.vehicle_mass_kg", base_mass(&s) + 10.0)
        .unwrap();
    let now = s.simulate().clone();
    let rows = s.baseline_rows();
    let text = |k: &str| rows.iter().find(|r| r.key == k).unwrap().text.clone();
    eprintln!("{rows:?}");
    let d = now.km_per_m3 - base.km_per_m3;
    assert!(
        text("Δ score").starts_with(&format!("{d:+.1} km/m³")),
        "{}",
        text("Δ score")
    );
    assert!(text("Δ lap time").starts_with(&format!("{:+.1} s", now.lap_time_s - base.lap_time_s)));
    assert!(text("Δ hydrogen").starts_with(&format!(
        "{:+.3} g/lap",
        (now.hydrogen_kg - base.hydrogen_kg) * 1e3
    )));
    // The baseline is drawn: more lines than the lap alone (one per trace panel line).
    let with = s.traces_svg("position_m", 600, 400).unwrap();
    assert!(
        with.matches("<polyline").count() >= plain.matches("<polyline").count() + 4,
        "{} vs {}",
        with.matches("<polyline").count(),
        plain.matches("<polyline").count()
    );
    // An invalid lap has no Δ score.
    s.set_field("vehicle.drag_coefficient", 0.35).unwrap();
    s.simulate();
    assert!(s.baseline_rows()[0]
        .text
        .starts_with("none: this lap is not valid"));
    // On another track there is nothing to compare.
    s.use_builtin_track(SILESIA).unwrap();
    s.simulate();
    assert!(s.baseline_rows()[0].text.contains("another track"));
    s.clear_baseline();
    assert!(s.baseline_rows().is_empty());
}

fn base_mass(s: &Studio) -> f64 {
    s.design().vehicle.vehicle_mass_kg
}

#[test]
fn the_traces_come_out_as_csv_with_units_one_row_per_node() {
    let mut s = Studio::default();
    assert!(s.trace_csv().is_err(), "no lap yet");
    s.simulate();
    let csv = s.trace_csv().unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("position_m,"), "{header}");
    assert!(header.contains("speed_kmh"));
    assert_eq!(lines.count(), s.track().east_m.len());
    assert_eq!(csv, s.last_lap().unwrap().trace.as_ref().unwrap().to_csv());
}

#[test]
fn a_design_with_an_unchanged_run_is_never_stale_and_the_default_studio_has_no_run() {
    let s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    assert_eq!(s.stale_text(), None);
    assert!(s.run_changes().is_empty());
}

#[test]
fn a_study_point_without_a_valid_lap_says_so() {
    use mileage_studio::study::PointResult;
    let p = PointResult {
        label: "vehicle mass 115 kg".into(),
        params: vec![("vehicle_mass_kg", 115.0)],
        best: None,
        evaluations: 0,
        out_of_reach: None,
        bound_km_per_m3: None,
        gap_to_bound_pct: None,
        bound_refined: false,
        floor_km_per_m3: None,
        seeds: Vec::new(),
        battery: false,
        own: None,
    };
    let v = mileage_studio::studio::trust::point_verdict(&p);
    assert!(!v.valid);
    assert!(
        v.text.starts_with("No valid lap at vehicle mass 115 kg"),
        "{}",
        v.text
    );
    assert!(
        v.text.contains("the optimiser found no strategy"),
        "{}",
        v.text
    );
    // A point the fastest lap there can be rules out says why instead.
    let why = "no strategy can finish the lap: no lap can get past 769 m";
    let p = PointResult {
        out_of_reach: Some(why.into()),
        ..p
    };
    let v = mileage_studio::studio::trust::point_verdict(&p);
    assert!(!v.valid);
    assert!(v.text.ends_with(why), "{}", v.text);
}

/// A short GA (so a test can run several), unseeded.
fn short_ga() -> mileage_studio::optimize::GaSettings {
    mileage_studio::optimize::GaSettings {
        population: 24,
        generations: 12,
        polish_evaluations: 100,
        ..Default::default()
    }
}

#[test]
fn a_margin_of_zero_reproduces_the_results_from_before_the_margin() {
    use mileage_studio::optimize::Optimizer;
    let mut d = mileage_studio::Design::default_design();
    d.event.lap_time_margin_s = 0.0;
    let t = mileage_studio::Track::builtin(DEFAULT_TRACK).unwrap();
    let mut o = Optimizer::new(&d, &t, short_ga()).unwrap();
    let p = o.step(12);
    let b = o.best().expect("a feasible strategy");
    // The same GA run before the margin existed (same settings, same seed): 374 laps,
    // 81,492.85 J at 322.21 s of the 322.5 s limit, these bits.
    assert_eq!(p.evaluations, 374);
    assert_eq!(b.result.energy_j.hydrogen.to_bits(), 0x40f3e54d979eaa66);
    assert!(b.result.lap_time_s > 322.0 && b.result.lap_time_s <= 322.5);
}

#[test]
fn the_optimiser_and_the_bound_keep_the_margin() {
    use mileage_studio::optimize::bound::{self, BoundSettings};
    use mileage_studio::optimize::Optimizer;
    let d = mileage_studio::Design::default_design();
    let (limit, margin) = (d.event.lap_time_limit_s, d.event.lap_time_margin_s);
    assert!(margin > 0.0, "the default design keeps a margin");
    let t = mileage_studio::Track::builtin(DEFAULT_TRACK).unwrap();
    let sim = mileage_studio::Simulator::new(&d, &t).unwrap();
    assert_eq!(sim.target_time_s(), limit - margin);
    assert_eq!(sim.lap_time_limit_s(), limit);
    // The GA's best keeps the margin, and is judged at the limit.
    let mut o = Optimizer::new(&d, &t, short_ga()).unwrap();
    o.step(12);
    let b = o.best().expect("a feasible strategy");
    assert!(b.result.feasible && b.result.lap_time_limit_s == limit);
    assert!(
        b.result.lap_time_s <= limit - margin && b.result.lap_time_s > limit - margin - 1.0,
        "lap {} s against a target of {} s",
        b.result.lap_time_s,
        limit - margin
    );
    // Aiming at limit − margin is the same search as a limit that much lower with no
    // margin: the same laps, bit for bit.
    let mut lower = d.clone();
    lower.event.lap_time_limit_s = limit - margin;
    lower.event.lap_time_margin_s = 0.0;
    let mut o2 = Optimizer::new(&lower, &t, short_ga()).unwrap();
    o2.step(12);
    let b2 = o2.best().unwrap();
    assert_eq!(b2.strategy, b.strategy);
    assert_eq!(
        b2.result.energy_j.hydrogen.to_bits(),
        b.result.energy_j.hydrogen.to_bits()
    );
    // The bound likewise: solved for the target, it is the lower limit's bound.
    let mut sim = mileage_studio::Simulator::new(&d, &t).unwrap();
    let kept = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
    let mut sim2 = mileage_studio::Simulator::new(&lower, &t).unwrap();
    let low = bound::solve(&mut sim2, &BoundSettings::default()).unwrap();
    assert_eq!(kept.hydrogen_j.to_bits(), low.hydrogen_j.to_bits());
    assert!(kept.dp_lap_time_s <= limit - margin + 0.05);
    // A design that can make the limit but not the margin is told so by the bound.
    let fastest = sim.fastest_lap().lap_time_s;
    let mut tight = d.clone();
    tight.event.lap_time_limit_s = (fastest + 0.5 * margin).ceil();
    let mut sim3 = mileage_studio::Simulator::new(&tight, &t).unwrap();
    assert!(sim3.cannot_meet_time_limit().is_some());
    let e = bound::solve(&mut sim3, &BoundSettings::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains(&format!("meet {} s", tight.event.lap_time_limit_s - margin)),
        "{e}"
    );
}

#[test]
fn the_lap_time_says_how_much_of_the_margin_is_kept() {
    let ev = mileage_studio::Design::default_design().event;
    assert_eq!(ev.lap_time_margin_s, 5.0);
    assert_eq!(
        ev.lap_time_text(317.5),
        "317.5 s of 322.5 s, 5.0 s margin kept"
    );
    assert_eq!(
        ev.lap_time_text(310.0),
        "310.0 s of 322.5 s, 12.5 s to spare (the 5.0 s margin kept)"
    );
    assert_eq!(
        ev.lap_time_text(320.0),
        "320.0 s of 322.5 s, 2.5 s to spare: less than the 5.0 s margin the optimiser keeps"
    );
    assert_eq!(
        ev.lap_time_text(330.04),
        "330.0 s of 322.5 s: 7.5 s over the limit"
    );
    let mut none = ev.clone();
    none.lap_time_margin_s = 0.0;
    assert_eq!(none.lap_time_text(322.2), "322.2 s of 322.5 s");
    // On the page: next to the lap time, and in the rules.
    let mut s = Studio::default();
    s.simulate();
    let rows = s.result_rows().unwrap();
    let lap = rows.iter().find(|r| r.key == "lap time").unwrap();
    assert_eq!(
        lap.text,
        "310.0 s of 322.5 s, 12.5 s to spare (the 5.0 s margin kept)"
    );
    assert!(
        s.rules_text()
            .contains("aim at 317.5 s, keeping a 5.0 s margin below the limit"),
        "{}",
        s.rules_text()
    );
}

#[test]
fn a_lower_drag_is_worth_more_at_the_optimum_than_at_the_same_strategy() {
    use mileage_studio::optimize::GaSettings;
    use mileage_studio::studio::compare_at_optimum;
    let base = mileage_studio::Design::default_design();
    let mut low = base.clone();
    low.vehicle.drag_coefficient = 0.12;
    let t = mileage_studio::Track::builtin(DEFAULT_TRACK).unwrap();
    let c = compare_at_optimum(&base, &low, &t, &GaSettings::default()).unwrap();
    assert!(c.same_strategy);
    assert_eq!(c.changes, ["drag coefficient 0.18 → 0.12"]);
    // At the same strategy the lap is faster, and hardly more economical.
    let (driven, optimum) = (c.driven_delta_pct.unwrap(), c.optimum_delta_pct.unwrap());
    assert!(c.driven_delta_lap_s < -10.0, "{}", c.driven_delta_lap_s);
    assert!(driven.abs() < 2.0, "{driven} %");
    // Re-optimised, the slack becomes score: clearly more.
    assert!(optimum > driven + 3.0, "{optimum} % against {driven} %");
    // Both optima keep the margin, judged at the limit.
    for side in [&c.baseline, &c.current] {
        let r = side.optimum.as_ref().expect("an optimum");
        assert!(
            r.feasible && r.lap_time_s <= 322.5 - 5.0,
            "{}",
            r.lap_time_s
        );
    }
    assert!(
        c.sentence.starts_with(&format!(
            "At the same strategy the change (drag coefficient 0.18 → 0.12) shows {driven:+.1} %, because the lap got {:.1} s faster instead of more economical; re-optimised, it is worth {optimum:+.1} %",
            -c.driven_delta_lap_s
        )),
        "{}",
        c.sentence
    );
    assert!(c
        .sentence
        .ends_with("the optimiser turns the slack into score."));
    let keys: Vec<&str> = c.rows.iter().map(|r| r.key).collect();
    assert_eq!(
        keys,
        [
            "Δ as driven",
            "Δ at the optimum",
            "baseline's optimum",
            "this design's optimum"
        ]
    );
    eprintln!("{}\n{:#?}", c.sentence, c.rows);
}

#[test]
fn the_page_composes_the_comparison_from_its_worker_runs() {
    use mileage_studio::optimize::{GaSettings, Optimizer};
    let mut s = Studio::default();
    assert!(s
        .compare_refusal()
        .unwrap()
        .contains("pin a baseline first"));
    s.simulate();
    s.pin_baseline().unwrap();
    s.set_field("vehicle.drag_coefficient", 0.12).unwrap();
    s.simulate();
    assert_eq!(s.compare_refusal(), None);
    s.begin_compare();
    let t = s.track().clone();
    let best = |json: &str| {
        let d = mileage_studio::Design::from_json(json).unwrap();
        let mut o = Optimizer::new(
            &d,
            &t,
            GaSettings {
                population: 24,
                generations: 12,
                polish_evaluations: 100,
                ..Default::default()
            },
        )
        .unwrap();
        o.step(12);
        OptimiserResult::from(&o.best().unwrap())
    };
    let (b, n) = (
        best(&s.baseline_design_json().unwrap()),
        best(&s.design_json()),
    );
    let c = s.optimum_comparison(Some(&b), Some(&n)).unwrap();
    assert!(c.optimum_delta_pct.unwrap() > c.driven_delta_pct.unwrap());
    // Without a valid optimum for one side, it says so.
    let none = s.optimum_comparison(Some(&b), None).unwrap();
    assert!(
        none.sentence
            .contains("no strategy within the rules for this design"),
        "{}",
        none.sentence
    );
    // A design changed since the comparison started: refused, saying what changed.
    s.set_field("vehicle.vehicle_mass_kg", 110.0).unwrap();
    let e = s.optimum_comparison(Some(&b), Some(&n)).unwrap_err();
    assert!(
        e.user_message().contains("vehicle mass 100 → 110 kg"),
        "{e}"
    );
    assert_eq!(
        Studio::compare_progress_text(0, "generation 3 of 250"),
        "Re-optimising the baseline (1 of 2): generation 3 of 250"
    );
}
