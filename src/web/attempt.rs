//! The attempt panel's and the driver plan's exports on [`Studio`] (`www/attempt.js`,
//! `www/plan.js`).

use super::{to_js, Studio};
use wasm_bindgen::prelude::*;

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// The whole attempt with the design's strategies (`{rows, total, valid, reasons,
    /// strategies}`, every figure written by the core).
    #[wasm_bindgen(js_name = attemptView)]
    pub fn attempt_view(&mut self) -> Result<JsValue, JsError> {
        to_js(&self.0.attempt_view())
    }

    /// The driver plan as a self-contained page (HTML), or an error in words.
    #[wasm_bindgen(js_name = driverPlanHtml)]
    pub fn driver_plan_html(&self) -> Result<String, JsError> {
        self.0.driver_plan_html().map_err(super::err)
    }
}
