//! The studies' face: [`StudyHandle`] runs a study one point at a time (in a worker) —
//! or a pool of workers each searches points (`searchPoint`) and one handle collects them
//! (`addPoint`) — and its table is drawn by the core on a canvas or as SVG.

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
    crate::plot::study(&root, &t).map_err(err)?;
    root.present().map_err(err)
}

/// Exported to JavaScript: a study table's chart as an SVG document.
#[wasm_bindgen(js_name = studySvg)]
pub fn study_svg(table: JsValue, width: u32, height: u32) -> Result<String, JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    crate::plot::study_svg(&t, width.clamp(100, 4000), height.clamp(100, 4000)).map_err(err)
}

/// Exported to JavaScript: the size a study chart is saved at as PNG, `[width, height,
/// scale]`: its SVG drawn at width × height px, rasterised at `scale` times that.
#[wasm_bindgen(js_name = studyPngSize)]
pub fn study_png_size() -> Vec<u32> {
    let (w, h) = crate::plot::STUDY_PNG_CSS_PX;
    vec![w, h, crate::plot::STUDY_PNG_SCALE]
}

/// A design study, one point at a time (for the worker).
#[wasm_bindgen]
pub struct StudyHandle {
    kind: crate::study::Study,
    points: Vec<crate::study::Point>,
    track: Track,
    /// Per point, its result once done (in point order, whoever ran it).
    results: Vec<Option<crate::study::PointResult>>,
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
            results: vec![None; points.len()],
            points,
            track: t,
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

    /// Optimise the first point not done yet; returns how many are done.
    #[wasm_bindgen(js_name = runNext)]
    pub fn run_next(&mut self) -> Result<usize, JsError> {
        if let Some(i) = self.results.iter().position(Option::is_none) {
            let r = crate::study::run_point(&self.points[i], &self.track).map_err(err)?;
            self.results[i] = Some(r);
        }
        Ok(self.done())
    }

    /// Points done.
    pub fn done(&self) -> usize {
        self.results.iter().flatten().count()
    }

    /// The progress line while `running` (point indices) are being searched.
    #[wasm_bindgen(js_name = progressText)]
    pub fn progress_text(&self, running: Vec<u32>) -> String {
        let r: Vec<(usize, &str)> = running
            .iter()
            .filter_map(|&i| {
                self.points
                    .get(i as usize)
                    .map(|p| (i as usize, p.label.as_str()))
            })
            .collect();
        crate::study::progress_text(self.done(), self.points.len(), &r)
    }

    /// Point `i`'s label in words (empty if there is no such point).
    pub fn label(&self, i: usize) -> String {
        self.points
            .get(i)
            .map_or(String::new(), |p| p.label.clone())
    }

    /// Run point `i`'s GA here (a pool worker): `{genes, evaluations, bound}`, `genes`
    /// being its best feasible genes (a Float64Array) or null and `bound` its DP bound on
    /// hydrogen per lap in J (null when none holds), for another handle's `addPoint`.
    #[wasm_bindgen(js_name = searchPoint)]
    pub fn search_point(&self, i: usize) -> Result<JsValue, JsError> {
        let p = self.point(i)?;
        let found = crate::study::search_point(p, &self.track).map_err(err)?;
        let o = js_sys::Object::new();
        let g = match found.genes {
            Some(g) => JsValue::from(js_sys::Float64Array::from(g.as_slice())),
            None => JsValue::NULL,
        };
        let bound = found.bound_hydrogen_j.map_or(JsValue::NULL, JsValue::from);
        for (key, value) in [
            ("genes", g),
            ("evaluations", (found.evaluations as f64).into()),
            ("bound", bound),
        ] {
            js_sys::Reflect::set(&o, &key.into(), &value).map_err(|_| JsError::new(key))?;
        }
        Ok(o.into())
    }

    /// Take point `i`'s result from a worker's `searchPoint` (its genes, or none if it
    /// found no feasible strategy; its bound, J, if any): the lap is re-simulated here, so
    /// the table is the same whichever worker ran the point. Returns how many are done.
    #[wasm_bindgen(js_name = addPoint)]
    pub fn add_point(
        &mut self,
        i: usize,
        genes: Option<Vec<f64>>,
        evaluations: f64,
        bound: Option<f64>,
    ) -> Result<usize, JsError> {
        let p = self.point(i)?;
        let search = crate::study::PointSearch {
            genes,
            evaluations: evaluations as u64,
            bound_hydrogen_j: bound,
        };
        let r = crate::study::point_result(p, &self.track, &search).map_err(err)?;
        self.results[i] = Some(r);
        Ok(self.done())
    }

    /// The table of the points done so far, in point order.
    pub fn table(&self) -> Result<JsValue, JsError> {
        to_js(&self.kind.table(&self.done_results()))
    }

    /// The table as CSV.
    pub fn csv(&self) -> String {
        self.kind.table(&self.done_results()).to_csv()
    }

    /// One line for the page: the study, its points and its method.
    pub fn summary(&self) -> String {
        crate::studio::study_summary(&self.kind.table(&self.done_results()))
    }
}

impl StudyHandle {
    fn point(&self, i: usize) -> Result<&crate::study::Point, JsError> {
        self.points.get(i).ok_or_else(|| {
            JsError::new(&format!(
                "study point {i} does not exist: this study has points 0..{}",
                self.points.len()
            ))
        })
    }

    fn done_results(&self) -> Vec<crate::study::PointResult> {
        self.results.iter().flatten().cloned().collect()
    }
}
