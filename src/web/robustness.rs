//! The "How sure is the plan" panel's exports (`www/robustness.js`): the form's defaults,
//! the Monte Carlo on a worker (`robustnessCheck`), its histograms on a canvas, and the
//! robust plan (`robustPlan`).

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

/// The robust plan (`robustness::robust_plan`) of the design with the page's GA settings
/// (JSON), the form's tolerances and the share of attempts on time as typed, on this thread
/// (a worker calls it): `{finding, rows, met, margin_s, strategies}` (`strategies`: JSON for
/// `Studio.applyAttemptPlan`, the margin with them), or an error in words.
#[wasm_bindgen(js_name = robustPlan)]
pub fn robust_plan_js(
    design_json: &str,
    track_name: &str,
    track_text: &str,
    settings_json: &str,
    form_json: &str,
    hold_text: &str,
) -> Result<JsValue, JsError> {
    let (design, track, ga) =
        super::optimize::inputs(design_json, track_name, track_text, settings_json)?;
    let form: RobustnessForm = serde_json::from_str(form_json).map_err(err)?;
    let settings = form
        .settings(design.environment.wind.gust_m_s)
        .map_err(err)?;
    let hold = crate::robustness::parse_hold(hold_text).map_err(err)?;
    let rp = crate::robustness::robust_plan(
        &design,
        &track,
        &ga,
        &settings,
        hold,
        &mut crate::optimize::attempt::run_here,
    )
    .map_err(err)?;
    let strategies = crate::studio::attempt::AttemptStrategies {
        first_lap_strategy: rp.plan.first_lap_strategy.clone(),
        strategy: rp.plan.strategy.clone(),
        last_lap_strategy: rp.plan.last_lap_strategy.clone(),
        lap_time_margin_s: Some(rp.margin_s),
    };
    to_js(&serde_json::json!({
        "finding": rp.finding,
        "rows": rp.rows(),
        "met": rp.met,
        "margin_s": rp.margin_s,
        "strategies": serde_json::to_string(&strategies).map_err(err)?,
    }))
}

/// Draw a check's histograms (`robustnessCheck`'s `chart`) on the canvas `canvas_id`.
#[wasm_bindgen(js_name = drawRobustness)]
pub fn draw_robustness(canvas_id: &str, chart: JsValue) -> Result<(), JsError> {
    let c: RobustnessChart = serde_wasm_bindgen::from_value(chart).map_err(err)?;
    let (root, _) = canvas::area(canvas_id)?;
    crate::plot::robustness_chart(&root, &c).map_err(err)?;
    root.present().map_err(err)
}
