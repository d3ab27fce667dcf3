//! The log panel's "Make a track from this log" (`www/logs.js`) on [`Studio`].

use super::{err, Studio};
use wasm_bindgen::prelude::*;

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// Make a track from a logged lap's positions, load it (the strategy and rules follow;
    /// one edit to undo) and match the log onto it; the import fields as for `setLog`.
    /// Returns what was made, in words. On error nothing changes.
    #[wasm_bindgen(js_name = makeTrackFromLog)]
    pub fn make_track_from_log(
        &mut self,
        name: &str,
        text: &str,
        speed_unit: &str,
        wheel_circumference_m: &str,
        ticks_per_revolution: &str,
    ) -> Result<String, JsError> {
        let o = crate::log::ReadOptions::from_fields(
            speed_unit,
            wheel_circumference_m,
            ticks_per_revolution,
        )
        .map_err(err)?;
        self.0.make_track_from_log(name, text, &o).map_err(err)
    }
}
