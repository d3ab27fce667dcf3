//! The "How sure is the plan" panel's exports (`www/robustness.js`): the form's defaults,
//! the Monte Carlo on a worker (`robustnessCheck`) and its histograms on a canvas.

use super::{canvas, err, to_js};
use crate::robustness::{robustness, RobustnessChart, RobustnessForm};
use crate::Design;
use wasm_bindgen::prelude::*;

/// The form's defaults, as text (`{samples, seed, switch_m, current_a, start_delay_s,
/// mass_kg, wind_m_s}`; the wind empty: the design's gusts).
#[wasm_bindgen(js_name = robustnessDefaults)]
pub fn robustness_defaults() -> Result<JsValue, JsError> {
    to_js(&RobustnessForm::defaults())
}

/// Draw the design's attempt with the form's tolerances (`form_json`: the fields as typed)
/// on this thread (a worker calls it): `{finding, rows, chart, csv}`, every word and
/// number the core's, or an error in words naming the field.
#[wasm_bindgen(js_name = robustnessCheck)]
pub fn robustness_check(
    design_json: &str,
    track_name: &str,
    track_text: &str,
    form_json: &str,
) -> Result<JsValue, JsError> {
    let design = Design::from_json(design_json).map_err(err)?;
    let track = super::track_from(track_name, track_text)?;
    let form: RobustnessForm = serde_json::from_str(form_json).map_err(err)?;
    let settings = form
        .settings(design.environment.wind.gust_m_s)
        .map_err(err)?;
    let r = robustness(&design, &track, &settings).map_err(err)?;
    to_js(&r.view())
}

/// Draw a check's histograms (`robustnessCheck`'s `chart`) on the canvas `canvas_id`.
#[wasm_bindgen(js_name = drawRobustness)]
pub fn draw_robustness(canvas_id: &str, chart: JsValue) -> Result<(), JsError> {
    let c: RobustnessChart = serde_wasm_bindgen::from_value(chart).map_err(err)?;
    let (root, _) = canvas::area(canvas_id)?;
    crate::plot::robustness_chart(&root, &c).map_err(err)?;
    root.present().map_err(err)
}
