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
    // The seed's sweeps: 3..8 sections; 3 motors × 2 configurations × ratios 3..16.
    assert_eq!(Study::Sections.points(&d, &quick()).len(), 6);
    assert_eq!(Study::Gear.points(&d, &quick()).len(), 3 * 2 * 14);
}

#[test]
fn a_subset_of_points_runs_and_tabulates_with_units() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let pts = Study::Sensitivity.points(&d, &quick());
    // Baseline and the two extreme masses.
    let idx = [0, 1, 4];
    let res = run_points(&pts, &idx, &t).unwrap();
    let table = Study::Sensitivity.table(&res);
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
    let csv = table.to_csv();
    assert!(csv.starts_with("label,parameter_code,parameter_value,hydrogen_g"));
    assert_eq!(csv.lines().count(), 4);
    assert!(run_points(&pts, &[99], &t).is_err());
}

#[test]
fn breakdown_traction_and_regen_findings() {
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    for s in [Study::Breakdown, Study::Traction, Study::Regen] {
        let pts = s.points(&d, &quick());
        let idx: Vec<usize> = (0..pts.len()).collect();
        let table = s.table(&run_points(&pts, &idx, &t).unwrap());
        assert!(!table.findings.is_empty(), "{}", s.name());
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
    let points = Study::Sections.points(&d, &quick());
    let p = &points[1];
    let here = mileage_studio::study::run_point(p, &t).unwrap();
    // A pool worker searches and sends back the genes; the collector re-simulates them.
    let (genes, evaluations) = mileage_studio::study::search_point(p, &t).unwrap();
    let genes = genes.expect("a feasible best");
    let there = mileage_studio::study::point_result(p, &t, Some(&genes), evaluations).unwrap();
    assert_eq!(here.best, there.best);
    assert_eq!(here.evaluations, there.evaluations);
    let short = &genes[..genes.len() - 1];
    let e = mileage_studio::study::point_result(p, &t, Some(short), evaluations).unwrap_err();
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
