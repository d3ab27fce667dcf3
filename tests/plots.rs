#![cfg(not(target_arch = "wasm32"))]
//! The charts, drawn as SVG by the same code that draws on the page's canvas.

use mileage_studio::motor;
use mileage_studio::plot::{self, TableView};
use mileage_studio::study::sankey_links;
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};

fn count(svg: &str, tag: &str) -> usize {
    svg.matches(&format!("<{tag}")).count()
}

fn save(name: &str, svg: &str) {
    // Kept for a look (target/plots/*.svg); the assertions below are the test.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/plots");
    let _ = std::fs::create_dir_all(&dir);
    let _ = std::fs::write(dir.join(name), svg);
}

#[test]
fn sankey_of_a_lap_has_a_band_per_flow_and_labels_its_energies() {
    let d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy, false);
    let links: Vec<(String, String, f64)> = sankey_links(&r.energy_j)
        .into_iter()
        .map(|(a, b, j)| (a.to_string(), b.to_string(), j))
        .collect();
    let svg = plot::sankey_svg("lap", &links, 640, 360).unwrap();
    save("sankey.svg", &svg);
    let positive = links.iter().filter(|l| l.2 > 0.0).count();
    assert_eq!(count(&svg, "polygon"), positive);
    for name in [
        "hydrogen",
        "aerodynamic drag",
        "rolling resistance",
        "motor loss",
    ] {
        assert!(svg.contains(name), "{name}");
    }
    let aero = format!("aerodynamic drag {:.0} J", r.energy_j.aero);
    assert!(svg.contains(&aero), "{aero}");
    assert!(svg.contains("hydrogen") && svg.contains("(100.0 %)"));
}

#[test]
fn a_gear_table_draws_one_curve_per_motor_and_skips_infeasible_points() {
    let t = TableView {
        study: "gear".into(),
        columns: vec![
            "gear_ratio".into(),
            "hybrid".into(),
            "hydrogen_g".into(),
            "km_per_m3".into(),
        ],
        rows: vec![
            vec![Some(6.0), Some(1.0), Some(0.8), Some(230.0)],
            vec![Some(8.0), Some(1.0), Some(0.75), Some(245.0)],
            vec![Some(10.0), Some(1.0), None, None],
            vec![Some(6.0), Some(1.0), Some(0.9), Some(210.0)],
            vec![Some(8.0), Some(1.0), Some(0.85), Some(220.0)],
        ],
        labels: vec![
            "a ParallelHybrid 6:1".into(),
            "a ParallelHybrid 8:1".into(),
            "a ParallelHybrid 10:1".into(),
            "b ParallelHybrid 6:1".into(),
            "b ParallelHybrid 8:1".into(),
        ],
    };
    let svg = plot::study_svg(&t, 520, 300).unwrap();
    save("gear.svg", &svg);
    assert!(svg.contains("a ParallelHybrid") && svg.contains("b ParallelHybrid"));
    // Two curves, four markers (the infeasible point is left out), plus the legend line.
    assert_eq!(count(&svg, "circle"), 4);
    assert!(count(&svg, "polyline") >= 2);
    // A table without the columns its chart needs is an error, not a panic.
    let bad = TableView {
        columns: vec!["x".into()],
        ..t
    };
    assert!(plot::study_svg(&bad, 520, 300)
        .unwrap_err()
        .contains("gear_ratio"));
}

#[test]
fn sensitivity_and_other_studies_draw_bars() {
    let t = TableView {
        study: "sensitivity".into(),
        columns: vec!["parameter_value".into(), "hydrogen_change_pct".into()],
        rows: vec![
            vec![None, Some(0.0)],
            vec![Some(70.0), Some(-11.2)],
            vec![Some(135.0), Some(14.0)],
        ],
        labels: vec!["baseline".into(), "mass = 70".into(), "mass = 135".into()],
    };
    let svg = plot::study_svg(&t, 520, 300).unwrap();
    save("sensitivity.svg", &svg);
    assert!(svg.contains("mass = 70: -11.2") && svg.contains("mass = 135: 14.0"));
    assert!(!svg.contains("baseline:"));
    let s = TableView {
        study: "supercap".into(),
        columns: vec!["required_capacity_j".into()],
        rows: vec![vec![Some(21100.0)]],
        labels: vec!["optimum".into()],
    };
    assert!(plot::study_svg(&s, 520, 200)
        .unwrap()
        .contains("optimum · required capacity j: 21100"));
}

#[test]
fn efficiency_map_with_operating_points() {
    let m = motor::Motor::new(motor::find("bg95x80-class").unwrap()).unwrap();
    let map = m.efficiency_map(24.0, 30, 20);
    let mut out = String::new();
    {
        use plotters::prelude::*;
        let root = SVGBackend::with_string(&mut out, (520, 220)).into_drawing_area();
        plot::efficiency_map(
            &root,
            &map,
            &[(2000.0, 0.5), (3000.0, 1.0), (100.0, 0.0)],
            plot::Layers::Both,
        )
        .unwrap();
        root.present().unwrap();
    }
    save("efficiency_map.svg", &out);
    let reachable = map
        .efficiency
        .iter()
        .flatten()
        .filter(|e| e.is_some())
        .count();
    assert!(
        count(&out, "rect") >= reachable,
        "{} < {reachable}",
        count(&out, "rect")
    );
    // Two points with torque (the zero-torque one is not an operating point).
    assert_eq!(count(&out, "circle"), 2);
}

#[test]
fn the_points_layer_draws_only_the_points() {
    use plotters::prelude::*;
    let m = motor::Motor::new(motor::find("bg95x80-class").unwrap()).unwrap();
    let map = m.efficiency_map(24.0, 30, 20);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (520, 220)).into_drawing_area();
        plot::efficiency_map(&root, &map, &[(2000.0, 0.5)], plot::Layers::Points).unwrap();
        root.present().unwrap();
    }
    assert_eq!(count(&out, "circle"), 1);
    assert_eq!(count(&out, "rect"), 0);
}

#[test]
fn traces_draw_four_lines_and_the_overlay_dashed() {
    use plotters::prelude::*;
    use std::collections::BTreeMap;
    let d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy, true);
    let trace = r.trace.as_ref().unwrap();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (520, 314)).into_drawing_area();
        plot::traces(&root, trace, "time_s", None).unwrap();
        root.present().unwrap();
    }
    save("traces.svg", &out);
    // Four long lines (one per column drawn); the rest are the axes' grid.
    let long = out
        .split("<polyline")
        .skip(1)
        .filter(|p| {
            p.split("points=\"")
                .nth(1)
                .is_some_and(|q| q.split(' ').count() > 1000)
        })
        .count();
    assert_eq!(long, 4);
    assert!(out.contains("time, s") && out.contains("speed, km/h"));
    // The optimiser's best so far, dashed: many short segments, and the label says so.
    let overlay: BTreeMap<String, Vec<f64>> = [
        "time_s",
        "speed_kmh",
        "motor_power_w",
        "fuel_cell_power_w",
        "supercap_energy_j",
    ]
    .iter()
    .map(|c| {
        (
            c.to_string(),
            trace.column(c).unwrap().iter().map(|v| v * 1.01).collect(),
        )
    })
    .collect();
    let mut with = String::new();
    {
        let root = SVGBackend::with_string(&mut with, (520, 314)).into_drawing_area();
        plot::traces(&root, trace, "time_s", Some(&overlay)).unwrap();
        root.present().unwrap();
    }
    assert!(
        with.len() > out.len() + 10_000,
        "{} vs {}",
        with.len(),
        out.len()
    );
    assert!(with.contains("dashed: the optimiser"));
    // The pointer maps across the plotting area.
    let w = 520.0;
    assert_eq!(
        plot::trace_x_at_pixel(plot::TRACE_LEFT_PX as f64, w, 300.0),
        0.0
    );
    assert_eq!(
        plot::trace_x_at_pixel(w - plot::TRACE_RIGHT_PX as f64, w, 300.0),
        300.0
    );
    assert_eq!(plot::trace_x_at_pixel(-5.0, w, 300.0), 0.0);
}
