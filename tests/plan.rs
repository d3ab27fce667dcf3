#![cfg(not(target_arch = "wasm32"))]
//! The driver plan (docs/model.md#the-driver-plan): every action at a section's place, its
//! expected speed and time the simulated lap's there, a landmark in words, one plan for a
//! lap from rest and two (the grid's and the flying lap's) for flying laps; `mileage plan
//! --json` gives the keys the issue names.

use mileage_studio::designs::builtin_design;
use mileage_studio::plan::{plan, plan_text};
use mileage_studio::sim::LapStart;
use mileage_studio::strategy::Section;
use mileage_studio::{Simulator, Track};

#[test]
fn every_action_is_at_a_section_edge_and_expects_the_simulated_lap_there() {
    for id in [
        "seed_urban_concept",
        "battery_prototype",
        "hydrogen_prototype",
    ] {
        let d = builtin_design(id).unwrap();
        let t = Track::builtin(&d.track).unwrap();
        let p = plan(&d, &t).unwrap();
        let mut sim = Simulator::new(&d, &t).unwrap();
        let flying = sim.flying_laps();
        assert_eq!(p.laps.len(), if flying { 2 } else { 1 }, "{id}");
        for (k, lp) in p.laps.iter().enumerate() {
            let (s, r) = if flying && k == 0 {
                let s = d.first_lap_strategy.clone().unwrap_or(d.strategy.clone());
                let r = sim.simulate_from(&s, true, LapStart::default());
                (s, r)
            } else {
                (d.strategy.clone(), sim.simulate(&d.strategy, true))
            };
            assert!(lp.feasible, "{id} {}", lp.lap);
            assert_eq!(lp.lap_time_s, r.lap_time_s);
            let tr = r.trace.unwrap();
            let (x, time, v) = (
                tr.column("position_m").unwrap(),
                tr.column("time_s").unwrap(),
                tr.column("speed_kmh").unwrap(),
            );
            // Every section's start is an action, in lap order.
            let motors = s
                .sections
                .iter()
                .filter(|x| matches!(x, Section::Motor { .. }))
                .count();
            let on = lp.actions.iter().filter(|a| a.kind == "motor on").count();
            assert_eq!(on, motors, "{id} {}", lp.lap);
            assert!(lp
                .actions
                .windows(2)
                .all(|w| w[0].position_m <= w[1].position_m));
            for a in &lp.actions {
                // The first node at or after the action's place (nodes are one step apart,
                // about 1 m).
                let i = x.partition_point(|&xi| xi < a.position_m - 1e-9);
                let step = t.length_m / t.steps() as f64;
                assert!(
                    x[i] - a.position_m < step + 1e-9,
                    "{id}: {} m",
                    a.position_m
                );
                assert_eq!(a.expected_time_s, time[i], "{id} {}", a.text);
                assert_eq!(a.expected_speed_kmh, v[i], "{id} {}", a.text);
                assert!(!a.landmark.is_empty());
                let starts = s
                    .sections
                    .iter()
                    .any(|x| (x.start_m() - a.position_m).abs() < 1e-9);
                let ends = s.sections.iter().any(|x| match x {
                    Section::Motor {
                        start_m, length_m, ..
                    } => (start_m + length_m - a.position_m).abs() < 1e-9,
                    Section::Brake { .. } => false,
                });
                assert!(starts || (a.kind == "coast" && ends), "{id}: {}", a.text);
            }
        }
        let text = plan_text(&p);
        assert!(
            text.contains("expect ") && text.contains(" km/h at "),
            "{text}"
        );
    }
}

#[test]
fn landmarks_name_the_lap_line_the_corners_and_the_boards() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let p = plan(&d, &t).unwrap();
    let marks: Vec<&str> = p.laps[0]
        .actions
        .iter()
        .map(|a| a.landmark.as_str())
        .collect();
    assert_eq!(marks[0], "at the lap line");
    assert!(
        marks
            .iter()
            .any(|m| m.contains("corner ") && (m.contains("(left") || m.contains("(right"))),
        "{marks:?}"
    );
    assert!(
        p.laps[0].actions.last().unwrap().kind == "brake",
        "{marks:?}"
    );
}

#[cfg(feature = "cli")]
#[test]
fn plan_json_has_the_actions_keys() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mileage"))
        .args(["plan", "--json", "--design"])
        .arg(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("assets/designs/battery_prototype.json"),
        )
        .output()
        .expect("mileage runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let laps = v["laps"].as_array().unwrap();
    assert_eq!(laps.len(), 2);
    let a = &laps[1]["actions"][0];
    for key in [
        "position_m",
        "kind",
        "current_a",
        "landmark",
        "expected_speed_kmh",
        "expected_time_s",
    ] {
        assert!(!a[key].is_null(), "{key}: {a}");
    }
    // The ahead-or-behind table, a checkpoint's re-plans under `cases`.
    let c = &v["checkpoints"][0];
    for key in [
        "position_m",
        "landmark",
        "expected_time_s",
        "expected_speed_kmh",
    ] {
        assert!(!c[key].is_null(), "{key}: {c}");
    }
    let case = &c["cases"][0];
    for key in [
        "behind_s",
        "possible",
        "strategy",
        "energy_change_pct",
        "change",
    ] {
        assert!(!case[key].is_null(), "{key}: {case}");
    }
    // Without --drivable the plan is the design's own strategy: no cost to report.
    assert!(v["drivability_cost_pct"].is_null());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mileage"))
        .args([
            "plan",
            "--json",
            "--drivable",
            "--checkpoints",
            "none",
            "--design",
        ])
        .arg(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("assets/designs/battery_prototype.json"),
        )
        .output()
        .expect("mileage runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["drivability_cost_pct"].as_f64().is_some(), "{v}");
    assert!(v["checkpoints"].as_array().unwrap().is_empty());
}

/// The studio's `www/plan.css` is the plan's own style, so the sheet the page shows and
/// prints is the one `mileage plan --out` writes.
#[test]
fn the_pages_plan_stylesheet_is_the_plans_style() {
    let css = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/plan.css"))
        .expect("www/plan.css");
    assert_eq!(css, mileage_studio::plan::PLAN_STYLE);
}

/// Each lap's sheet carries the lap's map with every action numbered at its place, north
/// marked only on a track with map coordinates.
#[test]
fn each_sheet_maps_the_lap_with_its_actions_numbered() {
    use mileage_studio::plan::{map_svg, plan_html};
    for (id, oriented) in [("seed_urban_concept", false), ("battery_prototype", true)] {
        let d = builtin_design(id).unwrap();
        let t = Track::builtin(&d.track).unwrap();
        let p = plan(&d, &t).unwrap();
        let html = plan_html(&p);
        assert_eq!(
            html.matches("<svg class=\"map\"").count(),
            p.laps.len(),
            "{id}"
        );
        for l in &p.laps {
            let at: Vec<f64> = l.actions.iter().map(|a| a.position_m).collect();
            let svg = map_svg(&p.outline, &at);
            assert_eq!(svg.matches("<circle").count(), l.actions.len(), "{id}");
            for k in 1..=l.actions.len() {
                assert!(svg.contains(&format!(">{k}</text>")), "{id}: action {k}");
            }
            assert_eq!(svg.contains(">N</text>"), oriented, "{id}");
            assert!(
                !svg.contains("style="),
                "the page's policy refuses style attributes"
            );
        }
        // The outline runs round the lap: its ends meet at the lap line.
        let (a, b) = (p.outline.at(0.0), p.outline.at(t.length_m));
        assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 5.0, "{id}: {a:?} {b:?}");
    }
}
