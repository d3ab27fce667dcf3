//! The studies' face: [`StudyHandle`] runs a study one point at a time (in the worker),
//! and its table is drawn by the core on a canvas or as SVG.

use super::{canvas, err, to_js, track_from};
use crate::design::Design;
use crate::optimize::GaSettings;
use crate::track::Track;
use wasm_bindgen::prelude::*;

/// Exported to JavaScript: draw a study table (as `StudyHandle.table()` returns it) on
/// the canvas `canvas_id` (sized to `devicePixelRatio`).
#[wasm_bindgen(js_name = drawStudy)]
pub fn draw_study(canvas_id: &str, table: JsValue) -> Result<(), JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    let (root, _) = canvas::area(canvas_id)?;
    crate::plot::study(&root, &t).map_err(|e| JsError::new(&e))?;
    root.present().map_err(err)
}

/// Exported to JavaScript: a study table's chart as an SVG document.
#[wasm_bindgen(js_name = studySvg)]
pub fn study_svg(table: JsValue, width: u32, height: u32) -> Result<String, JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    crate::plot::study_svg(&t, width.clamp(100, 4000), height.clamp(100, 4000))
        .map_err(|e| JsError::new(&e))
}

/// A design study, one point at a time (for the worker).
#[wasm_bindgen]
pub struct StudyHandle {
    kind: crate::study::Study,
    points: Vec<crate::study::Point>,
    track: Track,
    results: Vec<crate::study::PointResult>,
}

/// Exported to JavaScript.
#[wasm_bindgen]
impl StudyHandle {
    /// A study by name (`sections`, `gear`, …) for a design on a track, GA settings as
    /// JSON (`{}` for the defaults).
    #[wasm_bindgen(constructor)]
    pub fn new(
        name: &str,
        design_json: &str,
        track_name: &str,
        track_text: &str,
        settings_json: &str,
    ) -> Result<StudyHandle, JsError> {
        let kind = crate::study::Study::from_name(name).map_err(err)?;
        let d = Design::from_json(design_json).map_err(err)?;
        let t = track_from(track_name, track_text)?;
        let s: GaSettings = serde_json::from_str(settings_json).map_err(err)?;
        let points = kind.points(&d, &s);
        Ok(StudyHandle {
            kind,
            points,
            track: t,
            results: Vec::new(),
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the study has no points.
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Optimise the next point; returns how many are done.
    #[wasm_bindgen(js_name = runNext)]
    pub fn run_next(&mut self) -> Result<usize, JsError> {
        if let Some(p) = self.points.get(self.results.len()) {
            let r = crate::study::run_point(p, &self.track).map_err(err)?;
            self.results.push(r);
        }
        Ok(self.results.len())
    }

    /// The table of the points done so far.
    pub fn table(&self) -> Result<JsValue, JsError> {
        to_js(&self.kind.table(&self.results))
    }

    /// The table as CSV.
    pub fn csv(&self) -> String {
        self.kind.table(&self.results).to_csv()
    }

    /// One line for the page: the study, its points and its method.
    pub fn summary(&self) -> String {
        crate::studio::study_summary(&self.kind.table(&self.results))
    }
}
