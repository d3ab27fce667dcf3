//! The studies' face: [`StudyHandle`] holds a study's run ([`crate::study::StudyRun`]):
//! the coordinating worker asks it for jobs (`nextJob`: a point's bound, or one seed's
//! search of it), a pool worker runs each (`runJob`) and the coordinator hands the answer
//! back (`answer`), so the table is the same however the jobs were shared. Its table is
//! drawn by the core on a canvas, as a PNG-sized canvas or as SVG.

use super::{canvas, err, to_js, track_from};
use crate::design::Design;
use crate::optimize::GaSettings;
use crate::study::{Answer, Job, PointSearch, PointStart, StudyOptions, StudyRun};
use plotters::prelude::IntoDrawingArea;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Exported to JavaScript: draw a study table (as `StudyHandle.table()` returns it) on
/// the canvas `canvas_id` (sized to `devicePixelRatio`).
#[wasm_bindgen(js_name = drawStudy)]
pub fn draw_study(canvas_id: &str, table: JsValue) -> Result<(), JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    let (root, _) = canvas::area(canvas_id)?;
    crate::plot::study(&root, &t).map_err(err)?;
    root.present().map_err(err)
}

/// Exported to JavaScript: draw a study table for export on `canvas` (one not in the page
/// will do): laid out at `width` × `height` CSS pixels, its backing store `scale` times
/// as large (1 to 4), so that `canvas.toBlob` gives a PNG that reads at print size
/// (at [`crate::plot::STUDY_PNG_CSS_PX`] and [`crate::plot::STUDY_PNG_SCALE`], 1600 × 900
/// pixels).
#[wasm_bindgen(js_name = drawStudyExport)]
pub fn draw_study_export(
    canvas: web_sys::HtmlCanvasElement,
    table: JsValue,
    width: u32,
    height: u32,
    scale: f64,
) -> Result<(), JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    let (w, h) = (width.clamp(100, 4000), height.clamp(100, 4000));
    let scale = if scale.is_finite() {
        scale.clamp(1.0, 4.0)
    } else {
        2.0
    };
    let (bw, bh) = (
        (w as f64 * scale).round() as u32,
        (h as f64 * scale).round() as u32,
    );
    canvas.set_width(bw);
    canvas.set_height(bh);
    let context = canvas
        .get_context("2d")
        .map_err(|e| JsError::new(&format!("{e:?}")))?
        .and_then(|c| c.dyn_into::<web_sys::CanvasRenderingContext2d>().ok())
        .ok_or_else(|| JsError::new("the export canvas has no 2D context"))?;
    context
        .set_transform(scale, 0.0, 0.0, scale, 0.0, 0.0)
        .map_err(|e| JsError::new(&format!("{e:?}")))?;
    let backend = plotters_canvas::CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| JsError::new("the export canvas has no 2D context"))?;
    let root = backend.into_drawing_area().shrink((0, 0), (w, h));
    crate::plot::study(&root, &t).map_err(err)?;
    root.present().map_err(err)
}

/// Exported to JavaScript: a study table's chart as an SVG document.
#[wasm_bindgen(js_name = studySvg)]
pub fn study_svg(table: JsValue, width: u32, height: u32) -> Result<String, JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    crate::plot::study_svg(&t, width.clamp(100, 4000), height.clamp(100, 4000)).map_err(err)
}

/// Exported to JavaScript: the study options the page starts from (`{seeds, range,
/// robust}`: three seeds, the study's own range).
#[wasm_bindgen(js_name = studyOptions)]
pub fn study_options() -> Result<JsValue, JsError> {
    to_js(&StudyOptions::default())
}

/// Exported to JavaScript: the size a study chart is saved at as PNG, `[width, height,
/// scale]`: drawn at width × height CSS px, its backing store `scale` times that.
#[wasm_bindgen(js_name = studyPngSize)]
pub fn study_png_size() -> Vec<u32> {
    let (w, h) = crate::plot::STUDY_PNG_CSS_PX;
    vec![w, h, crate::plot::STUDY_PNG_SCALE]
}

/// A design study's run, job by job (for the coordinating worker and each pool worker).
#[wasm_bindgen]
pub struct StudyHandle(StudyRun);

/// Exported to JavaScript.
#[wasm_bindgen]
impl StudyHandle {
    /// A study by name (`sections`, `gear`, …) for a design on a track, GA settings as
    /// JSON (`{}` for the defaults) and options as JSON (`{"seeds": 3, "range": [3, 20],
    /// "robust": [12, 11, 40]}`, each optional; `{}` for three seeds over the study's own
    /// range).
    #[wasm_bindgen(constructor)]
    pub fn new(
        name: &str,
        design_json: &str,
        track_name: &str,
        track_text: &str,
        settings_json: &str,
        options_json: &str,
    ) -> Result<StudyHandle, JsError> {
        let kind = crate::study::Study::from_name(name).map_err(err)?;
        let d = Design::from_json(design_json).map_err(err)?;
        let t = track_from(track_name, track_text)?;
        let s: GaSettings = serde_json::from_str(settings_json).map_err(err)?;
        let o: StudyOptions = serde_json::from_str(options_json).map_err(err)?;
        Ok(StudyHandle(
            StudyRun::new(kind, &d, &t, &s, o).map_err(|e| err(e.user_message()))?,
        ))
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the study has no points.
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Points done (every seed in).
    pub fn done(&self) -> usize {
        self.0.done()
    }

    /// Whether every point is done.
    pub fn finished(&self) -> bool {
        self.0.finished()
    }

    /// Jobs handed out and not answered yet.
    #[wasm_bindgen(js_name = runningJobs)]
    pub fn running_jobs(&self) -> usize {
        self.0.running().len()
    }

    /// The next job (`{kind: "prepare", point}` or `{kind: "search", point, seed}`), now
    /// counted as running; null when none is ready (every job handed out, or the rest
    /// wait for a bound being solved).
    #[wasm_bindgen(js_name = nextJob)]
    pub fn next_job(&mut self) -> Result<JsValue, JsError> {
        match self.0.next_job() {
            Some(j) => to_js(&j),
            None => Ok(JsValue::NULL),
        }
    }

    /// What point `i`'s preparation found, as JSON for a pool worker's `runJob` (empty
    /// before it is in).
    #[wasm_bindgen(js_name = startOf)]
    pub fn start_of(&self, i: usize) -> Result<String, JsError> {
        match self.0.start(i) {
            Some(s) => serde_json::to_string(s).map_err(err),
            None => Ok(String::new()),
        }
    }

    /// Run a job here (a pool worker), `start_json` being what the point's preparation
    /// found (`startOf`, for a search). The answer: `{start}` (JSON) for a preparation,
    /// `{genes, evaluations}` for a search (`genes` a Float64Array, or null if it found no
    /// feasible strategy), for the coordinator's `answer`.
    #[wasm_bindgen(js_name = runJob)]
    pub fn run_job(&self, job: JsValue, start_json: &str) -> Result<JsValue, JsError> {
        let job: Job = serde_wasm_bindgen::from_value(job).map_err(err)?;
        let point = self.0.point(job.point()).map_err(err)?;
        let start: Option<PointStart> = if start_json.is_empty() {
            None
        } else {
            Some(serde_json::from_str(start_json).map_err(err)?)
        };
        let answer =
            crate::study::run_job(job, point, start.as_ref(), self.0.track()).map_err(err)?;
        let o = js_sys::Object::new();
        let set = |key: &str, value: JsValue| {
            js_sys::Reflect::set(&o, &key.into(), &value).map_err(|_| JsError::new(key))
        };
        match answer {
            Answer::Start(s) => {
                set("start", serde_json::to_string(&s).map_err(err)?.into())?;
            }
            Answer::Search(s) => {
                let g = match s.genes {
                    Some(g) => JsValue::from(js_sys::Float64Array::from(g.as_slice())),
                    None => JsValue::NULL,
                };
                set("genes", g)?;
                set("evaluations", (s.evaluations as f64).into())?;
            }
        }
        Ok(o.into())
    }

    /// Take a job's answer from a pool worker (`runJob`'s): a point's start as JSON, or a
    /// seed's genes (none if it found no feasible strategy) and laps. The lap of each
    /// seed's best is re-simulated here once a point's seeds are all in, so the table is
    /// the same whichever worker ran which job. Returns how many points are done.
    pub fn answer(
        &mut self,
        job: JsValue,
        start_json: Option<String>,
        genes: Option<Vec<f64>>,
        evaluations: f64,
    ) -> Result<usize, JsError> {
        let job: Job = serde_wasm_bindgen::from_value(job).map_err(err)?;
        let a = match (job, start_json) {
            (Job::Prepare { .. }, Some(s)) => Answer::Start(serde_json::from_str(&s).map_err(err)?),
            _ => {
                let bound = self.0.start(job.point()).and_then(|s| s.bound_hydrogen_j);
                Answer::Search(PointSearch {
                    genes,
                    evaluations: evaluations as u64,
                    bound_hydrogen_j: bound,
                })
            }
        };
        self.0.answer(job, a).map_err(err)?;
        Ok(self.0.done())
    }

    /// Forget the jobs handed out (the study was cancelled).
    pub fn cancel(&mut self) {
        self.0.cancel();
    }

    /// The progress line: points done and what is running, by point and seed.
    #[wasm_bindgen(js_name = progressText)]
    pub fn progress_text(&self) -> String {
        self.0.progress_text()
    }

    /// Point `i`'s label in words (empty if there is no such point).
    pub fn label(&self, i: usize) -> String {
        self.0.point(i).map_or(String::new(), |p| p.label.clone())
    }

    /// The table of the points done so far, in point order.
    pub fn table(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.table())
    }

    /// The table as CSV.
    pub fn csv(&self) -> String {
        self.0.table().to_csv()
    }

    /// The robustness check's answer (`{candidates, variations, header, cells, findings,
    /// …}`), or null for a study's own run.
    pub fn robustness(&self) -> Result<JsValue, JsError> {
        match self.0.robustness() {
            Some(r) => to_js(&r),
            None => Ok(JsValue::NULL),
        }
    }

    /// The robustness check as CSV (empty for a study's own run).
    #[wasm_bindgen(js_name = robustnessCsv)]
    pub fn robustness_csv(&self) -> String {
        self.0.robustness().map_or(String::new(), |r| r.to_csv())
    }

    /// One line for the page: the study, its points and its method.
    pub fn summary(&self) -> String {
        crate::studio::study_summary(&self.0.table())
    }
}
