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
    let n = table.columns.len();
    assert_eq!(
        &table.columns[n - 2..],
        ["bound_km_per_m3", "gap_to_bound_pct"]
    );
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with(",bound_km_per_m3,gap_to_bound_pct"));
    for (row, r) in table.rows.iter().zip(&res) {
        let (bound, gap) = (row[n - 2].expect("a bound"), row[n - 1].expect("a gap"));
        let km = r.best.as_ref().expect("a best").result.km_per_m3;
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
    assert_eq!(sections.rows[1].last(), Some(&Some(7.5)));
    // A point with a bound whose search found nothing is not taken for a design that
    // cannot finish.
    let unsolved = PointResult {
        gap_to_bound_pct: None,
        bound_km_per_m3: Some(315.26),
        ..point("a 16:1", 0.0)
    };
    let g: Vec<String> = Study::from_name("gear")
        .unwrap()
        .table(&[
            PointResult {
                bound_km_per_m3: None,
                gap_to_bound_pct: None,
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
            // be measured against (the cells are empty, not a made-up gap).
            let bound = table.rows[1].split_off(table.columns.len() - 2);
            assert_eq!(bound, [None, None]);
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
            "least hydrogen with 4 sections: 0.78 g per lap (246 km/m³), 3 fuel-cell power cycles",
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
            "best: m fuel cell active 8:1 with 245 km/m³",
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
    ];
    assert_eq!(cases.len(), STUDY_NAMES.len(), "one case per study");
    for (s, c, r, l, want) in &cases {
        let f = row_findings(*s, c, r, l);
        assert!(f.iter().any(|x| x == want), "{}: {f:?}", s.name());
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
