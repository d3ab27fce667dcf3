//! The attempt panel's and the driver plan's exports on [`Studio`] (`www/attempt.js`,
//! `www/plan.js`), the drivable plan's among them.

use super::{to_js, Studio};
use crate::studio::plan::DrivableForm;
use wasm_bindgen::prelude::*;

/// Plan the whole attempt of a design on a track with GA settings (JSON) and the DP's
/// estimate over it, on this thread (the optimiser's worker calls it): `{strategies (JSON
/// for `Studio.applyAttemptPlan`), summary, attempt}`, every word and number the core's.
#[wasm_bindgen(js_name = planAttempt)]
pub fn plan_attempt(
    design_json: &str,
    track_name: &str,
    track_text: &str,
    settings_json: &str,
) -> Result<JsValue, JsError> {
    let (design, track, s) =
        super::optimize::inputs(design_json, track_name, track_text, settings_json)?;
    let plan = crate::optimize::attempt::plan_attempt(
        &design,
        &track,
        &s,
        Some(&crate::optimize::bound::BoundSettings::default()),
        &mut crate::optimize::attempt::run_here,
    )
    .map_err(super::err)?;
    let strategies = crate::studio::attempt::AttemptStrategies {
        first_lap_strategy: plan.first_lap_strategy.clone(),
        strategy: plan.strategy.clone(),
        last_lap_strategy: plan.last_lap_strategy.clone(),
        lap_time_margin_s: None,
    };
    to_js(&serde_json::json!({
        "strategies": serde_json::to_string(&strategies).map_err(super::err)?,
        "summary": plan.summary(&design.environment.hydrogen),
        "feasible": plan.attempt.feasible,
    }))
}

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// The whole attempt with the design's strategies (`{rows, total, valid, reasons,
    /// strategies}`, every figure written by the core).
    #[wasm_bindgen(js_name = attemptView)]
    pub fn attempt_view(&mut self) -> Result<JsValue, JsError> {
        to_js(&self.0.attempt_view())
    }

    /// Use a planned attempt's strategies (`planAttempt`'s `strategies`) in the design: one
    /// edit, undone by Undo.
    #[wasm_bindgen(js_name = applyAttemptPlan)]
    pub fn apply_attempt_plan(&mut self, strategies_json: &str) -> Result<(), JsError> {
        self.0
            .apply_attempt_plan(strategies_json)
            .map_err(super::err)
    }

    /// The driver plan as a page (HTML), with the ahead-or-behind sheet when asked for and
    /// what the driver did when a log is loaded, or an error in words.
    #[wasm_bindgen(js_name = driverPlanHtml)]
    pub fn driver_plan_html(&self, ahead_behind: bool) -> Result<String, JsError> {
        self.0.driver_plan_html(ahead_behind).map_err(super::err)
    }

    /// The design's plan made drivable under the form's settings (`form_json`: `{levels,
    /// snap_m, min_section_m}` as typed), not yet used: `{finding, moves, rows,
    /// strategies}` (`strategies`: JSON for `applyDrivablePlan`), or an error in words
    /// naming the field.
    #[wasm_bindgen(js_name = drivablePlan)]
    pub fn drivable_plan(&self, form_json: &str) -> Result<JsValue, JsError> {
        let form: DrivableForm = serde_json::from_str(form_json).map_err(|_| {
            JsError::new("The drivable plan's settings cannot be read: reload the page.")
        })?;
        to_js(&self.0.drivable_plan(&form).map_err(super::err)?)
    }

    /// Use a drivable plan's strategies in the design: one edit, undone by Undo.
    #[wasm_bindgen(js_name = applyDrivablePlan)]
    pub fn apply_drivable_plan(&mut self, strategies_json: &str) -> Result<(), JsError> {
        self.0
            .apply_drivable_plan(strategies_json)
            .map_err(super::err)
    }
}

/// The drivable plan's form defaults, as text (`{levels, snap_m, min_section_m}`).
#[wasm_bindgen(js_name = drivableDefaults)]
pub fn drivable_defaults() -> Result<JsValue, JsError> {
    to_js(&DrivableForm::defaults())
}
