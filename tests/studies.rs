#![cfg(not(target_arch = "wasm32"))]
//! The design studies: each returns a table with units in its columns, a subset of
//! points can be run, and the findings are computed from the rows.

mod common;

use common::design;
use mileage_studio::optimize::GaSettings;
use mileage_studio::study::{run_points, Study, STUDY_NAMES};
use mileage_studio::track::{Track, DEFAULT_TRACK};

fn quick() -> GaSettings {
    GaSettings {
        population: 30,
        generations: 25,
        polish_evaluations: 100,
        ..Default::default()
    }
}

#[test]
fn every_study_has_points_and_a_name() {
    let d = design();
    for name in STUDY_NAMES {
        let s = Study::from_name(name).unwrap();
        assert_eq!(s.name(), *name);
        // The cells study varies a battery pack: the seed's hydrogen car has none.
        if *name == "cells" {
            assert!(s.points(&d, &quick()).is_empty());
            let e = s.applies_to(&d).unwrap_err().to_string();
            assert!(e.contains("has no battery pack"), "{e}");
            continue;
        }
        assert!(!s.points(&d, &quick()).is_empty(), "{name}");
    }
    assert!(Study::from_name("colour")
        .unwrap_err()
        .to_string()
        .contains("sections, gear"));
    // The seed's sweeps: 3..8 sections; every catalogue motor with a transmission (not the
    // in-wheel ones) × 2 configurations × ratios 3..16.
    let geared = mileage_studio::motor::catalogue()
        .iter()
        .filter(|m| !m.in_wheel)
        .count();
    assert_eq!(geared, 5);
    assert_eq!(
        Study::from_name("sections")
            .unwrap()
            .points(&d, &quick())
            .len(),
        6
    );
    assert_eq!(
        Study::from_name("gear").unwrap().points(&d, &quick()).len(),
        geared * 2 * 14
    );
}

#[test]
fn a_subset_of_points_runs_and_tabulates_with_units() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let pts = Study::from_name("sensitivity")
        .unwrap()
        .points(&d, &quick());
    // Baseline and the two extreme masses.
    let idx = [0, 1, 4];
    let res = run_points(&pts, &idx, &t).unwrap();
    let table = Study::from_name("sensitivity").unwrap().table(&res);
    assert_eq!(table.rows.len(), 3);
    assert!(
        table.columns.iter().all(|c| c.contains('_')),
        "{:?}",
        table.columns
    );
    let change = |r: usize| table.rows[r][4].unwrap();
    assert_eq!(change(0), 0.0);
    assert!(change(1) < 0.0, "70 kg uses less hydrogen: {}", change(1));
    assert!(change(2) > 0.0, "135 kg uses more: {}", change(2));
    // The same change in the bounds (no search in it) agrees in sign, and with the
    // searched change to within the searches' gaps to their bounds.
    assert_eq!(table.columns[5], "bound_change_pct");
    let bound_change = |r: usize| table.rows[r][5].unwrap();
    assert_eq!(bound_change(0), 0.0);
    assert!(bound_change(1) < 0.0 && bound_change(2) > 0.0);
    for r in 1..3 {
        let gaps = res[0].gap_to_bound_pct.unwrap() + res[r].gap_to_bound_pct.unwrap();
        assert!(
            (change(r) - bound_change(r)).abs() < gaps.abs() + 0.1,
            "{}: searched {} %, bounds {} %",
            res[r].label,
            change(r),
            bound_change(r)
        );
    }
    let csv = table.to_csv();
    assert!(csv.starts_with("label,parameter_code,parameter_value,hydrogen_g"));
    assert_eq!(csv.lines().count(), 4);
    // Every point carries the bound it was searched from, and how far its best ended
    // from it: never below it beyond the bound's discretisation (0.07 % on this lap).
    // And its proven floor, which no point ever beats.
    let n = table.columns.len();
    assert_eq!(
        &table.columns[n - 3..],
        ["bound_km_per_m3", "gap_to_bound_pct", "floor_km_per_m3"]
    );
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with(",bound_km_per_m3,gap_to_bound_pct,floor_km_per_m3"));
    for (row, r) in table.rows.iter().zip(&res) {
        let (bound, gap) = (row[n - 3].expect("a bound"), row[n - 2].expect("a gap"));
        let km = r.best.as_ref().expect("a best").result.km_per_m3;
        let floor = row[n - 1].expect("a floor");
        assert!(
            km < floor && bound < floor,
            "{}: {km} km/m³ against a floor of {floor}",
            r.label
        );
        assert!(
            gap > -0.1 && bound > km * (1.0 - 0.001),
            "{}: {km} km/m³, bound {bound}, gap {gap} %",
            r.label
        );
        assert!(
            (100.0 * (bound / km - 1.0) - gap).abs() < 0.05 * gap.abs().max(0.1),
            "{}",
            r.label
        );
    }
    assert!(run_points(&pts, &[99], &t).is_err());
}

/// A point whose search ended far above its bound is named, with how far; points within
/// `SEARCH_SHORT_PCT` of theirs are not.
#[test]
fn a_point_whose_search_ended_far_from_its_bound_is_named() {
    use mileage_studio::study::{PointResult, SEARCH_SHORT_PCT};
    let point = |label: &str, gap: f64| PointResult {
        label: label.into(),
        params: vec![("gear_ratio", 12.0), ("hybrid", 1.0)],
        best: None,
        evaluations: 1,
        out_of_reach: None,
        bound_km_per_m3: Some(317.1),
        gap_to_bound_pct: Some(gap),
        bound_refined: false,
        floor_km_per_m3: None,
        seeds: Vec::new(),
        battery: false,
        own: None,
    };
    let short = |rs: &[PointResult]| -> Vec<String> {
        Study::from_name("gear")
            .unwrap()
            .table(rs)
            .findings
            .into_iter()
            .filter(|f| f.contains("than the least any strategy could"))
            .collect()
    };
    let within = [
        point("a 12:1", 0.6),
        point("a 11:1", SEARCH_SHORT_PCT - 0.1),
    ];
    assert!(short(&within).is_empty());
    let far = [
        point("a 12:1", 0.6),
        point("a 13:1", 7.5),
        point("a 14:1", 3.0),
    ];
    let f = short(&far);
    assert_eq!(f.len(), 1, "{f:?}");
    // Not in the sections study: there a point far above the design's one bound is what
    // that many sections can do, and its gap stays in the table only.
    let sections = Study::from_name("sections").unwrap().table(&far);
    assert!(!sections
        .findings
        .iter()
        .any(|f| f.contains("than the least any strategy could")));
    let row = &sections.rows[1];
    assert_eq!(row[row.len() - 2], Some(7.5));
    // A point whose bound was solved again on a finer grid (its search beat the first)
    // is named, in every study.
    let refined = PointResult {
        bound_refined: true,
        ..point("a 13:1", 0.05)
    };
    let named: Vec<String> = Study::from_name("sections")
        .unwrap()
        .table(&[point("a 12:1", 0.6), refined])
        .findings
        .into_iter()
        .filter(|f| f.contains("first estimate"))
        .collect();
    assert_eq!(
        named,
        ["at 1 of them (a 13:1) the best strategy used less than the DP's first estimate, so the estimate was solved again with half its speed and current steps: their bound and gap are from that finer grid"]
    );
    // A point with a bound whose search found nothing is not taken for a design that
    // cannot finish.
    let unsolved = PointResult {
        gap_to_bound_pct: None,
        floor_km_per_m3: None,
        bound_km_per_m3: Some(315.26),
        ..point("a 16:1", 0.0)
    };
    let g: Vec<String> = Study::from_name("gear")
        .unwrap()
        .table(&[
            PointResult {
                bound_km_per_m3: None,
                gap_to_bound_pct: None,
                floor_km_per_m3: None,
                ..point("a 3:1", 0.0)
            },
            unsolved,
        ])
        .findings
        .into_iter()
        .filter(|f| f.contains("the bound still allows"))
        .collect();
    assert_eq!(
        g,
        ["at 1 of them (a 16:1) the bound still allows up to 315.3 km/m³ (its DP finds a lap within the time limit) but the search with these sections found no valid strategy: the design is not ruled out there"]
    );
    assert!(
        f[0].starts_with("at 2 of them the best strategy found uses more than 2 % more hydrogen")
            && f[0].contains("the most: a 13:1, 7.5 % over a bound of 317.1 km/m³"),
        "{}",
        f[0]
    );
}

#[test]
fn breakdown_traction_and_regen_findings() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    for s in [
        Study::from_name("breakdown").unwrap(),
        Study::from_name("traction").unwrap(),
        Study::from_name("regen").unwrap(),
    ] {
        let pts = s.points(&d, &quick());
        let idx: Vec<usize> = (0..pts.len()).collect();
        let mut table = s.table(&run_points(&pts, &idx, &t).unwrap());
        assert!(!table.findings.is_empty(), "{}", s.name());
        if s == Study::from_name("regen").unwrap() {
            // The DP leaves regeneration out, so the regenerating point has no bound to
            // be measured against (the cells are empty, not a made-up gap); the proven
            // floor holds with regeneration, and is there.
            let bound = table.rows[1].split_off(table.columns.len() - 3);
            assert_eq!(bound[..2], [None, None]);
            assert!(bound[2].is_some_and(|f| f > 0.0), "{bound:?}");
        }
        assert!(
            table.rows.iter().flatten().all(|x| x.is_some()),
            "{}: {:?}",
            s.name(),
            table.rows
        );
    }
}

#[test]
fn a_point_searched_elsewhere_gives_the_same_result_and_bad_genes_are_refused() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let points = Study::from_name("sections").unwrap().points(&d, &quick());
    let p = &points[1];
    let here = mileage_studio::study::run_point(p, &t).unwrap();
    // A pool worker searches and sends back the genes; the collector re-simulates them.
    let found = mileage_studio::study::search_point(p, &t).unwrap();
    let genes = found.genes.clone().expect("a feasible best");
    let there = mileage_studio::study::point_result(p, &t, &found).unwrap();
    assert_eq!(here.best, there.best);
    assert_eq!(here.evaluations, there.evaluations);
    assert_eq!(here.gap_to_bound_pct, there.gap_to_bound_pct);
    let short = mileage_studio::study::PointSearch {
        genes: Some(genes[..genes.len() - 1].to_vec()),
        ..found
    };
    let e = mileage_studio::study::point_result(p, &t, &short).unwrap_err();
    assert!(e.to_string().contains("genes"), "{e}");
}

#[test]
fn study_progress_says_what_is_running() {
    use mileage_studio::study::progress_text;
    assert_eq!(
        progress_text(2, 11, &[(3, "mass 115 kg"), (4, "mass 120 kg")]),
        "2 of 11 points done · running point 4 of 11: mass 115 kg, point 5 of 11: mass 120 kg"
    );
    assert_eq!(
        progress_text(11, 11, &[]),
        "11 of 11 points done · finished"
    );
}

/// A study kind, its columns, rows and labels, and one finding it must give.
type Case = (
    Study,
    Vec<String>,
    Vec<Vec<Option<f64>>>,
    Vec<String>,
    &'static str,
);

#[test]
fn every_study_kind_has_findings_from_its_rows_and_infeasible_points_are_named() {
    use mileage_studio::study::row_findings;
    let cols = |c: &[&str]| c.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let labels = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let cases: Vec<Case> = vec![
        (
            Study::from_name("sections").unwrap(),
            cols(&["sections", "hydrogen_g", "km_per_m3", "power_cycles"]),
            vec![
                vec![Some(3.0), Some(0.80), Some(240.0), Some(2.0)],
                vec![Some(4.0), Some(0.78), Some(246.0), Some(3.0)],
                vec![Some(5.0), None, None, None],
            ],
            labels(&["3 sections", "4 sections", "5 sections"]),
            "least hydrogen with 4 sections: 0.7800 g per lap (246.0 km/m³), 3 fuel-cell power cycles",
        ),
        (
            Study::from_name("gear").unwrap(),
            cols(&["gear_ratio", "hybrid", "hydrogen_g", "km_per_m3"]),
            vec![
                vec![Some(6.0), Some(0.0), Some(0.8), Some(230.0)],
                vec![Some(8.0), Some(0.0), Some(0.75), Some(245.0)],
                vec![Some(6.0), Some(1.0), Some(0.9), Some(210.0)],
            ],
            labels(&[
                "m fuel cell active 6:1",
                "m fuel cell active 8:1",
                "m parallel hybrid 6:1",
            ]),
            "best: m fuel cell active 8:1 with 245.0 km/m³",
        ),
        (
            Study::from_name("sensitivity").unwrap(),
            cols(&[
                "parameter_code",
                "parameter_value",
                "hydrogen_g",
                "km_per_m3",
                "hydrogen_change_pct",
            ]),
            vec![
                vec![Some(0.0), None, Some(0.8), Some(240.0), Some(0.0)],
                vec![Some(1.0), Some(70.0), Some(0.72), Some(260.0), Some(-10.0)],
                vec![Some(3.0), Some(0.84), Some(0.84), Some(230.0), Some(5.0)],
            ],
            labels(&["baseline", "vehicle mass 70 kg", "DC-DC efficiency 84 %"]),
            "largest effect: vehicle mass 70 kg changes hydrogen by -10.0 % from the baseline",
        ),
        (
            Study::from_name("time-limit").unwrap(),
            cols(&["lap_time_limit_s", "hydrogen_g", "km_per_m3", "lap_time_s"]),
            vec![
                vec![Some(290.0), Some(0.9), Some(200.0), Some(289.0)],
                vec![Some(322.5), Some(0.8), Some(240.0), Some(322.0)],
            ],
            labels(&["limit 290 s", "limit 322.5 s"]),
            "from a 290 s to a 322 s limit, hydrogen goes from 0.90 g to 0.80 g per lap (-11.1 %)",
        ),
        (
            Study::from_name("supercap").unwrap(),
            cols(&[
                "supercap_max_j",
                "supercap_min_j",
                "required_capacity_j",
                "required_capacitance_f",
                "fuel_cell_power_w",
            ]),
            vec![vec![
                Some(9000.0),
                Some(-12100.0),
                Some(21100.0),
                Some(3.2),
                Some(400.0),
            ]],
            labels(&["optimum"]),
            "the lap needs 21100 J of usable storage: a supercapacitor of at least 3.20 F",
        ),
        (
            Study::from_name("regen").unwrap(),
            cols(&["regeneration", "hydrogen_g", "km_per_m3"]),
            vec![
                vec![Some(0.0), Some(0.8), Some(240.0)],
                vec![Some(1.0), Some(0.79), Some(242.0)],
            ],
            labels(&["mechanical braking", "regenerative braking"]),
            "least hydrogen with regenerative braking: 0.79 g per lap",
        ),
        (
            Study::from_name("traction").unwrap(),
            cols(&[
                "peak_tractive_n",
                "peak_at_m",
                "available_dry_n",
                "available_wet_n",
            ]),
            vec![vec![Some(120.0), Some(10.0), Some(700.0), Some(450.0)]],
            labels(&["optimum"]),
            "peak tractive force 120 N against 450 N available on a wet road: no wheel spin",
        ),
        (
            Study::from_name("breakdown").unwrap(),
            cols(&["energy_j", "share_of_hydrogen_pct"]),
            vec![
                vec![Some(50000.0), Some(52.0)],
                vec![Some(46000.0), Some(48.0)],
            ],
            labels(&["hydrogen → fuel-cell loss", "hydrogen → fuel-cell output"]),
            "the fuel cell loses 52.0 % of the hydrogen's energy",
        ),
        (
            Study::from_name("cells").unwrap(),
            cols(&["gear_ratio", "cells_series", "energy_wh", "km_per_kwh"]),
            vec![
                vec![Some(8.0), Some(12.0), Some(2.4), Some(550.0)],
                vec![Some(10.0), Some(12.0), Some(2.3), Some(570.0)],
                vec![Some(8.0), Some(6.0), None, None],
            ],
            labels(&[
                "12 cells in series 8:1",
                "12 cells in series 10:1",
                "6 cells in series 8:1",
            ]),
            "best: 12 cells in series 10:1 with 570.0 km/kWh",
        ),
        (
            Study::from_name("wind").unwrap(),
            cols(&[
                "wind_m_s",
                "from_deg",
                "hydrogen_g",
                "km_per_m3",
                "lap_time_s",
                "calm_plan_hydrogen_g",
                "calm_plan_km_per_m3",
                "calm_plan_lap_time_s",
                "calm_plan_meets_limit",
            ]),
            vec![
                vec![Some(0.0), Some(0.0), Some(0.8), Some(240.0), Some(320.0), Some(0.8), Some(240.0), Some(320.0), Some(1.0)],
                vec![Some(3.0), Some(90.0), Some(0.9), Some(216.0), Some(322.0), Some(0.95), Some(200.0), Some(330.0), Some(0.0)],
                vec![Some(3.0), Some(270.0), Some(0.82), Some(235.2), Some(321.0), Some(0.83), Some(232.8), Some(318.0), Some(1.0)],
                vec![Some(6.0), Some(0.0), Some(0.96), Some(200.0), Some(322.0), Some(1.0), Some(190.0), Some(335.0), Some(0.0)],
            ],
            labels(&["calm", "3 m/s from 90°", "3 m/s from 270°", "6 m/s from 0°"]),
            "the calm plan kept as it is misses the lap-time limit in a 3 m/s wind from 1 of 2 directions (90°): on such a day, re-plan; where it meets it, it scores -3.0 % against calm at worst (from 270°)",
        ),
    ];
    assert_eq!(cases.len(), STUDY_NAMES.len(), "one case per study");
    for (s, c, r, l, want) in &cases {
        let f = row_findings(*s, c, r, l);
        assert!(f.iter().any(|x| x == want), "{}: {f:?}", s.name());
        if s.name() == "wind" {
            for want in [
                "in a 3 m/s wind, re-optimised for the day, the score is -10.0 % against calm at worst (from 90°) and -2.0 % at best (from 270°)",
                "the calm plan kept as it is misses the lap-time limit in a 6 m/s wind from every direction swept: on such a day, re-plan",
            ] {
                assert!(f.iter().any(|x| x.starts_with(want)), "{want}: {f:?}");
            }
        }
        for x in &f {
            assert!(
                !x.contains('_') && !x.contains("Hybrid"),
                "{}: {x}",
                s.name()
            );
        }
    }
    let (s, c, r, l, _) = &cases[0];
    assert!(row_findings(*s, c, r, l)
        .contains(&"1 of 3 points found no feasible strategy: 5 sections".to_string()));
    // Nothing feasible: still a finding, saying so.
    let f = row_findings(
        Study::from_name("supercap").unwrap(),
        &cases[4].1,
        &[vec![None; 5]],
        &labels(&["optimum"]),
    );
    assert!(
        f.iter().any(|x| x.contains("no feasible strategy")),
        "{f:?}"
    );
}

#[test]
fn point_labels_use_human_names_and_units() {
    let d = design();
    let labels: Vec<String> = Study::from_name("sensitivity")
        .unwrap()
        .points(&d, &quick())
        .into_iter()
        .map(|p| p.label)
        .collect();
    for want in [
        "vehicle mass 70 kg",
        "DC-DC efficiency 84 %",
        "supercapacitor efficiency 80 %",
        "drag coefficient 0.14",
    ] {
        assert!(labels.iter().any(|l| l == want), "{want}: {labels:?}");
    }
    assert!(
        labels
            .iter()
            .all(|l| !l.contains('_') && !l.contains(" = ")),
        "{labels:?}"
    );
    let gear = Study::from_name("gear").unwrap().points(&d, &quick());
    assert!(gear
        .iter()
        .any(|p| p.label.contains("fuel cell active 3:1")));
    assert!(gear
        .iter()
        .all(|p| !p.label.contains("FuelCellActive") && !p.label.contains("ParallelHybrid")));
}

/// A study point runs the search `mileage optimize` runs on its design — seeded from the
/// design's own DP bound and stopped once converged — so it scores exactly what
/// optimising that design alone scores.
#[test]
fn a_point_scores_what_optimising_its_design_alone_scores() {
    use mileage_studio::optimize::bound::{self, BoundSettings};
    use mileage_studio::optimize::Optimizer;
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let ga = GaSettings {
        generations: 250,
        stall_generations: 10,
        ..quick()
    };
    let points = Study::from_name("sections").unwrap().points(&d, &ga);
    let p = &points[2];
    let found = mileage_studio::study::search_point(p, &t).unwrap();
    let (genes, evaluations) = (found.genes, found.evaluations);
    let mut o = Optimizer::new(&p.design, &t, p.ga.clone()).unwrap();
    let mut sim = mileage_studio::Simulator::new(&p.design, &t).unwrap();
    let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
    // The bound the point reports is its design's own.
    assert_eq!(found.bound_hydrogen_j, Some(b.hydrogen_j));
    assert!(o.seed_from_bound(&b) > 0);
    let progress = o.step(usize::MAX);
    assert!(progress.converged_at.is_some(), "{progress:?}");
    assert_eq!(genes.as_deref(), o.best_genes());
    assert_eq!(evaluations, progress.evaluations);
}

/// Sections whose hydrogen is within `NEAR_PCT` of the least are named as equal, with
/// the one that switches the fuel cell least among them; a clear winner gets no such line.
#[test]
fn sections_within_the_search_spread_are_named_with_the_fewest_cycles() {
    use mileage_studio::study::{row_findings, NEAR_PCT};
    let cols: Vec<String> = ["sections", "hydrogen_g", "km_per_m3", "power_cycles"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let labels: Vec<String> = (3..=6).map(|n| format!("{n} sections")).collect();
    let row = |n: f64, g: f64, c: f64| vec![Some(n), Some(g), Some(200.0 / g), Some(c)];
    let rows = vec![
        row(3.0, 0.700, 2.0),
        row(4.0, 0.6412, 3.0),
        row(5.0, 0.6400, 4.0),
        row(6.0, 0.6405, 5.0),
    ];
    let f = row_findings(Study::from_name("sections").unwrap(), &cols, &rows, &labels);
    assert_eq!(
        f[1],
        format!(
            "within {NEAR_PCT} % of the least, about the search's spread from seed to seed: 4 sections, 5 sections, 6 sections; the fewest fuel-cell power cycles among them: 4 sections (3)"
        )
    );
    let clear = vec![
        row(3.0, 0.700, 2.0),
        row(4.0, 0.640, 3.0),
        row(5.0, 0.660, 4.0),
    ];
    let f = row_findings(
        Study::from_name("sections").unwrap(),
        &cols,
        &clear,
        &labels[..3],
    );
    assert!(!f.iter().any(|l| l.starts_with("within")), "{f:?}");
}

// ---- Seeds, spread and choices (issue 22, §2 and §3) ----

use mileage_studio::design::Design;
use mileage_studio::study::{
    choose_point, row_findings, run_job, Answer, Job, PointResult, SeedResult, StudyOptions,
    StudyRun,
};

/// GA settings small enough for a test of the machinery (not of the figures).
fn tiny() -> GaSettings {
    GaSettings {
        population: 16,
        generations: 6,
        polish_evaluations: 30,
        ..Default::default()
    }
}

/// Every job of a run on `threads` threads, as the command line shares them (a search
/// waits for its point's bound).
fn run_on_threads(run: &mut StudyRun, threads: usize) {
    use std::sync::{Condvar, Mutex};
    let points = run.points().to_vec();
    let track = run.track().clone();
    let state = Mutex::new(run);
    let changed = Condvar::new();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let (job, start) = {
                    let mut g = state.lock().unwrap();
                    loop {
                        if let Some(j) = g.next_job() {
                            break (j, g.start(j.point()).cloned());
                        }
                        if g.finished() || g.running().is_empty() {
                            return;
                        }
                        g = changed.wait(g).unwrap();
                    }
                };
                let a = run_job(job, &points[job.point()], start.as_ref(), &track).unwrap();
                state.lock().unwrap().answer(job, a).unwrap();
                changed.notify_all();
            });
        }
    });
}

/// A sections study over 3–4 sections from two seeds: the bound once per point, a search
/// per seed, the same table (bit for bit, as JSON) whether the jobs run on one thread, on
/// two, or come back in another order with each point's start sent as JSON (as between
/// the page's workers).
#[test]
fn seeds_share_one_bound_and_the_table_is_the_same_however_the_jobs_ran() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let kind = Study::from_name("sections").unwrap();
    let options = StudyOptions {
        seeds: 2,
        range: Some([3.0, 4.0]),
        robust: Vec::new(),
    };
    let mut one = StudyRun::new(kind, &d, &t, &tiny(), options.clone()).unwrap();
    let mut answers: Vec<(Job, Answer)> = Vec::new();
    // Only the two bounds can start; their searches wait for them.
    let first = one.next_job().unwrap();
    assert_eq!(first, Job::Prepare { point: 0 });
    assert_eq!(one.next_job(), Some(Job::Prepare { point: 1 }));
    assert_eq!(one.next_job(), None, "searches wait for their bound");
    for j in [first, Job::Prepare { point: 1 }] {
        let a = one.run_here(j).unwrap();
        one.answer(j, a.clone()).unwrap();
        answers.push((j, a));
    }
    assert!(one.progress_text().starts_with("0 of 2 points done"));
    while let Some(j) = one.next_job() {
        assert!(matches!(j, Job::Search { .. }), "{j:?}");
        let a = one.run_here(j).unwrap();
        one.answer(j, a.clone()).unwrap();
        answers.push((j, a));
    }
    assert!(one.finished());
    // One bound per point, one search per point and seed.
    assert_eq!(answers.len(), 2 + 2 * 2);
    let table = one.table();
    let json = |t: &mileage_studio::study::Table| serde_json::to_string(t).unwrap();

    let mut two = StudyRun::new(kind, &d, &t, &tiny(), options.clone()).unwrap();
    run_on_threads(&mut two, 2);
    assert_eq!(json(&two.table()), json(&table), "two threads");

    // The answers in reverse order of the searches, each start through JSON.
    let mut other = StudyRun::new(kind, &d, &t, &tiny(), options).unwrap();
    for (j, a) in answers
        .iter()
        .filter(|(j, _)| matches!(j, Job::Prepare { .. }))
    {
        let Answer::Start(s) = a else { panic!() };
        let back = serde_json::from_str(&serde_json::to_string(s).unwrap()).unwrap();
        assert_eq!(&back, s, "a start survives JSON exactly");
        other.answer(*j, Answer::Start(back)).unwrap();
    }
    for (j, a) in answers
        .iter()
        .rev()
        .filter(|(j, _)| matches!(j, Job::Search { .. }))
    {
        other.answer(*j, a.clone()).unwrap();
    }
    assert_eq!(json(&other.table()), json(&table), "another order");

    // Seed 0 is the search a point gets alone (its GA settings' own seed).
    let p = &one.points()[1];
    let alone = mileage_studio::study::search_point(p, &t).unwrap();
    let Some((_, Answer::Search(s0))) = answers
        .iter()
        .find(|(j, _)| *j == Job::Search { point: 1, seed: 0 })
    else {
        panic!("seed 0 of point 1")
    };
    assert_eq!(&alone, s0);

    // The table: the best (least hydrogen over the seeds), the least and most of the
    // scores and of the charted power cycles, and every seed's figures.
    let col = |n: &str| {
        table
            .columns
            .iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n}: {:?}", table.columns))
    };
    for n in [
        "hydrogen_g_min",
        "hydrogen_g_max",
        "km_per_m3_min",
        "km_per_m3_max",
        "power_cycles_min",
        "power_cycles_max",
    ] {
        col(n);
    }
    assert_eq!(table.seeds, 2);
    for (r, row) in table.rows.iter().enumerate() {
        let (h, lo, hi) = (
            row[col("hydrogen_g")].unwrap(),
            row[col("hydrogen_g_min")].unwrap(),
            row[col("hydrogen_g_max")].unwrap(),
        );
        assert_eq!(h, lo, "the best is the least hydrogen");
        assert!(hi >= lo);
        assert_eq!(row[col("km_per_m3")], row[col("km_per_m3_max")]);
        let seeds = &table.points[r].seeds;
        assert_eq!(seeds.len(), 2);
        assert_eq!(seeds.iter().map(|s| s.seed).collect::<Vec<_>>(), [1, 2]);
        let hs: Vec<f64> = seeds.iter().map(|s| s.hydrogen_g.unwrap()).collect();
        assert_eq!(hs.iter().copied().fold(f64::INFINITY, f64::min), lo);
        assert_eq!(hs.iter().copied().fold(f64::NEG_INFINITY, f64::max), hi);
        assert!(table.points[r].strategy.is_some());
    }
    assert!(json(&table).contains("\"seeds\":[{\"seed\":1"));
    // The bound, the gap and the floor stay the last three columns.
    let n = table.columns.len();
    assert_eq!(
        &table.columns[n - 3..],
        ["bound_km_per_m3", "gap_to_bound_pct", "floor_km_per_m3"]
    );
    assert!(
        table
            .findings
            .iter()
            .any(|f| f.contains("of the most its proven floor allows")),
        "{:?}",
        table.findings
    );
    assert!(
        table.findings.iter().any(|f| f.starts_with(
            "each point is the best of 2 searches from different random seeds (the GA's seeds 1–2)"
        )),
        "{:?}",
        table.findings
    );
    // The design's own value: the optimiser's four sections, on that row.
    let c = table.current.clone().expect("marked");
    assert_eq!((c.x, c.row), (4.0, Some(1)));
    assert_eq!(c.text, "the optimiser's setting: 4 sections");
    // 4 sections beat 3: the best is the top of the swept range, said so, and the range
    // offered further.
    assert!(
        table.findings.iter().any(|f| f.starts_with(
            "the best, 4 sections, is at the edge of the swept range (3 sections to 4 sections)"
        )),
        "{:?}",
        table.findings
    );
    let e = table.extension.clone().expect("an offer to sweep further");
    assert_eq!(e.range, [3.0, 8.0]);
    assert_eq!(
        e.text,
        "Sweep section counts from 3 sections to 8 sections and run again"
    );
    assert_eq!(table.best_points, [1, 0]);
    assert!(table.usable);
}

#[test]
fn seeds_and_ranges_are_checked_in_words() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let gear = Study::from_name("gear").unwrap();
    let bad = |o: StudyOptions| {
        StudyRun::new(gear, &d, &t, &tiny(), o)
            .expect_err("refused")
            .user_message()
    };
    let e = bad(StudyOptions {
        seeds: 0,
        ..Default::default()
    });
    assert_eq!(e, "A study searches each point from 1 to 10 seeds, not 0");
    let e = bad(StudyOptions {
        range: Some([3.0, 45.0]),
        ..Default::default()
    });
    assert!(
        e.contains("3:1") && e.contains("45:1") && e.contains("1:1 and 30:1"),
        "{e}"
    );
    assert!(!e.contains('`') && !e.contains('['), "{e}");
    let e = StudyRun::new(
        Study::from_name("sensitivity").unwrap(),
        &d,
        &t,
        &tiny(),
        StudyOptions {
            range: Some([1.0, 2.0]),
            ..Default::default()
        },
    )
    .err()
    .unwrap()
    .user_message();
    assert!(e.contains("sweeps no range"), "{e}");
    // Up to 20:1: 18 ratios per motor and configuration, labelled as people write them.
    let p = gear.points_in(&d, &tiny(), Some([3.0, 20.0])).unwrap();
    let geared = mileage_studio::motor::catalogue()
        .iter()
        .filter(|m| !m.in_wheel)
        .count();
    assert_eq!(p.len(), geared * 2 * 18);
    assert!(p.iter().any(|p| p.label.ends_with(" 20:1")));
    assert_eq!(StudyOptions::default().seeds, 3);
    // The design's own value on the gear chart: its 7.5:1.
    let (x, text) = gear.current(&d, &tiny()).unwrap();
    assert_eq!(x, 7.5);
    assert!(text.starts_with("this design: 7.5:1 ("), "{text}");
}

/// A seeded point result made by hand: its seeds' hydrogen (g), none for a seed that
/// found nothing.
fn seeded(
    label: &str,
    params: Vec<(&'static str, f64)>,
    hydrogen_g: &[Option<f64>],
) -> PointResult {
    PointResult {
        label: label.into(),
        params,
        seeds: hydrogen_g
            .iter()
            .enumerate()
            .map(|(k, h)| SeedResult {
                seed: 1 + k as u64,
                evaluations: 10,
                best: None,
                hydrogen_g: *h,
                km_per_m3: h.map(|h| 200.0 / h),
            })
            .collect(),
        ..Default::default()
    }
}

/// Rows with the seeds' ranges: the findings that compare two points say whether the
/// difference exceeds the spread, in the words of the issue.
#[test]
fn findings_that_compare_points_respect_the_seeds_spread() {
    let cols = |c: &[&str]| c.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let labels = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let gear = Study::from_name("gear").unwrap();
    let c = cols(&[
        "gear_ratio",
        "hybrid",
        "km_per_m3",
        "km_per_m3_min",
        "km_per_m3_max",
    ]);
    let r = |x: f64, k: f64, lo: f64| vec![Some(x), Some(0.0), Some(k), Some(lo), Some(k)];
    let l = labels(&[
        "bg95 fuel cell active 11:1",
        "bg95 fuel cell active 12:1",
        "koford fuel cell active 11:1",
        "koford fuel cell active 12:1",
    ]);
    let rows = vec![
        r(11.0, 312.2, 310.9),
        r(12.0, 313.1, 312.8),
        r(11.0, 300.0, 299.9),
        r(12.0, 298.0, 297.9),
    ];
    let f = row_findings(gear, &c, &rows, &l);
    assert!(
        f.contains(&"bg95 fuel cell active: best at 12:1, 313.1 km/m³ (seeds 312.8–313.1), but 11:1's 312.2 is within the search's spread".to_string()),
        "{f:?}"
    );
    assert!(
        f.contains(&"koford fuel cell active: best at 11:1, 300.0 km/m³ (seeds 299.9–300.0); 12:1's 298.0 is 2.0 km/m³ lower, more than the search's spread (0.1)".to_string()),
        "{f:?}"
    );
    assert!(f[0].starts_with("best: bg95 fuel cell active 12:1 with 313.1 km/m³ (seeds 312.8–313.1); koford fuel cell active 11:1's 300.0 is"), "{f:?}");
    // Without the ranges (one seed's table) nothing is claimed about the spread.
    let f1 = row_findings(
        gear,
        &c[..3],
        &rows.iter().map(|x| x[..3].to_vec()).collect::<Vec<_>>(),
        &l,
    );
    assert!(f1.iter().all(|x| !x.contains("spread")), "{f1:?}");

    // Two curves on top of each other are named.
    let twin = vec![
        r(11.0, 300.0, 299.9),
        r(12.0, 298.0, 297.9),
        r(11.0, 300.2, 299.9),
        r(12.0, 298.1, 297.9),
    ];
    let f = row_findings(
        gear,
        &c,
        &twin,
        &labels(&["a x 11:1", "a x 12:1", "b y 11:1", "b y 12:1"]),
    );
    assert!(f.contains(&"a x and b y score the same within 0.1 % at every ratio both finish: their curves lie on top of each other".to_string()), "{f:?}");

    // Sections: the counts within the spread of the least are equal, the fewest cycles
    // among them named.
    let sections = Study::from_name("sections").unwrap();
    let c = cols(&[
        "sections",
        "hydrogen_g",
        "power_cycles",
        "hydrogen_g_min",
        "hydrogen_g_max",
    ]);
    let r = |n: f64, g: f64, hi: f64, cy: f64| vec![Some(n), Some(g), Some(cy), Some(g), Some(hi)];
    let rows = vec![
        r(3.0, 0.700, 0.702, 2.0),
        r(4.0, 0.6410, 0.6420, 3.0),
        r(5.0, 0.6400, 0.6415, 4.0),
        r(6.0, 0.6430, 0.6431, 5.0),
    ];
    let l = labels(&["3 sections", "4 sections", "5 sections", "6 sections"]);
    let f = row_findings(sections, &c, &rows, &l);
    assert_eq!(f[0], "least hydrogen with 5 sections: 0.6400 g per lap (seeds 0.6400–0.6415), 4 fuel-cell power cycles");
    assert_eq!(f[1], "within the search's spread of the least (its seeds' range or theirs covers the difference): 4 sections, 5 sections; the fewest fuel-cell power cycles among them: 4 sections (3)");

    // Sensitivity: the largest effect against the baseline, and the effects the search
    // cannot tell from it.
    let sens = Study::from_name("sensitivity").unwrap();
    let c = cols(&[
        "parameter_code",
        "hydrogen_g",
        "hydrogen_change_pct",
        "hydrogen_g_min",
        "hydrogen_g_max",
    ]);
    let r = |g: f64, hi: f64, ch: f64| vec![Some(1.0), Some(g), Some(ch), Some(g), Some(hi)];
    let rows = vec![
        r(0.640, 0.642, 0.0),
        r(0.700, 0.701, 9.4),
        r(0.641, 0.641, 0.2),
    ];
    let l = labels(&["baseline", "vehicle mass 135 kg", "DC-DC efficiency 93 %"]);
    let f = row_findings(sens, &c, &rows, &l);
    assert!(f.contains(&"largest effect: vehicle mass 135 kg changes hydrogen by +9.4 % from the baseline (more than the search's spread)".to_string()), "{f:?}");
    assert!(f.contains(&"within the search's spread of the baseline (the change is no larger than the seeds' range): DC-DC efficiency 93 %".to_string()), "{f:?}");

    // Every finding of a seeded table (here regeneration) reads in words.
    let regen = Study::from_name("regen").unwrap();
    let t = regen.table(&[
        seeded(
            "mechanical braking",
            vec![("regeneration", 0.0)],
            &[Some(0.640), Some(0.642)],
        ),
        seeded(
            "regenerative braking",
            vec![("regeneration", 1.0)],
            &[Some(0.641), None],
        ),
    ]);
    // No laps in these hand-made results: the table has no figures, but says what the
    // seeds found.
    assert!(
        t.findings
            .iter()
            .any(|f| f.contains("differs by up to 0.31 % (mechanical braking)")),
        "{:?}",
        t.findings
    );
}

/// "Use this point": a gear ratio becomes the nearest tooth counts of the design's chain
/// (its 8:1 planetary gearbox kept), a motor its catalogue entry, a section count the
/// optimiser's setting; one edit, which Undo takes back; refused when the design changed.
#[test]
fn a_study_point_goes_into_the_design_as_one_edit_that_undo_takes_back() {
    use mileage_studio::studio::{Studio, StudyRunInfo};
    use mileage_studio::track::TrackSource;
    let d = design();
    let gear = Study::from_name("gear").unwrap();
    let points = gear.points(&d, &tiny());
    let i = points
        .iter()
        .position(|p| p.label == "bg95x80-class fuel cell active 12:1")
        .unwrap();
    let c = choose_point(gear, &d, &tiny(), None, i, None).unwrap();
    let chain = &c.design.transmission.stages[1];
    assert_eq!(
        (chain.driving_teeth, chain.driven_teeth),
        (Some(16), Some(24))
    );
    assert_eq!(c.design.transmission.stages[0].ratio, Some(8.0));
    assert_eq!(
        c.design.transmission.ratio_and_efficiency().unwrap(),
        d.transmission
            .ratio_and_efficiency()
            .map(|(_, e)| (12.0, e))
            .unwrap()
    );
    assert!(c.notes.iter().any(|n| n.starts_with("gear ratio 12:1: the roller chain to the freehub's 16 → 24 teeth (driving → driven) with the 8:1 Dunkermotoren PLG 80 planetary gearbox: 12:1 overall (whole teeth from 9 to 60 considered)")), "{:?}", c.notes);
    assert!(
        c.notes
            .contains(&"configuration fuel cell active".to_string()),
        "{:?}",
        c.notes
    );
    // 3:1 needs a chain that gears up: 24 → 9 (the 16-tooth sprocket cannot give it).
    let three = points
        .iter()
        .position(|p| p.label == "bg95x80-class fuel cell active 3:1")
        .unwrap();
    let c3 = choose_point(gear, &d, &tiny(), None, three, None).unwrap();
    let chain = &c3.design.transmission.stages[1];
    assert_eq!(
        (chain.driving_teeth, chain.driven_teeth),
        (Some(24), Some(9))
    );
    // Not a choice: the lap-time limit is the event's.
    let e = choose_point(
        Study::from_name("time-limit").unwrap(),
        &d,
        &tiny(),
        None,
        0,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("not choices for the design"), "{e}");

    let mut s = Studio::default();
    let run = |name: &str| StudyRunInfo {
        name: name.into(),
        design: Design::default_design().to_json(),
        track: TrackSource::default_track(),
        settings: tiny(),
        options: StudyOptions::default(),
    };
    let before = s.design_json();
    let koford = points
        .iter()
        .position(|p| p.label.starts_with("koford") && p.label.ends_with("parallel hybrid 13:1"))
        .unwrap();
    let text = s.use_study_point(&run("gear"), koford, None).unwrap();
    assert!(
        text.starts_with("Used koford-129h169t parallel hybrid 13:1: "),
        "{text}"
    );
    assert!(text.contains("motor koford-129h169t"), "{text}");
    assert!(text.contains("16 → 26 teeth"), "{text}");
    assert!(text.ends_with("Undo takes it back."), "{text}");
    assert_eq!(s.design().motor_spec().unwrap().id, "koford-129h169t");
    assert_eq!(
        s.design().transmission.ratio_and_efficiency().unwrap().0,
        13.0
    );
    assert!(s
        .undo_label()
        .unwrap()
        .contains("koford-129h169t parallel hybrid 13:1"));
    assert!(s.undo());
    assert_eq!(s.design_json(), before);
    assert!(!s.can_undo(), "one edit");

    // A section count: the optimiser's setting and the point's strategy.
    let sections = Study::from_name("sections").unwrap();
    let five = sections.points(&d, &tiny());
    let strategy =
        mileage_studio::study::run_point(&five[2], &Track::builtin(DEFAULT_TRACK).unwrap())
            .unwrap()
            .best
            .unwrap()
            .strategy;
    assert_eq!(s.optimiser_setup().sections, 4);
    let text = s
        .use_study_point(&run("sections"), 2, Some(&strategy))
        .unwrap();
    assert!(
        text.contains("the optimiser searches 5 sections (was 4)"),
        "{text}"
    );
    assert!(
        text.contains("the point's best strategy from the study"),
        "{text}"
    );
    assert_eq!(s.optimiser_setup().sections, 5);
    assert_eq!(s.optimiser_settings().sections, 5);
    assert_eq!(s.design().strategy, strategy);
    assert!(s.saved_state().contains("\"optimiser\":{\"sections\":5}"));
    assert!(s.undo());
    assert_eq!(s.optimiser_setup().sections, 4);
    assert_eq!(s.design_json(), before);
    assert!(s.redo());
    assert_eq!(s.optimiser_setup().sections, 5);
    // The optimiser's sections by hand: an edit too, checked in words.
    assert!(s
        .set_optimiser_sections(1)
        .unwrap_err()
        .to_string()
        .contains("2 to 20 sections"));
    s.set_optimiser_sections(6).unwrap();
    assert_eq!(
        s.undo_label().as_deref(),
        Some("undo: optimiser sections 6")
    );

    // After an edit of the design, the study's points are not its points any more.
    s.set_field("vehicle.vehicle_mass_kg", 90.0).unwrap();
    let e = s
        .use_study_point(&run("gear"), i, None)
        .unwrap_err()
        .user_message();
    assert!(
        e.starts_with("The design changed since the study ran (vehicle mass"),
        "{e}"
    );
}

/// Is the choice robust? Three candidates, each as designed and with mass, rolling
/// resistance and drag area ±20 %, and in words whether the best moves.
#[test]
fn the_robustness_check_says_whether_the_best_moves() {
    use mileage_studio::study::{Robustness, VARIATIONS};
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let run = StudyRun::new(
        Study::from_name("sections").unwrap(),
        &d,
        &t,
        &tiny(),
        StudyOptions {
            seeds: 1,
            range: None,
            robust: vec![2, 1],
        },
    )
    .unwrap();
    assert_eq!(run.points().len(), 2 * (VARIATIONS.len() + 1));
    let labels: Vec<&str> = run.points().iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels[0], "5 sections, as designed");
    assert!(
        labels[1].starts_with("5 sections, vehicle mass −20 % ("),
        "{labels:?}"
    );
    assert!(
        labels[6].starts_with("5 sections, drag area C_D·A +20 % ("),
        "{labels:?}"
    );
    assert_eq!(
        run.points()[1].design.vehicle.vehicle_mass_kg,
        0.8 * d.vehicle.vehicle_mass_kg
    );
    // Nothing run: said so, cell by cell.
    let r = Robustness::of("sections", vec!["a".into(), "b".into()], &vec![None; 14]);
    assert_eq!(
        r.findings,
        ["no candidate found a feasible strategy as designed"]
    );
    assert_eq!(r.cells[0], ["as designed", "not run", "not run"]);
    assert_eq!(r.header, ["variation", "a, km/m³", "b, km/m³"]);
}

/// The message of a point no strategy can drive says what holds the car, from the
/// track's own grade, not a climb a level track does not have.
#[test]
fn a_point_out_of_reach_says_what_holds_the_car_back_on_this_track() {
    use mileage_studio::study::Point;
    let maxon = |mut d: Design| {
        d.motor = mileage_studio::design::Component::Catalogue("maxon-ec90-flat-323772".into());
        d.transmission = mileage_studio::transmission::TransmissionSpec::single(3.0, 0.873, 0.0001);
        d
    };
    let why = |t: &Track, mass_kg: f64| {
        let mut d = maxon(design());
        d.vehicle.vehicle_mass_kg = mass_kg;
        let p = Point {
            label: "maxon 3:1".into(),
            design: d,
            ga: tiny(),
            params: vec![("gear_ratio", 3.0)],
        };
        mileage_studio::study::point_result(&p, t, &Default::default())
            .unwrap()
            .out_of_reach
            .expect("out of reach")
    };
    let london = why(
        &Track::builtin(DEFAULT_TRACK).unwrap(),
        design().vehicle.vehicle_mass_kg,
    );
    assert!(london.contains("where the road climbs"), "{london}");
    assert!(
        !london.contains("make the climb") && !london.contains('`'),
        "{london}"
    );
    // A level oval (and a car heavy enough for its rolling resistance to hold it): no
    // climb to speak of.
    let flat = why(&common::flat_oval(1200, 40.0), 1500.0);
    assert!(flat.contains("(on level road)"), "{flat}");
    assert!(flat.contains("N at the wheel against"), "{flat}");
    assert!(!flat.contains("climb"), "{flat}");
}

/// A point above its DP estimate is called out in the findings: the estimate is the
/// optimum on the DP's grid, not a proven bound (issue: the 7-section point at −0.155 %).
#[test]
fn points_above_their_dp_estimate_are_said_so() {
    use mileage_studio::study::row_findings;
    let columns: Vec<String> = [
        "sections",
        "hydrogen_g",
        "km_per_m3",
        "bound_km_per_m3",
        "gap_to_bound_pct",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows = vec![
        vec![Some(6.0), Some(0.63), Some(301.2), Some(301.4), Some(0.05)],
        vec![
            Some(7.0),
            Some(0.62),
            Some(301.86),
            Some(301.39),
            Some(-0.155),
        ],
    ];
    let labels = vec!["6 sections".to_string(), "7 sections".to_string()];
    let f = row_findings(
        Study::from_name("sections").unwrap(),
        &columns,
        &rows,
        &labels,
    );
    assert!(
        f.iter().any(|s| s.contains(
            "1 of 2 points score above their DP estimate, 7 sections by the most (0.15 %)"
        ) || s.contains(
            "1 of 2 points score above their DP estimate, 7 sections by the most (0.16 %)"
        )),
        "{f:?}"
    );
}
