#![cfg(not(target_arch = "wasm32"))]
//! Ahead or behind (docs/model.md#ahead-or-behind): from a checkpoint, the rest of the lap
//! re-planned for a car some seconds off the plan keeps what was driven before it, finishes
//! when the plan does (a flying lap at no less speed at the lap line), costs energy when
//! behind and saves some when ahead, says in words when the time cannot be made up, and
//! refuses a checkpoint or an offset it cannot use.

use mileage_studio::designs::builtin_design;
use mileage_studio::plan::recover::{default_positions, DEFAULT_OFFSETS_S};
use mileage_studio::plan::{plan, plan_html, plan_text, with_checkpoints};
use mileage_studio::sim::{LapStart, Violation};
use mileage_studio::{Simulator, Track};

#[test]
fn a_replan_keeps_the_driven_part_and_finishes_when_the_plan_does() {
    for id in ["seed_urban_concept", "battery_prototype"] {
        let d = builtin_design(id).unwrap();
        let t = Track::builtin(&d.track).unwrap();
        let positions = default_positions(t.length_m);
        let p = with_checkpoints(
            plan(&d, &t).unwrap(),
            &d,
            &t,
            &positions,
            &DEFAULT_OFFSETS_S,
        )
        .unwrap();
        assert_eq!(p.checkpoints.len(), 3, "{id}");
        let mut sim = Simulator::new(&d, &t).unwrap();
        let start = if sim.flying_laps() {
            LapStart {
                speed_mps: sim.flying_start(&d.strategy),
                pack: None,
            }
        } else {
            LapStart::default()
        };
        let planned = sim.simulate_from(&d.strategy, true, start);
        let ptr = planned.trace.as_ref().unwrap();
        let (px, pt) = (
            ptr.column("position_m").unwrap(),
            ptr.column("time_s").unwrap(),
        );
        let mut possible = 0;
        for c in &p.checkpoints {
            assert_eq!(c.cases.len(), 3);
            let mut costs = Vec::new();
            for r in &c.cases {
                assert!(
                    !r.change.is_empty() && !r.change.contains('_'),
                    "{}",
                    r.change
                );
                if !r.possible {
                    assert!(r.change.contains("cannot be made up"), "{}", r.change);
                    continue;
                }
                possible += 1;
                let lap = sim.simulate_from(&r.strategy, true, start);
                // On time against the plan, nothing else broken.
                assert!(lap.completed, "{id} {} m {} s", c.position_m, r.behind_s);
                assert!(
                    lap.lap_time_s <= planned.lap_time_s - r.behind_s + 1e-9,
                    "{id} {} m, {} s behind: {} s against {} s",
                    c.position_m,
                    r.behind_s,
                    lap.lap_time_s,
                    planned.lap_time_s - r.behind_s
                );
                assert!(
                    lap.violations
                        .iter()
                        .all(|v| matches!(v, Violation::LapTime { .. })),
                    "{:?}",
                    lap.violations
                );
                if sim.flying_laps() {
                    assert!(lap.lap_end_kmh >= planned.lap_end_kmh - 0.1);
                }
                // The same lap as the plan's up to the checkpoint.
                let tr = lap.trace.as_ref().unwrap();
                let (x, tm) = (
                    tr.column("position_m").unwrap(),
                    tr.column("time_s").unwrap(),
                );
                for i in 0..x.len().min(px.len()) {
                    if x[i] > c.position_m {
                        break;
                    }
                    assert_eq!(
                        (x[i], tm[i]),
                        (px[i], pt[i]),
                        "{id} before {} m",
                        c.position_m
                    );
                }
                let e = 100.0 * (lap.scored_energy_j / planned.scored_energy_j - 1.0);
                assert!((e - r.energy_change_pct).abs() < 1e-9);
                costs.push((r.behind_s, e));
            }
            // Behind costs energy, ahead saves some, and 10 s behind costs more than 5 s.
            for &(b, e) in &costs {
                if b > 0.0 {
                    assert!(e > 0.0, "{id} {} m: {b} s behind costs {e} %", c.position_m);
                } else {
                    assert!(e <= 0.0, "{id} {} m: {b} s ahead costs {e} %", c.position_m);
                }
            }
            if let (Some(a), Some(b)) = (
                costs.iter().find(|x| x.0 == 5.0),
                costs.iter().find(|x| x.0 == 10.0),
            ) {
                assert!(b.1 > a.1, "{id} {} m: {costs:?}", c.position_m);
            }
        }
        assert!(possible >= 6, "{id}: {possible} of 9 re-plans possible");
        let text = plan_text(&p);
        assert!(text.contains("ahead or behind"), "{text}");
        let html = plan_html(&p);
        assert!(html.contains("<section class=\"checkpoints\">"));
    }
}

#[test]
fn time_that_cannot_be_made_up_is_said_in_words() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let late = (0.8 * t.length_m).round();
    let p = with_checkpoints(plan(&d, &t).unwrap(), &d, &t, &[late], &[60.0]).unwrap();
    let r = &p.checkpoints[0].cases[0];
    assert!(!r.possible);
    assert!(
        r.change.starts_with("cannot be made up in this lap"),
        "{}",
        r.change
    );
    assert!(r.late_s > 0.0, "{}", r.late_s);
}

#[test]
fn a_checkpoint_or_an_offset_it_cannot_use_is_refused_in_words() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let p = plan(&d, &t).unwrap();
    let e = with_checkpoints(p.clone(), &d, &t, &[t.length_m + 10.0], &[5.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("checkpoint") && e.contains("before the braking"),
        "{e}"
    );
    let e = with_checkpoints(p, &d, &t, &[500.0], &[0.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("from -60 (ahead) to 60 (behind)"), "{e}");
}
