//! The optimiser's face: [`OptimizerHandle`] steps the GA from a Web Worker (or hands out
//! each generation's laps, [`OptimizerHandle::ask`], to a pool of workers running
//! [`EvaluatorHandle`]s) and reports the DP bound for its best; [`solve_bound`] solves the
//! bound for a design alone.

use super::{err, to_js, track_from};
use crate::design::Design;
use crate::optimize::{Evaluator, GaSettings, Optimizer, Outcome};
use crate::studio::{self, OptimiserResult};
use crate::track::Track;
use wasm_bindgen::prelude::*;

/// The GA for a design on a track, stepped from a Web Worker.
#[wasm_bindgen]
pub struct OptimizerHandle {
    optimizer: Optimizer,
    design: Design,
    track: Track,
    /// The DP bound of the design, once `seedFromBound` solved it.
    bound: Option<crate::optimize::bound::Bound>,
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
        let (design, track, s) = inputs(design_json, track_name, track_text, settings_json)?;
        let optimizer = Optimizer::new(&design, &track, s).map_err(err)?;
        Ok(OptimizerHandle {
            optimizer,
            design,
            track,
            bound: None,
        })
    }

    /// Solve the DP bound of the design first and seed the population from its policy
    /// projected onto the sections, as `mileage optimize` does (so the page and the
    /// command line find the same best); returns how many individuals were seeded.
    #[wasm_bindgen(js_name = seedFromBound)]
    pub fn seed_from_bound(&mut self) -> Result<usize, JsError> {
        use crate::optimize::bound::{self, BoundSettings};
        let mut sim = crate::Simulator::new(&self.design, &self.track).map_err(err)?;
        let (b, mut physics) =
            bound::solve_keeping_physics(&mut sim, &BoundSettings::default()).map_err(err)?;
        let n = self.optimizer.seed_from_bound_with(&b, Some(&mut physics));
        self.bound = Some(b);
        Ok(n)
    }

    /// Run up to `generations` more generations; returns the progress, with `text`, the
    /// line the page shows.
    pub fn step(&mut self, generations: usize) -> Result<JsValue, JsError> {
        let p = self.optimizer.step(generations);
        progress_js(&p, self.optimizer.settings().population, &self.design)
    }

    /// The next generation's laps to simulate, flat (`genesPerIndividual()` genes per
    /// individual, one after another), or undefined once the planned generations are done.
    /// Asking again before `tell` gives the same batch.
    pub fn ask(&mut self) -> Option<Vec<f64>> {
        self.optimizer.ask().map(<[Vec<f64>]>::concat)
    }

    /// Genes per individual in `ask`'s batches.
    #[wasm_bindgen(js_name = genesPerIndividual)]
    pub fn genes_per_individual(&self) -> usize {
        self.optimizer.genome().len()
    }

    /// Complete the generation `ask` gave with its outcomes (three numbers per individual,
    /// in order, as `EvaluatorHandle.evaluate` returns them); returns the progress as `step`
    /// does. A wrong count is an error and the batch stays waiting.
    pub fn tell(&mut self, outcomes: &[f64]) -> Result<JsValue, JsError> {
        let o: Vec<Outcome> = outcomes
            .chunks_exact(3)
            .map(|c| Outcome::from_array([c[0], c[1], c[2]]))
            .collect();
        if o.len() * 3 != outcomes.len() {
            return Err(JsError::new(&format!(
                "GA outcomes: {} numbers is not three per individual",
                outcomes.len()
            )));
        }
        let p = self.optimizer.tell(&o).map_err(err)?;
        progress_js(&p, self.optimizer.settings().population, &self.design)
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
        // The design's bound, solved before the search, holds unless the motor or the
        // gear ratio was searched too (then the best's powertrain gets its own).
        if let (Some(b), Some(best)) = (&self.bound, &best) {
            if !best.searched_gear_ratio && !best.searched_motor {
                let h = best.result.scored_energy_j;
                // A best below the estimate: it is solved again on a finer grid, once, and
                // kept for the next call.
                if b.exact && h < b.energy_j {
                    let mut sim = crate::Simulator::new(&self.design, &self.track).map_err(err)?;
                    self.bound = Some(crate::optimize::bound::refine_if_beaten(
                        &mut sim,
                        b.clone(),
                        h,
                    ));
                }
                if let Some(b) = &self.bound {
                    return to_js(&studio::bound_report_of(&self.design, b, Some(h)));
                }
            }
        }
        let r = studio::bound_report(
            &self.design,
            &self.track,
            best.as_ref().map(OptimiserResult::from).as_ref(),
            best.as_ref().map(|b| b.result.scored_energy_j),
        )
        .map_err(err)?;
        to_js(&r)
    }
}

/// The design, the track (a built-in name, or a file's text) and the GA settings (JSON)
/// the optimiser and its pool's evaluators are built from.
pub(super) fn inputs(
    design_json: &str,
    track_name: &str,
    track_text: &str,
    settings_json: &str,
) -> Result<(Design, Track, GaSettings), JsError> {
    let design = Design::from_json(design_json).map_err(err)?;
    let track = track_from(track_name, track_text)?;
    let s: GaSettings = serde_json::from_str(settings_json).map_err(err)?;
    Ok((design, track, s))
}

/// A progress report for the page, with `text`, the line it shows (how many of the
/// generation's strategies finish within the rules and keep `design`'s margin).
fn progress_js(
    p: &crate::optimize::Progress,
    population: usize,
    design: &Design,
) -> Result<JsValue, JsError> {
    let mut v = serde_json::to_value(p).map_err(err)?;
    if let Some(o) = v.as_object_mut() {
        let text = studio::progress_text_of(p, Some(population), design.event.lap_time_margin_s);
        o.insert("text".into(), text.into());
    }
    to_js(&v)
}

/// One worker's share of a GA's laps: the same design, track and settings as the
/// optimiser's, so its outcomes equal the optimiser's own bit for bit.
#[wasm_bindgen]
pub struct EvaluatorHandle {
    evaluator: Evaluator,
}

/// Exported to JavaScript.
#[wasm_bindgen]
impl EvaluatorHandle {
    /// An evaluator for a design on a track (a built-in name, or a file's text), with the
    /// optimiser's GA settings as JSON.
    #[wasm_bindgen(constructor)]
    pub fn new(
        design_json: &str,
        track_name: &str,
        track_text: &str,
        settings_json: &str,
    ) -> Result<EvaluatorHandle, JsError> {
        let (design, track, s) = inputs(design_json, track_name, track_text, settings_json)?;
        let evaluator = Evaluator::for_design(&design, &track, &s).map_err(err)?;
        Ok(EvaluatorHandle { evaluator })
    }

    /// Simulate a flat batch of repaired genes (a slice of `OptimizerHandle.ask`'s, whole
    /// individuals); returns three numbers per individual (hydrogen J, fitness J,
    /// feasible 1/0) for `tell`.
    pub fn evaluate(&mut self, genes: &[f64]) -> Result<Vec<f64>, JsError> {
        let n = self.evaluator.genome().len();
        if n == 0 || genes.len() % n != 0 {
            return Err(JsError::new(&format!(
                "GA batch: {} genes is not a whole number of individuals of {n}",
                genes.len()
            )));
        }
        let mut out = Vec::with_capacity(genes.len() / n * 3);
        self.evaluator.evaluate_flat(genes, &mut out);
        Ok(out)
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

/// Exported to JavaScript: [`crate::optimize::warm_up`], run by each worker as it starts
/// so that the first optimisation or study runs on fully compiled code; the laps it ran.
#[wasm_bindgen(js_name = warmUp)]
pub fn warm_up() -> Result<f64, JsError> {
    crate::optimize::warm_up()
        .map(|laps| laps as f64)
        .map_err(err)
}
