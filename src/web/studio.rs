//! [`Studio`]: the page's handle on a core [`crate::studio::Studio`], converting at the
//! edge (text and numbers in, plain objects and typed arrays out, charts onto the page's
//! canvases sized to `devicePixelRatio`).

use super::{canvas, err, to_js};
use crate::studio::{self, OptimiserResult};
use js_sys::{Float64Array, Uint8Array};
use wasm_bindgen::prelude::*;

/// A design, a track and a simulator for them, with the last lap, the drag in progress
/// and the optimiser's overlay (all held by the core).
#[wasm_bindgen]
pub struct Studio(pub(super) studio::Studio);

impl Studio {
    /// The core studio.
    pub fn core(&self) -> &studio::Studio {
        &self.0
    }
}

fn hit_js(h: Option<studio::Hit>) -> Result<JsValue, JsError> {
    to_js(&h)
}

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// A studio for a design file (its built-in track, or the default track if the design
    /// names a file the page has not loaded).
    #[wasm_bindgen(constructor)]
    pub fn new(design_json: &str) -> Result<Studio, JsError> {
        studio::Studio::new(design_json).map(Studio).map_err(err)
    }

    /// The studio the page opens with: a share link's design and track (the URL
    /// fragment, with or without `#`), else the saved state (`savedState()` as stored),
    /// else the defaults. Never fails; `notes()` says what fell back.
    pub fn open(share_fragment: &str, saved_state_json: Option<String>) -> Studio {
        Studio(studio::Studio::open(
            share_fragment,
            saved_state_json.as_deref(),
        ))
    }

    /// What `open` had to fall back on, in words.
    pub fn notes(&self) -> Vec<String> {
        self.0.notes().to_vec()
    }

    /// What the page saves between visits (JSON: `{design, track: {name, text}, per_track,
    /// log: {name, text, packed, options}}`).
    #[wasm_bindgen(js_name = savedState)]
    pub fn saved_state(&self) -> String {
        self.0.saved_state()
    }

    /// The share link's URL fragment (without `#`): the design and the track (an imported
    /// track's file too), compressed.
    #[wasm_bindgen(js_name = shareFragment)]
    pub fn share_fragment(&self) -> String {
        self.0.share_fragment()
    }

    /// What became of the share link the page opened with: `{loaded, message}`, or null
    /// when there was none.
    #[wasm_bindgen(js_name = linkNote)]
    pub fn link_note(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.link_note())
    }

    /// What the page says after "Copy link": the link's length in characters and what it
    /// carries; `copied` false when the browser refused the clipboard.
    #[wasm_bindgen(js_name = shareCopyNote)]
    pub fn share_copy_note(&self, link_chars: usize, copied: bool) -> String {
        self.0.share_copy_note(link_chars, copied)
    }

    /// A share link's fragment with the design alone (the track by its built-in name, or
    /// by the file's name for whoever opens it to import).
    #[wasm_bindgen(js_name = shareFragmentDesignOnly)]
    pub fn share_fragment_design_only(&self) -> String {
        self.0.share_fragment_design_only()
    }

    /// What the page says after "Copy a link to the design alone".
    #[wasm_bindgen(js_name = shareDesignOnlyNote)]
    pub fn share_design_only_note(&self, link_chars: usize, copied: bool) -> String {
        self.0.share_design_only_note(link_chars, copied)
    }

    /// Whether a link of `link_chars` characters is long enough that the page offers the
    /// design alone or the files instead.
    #[wasm_bindgen(js_name = shareLinkIsLong)]
    pub fn share_link_is_long(&self, link_chars: usize) -> bool {
        crate::studio::link::is_long(link_chars)
    }

    /// Replace the design; on error the previous design stays. Returns what migrating an
    /// older schema did (`{from, to, notes}`), or null.
    #[wasm_bindgen(js_name = setDesign)]
    pub fn set_design(&mut self, design_json: &str) -> Result<JsValue, JsError> {
        to_js(&self.0.set_design_json(design_json).map_err(err)?)
    }

    /// Start from a shipped design (by its id in `designList()`); on error the design stays.
    #[wasm_bindgen(js_name = loadBuiltinDesign)]
    pub fn load_builtin_design(&mut self, id: &str) -> Result<(), JsError> {
        self.0.load_builtin_design(id).map_err(err)
    }

    /// Switch the powertrain (`fuel_cell_active`, `parallel_hybrid`, `battery_electric`),
    /// keeping the rest of the car; on error the design stays.
    #[wasm_bindgen(js_name = setConfiguration)]
    pub fn set_configuration(&mut self, name: &str) -> Result<(), JsError> {
        self.0.set_configuration(name).map_err(err)
    }

    /// The design's powertrain (`fuel_cell_active`, `parallel_hybrid`, `battery_electric`).
    pub fn configuration(&self) -> String {
        self.0.configuration().to_string()
    }

    /// What migrating the last loaded design did (`{from, to, notes}`), or null.
    pub fn migration(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.migration())
    }

    /// The editor's fields: `[{key, group, label, unit, value, integer, provenance, …}]`,
    /// values in the units shown.
    #[wasm_bindgen(js_name = fieldViews)]
    pub fn field_views(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.field_views())
    }

    /// The editor's groups in order: `[{title, component, fields}]`, where `component`
    /// (`{key, catalogue, provenance, options: [[id, name]]}`) is the motor's or fuel
    /// cell's catalogue picker, or null.
    #[wasm_bindgen(js_name = fieldGroups)]
    pub fn field_groups(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.field_groups())
    }

    /// Set one field (by key) from a value in the unit shown: a number, or the text the
    /// user typed. On error (plain words for the field, in its units: what is valid) the
    /// design is unchanged.
    #[wasm_bindgen(js_name = setField)]
    pub fn set_field(&mut self, key: &str, value: JsValue) -> Result<(), JsError> {
        match (value.as_f64(), value.as_string()) {
            (Some(v), _) => self.0.set_field(key, v),
            (None, Some(text)) => self.0.set_field_text(key, &text),
            (None, None) => self.0.set_field(key, f64::NAN),
        }
        .map_err(|e| JsError::new(&e.user_message()))
    }

    /// What setting field `key` from `text` would refuse it with, in plain words (the
    /// message shown under the field), or null when the value would be taken.
    #[wasm_bindgen(js_name = fieldRefusal)]
    pub fn field_refusal(&self, key: &str, text: &str) -> Option<String> {
        self.0.field_refusal(key, text)
    }

    /// Use a catalogue entry (by id) for `motor` or `fuel_cell`.
    #[wasm_bindgen(js_name = pickComponent)]
    pub fn pick_component(&mut self, key: &str, id: &str) -> Result<(), JsError> {
        self.0.pick_component(key, id).map_err(err)
    }

    /// Replace `motor` or `fuel_cell` by an editable copy of the one in use.
    #[wasm_bindgen(js_name = customiseComponent)]
    pub fn customise_component(&mut self, key: &str) -> Result<(), JsError> {
        self.0.customise_component(key).map_err(err)
    }

    /// The section and part (`{index, part}`, part `start`, `end` or `body`) at a lap
    /// position within `tolerance_m` of an edge, or null.
    #[wasm_bindgen(js_name = hitSection)]
    pub fn hit_section(&self, x_m: f64, tolerance_m: f64) -> Result<JsValue, JsError> {
        hit_js(self.0.hit(x_m, tolerance_m))
    }

    /// Start dragging what is at `x_m` (see `hitSection`); returns it, or null (nothing
    /// there: then `beginNewSection` draws a new one).
    pub fn grab(&mut self, x_m: f64, tolerance_m: f64) -> Result<JsValue, JsError> {
        hit_js(self.0.grab(x_m, tolerance_m))
    }

    /// Start drawing a new motoring section at `x_m` with `current_a`.
    #[wasm_bindgen(js_name = beginNewSection)]
    pub fn begin_new_section(&mut self, x_m: f64, current_a: f64) {
        self.0.begin_new_section(x_m, current_a)
    }

    /// Move the drag to `x_m`: the strategy follows, kept free of overlaps. Returns
    /// whether the strategy changed (then simulate and redraw).
    #[wasm_bindgen(js_name = dragTo)]
    pub fn drag_to(&mut self, x_m: f64) -> bool {
        self.0.drag_to(x_m)
    }

    /// Whether a drag is in progress.
    #[wasm_bindgen(js_name = isDragging)]
    pub fn is_dragging(&self) -> bool {
        self.0.drag().is_some()
    }

    /// End the drag (the strategy stays as dragged).
    #[wasm_bindgen(js_name = endDrag)]
    pub fn end_drag(&mut self) {
        self.0.end_drag()
    }

    /// The design as JSON.
    #[wasm_bindgen(js_name = designJson)]
    pub fn design_json(&self) -> String {
        self.0.design_json()
    }

    /// The strategy's sections as drawn: `[{kind, start_m, end_m, start_node, end_node,
    /// label}]`.
    #[wasm_bindgen(js_name = sectionViews)]
    pub fn section_views(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.section_views())
    }

    /// The strategy as a plain list of sections (the design file's form).
    pub fn strategy(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.design().strategy)
    }

    /// Import a track file's text (any supported format); on error the current track
    /// stays. Returns the summary.
    #[wasm_bindgen(js_name = setTrack)]
    pub fn set_track(&mut self, name: &str, text: &str) -> Result<JsValue, JsError> {
        to_js(&self.0.set_track_text(name, text).map_err(err)?)
    }

    /// Import a track file's bytes: an Excel workbook (`.xlsx`, kept as a data URL of its
    /// bytes) or text in UTF-8, UTF-16 or Latin-1, in any supported format; on error the
    /// current track stays. Returns the summary.
    #[wasm_bindgen(js_name = setTrackFile)]
    pub fn set_track_file(&mut self, name: &str, bytes: &[u8]) -> Result<JsValue, JsError> {
        let source = crate::track::TrackSource::from_bytes(name, bytes);
        to_js(&self.0.set_track_source(source).map_err(err)?)
    }

    /// Use a built-in track; returns its summary.
    #[wasm_bindgen(js_name = useBuiltinTrack)]
    pub fn use_builtin_track(&mut self, name: &str) -> Result<JsValue, JsError> {
        to_js(&self.0.use_builtin_track(name).map_err(err)?)
    }

    /// Where the track came from: `{name, text}` (`text` empty for a built-in track).
    #[wasm_bindgen(js_name = trackSource)]
    pub fn track_source(&self) -> Result<JsValue, JsError> {
        to_js(self.0.track_source())
    }

    /// What the track picker shows for the track loaded: `{builtin, label}` (`builtin`
    /// null for an imported file, whose own entry `label` names it).
    #[wasm_bindgen(js_name = trackPicker)]
    pub fn track_picker(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.track_picker())
    }

    /// The track summary.
    #[wasm_bindgen(js_name = trackSummary)]
    pub fn track_summary(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.track_summary())
    }

    /// The track summary in words (what the import produced, every corner).
    #[wasm_bindgen(js_name = trackSummaryText)]
    pub fn track_summary_text(&self) -> String {
        studio::summary_text(&self.0.track_summary())
    }

    /// Plan east coordinates of every node, m.
    #[wasm_bindgen(js_name = trackEast)]
    pub fn track_east(&self) -> Float64Array {
        Float64Array::from(self.0.track().east_m.as_slice())
    }

    /// Smoothed elevation of every node, m.
    #[wasm_bindgen(js_name = trackElevation)]
    pub fn track_elevation(&self) -> Float64Array {
        Float64Array::from(self.0.track().elevation_m.as_slice())
    }

    /// Plan north coordinates of every node, m.
    #[wasm_bindgen(js_name = trackNorth)]
    pub fn track_north(&self) -> Float64Array {
        Float64Array::from(self.0.track().north_m.as_slice())
    }

    /// Distance along the lap of the node nearest to a plan point, m (the pointer snaps
    /// to the lap).
    #[wasm_bindgen(js_name = nearestPositionM)]
    pub fn nearest_position_m(&self, east_m: f64, north_m: f64) -> f64 {
        self.0.nearest_position_m(east_m, north_m)
    }

    /// Every node's pixel on a plan map `width × height` (CSS px): `[x0, y0, x1, y1, …]`.
    #[wasm_bindgen(js_name = mapPixels)]
    pub fn map_pixels(&self, width: f64, height: f64) -> Float64Array {
        Float64Array::from(self.0.map_pixels(width, height).as_slice())
    }

    /// The lap position under pixel (`px`, `py`) of a plan map `width × height`, m.
    #[wasm_bindgen(js_name = mapPositionAt)]
    pub fn map_position_at(&self, px: f64, py: f64, width: f64, height: f64) -> f64 {
        self.0.map_position_at(px, py, width, height)
    }

    /// The pixel `[x, y]` of a lap position on a plan map `width × height`.
    #[wasm_bindgen(js_name = mapPixelAt)]
    pub fn map_pixel_at(&self, x_m: f64, width: f64, height: f64) -> Float64Array {
        let (x, y) = self.0.map_pixel_at(x_m, width, height);
        Float64Array::from([x, y].as_slice())
    }

    /// Metres along the lap that `px` pixels span on a plan map `width × height`.
    #[wasm_bindgen(js_name = mapMetresPerPx)]
    pub fn map_metres_per_px(&self, px: f64, width: f64, height: f64) -> f64 {
        self.0.map_metres_per_px(px, width, height)
    }

    /// The elevation profile's label, with its range.
    #[wasm_bindgen(js_name = profileLabel)]
    pub fn profile_label(&self) -> String {
        self.0.profile_label()
    }

    /// The label at the end of the section strip (the lap's length).
    #[wasm_bindgen(js_name = stripEndLabel)]
    pub fn strip_end_label(&self) -> String {
        self.0.strip_end_label()
    }

    /// The map's guide for colouring by `column` in `bands` bands: `{title, colours,
    /// low_text, high_text, motoring_colour, motoring_text, marks: [[node, label]],
    /// arrows: [node]}`.
    #[wasm_bindgen(js_name = mapGuide)]
    pub fn map_guide(&self, column: &str, bands: usize) -> Result<JsValue, JsError> {
        to_js(&self.0.map_guide(column, bands).map_err(err)?)
    }

    /// The colour band (`0..bands`) of every node by a trace column of the last lap.
    #[wasm_bindgen(js_name = mapBands)]
    pub fn map_bands(&self, column: &str, bands: usize) -> Result<Uint8Array, JsError> {
        Ok(Uint8Array::from(
            self.0.map_bands(column, bands).map_err(err)?.as_slice(),
        ))
    }

    /// Replace the design's strategy (a JSON list of sections); its shape is checked
    /// against the track (order, overlap, ranges).
    #[wasm_bindgen(js_name = setStrategy)]
    pub fn set_strategy(&mut self, strategy_json: &str) -> Result<(), JsError> {
        self.0.set_strategy_json(strategy_json).map_err(err)
    }

    /// Add a motoring section from the map or the keyboard, clipped so it overlaps
    /// nothing; returns whether it was added.
    #[wasm_bindgen(js_name = addSection)]
    pub fn add_section(
        &mut self,
        start_m: f64,
        length_m: f64,
        current_a: f64,
    ) -> Result<bool, JsError> {
        self.0
            .add_section(start_m, length_m, current_a)
            .map_err(err)
    }

    /// Apply an optimiser's result (`OptimizerHandle.best()`: its strategy, and its
    /// motor and gear ratio where the optimiser changed them); on error nothing changes.
    #[wasm_bindgen(js_name = applyResult)]
    pub fn apply_result(&mut self, best: JsValue) -> Result<(), JsError> {
        let r: OptimiserResult = serde_wasm_bindgen::from_value(best).map_err(err)?;
        self.0.apply_result(&r).map_err(err)
    }

    /// Undo the last edit (design, strategy, track, drag, applied result or calibration);
    /// returns whether there was one. The log stays; simulate and redraw after.
    pub fn undo(&mut self) -> bool {
        self.0.undo()
    }

    /// Redo the last edit undone; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        self.0.redo()
    }

    /// Whether there is an edit to undo.
    #[wasm_bindgen(js_name = canUndo)]
    pub fn can_undo(&self) -> bool {
        self.0.can_undo()
    }

    /// Whether there is an undone edit to redo.
    #[wasm_bindgen(js_name = canRedo)]
    pub fn can_redo(&self) -> bool {
        self.0.can_redo()
    }

    /// What `undo` would revert, in words (`undo: vehicle mass 120 kg`), or undefined.
    #[wasm_bindgen(js_name = undoLabel)]
    pub fn undo_label(&self) -> Option<String> {
        self.0.undo_label()
    }

    /// What `redo` would do again, in words (`redo: vehicle mass 120 kg`), or undefined.
    #[wasm_bindgen(js_name = redoLabel)]
    pub fn redo_label(&self) -> Option<String> {
        self.0.redo_label()
    }

    /// Simulate the lap (with trace); returns the result without the trace.
    pub fn simulate(&mut self) -> Result<JsValue, JsError> {
        to_js(self.0.simulate())
    }

    /// The last lap's results as rows: `[{key, text, big}]`.
    #[wasm_bindgen(js_name = resultRows)]
    pub fn result_rows(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.result_rows().map_err(err)?)
    }

    /// The verdict on the last lap: `{valid, text}`, `text` its score or what is wrong.
    pub fn verdict(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.verdict().map_err(err)?)
    }

    /// The last lap's trace as CSV (column names with units, one row per node).
    #[wasm_bindgen(js_name = traceCsv)]
    pub fn trace_csv(&self) -> Result<String, JsError> {
        self.0.trace_csv().map_err(err)
    }

    /// Draw the last lap's energy breakdown as a Sankey diagram on the canvas `canvas_id`.
    #[wasm_bindgen(js_name = drawBreakdown)]
    pub fn draw_breakdown(&self, canvas_id: &str) -> Result<(), JsError> {
        let links = self.0.sankey_links().map_err(err)?;
        let (root, _) = canvas::area(canvas_id)?;
        crate::plot::sankey(&root, studio::BREAKDOWN_TITLE, &links).map_err(err)?;
        root.present().map_err(err)
    }

    /// The last lap's energy breakdown as an SVG document.
    #[wasm_bindgen(js_name = breakdownSvg)]
    pub fn breakdown_svg(&self, width: u32, height: u32) -> Result<String, JsError> {
        crate::plot::sankey_svg(
            studio::BREAKDOWN_TITLE,
            &self.0.sankey_links().map_err(err)?,
            width.clamp(100, 4000),
            height.clamp(100, 4000),
        )
        .map_err(err)
    }

    /// Draw the last lap's operating points on the transparent canvas `points_canvas_id`
    /// (cleared first), laid over the motor's efficiency map on `map_canvas_id`. The map
    /// is computed once per design (it depends on the motor and the bus voltage only) and
    /// drawn again only when it changed or its canvas was resized.
    #[wasm_bindgen(js_name = drawEfficiencyMap)]
    pub fn draw_efficiency_map(
        &mut self,
        map_canvas_id: &str,
        points_canvas_id: &str,
    ) -> Result<(), JsError> {
        use crate::plot::Layers;
        let points = self.0.operating_points().map_err(err)?;
        let (map, fresh) = self.0.efficiency_map();
        // Fitting clears a canvas: the map is fitted (and drawn) only when it must be.
        if fresh || canvas::needs_fit(map_canvas_id)? {
            let (root, _) = canvas::area(map_canvas_id)?;
            crate::plot::efficiency_map(&root, map, &[], Layers::Map).map_err(err)?;
            root.present().map_err(err)?;
        }
        let (root, _) = canvas::area(points_canvas_id)?;
        crate::plot::efficiency_map(&root, map, &points, Layers::Points).map_err(err)?;
        root.present().map_err(err)
    }

    /// Set (an `OptimizerHandle.bestTraces()` object) or clear (null) the traces drawn
    /// dashed over the lap.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, traces: JsValue) -> Result<(), JsError> {
        let overlay = if traces.is_null() || traces.is_undefined() {
            None
        } else {
            Some(serde_wasm_bindgen::from_value(traces).map_err(err)?)
        };
        self.0.set_overlay(overlay);
        Ok(())
    }

    /// Whether an overlay is set.
    #[wasm_bindgen(js_name = hasOverlay)]
    pub fn has_overlay(&self) -> bool {
        self.0.overlay().is_some()
    }

    /// Import a logged lap's text (CSV, GPX, RaceChrono or TrackAddict) named `name` and
    /// match it onto the track, with the page's import fields as typed (`speed_unit`:
    /// `km/h`, `m/s`, `mph` or blank; the wheel circumference in m and the ticks per turn,
    /// blank for none); returns the match report. On error (which says which line and why,
    /// or that the log is not on this track) the previous log stays.
    #[wasm_bindgen(js_name = setLog)]
    pub fn set_log(
        &mut self,
        name: &str,
        text: &str,
        speed_unit: &str,
        wheel_circumference_m: &str,
        ticks_per_revolution: &str,
    ) -> Result<JsValue, JsError> {
        let o = crate::log::ReadOptions::from_fields(
            speed_unit,
            wheel_circumference_m,
            ticks_per_revolution,
        )
        .map_err(err)?;
        to_js(self.0.set_log_text_with(name, text, &o).map_err(err)?)
    }

    /// Read the loaded log again with the import fields as typed (see `setLog`); on error
    /// the log stays as it was.
    #[wasm_bindgen(js_name = setLogOptions)]
    pub fn set_log_options(
        &mut self,
        speed_unit: &str,
        wheel_circumference_m: &str,
        ticks_per_revolution: &str,
    ) -> Result<(), JsError> {
        let o = crate::log::ReadOptions::from_fields(
            speed_unit,
            wheel_circumference_m,
            ticks_per_revolution,
        )
        .map_err(err)?;
        self.0.set_log_options(&o).map_err(err)
    }

    /// The options the loaded log was read with, for the page's fields after a reload:
    /// `{speed_unit, wheel_circumference_m, ticks_per_revolution}` (null for none).
    #[wasm_bindgen(js_name = logOptions)]
    pub fn log_options(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.log_options())
    }

    /// What the page saves when the log does not fit the browser's storage: the saved
    /// state without the log.
    #[wasm_bindgen(js_name = savedStateWithoutLog)]
    pub fn saved_state_without_log(&self) -> String {
        self.0.saved_state_without_log()
    }

    /// Tell the core what became of the log when the page saved its state (`stored`; else
    /// whether the storage works at all): the log's text says so.
    #[wasm_bindgen(js_name = markLogStored)]
    pub fn mark_log_stored(&mut self, stored: bool, storage_available: bool) {
        self.0.mark_log_stored(stored, storage_available)
    }

    /// Forget the logged lap.
    #[wasm_bindgen(js_name = clearLog)]
    pub fn clear_log(&mut self) {
        self.0.clear_log()
    }

    /// Whether a logged lap is loaded.
    #[wasm_bindgen(js_name = hasLog)]
    pub fn has_log(&self) -> bool {
        self.0.has_log()
    }

    /// The match report of the logged lap on this track (`{samples, matched, laps,
    /// median_offset_m, …}`), or null.
    #[wasm_bindgen(js_name = logReport)]
    pub fn log_report(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.log_report())
    }

    /// The logged lap in words: its match report, the import's notes, or why it is not on
    /// this track; empty without a log.
    #[wasm_bindgen(js_name = logText)]
    pub fn log_text(&self) -> String {
        self.0.log_text()
    }

    /// How the logged speed compares with the last lap's: `{lap, covered, nodes, rms_kmh,
    /// mean_kmh, worst_start_m, worst_end_m, worst_start_node, worst_end_node,
    /// worst_mean_kmh}`, or null.
    #[wasm_bindgen(js_name = logDifference)]
    pub fn log_difference(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.log_difference())
    }

    /// What the driver did on the logged lap shown, against the plan: `{lap, words, marks:
    /// [{position_m, plan_m, label}]}`, or null (no log on this track, or none it can say).
    #[wasm_bindgen(js_name = debriefMarks)]
    pub fn debrief_marks(&self) -> Result<JsValue, JsError> {
        match self.0.debrief_marks() {
            Some(d) => to_js(&d),
            None => Ok(JsValue::NULL),
        }
    }

    /// The comparison in words; empty when there is none.
    #[wasm_bindgen(js_name = logDifferenceText)]
    pub fn log_difference_text(&self) -> String {
        self.0.log_difference_text()
    }

    /// Fit C_rr and C_D·A to the logged lap's coast-downs for this design on this track.
    /// `ranges` is the text of coasting ranges in metres along the lap (`250-560, 900-1100`;
    /// blank: found from the log's motor channel); `fix` holds one at the design's value
    /// (`crr`, `cda`, or blank for neither). Returns the calibration (`{rolling_resistance,
    /// cda_m2, ci95, correlation, road_load_n, fixed, split, …}`); a refusal says why.
    pub fn calibrate(
        &mut self,
        ranges: &str,
        fit_coast_mass: bool,
        fix: &str,
    ) -> Result<JsValue, JsError> {
        let r = crate::calibrate::parse_coast_ranges(ranges).map_err(err)?;
        let fix = crate::calibrate::Fixed::parse(fix).map_err(err)?;
        to_js(self.0.calibrate(r, fit_coast_mass, fix).map_err(err)?)
    }

    /// The last fit in words (values with 95 % intervals, residual, samples); empty when
    /// there is none (or the design or track changed since).
    #[wasm_bindgen(js_name = calibrationText)]
    pub fn calibration_text(&self) -> String {
        self.0
            .calibration()
            .map(crate::calibrate::calibration_text)
            .unwrap_or_default()
    }

    /// Draw the last fit over its coasting samples on the canvas `canvas_id`.
    #[wasm_bindgen(js_name = drawCalibration)]
    pub fn draw_calibration(&self, canvas_id: &str) -> Result<(), JsError> {
        let c = self
            .0
            .calibration()
            .ok_or_else(|| JsError::new("no calibration: run the fit first"))?;
        let (root, _) = canvas::area(canvas_id)?;
        crate::plot::coast_fit(&root, c).map_err(err)?;
        root.present().map_err(err)
    }

    /// Use the fitted values in the design, with the provenance "calibrated from <log> on
    /// <date>" (`date` as YYYY-MM-DD, from the page: the core has no clock). On error the
    /// design stays.
    #[wasm_bindgen(js_name = useCalibration)]
    pub fn use_calibration(&mut self, date: &str) -> Result<(), JsError> {
        self.0.use_calibration(date).map_err(err)
    }

    /// The node of the last lap under a pointer at `px` (CSS px) on a traces canvas
    /// `width_px` wide (CSS px) drawn against `x_column` (the same layout as `drawTraces`).
    #[wasm_bindgen(js_name = traceIndexAtPixel)]
    pub fn trace_index_at_pixel(
        &self,
        x_column: &str,
        px: f64,
        width_px: f64,
    ) -> Result<usize, JsError> {
        self.0
            .trace_index_at_pixel(x_column, px, width_px)
            .map_err(err)
    }

    /// For the browser benchmark: simulate the lap `n` times (with or without its trace)
    /// inside wasm, without building a JS result; returns the total hydrogen, J (so the
    /// work cannot be skipped). JavaScript times the call.
    #[wasm_bindgen(js_name = benchLaps)]
    pub fn bench_laps(&mut self, n: u32, trace: bool) -> f64 {
        self.0.bench_laps(n, trace)
    }

    /// Each violated constraint of the last lap, in words (in the order of
    /// `simulate().violations`).
    #[wasm_bindgen(js_name = violationMessages)]
    pub fn violation_messages(&self) -> Vec<String> {
        self.0.violations().into_iter().map(|v| v.text).collect()
    }

    /// Each violated constraint of the last lap: `[{text, at_m}]` (`at_m` null when it
    /// has no place on the lap).
    pub fn violations(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.violations())
    }

    /// Every trace column's value at node `index` of the last lap, in the order of
    /// `traceColumns()`.
    #[wasm_bindgen(js_name = traceAt)]
    pub fn trace_at(&self, index: usize) -> Result<Float64Array, JsError> {
        Ok(Float64Array::from(
            self.0.trace_row(index).map_err(err)?.as_slice(),
        ))
    }

    /// The hover read-out at node `index` of the last lap, in words with units.
    pub fn readout(&self, index: usize) -> Result<String, JsError> {
        self.0.readout(index).map_err(err)
    }

    /// The node of the last lap whose `column` value (a rising one: `position_m`,
    /// `time_s`) is nearest to `value`: what the pointer is over on the traces.
    #[wasm_bindgen(js_name = traceIndexAt)]
    pub fn trace_index_at(&self, column: &str, value: f64) -> Result<usize, JsError> {
        self.0.trace_index_at(column, value).map_err(err)
    }

    /// A trace column of the last lap (see `traceColumns`), one value per node.
    #[wasm_bindgen(js_name = traceColumn)]
    pub fn trace_column(&self, name: &str) -> Result<Float64Array, JsError> {
        Ok(Float64Array::from(self.0.trace_column(name).map_err(err)?))
    }

    /// The number of sections the optimiser searches (the braking one included).
    #[wasm_bindgen(js_name = optimiserSections)]
    pub fn optimiser_sections(&self) -> usize {
        self.0.optimiser_setup().sections
    }

    /// Set the number of sections the optimiser searches (2 to 20); an edit Undo takes
    /// back. On error nothing changes.
    #[wasm_bindgen(js_name = setOptimiserSections)]
    pub fn set_optimiser_sections(&mut self, sections: usize) -> Result<(), JsError> {
        self.0
            .set_optimiser_sections(sections)
            .map_err(|e| err(e.user_message()))
    }

    /// The GA settings the optimiser and the studies run with (an object for the
    /// worker's messages).
    #[wasm_bindgen(js_name = optimiserSettings)]
    pub fn optimiser_settings(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.optimiser_settings())
    }

    /// "Use this point": write point `index` of a study run (`run`: `{name, design,
    /// track, settings, options}` as the page sent it to the worker) into the design, with
    /// `strategy` (the point's best in the table, or null) — one edit Undo takes back.
    /// Returns what was done, in words; on error nothing changes.
    #[wasm_bindgen(js_name = useStudyPoint)]
    pub fn use_study_point(
        &mut self,
        run: JsValue,
        index: usize,
        strategy: JsValue,
    ) -> Result<String, JsError> {
        let run: studio::StudyRunInfo = serde_wasm_bindgen::from_value(run).map_err(err)?;
        let strategy: Option<crate::strategy::Strategy> =
            serde_wasm_bindgen::from_value(strategy).map_err(err)?;
        self.0
            .use_study_point(&run, index, strategy.as_ref())
            .map_err(|e| err(e.user_message()))
    }
}

impl From<studio::Studio> for Studio {
    fn from(s: studio::Studio) -> Studio {
        Studio(s)
    }
}
