//! The wasm-bindgen face: thin handles over the core types, nothing else. It mirrors the
//! core: [`Studio`] wraps [`crate::studio::Studio`] (its trust panel's exports in
//! `trust`), [`OptimizerHandle`] the optimiser,
//! [`StudyHandle`] a study, and `canvas` reaches the page's canvases through web-sys
//! (sized to `devicePixelRatio`). Every export returns `Result<_, JsError>` carrying the
//! core's message; structured values cross with serde-wasm-bindgen as plain objects,
//! long traces as typed arrays. Nothing here panics on input a page can send: a failed
//! edit leaves the previous state in place.

mod attempt;
mod canvas;
mod from_log;
mod optimize;
mod robustness;
mod studio;
mod study;
mod traces;
mod trust;

pub use optimize::{solve_bound, OptimizerHandle};
pub use studio::Studio;
pub use study::{draw_study, draw_study_export, study_options, study_svg, StudyHandle};

use crate::sim::TRACE_COLUMNS;
use crate::track::{Track, BUILTIN_TRACKS, DEFAULT_TRACK};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// A core value as a plain JS object (maps as objects, JSON-compatible numbers).
pub(crate) fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// A core error (or any displayable one) as a `JsError` with its message.
pub(crate) fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// A built-in track by name, or a file's text (when given) named `name`.
pub(crate) fn track_from(name: &str, text: &str) -> Result<Track, JsError> {
    crate::track::TrackSource {
        name: name.into(),
        text: text.into(),
    }
    .load()
    .map_err(err)
}

/// Install the panic hook (a panic is a bug; this makes it readable in the console).
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Exported to JavaScript: the default design file (JSON).
#[wasm_bindgen(js_name = defaultDesignJson)]
pub fn default_design_json() -> String {
    crate::design::DEFAULT_DESIGN_JSON.to_string()
}

/// Exported to JavaScript: the shipped designs as `[id, name]`, the default first.
#[wasm_bindgen(js_name = designList)]
pub fn design_list() -> Result<JsValue, JsError> {
    to_js(&crate::designs::builtin_list())
}

/// Exported to JavaScript: the powertrains as `[name, words]`.
#[wasm_bindgen(js_name = configurationList)]
pub fn configuration_list() -> Result<JsValue, JsError> {
    use crate::powertrain::Configuration as C;
    let list: Vec<(&str, &str)> = [
        ("fuel_cell_active", C::FuelCellActive),
        ("parallel_hybrid", C::ParallelHybrid),
        ("battery_electric", C::BatteryElectric),
    ]
    .into_iter()
    .map(|(n, c)| (n, crate::studio::editor::configuration_words(c)))
    .collect();
    to_js(&list)
}

/// Exported to JavaScript: every study as `[name, title]`, in the order the page offers
/// them (`["gear", "motors × gear ratios"]`).
#[wasm_bindgen(js_name = studyList)]
pub fn study_list() -> Result<JsValue, JsError> {
    let list: Vec<(&str, &str)> = crate::study::Study::all()
        .map(|s| (s.name(), s.title()))
        .collect();
    to_js(&list)
}

/// Exported to JavaScript: the glossary, `[{id, term, text, model_heading}]`.
#[wasm_bindgen]
pub fn glossary() -> Result<JsValue, JsError> {
    to_js(crate::glossary::GLOSSARY)
}

/// Exported to JavaScript: names of the built-in tracks.
#[wasm_bindgen(js_name = builtinTracks)]
pub fn builtin_tracks() -> Vec<String> {
    BUILTIN_TRACKS.iter().map(|(n, _)| n.to_string()).collect()
}

/// Exported to JavaScript: whether a URL fragment (with or without `#`) is meant as a
/// share link (`z=…`, or the first format's `design=…`); any other is an anchor.
#[wasm_bindgen(js_name = isShareLink)]
pub fn is_share_link(fragment: &str) -> bool {
    crate::share::is_link(fragment)
}

/// Exported to JavaScript: the name of the default built-in track.
#[wasm_bindgen(js_name = defaultTrack)]
pub fn default_track() -> String {
    DEFAULT_TRACK.to_string()
}

/// Exported to JavaScript: the fixed workload's results, bit for bit (compare with the
/// native `determinism` binary).
#[wasm_bindgen(js_name = determinismReport)]
pub fn determinism_report() -> String {
    crate::selfcheck::determinism_report()
}

/// Exported to JavaScript: the motor catalogue, each entry with its provenance.
#[wasm_bindgen(js_name = motorCatalogue)]
pub fn motor_catalogue() -> Result<JsValue, JsError> {
    to_js(&crate::motor::catalogue())
}

/// Exported to JavaScript: the fuel-cell catalogue, each entry with its provenance.
#[wasm_bindgen(js_name = fuelCellCatalogue)]
pub fn fuel_cell_catalogue() -> Result<JsValue, JsError> {
    to_js(&crate::fuel_cell::catalogue())
}

/// Exported to JavaScript: the trace column names (with units).
#[wasm_bindgen(js_name = traceColumns)]
pub fn trace_columns() -> Vec<String> {
    TRACE_COLUMNS.iter().map(|s| s.to_string()).collect()
}

/// Exported to JavaScript: what the traces can be drawn against, `[[column, label]]`,
/// the first the default.
#[wasm_bindgen(js_name = traceAxes)]
pub fn trace_axes() -> Result<JsValue, JsError> {
    to_js(&crate::studio::TRACE_AXES)
}

/// Exported to JavaScript: what the plan map can be coloured by, `[[column, label]]`,
/// the first the default.
#[wasm_bindgen(js_name = mapColourings)]
pub fn map_colourings() -> Result<JsValue, JsError> {
    to_js(&crate::studio::MAP_COLOURINGS)
}

/// Exported to JavaScript: size the canvas `canvas_id` for drawing from JavaScript in
/// CSS pixels: its backing store becomes its CSS size × `devicePixelRatio`, its 2D
/// context is scaled to match and cleared. Returns `{width, height, dpr}` (CSS pixels).
#[wasm_bindgen(js_name = fitCanvas)]
pub fn fit_canvas(canvas_id: &str) -> Result<JsValue, JsError> {
    let f = canvas::fit(canvas_id)?;
    to_js(&serde_json::json!({ "width": f.css.0, "height": f.css.1, "dpr": f.dpr }))
}
