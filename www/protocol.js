// The messages between the page and the optimiser's worker, defined once: the page's
// modules and worker.js both build and read them through this module.

/** Message types. */
export const MSG = Object.freeze({
  // page → worker
  RUN: 'run', // run the optimiser
  CANCEL: 'cancel', // stop the optimiser between generations (the best so far is kept) or the study (the points done are kept)
  STUDY: 'study', // run a study
  WARM: 'warm', // start the pool and run every worker's warm-up (after the page's first draw)
  PLAN_ATTEMPT: 'plan-attempt', // plan the whole attempt (the repeated lap, then the first and the last on the whole attempt)
  CANCEL_PLAN: 'cancel-plan', // stop planning the attempt (nothing is kept)
  ROBUSTNESS: 'robustness', // draw the design's attempt with a driver's tolerances
  CANCEL_ROBUSTNESS: 'cancel-robustness', // stop the robustness check or the robust plan (nothing is kept)
  ROBUST_PLAN: 'robust-plan', // plan the attempt with the least margin that holds the time limit in a share of attempts
  PLAN_SHEET: 'plan-sheet', // the driver plan's sheet with ahead or behind, for a saved state
  CANCEL_PLAN_SHEET: 'cancel-plan-sheet', // stop making that sheet (a newer one is wanted)
  // worker → page
  PROGRESS: 'progress', // one generation done
  BEST_TRACES: 'best-traces', // the best strategy improved: its live traces
  DONE: 'done', // the optimiser stopped
  BOUND: 'bound', // the DP bound and the gap of the best to it
  ERROR: 'error', // the optimiser failed
  STUDY_PROGRESS: 'study-progress', // a study job done (a point's bound or one seed's search)
  STUDY_DONE: 'study-done', // the study finished
  STUDY_ERROR: 'study-error', // the study failed
  WARMED: 'warmed', // every worker has run its warm-up
  ATTEMPT_PLANNED: 'attempt-planned', // the attempt's plan: its strategies and the core's summary
  ATTEMPT_PLAN_ERROR: 'attempt-plan-error', // planning the attempt failed
  ATTEMPT_PLAN_CANCELLED: 'attempt-plan-cancelled', // planning the attempt was stopped
  ROBUSTNESS_DONE: 'robustness-done', // the robustness check's report
  ROBUST_PLANNED: 'robust-planned', // the robust plan: its finding, the margins tried, its strategies
  ROBUSTNESS_ERROR: 'robustness-error', // the robustness check was refused or failed
  ROBUSTNESS_CANCELLED: 'robustness-cancelled', // the robustness check was stopped
  PLAN_SHEET_DONE: 'plan-sheet-done', // the sheet (HTML) for the state it was asked for
  PLAN_SHEET_ERROR: 'plan-sheet-error', // the sheet could not be made
  PLAN_SHEET_CANCELLED: 'plan-sheet-cancelled', // making the sheet was stopped
});

// A track is passed as the core's track source: { name, text } (text empty: built-in).

/** Page → worker: optimise `design` (JSON) on `track` with GA `settings` (an object), the laps shared over `workers` pool workers. */
export const run = (design, track, settings = {}, workers = 1) => ({ type: MSG.RUN, design, track, settings, workers });
/** Page → worker: start `workers` pool workers and warm them and the coordinator up. */
export const warm = (workers = 1) => ({ type: MSG.WARM, workers });
/** Page → worker: cancel the optimiser or the study. */
export const cancel = () => ({ type: MSG.CANCEL });
/** Page → worker: run study `name` for `design` on `track` with GA `settings` and study `options` (`{seeds, range, robust}`), its jobs (each point's bound, each seed's search) shared over `workers` pool workers. */
export const study = (name, design, track, settings = {}, options = {}, workers = 1) => ({ type: MSG.STUDY, name, design, track, settings, options, workers });

/** Page → worker: plan the attempt of `design` (JSON) on `track` with GA `settings`. */
export const planAttempt = (design, track, settings = {}) => ({ type: MSG.PLAN_ATTEMPT, design, track, settings });
/** Worker → page: the attempt's plan (`planAttempt` of the core: `{strategies, summary, feasible}`) for `design`. */
export const attemptPlanned = (plan, design) => ({ type: MSG.ATTEMPT_PLANNED, plan, design });
/** Worker → page: planning the attempt failed with `message`. */
export const attemptPlanError = (message) => ({ type: MSG.ATTEMPT_PLAN_ERROR, message });
/** Page → worker: stop planning the attempt. */
export const cancelPlan = () => ({ type: MSG.CANCEL_PLAN });
/** Worker → page: planning the attempt was stopped before it ended (nothing was planned). */
export const attemptPlanCancelled = () => ({ type: MSG.ATTEMPT_PLAN_CANCELLED });

/** Page → worker: draw `design`'s attempt on `track` with the robustness form (`form`: the fields as typed). */
export const robustness = (design, track, form) => ({ type: MSG.ROBUSTNESS, design, track, form });
/** Page → worker: the robust plan of `design` on `track` with GA `settings`, the form's tolerances and the share on time as typed (`hold`). */
export const robustPlan = (design, track, settings, form, hold) => ({ type: MSG.ROBUST_PLAN, design, track, settings, form, hold });
/** Worker → page: the robust plan (`robustPlan` of the core: `{finding, rows, met, margin_s, strategies}`) for `design`. */
export const robustPlanned = (plan, design) => ({ type: MSG.ROBUST_PLANNED, plan, design });
/** Page → worker: stop the robustness check (or the robust plan). */
export const cancelRobustness = () => ({ type: MSG.CANCEL_ROBUSTNESS });
/** Worker → page: the check's report (`robustnessCheck` of the core: `{finding, rows, chart, csv}`) for `design`. */
export const robustnessDone = (view, design) => ({ type: MSG.ROBUSTNESS_DONE, view, design });
/** Worker → page: the check was refused (a field in words) or failed. */
export const robustnessError = (message) => ({ type: MSG.ROBUSTNESS_ERROR, message });
/** Worker → page: the check was stopped before it ended. */
export const robustnessCancelled = () => ({ type: MSG.ROBUSTNESS_CANCELLED });

/** Page → worker: the driver plan's sheet with ahead or behind for the studio's `state` (`Studio.savedState()`: design, track and log), request `id`. */
export const planSheet = (state, id) => ({ type: MSG.PLAN_SHEET, state, id });
/** Page → worker: stop making the sheet. */
export const cancelPlanSheet = () => ({ type: MSG.CANCEL_PLAN_SHEET });
/** Worker → page: the sheet's HTML for request `id`. */
export const planSheetDone = (html, id) => ({ type: MSG.PLAN_SHEET_DONE, html, id });
/** Worker → page: the sheet of request `id` could not be made (`message` in words). */
export const planSheetError = (message, id) => ({ type: MSG.PLAN_SHEET_ERROR, message, id });
/** Worker → page: making the sheet was stopped. */
export const planSheetCancelled = () => ({ type: MSG.PLAN_SHEET_CANCELLED });

/** Worker → page: every worker has run its warm-up. */
export const warmed = () => ({ type: MSG.WARMED });
/** Worker → page: `progress` (the core's, with its `text`), the worker's wasm memory and the pool's size. */
export const progress = (p, memoryBytes, workers = 1) => ({ type: MSG.PROGRESS, progress: p, memory_bytes: memoryBytes, workers });
/** Worker → page: the best strategy's live traces (`OptimizerHandle.bestTraces()`). */
export const bestTraces = (traces) => ({ type: MSG.BEST_TRACES, traces });
/** Worker → page: finished or cancelled, with the best (`OptimizerHandle.best()`, or null). */
export const done = (best, cancelled) => ({ type: MSG.DONE, best, cancelled });
/** Worker → page: the bound report (`OptimizerHandle.bound()`). */
export const bound = (report) => ({ type: MSG.BOUND, bound: report });
/** Worker → page: the optimiser failed with `message`. */
export const error = (message) => ({ type: MSG.ERROR, message });
/** Worker → page: `done` of `total` study points optimised, and the core's line on what is running. */
export const studyProgress = (done, total, text) => ({ type: MSG.STUDY_PROGRESS, done, total, text });
/** Worker → page: the study's table (of the points done), its CSV, the core's one-line summary, whether it was cancelled, and for a robustness check its answer and CSV (else null). */
export const studyDone = (table, csv, summary, cancelled = false, robustness = null, robustnessCsv = '') => ({ type: MSG.STUDY_DONE, table, csv, summary, cancelled, robustness, robustnessCsv });
/** Worker → page: the study failed with `message`. */
export const studyError = (message) => ({ type: MSG.STUDY_ERROR, message });

/** The message of a thrown value (a wasm JsError carries the core's). */
export const messageOf = (e) => String(e?.message ?? e);
