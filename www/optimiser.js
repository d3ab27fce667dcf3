// The optimiser, run in the worker: progress in the core's words, the best strategy's
// traces dashed over the lap as it improves, Cancel, Apply (the core applies the result
// to the design), and the DP bound with the gap to it. The core knows the design a run
// started from: a result found for another design is not applied (the core's message and
// a Re-run button instead), and the finished result is judged on the current design.
// One optimiser job runs in the worker at a time: the Optimise button's (or the track
// panel's "Optimise for this track", whose progress and Apply show there too), or one of
// a comparison's at the optimum (trust.js); its messages go to the job that started it.
import { $, studio, view, changed, onChange, messageOf } from './state.js';
import { MSG, run as runMessage, cancel } from './protocol.js';
import { send, on } from './jobs.js';
import { drawTraces } from './results.js';

let best = null;
// (generation, wasm memory of the worker in bytes) as the optimiser runs, for the benchmark.
export const memorySamples = [];

// The job running in the worker: its handlers ({progress, bestTraces, done, bound, error}).
let job = null;
const busyListeners = [];
/** Follow whether an optimiser job is running: `f(busy)` after each start and end. */
export function onBusy(f) { busyListeners.push(f); }
/** Whether an optimiser job is running in the worker. */
export const optimiserBusy = () => job !== null;
// A job asked for while another runs waits for it (one at most: a newer ask replaces it).
let queued = null;
function setJob(j) {
  if (!j && queued) { const q = queued; queued = null; j = q.handlers; job = j; q.start(); }
  job = j;
  $('opt-run').disabled = !!j; $('opt-cancel').disabled = !j;
  if (j) { $('opt-apply').disabled = true; $('strategy-apply').disabled = true; }
  for (const f of busyListeners) f(!!j);
}
/**
 * Start an optimiser job for `designJson` on the page's track (from the DP bound when the
 * box says so, as the Optimise button's): its messages go to `handlers`. It ends after its
 * `done` without a best, else after the bound that follows; one asked for while another
 * runs starts when it ends.
 */
export function runJob(designJson, handlers, settings = {}) {
  // From the bound (the DP solved first, its policy seeding the search) as `mileage
  // optimize` does, or without it as `mileage optimize --no-bound`: quicker, a little
  // further from the optimum, the bound then solved after the search for the gap.
  // The GA's settings are the optimiser's (its sections, which a sections study's point
  // may have set), with `settings` over them.
  const message = {
    ...runMessage(designJson, view.track, { ...studio.optimiserSettings(), ...settings }),
    seedFromBound: $('opt-from-bound').checked,
  };
  const start = () => { handlers.started?.(); send(message); };
  if (job) { queued = { handlers, start }; return; }
  setJob(handlers);
  start();
}
on(MSG.PROGRESS, (m) => job?.progress?.(m));
on(MSG.BEST_TRACES, (m) => job?.bestTraces?.(m));
on(MSG.DONE, (m) => { const j = job; if (!m.best) setJob(null); j?.done?.(m); });
on(MSG.BOUND, (m) => { const j = job; if (!m.bound.pending) setJob(null); j?.bound?.(m); });
on(MSG.ERROR, (m) => { const j = job; setJob(null); j?.error?.(m); });

// The Optimise button's job: the progress line (mirrored under "Optimise for this track"
// when the run started there), the overlay, Apply and the bound.
let fromTrack = false;
function showProgress(text) {
  $('opt-progress').textContent = text;
  if (fromTrack) $('strategy-progress').textContent = text;
}
// The best's lap on the design now on the page (the core simulates it): an invalid one
// is said so next to the optimiser's own figure.
function showVerdict() {
  let v;
  try { v = studio.resultVerdict(best); } catch (e) { v = { valid: false, text: messageOf(e) }; }
  $('opt-progress').dataset.valid = String(v.valid);
  if (!v.valid) showProgress(`${$('opt-progress').textContent} · on the current design: ${v.text}`);
}
/** Whether the held result is stale: the core's message and the Re-run button. */
function showStale() {
  const t = best ? studio.staleText() : undefined;
  $('opt-stale').textContent = t ?? '';
  $('opt-rerun').hidden = !t;
  return !!t;
}
onChange((what) => { if (!what.live && best) showStale(); });
$('opt-rerun').addEventListener('click', () => startOptimiser());
// The bound after the search: "computing the bound…" while it runs, then its words.
let beforeBound = null;
const optimiseJob = {
  progress(m) {
    memorySamples.push([m.progress.generation, m.memory_bytes]);
    showProgress(m.progress.text);
  },
  bestTraces(m) { studio.setOverlay(m.traces); drawTraces(); },
  done(m) {
    best = m.best; studio.setOverlay(null); drawTraces();
    $('opt-apply').disabled = !m.best; $('strategy-apply').disabled = !m.best;
    showProgress($('opt-progress').textContent + (m.cancelled ? ' — cancelled (best so far kept)' : ' — finished'));
    if (m.best) showVerdict();
    showStale();
  },
  bound(m) {
    const p = $('opt-progress');
    if (m.bound.pending) { beforeBound = p.textContent; showProgress(`${p.textContent} · computing the bound…`); return; }
    showProgress(`${beforeBound ?? p.textContent} · ${m.bound.text}`);
    beforeBound = null;
  },
  error(m) { showProgress(`error: ${m.message}`); },
};

/** Run the optimiser for the design on the page; `where` 'track' when "Optimise for this track" started it. */
export function startOptimiser(settings = {}, where = 'optimiser') {
  memorySamples.length = 0;
  best = null; showStale();
  fromTrack = where === 'track';
  $('strategy-progress').textContent = ''; $('strategy-progress-row').hidden = !fromTrack;
  studio.beginRun();
  delete $('opt-progress').dataset.valid;
  showProgress(job ? 'waiting for the run in progress to end…' : 'starting…');
  runJob(studio.designJson(), { ...optimiseJob, started: () => showProgress('starting…') }, settings);
}
// The optimiser's sections (an edit the core keeps, which a sections study's point sets
// and Undo takes back).
$('opt-sections').value = studio.optimiserSections();
$('opt-sections').addEventListener('change', () => {
  try { studio.setOptimiserSections(Number($('opt-sections').value)); $('opt-stale').textContent = ''; } catch (e) { $('opt-stale').textContent = messageOf(e); }
  $('opt-sections').value = studio.optimiserSections();
  changed({});
});
onChange(() => { $('opt-sections').value = studio.optimiserSections(); });
const FROM_BOUND = 'mileage-studio.from-bound';
$('opt-from-bound').checked = localStorage.getItem(FROM_BOUND) !== 'no';
$('opt-from-bound').addEventListener('change', (e) => localStorage.setItem(FROM_BOUND, e.target.checked ? 'yes' : 'no'));
$('opt-run').addEventListener('click', () => startOptimiser());
$('opt-cancel').addEventListener('click', () => send(cancel()));
function applyBest() {
  if (!best || showStale()) return;
  try {
    studio.applyResult(best);
    $('strategy-error').textContent = '';
  } catch (e) { $('strategy-error').textContent = messageOf(e); return; }
  changed({ design: true });
}
$('opt-apply').addEventListener('click', applyBest);
$('strategy-apply').addEventListener('click', applyBest);
$('strategy-goto').addEventListener('click', () => { $('optimiser').scrollIntoView({ block: 'start' }); $('opt-run').focus({ preventScroll: true }); });
