#![cfg(not(target_arch = "wasm32"))]
//! The robust plan (docs/model.md#a-robust-plan): the least margin a lap whose plan holds
//! the time limit in the share asked of the attempts drawn, found on the same scenarios for
//! every margin (the same seed gives the same plan), with what it costs; a plan that holds
//! already keeps the design's margin; a share out of range is refused in words.

mod common;

use common::{shipped, small_ga};
use mileage_studio::optimize::attempt::run_here;
use mileage_studio::robustness::{robust_plan, robustness, RobustnessSettings, Tolerances};

fn drawn(samples: usize) -> RobustnessSettings {
    RobustnessSettings {
        samples,
        seed: 3,
        tolerances: Tolerances::default(),
    }
}

#[test]
fn the_least_margin_that_holds_is_chosen_on_the_same_attempts_and_costs_energy() {
    let (d, t) = shipped("battery_prototype");
    let s = drawn(80);
    let rp = robust_plan(&d, &t, &small_ga(), &s, 0.9, &mut run_here).unwrap();
    assert!(rp.met, "{}", rp.finding);
    assert!(rp.robustness.p_time_limit_missed <= 0.1 + 1e-12);
    assert!(
        rp.base_p_time_limit_missed > 0.1,
        "the shipped plan misses more often"
    );
    assert!(rp.margin_s > rp.base_margin_s);
    // The chosen margin is the least of those tried that held; every smaller one failed.
    let holding = rp
        .candidates
        .iter()
        .filter(|c| !c.unplannable && c.p_time_limit_missed <= 0.1 + 1e-12);
    let least = holding.map(|c| c.margin_s).fold(f64::INFINITY, f64::min);
    assert_eq!(least, rp.margin_s);
    assert!(rp
        .candidates
        .iter()
        .filter(|c| c.margin_s < rp.margin_s)
        .all(|c| c.p_time_limit_missed > 0.1));
    // The chosen plan's Monte Carlo is the one reported, drawn again from the same seed.
    let mut chosen = d.clone();
    chosen.event.lap_time_margin_s = rp.margin_s;
    rp.plan.apply_to(&mut chosen);
    let again = robustness(&chosen, &t, &s).unwrap();
    assert_eq!(again.p_time_limit_missed, rp.robustness.p_time_limit_missed);
    // The margin costs energy, and the finding says how much.
    assert!(rp.margin_cost_pct > 0.0, "{}", rp.margin_cost_pct);
    assert!(
        rp.finding
            .contains(&format!("{:+.2} % energy", rp.margin_cost_pct)),
        "{}",
        rp.finding
    );
    // The same seed gives the same plan.
    let twice = robust_plan(&d, &t, &small_ga(), &s, 0.9, &mut run_here).unwrap();
    assert_eq!(twice.margin_s, rp.margin_s);
    assert_eq!(twice.candidates, rp.candidates);
    assert_eq!(twice.plan.strategy, rp.plan.strategy);
}

#[test]
fn a_plan_that_holds_already_keeps_the_design_margin() {
    let (d, t) = shipped("seed_urban_concept");
    let rp = robust_plan(&d, &t, &small_ga(), &drawn(40), 0.95, &mut run_here).unwrap();
    assert!(rp.met);
    assert_eq!(rp.margin_s, d.event.lap_time_margin_s);
    assert_eq!(rp.candidates.len(), 1);
    assert_eq!(rp.margin_cost_pct, 0.0);
    assert!(
        rp.finding.contains("no more margin is needed"),
        "{}",
        rp.finding
    );
}

#[test]
fn a_share_out_of_range_is_refused_in_words() {
    let (d, t) = shipped("seed_urban_concept");
    for hold in [0.2, 1.0, f64::NAN] {
        let e = robust_plan(&d, &t, &small_ga(), &drawn(10), hold, &mut run_here)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("share of attempts on time") && e.contains("from 0.5 to 0.999"),
            "{e}"
        );
    }
}

#[test]
fn the_share_as_typed_is_read_in_words() {
    use mileage_studio::robustness::parse_hold;
    assert_eq!(parse_hold("0.95").unwrap(), 0.95);
    assert_eq!(parse_hold(" 95 % ").unwrap(), 0.95);
    assert_eq!(parse_hold("99.9").unwrap(), 0.999);
    for bad in ["2", "40 %", "lots", "", "0.9999"] {
        let e = parse_hold(bad).unwrap_err().to_string();
        assert!(
            e.contains("share of attempts on time") && e.contains("not a share to plan for"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn the_robust_plan_is_used_in_the_studio_with_its_margin_as_one_edit() {
    use mileage_studio::studio::attempt::AttemptStrategies;
    use mileage_studio::studio::Studio;
    let (d, t) = shipped("seed_urban_concept");
    let rp = robust_plan(&d, &t, &small_ga(), &drawn(20), 0.95, &mut run_here).unwrap();
    let rows = rp.rows();
    assert_eq!(rows.len(), rp.candidates.len());
    assert!(rows[0][0].contains("(chosen)"), "{rows:?}");
    let mut s = Studio::new(mileage_studio::design::DEFAULT_DESIGN_JSON).unwrap();
    let strategies = AttemptStrategies {
        first_lap_strategy: rp.plan.first_lap_strategy.clone(),
        strategy: rp.plan.strategy.clone(),
        last_lap_strategy: rp.plan.last_lap_strategy.clone(),
        lap_time_margin_s: Some(7.5),
    };
    s.apply_attempt_plan(&serde_json::to_string(&strategies).unwrap())
        .unwrap();
    assert_eq!(s.design().event.lap_time_margin_s, 7.5);
    assert_eq!(s.design().strategy, rp.plan.strategy);
    assert_eq!(s.undo_label().as_deref(), Some("undo: use the robust plan"));
}

/// A start so late that no plannable margin holds: the margin grows until the car cannot
/// lap fast enough for it, then the search halves the interval below that margin (a margin
/// that can be planned may still hold there) and, when none holds, says so in words.
#[test]
fn below_a_margin_that_cannot_be_planned_the_search_halves_and_says_none_holds() {
    // The seed's car under a limit of 228 s: its fastest lap on the DP's grid takes 213.4 s,
    // so a margin past about 15 s a lap cannot be planned, while a start up to two minutes
    // late over its 8 laps asks for about 14 s a lap.
    let (mut d, t) = shipped("seed_urban_concept");
    d.event.lap_time_limit_s = 228.0;
    let s = RobustnessSettings {
        samples: 30,
        seed: 3,
        tolerances: Tolerances {
            start_delay_s: 120.0,
            ..Tolerances::default()
        },
    };
    let rp = robust_plan(&d, &t, &small_ga(), &s, 0.95, &mut run_here).unwrap();
    assert!(!rp.met, "{}", rp.finding);
    let c = &rp.candidates;
    let first_out = c
        .iter()
        .position(|c| c.unplannable)
        .unwrap_or_else(|| panic!("no margin too wide to plan: {c:?}"));
    let ceiling = c[first_out].margin_s;
    let widest_before = c[..first_out]
        .iter()
        .map(|c| c.margin_s)
        .fold(f64::MIN, f64::max);
    // After the first margin that cannot be planned, every margin tried lies between the
    // widest planned before it and it, and at least one of them is planned.
    let after = &c[first_out + 1..];
    assert!(!after.is_empty(), "no halving below {ceiling} s: {c:?}");
    for a in after {
        assert!(
            a.margin_s > widest_before && a.margin_s < ceiling,
            "{} s outside {widest_before}–{ceiling} s",
            a.margin_s
        );
    }
    assert!(after.iter().any(|a| !a.unplannable), "{c:?}");
    // None holds: every planned margin runs out of time in more than 5 % of the attempts.
    assert!(c
        .iter()
        .filter(|c| !c.unplannable)
        .all(|c| c.p_time_limit_missed > 0.05));
    assert!(
        rp.finding.contains("No margin makes the time limit hold")
            && rp.finding.contains("a wider margin cannot be planned"),
        "{}",
        rp.finding
    );
    // The design's own plan is what is kept.
    assert_eq!(rp.margin_s, d.event.lap_time_margin_s);
}
