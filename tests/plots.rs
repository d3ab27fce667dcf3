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
    let layout = plot::sankey_layout(640.0, 360.0, &links).unwrap();
    let aero = layout
        .nodes
        .iter()
        .find(|n| n.name == "aerodynamic drag")
        .unwrap();
    assert_eq!(aero.energy_j, r.energy_j.aero);
    assert!(svg.contains("hydrogen") && svg.contains("100.0 %"));
}

/// The Sankey links of a lap of `design` on `track`.
fn lap_links(d: &Design, t: &Track) -> Vec<(String, String, f64)> {
    let mut sim = Simulator::new(d, t).unwrap();
    let r = sim.simulate(&d.strategy, false);
    sankey_links(&r.energy_j)
        .into_iter()
        .map(|(a, b, j)| (a.to_string(), b.to_string(), j))
        .collect()
}

#[test]
fn no_sankey_label_overlaps_another_label_or_a_bar() {
    let london = Track::builtin(DEFAULT_TRACK).unwrap();
    let silesia = Track::builtin("silesia-ring-2025").unwrap();
    let base = Design::default_design();
    let mut hybrid = base.clone();
    hybrid.powertrain.configuration = mileage_studio::powertrain::Configuration::ParallelHybrid;
    let mut regen = hybrid.clone();
    regen.powertrain.regeneration = true;
    let mut heavy = base.clone();
    heavy.vehicle.vehicle_mass_kg = 160.0;
    let mut cases = vec![
        ("default lap", lap_links(&base, &london)),
        ("hybrid", lap_links(&hybrid, &london)),
        ("hybrid with regeneration", lap_links(&regen, &london)),
        ("160 kg", lap_links(&heavy, &london)),
    ];
    // Silesia with the default design's strategy may stall; its ledger still draws.
    cases.push(("Silesia", lap_links(&base, &silesia)));
    for (name, links) in &cases {
        // The page's canvas keeps its 640×420 aspect at any width from a phone's 340 px (the
        // results column at 1366×768 is about 460 px wide) to 640 px; an SVG export may
        // be any size.
        let page = (340..=640)
            .rev()
            .map(|w| (w as f64, (w as f64 * 420.0 / 640.0).round()));
        let aspect = [(640.0, 480.0), (800.0, 340.0)].into_iter();
        for (w, h) in page.chain(aspect) {
            let l = plot::sankey_layout(w, h, links).unwrap();
            let mut boxes: Vec<(String, plot::PxBox)> = Vec::new();
            for n in &l.nodes {
                boxes.push((format!("bar {}", n.name), n.bar));
                boxes.push((format!("label {}", n.name), n.label));
                assert!(
                    n.label.inside(w, h),
                    "{name} {w}: {} outside: {:?}",
                    n.name,
                    n.label
                );
                assert!(!n.lines.is_empty());
                // The box holds every line.
                let widest = n
                    .lines
                    .iter()
                    .map(|t| plot::label_width_px(t) * l.font_px / 11.0)
                    .fold(0.0, f64::max);
                let tall = (l.font_px + 2.0) * n.lines.len() as f64;
                assert!(n.label.w >= widest - 1e-9 && n.label.h >= tall - 1e-9);
            }
            // No label over a band of another node (it would read as that band's), nor
            // running into the next column's bars: from 350 px, the narrowest the canvas
            // is on a 390 px phone (below it the labels only keep clear of each other and
            // of the bars).
            for (k, n) in l.nodes.iter().enumerate().filter(|_| w >= 350.0) {
                for (band, &(a, b)) in l.bands.iter().zip(&l.band_nodes) {
                    if a == k || b == k {
                        continue;
                    }
                    assert!(
                        !plot::band_overlaps(band, &n.label),
                        "{name} at {w}×{h}: the label of {} {:?} lies over the band {} → {}",
                        n.name,
                        n.label,
                        l.nodes[a].name,
                        l.nodes[b].name
                    );
                }
                let next = l
                    .nodes
                    .iter()
                    .filter(|m| m.column == n.column + 1)
                    .map(|m| m.bar.x)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    n.label.x + n.label.w <= next,
                    "{name} at {w}×{h}: the label of {} runs into the next column at {next}",
                    n.name
                );
            }
            for (i, (a, ba)) in boxes.iter().enumerate() {
                for (b, bb) in &boxes[i + 1..] {
                    if a.starts_with("bar") && b.starts_with("bar") {
                        continue;
                    }
                    assert!(
                        !ba.intersects(bb),
                        "{name} at {w}×{h}: {a} {ba:?} overlaps {b} {bb:?}"
                    );
                }
            }
        }
    }
    // The pairs the issue saw collide, on the default lap at the page's size.
    let l = plot::sankey_layout(640.0, 340.0, &cases[0].1).unwrap();
    let label = |n: &str| l.nodes.iter().find(|x| x.name == n).map(|x| x.label);
    for (a, b) in [
        ("motor loss", "transmission loss"),
        ("grade (net)", "rotor freewheel"),
    ] {
        if let (Some(x), Some(y)) = (label(a), label(b)) {
            assert!(!x.intersects(&y), "{a} and {b}");
        }
    }
    // And the ones a walk-through saw (issue 22): the fuel-cell loss label off the DC-DC
    // loss band, the fuel-cell output label short of the motor input's column.
    let node = |n: &str| l.nodes.iter().position(|x| x.name == n).unwrap();
    let (loss, out, dcdc, input) = (
        node("fuel-cell loss"),
        node("fuel-cell output"),
        node("DC-DC loss"),
        node("motor input"),
    );
    let dcdc_band = l
        .band_nodes
        .iter()
        .position(|&(a, b)| a == out && b == dcdc)
        .unwrap();
    assert!(!plot::band_overlaps(
        &l.bands[dcdc_band],
        &l.nodes[loss].label
    ));
    let o = l.nodes[out].label;
    assert!(o.x + o.w <= l.nodes[input].bar.x, "{o:?}");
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
            "a parallel hybrid 6:1".into(),
            "a parallel hybrid 8:1".into(),
            "a parallel hybrid 10:1".into(),
            "b parallel hybrid 6:1".into(),
            "b parallel hybrid 8:1".into(),
        ],
        ..Default::default()
    };
    let svg = plot::study_svg(&t, 520, 300).unwrap();
    save("gear.svg", &svg);
    assert!(svg.contains("a parallel hybrid") && svg.contains("b parallel hybrid"));
    // Two curves, each with its own marker (circles, then triangles), two points each
    // (the infeasible point is left out), plus its legend entry.
    assert_eq!(count(&svg, "circle"), 3);
    assert_eq!(count(&svg, "polygon"), 3);
    assert!(count(&svg, "polyline") >= 2);
    assert!(!svg.contains("dashed: the bound"));
    // With each point's bound: a dashed curve over each motor's (many short segments), named
    // in the legend, and the axis reaches up to the highest bound, here at the 10:1 point
    // that found no strategy.
    let mut with = t.clone();
    with.columns.push("bound_km_per_m3".into());
    for (row, b) in with
        .rows
        .iter_mut()
        .zip([235.0, 250.0, 262.0, 215.0, 224.0])
    {
        row.push(Some(b));
    }
    let svg_b = plot::study_svg(&with, 520, 300).unwrap();
    save("gear_bound.svg", &svg_b);
    assert!(svg_b.contains("dashed: the DP estimate of the best any strategy can score"));
    assert!(
        count(&svg_b, "polyline") + count(&svg_b, "<line")
            > count(&svg, "polyline") + count(&svg, "<line") + 4,
        "dashes drawn"
    );
    assert!(
        svg_b.contains("\n260\n") && !svg.contains("\n260\n"),
        "the axis reaches the bound"
    );
    // A table without the columns its chart needs is an error, not a panic.
    let bad = TableView {
        columns: vec!["x".into()],
        ..t
    };
    assert!(plot::study_svg(&bad, 520, 300)
        .unwrap_err()
        .to_string()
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
        ..Default::default()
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
        ..Default::default()
    };
    let s = TableView {
        columns: vec![
            "supercap_max_j".into(),
            "supercap_min_j".into(),
            "required_capacity_j".into(),
            "required_capacitance_f".into(),
            "fuel_cell_power_w".into(),
        ],
        rows: vec![vec![
            Some(9000.0),
            Some(-12100.0),
            Some(21100.0),
            Some(3.2),
            Some(400.0),
        ]],
        ..s
    };
    let svg = plot::study_svg(&s, 520, 200).unwrap();
    // One unit on the axis: the energies in J, not the farads or watts beside them.
    assert!(
        svg.contains("usable capacity needed: 21100") && svg.contains("energy, J"),
        "{svg}"
    );
    assert!(!svg.contains("3.200") && !svg.contains("400.0"), "{svg}");
}

/// The tick labels of an SVG chart (its text elements that are numbers).
fn numbers(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, r)| r.split_once("</text>")))
        .map(|(x, _)| x.trim().to_string())
        .filter(|x| x.parse::<f64>().is_ok())
        .collect()
}

#[test]
fn whole_number_axes_get_whole_number_ticks_and_infeasible_points_show() {
    let t = TableView {
        study: "sections".into(),
        columns: vec![
            "sections".into(),
            "hydrogen_g".into(),
            "power_cycles".into(),
        ],
        rows: (3..=8)
            .map(|n| {
                let h = (n != 7).then_some(0.9 - 0.01 * n as f64);
                vec![Some(n as f64), h, h.map(|_| (n % 3) as f64)]
            })
            .collect(),
        labels: (3..=8).map(|n| format!("{n} sections")).collect(),
        ..Default::default()
    };
    let svg = plot::study_svg(&t, 640, 360).unwrap();
    save("sections.svg", &svg);
    let ticks = numbers(&svg);
    for n in ["3", "4", "5", "6", "7", "8"] {
        assert!(ticks.iter().any(|x| x == n), "tick {n}: {ticks:?}");
    }
    // Whole numbers on the sections and power-cycle axes, decimals only for hydrogen.
    let fractional: Vec<&String> = ticks
        .iter()
        .filter(|x| x.contains('.') && !x.starts_with("0."))
        .collect();
    assert!(fractional.is_empty(), "{fractional:?}");
    assert_eq!(
        count(&svg, "circle"),
        10,
        "five feasible points on each chart"
    );
    // Each line breaks at the infeasible point: 3..6 and 8 on each of the two charts.
    let runs = svg
        .split("<polyline")
        .skip(1)
        .filter(|p| p.contains("stroke=\"#0F3D5E\"") && p.contains("stroke-width=\"2\""))
        .count();
    assert_eq!(runs, 4, "{svg}");
    assert!(svg.contains("no feasible strategy"));
    // The legend sits in its own strip, below every plotted point.
    let legend_y: f64 = svg
        .split("<text")
        .find(|t| t.contains("no feasible strategy"))
        .and_then(|t| t.split("y=\"").nth(1))
        .and_then(|t| t.split('"').next())
        .and_then(|y| y.parse().ok())
        .unwrap();
    let circle_ys: Vec<f64> = svg
        .split("<circle")
        .skip(1)
        .filter_map(|c| c.split("cy=\"").nth(1)?.split('"').next()?.parse().ok())
        .collect();
    let top_chart_max = circle_ys.iter().take(5).copied().fold(0.0, f64::max);
    assert!(
        legend_y > top_chart_max,
        "legend at {legend_y}, points down to {top_chart_max}"
    );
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
    // Every line has a legend entry, every panel its unit; the stored energy's zero is
    // the lap's start.
    for name in [
        "motor input",
        "fuel-cell output",
        "stored energy",
        "power, W",
        "(0 = at the lap",
    ] {
        assert!(out.contains(name), "{name}");
    }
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

#[test]
fn trace_legends_wrap_inside_a_phone_wide_panel() {
    let title = "supercapacitor energy, J (0 = at the lap's start) (faint: the pinned baseline)";
    let names = ["stored energy"];
    for width in [340.0, 390.0, 640.0, 1200.0] {
        for (title, names) in [
            (title, &names[..]),
            ("power, W", &["motor input", "fuel-cell output"][..]),
        ] {
            let at = plot::trace_legend_layout(title, names, width);
            for ((x, y), name) in at.iter().zip(names) {
                let right = x + 18.0 + plot::label_width_px(name) * 0.85;
                assert!(right <= width, "{name} ends at {right} px of {width}");
                assert!(*y >= 6.0);
            }
        }
    }
    // Wide enough, the legend stays on the title's line.
    let wide = plot::trace_legend_layout("power, W", &["motor input", "fuel-cell output"], 1200.0);
    assert!(wide.iter().all(|&(_, y)| y == 6.0));
}

/// The same table without the design's own value marked.
fn plain_unmarked(t: &TableView) -> String {
    let mut t = t.clone();
    t.current = None;
    plot::study_svg(&t, 640, 360).unwrap()
}

/// A gear table with each point's range over three seeds, the design's own ratio, a curve
/// on top of another and a motor that found nothing: error bars at every point, the
/// ratio marked, every curve in the legend (the one with no feasible point with its cross,
/// in its colour), and the coinciding curves named.
#[test]
fn a_study_chart_draws_the_seeds_range_marks_the_design_and_names_every_curve() {
    let row =
        |x: f64, k: Option<f64>, spread: f64| vec![Some(x), Some(1.0), k, k.map(|k| k - spread), k];
    let t = TableView {
        study: "gear".into(),
        columns: [
            "gear_ratio",
            "hybrid",
            "km_per_m3",
            "km_per_m3_min",
            "km_per_m3_max",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: vec![
            row(6.0, Some(230.0), 2.0),
            row(8.0, Some(245.0), 1.5),
            row(6.0, Some(230.1), 0.5),
            row(8.0, Some(245.1), 0.5),
            row(6.0, None, 0.0),
            row(8.0, None, 0.0),
        ],
        labels: [
            "a parallel hybrid 6:1",
            "a parallel hybrid 8:1",
            "b parallel hybrid 6:1",
            "b parallel hybrid 8:1",
            "maxon parallel hybrid 6:1",
            "maxon parallel hybrid 8:1",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        seeds: 3,
        current: Some(mileage_studio::study::CurrentMark {
            x: 7.5,
            text: "this design: 7.5:1 (a, parallel hybrid)".into(),
            row: None,
        }),
    };
    let svg = plot::study_svg(&t, 640, 360).unwrap();
    save("gear_seeds.svg", &svg);
    for want in [
        "maxon parallel hybrid: no feasible strategy",
        "b parallel hybrid (identical within 0.1 % to a parallel hybrid)",
        "bars: the range over 3 seeds",
        "this design: 7.5:1 (a, parallel hybrid)",
    ] {
        assert!(svg.contains(want), "{want}");
    }
    // The maxon's crosses in its own colour (the third of the palette), not red.
    assert!(
        svg.contains("stroke=\"#2E7D32\" stroke-width=\"2\" x1"),
        "crosses in the maxon's colour"
    );
    // Each of the four points' range is a bar and two caps.
    let mut plain = t.clone();
    plain.columns.truncate(3);
    for r in &mut plain.rows {
        r.truncate(3);
    }
    plain.seeds = 0;
    let without = plot::study_svg(&plain, 640, 360).unwrap();
    assert!(!without.contains("bars: the range"));
    assert!(
        count(&svg, "polyline") >= count(&without, "polyline") + 4 * 3,
        "{} against {}",
        count(&svg, "polyline"),
        count(&without, "polyline")
    );
    // The design's own ratio: a dashed vertical line at 7.5 (many short segments).
    assert!(count(&without, "polyline") > count(&plain_unmarked(&plain), "polyline") + 4);

    // Bars: each value's range as a whisker, and the zero of a sensitivity chart said.
    let bars = TableView {
        study: "sensitivity".into(),
        columns: [
            "hydrogen_change_pct",
            "hydrogen_change_pct_min",
            "hydrogen_change_pct_max",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: vec![
            vec![Some(0.0), Some(-0.1), Some(0.2)],
            vec![Some(-11.2), Some(-11.4), Some(-11.0)],
            vec![Some(14.0), Some(13.8), Some(14.3)],
        ],
        labels: vec!["baseline".into(), "mass 70 kg".into(), "mass 135 kg".into()],
        seeds: 3,
        current: None,
    };
    let svg = plot::study_svg(&bars, 520, 300).unwrap();
    save("sensitivity_seeds.svg", &svg);
    assert!(svg.contains("0: the baseline, this design"));
    let mut no_range = bars.clone();
    for r in &mut no_range.rows {
        r.truncate(1);
    }
    no_range.columns.truncate(1);
    let flat = plot::study_svg(&no_range, 520, 300).unwrap();
    assert_eq!(count(&svg, "polyline"), count(&flat, "polyline") + 2 * 3);
}

/// The y coordinates of an SVG's `<text>` elements reading `what`, px.
fn text_ys(svg: &str, what: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter(|t| {
            t.split('>')
                .nth(1)
                .is_some_and(|x| x.trim().starts_with(what))
        })
        .filter_map(|t| t.split("y=\"").nth(1)?.split('"').next()?.parse().ok())
        .collect()
}

#[test]
fn the_logged_speeds_legend_covers_no_trace_and_a_lap_that_does_not_start_says_so() {
    let d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy, true);
    let trace = r.trace.as_ref().unwrap();
    // A "log" a little faster than the model, to the end of the lap.
    let logged: Vec<f64> = trace
        .column("speed_kmh")
        .unwrap()
        .iter()
        .map(|v| v + 2.0)
        .collect();
    for (w, h) in [(520, 314), (360, 314), (800, 400)] {
        let mut svg = String::new();
        {
            use plotters::prelude::*;
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            let drawn =
                plot::traces_with_log(&root, trace, "position_m", None, Some(&logged)).unwrap();
            assert_eq!(drawn, ["simulated", "logged"]);
            root.present().unwrap();
        }
        save(&format!("traces_logged_{w}.svg"), &svg);
        // The legend (simulated, logged) sits in the speed panel's header: above every
        // point of its lines, so none of the lap's end is hidden behind it.
        let legend: Vec<f64> = ["simulated", "logged"]
            .iter()
            .flat_map(|n| text_ys(&svg, n))
            .collect();
        assert!(legend.len() >= 2, "{legend:?}");
        let panel_h = (h - 32) / 3;
        // (The data are drawn 1 px wide; the legend's swatches 3 px.)
        let speed_points: Vec<f64> = svg
            .split("<polyline")
            .skip(1)
            .filter(|p| p.contains("stroke-width=\"1\"") && !p.contains("stroke=\"#000000\""))
            .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
            .flat_map(|pts| {
                pts.split(' ')
                    .filter_map(|p| p.split(',').nth(1)?.parse::<f64>().ok())
            })
            .filter(|&y| y < panel_h as f64)
            .collect();
        let top = speed_points.iter().copied().fold(f64::INFINITY, f64::min);
        let lowest_legend = legend
            .iter()
            .copied()
            .filter(|&y| y < panel_h as f64)
            .fold(0.0, f64::max);
        assert!(
            lowest_legend + 11.0 <= top,
            "{w}×{h}: legend down to {lowest_legend} px, a line up to {top} px"
        );
        assert!(
            !svg.contains("fill-opacity=\"0.85\""),
            "no legend box over the plot"
        );
    }
    // A lap that never leaves the line: a sentence, not axes from 0 to 0.
    let at_rest = mileage_studio::Strategy::from_json(
        r#"[{"kind":"motor","start_m":100,"length_m":100,"current_a":20},{"kind":"brake","start_m":2190}]"#,
    )
    .unwrap();
    let r = sim.simulate(&at_rest, true);
    assert!(!r.completed && r.distance_m == 0.0);
    let mut svg = String::new();
    {
        use plotters::prelude::*;
        let root = SVGBackend::with_string(&mut svg, (520, 314)).into_drawing_area();
        plot::traces(&root, r.trace.as_ref().unwrap(), "position_m", None).unwrap();
        root.present().unwrap();
    }
    assert!(
        svg.contains("No lap to draw: the car does not leave the line"),
        "{svg}"
    );
    assert!(!svg.contains(">\n0.0\n<"), "no axis ticks of a lap of 0 m");
}
