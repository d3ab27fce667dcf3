#![cfg(not(target_arch = "wasm32"))]
//! How sure a plan is when a person drives it (docs/model.md#driven-by-a-person): with every
//! tolerance zero every sample is the plan itself; the same seed draws the same attempts;
//! the probability of running out of time comes with a Wilson interval that holds it; a
//! tight limit is missed and a generous one is not; bad tolerances are refused in words.

use mileage_studio::designs::builtin_design;
use mileage_studio::robustness::{robustness, wilson, RobustnessSettings, Tolerances};
use mileage_studio::{Design, Track};

fn shipped(id: &str) -> (Design, Track) {
    let d = builtin_design(id).unwrap();
    let t = Track::builtin(&d.track).unwrap();
    (d, t)
}

fn settings(samples: usize, tolerances: Tolerances) -> RobustnessSettings {
    RobustnessSettings {
        samples,
        seed: 7,
        tolerances,
    }
}

#[test]
fn with_every_tolerance_zero_every_sample_is_the_plan() {
    for id in ["battery_prototype", "battery_urban_concept"] {
        let (d, t) = shipped(id);
        let r = robustness(&d, &t, &settings(12, Tolerances::none())).unwrap();
        for s in &r.samples {
            assert_eq!(s.time_s.to_bits(), r.nominal.time_s.to_bits(), "{id}");
            assert_eq!(s.energy_j.to_bits(), r.nominal.energy_j.to_bits(), "{id}");
        }
        let missed = if r.nominal.time_limit_missed {
            1.0
        } else {
            0.0
        };
        assert_eq!(r.p_time_limit_missed, missed, "{id}");
        assert_eq!(r.score_quantiles[0], r.score_quantiles[4], "{id}");
    }
}

#[test]
fn the_same_seed_draws_the_same_attempts_and_the_interval_holds_the_estimate() {
    let (d, t) = shipped("battery_prototype");
    let s = settings(40, Tolerances::default());
    let a = robustness(&d, &t, &s).unwrap();
    let b = robustness(&d, &t, &s).unwrap();
    assert_eq!(a, b);
    let c = robustness(&d, &t, &RobustnessSettings { seed: 8, ..s }).unwrap();
    assert_ne!(a.samples, c.samples);
    let (lo, hi) = a.p_time_limit_missed_ci95;
    assert!(lo <= a.p_time_limit_missed && a.p_time_limit_missed <= hi);
    assert!(a.score_quantiles.windows(2).all(|w| w[0] <= w[1]));
    assert!(a.time_quantiles.windows(2).all(|w| w[0] <= w[1]));
    // The tolerances spread the attempt.
    assert!(a.time_quantiles[4] > a.time_quantiles[0]);
}

#[test]
fn a_tight_limit_is_missed_and_a_generous_one_is_not() {
    let (mut d, t) = shipped("battery_prototype");
    let plan_time = robustness(&d, &t, &settings(1, Tolerances::none()))
        .unwrap()
        .nominal
        .time_s;
    let tol = Tolerances {
        switch_m: 10.0,
        current_a: 0.2,
        start_delay_s: 3.0,
        mass_kg: 2.0,
        wind_m_s: 0.0,
    };
    d.event.attempt_time_limit_s = Some(plan_time + 0.5);
    let tight = robustness(&d, &t, &settings(40, tol)).unwrap();
    assert!(
        tight.p_time_limit_missed > 0.2,
        "{}",
        tight.p_time_limit_missed
    );
    assert!(
        tight.finding.contains("would run out of time"),
        "{}",
        tight.finding
    );
    d.event.attempt_time_limit_s = Some(plan_time + 600.0);
    let generous = robustness(&d, &t, &settings(40, tol)).unwrap();
    assert_eq!(generous.p_time_limit_missed, 0.0);
    assert!(
        generous.finding.starts_with("None of the 40"),
        "{}",
        generous.finding
    );
}

#[test]
fn the_wilson_interval_matches_its_closed_form() {
    let (lo, hi) = wilson(0, 20);
    assert_eq!(lo, 0.0);
    assert!((hi - 0.1611).abs() < 1e-3, "{hi}");
    let (lo, hi) = wilson(10, 100);
    assert!(
        (lo - 0.0552).abs() < 1e-3 && (hi - 0.1744).abs() < 1e-3,
        "{lo} {hi}"
    );
}

#[test]
fn bad_tolerances_are_refused_in_words() {
    let (d, t) = shipped("battery_prototype");
    let bad = Tolerances {
        current_a: -1.0,
        ..Tolerances::default()
    };
    let e = robustness(&d, &t, &settings(10, bad))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("current tolerance") && e.contains("from 0 to"),
        "{e}"
    );
    assert!(!e.contains('_'), "{e}");
    let e = robustness(&d, &t, &settings(0, Tolerances::default()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("samples"), "{e}");
}

#[test]
fn the_page_form_is_read_in_words_and_its_report_adds_up() {
    use mileage_studio::robustness::{histogram, RobustnessForm};
    let (d, t) = shipped("battery_prototype");
    let mut form = RobustnessForm::defaults();
    form.samples = "40".into();
    let s = form.settings(0.0).unwrap();
    assert_eq!(s.samples, 40);
    assert_eq!(s.tolerances, Tolerances::default());
    // An empty wind takes the design's gusts.
    assert_eq!(form.settings(2.5).unwrap().tolerances.wind_m_s, 2.5);
    let r = robustness(&d, &t, &s).unwrap();
    let v = r.view();
    assert_eq!(v.finding, r.finding);
    let total: usize = v.chart.time_bins.iter().map(|b| b.count).sum();
    assert_eq!(total, 40, "every attempt in a bar");
    let total: usize = v.chart.score_bins.iter().map(|b| b.count).sum();
    assert_eq!(total, 40);
    assert_eq!(v.chart.time_limit_s, r.time_limit_s);
    assert!(v
        .rows
        .iter()
        .any(|[w, f]| w == "over the time limit" && f.contains("95 % confidence")));
    assert_eq!(
        v.csv.lines().count(),
        41,
        "a header and one row per attempt"
    );
    let svg = mileage_studio::plot::robustness_svg(&v.chart, 640, 240).unwrap();
    assert!(svg.contains("the time limit") && svg.contains("as planned"));
    // Text that is not a number is refused naming the field, in words.
    form.current_a = "abc".into();
    let e = form.settings(0.0).unwrap_err().to_string();
    assert!(
        e.contains("current tolerance") && e.contains("“abc” is not a number"),
        "{e}"
    );
    assert!(!e.contains("ParseFloat") && !e.contains("Err("), "{e}");
    form.current_a = "0.5".into();
    form.samples = "12.5".into();
    let e = form.settings(0.0).unwrap_err().to_string();
    assert!(
        e.contains("number of samples") && e.contains("whole number"),
        "{e}"
    );
    // The histogram's edges: equal values make one bar, none make none.
    assert_eq!(histogram(&[3.0, 3.0], 12).len(), 1);
    assert!(histogram(&[], 12).is_empty());
    let h = histogram(&[0.0, 1.0, 2.0, 12.0], 12);
    assert_eq!(h.len(), 12);
    assert_eq!(h[0].count, 1);
    assert_eq!(h[11].count, 1);
    assert_eq!(h[11].to, 12.0);
}
