//! The attempt panel's export on [`Studio`] (`www/attempt.js`).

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
}
