//! The trust panel's exports on [`Studio`] (`www/trust.js`, `www/optimiser.js`): the
//! rules in force and the strategy note, an optimiser run's origin and its result judged
//! on the current design, the pinned baseline, and the comparison at the optimum.

use super::{err, to_js, Studio};
use crate::studio::OptimiserResult;
use wasm_bindgen::prelude::*;

/// Exported to JavaScript.
#[wasm_bindgen]
impl Studio {
    /// Note that an optimiser run starts from the current design and track (call it when
    /// sending them to the worker); `applyResult` refuses a result once they changed.
    #[wasm_bindgen(js_name = beginRun)]
    pub fn begin_run(&mut self) {
        self.0.begin_run()
    }

    /// When the design or track changed since the last optimiser run started: the
    /// message to show instead of applying its result, else undefined.
    #[wasm_bindgen(js_name = staleText)]
    pub fn stale_text(&self) -> Option<String> {
        self.0.stale_text()
    }

    /// The verdict (`{valid, text}`) on an optimiser's result (`OptimizerHandle.best()`)
    /// applied to a copy of the current design.
    #[wasm_bindgen(js_name = resultVerdict)]
    pub fn result_verdict(&self, best: JsValue) -> Result<JsValue, JsError> {
        let r: OptimiserResult = serde_wasm_bindgen::from_value(best).map_err(err)?;
        to_js(&self.0.result_verdict(&r).map_err(err)?)
    }

    /// Pin the last lap (design, strategy, track and result) as the baseline.
    #[wasm_bindgen(js_name = pinBaseline)]
    pub fn pin_baseline(&mut self) -> Result<(), JsError> {
        self.0.pin_baseline().map_err(err)
    }

    /// Forget the baseline.
    #[wasm_bindgen(js_name = clearBaseline)]
    pub fn clear_baseline(&mut self) {
        self.0.clear_baseline()
    }

    /// Whether a baseline is pinned.
    #[wasm_bindgen(js_name = hasBaseline)]
    pub fn has_baseline(&self) -> bool {
        self.0.baseline().is_some()
    }

    /// The last lap against the baseline: `[{key, text, big, invalid}]` (Δ score, Δ lap
    /// time, Δ hydrogen), empty without a baseline.
    #[wasm_bindgen(js_name = baselineRows)]
    pub fn baseline_rows(&self) -> Result<JsValue, JsError> {
        to_js(&self.0.baseline_rows())
    }

    /// Why "Compare at the optimum" cannot run now, in words (no baseline, or one pinned
    /// on another track), or undefined when it can.
    #[wasm_bindgen(js_name = compareRefusal)]
    pub fn compare_refusal(&self) -> Option<String> {
        self.0.compare_refusal()
    }

    /// The baseline's design file (JSON), for the worker to optimise, or undefined.
    #[wasm_bindgen(js_name = baselineDesignJson)]
    pub fn baseline_design_json(&self) -> Option<String> {
        self.0.baseline_design_json()
    }

    /// Note that a comparison at the optimum starts from the current design (call it when
    /// sending the runs to the worker); `optimumComparison` refuses once it changed.
    #[wasm_bindgen(js_name = beginCompare)]
    pub fn begin_compare(&mut self) {
        self.0.begin_compare()
    }

    /// The line shown while a comparison's runs go: `step` 0 for the baseline's run, 1 for
    /// this design's, around the optimiser's own progress line.
    #[wasm_bindgen(js_name = compareProgressText)]
    pub fn compare_progress_text(&self, step: usize, progress: &str) -> String {
        crate::studio::Studio::compare_progress_text(step, progress)
    }

    /// The baseline and this design compared at their optima, from the worker's best for
    /// each (`OptimizerHandle.best()`, null where none was found): `{rows: [{key, text}],
    /// sentence, driven_delta_pct, optimum_delta_pct, …}`. A refusal says why.
    #[wasm_bindgen(js_name = optimumComparison)]
    pub fn optimum_comparison(
        &self,
        baseline_best: JsValue,
        current_best: JsValue,
    ) -> Result<JsValue, JsError> {
        let read = |v: JsValue| -> Result<Option<OptimiserResult>, JsError> {
            if v.is_null() || v.is_undefined() {
                Ok(None)
            } else {
                serde_wasm_bindgen::from_value(v).map(Some).map_err(err)
            }
        };
        let (b, n) = (read(baseline_best)?, read(current_best)?);
        to_js(
            &self
                .0
                .optimum_comparison(b.as_ref(), n.as_ref())
                .map_err(err)?,
        )
    }

    /// The rules in force on this track in words, with their source.
    #[wasm_bindgen(js_name = rulesText)]
    pub fn rules_text(&self) -> String {
        self.0.rules_text()
    }

    /// Why the design's strategy was replaced by a starter on this track (and that the
    /// optimiser can find one), or undefined.
    #[wasm_bindgen(js_name = strategyNote)]
    pub fn strategy_note(&self) -> Option<String> {
        self.0.strategy_note()
    }
}
