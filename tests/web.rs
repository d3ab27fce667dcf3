#![cfg_attr(
    not(all(target_arch = "wasm32", target_os = "unknown")),
    allow(missing_docs)
)] // empty off the web target
#![cfg(all(target_arch = "wasm32", target_os = "unknown"))]
//! The wasm face in headless Chromium (wasm-bindgen-test): results, errors that keep the
//! previous state, and bit-for-bit agreement with the native build.

use js_sys::Reflect;
use mileage_studio::web::{
    default_design_json, determinism_report, fit_canvas, OptimizerHandle, Studio,
};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn get(v: &JsValue, key: &str) -> JsValue {
    Reflect::get(v, &JsValue::from_str(key)).unwrap()
}

#[wasm_bindgen_test]
fn default_lap_in_the_browser() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    let r = s.simulate().unwrap();
    assert_eq!(get(&r, "feasible").as_bool(), Some(true));
    let t = get(&r, "lap_time_s").as_f64().unwrap();
    assert!(t > 300.0 && t <= 322.5, "{t}");
    let speed = s.trace_column("speed_kmh").unwrap();
    assert_eq!(speed.length() as usize, s.track_east().length() as usize);
}

#[wasm_bindgen_test]
fn errors_cross_as_messages_and_keep_the_last_valid_state() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    let before = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    let bad =
        default_design_json().replace("\"vehicle_mass_kg\": 100.0", "\"vehicle_mass_kg\": -1");
    assert!(s.set_design(&bad).is_err());
    assert!(s.set_design("{ not json").is_err());
    assert!(s.set_track("x.csv", "lat,lon\n1,2\n").is_err());
    assert!(s
        .set_strategy("[{\"kind\":\"motor\",\"start_m\":0,\"length_m\":10,\"current_a\":9999}]")
        .is_err());
    assert!(s.trace_column("nope").is_err());
    let after = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert_eq!(before.to_bits(), after.to_bits());
    assert!(OptimizerHandle::new(
        &default_design_json(),
        "synthetic-london-2016",
        "",
        "{\"sections\": 1}"
    )
    .is_err());
}

#[wasm_bindgen_test]
fn optimizer_steps_in_the_browser() {
    let mut o = OptimizerHandle::new(
        &default_design_json(),
        "synthetic-london-2016",
        "",
        "{\"population\": 20, \"generations\": 5, \"polish_evaluations\": 20}",
    )
    .unwrap();
    let p = o.step(5).unwrap();
    assert_eq!(get(&p, "generation").as_f64(), Some(5.0));
    assert!(!o.best().unwrap().is_null());
}

/// The same workload as the native `determinism` binary gives the same bits here.
/// `scripts/check` builds this test with `MILEAGE_NATIVE_REPORT` set to the native output.
#[wasm_bindgen_test]
fn same_results_as_native_bit_for_bit() {
    let Some(native) = option_env!("MILEAGE_NATIVE_REPORT") else {
        panic!("build with MILEAGE_NATIVE_REPORT=$(target/release/determinism) to compare (scripts/check does)");
    };
    let wasm = determinism_report();
    for (w, n) in wasm.lines().zip(native.lines()) {
        assert_eq!(w, n, "first line that differs (wasm vs native)");
    }
    assert_eq!(wasm.lines().count(), native.lines().count());
}

#[wasm_bindgen_test]
fn fields_in_user_units_and_a_refused_value_keeps_the_design() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    let before = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    let fields = js_sys::Array::from(&s.field_views().unwrap());
    let dcdc = fields
        .iter()
        .find(|f| get(f, "key").as_string().as_deref() == Some("powertrain.dcdc_efficiency"))
        .unwrap();
    assert_eq!(get(&dcdc, "unit").as_string().as_deref(), Some("%"));
    assert!((get(&dcdc, "value").as_f64().unwrap() - 90.0).abs() < 1e-9);
    let e = s.set_field("powertrain.dcdc_efficiency", 120.0.into());
    assert!(e.is_err());
    let same = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert_eq!(before.to_bits(), same.to_bits());
    s.set_field("powertrain.dcdc_efficiency", 80.0.into())
        .unwrap();
    let worse = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert!(worse > before);
}

#[wasm_bindgen_test]
fn dragging_a_section_end_resizes_it_without_overlap() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    // Section 2 runs 560–895 m; section 3 starts at 1485 m.
    let h = s.grab(895.0, 5.0).unwrap();
    assert_eq!(get(&h, "part").as_string().as_deref(), Some("end"));
    assert!(s.drag_to(2000.0));
    s.end_drag();
    let d: serde_json::Value = serde_json::from_str(&s.design_json()).unwrap();
    assert_eq!(d["strategy"][1]["length_m"].as_f64(), Some(925.0));
    // Empty track: a new section is drawn there.
    assert!(s.grab(2000.0, 5.0).unwrap().is_null());
}

#[wasm_bindgen_test]
fn a_schema_1_design_is_migrated_and_reported() {
    let mut v: serde_json::Value = serde_json::from_str(&default_design_json()).unwrap();
    v["schema"] = 1.into();
    v.as_object_mut().unwrap().remove("provenance");
    let mut s = Studio::new(&default_design_json()).unwrap();
    assert!(s.migration().unwrap().is_null());
    let m = s.set_design(&v.to_string()).unwrap();
    assert_eq!(get(&m, "from").as_f64(), Some(1.0));
    v["schema"] = 9.into();
    assert!(s.set_design(&v.to_string()).is_err());
}

#[wasm_bindgen_test]
fn a_field_takes_the_text_typed_and_refuses_text_that_is_not_a_number() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    let before = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert!(s
        .set_field("vehicle.vehicle_mass_kg", JsValue::from_str("heavy"))
        .is_err());
    let same = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert_eq!(before.to_bits(), same.to_bits());
    s.set_field("vehicle.vehicle_mass_kg", JsValue::from_str(" 130 "))
        .unwrap();
    let heavier = get(&s.simulate().unwrap(), "hydrogen_kg").as_f64().unwrap();
    assert!(heavier > before);
}

/// A canvas in the page, `width × height` as authored, shown `css_width` CSS px wide.
fn canvas(id: &str, width: u32, height: u32, css_width: u32) -> web_sys::HtmlCanvasElement {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    c.set_id(id);
    c.set_width(width);
    c.set_height(height);
    c.set_attribute(
        "style",
        &format!("width: {css_width}px; border: 1px solid #000"),
    )
    .unwrap();
    doc.body().unwrap().append_child(&c).unwrap();
    c
}

#[wasm_bindgen_test]
fn canvases_are_sized_to_the_css_size_times_the_device_pixel_ratio() {
    let dpr = web_sys::window().unwrap().device_pixel_ratio();
    let c = canvas("t-traces", 520, 314, 400);
    let mut s = Studio::new(&default_design_json()).unwrap();
    s.simulate().unwrap();
    s.draw_traces("t-traces", "position_m", "").unwrap();
    // CSS width 400 px (inside the border), the authored aspect ratio, × dpr.
    assert_eq!(c.width(), (400.0 * dpr).round() as u32);
    assert_eq!(
        c.height(),
        ((400.0f64 * 314.0 / 520.0).round() * dpr).round() as u32
    );
    let f = fit_canvas("t-traces").unwrap();
    assert_eq!(get(&f, "width").as_f64(), Some(400.0));
    assert_eq!(get(&f, "dpr").as_f64(), Some(dpr));
    // Drawing again at the same size keeps the store (no reallocation).
    s.draw_traces(
        "t-traces",
        "time_s",
        r#"[{"label":"motor on 30 m late","position_m":130,"plan_m":100,"node":130,"plan_node":100}]"#,
    )
    .unwrap();
    // Marks the page cannot read are refused, not drawn.
    assert!(s.draw_traces("t-traces", "time_s", "[{").is_err());
    assert_eq!(c.width(), (400.0 * dpr).round() as u32);
    // The pointer maps in CSS pixels: the plot's right edge is the lap's end.
    let n = s.trace_column("position_m").unwrap().length() as usize;
    assert_eq!(
        s.trace_index_at_pixel("position_m", 400.0, 400.0).unwrap(),
        n - 1
    );
    assert!(fit_canvas("no-such-canvas").is_err());
    canvas("t-map", 520, 220, 300);
    canvas("t-points", 520, 220, 300);
    canvas("t-sankey", 640, 340, 320);
    s.draw_efficiency_map("t-map", "t-points").unwrap();
    s.draw_efficiency_map("t-map", "t-points").unwrap();
    s.draw_breakdown("t-sankey").unwrap();
}

#[wasm_bindgen_test]
fn the_page_opens_from_its_saved_state_and_applies_an_optimiser_result() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    s.set_field("vehicle.vehicle_mass_kg", 110.0.into())
        .unwrap();
    let saved = s.saved_state();
    let mut back = Studio::open("", Some(saved));
    assert_eq!(back.notes().len(), 0);
    assert_eq!(back.design_json(), s.design_json());
    let mut linked = Studio::open(&s.share_fragment(), None);
    let a = get(&linked.simulate().unwrap(), "hydrogen_kg")
        .as_f64()
        .unwrap();
    let b = get(&back.simulate().unwrap(), "hydrogen_kg")
        .as_f64()
        .unwrap();
    assert_eq!(a.to_bits(), b.to_bits());
    let groups = js_sys::Array::from(&s.field_groups().unwrap());
    assert_eq!(
        get(&groups.get(0), "title").as_string().as_deref(),
        Some("Mass and geometry")
    );

    let mut o = OptimizerHandle::new(
        &default_design_json(),
        "synthetic-london-2016",
        "",
        "{\"population\": 20, \"generations\": 3, \"polish_evaluations\": 0}",
    )
    .unwrap();
    o.step(3).unwrap();
    let best = o.best().unwrap();
    assert!(!best.is_null());
    s.apply_result(best.clone()).unwrap();
    let d: serde_json::Value = serde_json::from_str(&s.design_json()).unwrap();
    let d: mileage_studio::Strategy = serde_json::from_value(d["strategy"].clone()).unwrap();
    let b: mileage_studio::Strategy =
        serde_wasm_bindgen::from_value(get(&best, "strategy")).unwrap();
    assert_eq!(d, b);
    assert!(s.apply_result(JsValue::from_str("nonsense")).is_err());
}

#[wasm_bindgen_test]
fn a_logged_lap_crosses_the_boundary_and_a_bad_one_keeps_it() {
    let mut s = Studio::new(&default_design_json()).unwrap();
    s.use_builtin_track("silesia-ring-2025").unwrap();
    let text = include_str!("data/silesia_ring_2025_lap6_telemetry.csv");
    let r = s
        .set_log("silesia_ring_2025_lap6_telemetry.csv", text, "", "", "")
        .unwrap();
    assert_eq!(get(&r, "samples").as_f64(), Some(614.0));
    s.simulate().unwrap();
    let d = s.log_difference().unwrap();
    let covered = get(&d, "covered").as_f64().unwrap();
    let nodes = get(&d, "nodes").as_f64().unwrap();
    assert!(
        covered > nodes - 10.0 && nodes > 1000.0,
        "{covered} of {nodes}"
    );
    let e = s.set_log("bad.csv", "time_s,lat,lon,speed_kmh\n0,1,2,x\n", "", "", "");
    assert!(e.is_err());
    assert!(s.has_log());
    assert_eq!(
        get(&s.log_report().unwrap(), "samples").as_f64(),
        Some(614.0)
    );
    // The fit on the real lap (not the seed's car) answers with values or a refusal; it
    // never panics.
    let _ = s.calibrate("", false, "");
    assert!(s.calibrate("not a range", false, "").is_err());
}
