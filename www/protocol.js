// The messages between the page and the optimiser's worker, defined once: the page's
// modules and worker.js both build and read them through this module.

/** Message types. */
export const MSG = Object.freeze({
  // page → worker
  RUN: 'run', // run the optimiser
  CANCEL: 'cancel', // stop it between generations (the best so far is kept)
  STUDY: 'study', // run a study
  // worker → page
  PROGRESS: 'progress', // one generation done
  BEST_TRACES: 'best-traces', // the best strategy improved: its live traces
  DONE: 'done', // the optimiser stopped
  BOUND: 'bound', // the DP bound and the gap of the best to it
  ERROR: 'error', // the optimiser failed
  STUDY_PROGRESS: 'study-progress', // one study point done
  STUDY_DONE: 'study-done', // the study finished
  STUDY_ERROR: 'study-error', // the study failed
});

// A track is passed as the core's track source: { name, text } (text empty: built-in).

/** Page → worker: optimise `design` (JSON) on `track` with GA `settings` (an object). */
export const run = (design, track, settings = {}) => ({ type: MSG.RUN, design, track, settings });
/** Page → worker: cancel the optimiser. */
export const cancel = () => ({ type: MSG.CANCEL });
/** Page → worker: run study `name` for `design` on `track` with GA `settings`. */
export const study = (name, design, track, settings = {}) => ({ type: MSG.STUDY, name, design, track, settings });

/** Worker → page: `progress` (the core's, with its `text`) and the worker's wasm memory. */
export const progress = (p, memoryBytes) => ({ type: MSG.PROGRESS, progress: p, memory_bytes: memoryBytes });
/** Worker → page: the best strategy's live traces (`OptimizerHandle.bestTraces()`). */
export const bestTraces = (traces) => ({ type: MSG.BEST_TRACES, traces });
/** Worker → page: finished or cancelled, with the best (`OptimizerHandle.best()`, or null). */
export const done = (best, cancelled) => ({ type: MSG.DONE, best, cancelled });
/** Worker → page: the bound report (`OptimizerHandle.bound()`). */
export const bound = (report) => ({ type: MSG.BOUND, bound: report });
/** Worker → page: the optimiser failed with `message`. */
export const error = (message) => ({ type: MSG.ERROR, message });
/** Worker → page: `done` of `total` study points optimised. */
export const studyProgress = (done, total) => ({ type: MSG.STUDY_PROGRESS, done, total });
/** Worker → page: the study's table, its CSV and the core's one-line summary. */
export const studyDone = (table, csv, summary) => ({ type: MSG.STUDY_DONE, table, csv, summary });
/** Worker → page: the study failed with `message`. */
export const studyError = (message) => ({ type: MSG.STUDY_ERROR, message });

/** The message of a thrown value (a wasm JsError carries the core's). */
export const messageOf = (e) => String(e?.message ?? e);
