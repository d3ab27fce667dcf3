//! The live traces on a canvas (`www/results.js`): the last lap against distance or time,
//! with the optimiser's overlay, the logged speed, the pinned baseline and what the driver
//! did against the plan, drawn by the core (`plot::traces_marked`).

use super::{canvas, err, Studio};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Studio {
    /// Draw the last lap's traces against `x_column` (`position_m` or `time_s`) on the
    /// canvas `canvas_id`, with the overlay dashed and, when a log is matched, the logged
    /// speed with the simulated one (the difference shaded). Returns the speed panel's
    /// series as drawn: `["simulated"]` or `["simulated", "logged"]`. `marks_json`: what the
    /// driver did against the plan, as `debriefMarks` gives its `marks` (JSON; empty for
    /// none), marked on the speed panel.
    #[wasm_bindgen(js_name = drawTraces)]
    pub fn draw_traces(
        &self,
        canvas_id: &str,
        x_column: &str,
        marks_json: &str,
    ) -> Result<Vec<String>, JsError> {
        let marks: Vec<crate::plot::TraceMark> = if marks_json.trim().is_empty() {
            Vec::new()
        } else {
            serde_json::from_str(marks_json).map_err(err)?
        };
        let t = self.0.trace().map_err(err)?;
        let (root, _) = canvas::area(canvas_id)?;
        let overlay = self.0.overlay().map(|o| o as &dyn crate::plot::Columns);
        let logged = self.0.log_overlay();
        let baseline = self
            .0
            .baseline_trace()
            .map(|b| b as &dyn crate::plot::Columns);
        let drawn = crate::plot::traces_marked(
            &root,
            t,
            x_column,
            overlay,
            logged.as_ref().map(|o| o.speed_kmh.as_slice()),
            baseline,
            &marks,
        )
        .map_err(err)?;
        root.present().map_err(err)?;
        Ok(drawn.into_iter().map(String::from).collect())
    }
}
