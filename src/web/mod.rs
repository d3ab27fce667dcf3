//! The wasm-bindgen face: thin handles over the core types, nothing else. Every export
//! returns `Result<_, JsError>` carrying the core's message; structured values cross
//! with serde-wasm-bindgen as plain objects, long traces as `Float64Array`. Nothing here
//! panics on input a page can send: a failed edit leaves the previous state in place.

use crate::design::Design;
use crate::optimize::{GaSettings, Optimizer};
use crate::sim::{LapResult, Simulator, TRACE_COLUMNS};
use crate::strategy::{Part, Strategy};
use crate::track::{Track, TrackOptions, BUILTIN_TRACKS, DEFAULT_TRACK};
use js_sys::Float64Array;
use serde::Serialize;
use wasm_bindgen::prelude::*;

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// A built-in track by name, or a file's text (when given) named `name`.
fn track_from(name: &str, text: &str) -> Result<Track, JsError> {
    if text.is_empty() {
        Track::builtin(name)
    } else {
        Track::from_text(name, text, &TrackOptions::default())
    }
    .map_err(err)
}

/// Install the panic hook (a panic is a bug; this makes it readable in the console).
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Exported to JavaScript: the default design file (JSON).
#[wasm_bindgen(js_name = defaultDesignJson)]
pub fn default_design_json() -> String {
    crate::design::DEFAULT_DESIGN_JSON.to_string()
}

/// Exported to JavaScript: names of the built-in tracks.
#[wasm_bindgen(js_name = builtinTracks)]
pub fn builtin_tracks() -> Vec<String> {
    BUILTIN_TRACKS.iter().map(|(n, _)| n.to_string()).collect()
}

/// Exported to JavaScript: the fixed workload's results, bit for bit (compare with the
/// native `determinism` binary).
#[wasm_bindgen(js_name = determinismReport)]
pub fn determinism_report() -> String {
    crate::selfcheck::determinism_report()
}

/// Exported to JavaScript: the motor catalogue, each entry with its provenance.
#[wasm_bindgen(js_name = motorCatalogue)]
pub fn motor_catalogue() -> Result<JsValue, JsError> {
    to_js(&crate::motor::catalogue())
}

/// Exported to JavaScript: the fuel-cell catalogue, each entry with its provenance.
#[wasm_bindgen(js_name = fuelCellCatalogue)]
pub fn fuel_cell_catalogue() -> Result<JsValue, JsError> {
    to_js(&crate::fuel_cell::catalogue())
}

/// Exported to JavaScript: the trace column names (with units).
#[wasm_bindgen(js_name = traceColumns)]
pub fn trace_columns() -> Vec<String> {
    TRACE_COLUMNS.iter().map(|s| s.to_string()).collect()
}

/// A drag in progress on the map or the strip.
#[derive(Debug, Clone)]
enum Drag {
    /// Section `index`'s `part`, grabbed at `grab_m`, of the strategy as it was.
    Section {
        origin: Strategy,
        index: usize,
        part: Part,
        grab_m: f64,
    },
    /// A new motoring section from `from_m` at `current_a`, added to the strategy as it
    /// was.
    New {
        origin: Strategy,
        from_m: f64,
        current_a: f64,
    },
}

/// The trace columns the page draws live.
const LIVE_COLUMNS: [&str; 6] = [
    "position_m",
    "time_s",
    "speed_kmh",
    "motor_power_w",
    "fuel_cell_power_w",
    "supercap_energy_j",
];

/// Shortest section the page lets a drag make, m.
const MIN_SECTION_M: f64 = 5.0;

/// A design, a track and a simulator for them, with the last lap.
#[wasm_bindgen]
pub struct Studio {
    design: Design,
    track: Track,
    sim: Simulator,
    last: Option<LapResult>,
    drag: Option<Drag>,
    migration: Option<crate::design::Migration>,
    /// The optimiser's best so far (its `bestTraces`), drawn dashed over the lap.
    overlay: Option<std::collections::BTreeMap<String, Vec<f64>>>,
    /// The motor's efficiency map as last drawn (None after any design change).
    efficiency: Option<crate::motor::EfficiencyMap>,
}

impl Studio {
    /// Rebuild for a design and track; a strategy that does not fit the track is replaced
    /// by [`Strategy::starter`].
    fn rebuild(&mut self, mut design: Design, track: Track) -> Result<(), JsError> {
        let sim = Simulator::new(&design, &track).map_err(err)?;
        if sim.check_strategy(&design.strategy).is_err() {
            design.strategy = Strategy::starter(track.length_m);
        }
        self.design = design;
        self.track = track;
        self.sim = sim;
        self.last = None;
        self.efficiency = None;
        Ok(())
    }
}

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// A studio for a design file (its built-in track, or the default track if the design
    /// names a file the page has not loaded).
    #[wasm_bindgen(constructor)]
    pub fn new(design_json: &str) -> Result<Studio, JsError> {
        let (design, migration) = Design::from_json_migrating(design_json).map_err(err)?;
        let name = if BUILTIN_TRACKS.iter().any(|(n, _)| *n == design.track) {
            design.track.clone()
        } else {
            DEFAULT_TRACK.to_string()
        };
        let track = Track::builtin(&name).map_err(err)?;
        let sim = Simulator::new(&design, &track).map_err(err)?;
        Ok(Studio {
            design,
            track,
            sim,
            last: None,
            drag: None,
            migration,
            overlay: None,
            efficiency: None,
        })
    }

    /// Replace the design; on error the previous design stays. Returns what migrating an
    /// older schema did (`{from, to, notes}`), or null.
    #[wasm_bindgen(js_name = setDesign)]
    pub fn set_design(&mut self, design_json: &str) -> Result<JsValue, JsError> {
        let (d, m) = Design::from_json_migrating(design_json).map_err(err)?;
        let t = self.track.clone();
        self.rebuild(d, t)?;
        self.migration = m;
        to_js(&self.migration)
    }

    /// What migrating the last loaded design did (`{from, to, notes}`), or null.
    pub fn migration(&self) -> Result<JsValue, JsError> {
        to_js(&self.migration)
    }

    /// The editor's fields: `[{key, group, label, unit, value, integer, provenance, …}]`,
    /// values in the units shown.
    #[wasm_bindgen(js_name = fieldViews)]
    pub fn field_views(&self) -> Result<JsValue, JsError> {
        to_js(&crate::fields::field_views(&self.design))
    }

    /// Set one field (by key) from a value in the unit shown; on error (which names the
    /// field, the value and what is valid) the design is unchanged.
    #[wasm_bindgen(js_name = setField)]
    pub fn set_field(&mut self, key: &str, value: f64) -> Result<(), JsError> {
        let d = crate::fields::set_field(&self.design, key, value).map_err(err)?;
        let t = self.track.clone();
        self.rebuild(d, t)
    }

    /// The section and part (`{index, part}`, part `start`, `end` or `body`) at a lap
    /// position within `tolerance_m` of an edge, or null.
    #[wasm_bindgen(js_name = hitSection)]
    pub fn hit_section(&self, x_m: f64, tolerance_m: f64) -> Result<JsValue, JsError> {
        hit_js(self.hit(x_m, tolerance_m))
    }

    /// Start dragging what is at `x_m` (see `hitSection`); returns it, or null (nothing
    /// there: then `beginNewSection` draws a new one).
    pub fn grab(&mut self, x_m: f64, tolerance_m: f64) -> Result<JsValue, JsError> {
        let h = self.hit(x_m, tolerance_m);
        self.drag = h.map(|(index, part)| Drag::Section {
            origin: self.design.strategy.clone(),
            index,
            part,
            grab_m: x_m,
        });
        hit_js(h)
    }

    /// Start drawing a new motoring section at `x_m` with `current_a`.
    #[wasm_bindgen(js_name = beginNewSection)]
    pub fn begin_new_section(&mut self, x_m: f64, current_a: f64) {
        self.drag = Some(Drag::New {
            origin: self.design.strategy.clone(),
            from_m: x_m,
            current_a,
        });
    }

    /// Move the drag to `x_m`: the strategy follows, kept free of overlaps. Returns
    /// whether the strategy changed (then simulate and redraw).
    #[wasm_bindgen(js_name = dragTo)]
    pub fn drag_to(&mut self, x_m: f64) -> bool {
        let (lap, stops) = (self.track.length_m, self.sim.stops_m());
        let next = match &self.drag {
            None => return false,
            Some(Drag::Section {
                origin,
                index,
                part,
                grab_m,
            }) => origin.dragged(*index, *part, *grab_m, x_m, lap, stops, MIN_SECTION_M),
            Some(Drag::New {
                origin,
                from_m,
                current_a,
            }) => {
                let (a, b) = (from_m.min(x_m).round(), from_m.max(x_m).round());
                let mut s = origin.clone();
                if !s.add_motor_section(a, b - a, *current_a, lap, stops, MIN_SECTION_M) {
                    s = origin.clone();
                }
                s
            }
        };
        if next == self.design.strategy || self.sim.check_strategy(&next).is_err() {
            return false;
        }
        self.design.strategy = next;
        true
    }

    /// End the drag (the strategy stays as dragged).
    #[wasm_bindgen(js_name = endDrag)]
    pub fn end_drag(&mut self) {
        self.drag = None;
    }

    /// The design as JSON.
    #[wasm_bindgen(js_name = designJson)]
    pub fn design_json(&self) -> String {
        self.design.to_json()
    }

    /// Import a track file's text (any supported format); on error the current track
    /// stays. Returns the summary.
    #[wasm_bindgen(js_name = setTrack)]
    pub fn set_track(&mut self, name: &str, text: &str) -> Result<JsValue, JsError> {
        let t = Track::from_text(name, text, &TrackOptions::default()).map_err(err)?;
        let d = self.design.clone();
        self.rebuild(d, t)?;
        to_js(&self.track.summary())
    }

    /// Use a built-in track; returns its summary.
    #[wasm_bindgen(js_name = useBuiltinTrack)]
    pub fn use_builtin_track(&mut self, name: &str) -> Result<JsValue, JsError> {
        let t = Track::builtin(name).map_err(err)?;
        let d = self.design.clone();
        self.rebuild(d, t)?;
        to_js(&self.track.summary())
    }

    /// The track summary.
    #[wasm_bindgen(js_name = trackSummary)]
    pub fn track_summary(&self) -> Result<JsValue, JsError> {
        to_js(&self.track.summary())
    }

    /// Plan east coordinates of every node, m.
    #[wasm_bindgen(js_name = trackEast)]
    pub fn track_east(&self) -> Float64Array {
        Float64Array::from(self.track.east_m.as_slice())
    }

    /// Smoothed elevation of every node, m.
    #[wasm_bindgen(js_name = trackElevation)]
    pub fn track_elevation(&self) -> Float64Array {
        Float64Array::from(self.track.elevation_m.as_slice())
    }

    /// Plan north coordinates of every node, m.
    #[wasm_bindgen(js_name = trackNorth)]
    pub fn track_north(&self) -> Float64Array {
        Float64Array::from(self.track.north_m.as_slice())
    }

    /// Distance along the lap of the node nearest to a plan point, m (the pointer snaps
    /// to the lap).
    #[wasm_bindgen(js_name = nearestPositionM)]
    pub fn nearest_position_m(&self, east_m: f64, north_m: f64) -> f64 {
        let (e, n) = (&self.track.east_m, &self.track.north_m);
        let mut best = (f64::INFINITY, 0usize);
        for i in 0..self.track.steps() {
            let d = (e[i] - east_m) * (e[i] - east_m) + (n[i] - north_m) * (n[i] - north_m);
            if d < best.0 {
                best = (d, i);
            }
        }
        self.track.x_m(best.1)
    }

    /// Replace the design's strategy (a JSON list of sections); its shape is checked
    /// against the track (order, overlap, ranges).
    #[wasm_bindgen(js_name = setStrategy)]
    pub fn set_strategy(&mut self, strategy_json: &str) -> Result<(), JsError> {
        let s = Strategy::from_json(strategy_json).map_err(err)?;
        self.sim.check_strategy(&s).map_err(err)?;
        self.design.strategy = s;
        Ok(())
    }

    /// Add a motoring section from the map or the keyboard, clipped so it overlaps
    /// nothing (see [`Strategy::add_motor_section`]); returns whether it was added.
    #[wasm_bindgen(js_name = addSection)]
    pub fn add_section(
        &mut self,
        start_m: f64,
        length_m: f64,
        current_a: f64,
    ) -> Result<bool, JsError> {
        let mut s = self.design.strategy.clone();
        if !s.add_motor_section(
            start_m,
            length_m,
            current_a,
            self.track.length_m,
            self.sim.stops_m(),
            5.0,
        ) {
            return Ok(false);
        }
        self.sim.check_strategy(&s).map_err(err)?;
        self.design.strategy = s;
        Ok(true)
    }

    /// Simulate the lap (with trace); returns the result without the trace.
    pub fn simulate(&mut self) -> Result<JsValue, JsError> {
        let r = self.sim.simulate(&self.design.strategy, true);
        let v = to_js(&r)?;
        self.last = Some(r);
        Ok(v)
    }

    /// Draw the last lap's energy breakdown as a Sankey diagram on the canvas `canvas_id`.
    #[wasm_bindgen(js_name = drawBreakdown)]
    pub fn draw_breakdown(&self, canvas_id: &str) -> Result<(), JsError> {
        let root = canvas_area(canvas_id)?;
        crate::plot::sankey(&root, "This lap's energy, J", &self.breakdown_links()?)
            .map_err(|e| JsError::new(&e))?;
        root.present().map_err(err)
    }

    /// The last lap's energy breakdown as an SVG document.
    #[wasm_bindgen(js_name = breakdownSvg)]
    pub fn breakdown_svg(&self, width: u32, height: u32) -> Result<String, JsError> {
        crate::plot::sankey_svg(
            "This lap's energy, J",
            &self.breakdown_links()?,
            width.clamp(100, 4000),
            height.clamp(100, 4000),
        )
        .map_err(|e| JsError::new(&e))
    }

    /// Draw the last lap's operating points on the transparent canvas `points_canvas_id`
    /// (the page clears it first), laid over the motor's efficiency map on
    /// `map_canvas_id`. The map is computed and drawn only when the design has changed
    /// since the last call (it depends on the motor and the bus voltage only).
    #[wasm_bindgen(js_name = drawEfficiencyMap)]
    pub fn draw_efficiency_map(
        &mut self,
        map_canvas_id: &str,
        points_canvas_id: &str,
    ) -> Result<(), JsError> {
        use crate::plot::Layers;
        if self.efficiency.is_none() {
            let map = self
                .sim
                .motor()
                .efficiency_map(self.design.powertrain.bus_voltage_v, 48, 36);
            let root = canvas_area(map_canvas_id)?;
            crate::plot::efficiency_map(&root, &map, &[], Layers::Map)
                .map_err(|e| JsError::new(&e))?;
            root.present().map_err(err)?;
            self.efficiency = Some(map);
        }
        let map = self
            .efficiency
            .as_ref()
            .ok_or_else(|| JsError::new("no efficiency map"))?;
        let (rpm, tq) = (
            self.trace_column_slice("motor_speed_rpm")?,
            self.trace_column_slice("motor_torque_nm")?,
        );
        // Every other metre is enough for the eye.
        let points: Vec<(f64, f64)> = rpm
            .iter()
            .copied()
            .zip(tq.iter().copied())
            .step_by(2)
            .collect();
        let root = canvas_area(points_canvas_id)?;
        crate::plot::efficiency_map(&root, map, &points, Layers::Points)
            .map_err(|e| JsError::new(&e))?;
        root.present().map_err(err)
    }

    /// Set (an `OptimizerHandle.bestTraces()` object) or clear (null) the traces drawn
    /// dashed over the lap.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, traces: JsValue) -> Result<(), JsError> {
        self.overlay = if traces.is_null() || traces.is_undefined() {
            None
        } else {
            Some(serde_wasm_bindgen::from_value(traces).map_err(err)?)
        };
        Ok(())
    }

    /// Whether an overlay is set.
    #[wasm_bindgen(js_name = hasOverlay)]
    pub fn has_overlay(&self) -> bool {
        self.overlay.is_some()
    }

    /// Draw the last lap's traces against `x_column` (`position_m` or `time_s`) on the
    /// canvas `canvas_id`, with the overlay dashed.
    #[wasm_bindgen(js_name = drawTraces)]
    pub fn draw_traces(&self, canvas_id: &str, x_column: &str) -> Result<(), JsError> {
        let t = self
            .last
            .as_ref()
            .and_then(|r| r.trace.as_ref())
            .ok_or_else(|| JsError::new("no lap simulated yet"))?;
        let root = canvas_area(canvas_id)?;
        let overlay = self
            .overlay
            .as_ref()
            .map(|o| o as &dyn crate::plot::Columns);
        crate::plot::traces(&root, t, x_column, overlay).map_err(|e| JsError::new(&e))?;
        root.present().map_err(err)
    }

    /// The node of the last lap under a pointer at `px` on a traces canvas `width_px`
    /// wide drawn against `x_column` (the same layout as `drawTraces`).
    #[wasm_bindgen(js_name = traceIndexAtPixel)]
    pub fn trace_index_at_pixel(
        &self,
        x_column: &str,
        px: f64,
        width_px: f64,
    ) -> Result<usize, JsError> {
        let t = self
            .last
            .as_ref()
            .and_then(|r| r.trace.as_ref())
            .ok_or_else(|| JsError::new("no lap simulated yet"))?;
        let overlay = self
            .overlay
            .as_ref()
            .map(|o| o as &dyn crate::plot::Columns);
        let x_max = crate::plot::trace_x_max(t, x_column, overlay);
        self.trace_index_at(x_column, crate::plot::trace_x_at_pixel(px, width_px, x_max))
    }

    /// For the browser benchmark: simulate the lap `n` times (with or without its trace)
    /// inside wasm, without building a JS result; returns the total hydrogen, J (so the
    /// work cannot be skipped). JavaScript times the call.
    #[wasm_bindgen(js_name = benchLaps)]
    pub fn bench_laps(&mut self, n: u32, trace: bool) -> f64 {
        (0..n)
            .map(|_| {
                self.sim
                    .simulate(&self.design.strategy, trace)
                    .energy_j
                    .hydrogen
            })
            .sum()
    }

    /// Each violated constraint of the last lap, in words (in the order of
    /// `simulate().violations`).
    #[wasm_bindgen(js_name = violationMessages)]
    pub fn violation_messages(&self) -> Vec<String> {
        self.last
            .as_ref()
            .map(|r| r.violations.iter().map(|v| v.to_string()).collect())
            .unwrap_or_default()
    }

    /// Every trace column's value at node `index` of the last lap, in the order of
    /// `traceColumns()`: the hover read-out.
    #[wasm_bindgen(js_name = traceAt)]
    pub fn trace_at(&self, index: usize) -> Result<Float64Array, JsError> {
        let t = self
            .last
            .as_ref()
            .and_then(|r| r.trace.as_ref())
            .ok_or_else(|| JsError::new("no lap simulated yet"))?;
        let row: Vec<f64> = TRACE_COLUMNS
            .iter()
            .map(|c| {
                t.column(c)
                    .and_then(|col| col.get(index).copied())
                    .unwrap_or(f64::NAN)
            })
            .collect();
        Ok(Float64Array::from(row.as_slice()))
    }

    /// The node of the last lap whose `column` value (a rising one: `position_m`,
    /// `time_s`) is nearest to `value`: what the pointer is over on the traces.
    #[wasm_bindgen(js_name = traceIndexAt)]
    pub fn trace_index_at(&self, column: &str, value: f64) -> Result<usize, JsError> {
        let c = self.trace_column_slice(column)?;
        if c.is_empty() || !value.is_finite() {
            return Ok(0);
        }
        let k = c.partition_point(|&v| v < value).min(c.len() - 1);
        Ok(if k > 0 && (value - c[k - 1]) < (c[k] - value) {
            k - 1
        } else {
            k
        })
    }

    /// A trace column of the last lap (see `traceColumns`), one value per node.
    #[wasm_bindgen(js_name = traceColumn)]
    pub fn trace_column(&self, name: &str) -> Result<Float64Array, JsError> {
        Ok(Float64Array::from(self.trace_column_slice(name)?))
    }
}

/// A hit as `{index, part}`, or null.
fn hit_js(h: Option<(usize, Part)>) -> Result<JsValue, JsError> {
    to_js(&h.map(|(index, part)| serde_json::json!({ "index": index, "part": part })))
}

impl Studio {
    fn hit(&self, x_m: f64, tolerance_m: f64) -> Option<(usize, Part)> {
        self.design
            .strategy
            .hit(x_m, tolerance_m, self.track.length_m, self.sim.stops_m())
    }

    fn breakdown_links(&self) -> Result<Vec<(String, String, f64)>, JsError> {
        let r = self
            .last
            .as_ref()
            .ok_or_else(|| JsError::new("no lap simulated yet"))?;
        Ok(crate::study::sankey_links(&r.energy_j)
            .into_iter()
            .map(|(a, b, j)| (a.to_string(), b.to_string(), j))
            .collect())
    }

    fn trace_column_slice(&self, name: &str) -> Result<&[f64], JsError> {
        let t = self
            .last
            .as_ref()
            .and_then(|r| r.trace.as_ref())
            .ok_or_else(|| JsError::new("no lap simulated yet"))?;
        t.column(name).ok_or_else(|| {
            JsError::new(&format!(
                "no trace column `{name}`; columns: {}",
                TRACE_COLUMNS.join(", ")
            ))
        })
    }
}

/// The GA, stepped from a Web Worker.
#[wasm_bindgen]
pub struct OptimizerHandle(Optimizer);

/// Exported to JavaScript.
#[wasm_bindgen]
impl OptimizerHandle {
    /// An optimiser for a design on a track (a built-in name, or a file's text), with GA
    /// settings as JSON (`{}` for the defaults).
    #[wasm_bindgen(constructor)]
    pub fn new(
        design_json: &str,
        track_name: &str,
        track_text: &str,
        settings_json: &str,
    ) -> Result<OptimizerHandle, JsError> {
        let d = Design::from_json(design_json).map_err(err)?;
        let t = track_from(track_name, track_text)?;
        let s: GaSettings = serde_json::from_str(settings_json).map_err(err)?;
        Ok(OptimizerHandle(Optimizer::new(&d, &t, s).map_err(err)?))
    }

    /// Run up to `generations` more generations; returns the progress.
    pub fn step(&mut self, generations: usize) -> Result<JsValue, JsError> {
        to_js(&self.0.step(generations))
    }

    /// The best feasible strategy's traces so far (`{position_m, time_s, speed_kmh,
    /// motor_power_w, fuel_cell_power_w, supercap_energy_j}`, one value per node), or null
    /// if none is feasible yet: the page draws them over the current lap while the GA runs.
    #[wasm_bindgen(js_name = bestTraces)]
    pub fn best_traces(&mut self) -> Result<JsValue, JsError> {
        let Some(b) = self.0.best() else {
            return Ok(JsValue::NULL);
        };
        let Some(t) = b.result.trace.as_ref() else {
            return Ok(JsValue::NULL);
        };
        let mut m = serde_json::Map::new();
        for c in LIVE_COLUMNS {
            m.insert(c.to_string(), serde_json::json!(t.column(c).unwrap_or(&[])));
        }
        to_js(&m)
    }

    /// The best feasible strategy and its lap, or null if none was found.
    pub fn best(&mut self) -> Result<JsValue, JsError> {
        match self.0.best() {
            Some(b) => to_js(
                &serde_json::json!({ "strategy": b.strategy, "gear_ratio": b.gear_ratio, "motor": b.motor, "result": b.result }),
            ),
            None => Ok(JsValue::NULL),
        }
    }
}

/// Exported to JavaScript: the DP bound for a design on a track (a built-in name, or a
/// file's text) on the default grid: `{hydrogen_j, km_per_m3, approximate, lap_time_s,
/// gap}`, where `gap` (`{gap_pct, approximate, text}`) compares `ga_hydrogen_j` (an
/// optimiser's best, J) with the bound when it is given.
#[wasm_bindgen(js_name = solveBound)]
pub fn solve_bound(
    design_json: &str,
    track_name: &str,
    track_text: &str,
    ga_hydrogen_j: Option<f64>,
) -> Result<JsValue, JsError> {
    let d = Design::from_json(design_json).map_err(err)?;
    let t = track_from(track_name, track_text)?;
    let mut sim = Simulator::new(&d, &t).map_err(err)?;
    let b =
        crate::optimize::bound::solve(&mut sim, &crate::optimize::bound::BoundSettings::default())
            .map_err(err)?;
    to_js(&serde_json::json!({
        "hydrogen_j": b.hydrogen_j,
        "km_per_m3": b.result.km_per_m3,
        "approximate": b.approximate,
        "lap_time_s": b.result.lap_time_s,
        "gap": ga_hydrogen_j.map(|h| crate::optimize::bound::gap(h, b.hydrogen_j, b.approximate)),
    }))
}

/// A plotters drawing area on the page's canvas `canvas_id` (main thread only).
fn canvas_area(
    canvas_id: &str,
) -> Result<
    plotters::drawing::DrawingArea<plotters_canvas::CanvasBackend, plotters::coord::Shift>,
    JsError,
> {
    use plotters::prelude::IntoDrawingArea;
    plotters_canvas::CanvasBackend::new(canvas_id)
        .map(IntoDrawingArea::into_drawing_area)
        .ok_or_else(|| JsError::new(&format!("no canvas with id `{canvas_id}`")))
}

/// Exported to JavaScript: draw a study table (as `StudyHandle.table()` returns it) on
/// the canvas `canvas_id`.
#[wasm_bindgen(js_name = drawStudy)]
pub fn draw_study(canvas_id: &str, table: JsValue) -> Result<(), JsError> {
    let t: crate::plot::TableView = serde_wasm_bindgen::from_value(table).map_err(err)?;
    let root = canvas_area(canvas_id)?;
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
}
