//! The optimiser's face: [`OptimizerHandle`] steps the GA from a Web Worker and reports
//! the DP bound for its best; [`solve_bound`] solves the bound for a design alone.

use super::{err, to_js, track_from};
use crate::design::Design;
use crate::optimize::{GaSettings, Optimizer};
use crate::studio::{self, OptimiserResult};
use crate::track::Track;
use wasm_bindgen::prelude::*;

/// The GA for a design on a track, stepped from a Web Worker.
#[wasm_bindgen]
pub struct OptimizerHandle {
    optimizer: Optimizer,
    design: Design,
    track: Track,
}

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
        let design = Design::from_json(design_json).map_err(err)?;
        let track = track_from(track_name, track_text)?;
        let s: GaSettings = serde_json::from_str(settings_json).map_err(err)?;
        let optimizer = Optimizer::new(&design, &track, s).map_err(err)?;
        Ok(OptimizerHandle {
            optimizer,
            design,
            track,
        })
    }

    /// Run up to `generations` more generations; returns the progress, with `text`, the
    /// line the page shows.
    pub fn step(&mut self, generations: usize) -> Result<JsValue, JsError> {
        let p = self.optimizer.step(generations);
        let mut v = serde_json::to_value(&p).map_err(err)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("text".into(), studio::progress_text(&p).into());
        }
        to_js(&v)
    }

    /// The best feasible strategy's live traces so far (`{position_m, time_s,
    /// speed_kmh, motor_power_w, fuel_cell_power_w, supercap_energy_j}`, one value per
    /// node), or null if none is feasible yet: the page draws them over the current lap.
    #[wasm_bindgen(js_name = bestTraces)]
    pub fn best_traces(&mut self) -> Result<JsValue, JsError> {
        match self.optimizer.best() {
            Some(b) => to_js(&studio::live_traces(&b)),
            None => Ok(JsValue::NULL),
        }
    }

    /// The best feasible strategy and its lap (`{strategy, gear_ratio, motor, result}`),
    /// or null if none was found.
    pub fn best(&mut self) -> Result<JsValue, JsError> {
        match self.optimizer.best() {
            Some(b) => to_js(&serde_json::json!({
                "strategy": b.strategy,
                "gear_ratio": b.gear_ratio,
                "motor": b.motor,
                "result": b.result,
            })),
            None => Ok(JsValue::NULL),
        }
    }

    /// The DP bound for the best's motor and gear ratio and the gap of its hydrogen to it
    /// (`{hydrogen_j, km_per_m3, approximate, lap_time_s, gap, text}`), or for the
    /// design alone (no gap) if nothing feasible was found.
    pub fn bound(&mut self) -> Result<JsValue, JsError> {
        let best = self.optimizer.best();
        let r = studio::bound_report(
            &self.design,
            &self.track,
            best.as_ref().map(OptimiserResult::from).as_ref(),
            best.as_ref().map(|b| b.result.energy_j.hydrogen),
        )
        .map_err(err)?;
        to_js(&r)
    }
}

/// Exported to JavaScript: the DP bound for a design on a track (a built-in name, or a
/// file's text) on the default grid: `{hydrogen_j, km_per_m3, approximate, lap_time_s,
/// gap, text}`, where `gap` (`{gap_pct, approximate, text}`) compares `ga_hydrogen_j` (an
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
    to_js(&studio::bound_report(&d, &t, None, ga_hydrogen_j).map_err(err)?)
}
